//! [`CanonicalMesh`]: the dense correspondence shared by every example.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec2;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use super::WarpError;
use super::check::check_points;
use super::frame::CanonicalFrame;
use super::polygon::{
    check_simple, contains, distance_to_boundary, mean_value_coordinates, signed_area2,
};
use super::raster::{Edges, Warper};
use super::sample::TRANSPARENT;
use super::texture::BleedPlan;

/// Most interior vertices a mesh may have; a finer spacing is rejected.
const MAX_INTERIOR: usize = 200_000;

/// Most texels a canonical frame may hold (8192², 256 MiB a texture): every texture of the
/// mesh has this many, so a larger contour, or density, is refused before any is built.
pub const MAX_FRAME_TEXELS: u64 = 1 << 26;

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// Options for [`CanonicalMesh::new`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshOptions {
    interior_spacing_px: Option<f64>,
    texels_per_px: Option<u32>,
}

/// Most texels per pixel [`MeshOptions::with_texels_per_px`] accepts.
pub const MAX_TEXELS_PER_PX: u32 = 8;

/// Texels per pixel of canonical textures unless [`MeshOptions::with_texels_per_px`] (or
/// [`crate::synth::ImageOptions::with_texels_per_px`]) says otherwise: two along each axis keep
/// the examples' edges through synthesis's two resamplings at four times the texels of one.
pub const DEFAULT_TEXELS_PER_PX: u32 = 2;

/// Why a texel density is refused, for every option that sets one.
pub(crate) const TEXELS_PER_PX_RULE: &str = "must be 1 to MAX_TEXELS_PER_PX (8)";

/// Whether `texels_per_px` is a density [`MeshOptions::with_texels_per_px`] accepts.
pub(crate) fn texels_per_px_ok(texels_per_px: u32) -> bool {
    (1..=MAX_TEXELS_PER_PX).contains(&texels_per_px)
}

impl MeshOptions {
    /// Adds interior (Steiner) vertices on a square grid of this spacing, keeping those at
    /// least half a spacing inside the contour. More vertices give better-shaped triangles
    /// (the pure contour triangulation of a long strip is all slivers) at a small cost per
    /// shape evaluation. The default is none.
    #[must_use]
    pub fn with_interior_spacing_px(mut self, spacing_px: f64) -> Self {
        self.interior_spacing_px = Some(spacing_px);
        self
    }

    /// The interior grid spacing, if any.
    #[must_use]
    pub fn interior_spacing_px(&self) -> Option<f64> {
        self.interior_spacing_px
    }

    /// Canonical textures of `texels_per_px` texels per pixel along each axis (1 to
    /// [`MAX_TEXELS_PER_PX`]; default [`DEFAULT_TEXELS_PER_PX`]). Finer textures keep more of the examples'
    /// detail through the two resamplings of synthesis (example to canonical frame, canonical
    /// frame to output), at `texels_per_px²` times the memory and blend work.
    #[must_use]
    pub fn with_texels_per_px(mut self, texels_per_px: u32) -> Self {
        self.texels_per_px = Some(texels_per_px);
        self
    }

    /// Texels per pixel of the canonical frame.
    #[must_use]
    pub fn texels_per_px(&self) -> u32 {
        self.texels_per_px.unwrap_or(DEFAULT_TEXELS_PER_PX)
    }
}

/// One triangle mesh of the canonical example's silhouette, reused for every example.
///
/// Mesh vertices are the `P` contour points (indices `0..P`) followed by the interior
/// vertices. Each interior vertex is a fixed linear combination of the contour points — its
/// mean value coordinates (Floater 2003) with respect to the *canonical* contour — so for any
/// example contour its interior vertices are the same combination of that example's points.
/// Because the map contour → vertices is linear, it commutes with RBF interpolation of the
/// contour: interpolating contours and then meshing equals meshing and then interpolating.
///
/// The canonical contour must be a **simple polygon**: the closed walk through its points in
/// order, with no two edges crossing or touching (an articulated arm's contour, a walk around
/// the outline of its links, is one). Triangles are kept in one orientation (positive signed
/// area in the canonical frame) and the boundary edges are exactly the contour edges.
#[derive(Debug, Clone)]
pub struct CanonicalMesh {
    contour_len: usize,
    canonical_vertices: Vec<DVec2>,
    frame_vertices: Vec<DVec2>,
    /// `interior_count × contour_len`, row-major.
    interior_weights: Vec<f64>,
    triangles: Vec<[u32; 3]>,
    boundary: Vec<[u32; 2]>,
    frame: CanonicalFrame,
    /// The texels a texture of this mesh can make non-zero, as row-major index ranges
    /// `[start, end)` in increasing order.
    texel_runs: Vec<(usize, usize)>,
    /// Per texel of the frame, the fraction of it the silhouette covers, 0–255 (what every
    /// texture on this mesh reports as its coverage).
    coverage: Arc<[u8]>,
    bleed: BleedPlan,
    id: u64,
}

