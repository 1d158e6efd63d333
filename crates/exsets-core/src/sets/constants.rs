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
//!
//! A part drawn in several views (a bone's outline seen from the front and from the side)
//! has no size in any one of them: it foreshortens as it turns. Its size lives across the
//! views, in a sum of squared coordinate differences such as `dx_front² + dy_front² +
//! dx_side²`. So for parts that have no size of their own, and as many points as another
//! such part, the check also looks for quadratic forms over a pair of points seen in both
//! parts (the same pair of positions along each) that every example keeps, and holds
//! figures to them ([`FormRange`]). A part sized by such a form has a size as a rigid one
//! does.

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

/// Most quadratic forms across parts a figure's check holds: the longest are kept.
pub(crate) const MAX_FORMS: usize = 256;

/// Most point pairs searched for forms across parts, over all pairs of parts.
const MAX_FORM_CANDIDATES: usize = 4 * MAX_PAIRS;

/// Most examples whose moments propose the forms across parts (every example ranges them).
const MOMENT_EXAMPLES: usize = 2048;

/// Fewest examples searched for forms across parts: four times the features a form weighs.
/// Fewer examples than features always leave a direction that does not vary, whatever the
/// figure; a form must be an observation.
const MIN_FORM_EXAMPLES: usize = 16;

/// The range of one distance over the examples: between appearance coordinates `a` and `b`
/// (each a point's `x`, its `y` next), as squared distances, the slack included once built.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairRange {
    a: usize,
    b: usize,
    lo2: f64,
    hi2: f64,
}

/// A quadratic form the examples keep across two parts of as many points: with `f` the
/// squared coordinate differences `(dx², dy²)` of one pair of points in the first part, then
/// of the pair at the same positions in the second, `w · f` lies within `lo..=hi` in every
/// example, the slack included once built. `coords` are the appearance coordinates of the
/// four points (each a point's `x`, its `y` next): the first part's pair, then the second's.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FormRange {
    coords: [usize; 4],
    w: [f64; 4],
    lo: f64,
    hi: f64,
}

impl FormRange {
    fn value(&self, y: &[f64]) -> f64 {
        let f = form_features(y, &self.coords);
        (0..4).map(|k| self.w[k] * f[k]).sum()
    }
}

/// The ranges of the distances between points of one part, and of the forms kept across
/// parts, over all examples.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FigureRanges {
    pairs: Vec<PairRange>,
    forms: Vec<FormRange>,
    /// Whether every part has a size: a distance at least half the part's largest, the same
    /// in every example within the slack, or a length a form across parts keeps.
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
                forms: Vec::new(),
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
        let mut pairs = over_examples(
            count,
            &appearance,
            pairs,
            |acc, y| {
                for p in acc.iter_mut() {
                    let d2 = squared_distance(y, p.a, p.b);
                    p.lo2 = p.lo2.min(d2);
                    p.hi2 = p.hi2.max(d2);
                }
            },
            |a, b| {
                for (p, q) in a.iter_mut().zip(b) {
                    p.lo2 = p.lo2.min(q.lo2);
                    p.hi2 = p.hi2.max(q.hi2);
                }
            },
        );
        let mut sized = Vec::with_capacity(parts.len());
        let mut longest = Vec::with_capacity(parts.len());
        for w in firsts.windows(2) {
            let part = &mut pairs[w[0]..w[1]];
            // A size is a long distance that stays put: two points a short way apart along a
            // contour (or one point twice) keep their distance however the part turns.
            let long = part.iter().map(|p| p.hi2).fold(0.0, f64::max).sqrt();
            let mut has_size = false;
            for p in part {
                let (lo, hi) = (p.lo2.sqrt(), p.hi2.sqrt());
                has_size |= hi - lo <= slack && lo >= 0.5 * long;
                p.lo2 = (lo - slack).max(0.0).powi(2);
                p.hi2 = (hi + slack).powi(2);
            }
            sized.push(has_size);
            longest.push(long);
        }
        let forms = forms_across_parts(parts, count, &appearance, slack, &longest, &mut sized);
        let sizes_every_part = sized.iter().all(|&s| s);
        // The narrowest ranges first, relative to their distance: a figure that breaks one
        // breaks these soonest, and `holds` stops at the first broken.
        pairs.sort_by(|p, q| relative_width(p).total_cmp(&relative_width(q)));
        Self {
            pairs,
            forms,
            sizes_every_part,
        }
    }

    /// Whether every part has a size the examples keep (a distance at least half the part's
    /// largest, the same in every example within the slack, or such a length kept across
    /// two views of it): a figure whose every part the check holds to its size, as a planar
    /// arm's rigid links or a bone drawn from the front and the side. A part that bends, or
    /// that turns in depth in its only view, has none.
    pub(crate) fn sizes_every_part(&self) -> bool {
        self.sizes_every_part
    }

    /// Whether every form across parts, then every distance of `appearance`, lies within its
    /// range and the slack.
    pub(crate) fn holds(&self, appearance: &[f64]) -> bool {
        self.forms.iter().all(|f| {
            let v = f.value(appearance);
            v >= f.lo && v <= f.hi
        }) && self.pairs.iter().all(|p| {
            let d2 = squared_distance(appearance, p.a, p.b);
            d2 >= p.lo2 && d2 <= p.hi2
        })
    }
}

