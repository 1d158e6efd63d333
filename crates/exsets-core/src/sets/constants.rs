//! What a figure keeps across all its examples, checked wherever a validated region reaches
//! between them.
//!
//! The distance between two points of one part of the figure ([`crate::ExampleSeq::parts`])
//! lies, in every example, within a range the examples show. Where a part is rigid in the
//! picture (a planar arm's upper arm) the range is a single length; where it turns in depth,
//! foreshortens or bends, it is wide. A network that blends two configurations a gap apart,
//! or extrapolates past its centres, draws parts of sizes no example has: a distance outside
//! its range by more than the slack ([`CONSTANT_SLACK_OF_EPSILON`] · ε) is a figure the
//! examples do not vouch for. The check sees only the examples, and is necessary, not
//! sufficient, for validity: a figure of the right sizes in the wrong pose passes it.

use rayon::prelude::*;

use super::problem::Problem;

/// How far a distance may lie outside its examples' range, in multiples of `ε`. A figure
/// within `ε` (RMS) of a valid one may still move a point by more than `ε`, so one `ε` would
/// refuse valid figures. Chosen on the tuning scenes (`docs/measurements.md`).
pub(crate) const CONSTANT_SLACK_OF_EPSILON: f64 = 2.0;

/// Most point pairs a figure's check holds, shared evenly between its parts: a part of many
/// points is sampled evenly along its contour, so the check's memory and its cost per point
/// stay bounded. Every part keeps at least [`crate::ExampleSeq::MIN_PART_POINTS`] points.
pub(crate) const MAX_PAIRS: usize = 512;

/// The range of one distance over the examples: between appearance coordinates `a` and `b`
/// (each a point's `x`, its `y` next), as squared distances, the slack included once built.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairRange {
    a: usize,
    b: usize,
    lo2: f64,
    hi2: f64,
}

/// The ranges of the distances between points of one part, over all examples.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FigureRanges {
    pairs: Vec<PairRange>,
    /// Whether every part has a size: a distance at least half the part's largest, the same
    /// in every example within the slack.
    sizes_every_part: bool,
}

impl FigureRanges {
    /// The ranges over `problem`'s examples, part by part, allowing `slack` beyond each.
    pub(crate) fn new(problem: &Problem, slack: f64) -> Self {
        Self::over(
            problem.parts(),
            problem.len(),
            |i| problem.appearance(i),
            slack,
        )
    }

    /// The ranges over `count` appearances (`appearance(i)`: `[x0, y0, x1, y1, …]`) of a figure
    /// of `parts`, allowing `slack` beyond each.
    pub(crate) fn over<'a>(
        parts: &[usize],
        count: usize,
        appearance: impl Fn(usize) -> &'a [f64] + Sync,
        slack: f64,
    ) -> Self {
        if count == 0 || parts.is_empty() {
            return Self {
                pairs: Vec::new(),
                sizes_every_part: false,
            };
        }
        let budget = MAX_PAIRS / parts.len();
        // Each part's sampled points, and where its pairs start.
        let mut pairs = Vec::new();
        let mut firsts = Vec::with_capacity(parts.len() + 1);
        let mut start = 0;
        for &n in parts {
            firsts.push(pairs.len());
            let points = sample(start, n, budget);
            for (k, &i) in points.iter().enumerate() {
                for &j in &points[k + 1..] {
                    pairs.push(PairRange {
                        a: 2 * i,
                        b: 2 * j,
                        lo2: f64::INFINITY,
                        hi2: f64::NEG_INFINITY,
                    });
                }
            }
            start += n;
        }
        firsts.push(pairs.len());
        let widen = |mut acc: Vec<PairRange>, i: usize| {
            let y = appearance(i);
            for p in &mut acc {
                let d2 = squared_distance(y, p.a, p.b);
                p.lo2 = p.lo2.min(d2);
                p.hi2 = p.hi2.max(d2);
            }
            acc
        };
        let merge = |mut a: Vec<PairRange>, b: Vec<PairRange>| {
            for (p, q) in a.iter_mut().zip(&b) {
                p.lo2 = p.lo2.min(q.lo2);
                p.hi2 = p.hi2.max(q.hi2);
            }
            a
        };
        let mut pairs = (0..count)
            .into_par_iter()
            .fold(|| pairs.clone(), widen)
            .reduce(|| pairs.clone(), merge);
        let mut sizes_every_part = true;
        for w in firsts.windows(2) {
            let part = &mut pairs[w[0]..w[1]];
            // A size is a long distance that stays put: two points a short way apart along a
            // contour (or one point twice) keep their distance however the part turns.
            let longest = part.iter().map(|p| p.hi2).fold(0.0, f64::max).sqrt();
            let mut sized = false;
            for p in part {
                let (lo, hi) = (p.lo2.sqrt(), p.hi2.sqrt());
                sized |= hi - lo <= slack && lo >= 0.5 * longest;
                p.lo2 = (lo - slack).max(0.0).powi(2);
                p.hi2 = (hi + slack).powi(2);
            }
            sizes_every_part &= sized;
        }
        // The narrowest ranges first, relative to their distance: a figure that breaks one
        // breaks these soonest, and `holds` stops at the first broken.
        pairs.sort_by(|p, q| relative_width(p).total_cmp(&relative_width(q)));
        Self {
            pairs,
            sizes_every_part,
        }
    }

    /// Whether every part has a size the examples keep (a distance at least half the part's
    /// largest, the same in every example within the slack): a figure whose every part the
    /// check holds to its size, as a planar arm's rigid links. A part that turns in depth,
    /// foreshortens or bends has none.
    pub(crate) fn sizes_every_part(&self) -> bool {
        self.sizes_every_part
    }

    /// Whether every distance of `appearance` lies within its range and the slack.
    pub(crate) fn holds(&self, appearance: &[f64]) -> bool {
        self.pairs.iter().all(|p| {
            let d2 = squared_distance(appearance, p.a, p.b);
            d2 >= p.lo2 && d2 <= p.hi2
        })
    }
}