impl CanonicalMesh {
    /// Triangulates the canonical contour (constrained Delaunay, triangles inside the polygon
    /// only), optionally with interior grid vertices.
    ///
    /// # Errors
    /// [`WarpError::TooFewPoints`] for fewer than 3 points, [`WarpError::NonFinite`] /
    /// [`WarpError::OutOfRange`] for a bad coordinate, [`WarpError::ZeroArea`] for a
    /// degenerate polygon, [`WarpError::DuplicatePoint`] / [`WarpError::SelfIntersection`]
    /// when it is not simple, [`WarpError::BadOption`] for a non-positive, non-finite or
    /// too fine interior spacing or a texel density out of range, [`WarpError::FrameTooLarge`]
    /// when the canonical frame would hold more than [`MAX_FRAME_TEXELS`] texels,
    /// [`WarpError::Triangulation`] if spade rejects a point.
    pub fn new(canonical_contour: &[DVec2], options: MeshOptions) -> Result<Self, WarpError> {
        let n = canonical_contour.len();
        if n < 3 {
            return Err(WarpError::TooFewPoints { found: n });
        }
        check_points("contour", canonical_contour, n)?;
        let (min, max) = canonical_contour
            .iter()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
                (lo.min(p), hi.max(p))
            });
        let area2 = signed_area2(canonical_contour);
        let diag2 = (max - min).length_squared();
        if area2.abs() <= 1e-9 * diag2 || area2.abs() < 1e-12 {
            return Err(WarpError::ZeroArea {
                area_px2: area2 / 2.0,
            });
        }
        check_simple(canonical_contour)?;
        let texels_per_px = options.texels_per_px();
        if !texels_per_px_ok(texels_per_px) {
            return Err(WarpError::BadOption {
                field: "texels_per_px",
                value: f64::from(texels_per_px),
                reason: TEXELS_PER_PX_RULE,
            });
        }
        let frame = CanonicalFrame::around(min, max, texels_per_px);
        let texels = u64::from(frame.width) * u64::from(frame.height);
        if texels > MAX_FRAME_TEXELS {
            return Err(WarpError::FrameTooLarge {
                width: frame.width,
                height: frame.height,
                limit: MAX_FRAME_TEXELS,
            });
        }

        let interior = interior_points(canonical_contour, min, max, options)?;
        let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
        let mut handle_to_vertex = Vec::new();
        let mut handles = Vec::with_capacity(n + interior.len());
        for (index, p) in canonical_contour.iter().chain(&interior).enumerate() {
            let handle =
                cdt.insert(Point2::new(p.x, p.y))
                    .map_err(|e| WarpError::Triangulation {
                        index,
                        reason: e.to_string(),
                    })?;
            let h = handle.index();
            if h >= handle_to_vertex.len() {
                handle_to_vertex.resize(h + 1, u32::MAX);
            }
            if handle_to_vertex[h] != u32::MAX {
                // spade merged two points: only possible for coincident contour points, which
                // the simplicity check excludes; report it rather than build a broken mesh.
                return Err(WarpError::DuplicatePoint {
                    first: handle_to_vertex[h] as usize,
                    second: index,
                });
            }
            handle_to_vertex[h] = index as u32;
            handles.push(handle);
        }
        for i in 0..n {
            if cdt
                .try_add_constraint(handles[i], handles[(i + 1) % n])
                .is_empty()
            {
                return Err(WarpError::SelfIntersection {
                    first: i,
                    second: i,
                });
            }
        }

        // Inside faces, found topologically (floating-point inside tests are unreliable for the
        // zero-area slivers that runs of collinear contour points produce): the faces left of
        // the contour edges walked in the interior-on-the-left direction, flood-filled across
        // non-constraint edges. Spade lists face vertices counter-clockwise (exact predicates),
        // so every kept triangle has positive area.
        let ccw = area2 > 0.0;
        let mut seen = vec![false; cdt.num_all_faces()];
        let mut stack = Vec::new();
        for i in 0..n {
            let j = (i + 1) % n;
            let (from, to) = if ccw {
                (handles[i], handles[j])
            } else {
                (handles[j], handles[i])
            };
            let edge =
                cdt.get_edge_from_neighbors(from, to)
                    .ok_or(WarpError::SelfIntersection {
                        first: i,
                        second: i,
                    })?;
            if let Some(face) = edge.face().as_inner() {
                stack.push(face);
            }
        }
        let mut triangles = Vec::new();
        while let Some(face) = stack.pop() {
            let index = face.fix().index();
            if seen[index] {
                continue;
            }
            seen[index] = true;
            triangles.push(face.vertices().map(|v| handle_to_vertex[v.fix().index()]));
            for edge in face.adjacent_edges() {
                if edge.is_constraint_edge() {
                    continue;
                }
                if let Some(next) = edge.rev().face().as_inner() {
                    stack.push(next);
                }
            }
        }
        triangles.sort_unstable();
        // A triangulated simple polygon with m interior vertices has n + 2m - 2 triangles.
        let expected = n + 2 * interior.len() - 2;
        if triangles.len() != expected {
            return Err(WarpError::Triangulation {
                index: 0,
                reason: format!(
                    "kept {} triangles, expected {expected} for a simple polygon",
                    triangles.len()
                ),
            });
        }

        let mut interior_weights = Vec::with_capacity(interior.len() * n);
        for &p in &interior {
            interior_weights.extend(mean_value_coordinates(canonical_contour, p));
        }
        let boundary = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        let mut mesh = Self {
            contour_len: n,
            canonical_vertices: Vec::new(),
            frame_vertices: Vec::new(),
            interior_weights,
            triangles,
            boundary,
            frame,
            texel_runs: Vec::new(),
            coverage: Arc::new([]),
            bleed: BleedPlan::default(),
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        };
        let mut vertices = Vec::new();
        mesh.vertices_for(canonical_contour, &mut vertices)?;
        mesh.frame_vertices = vertices.iter().map(|&v| frame.frame_point(v)).collect();
        mesh.canonical_vertices = vertices;
        let coverage = silhouette_coverage(&mesh);
        let (w, h) = (frame.width as usize, frame.height as usize);
        mesh.bleed = BleedPlan::new(&coverage, w, h);
        mesh.texel_runs = texel_runs(&coverage, &mesh.bleed);
        mesh.coverage = coverage.into();
        Ok(mesh)
    }

    /// The mesh vertices of an example: its contour points followed by the interior vertices
    /// as the mesh's fixed combinations of them. `out` is resized to [`Self::vertex_count`].
    ///
    /// # Errors
    /// As [`Self::vertices_for_into`].
    pub fn vertices_for(&self, contour: &[DVec2], out: &mut Vec<DVec2>) -> Result<(), WarpError> {
        out.resize(self.vertex_count(), DVec2::ZERO);
        self.vertices_for_into(contour, out)
    }

    /// As [`Self::vertices_for`], into a slice of exactly [`Self::vertex_count`] points.
    ///
    /// # Errors
    /// [`WarpError::PointCount`] when `contour` does not have [`Self::contour_len`] points or
    /// `out` not [`Self::vertex_count`]; [`WarpError::NonFinite`] / [`WarpError::OutOfRange`]
    /// for a bad contour point.
    pub fn vertices_for_into(&self, contour: &[DVec2], out: &mut [DVec2]) -> Result<(), WarpError> {
        check_points("contour", contour, self.contour_len)?;
        if out.len() != self.vertex_count() {
            return Err(WarpError::PointCount {
                field: "vertices",
                expected: self.vertex_count(),
                found: out.len(),
            });
        }
        let (head, tail) = out.split_at_mut(self.contour_len);
        head.copy_from_slice(contour);
        for (v, w) in tail
            .iter_mut()
            .zip(self.interior_weights.chunks_exact(self.contour_len))
        {
            *v = w.iter().zip(contour).map(|(&wi, &c)| c * wi).sum();
        }
        Ok(())
    }

    /// Number of contour points `P`.
    #[must_use]
    pub fn contour_len(&self) -> usize {
        self.contour_len
    }

    /// Number of mesh vertices: `P` plus the interior vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.contour_len + self.interior_weights.len() / self.contour_len
    }

    /// The triangles, as indices into the vertex list, all with positive signed area in the
    /// canonical frame.
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The silhouette edges `[i, i + 1 mod P]`: the edges used by one triangle only.
    #[must_use]
    pub fn boundary_edges(&self) -> &[[u32; 2]] {
        &self.boundary
    }

    /// The mesh vertices of the canonical example, in its image pixels.
    #[must_use]
    pub fn canonical_vertices(&self) -> &[DVec2] {
        &self.canonical_vertices
    }

    /// The mesh vertices of the canonical example, in canonical-frame pixels
    /// (`canonical_vertices() - frame().origin_px()`).
    #[must_use]
    pub fn frame_vertices(&self) -> &[DVec2] {
        &self.frame_vertices
    }

    /// The mean value coordinates of interior vertex `i` (mesh vertex `P + i`) with respect to
    /// the contour points, or `None` past the last interior vertex. They sum to 1.
    #[must_use]
    pub fn interior_weights(&self, i: usize) -> Option<&[f64]> {
        self.interior_weights.chunks_exact(self.contour_len).nth(i)
    }

    /// The canonical frame textures of this mesh live on.
    #[must_use]
    pub fn frame(&self) -> CanonicalFrame {
        self.frame
    }

    pub(crate) fn texel_runs(&self) -> &[(usize, usize)] {
        &self.texel_runs
    }

    pub(crate) fn coverage(&self) -> &Arc<[u8]> {
        &self.coverage
    }

    pub(crate) fn bleed(&self) -> &BleedPlan {
        &self.bleed
    }

    pub(crate) fn id(&self) -> u64 {
        self.id
    }
}