/// The quadratic forms every example keeps across two parts that have no size of their own
/// and as many points each ([`FormRange`]), allowing `slack` (a distance) beyond each; marks
/// in `sized` the parts that such a form gives a size: a form that weighs the part, whose kept
/// value is the square of a length (in the units of its largest weight) at least half the
/// part's `longest` distance. Within a space of kept directions of two or more dimensions the
/// decomposition's basis is arbitrary, and so is which of them sizes a part.
///
/// For each pair of points, the covariance of its four squared differences over the examples
/// is decomposed; a direction along which they barely vary is a form, kept when its exact
/// range over the examples is within its allowance ([`allowance`]).
fn forms_across_parts<'a>(
    parts: &[usize],
    count: usize,
    appearance: &(impl Fn(usize) -> &'a [f64] + Sync),
    slack: f64,
    longest: &[f64],
    sized: &mut [bool],
) -> Vec<FormRange> {
    let mut starts = Vec::with_capacity(parts.len());
    let mut start = 0;
    for &n in parts {
        starts.push(start);
        start += n;
    }
    if count < MIN_FORM_EXAMPLES {
        return Vec::new();
    }
    // The parts searched together: every two without a size and of as many points, `p`
    // before `q`, in order of `p` then `q`. They are counted, not listed (a figure of many
    // parts has about their square of them), and the candidate pairs of points are shared
    // evenly between them, each with the two parts it spans; every part pair gives a few at
    // least, so only the first few part pairs are ever visited.
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    let mut place = vec![0; parts.len()];
    for p in (0..parts.len()).filter(|&p| !sized[p]) {
        let group = groups.entry(parts[p]).or_default();
        place[p] = group.len();
        group.push(p);
    }
    let part_pairs = groups
        .values()
        .map(|g| g.len() * (g.len() - 1) / 2)
        .fold(0_usize, usize::saturating_add);
    let budget = MAX_FORM_CANDIDATES / part_pairs.max(1);
    let mut candidates: Vec<([usize; 4], [usize; 2])> = Vec::new();
    let later = |p: usize| {
        groups[&parts[p]][place[p] + 1..]
            .iter()
            .map(move |&q| [p, q])
    };
    let in_order = (0..parts.len()).filter(|&p| !sized[p]).flat_map(later);
    'parts: for [p, q] in in_order {
        let local = sample(0, parts[p], budget);
        let at = |part: usize, i: usize| 2 * (starts[part] + i);
        for (k, &i) in local.iter().enumerate() {
            for &j in &local[k + 1..] {
                if candidates.len() == MAX_FORM_CANDIDATES {
                    break 'parts;
                }
                candidates.push(([at(p, i), at(p, j), at(q, i), at(q, j)], [p, q]));
            }
        }
    }
    if candidates.is_empty() {
        return Vec::new();
    }
    // Per candidate, moments of its features about the first example's, and their maxima,
    // over at most `MOMENT_EXAMPLES` examples spread evenly: they only propose the directions,
    // which are then ranged over every example, so a sample can miss a form (a weaker check)
    // but never keep one the examples break.
    let first = appearance(0);
    let shifts: Vec<[f64; 4]> = candidates
        .iter()
        .map(|(c, _)| form_features(first, c))
        .collect();
    let stride = count.div_ceil(MOMENT_EXAMPLES).max(1);
    let sampled = count.div_ceil(stride);
    // Each candidate's sums run over the examples in order, one candidate per task, so that
    // they do not depend on how the work was split: the directions a decomposition returns
    // within a space that does not vary at all are its choice, and must be the same each time.
    let moments: Vec<Moments> = candidates
        .par_iter()
        .zip(&shifts)
        .map(|((c, _), shift)| {
            let mut m = Moments::default();
            for i in 0..sampled {
                m.add(&form_features(appearance(i * stride), c), shift);
            }
            m
        })
        .collect();
    let mut forms: Vec<(FormRange, [usize; 2])> = Vec::new();
    for ((coords, between), m) in candidates.iter().zip(&moments) {
        for w in m.still_directions(sampled, slack) {
            let form = FormRange {
                coords: *coords,
                w,
                lo: f64::INFINITY,
                hi: f64::NEG_INFINITY,
            };
            forms.push((form, *between));
        }
    }
    // Their exact ranges over the examples, and the largest weighted length each sees.
    let ranges = over_examples(
        count,
        appearance,
        vec![(f64::INFINITY, f64::NEG_INFINITY, 0.0_f64); forms.len()],
        |acc, y| {
            for (r, (f, _)) in acc.iter_mut().zip(&forms) {
                let features = form_features(y, &f.coords);
                let v: f64 = (0..4).map(|k| f.w[k] * features[k]).sum();
                let reach: f64 = (0..4).map(|k| f.w[k].abs() * features[k]).sum();
                *r = (r.0.min(v), r.1.max(v), r.2.max(reach));
            }
        },
        |a, b| {
            for (x, y) in a.iter_mut().zip(b) {
                *x = (x.0.min(y.0), x.1.max(y.1), x.2.max(y.2));
            }
        },
    );
    let mut kept: Vec<(FormRange, [usize; 2], f64)> = Vec::new();
    for ((mut form, between), (lo, hi, reach)) in forms.into_iter().zip(ranges) {
        let allow = allowance(&form.w, reach, slack);
        // Not finite (an overflowing feature), or not kept within its allowance: no form.
        let kept_within = lo.is_finite() && hi.is_finite() && allow.is_finite() && hi - lo <= allow;
        if !kept_within {
            continue;
        }
        // A direction's sign is the decomposition's choice: the form is taken with the sign
        // that makes its kept value positive, which is then the square of a length in the
        // units of the largest weight.
        let (lo, hi) = if lo + hi < 0.0 {
            form.w = form.w.map(|v| -v);
            (-hi, -lo)
        } else {
            (lo, hi)
        };
        let length = (0.5 * (lo + hi) / largest_weight(&form.w)).max(0.0).sqrt();
        form.lo = lo - allow;
        form.hi = hi + allow;
        kept.push((form, between, length));
    }
    // The longest first, as they are the sizes and the first to break, and every pair of parts
    // in turn: each pair's longest, then each pair's second longest, so that no pair (a short
    // bone's views beside a long one's) loses all its forms to the others.
    kept.sort_by(|a, b| a.1.cmp(&b.1).then(b.2.total_cmp(&a.2)));
    let mut ranked: Vec<(usize, FormRange, [usize; 2], f64)> = Vec::with_capacity(kept.len());
    let mut rank = 0;
    for (k, (form, between, length)) in kept.into_iter().enumerate() {
        let same_parts = k > 0 && ranked[k - 1].2 == between;
        rank = if same_parts { rank + 1 } else { 0 };
        ranked.push((rank, form, between, length));
    }
    ranked.sort_by(|a, b| a.0.cmp(&b.0).then(b.3.total_cmp(&a.3)));
    ranked.truncate(MAX_FORMS);
    for (_, form, between, length) in &ranked {
        // A form sizes the parts it weighs: one whose weights on a part are all small says
        // little of that part.
        let largest = largest_weight(&form.w);
        for (side, &part) in between.iter().enumerate() {
            let weight = form.w[2 * side].abs().max(form.w[2 * side + 1].abs());
            sized[part] |= weight >= 0.25 * largest && *length >= 0.5 * longest[part];
        }
    }
    ranked.into_iter().map(|(_, f, ..)| f).collect()
}

