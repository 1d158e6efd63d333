//! [`Setup`]: one destination triangle prepared for rasterisation — exact fixed-point edge
//! functions, the row-by-row span walk, the 4 × 4 subsample test — and its dst → src map.

use glam::{DVec2, Vec4};

use super::sample::{Grid, Texel, sample_at};

/// Fixed-point subpixel resolution: coordinates are multiples of 1/256 px.
pub(crate) const SUB: i64 = 256;
/// Subsample offsets inside a pixel, in 1/256 px (a 4 × 4 grid at (k + 0.5) / 4).
pub(crate) const SUB_OFFSETS: [i64; 4] = [32, 96, 160, 224];

/// One destination triangle, set up for rasterisation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Setup {
    /// Snapped destination vertices (1/256 px), counter-clockwise in the y-down frame's math sense
    /// such that inside points have all three edge functions positive.
    pub(crate) p: [(i64, i64); 3],
    /// Per edge `(dx, dy, tie)`.
    pub(crate) e: [(i64, i64, i64); 3],
    /// dst → src affine map: `u = m[0] x + m[1] y + m[2]`, `v = m[3] x + m[4] y + m[5]`.
    pub(crate) m: [f64; 6],
}

/// Which bound an edge puts on the pixel columns of a row's centre span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    /// `x ≥ q + 1`.
    Left,
    /// `x ≤ -q - 1`.
    Right,
    /// Horizontal edge: the row is inside iff `q > 0`.
    Flat,
}

/// One edge's exact bound on the centre span, stepped from row to row without a division.
///
/// For a row with centre `yc`, the edge function at pixel column `x` is `-dy·SUB·x + m(yc)`;
/// it is positive for `x > -m/(-dy·SUB)` when `dy < 0` and for `x < m/(dy·SUB)` when `dy > 0`.
/// Both bounds are `⌊n / d⌋` with `n = -m`, `d = |dy|·SUB`; `n` drops by `dx·SUB` per row, so
/// the quotient and remainder step by fixed amounts (an exact integer DDA).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EdgeWalk {
    side: Side,
    /// `⌊n / d⌋` (`Left`, `Right`), or the edge function at the row centre (`Flat`).
    q: i64,
    /// `n mod d`.
    r: i64,
    d: i64,
    /// Per-row steps of `q` and `r`.
    dq: i64,
    dr: i64,
}

impl EdgeWalk {
    /// The walk of edge `(dx, dy, tie)` from `(ax, ay)`, at the row with centre `yc`.
    pub(crate) fn new((dx, dy, tie): (i64, i64, i64), (ax, ay): (i64, i64), yc: i64) -> Self {
        let m = -dy * (SUB / 2) + dx * (yc - ay) + dy * ax + tie;
        if dy == 0 {
            return Self {
                side: Side::Flat,
                q: m,
                r: 0,
                d: 1,
                dq: dx * SUB,
                dr: 0,
            };
        }
        let d = dy.abs() * SUB;
        let (n, step) = (-m, -dx * SUB);
        Self {
            side: if dy < 0 { Side::Left } else { Side::Right },
            q: n.div_euclid(d),
            r: n.rem_euclid(d),
            d,
            dq: step.div_euclid(d),
            dr: step.rem_euclid(d),
        }
    }

    /// Moves to the next row down.
    #[inline(always)]
    pub(crate) fn step(&mut self) {
        self.q += self.dq;
        self.r += self.dr;
        if self.r >= self.d {
            self.r -= self.d;
            self.q += 1;
        }
    }

    /// The inclusive range of pixel columns whose centre in the current row is inside all
    /// three edges (empty when `lo > hi`).
    #[inline(always)]
    pub(crate) fn span(walks: &[Self; 3]) -> (i64, i64) {
        let (mut lo, mut hi) = (i64::MIN, i64::MAX);
        for w in walks {
            match w.side {
                Side::Left => lo = lo.max(w.q + 1),
                Side::Right => hi = hi.min(-w.q - 1),
                Side::Flat if w.q <= 0 => return (1, 0),
                Side::Flat => {}
            }
        }
        (lo, hi)
    }
}

impl Setup {
    /// Whether the fixed-point point `(x, y)` is inside: the test that decides pixel centres
    /// (and [`EdgeWalk`] steps exactly).
    #[inline(always)]
    pub(crate) fn covers(&self, x: i64, y: i64) -> bool {
        self.e
            .iter()
            .zip(&self.p)
            .all(|(&(dx, dy, tie), &(ax, ay))| dx * (y - ay) - dy * (x - ax) + tie > 0)
    }