fn interior_points(
    contour: &[DVec2],
    min: DVec2,
    max: DVec2,
    options: MeshOptions,
) -> Result<Vec<DVec2>, WarpError> {
    let Some(s) = options.interior_spacing_px else {
        return Ok(Vec::new());
    };
    if !(s.is_finite() && s > 0.0) {
        return Err(WarpError::BadOption {
            field: "interior_spacing_px",
            value: s,
            reason: "must be finite and positive",
        });
    }
    let size = max - min;
    let (nx, ny) = ((size.x / s).floor() + 1.0, (size.y / s).floor() + 1.0);
    if nx * ny > MAX_INTERIOR as f64 * 4.0 {
        return Err(WarpError::BadOption {
            field: "interior_spacing_px",
            value: s,
            reason: "too fine: over 200000 interior vertices",
        });
    }
    // Centre the grid in the bounding box.
    let start = min + (size - DVec2::new(nx - 1.0, ny - 1.0) * s) / 2.0;
    let mut out = Vec::new();
    for j in 0..ny as usize {
        for i in 0..nx as usize {
            let p = start + DVec2::new(i as f64, j as f64) * s;
            if contains(contour, p) && distance_to_boundary(contour, p) >= 0.5 * s {
                out.push(p);
            }
        }
    }
    if out.len() > MAX_INTERIOR {
        return Err(WarpError::BadOption {
            field: "interior_spacing_px",
            value: s,
            reason: "too fine: over 200000 interior vertices",
        });
    }
    Ok(out)
}