/// `empty` with every one of `count` appearances added (`add`), in parallel: partial results
/// are merged (`merge`).
fn over_examples<'a, T: Clone + Send + Sync>(
    count: usize,
    appearance: &(impl Fn(usize) -> &'a [f64] + Sync),
    empty: T,
    add: impl Fn(&mut T, &[f64]) + Sync,
    merge: impl Fn(&mut T, &T) + Sync,
) -> T {
    (0..count)
        .into_par_iter()
        .fold(
            || empty.clone(),
            |mut acc, i| {
                add(&mut acc, appearance(i));
                acc
            },
        )
        .reduce(
            || empty.clone(),
            |mut a, b| {
                merge(&mut a, &b);
                a
            },
        )
}

/// How far `w · f` may move for a form whose weighted squared length `Σ |w_k| f_k` reaches
/// `reach` over the examples: with `a` the largest weight and `R² = reach / a` (a length in
/// the units of that weight), `a · ((R + slack)² − R²)`. For a form that is one length
/// squared, that is the length allowed to be `slack` off, as a distance is.
fn allowance(w: &[f64; 4], reach: f64, slack: f64) -> f64 {
    let largest = largest_weight(w);
    2.0 * slack * (largest * reach.max(0.0)).sqrt() + largest * slack * slack
}

