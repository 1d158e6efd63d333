//! [`ParamPlane`]: the parameter plane a figure of its own is explored on — the examples'
//! bounds per coordinate, the slice through the coordinates after the first two, and the sets'
//! regions cut by that slice.

use exsets_core::{
    ExampleSeq,
    region::{Region, SupportRegion},
};
use glam::DVec2;

/// Cells per side of the grid on which a region that is not made of tetrahedra (a convex hull
/// above 2-D, any region above 3-D) is sampled for its section.
const SECTION_GRID: usize = 32;

/// Share of each coordinate's range added on both sides of the examples' bounds.
const PADDING: f64 = 0.05;

/// The parameter space of a figure that is not armsim's arm, as the viewer shows it: the
/// first two coordinates span the plane, the others are fixed by the slice.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamPlane {
    /// Per coordinate, the examples' smallest and largest value (a range without extent is
    /// widened by one unit each side).
    bounds: Vec<[f64; 2]>,
}

impl ParamPlane {
    /// The plane over `examples`' parameters (of dimension ≥ 2).
    #[must_use]
    pub fn of(examples: &ExampleSeq) -> Self {
        let bounds = (0..examples.param_dim())
            .map(|k| {
                let (lo, hi) = examples
                    .examples()
                    .iter()
                    .map(|e| e.param[k])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    });
                if hi > lo {
                    [lo, hi]
                } else {
                    [lo - 1.0, lo + 1.0]
                }
            })
            .collect();
        Self { bounds }
    }

    /// The parameter's dimension.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.bounds.len()
    }

    /// The examples' smallest and largest value of coordinate `k`.
    #[must_use]
    pub fn bounds(&self, k: usize) -> Option<[f64; 2]> {
        self.bounds.get(k).copied()
    }

    /// The range the view shows of coordinate `k`: its bounds and a margin of
    /// 5 % of the range each side.
    #[must_use]
    pub fn shown(&self, k: usize) -> Option<[f64; 2]> {
        self.bounds(k).map(|[lo, hi]| {
            let pad = (hi - lo) * PADDING;
            [lo - pad, hi + pad]
        })
    }

    /// Whether the plane point `p` lies in the shown range of the first two coordinates.
    #[must_use]
    pub fn shows(&self, p: DVec2) -> bool {
        let within =
            |k: usize, v: f64| self.shown(k).is_some_and(|[lo, hi]| (lo..=hi).contains(&v));
        within(0, p.x) && within(1, p.y)
    }
}

/// The triangles, in plane coordinates, of `region` cut by the slice that fixes the
/// coordinates after the first two at `slice` (`region` of dimension `2 + slice.len()`).
///
/// A 3-D support region made of tetrahedra is cut exactly (each tetrahedron's section is a
/// triangle or a quadrilateral); any other region is sampled on a grid over the plane's shown
/// range, each cell whose centre it contains kept whole.
#[must_use]
pub(crate) fn section(region: &Region, plane: &ParamPlane, slice: &[f64]) -> Vec<[DVec2; 3]> {
    match region {
        Region::Support(s) => support_section(s, plane, slice),
        _ => sampled_section(|q| region.contains(q), plane, slice),
    }
}

/// [`section`] of a support region (a set's region or its margin).
#[must_use]
pub(crate) fn support_section(
    s: &SupportRegion,
    plane: &ParamPlane,
    slice: &[f64],
) -> Vec<[DVec2; 3]> {
    match slice {
        [z] if s.dim() == 3 && !s.tetrahedra().is_empty() => tetrahedra_section(s, *z),
        _ => sampled_section(|q| s.contains(q), plane, slice),
    }
}

/// The section at third coordinate `z` of a 3-D support region's tetrahedra.
fn tetrahedra_section(s: &SupportRegion, z: f64) -> Vec<[DVec2; 3]> {
    let mut out = Vec::new();
    let mut corners = Vec::with_capacity(4);
    for tet in s.tetrahedra() {
        let Some(p) = tet
            .iter()
            .map(|&i| s.point(i).map(|p| [p[0], p[1], p[2] - z]))
            .collect::<Option<Vec<[f64; 3]>>>()
        else {
            continue;
        };
        corners.clear();
        for a in 0..4 {
            for b in a + 1..4 {
                let (pa, pb) = (p[a], p[b]);
                if (pa[2] < 0.0) != (pb[2] < 0.0) {
                    let t = pa[2] / (pa[2] - pb[2]);
                    corners.push(DVec2::new(
                        pa[0] + t * (pb[0] - pa[0]),
                        pa[1] + t * (pb[1] - pa[1]),
                    ));
                }
            }
        }
        if corners.len() < 3 {
            continue;
        }
        // The section is convex: order its corners around their centroid and fan it.
        let centre = corners.iter().sum::<DVec2>() / corners.len() as f64;
        corners.sort_by(|a, b| {
            let angle = |p: &DVec2| (*p - centre).to_angle();
            angle(a).total_cmp(&angle(b))
        });
        for k in 1..corners.len() - 1 {
            out.push([corners[0], corners[k], corners[k + 1]]);
        }
    }
    out
}