    /// Bit `4 j + i` set when subsample `(i, j)` of pixel `(x, row)` is inside
    /// (exact; the same test as for pixel centres).
    #[inline(always)]
    pub(crate) fn subsample_mask(&self, x: i64, row: i64) -> u16 {
        let (x0, y0) = (x * SUB, row * SUB);
        // Laid out so that the compiler evaluates a row of four subsamples per vector op.
        let mut inside = [true; 16];
        for ((dx, dy, tie), (ax, ay)) in self.e.into_iter().zip(self.p) {
            let base = dx * (y0 - ay) - dy * (x0 - ax) + tie;
            let across = SUB_OFFSETS.map(|ox| dy * ox);
            for (row, &oy) in inside.chunks_exact_mut(4).zip(&SUB_OFFSETS) {
                let row_base = base + dx * oy;
                for (v, &a) in row.iter_mut().zip(&across) {
                    *v &= row_base - a > 0;
                }
            }
        }
        inside
            .iter()
            .enumerate()
            .fold(0, |mask, (bit, &v)| mask | (u16::from(v) << bit))
    }

    /// The rows `row0..=row1` the triangle's vertical extent touches, clipped to `height`.
    pub(crate) fn rows(&self, height: usize) -> (i64, i64) {
        let ys = self.p.map(|p| p.1);
        let (ymin, ymax) = (ys[0].min(ys[1]).min(ys[2]), ys[0].max(ys[1]).max(ys[2]));
        (
            ymin.div_euclid(SUB).max(0),
            ymax.div_euclid(SUB).min(height as i64 - 1),
        )
    }

    /// The columns the triangle's horizontal extent touches (unclipped).
    pub(crate) fn columns(&self) -> (i64, i64) {
        let xs = self.p.map(|p| p.0);
        let (xmin, xmax) = (xs[0].min(xs[1]).min(xs[2]), xs[0].max(xs[1]).max(xs[2]));
        (xmin.div_euclid(SUB), xmax.div_euclid(SUB))
    }

    /// The source sample at destination point `(x, y)` (pixels).
    #[inline(always)]
    pub(crate) fn sample<T: Texel>(&self, sampler: Grid<'_, T>, x: f64, y: f64) -> Vec4 {
        let m = &self.m;
        sample_at(
            sampler,
            m[0] * x + m[1] * y + m[2],
            m[3] * x + m[4] * y + m[5],
        )
    }

    /// Reference for [`EdgeWalk`]: the inclusive range of pixel columns whose centre at
    /// fixed-point row `yc` is inside, by division.
    #[cfg(test)]
    fn centre_span(&self, yc: i64) -> (i64, i64) {
        let (mut lo, mut hi) = (i64::MIN, i64::MAX);
        for (&(dx, dy, tie), &(ax, ay)) in self.e.iter().zip(&self.p) {
            // E(X) = -dy * X + (dx * (yc - ay) + dy * ax) + tie > 0 with X = SUB * x + SUB / 2.
            let k = -dy * SUB;
            let m = -dy * (SUB / 2) + dx * (yc - ay) + dy * ax + tie;
            match k.cmp(&0) {
                std::cmp::Ordering::Greater => lo = lo.max((-m).div_euclid(k) + 1),
                std::cmp::Ordering::Less => {
                    let kk = -k;
                    // x < m / kk  ⇔  x ≤ ceil(m / kk) - 1
                    hi = hi.min(-((-m).div_euclid(kk)) - 1);
                }
                std::cmp::Ordering::Equal => {
                    if m <= 0 {
                        return (1, 0);
                    }
                }
            }
        }
        (lo, hi)
    }