fn largest_weight(w: &[f64; 4]) -> f64 {
    w.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
}

/// The squared coordinate differences of a form's two pairs: `(dx², dy²)` of the first, then
/// of the second.
#[inline]
fn form_features(y: &[f64], c: &[usize; 4]) -> [f64; 4] {
    let (px, py) = (y[c[0]] - y[c[1]], y[c[0] + 1] - y[c[1] + 1]);
    let (qx, qy) = (y[c[2]] - y[c[3]], y[c[2] + 1] - y[c[3] + 1]);
    [px * px, py * py, qx * qx, qy * qy]
}

/// Sums of one candidate's features about a shift, of their products, and their maxima.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    sum: [f64; 4],
    products: [[f64; 4]; 4],
    max: [f64; 4],
}

impl Moments {
    fn add(&mut self, f: &[f64; 4], shift: &[f64; 4]) {
        let d: [f64; 4] = std::array::from_fn(|k| f[k] - shift[k]);
        for k in 0..4 {
            self.sum[k] += d[k];
            self.max[k] = self.max[k].max(f[k]);
            for l in 0..4 {
                self.products[k][l] += d[k] * d[l];
            }
        }
    }

    /// The unit directions `w` along which the features of `count` examples vary by a
    /// standard deviation within half the [`allowance`] the largest features give: those
    /// worth ranging exactly; none when the moments are not finite or do not decompose.
    fn still_directions(&self, count: usize, slack: f64) -> Vec<[f64; 4]> {
        let n = count as f64;
        let covariance = faer::Mat::from_fn(4, 4, |k, l| {
            self.products[k][l] / n - (self.sum[k] / n) * (self.sum[l] / n)
        });
        let finite = (0..4).all(|k| (0..4).all(|l| covariance[(k, l)].is_finite()));
        let Some(eigen) = finite
            .then(|| covariance.self_adjoint_eigen(faer::Side::Lower).ok())
            .flatten()
        else {
            return Vec::new();
        };
        let (u, s) = (eigen.U(), eigen.S());
        (0..4)
            .filter_map(|k| {
                let w: [f64; 4] = std::array::from_fn(|i| u[(i, k)]);
                let reach = (0..4).map(|i| w[i].abs() * self.max[i]).sum::<f64>();
                let still = s[k].max(0.0).sqrt() <= 0.5 * allowance(&w, reach, slack);
                (still && w.iter().all(|v| v.is_finite())).then_some(w)
            })
            .collect()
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
    use glam::{DVec2, DVec3};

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
        // A part with a size of its own is not searched for forms across parts.
        assert!(ranges.forms.is_empty());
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

    /// A bar of `n` points a side, 1 wide, from the origin along `direction` (a unit vector),
    /// `length` long: its outline seen from the front (`x`, `y`), then from the side (`z`,
    /// `y`), as two parts.
    fn bar_in_views(direction: DVec3, length: f64, n: usize) -> Vec<DVec2> {
        bar_in_views_with_side_heights(direction, length, n, 1.0)
    }

    /// [`bar_in_views`] with the side view's heights along the bar scaled by `heights`.
    fn bar_in_views_with_side_heights(
        direction: DVec3,
        length: f64,
        n: usize,
        heights: f64,
    ) -> Vec<DVec2> {
        let along = |k: usize| direction * (length * k as f64 / (n - 1) as f64);
        let side = |view: &dyn Fn(DVec3) -> DVec2| {
            let mut out: Vec<DVec2> = (0..n).map(|k| view(along(k)) + DVec2::Y * 0.5).collect();
            out.extend((0..n).rev().map(|k| view(along(k)) - DVec2::Y * 0.5));
            out
        };
        let mut out = side(&|p| DVec2::new(p.x, p.y));
        out.extend(side(&|p| DVec2::new(p.z, heights * p.y)));
        out
    }

    fn direction(azimuth: f64, elevation: f64) -> DVec3 {
        DVec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.sin(),
            elevation.cos() * azimuth.sin(),
        )
    }

