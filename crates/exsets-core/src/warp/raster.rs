//! [`Warper`]: the piecewise-affine triangle rasteriser behind every warp.
//!
//! See [`Warper`] for the conventions.

use glam::{DVec2, Vec4};
use pulp::{Arch, Simd, WithSimd};

use super::check::{boundary_edges, check_points, check_triangles};
use super::sample::{Grid, Kernel, Portable, Texel, sample_span, to_fixed};
use super::triangle::{EdgeWalk, SUB, SUB_OFFSETS, Setup, setup, snap};
use super::{PremulImage, WarpError, WarpStats};

mod boundary;

/// What to do with the silhouette coverage of boundary pixels.
pub(crate) enum Edges<'a> {
    /// Multiply colour by coverage (antialiased output).
    Antialias,
    /// Write colour unattenuated and, where a per-pixel buffer is given, the coverage (0–255)
    /// into it. Coverage depends on the destination vertices alone, so a caller that has it
    /// already passes none.
    Separate(Option<&'a mut [u8]>),
}

#[derive(Debug, Clone, Copy)]
/// A boundary pixel: which drawn triangle (index into `Warper::setups`) covers its centre
/// and each of its 16 subsamples; where folded triangles overlap, the last one drawn.
struct Slot {
    pixel: usize,
    /// [`NO_TRIANGLE`] when no triangle covers the centre.
    centre: u32,
    /// Bit `4 j + i` set when subsample `(i, j)` is covered.
    covered: u16,
    subsamples: [u32; 16],
}

const NO_TRIANGLE: u32 = u32::MAX;

/// A piecewise-affine triangle warp, with reusable scratch: once warm, warping allocates
/// nothing (see [`Self::warp_into`]).
///
/// Conventions:
/// * Pixel `(x, y)` covers `[x, x + 1) × [y, y + 1)`; its centre is `(x + 0.5, y + 0.5)`.
///   Source and destination vertices are in the same pixel units.
/// * Destination vertices are snapped to 1/256 px and every inside test is exact integer
///   arithmetic, with a tie-breaking rule equivalent to the usual top-left rule (a point on an
///   edge belongs to the triangle that contains it after an infinitesimal shift by
///   `(ε, ε²)`). Triangles that share an edge therefore partition the plane exactly: no pixel
///   centre along a shared edge is drawn twice and none is missed.
/// * A pixel whose centre is inside a triangle takes the bilinear source sample at the point the
///   triangle's affine map sends its centre to. Source texels outside the source image read as
///   transparent.
/// * Pixels crossed by a *boundary* edge (an edge used by exactly one triangle: the silhouette)
///   are supersampled on a regular 4 × 4 grid: their colour is the centre sample (or, when the
///   centre is outside the mesh, the mean of the covered subsamples) times the covered fraction.
///   Where folded triangles overlap, every sample (centre or subsample) takes the triangle
///   drawn last.
/// * Source coordinates are stepped along each row in fixed point (2⁻³² texel) and the colour
///   is interpolated in `f32`; the result is within one level per channel of the same warp
///   computed in `f64` (`tests/warp_reference.rs`).
#[derive(Debug, Clone, Default)]
pub struct Warper {
    /// Per output pixel: 0, or 1 + the index of its boundary slot. All zero between calls.
    mask: Vec<u32>,
    slots: Vec<Slot>,
    /// Runs of consecutive boundary pixels `(x0, x1)` inclusive, sorted by row then x.
    runs: Vec<(i64, i64)>,
    /// Per output row `r`, its runs are `runs[row_runs[r]..row_runs[r + 1]]`.
    row_runs: Vec<u32>,
    /// Scratch for sorting boundary pixel indices.
    sorted: Vec<usize>,
    /// Scratch: the row of each run.
    edges_scratch_rows: Vec<i64>,
    edges: Vec<(u32, u32)>,
    boundary: Vec<[u32; 2]>,
    /// The drawn triangles of the current call, set up.
    setups: Vec<Setup>,
    #[cfg(test)]
    pub(crate) hits: Vec<u16>,
}