/// The silhouette coverage of `mesh`'s frame (0–255 per texel), computed by the same
/// rasteriser as the textures'.
fn silhouette_coverage(mesh: &CanonicalMesh) -> Vec<u8> {
    let (w, h) = (mesh.frame.width as usize, mesh.frame.height as usize);
    let mut coverage = vec![0u8; w * h];
    let mut colour = vec![[0u8; 4]; w * h];
    Warper::new().rasterize(
        TRANSPARENT,
        &mesh.frame_vertices,
        &mesh.frame_vertices,
        &mesh.triangles,
        &mesh.boundary,
        &mut colour,
        (w, h),
        Edges::Separate(Some(&mut coverage)),
    );
    coverage
}

/// The texels a texture built on a frame of silhouette `coverage` can make non-zero: those
/// the silhouette covers and those the bleed fills, as maximal row-major runs.
fn texel_runs(coverage: &[u8], bleed: &BleedPlan) -> Vec<(usize, usize)> {
    let mut live: Vec<bool> = coverage.iter().map(|&c| c > 0).collect();
    for &t in bleed.targets() {
        live[t] = true;
    }
    let mut runs = Vec::new();
    let mut start = 0;
    for run in live.chunk_by(|a, b| a == b) {
        if run[0] {
            runs.push((start, start + run.len()));
        }
        start += run.len();
    }
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Vec<DVec2> {
        [
            (10.0, 10.0),
            (70.0, 10.0),
            (70.0, 30.0),
            (30.0, 30.0),
            (30.0, 70.0),
            (10.0, 70.0),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec()
    }

    #[test]
    fn a_frame_too_large_for_its_textures_is_refused_before_any_work() {
        // 5,000 px square at the default 2 texels a pixel: over 10⁸ texels.
        let square = [(0.0, 0.0), (5000.0, 0.0), (5000.0, 5000.0), (0.0, 5000.0)]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec();
        let err = CanonicalMesh::new(&square, MeshOptions::default()).unwrap_err();
        let WarpError::FrameTooLarge {
            width,
            height,
            limit,
        } = err
        else {
            panic!("{err:?}");
        };
        assert!(u64::from(width) * u64::from(height) > limit);
        assert_eq!(limit, MAX_FRAME_TEXELS);
        assert!(err.to_string().contains("texels"), "{err}");
        // The same square in tenths fits.
        let small: Vec<DVec2> = square.iter().map(|&p| p / 10.0).collect();
        assert!(CanonicalMesh::new(&small, MeshOptions::default()).is_ok());
    }

    fn total_area(mesh: &CanonicalMesh) -> f64 {
        let v = mesh.canonical_vertices();
        mesh.triangles()
            .iter()
            .map(|t| {
                let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
                (b - a).perp_dot(c - a) / 2.0
            })
            .sum()
    }

    #[test]
    fn contour_only_mesh_covers_the_polygon_exactly() {
        let one_texel = MeshOptions::default().with_texels_per_px(1);
        let mesh = CanonicalMesh::new(&l_shape(), one_texel).unwrap();
        assert_eq!(mesh.vertex_count(), 6);
        assert_eq!(mesh.triangles().len(), 4); // n - 2 for a simple polygon
        assert!((total_area(&mesh) - 2000.0).abs() < 1e-9);
        let frame = mesh.frame();
        assert_eq!(frame.origin_px(), DVec2::new(6.0, 6.0));
        assert_eq!(frame.dimensions(), (68, 68));
        assert_eq!(mesh.frame_vertices()[0], DVec2::new(4.0, 4.0));
    }

    #[test]
    fn interior_vertices_follow_the_contour_linearly() {
        let opts = MeshOptions::default().with_interior_spacing_px(8.0);
        let mesh = CanonicalMesh::new(&l_shape(), opts).unwrap();
        assert!(mesh.vertex_count() > 12, "{}", mesh.vertex_count());
        assert!((total_area(&mesh) - 2000.0).abs() < 1e-6);
        for t in mesh.triangles() {
            let v = mesh.canonical_vertices();
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            assert!((b - a).perp_dot(c - a) > 0.0);
        }
        // An affine map of the contour moves interior vertices by the same map (MVC reproduce
        // affine functions).
        let f = |p: DVec2| DVec2::new(2.0 * p.x - 0.5 * p.y + 3.0, 0.25 * p.x + 1.5 * p.y - 7.0);
        let moved: Vec<DVec2> = l_shape().into_iter().map(f).collect();
        let mut out = Vec::new();
        mesh.vertices_for(&moved, &mut out).unwrap();
        for (got, &orig) in out.iter().zip(mesh.canonical_vertices()) {
            assert!(got.distance(f(orig)) < 1e-9, "{got} vs {}", f(orig));
        }
        let w = mesh.interior_weights(0).unwrap();
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(mesh.interior_weights(mesh.vertex_count()).is_none());
    }

    /// Regression: runs of collinear contour points (a straight arm) once produced zero-area
    /// sliver triangles outside the polygon, kept by a floating-point centroid test, which
    /// folded as soon as the arm bent.
    #[test]
    fn collinear_runs_give_no_slivers() {
        let mut contour = Vec::new();
        for i in 0..10 {
            contour.push(DVec2::new(3.0 + 0.1 * f64::from(i) * 97.0, 5.0));
        }
        for i in 0..10 {
            contour.push(DVec2::new(3.0 + 0.1 * f64::from(10 - i) * 97.0, 35.0));
        }
        for opts in [
            MeshOptions::default(),
            MeshOptions::default().with_interior_spacing_px(7.0),
        ] {
            let mesh = CanonicalMesh::new(&contour, opts).unwrap();
            let m = mesh.vertex_count() - contour.len();
            assert_eq!(mesh.triangles().len(), contour.len() + 2 * m - 2);
            let v = mesh.canonical_vertices();
            for t in mesh.triangles() {
                let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
                assert!((b - a).perp_dot(c - a) > 1.0, "sliver {t:?}");
            }
            assert!((total_area(&mesh) - 97.0 * 0.9 * 30.0).abs() < 1e-6);
        }
    }

    /// The blend covers exactly the texels a texture can make non-zero: for an opaque image
    /// (whose covered and bled texels are all non-zero) the non-zero texels are the runs.
    #[test]
    fn texel_runs_are_the_nonzero_texels_of_a_texture() {
        let mut contour = l_shape();
        contour.iter_mut().for_each(|p| *p += DVec2::new(0.3, 0.55));
        let mesh = CanonicalMesh::new(
            &contour,
            MeshOptions::default().with_interior_spacing_px(7.0),
        )
        .unwrap();
        let white = crate::warp::PremulImage::from_pixels(90, 90, vec![[255; 4]; 90 * 90]).unwrap();
        let texture =
            crate::warp::CanonicalTexture::new(&mesh, &white, mesh.canonical_vertices()).unwrap();
        let mut in_runs = vec![false; texture.image().pixels().len()];
        for &(a, b) in mesh.texel_runs() {
            assert!(a < b);
            in_runs[a..b].fill(true);
        }
        for (i, (p, &inside)) in texture.image().pixels().iter().zip(&in_runs).enumerate() {
            assert_eq!(p[3] > 0, inside, "texel {i}: {p:?}");
        }
        // Sorted and disjoint.
        assert!(mesh.texel_runs().windows(2).all(|w| w[0].1 < w[1].0));
    }

    #[test]
    fn rejects_bad_contours() {
        let tri = [DVec2::ZERO, DVec2::X];
        assert_eq!(
            CanonicalMesh::new(&tri, MeshOptions::default()).unwrap_err(),
            WarpError::TooFewPoints { found: 2 }
        );
        let line = [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)];
        assert!(matches!(
            CanonicalMesh::new(&line, MeshOptions::default()),
            Err(WarpError::ZeroArea { .. })
        ));
        let mut nan = l_shape();
        nan[3].x = f64::NAN;
        assert!(matches!(
            CanonicalMesh::new(&nan, MeshOptions::default()),
            Err(WarpError::NonFinite {
                field: "contour",
                index: 3,
                ..
            })
        ));
        let mut crossing = l_shape();
        crossing.swap(1, 2);
        assert!(matches!(
            CanonicalMesh::new(&crossing, MeshOptions::default()),
            Err(WarpError::SelfIntersection { .. })
        ));
        for s in [0.0, -1.0, f64::NAN] {
            assert!(matches!(
                CanonicalMesh::new(
                    &l_shape(),
                    MeshOptions::default().with_interior_spacing_px(s)
                ),
                Err(WarpError::BadOption {
                    field: "interior_spacing_px",
                    ..
                })
            ));
        }
        let mesh = CanonicalMesh::new(&l_shape(), MeshOptions::default()).unwrap();
        let mut out = Vec::new();
        assert_eq!(
            mesh.vertices_for(&l_shape()[..5], &mut out),
            Err(WarpError::PointCount {
                field: "contour",
                expected: 6,
                found: 5
            })
        );
    }
}
