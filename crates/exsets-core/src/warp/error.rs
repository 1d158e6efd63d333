//! The one error type of the warp module.

/// Errors in caller-supplied contours, vertices, images and weights for the warp.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WarpError {
    /// A contour has fewer than three points, so it bounds no area.
    #[error("the contour has {found} points; a polygon needs at least 3")]
    TooFewPoints {
        /// Number of points given.
        found: usize,
    },
    /// A point or vertex list has the wrong length.
    #[error("{field} has {found} points, expected {expected}")]
    PointCount {
        /// Which argument: `"contour"`, `"src_vertices"`, `"dst_vertices"`, `"vertices"`.
        field: &'static str,
        /// Length required.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("{field}[{index}] is not finite ({x}, {y})")]
    NonFinite {
        /// Which argument.
        field: &'static str,
        /// Index of the point at fault.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// A coordinate is so far from the origin that the fixed-point rasteriser cannot represent it.
    #[error("{field}[{index}] = ({x}, {y}) is farther than {limit} px from the origin")]
    OutOfRange {
        /// Which argument.
        field: &'static str,
        /// Index of the point at fault.
        index: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
        /// The largest magnitude accepted for either coordinate, in pixels.
        limit: f64,
    },
    /// The contour polygon has (nearly) zero area.
    #[error("the contour encloses zero area (signed area {area_px2} px²)")]
    ZeroArea {
        /// Signed area of the polygon, in square pixels.
        area_px2: f64,
    },
    /// Two consecutive contour points coincide.
    #[error("contour points {first} and {second} coincide")]
    DuplicatePoint {
        /// First index.
        first: usize,
        /// Second index.
        second: usize,
    },
    /// Two contour edges cross or touch: the contour is not a simple polygon.
    #[error("contour edges {first} and {second} intersect; the contour must be a simple polygon")]
    SelfIntersection {
        /// Edge `first` joins points `first` and `first + 1`.
        first: usize,
        /// Edge `second` joins points `second` and `second + 1`.
        second: usize,
    },
    /// The triangulator rejected the contour (a coordinate outside its supported range).
    #[error("the triangulator rejected contour point {index}: {reason}")]
    Triangulation {
        /// Index of the point at fault.
        index: usize,
        /// The triangulator's message.
        reason: String,
    },
    /// A mesh option is out of range.
    #[error("mesh option {field} = {value} is invalid: {reason}")]
    BadOption {
        /// Option name.
        field: &'static str,
        /// Value given.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// The canonical frame around the contour, at the mesh's texel density, would be too
    /// large for its textures.
    #[error(
        "the canonical frame would be {width} × {height} texels, more than {limit}: the contour \
         spans too many pixels for its texel density"
    )]
    FrameTooLarge {
        /// Frame width, texels.
        width: u32,
        /// Frame height, texels.
        height: u32,
        /// [`crate::warp::MAX_FRAME_TEXELS`].
        limit: u64,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} refers to vertex {vertex}, but only {vertex_count} vertices were given"
    )]
    BadTriangle {
        /// Index of the triangle at fault.
        triangle: usize,
        /// The vertex index it names.
        vertex: u32,
        /// Number of vertices given.
        vertex_count: usize,
    },
    /// Two images that must have one size do not.
    #[error("{field} is {found:?} pixels, expected {expected:?}")]
    ImageSize {
        /// Which image.
        field: &'static str,
        /// `(width, height)` required.
        expected: (u32, u32),
        /// `(width, height)` found.
        found: (u32, u32),
    },
    /// An image has zero width or height.
    #[error("{field} has zero size {found:?}")]
    EmptyImage {
        /// Which image.
        field: &'static str,
        /// `(width, height)` found.
        found: (u32, u32),
    },
    /// A pixel buffer's length is not `width * height`.
    #[error("pixel buffer has {found} pixels, expected {expected} for its size")]
    BufferLength {
        /// `width * height`.
        expected: usize,
        /// Length given.
        found: usize,
    },
    /// The number of weights differs from the number of textures.
    #[error("{weights} weights given for {textures} textures")]
    WeightCount {
        /// Number of textures.
        textures: usize,
        /// Number of weights.
        weights: usize,
    },
    /// No texture was given to blend.
    #[error("blending needs at least one texture, got none")]
    NoTextures,
    /// A weight is NaN or infinite.
    #[error("weights[{index}] is not finite ({value})")]
    NonFiniteWeight {
        /// Index of the weight at fault.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A texture was made for a mesh with another vertex count or frame.
    #[error(
        "texture {index} belongs to a different canonical mesh (its frame or vertex count differs)"
    )]
    ForeignTexture {
        /// Index of the texture at fault.
        index: usize,
    },
    /// A blend names a texture that is not there.
    #[error("blend term {term} names texture {texture}, but there are {count} textures")]
    TextureIndex {
        /// Position of the term at fault in the blend.
        term: usize,
        /// The texture index it names.
        texture: usize,
        /// Number of textures.
        count: usize,
    },
}