    #[test]
    fn a_part_seen_in_two_views_keeps_its_size_across_them() {
        let shapes: Vec<_> = (0..40)
            .map(|k| {
                let d = direction(0.17 * k as f64, 0.6 * (0.31 * k as f64).sin());
                bar_in_views(d, 10.0, 5)
            })
            .collect();
        let p = problem(shapes.clone(), vec![10, 10]);
        let slack = 0.1;
        let ranges = FigureRanges::new(&p, slack);
        // Neither view keeps the bar's length: it foreshortens as the bar turns...
        assert!(
            ranges
                .pairs
                .iter()
                .any(|q| q.hi2.sqrt() - q.lo2.sqrt() > 2.0)
        );
        // ...but the two views together do.
        assert!(!ranges.forms.is_empty() && ranges.forms.len() <= MAX_FORMS);
        assert!(ranges.sizes_every_part());
        for s in &shapes {
            assert!(ranges.holds(&flat(s)));
        }
        // A turn between two examples', and one a little longer within the slack, still
        // hold...
        let between = direction(0.17 * 7.5, 0.6 * (0.31 * 7.5_f64).sin() + 0.05);
        assert!(ranges.holds(&flat(&bar_in_views(between, 10.0, 5))));
        assert!(ranges.holds(&flat(&bar_in_views(between, 10.05, 5))));
        // ...while a bar 3 % longer, or the blend of two turns far apart, does not.
        assert!(!ranges.holds(&flat(&bar_in_views(between, 10.3, 5))));
        let (a, b) = (
            bar_in_views(direction(0.0, 0.0), 10.0, 5),
            bar_in_views(direction(1.5, 0.3), 10.0, 5),
        );
        let blend: Vec<DVec2> = a.iter().zip(&b).map(|(p, q)| (*p + *q) * 0.5).collect();
        assert!(!ranges.holds(&flat(&blend)));
        // Each view alone could be a turn; the two views disagreeing on the heights along the
        // bar cannot.
        let skewed = flat(&bar_in_views_with_side_heights(between, 10.0, 5, 1.1));
        let mut views_alone = ranges.clone();
        views_alone.forms.clear();
        assert!(views_alone.holds(&skewed));
        assert!(!ranges.holds(&skewed));
    }