/// A range's width relative to its upper end (squared distances): 0 for a distance the
/// examples keep exactly, apart from the slack.
fn relative_width(p: &PairRange) -> f64 {
    if p.hi2 > 0.0 {
        (p.hi2 - p.lo2) / p.hi2
    } else {
        0.0
    }
}

/// The points `start..start + n` of one part, every `s`-th for the smallest stride `s` that
/// gives at most `budget` pairs (but at least [`crate::ExampleSeq::MIN_PART_POINTS`] points).
fn sample(start: usize, n: usize, budget: usize) -> Vec<usize> {
    let least = crate::ExampleSeq::MIN_PART_POINTS.min(n).max(1);
    let stride = (1..n.max(1))
        .find(|&s| {
            let m = n.div_ceil(s);
            m <= least || m * (m - 1) / 2 <= budget
        })
        .unwrap_or(1);
    let stride = stride.min(n.div_ceil(least).max(1));
    (start..start + n).step_by(stride).collect()
}

#[inline]
fn squared_distance(y: &[f64], a: usize, b: usize) -> f64 {
    let (dx, dy) = (y[a] - y[b], y[a + 1] - y[b + 1]);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;
    use crate::{Example, ExampleSeq};

    /// A bar of `n` points along its axis and back, `length` long and 1 wide, turned by
    /// `angle` about the origin.
    fn bar(angle: f64, length: f64, n: usize) -> Vec<DVec2> {
        let (u, v) = (
            DVec2::from_angle(angle),
            DVec2::from_angle(angle).perp() * 0.5,
        );
        let along = |k: usize| u * (length * k as f64 / (n - 1) as f64);
        let mut out: Vec<DVec2> = (0..n).map(|k| along(k) + v).collect();
        out.extend((0..n).rev().map(|k| along(k) - v));
        out
    }

    fn problem(shapes: Vec<Vec<DVec2>>, parts: Vec<usize>) -> Problem {
        let examples = shapes
            .into_iter()
            .enumerate()
            .map(|(k, shape)| Example::new(vec![k as f64, 0.0], shape))
            .collect();
        Problem::new(
            &ExampleSeq::new(examples)
                .unwrap()
                .with_parts(parts)
                .unwrap(),
        )
    }

    fn flat(shape: &[DVec2]) -> Vec<f64> {
        shape.iter().flat_map(|p| [p.x, p.y]).collect()
    }

    #[test]
    fn a_rigid_part_keeps_its_size_and_a_blend_of_two_turns_does_not() {
        let shapes: Vec<_> = (0..10).map(|k| bar(0.15 * k as f64, 10.0, 6)).collect();
        let p = problem(shapes.clone(), vec![12]);
        let ranges = FigureRanges::new(&p, 0.2);
        assert!(ranges.sizes_every_part());
        for s in &shapes {
            assert!(ranges.holds(&flat(s)));
        }
        // Turned to an angle no example has, it is still the bar...
        assert!(ranges.holds(&flat(&bar(2.5, 10.0, 6))));
        assert!(ranges.holds(&flat(&bar(0.3, 10.15, 6))));
        // ...but the plain blend of two turns a right angle apart is 29 % short.
        let (a, b) = (bar(0.0, 10.0, 6), bar(std::f64::consts::FRAC_PI_2, 10.0, 6));
        let blend: Vec<DVec2> = a.iter().zip(&b).map(|(p, q)| (*p + *q) * 0.5).collect();
        assert!(!ranges.holds(&flat(&blend)));
        // So is one 3 % longer than the slack allows.
        assert!(!ranges.holds(&flat(&bar(0.3, 10.3, 6))));
    }

    #[test]
    fn a_part_that_changes_size_has_no_constant_but_keeps_its_range() {
        // The bar seen from 1 to 2 times as near: every distance grows with it.
        let scaled = |angle: f64, f: f64| -> Vec<DVec2> {
            bar(angle, 5.0, 4).into_iter().map(|q| q * f).collect()
        };
        let shapes: Vec<_> = (0..6).map(|k| scaled(0.0, 1.0 + 0.2 * k as f64)).collect();
        let p = problem(shapes, vec![8]);
        let ranges = FigureRanges::new(&p, 0.2);
        assert!(!ranges.sizes_every_part());
        assert!(ranges.holds(&flat(&scaled(1.0, 1.5))));
        assert!(!ranges.holds(&flat(&scaled(0.0, 2.2))));
        assert!(!ranges.holds(&flat(&scaled(0.0, 0.8))));
        // A figure with NaN in it keeps nothing.
        let mut broken = flat(&scaled(0.0, 1.5));
        broken[3] = f64::NAN;
        assert!(!ranges.holds(&broken));
    }

    #[test]
    fn distances_are_checked_within_parts_only() {
        // Two rigid bars, the second anywhere relative to the first.
        let shapes: Vec<_> = (0..8)
            .map(|k| {
                let mut s = bar(0.0, 4.0, 3);
                let offset = DVec2::new(3.0 * k as f64, (k * k) as f64);
                s.extend(bar(0.4 * k as f64, 2.0, 3).into_iter().map(|q| q + offset));
                s
            })
            .collect();
        let p = problem(shapes, vec![6, 6]);
        let ranges = FigureRanges::new(&p, 0.1);
        assert!(ranges.sizes_every_part());
        let mut far = bar(0.0, 4.0, 3);
        far.extend(
            bar(2.0, 2.0, 3)
                .into_iter()
                .map(|q| q + DVec2::new(-50.0, 80.0)),
        );
        assert!(ranges.holds(&flat(&far)));
        // The second bar stretched breaks it.
        let mut stretched = bar(0.0, 4.0, 3);
        stretched.extend(bar(0.0, 2.5, 3));
        assert!(!ranges.holds(&flat(&stretched)));
    }

    #[test]
    fn a_short_distance_that_stays_put_is_not_a_size() {
        // The bar grows from 5 to 10 long; only its width, 1, stays.
        let shapes: Vec<_> = (0..6).map(|k| bar(0.0, 5.0 + k as f64, 4)).collect();
        let p = problem(shapes, vec![8]);
        let ranges = FigureRanges::new(&p, 0.2);
        assert!(!ranges.sizes_every_part());
        // The width is still held to its range.
        let wide: Vec<DVec2> = bar(0.0, 7.0, 4)
            .into_iter()
            .map(|q| q * DVec2::new(1.0, 2.0))
            .collect();
        assert!(!ranges.holds(&flat(&wide)));
    }

    #[test]
    fn a_small_part_beside_a_large_one_keeps_its_pairs() {
        // A rigid bar of 120 points and a rigid triangle of 3, turning together.
        let triangle = |a: f64| -> Vec<DVec2> {
            [0.0, 2.0, 4.0]
                .map(|t: f64| DVec2::new(20.0, 0.0) + DVec2::from_angle(a + t) * 3.0)
                .to_vec()
        };
        let figure = |a: f64, stretch: f64| {
            let mut s = bar(a, 10.0, 60);
            s.extend(triangle(a).into_iter().map(|q| q * stretch));
            s
        };
        let shapes: Vec<_> = (0..5).map(|k| figure(0.2 * k as f64, 1.0)).collect();
        let p = problem(shapes, vec![120, 3]);
        let ranges = FigureRanges::new(&p, 0.1);
        assert!(ranges.pairs.len() <= MAX_PAIRS, "{}", ranges.pairs.len());
        assert!(ranges.sizes_every_part());
        assert!(ranges.holds(&flat(&figure(0.5, 1.0))));
        assert!(!ranges.holds(&flat(&figure(0.5, 1.2))));
    }

    #[test]
    fn a_part_of_many_points_is_sampled_to_a_bounded_number_of_pairs() {
        let shapes: Vec<_> = (0..3).map(|k| bar(0.1 * k as f64, 10.0, 200)).collect();
        let p = problem(shapes, vec![400]);
        let ranges = FigureRanges::new(&p, 0.2);
        assert!(ranges.pairs.len() <= MAX_PAIRS, "{}", ranges.pairs.len());
        assert!(ranges.pairs.len() > MAX_PAIRS / 4, "{}", ranges.pairs.len());
        assert!(ranges.sizes_every_part());
        assert!(!ranges.holds(&flat(&bar(0.0, 10.5, 200))));
    }
}