/// [`section`] of a region answered by `contains`, sampled on the plane's grid.
fn sampled_section(
    contains: impl Fn(&[f64]) -> bool,
    plane: &ParamPlane,
    slice: &[f64],
) -> Vec<[DVec2; 3]> {
    let (Some([x0, x1]), Some([y0, y1])) = (plane.shown(0), plane.shown(1)) else {
        return Vec::new();
    };
    let cell = DVec2::new(x1 - x0, y1 - y0) / SECTION_GRID as f64;
    let mut q: Vec<f64> = [0.0, 0.0].iter().chain(slice).copied().collect();
    let mut out = Vec::new();
    for j in 0..SECTION_GRID {
        for i in 0..SECTION_GRID {
            let min = DVec2::new(x0, y0) + cell * DVec2::new(i as f64, j as f64);
            let centre = min + cell / 2.0;
            q[0] = centre.x;
            q[1] = centre.y;
            if contains(&q) {
                let max = min + cell;
                let (a, b, c, d) = (min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y));
                out.push([a, b, c]);
                out.push([a, c, d]);
            }
        }
    }
    out
}

/// About five round steps (1, 2 or 5 times a power of ten) across `[lo, hi]`: the ticks of an
/// axis, and the decimals their labels need.
#[must_use]
pub(crate) fn ticks(lo: f64, hi: f64) -> (Vec<f64>, usize) {
    let range = hi - lo;
    if !range.is_finite() || range <= 0.0 {
        return (Vec::new(), 0);
    }
    let raw = range / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * power);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    (ticks, decimals)
}

#[cfg(test)]
mod tests {
    use exsets_core::{Example, region::Tolerance};

    use super::*;

    #[test]
    fn the_plane_spans_the_examples_and_widens_a_flat_coordinate() {
        let seq = ExampleSeq::new(vec![
            Example::new(vec![1.0, 10.0, 5.0], vec![DVec2::ZERO; 3]),
            Example::new(vec![3.0, 30.0, 5.0], vec![DVec2::ZERO; 3]),
        ])
        .unwrap();
        let plane = ParamPlane::of(&seq);
        assert_eq!(plane.dim(), 3);
        assert_eq!(plane.bounds(0), Some([1.0, 3.0]));
        assert_eq!(plane.bounds(2), Some([4.0, 6.0]));
        assert_eq!(plane.shown(1), Some([9.0, 31.0]));
        assert!(plane.shows(DVec2::new(0.95, 30.5)));
        assert!(!plane.shows(DVec2::new(3.5, 20.0)));
    }

    #[test]
    fn a_tetrahedron_is_cut_into_its_triangle_or_quadrilateral() {
        let points = [
            [0.0, 0.0, 0.0],
            [4.0, 0.0, 0.0],
            [0.0, 4.0, 0.0],
            [0.0, 0.0, 4.0],
        ];
        let tet = |points: &[[f64; 3]]| {
            SupportRegion::try_from_tetrahedra(points, vec![[0, 1, 2, 3]], Tolerance::default())
                .unwrap()
        };
        let s = tet(&points);
        let area = |tris: &[[DVec2; 3]]| -> f64 {
            tris.iter()
                .map(|[a, b, c]| (*b - *a).perp_dot(*c - *a).abs() / 2.0)
                .sum()
        };
        // Halfway up, the section is the triangle of legs 2: area 2.
        let half = tetrahedra_section(&s, 2.0);
        assert!((area(&half) - 2.0).abs() < 1e-12, "{half:?}");
        assert!(tetrahedra_section(&s, 5.0).is_empty());
        // A tetrahedron with two vertices on each side is cut in a quadrilateral: the edges
        // 0–2, 0–3, 1–2 and 1–3 at their midpoints, the square of side 2.
        let points = [
            [0.0, 0.0, 0.0],
            [4.0, 0.0, 0.0],
            [0.0, 4.0, 4.0],
            [0.0, 0.0, 4.0],
        ];
        let quad = tetrahedra_section(&tet(&points), 2.0);
        assert_eq!(quad.len(), 2);
        assert!((area(&quad) - 4.0).abs() < 1e-12, "{quad:?}");
    }

    #[test]
    fn a_region_without_tetrahedra_is_sampled_on_the_grid() {
        let hull = exsets_core::region::Hull::try_new(&[
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [0.0, 10.0, 0.0],
            [0.0, 0.0, 10.0],
        ])
        .unwrap();
        let seq = ExampleSeq::new(
            [[0.0, 0.0, 0.0], [10.0, 10.0, 10.0]]
                .iter()
                .map(|p| Example::new(p.to_vec(), vec![DVec2::ZERO; 3]))
                .collect(),
        )
        .unwrap();
        let plane = ParamPlane::of(&seq);
        let cells = section(&Region::ConvexHull(hull), &plane, &[5.0]);
        let area: f64 = cells
            .iter()
            .map(|[a, b, c]| (*b - *a).perp_dot(*c - *a).abs() / 2.0)
            .sum();
        // The section at z = 5 is the triangle of legs 5 (area 12.5), sampled by cells of
        // 11/32 on a side.
        assert!((area - 12.5).abs() < 2.5, "{area}");
        assert!(cells.iter().flatten().all(|p| p.x + p.y <= 5.0 + 0.7));
    }

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        assert_eq!(ticks(0.0, 10.0), (vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0], 0));
        let (t, d) = ticks(0.13, 0.61);
        assert_eq!(d, 1);
        assert_eq!(t.len(), 5);
        assert!(t.iter().all(|v| (0.13..=0.61).contains(v)));
        assert_eq!(ticks(1.0, 1.0), (Vec::new(), 0));
        assert_eq!(ticks(0.0, f64::NAN), (Vec::new(), 0));
    }
}