    #[test]
    fn a_long_recording_proposes_forms_from_a_sample_and_ranges_them_over_every_example() {
        let n = 3 * MOMENT_EXAMPLES;
        let length = |k: usize| if k % 3 == 1 { 10.06 } else { 10.0 };
        let shapes: Vec<_> = (0..n)
            .map(|k| {
                let d = direction(0.013 * k as f64, 0.6 * (0.007 * k as f64).sin());
                bar_in_views(d, length(k), 5)
            })
            .collect();
        let ranges = FigureRanges::new(&problem(shapes.clone(), vec![10, 10]), 0.1);
        assert!(ranges.sizes_every_part() && !ranges.forms.is_empty());
        // The longer bars lie only between the sampled examples, and still hold.
        for s in shapes.iter().skip(1).step_by(3) {
            assert!(ranges.holds(&flat(s)));
        }
        let d = direction(0.5, 0.2);
        assert!(!ranges.holds(&flat(&bar_in_views(d, 10.4, 5))));
        // Bars 3 % longer between the sampled frames, which a form ranged over the sample
        // alone would refuse: every frame still holds, as the forms are ranged over every
        // frame.
        let shapes: Vec<_> = (0..n)
            .map(|k| {
                let d = direction(0.013 * k as f64, 0.6 * (0.007 * k as f64).sin());
                bar_in_views(d, if k % 3 == 1 { 10.3 } else { 10.0 }, 5)
            })
            .collect();
        let ranges = FigureRanges::new(&problem(shapes.clone(), vec![10, 10]), 0.1);
        assert!(shapes.iter().all(|s| ranges.holds(&flat(s))));
    }

    #[test]
    fn a_few_examples_are_not_searched_for_forms() {
        let shapes: Vec<_> = (0..MIN_FORM_EXAMPLES - 1)
            .map(|k| bar_in_views(direction(0.4 * k as f64, 0.1 * k as f64), 10.0, 5))
            .collect();
        let ranges = FigureRanges::new(&problem(shapes, vec![10, 10]), 0.1);
        assert!(ranges.forms.is_empty() && !ranges.sizes_every_part());
    }

    #[test]
    fn a_form_sizes_only_the_parts_it_weighs() {
        // A bar filmed tilted, so that it keeps `dx² + dy² / 0.64`, beside one that grows and
        // shrinks: the first's length is a form that weighs it alone, and the second, whose
        // only kept distance is its width, has no size.
        let shapes: Vec<_> = (0..40)
            .map(|k| {
                let mut s: Vec<DVec2> = bar(0.37 * k as f64, 10.0, 5)
                    .into_iter()
                    .map(|p| p * DVec2::new(1.0, 0.8))
                    .collect();
                s.extend(bar(0.3 * k as f64, 5.0 + (k % 7) as f64, 5));
                s
            })
            .collect();
        let ranges = FigureRanges::new(&problem(shapes, vec![10, 10]), 0.1);
        assert!(!ranges.forms.is_empty());
        let weighs_the_first_only = |f: &FormRange| {
            f.w[2].abs().max(f.w[3].abs()) < 1e-6 && f.w[0].abs().max(f.w[1].abs()) > 0.5
        };
        assert!(ranges.forms.iter().any(weighs_the_first_only));
        assert!(!ranges.sizes_every_part());
    }

    #[test]
    fn parts_of_other_point_counts_or_with_sizes_of_their_own_have_no_forms() {
        // The front view of a turning bar beside a side view sampled more finely.
        let shapes: Vec<_> = (0..20)
            .map(|k| {
                let d = direction(0.3 * k as f64, 0.5 * (0.7 * k as f64).sin());
                let mut s = bar_in_views(d, 10.0, 5)[..10].to_vec();
                s.extend_from_slice(&bar_in_views(d, 10.0, 6)[12..]);
                s
            })
            .collect();
        let ranges = FigureRanges::new(&problem(shapes, vec![10, 12]), 0.1);
        assert!(ranges.forms.is_empty());
        assert!(!ranges.sizes_every_part());
    }
}