impl Warper {
    /// Empty scratch; buffers grow on first use.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Warps `src` piecewise-affinely into `out`: each triangle of `triangles` maps from its
    /// corners in `src_vertices` (pixels of `src`) to its corners in `dst_vertices` (pixels of
    /// `out`). `out` is cleared to transparent first. Conventions are in the [`Warper`] docs
    /// (pixel centres at `(x + 0.5, y + 0.5)`, exact shared edges, 4 × 4 supersampled
    /// silhouette); folded and degenerate triangles are counted in the returned [`WarpStats`].
    ///
    /// Allocation-free once warm: after a call at the same output size with as many triangles,
    /// nothing is allocated unless the destination silhouette is longer (in `|Δx| + |Δy|`
    /// over its edges) than in every call before, which grows the boundary scratch.
    ///
    /// # Errors
    /// [`WarpError::PointCount`] when the vertex lists differ in length,
    /// [`WarpError::NonFinite`] / [`WarpError::OutOfRange`] for a bad vertex,
    /// [`WarpError::BadTriangle`] for an index past the vertex lists.
    pub fn warp_into(
        &mut self,
        src: &PremulImage,
        src_vertices: &[DVec2],
        dst_vertices: &[DVec2],
        triangles: &[[u32; 3]],
        out: &mut PremulImage,
    ) -> Result<WarpStats, WarpError> {
        check_points("src_vertices", src_vertices, src_vertices.len())?;
        check_points("dst_vertices", dst_vertices, src_vertices.len())?;
        check_triangles(triangles, src_vertices.len())?;
        let mut boundary = std::mem::take(&mut self.boundary);
        boundary_edges(triangles, &mut self.edges, &mut boundary);
        out.clear();
        let (w, h) = out.dimensions();
        let stats = self.rasterize(
            Grid::from(src),
            src_vertices,
            dst_vertices,
            triangles,
            &boundary,
            out.pixels_mut(),
            (w as usize, h as usize),
            Edges::Antialias,
        );
        self.boundary = boundary;
        Ok(stats)
    }

