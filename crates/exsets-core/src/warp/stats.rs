//! [`WarpStats`]: what one warp drew.

/// Counts from one warp (or synthesis) call.
///
/// A destination triangle is *folded* when its orientation is the opposite of its source
/// triangle's: the shape has turned part of the mesh inside out. Folded triangles are still
/// drawn (their pixels overwrite whatever an earlier triangle drew there), so a fold shows up as
/// a visible overlap rather than a hole. *Degenerate* destination triangles (zero area after
/// snapping to 1/256 px) cover no pixel centre and are skipped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct WarpStats {
    /// Triangles rasterised (folded ones included).
    pub triangles_drawn: usize,
    /// Triangles whose destination orientation is opposite to their source orientation.
    pub folded: usize,
    /// Triangles with zero destination area, skipped.
    pub degenerate: usize,
    /// Pixel-centre samples written (one per pixel whose centre lies in a destination triangle;
    /// more than one per pixel only where triangles fold over each other).
    pub interior_pixels: usize,
    /// Pixels crossed by the mesh boundary, shaded by 4 × 4 supersampling.
    pub boundary_pixels: usize,
}

impl std::ops::AddAssign for WarpStats {
    /// Counts of two warps together (the parts of one figure).
    fn add_assign(&mut self, other: Self) {
        self.triangles_drawn += other.triangles_drawn;
        self.folded += other.folded;
        self.degenerate += other.degenerate;
        self.interior_pixels += other.interior_pixels;
        self.boundary_pixels += other.boundary_pixels;
    }
}