    /// The inclusive range of pixel columns whose square meets the triangle in the pixel row
    /// band `[y0, y0 + SUB]` (fixed point). Conservative by construction of the float clipping.
    pub(crate) fn band_span(&self, y0: i64) -> (i64, i64) {
        let (yb0, yb1) = (y0 as f64, (y0 + SUB) as f64);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3 {
            let (ax, ay) = self.p[k];
            let (bx, by) = self.p[(k + 1) % 3];
            let (ax, ay, bx, by) = (ax as f64, ay as f64, bx as f64, by as f64);
            let (ylo, yhi) = (ay.min(by), ay.max(by));
            if yhi < yb0 || ylo > yb1 {
                continue;
            }
            if ay == by {
                lo = lo.min(ax.min(bx));
                hi = hi.max(ax.max(bx));
                continue;
            }
            for yc in [ylo.max(yb0), yhi.min(yb1)] {
                let x = ax + (yc - ay) * (bx - ax) / (by - ay);
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        if lo > hi {
            return (1, 0);
        }
        // Conservative floor of lo / SUB: the truncated value, minus one (one extra column is
        // harmless, the subsample tests are exact); hi's column likewise plus one.
        let (lo, hi) = (lo as i64, hi as i64);
        (
            lo.div_euclid(SUB) - i64::from(lo % SUB == 0),
            hi.div_euclid(SUB),
        )
    }
}

pub(crate) fn snap(p: DVec2) -> (i64, i64) {
    // `f64::round` (half away from zero) without the libm call: the fraction left by
    // truncation is exact.
    let round = |v: f64| {
        let t = v * SUB as f64;
        let i = t as i64;
        let f = t - i as f64;
        i + i64::from(f >= 0.5) - i64::from(f <= -0.5)
    };
    (round(p.x), round(p.y))
}

/// Builds the edge functions and the dst → src affine map of a positively oriented triangle.
pub(crate) fn setup(p: [(i64, i64); 3], q: [DVec2; 3]) -> Option<Setup> {
    let e = [0, 1, 2].map(|k| {
        let (ax, ay) = p[k];
        let (bx, by) = p[(k + 1) % 3];
        let (dx, dy) = (bx - ax, by - ay);
        let tie = i64::from(dy < 0 || (dy == 0 && dx > 0));
        (dx, dy, tie)
    });
    let f = |v: (i64, i64)| DVec2::new(v.0 as f64 / SUB as f64, v.1 as f64 / SUB as f64);
    let (p0, p1, p2) = (f(p[0]), f(p[1]), f(p[2]));
    let (d1, d2) = (p1 - p0, p2 - p0);
    let det = d1.perp_dot(d2);
    if det == 0.0 {
        return None;
    }
    let (s1, s2) = (q[1] - q[0], q[2] - q[0]);
    // [s1 s2] · inverse([d1 d2]); inverse([a b; c d]) = [d -b; -c a] / det, columns d1, d2.
    let inv = [d2.y / det, -d2.x / det, -d1.y / det, d1.x / det];
    let a = s1.x * inv[0] + s2.x * inv[2];
    let b = s1.x * inv[1] + s2.x * inv[3];
    let c = s1.y * inv[0] + s2.y * inv[2];
    let d = s1.y * inv[1] + s2.y * inv[3];
    let m = [
        a,
        b,
        q[0].x - a * p0.x - b * p0.y,
        c,
        d,
        q[0].y - c * p0.x - d * p0.y,
    ];
    Some(Setup { p, e, m })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The division-free row walk gives exactly the spans of the per-row division, for
    /// random triangles of all orientations, including horizontal and vertical edges.
    #[test]
    fn edge_walks_match_the_divisions() {
        let mut seed = 0x9e37_79b9_u64;
        let mut rnd = |n: i64| {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((seed >> 33) % n as u64) as i64
        };
        let mut checked = 0;
        for case in 0..2000 {
            // Coarse coordinates now and then, so edges are often axis-aligned.
            let scale = if case % 3 == 0 { 128 } else { 1 };
            let mut p = [0; 3].map(|_| {
                let x = rnd(40 * SUB / scale) * scale - 5 * SUB;
                (x, rnd(40 * SUB / scale) * scale - 5 * SUB)
            });
            let area =
                (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
            if area == 0 {
                continue;
            }
            if area < 0 {
                p.swap(1, 2);
            }
            let f = |v: (i64, i64)| DVec2::new(v.0 as f64, v.1 as f64);
            let Some(s) = setup(p, p.map(f)) else {
                continue;
            };
            let (row0, row1) = s.rows(30);
            if row0 > row1 {
                continue;
            }
            let mut walks = [0, 1, 2].map(|k| EdgeWalk::new(s.e[k], s.p[k], row0 * SUB + SUB / 2));
            for row in row0..=row1 {
                let (lo, hi) = EdgeWalk::span(&walks);
                let (want_lo, want_hi) = s.centre_span(row * SUB + SUB / 2);
                if want_lo <= want_hi {
                    assert_eq!((lo, hi), (want_lo, want_hi), "triangle {p:?}, row {row}");
                    checked += 1;
                } else {
                    assert!(lo > hi, "triangle {p:?}, row {row}: {lo}..={hi}");
                }
                walks.iter_mut().for_each(EdgeWalk::step);
            }
        }
        assert!(checked > 5000, "{checked}");
    }

    #[test]
    fn snapping_rounds_half_away_from_zero() {
        for v in [
            0.0f64,
            1.0 / 512.0,
            -1.0 / 512.0,
            0.3,
            -0.3,
            1e6,
            -1e6,
            0.49999999999999994 / 256.0,
        ] {
            let want = (v * 256.0).round() as i64;
            assert_eq!(snap(DVec2::new(v, -v)), (want, -want), "{v}");
        }
    }

    /// The subsample mask agrees with the edge functions evaluated one by one.
    #[test]
    fn subsample_mask_matches_pointwise_tests() {
        let p = [
            (3 * SUB + 17, 2 * SUB + 5),
            (9 * SUB + 101, 4 * SUB),
            (5 * SUB, 8 * SUB + 77),
        ];
        let f = |v: (i64, i64)| DVec2::new(v.0 as f64, v.1 as f64);
        let s = setup(p, p.map(f)).unwrap();
        let inside = |x: i64, y: i64| {
            s.e.iter()
                .zip(&s.p)
                .all(|(&(dx, dy, tie), &(ax, ay))| dx * (y - ay) - dy * (x - ax) + tie > 0)
        };
        let mut partial = 0;
        for row in 0..10 {
            for x in 0..11 {
                let mask = s.subsample_mask(x, row);
                for (j, &oy) in SUB_OFFSETS.iter().enumerate() {
                    for (i, &ox) in SUB_OFFSETS.iter().enumerate() {
                        let want = inside(x * SUB + ox, row * SUB + oy);
                        assert_eq!(mask & (1 << (4 * j + i)) != 0, want, "({x}, {row}) {i} {j}");
                    }
                }
                partial += usize::from(mask != 0 && mask != u16::MAX);
            }
        }
        assert!(partial > 10);
    }
}