    /// The rasteriser. Inputs are validated by the caller; `out` must already hold the
    /// background (pixels outside the mesh are not touched).
    ///
    /// Compiled for the widest instruction set `pulp` finds at run time (the per-pixel
    /// conversions vectorise); the arithmetic is the same on every instruction set.
    #[expect(
        clippy::too_many_arguments,
        reason = "internal entry point shared by three callers"
    )]
    pub(crate) fn rasterize<T: Texel>(
        &mut self,
        sampler: Grid<'_, T>,
        src: &[DVec2],
        dst: &[DVec2],
        triangles: &[[u32; 3]],
        boundary: &[[u32; 2]],
        out: &mut [[u8; 4]],
        size: (usize, usize),
        edges: Edges<'_>,
    ) -> WarpStats {
        let op = Rasterize {
            warper: self,
            sampler,
            src,
            dst,
            triangles,
            boundary,
            out,
            size,
            edges,
        };
        Arch::new().dispatch(op)
    }

    #[expect(
        clippy::too_many_arguments,
        reason = "the arguments of `rasterize`, unpacked"
    )]
    #[inline(always)]
    fn rasterize_inlined<T: Texel, K: Kernel>(
        &mut self,
        sampler: Grid<'_, T>,
        src: &[DVec2],
        dst: &[DVec2],
        triangles: &[[u32; 3]],
        boundary: &[[u32; 2]],
        out: &mut [[u8; 4]],
        (width, height): (usize, usize),
        mut edges: Edges<'_>,
        kernel: K,
    ) -> WarpStats {
        debug_assert_eq!(out.len(), width * height);
        let mut stats = WarpStats::default();
        if self.mask.len() != width * height {
            self.mask.clear();
            self.mask.resize(width * height, 0);
        }
        #[cfg(test)]
        {
            self.hits.clear();
            self.hits.resize(width * height, 0);
        }
        self.slots.clear();
        self.setups.clear();
        self.mark_boundary(dst, boundary, width, height);
        self.build_runs(width, height);
        stats.boundary_pixels = self.slots.len();

        for t in triangles {
            let idx = [t[0] as usize, t[1] as usize, t[2] as usize];
            let mut p = idx.map(|i| snap(dst[i]));
            let mut q = idx.map(|i| src[i]);
            let area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
            if area == 0 {
                stats.degenerate += 1;
                continue;
            }
            let src_area = (q[1] - q[0]).perp_dot(q[2] - q[0]);
            if src_area * area as f64 <= 0.0 {
                stats.folded += 1;
            }
            if area < 0 {
                p.swap(1, 2);
                q.swap(1, 2);
            }
            let Some(setup) = setup(p, q) else {
                stats.degenerate += 1;
                continue;
            };
            stats.triangles_drawn += 1;
            self.setups.push(setup);
        }

        // Pixel centres first: interior spans, and the centre colour of boundary pixels.
        // Triangles are drawn in order, so where folded ones overlap the last one wins.
        let setups = std::mem::take(&mut self.setups);
        for s in &setups {
            let cov = match &mut edges {
                Edges::Antialias => None,
                Edges::Separate(cov) => cov.as_deref_mut(),
            };
            stats.interior_pixels +=
                self.draw_centres(s, sampler, out, cov, (width, height), kernel);
        }
        // Then which triangle covers each sample of the boundary pixels.
        for (t, s) in setups.iter().enumerate() {
            self.find_samples(t as u32, s, (width, height));
        }

        // Shade the boundary pixels and restore the all-zero mask.
        for slot in &self.slots {
            let count = slot.covered.count_ones();
            let coverage = count as f32 / 16.0;
            let (x, row) = ((slot.pixel % width) as i64, (slot.pixel / width) as i64);
            let colour = if let Some(s) = setups.get(slot.centre as usize) {
                s.sample(sampler, x as f64 + 0.5, row as f64 + 0.5)
            } else if count > 0 {
                let mut sum = Vec4::ZERO;
                let mut bits = slot.covered;
                while bits != 0 {
                    let b = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if let Some(s) = setups.get(slot.subsamples[b] as usize) {
                        let (sx, sy) =
                            (x * SUB + SUB_OFFSETS[b % 4], row * SUB + SUB_OFFSETS[b / 4]);
                        sum += s.sample(sampler, sx as f64 / SUB as f64, sy as f64 / SUB as f64);
                    }
                }
                sum / count as f32
            } else {
                Vec4::ZERO
            };
            match &mut edges {
                Edges::Antialias => out[slot.pixel] = kernel.pack(colour * coverage),
                Edges::Separate(cov) => {
                    out[slot.pixel] = if count > 0 {
                        kernel.pack(colour)
                    } else {
                        [0; 4]
                    };
                    if let Some(cov) = cov {
                        cov[slot.pixel] = (coverage * 255.0 + 0.5) as u8;
                    }
                }
            }
            self.mask[slot.pixel] = 0;
        }
        self.setups = setups;
        stats
    }

    /// Draws the pixels whose centre is inside the triangle; returns how many.
    #[inline(always)]
    fn draw_centres<T: Texel, K: Kernel>(
        &mut self,
        s: &Setup,
        sampler: Grid<'_, T>,
        out: &mut [[u8; 4]],
        mut cov: Option<&mut [u8]>,
        (width, height): (usize, usize),
        kernel: K,
    ) -> usize {
        let (row0, row1) = s.rows(height);
        let mut drawn = 0;
        if row0 > row1 {
            return drawn;
        }
        let mut walks = [0, 1, 2].map(|k| EdgeWalk::new(s.e[k], s.p[k], row0 * SUB + SUB / 2));
        let m = &s.m;
        // Fixed-point source coordinates (offset by half a texel, see `sample`) of pixel
        // centres: `origin + x · step + row · down`, in exact integer steps, where no value
        // over the output can overflow; otherwise per span from the map.
        let [origin, step, down] = [
            (
                m[2] + 0.5 * (m[0] + m[1]) - 0.5,
                m[5] + 0.5 * (m[3] + m[4]) - 0.5,
            ),
            (m[0], m[3]),
            (m[1], m[4]),
        ];
        let reach =
            |o: f64, a: f64, b: f64| o.abs() + a.abs() * width as f64 + b.abs() * height as f64;
        let stepped = reach(origin.0, step.0, down.0).max(reach(origin.1, step.1, down.1)) < 1e9;
        let fixed = |p: (f64, f64)| (to_fixed(p.0), to_fixed(p.1));
        let (origin, step, down) = (fixed(origin), fixed(step), fixed(down));
        let steps = kernel.steps(step.0, step.1);
        for row in row0..=row1 {
            let (lo, hi) = EdgeWalk::span(&walks);
            walks.iter_mut().for_each(EdgeWalk::step);
            let (c0, c1) = (lo.max(0), hi.min(width as i64 - 1));
            if c0 > c1 {
                continue;
            }
            let yf = row as f64 + 0.5;
            let start = if stepped {
                (
                    origin.0 + c0 * step.0 + row * down.0,
                    origin.1 + c0 * step.1 + row * down.1,
                )
            } else {
                let xf = c0 as f64 + 0.5;
                fixed((
                    m[0] * xf + m[1] * yf + m[2] - 0.5,
                    m[3] * xf + m[4] * yf + m[5] - 0.5,
                ))
            };
            let line = row as usize * width;
            let pixels = line + c0 as usize..=line + c1 as usize;
            sample_span(
                sampler,
                start,
                step,
                steps,
                &mut out[pixels.clone()],
                kernel,
            );
            if let Some(cov) = cov.as_deref_mut() {
                cov[pixels].fill(255);
            }
            #[cfg(test)]
            for x in c0..=c1 {
                self.hits[line + x as usize] += 1;
            }
            drawn += (c1 - c0 + 1) as usize;
        }
        drawn
    }
}

/// [`Warper::rasterize`]'s arguments, for `pulp`'s dispatch.
struct Rasterize<'a, 'e, T> {
    warper: &'a mut Warper,
    sampler: Grid<'a, T>,
    src: &'a [DVec2],
    dst: &'a [DVec2],
    triangles: &'a [[u32; 3]],
    boundary: &'a [[u32; 2]],
    out: &'a mut [[u8; 4]],
    size: (usize, usize),
    edges: Edges<'e>,
}

impl<T: Texel> Rasterize<'_, '_, T> {
    #[inline(always)]
    fn run(self, kernel: impl Kernel) -> WarpStats {
        self.warper.rasterize_inlined(
            self.sampler,
            self.src,
            self.dst,
            self.triangles,
            self.boundary,
            self.out,
            self.size,
            self.edges,
            kernel,
        )
    }
}

impl<T: Texel> WithSimd for Rasterize<'_, '_, T> {
    type Output = WarpStats;

    #[inline(always)]
    fn with_simd<V: Simd>(self, _simd: V) -> WarpStats {
        // The x86 kernel where AVX2 is there (so in the AVX2 build of this function).
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            return self.run(v3);
        }
        self.run(Portable)
    }
}

/// Allocating convenience for [`Warper::warp_into`]: warps `src` into a new transparent image
/// of `size = (width, height)`.
///
/// # Errors
/// As [`Warper::warp_into`], plus [`WarpError::EmptyImage`] for a zero `size`.
pub fn warp(
    src: &PremulImage,
    src_vertices: &[DVec2],
    dst_vertices: &[DVec2],
    triangles: &[[u32; 3]],
    size: (u32, u32),
) -> Result<(PremulImage, WarpStats), WarpError> {
    let mut out = PremulImage::new(size.0, size.1)?;
    let stats = Warper::new().warp_into(src, src_vertices, dst_vertices, triangles, &mut out)?;
    Ok((out, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `n × n` quad grid over `[x0, x1] × [y0, y1]` with interior vertices jittered by a fixed
    /// LCG, split into triangles along alternating diagonals.
    fn jittered_grid(n: usize, x0: f64, y0: f64, x1: f64, y1: f64) -> (Vec<DVec2>, Vec<[u32; 3]>) {
        let mut seed = 0x2545_f491_u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (sx, sy) = ((x1 - x0) / n as f64, (y1 - y0) / n as f64);
        let mut v = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let mut p = DVec2::new(x0 + i as f64 * sx, y0 + j as f64 * sy);
                if i > 0 && i < n && j > 0 && j < n {
                    p += DVec2::new(rnd() * 0.6 * sx, rnd() * 0.6 * sy);
                }
                v.push(p);
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    t.push([a, b, c]);
                    t.push([a, c, d]);
                } else {
                    t.push([a, b, d]);
                    t.push([b, c, d]);
                }
            }
        }
        (v, t)
    }

    /// The portable kernel and the dispatched one (the x86 one on AVX2 machines) draw the
    /// same bytes, silhouette included, for a sheared warp of a patterned image.
    #[test]
    fn portable_and_dispatched_kernels_agree() {
        let (v, t) = jittered_grid(9, 2.3, 1.7, 45.9, 40.2);
        let px: Vec<[u8; 4]> = (0..48 * 44)
            .map(|i| {
                let a = (i * 53 % 190 + 60) as u8;
                [a / 2, a / 3, a, a]
            })
            .collect();
        let src = PremulImage::from_pixels(48, 44, px).unwrap();
        let dst: Vec<DVec2> = v
            .iter()
            .map(|p| DVec2::new(p.x * 0.83 + p.y * 0.21 + 1.3, p.y * 1.07 - p.x * 0.1 + 3.1))
            .collect();
        let mut boundary = Vec::new();
        boundary_edges(&t, &mut Vec::new(), &mut boundary);
        let draw = |portable: bool| {
            let mut out = vec![[0u8; 4]; 64 * 60];
            let mut warper = Warper::new();
            let op = Rasterize {
                warper: &mut warper,
                sampler: Grid::from(&src),
                src: &v,
                dst: &dst,
                triangles: &t,
                boundary: &boundary,
                out: &mut out,
                size: (64, 60),
                edges: Edges::Antialias,
            };
            let stats = if portable {
                op.run(Portable)
            } else {
                Arch::new().dispatch(op)
            };
            (out, stats)
        };
        let (a, stats) = draw(true);
        let (b, _) = draw(false);
        assert!(stats.interior_pixels > 1000 && stats.boundary_pixels > 50);
        assert_eq!(a, b);
    }

    #[test]
    fn shared_edges_cover_every_centre_exactly_once() {
        let (v, t) = jittered_grid(12, 3.3, 2.7, 57.9, 61.2);
        let src = PremulImage::from_pixels(64, 64, vec![[10, 20, 30, 255]; 64 * 64]).unwrap();
        let mut out = PremulImage::new(64, 64).unwrap();
        let mut warper = Warper::new();
        // Identity, then a shear: both must tile exactly.
        let sheared: Vec<DVec2> = v
            .iter()
            .map(|p| DVec2::new(p.x * 0.7 + p.y * 0.2, p.y * 0.9))
            .collect();
        for dst in [&v, &sheared] {
            let stats = warper.warp_into(&src, &v, dst, &t, &mut out).unwrap();
            assert_eq!(stats.folded, 0);
            assert!(
                warper.hits.iter().all(|&h| h <= 1),
                "a pixel was drawn twice"
            );
            let drawn = warper.hits.iter().filter(|&&h| h == 1).count();
            assert_eq!(drawn, stats.interior_pixels);
            // Every centre strictly inside the outer boundary is drawn.
            let outer = [dst[0], dst[12], dst[12 * 13 + 12], dst[12 * 13]];
            for y in 0..64 {
                for x in 0..64 {
                    let c = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                    let dist = (0..4)
                        .map(|k| {
                            let e = outer[(k + 1) % 4] - outer[k];
                            e.perp_dot(c - outer[k]) / e.length()
                        })
                        .fold(f64::INFINITY, f64::min);
                    if dist > 1e-6 {
                        assert_eq!(warper.hits[y * 64 + x], 1, "centre ({x}, {y}) missed");
                    }
                    if dist > 0.75 {
                        // The pixel square is inside: no antialiasing, full colour.
                        assert_eq!(out.get(x as u32, y as u32), Some([10, 20, 30, 255]));
                    }
                }
            }
        }
    }

    #[test]
    fn centres_on_shared_vertices_and_edges_are_drawn_once() {
        // A fan of 8 triangles around a vertex exactly on a pixel centre, with edges through
        // pixel centres along both axes and diagonals.
        let c = DVec2::new(8.5, 8.5);
        let ring: Vec<DVec2> = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                c + DVec2::new(a.cos(), a.sin()) * 6.0 * if k % 2 == 0 { 1.0 } else { 2f64.sqrt() }
            })
            .collect();
        let mut v = vec![c];
        v.extend(&ring);
        let t: Vec<[u32; 3]> = (0..8).map(|k| [0, 1 + k, 1 + (k + 1) % 8]).collect();
        let src = PremulImage::from_pixels(18, 18, vec![[255; 4]; 18 * 18]).unwrap();
        let mut out = PremulImage::new(18, 18).unwrap();
        let mut warper = Warper::new();
        warper.warp_into(&src, &v, &v, &t, &mut out).unwrap();
        assert!(warper.hits.iter().all(|&h| h <= 1));
        assert_eq!(warper.hits[8 * 18 + 8], 1);
        for k in 1..6 {
            assert_eq!(warper.hits[8 * 18 + 8 + k], 1);
            assert_eq!(warper.hits[(8 + k) * 18 + 8 + k], 1);
        }
    }
}
