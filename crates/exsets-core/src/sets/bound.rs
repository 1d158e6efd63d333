//! [`ErrorBound`]: how far a set's network may be off at a parameter, from its own examples.
//!
//! The estimate and what it promises are described on [`ErrorBound`].

use crate::rbf::{Kernel, Rbf};
use crate::select::squared_distance;

mod near;

pub(crate) use near::{Near, Neighbourhoods, nearest_and_outside, nearest_distance};

/// The power `p` of the distance in a network's bound ([`ErrorBound`]): the native-space rate
/// of its kernel.
#[must_use]
pub fn bound_power(kernel: Kernel) -> f64 {
    match kernel {
        Kernel::Linear => 0.5,
        Kernel::Cubic => 1.5,
        Kernel::ThinPlate
        | Kernel::Gaussian { .. }
        | Kernel::Multiquadric { .. }
        | Kernel::InverseMultiquadric { .. } => 1.0,
    }
}

/// The bound's rate is this multiple of the steepest leave-out rate: a leave-out opens one
/// example's hole at a time, and a query may sit in a hole no leave-out opened.
pub const BOUND_SAFETY: f64 = 2.0;

/// The widths of the runs of consecutive centres (along the trajectory) that the bound
/// leaves out at once, besides single centres: a trajectory leaves holes as long as a few of
/// its steps between its passes, which no single leave-out opens. In a run of 4 the deepest
/// centres lie 2 steps from the centres left, about as deep as regions are vouched for
/// (3 median steps from a centre, 4 where the figure's sizes are checked).
pub const RUN_WIDTHS: [usize; 2] = [2, 4];

/// The floor of every bound with a finite ceiling, as a fraction of it: below it, a difference
/// of appearances is their rounding.
pub const FLOOR_OF_CEILING: f64 = 1e-9;

/// How a set's [`ErrorBound`] was estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundSource {
    /// From leave-one-out residuals of every centre.
    LeaveOneOut,
    /// The set has too few centres, or centres whose leave-out residual its system does not
    /// determine (a tail that leaving one out would leave undetermined): the rate is the
    /// steepest change of appearance between any two of its centres (or, for a single
    /// centre, the ceiling away from it), which is larger than any leave-out estimate.
    Cautious,
}

/// How far a set's network may be off at a parameter, from its own examples.
///
/// A set's network returns each of its centres exactly. Between them it interpolates, and
/// nothing but the examples says how well. The bound reads it off the examples the way
/// cross-validation does: leave centre `k` out, and the refitted network misses `y_k` by
/// `r_k` at a distance `d_k` from the nearest remaining centre. A trajectory leaves longer
/// holes than one example's, between its passes and where it sped up, so runs of
/// [`RUN_WIDTHS`] consecutive centres along it are left out too, each at once, with each
/// left-out centre's miss and distance to the nearest centre left in. The set's *rate* is
/// the larger of [`BOUND_SAFETY`] times the largest single `r_k / d_k^p` (a query may sit in
/// a hole no leave-out opened) and the largest over the runs (which opened such holes). At a
/// parameter `x` whose nearest centre lies `d(x)` away, and `h(x)` from the convex hull of
/// that centre and its `2 · dim + 1` nearest others, the bound is
///
/// ```text
/// bound(x) = min(ceiling, floor + rate · d(x)^p + slope · h(x))
/// ```
///
/// The first term is the error of the worst left-out centre, scaled to the hole `x` sits in.
/// A leave-out only ever opens a hole among centres, so it says nothing of a direction the
/// centres do not span: beside a set whose examples lie along a curve, the network
/// extrapolates across it, and its error grows with the distance off the curve at the rate
/// the figure changes. The second term is that: `slope` is the steepest change of appearance
/// per unit of parameter between a centre and its nearest other one, and `h(x)` is 0 amid
/// the centres. `floor` is how far the network misses its own centres (rounding), `ceiling`
/// the largest distance two of the examples' appearances can have. The power `p`
/// ([`bound_power`]) is the rate at which the kernel's interpolation error grows with the
/// fill distance for the roughest functions its native space holds: ½ for the linear kernel,
/// 1 for thin-plate splines, 3/2 for the cubic, 1 for the smooth kernels.
///
/// A set's members that its network does not interpolate are measured too, and count as
/// leave-outs. The candidates this was chosen from (a rate local to the query, other powers)
/// and how each fared are in `docs/measurements.md`.
///
/// What it promises, and where it can fail: it is an estimate from the examples, not a
/// theorem. It holds where the figure changes between and across examples no faster than
/// it does where examples were left out and between neighbours; a fold or a contact that no
/// example shows is not seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorBound {
    floor: f64,
    /// `None` when no rate could be estimated (a single centre): the ceiling away from it.
    rate: Option<f64>,
    power: f64,
    /// The steepest change of appearance per unit of parameter between a centre and its
    /// nearest other one: how fast the figure may change in a direction no centre spans.
    slope: f64,
    ceiling: f64,
    source: BoundSource,
}

impl ErrorBound {
    /// The bound of `net`, fitted on `values` (its centres' appearances, in the network's
    /// centre order, two values per point), in the unit of `ε`: RMS over points. `places`
    /// gives each centre's place along the trajectory (its example's index; runs of
    /// consecutive places are left out together), in the same order; where it does not hold
    /// one per centre, the centres' own order stands for it. `witnesses`
    /// are examples the network does not interpolate but was measured at (a set's members
    /// that are not its centres): each one's parameter and the network's error there, which
    /// count as leave-outs too. `floor` is the most the network misses its centres by,
    /// `ceiling` the largest distance between two appearances of the examples
    /// ([`appearance_diameter`]). The floor is at least [`FLOOR_OF_CEILING`] of a finite
    /// ceiling: the appearances' own rounding.
    #[must_use]
    pub(crate) fn estimate<V: AsRef<[f64]>>(
        net: &Rbf,
        values: &[V],
        places: &[usize],
        witnesses: &[(&[f64], f64)],
        floor: f64,
        ceiling: f64,
    ) -> Self {
        Self::estimate_with(
            net,
            values,
            places,
            witnesses,
            floor,
            ceiling,
            &Neighbourhoods::new(net.centres(), net.dim()),
        )
    }

    /// [`Self::estimate`], given the [`Neighbourhoods`] of the network's centres.
    #[must_use]
    pub(crate) fn estimate_with<V: AsRef<[f64]>>(
        net: &Rbf,
        values: &[V],
        places: &[usize],
        witnesses: &[(&[f64], f64)],
        floor: f64,
        ceiling: f64,
        neighbourhoods: &Neighbourhoods,
    ) -> Self {
        let dim = net.dim();
        let n = net.n_centres();
        let rms = ((values.first().map_or(2, |v| v.as_ref().len()) / 2).max(1) as f64).sqrt();
        let centres = net.centres();
        let centre = |k: usize| &centres[k * dim..(k + 1) * dim];
        let power = bound_power(net.kernel());
        let rounding = if ceiling.is_finite() {
            FLOOR_OF_CEILING * ceiling
        } else {
            0.0
        };
        let floor = floor.max(rounding).max(0.0);
        let ceiling = ceiling.max(floor);
        // Each centre's nearest other one, and how far apart they are.
        let nearest_other = |k: usize| {
            neighbourhoods
                .nearest_other(k)
                .map_or((k, f64::INFINITY), |j| {
                    (j, squared_distance(centre(k), centre(j)).sqrt())
                })
        };
        // Single centres left out, and runs of consecutive centres along the trajectory
        // (one band of `M⁻¹` for all).
        let mut order: Vec<usize> = (0..n).collect();
        if places.len() == n {
            order.sort_by_key(|&k| (places[k], k));
        }
        let widths = [1, RUN_WIDTHS[0], RUN_WIDTHS[1]];
        let residuals = net.leave_runs_out_residuals(&order, &widths);
        let mut singles = vec![None; n];
        for (&k, run) in order.iter().zip(&residuals[0]) {
            singles[k] = run.as_ref().map(|r| r[0]);
        }
        let run_rate = run_rate(
            net,
            neighbourhoods,
            &order,
            &widths[1..],
            &residuals[1..],
            rms,
            power,
        );
        let mut rate = 0.0_f64;
        let mut slope = 0.0_f64;
        let mut complete = n >= 2;
        for (k, r) in singles.iter().enumerate() {
            let (j, d) = nearest_other(k);
            if d > 0.0 && d.is_finite() && values.len() == n {
                let change = squared_distance(values[k].as_ref(), values[j].as_ref()).sqrt() / rms;
                if change.is_finite() {
                    slope = slope.max(change / d);
                }
            }
            match r {
                Some(r) if d > 0.0 && d.is_finite() => {
                    rate = rate.max(r / rms / d.powf(power));
                }
                _ => complete = false,
            }
        }
        for &(x, error) in witnesses {
            let d = nearest_distance(centres, x);
            if d > 0.0 && d.is_finite() && error.is_finite() {
                rate = rate.max(error / d.powf(power));
            }
        }
        let bound = |rate: Option<f64>, source| Self {
            floor,
            rate: rate.map(|r| (BOUND_SAFETY * r).max(run_rate)),
            power,
            slope,
            ceiling,
            source,
        };
        if complete && rate.is_finite() {
            return bound(Some(rate), BoundSource::LeaveOneOut);
        }
        // Cautious: the steepest change between two centres, never below what the leave-outs
        // that could be computed gave.
        let mut steepest = if rate.is_finite() { rate } else { 0.0 };
        let mut pairs = false;
        for i in 0..n {
            for j in 0..i {
                let d = squared_distance(centre(i), centre(j)).sqrt();
                if d > 0.0 {
                    let change =
                        squared_distance(values[i].as_ref(), values[j].as_ref()).sqrt() / rms;
                    steepest = steepest.max(change / d.powf(power));
                    pairs = true;
                }
            }
        }
        let rate = (pairs && steepest.is_finite()).then_some(steepest);
        bound(rate, BoundSource::Cautious)
    }

    /// The bound at `x`, for the network's `centres` (row-major, `x.len()` coordinates each):
    /// the leave-out term at the distance to the nearest centre, plus the lateral term at the
    /// distance to the hull of that centre's neighbourhood ([`ErrorBound`]).
    #[must_use]
    #[inline]
    pub fn at(&self, centres: &[f64], x: &[f64]) -> f64 {
        if self.slope == 0.0 {
            return self.at_distance(nearest_distance(centres, x));
        }
        let (distance, outside) = nearest_and_outside(centres, x);
        self.at_distances(distance, outside)
    }

    /// The bound at a parameter whose nearest centre lies `distance` away and that lies
    /// inside the hull of that centre's neighbourhood: the leave-out term alone.
    #[must_use]
    #[inline]
    pub fn at_distance(&self, distance: f64) -> f64 {
        self.at_distances(distance, 0.0)
    }

    /// The bound at a parameter whose nearest centre lies `distance` away, `outside` from the
    /// hull of that centre's neighbourhood (at most `distance`).
    #[must_use]
    #[inline]
    pub fn at_distances(&self, distance: f64, outside: f64) -> f64 {
        if distance <= 0.0 {
            return self.floor;
        }
        match self.rate {
            Some(rate) => {
                let grown = rate
                    * match self.power {
                        0.5 => distance.sqrt(),
                        1.0 => distance,
                        p => distance.powf(p),
                    };
                let lateral = if outside > 0.0 {
                    self.slope * outside.min(distance)
                } else {
                    0.0
                };
                // Also maps an overflow (or NaN from ∞ · 0) to the ceiling.
                let b = self.floor + grown + lateral;
                if b < self.ceiling { b } else { self.ceiling }
            }
            None => self.ceiling,
        }
    }

    /// The bound at the centres themselves: how far the network misses them.
    #[must_use]
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The rate: the bound grows by `rate · d^p` at a distance `d` from the nearest centre
    /// (`p` = [`ErrorBound::power`]); `None` for a set of one centre, whose bound away from it
    /// is the ceiling.
    #[must_use]
    pub fn rate(&self) -> Option<f64> {
        self.rate
    }

    /// The power `p` of the distance ([`bound_power`] of the network's kernel).
    #[must_use]
    pub fn power(&self) -> f64 {
        self.power
    }

    /// The most the bound can be: the largest distance between two of the examples'
    /// appearances.
    #[must_use]
    pub fn ceiling(&self) -> f64 {
        self.ceiling
    }

    /// How the rate was estimated.
    #[must_use]
    pub fn source(&self) -> BoundSource {
        self.source
    }

    /// The distance from the nearest centre at which the leave-out part of the bound reaches
    /// `limit` (infinite when it never does, 0 when the floor is already above it): within it,
    /// a parameter amid the centres ([`Self::at_distance`]) is within `limit`.
    #[must_use]
    pub fn reach(&self, limit: f64) -> f64 {
        if self.floor >= limit {
            return 0.0;
        }
        if self.ceiling < limit {
            return f64::INFINITY;
        }
        match self.rate {
            Some(rate) if rate > 0.0 => ((limit - self.floor) / rate).powf(1.0 / self.power),
            Some(_) => f64::INFINITY,
            None => 0.0,
        }
    }

    /// The slope of the lateral term: the steepest change of appearance per unit of
    /// parameter between a centre and its nearest other one.
    #[must_use]
    pub fn slope(&self) -> f64 {
        self.slope
    }
}

/// The steepest `r / d^p` over runs of consecutive centres left out at once: `runs[i]` holds
/// the residuals of the runs of `widths[i]` centres along `order`
/// ([`Rbf::leave_runs_out_residuals`]), `r` a left-out centre's miss (RMS over its `rms²`
/// points) and `d` its distance to the nearest centre left in. 0 where no run could be left
/// out.
fn run_rate(
    net: &Rbf,
    neighbourhoods: &Neighbourhoods,
    order: &[usize],
    widths: &[usize],
    runs: &[Vec<Option<Vec<f64>>>],
    rms: f64,
    power: f64,
) -> f64 {
    let (n, dim) = (net.n_centres(), net.dim());
    let centres = net.centres();
    let centre = |k: usize| &centres[k * dim..(k + 1) * dim];
    let mut rate = 0.0_f64;
    for (&width, runs) in widths.iter().zip(runs) {
        for (s, run) in runs.iter().enumerate() {
            let Some(run) = run else { continue };
            let left_out = &order[s..s + width];
            for (&k, &r) in left_out.iter().zip(run) {
                // The nearest centre left in is the first of `k`'s nearest others outside
                // the run, when one of them is.
                let nearest = neighbourhoods
                    .others(k)
                    .find(|j| !left_out.contains(j))
                    .map_or_else(
                        || {
                            (0..n)
                                .filter(|j| !left_out.contains(j))
                                .map(|j| squared_distance(centre(k), centre(j)))
                                .fold(f64::INFINITY, f64::min)
                        },
                        |j| squared_distance(centre(k), centre(j)),
                    );
                let d = nearest.sqrt();
                if d > 0.0 && d.is_finite() {
                    let ratio = r / rms / d.powf(power);
                    if ratio.is_finite() {
                        rate = rate.max(ratio);
                    }
                }
            }
        }
    }
    rate
}

/// An upper bound on the largest RMS distance between two of `appearances` (each of `width`
/// values, two per point): twice the largest distance from their mean, by the triangle
/// inequality.
#[must_use]
pub(crate) fn appearance_diameter<'a>(appearances: impl Iterator<Item = &'a [f64]> + Clone) -> f64 {
    let mut mean: Vec<f64> = Vec::new();
    let mut count = 0_usize;
    for a in appearances.clone() {
        if mean.is_empty() {
            mean = vec![0.0; a.len()];
        }
        for (m, v) in mean.iter_mut().zip(a) {
            *m += v;
        }
        count += 1;
    }
    if count == 0 {
        return 0.0;
    }
    for m in &mut mean {
        *m /= count as f64;
    }
    let points = (mean.len() / 2).max(1) as f64;
    let farthest = appearances
        .map(|a| squared_distance(a, &mean))
        .fold(0.0_f64, f64::max);
    2.0 * (farthest / points).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Kernel, RbfParams, Tail};

    /// A smooth field on a grid of spacing `h`, two outputs (one point).
    fn grid_fit(h: f64) -> (Rbf, Vec<[f64; 2]>) {
        let mut centres = Vec::new();
        let mut values = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                let (x, y) = (f64::from(i) * h, f64::from(j) * h);
                centres.push([x, y]);
                values.push([(x * 0.3).sin() * 10.0, (y * 0.2).cos() * 10.0 + x]);
            }
        }
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        (Rbf::fit(&params, &centres, &values).unwrap(), values)
    }

    #[test]
    fn leave_one_out_residuals_match_refits() {
        let (net, values) = grid_fit(1.0);
        let residuals = net.leave_one_out_residuals();
        let centres: Vec<[f64; 2]> = net.centres().chunks(2).map(|c| [c[0], c[1]]).collect();
        for k in [0, 7, 20, 35] {
            let keep: Vec<usize> = (0..centres.len()).filter(|&j| j != k).collect();
            let c: Vec<[f64; 2]> = keep.iter().map(|&j| centres[j]).collect();
            let v: Vec<[f64; 2]> = keep.iter().map(|&j| values[j]).collect();
            let refit = Rbf::fit(&net.params(), &c, &v).unwrap();
            let got = refit.eval(&centres[k]).unwrap();
            let want = ((got[0] - values[k][0]).powi(2) + (got[1] - values[k][1]).powi(2)).sqrt();
            let r = residuals[k].unwrap();
            assert!(
                (r - want).abs() <= 1e-9 * want.max(1.0),
                "{k}: {r} against {want}"
            );
        }
    }

    #[test]
    fn the_bound_grows_from_the_floor_to_the_ceiling() {
        let (net, values) = grid_fit(1.0);
        let b = ErrorBound::estimate(&net, &values, &[], &[], 1e-6, 50.0);
        assert_eq!(b.source(), BoundSource::LeaveOneOut);
        assert_eq!(b.at_distance(0.0), 1e-6);
        // The floor is at least the appearances' rounding.
        assert_eq!(
            ErrorBound::estimate(&net, &values, &[], &[], 0.0, 50.0).floor(),
            50.0 * FLOOR_OF_CEILING
        );
        let rate = b.rate().unwrap();
        assert!(rate > 0.0);
        assert!(b.at_distance(0.5) < b.at_distance(1.0));
        assert_eq!(b.at_distance(1e6), 50.0);
        assert_eq!(b.at_distance(f64::INFINITY), 50.0);
        let reach = b.reach(0.1);
        assert!((b.at_distance(reach) - 0.1).abs() < 1e-9);
    }

    #[test]
    fn a_left_out_centre_is_missed_by_no_more_than_the_bound() {
        // The bound at a left-out centre's own gap covers the refitted network's miss there,
        // with the safety factor to spare.
        let (net, values) = grid_fit(1.0);
        let b = ErrorBound::estimate(&net, &values, &[], &[], 0.0, f64::INFINITY);
        let mut tightest = f64::INFINITY;
        // One point: the RMS is the norm. Every centre's nearest neighbour is 1 away.
        for r in net.leave_one_out_residuals() {
            tightest = tightest.min(b.at_distance(1.0) / r.unwrap());
        }
        assert!((tightest - BOUND_SAFETY).abs() < 1e-9, "{tightest}");
        // A quarter of the gap: half the bound (the linear kernel's square root).
        assert!((b.at_distance(0.25) - b.at_distance(1.0) / 2.0).abs() < 1e-12);
        assert_eq!(b.at(net.centres(), &[0.25, 0.0]), b.at_distance(0.25));
    }

    #[test]
    fn a_left_out_run_of_a_trajectory_is_missed_by_no_more_than_the_bound() {
        // A short bent path, in a shuffled centre order, whose figure bends faster than single
        // leave-outs show: they see holes of one step, runs the longer holes a trajectory
        // leaves.
        let n = 10;
        let mut order: Vec<usize> = (0..n).map(|i| (i * 3) % n).collect();
        order.reverse();
        let at = |t: f64| [t, 0.3 * t * t];
        let centres: Vec<[f64; 2]> = order.iter().map(|&t| at(t as f64 * 0.2)).collect();
        let values: Vec<[f64; 2]> = centres
            .iter()
            .map(|c| [c[0] * c[0], c[0] * c[0] * c[0]])
            .collect();
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let net = Rbf::fit(&params, &centres, &values).unwrap();
        let b = ErrorBound::estimate(&net, &values, &order, &[], 0.0, f64::INFINITY);
        assert_eq!(b.source(), BoundSource::LeaveOneOut);
        // The runs decide the rate here: above the single leave-outs' with its safety factor.
        let single = net
            .leave_one_out_residuals()
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let d = (0..n)
                    .filter(|&j| j != k)
                    .map(|j| squared_distance(&centres[k], &centres[j]))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                r.unwrap() / d.sqrt()
            })
            .fold(0.0, f64::max);
        assert!(
            b.rate().unwrap() > 1.2 * BOUND_SAFETY * single,
            "{b:?} {single}"
        );
        // In trajectory order, every run of each width left out and refitted: the bound at
        // each left-out centre's distance from the centres left covers its miss.
        let path: Vec<usize> = {
            let mut p: Vec<usize> = (0..n).collect();
            p.sort_by_key(|&k| order[k]);
            p
        };
        for width in RUN_WIDTHS {
            for run in path.windows(width) {
                let keep: Vec<usize> = (0..n).filter(|j| !run.contains(j)).collect();
                let c: Vec<[f64; 2]> = keep.iter().map(|&j| centres[j]).collect();
                let v: Vec<[f64; 2]> = keep.iter().map(|&j| values[j]).collect();
                let refit = Rbf::fit(&params, &c, &v).unwrap();
                for &k in run {
                    let y = refit.eval(&centres[k]).unwrap();
                    let miss =
                        ((y[0] - values[k][0]).powi(2) + (y[1] - values[k][1]).powi(2)).sqrt();
                    let d = c
                        .iter()
                        .map(|q| squared_distance(q, &centres[k]))
                        .fold(f64::INFINITY, f64::min)
                        .sqrt();
                    assert!(
                        b.at_distance(d) >= miss * (1.0 - 1e-9),
                        "run {run:?}: miss {miss} above {}",
                        b.at_distance(d)
                    );
                }
            }
        }
    }

    #[test]
    fn too_few_centres_give_the_cautious_bound() {
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let centres = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let values = [[0.0, 0.0], [1.0, 0.0], [0.0, 3.0]];
        let net = Rbf::fit(&params, &centres, &values).unwrap();
        let b = ErrorBound::estimate(&net, &values, &[], &[], 0.0, f64::INFINITY);
        assert_eq!(b.source(), BoundSource::Cautious);
        // The steepest change: 3 over a distance of 1, one point.
        assert!(
            (b.rate().unwrap() - 3.0 * BOUND_SAFETY).abs() < 1e-12,
            "{b:?}"
        );

        let single = Rbf::fit(
            &RbfParams::new(Kernel::Linear),
            &[[0.0, 0.0]],
            &[[1.0, 2.0]],
        )
        .unwrap();
        let b = ErrorBound::estimate(&single, &[[1.0, 2.0]], &[], &[], 0.0, 7.0);
        assert_eq!((b.source(), b.rate()), (BoundSource::Cautious, None));
        assert_eq!(b.at_distance(0.0), 7.0 * FLOOR_OF_CEILING);
        assert_eq!(b.at_distance(1e-3), 7.0);
        assert_eq!(b.at(&[0.0, 0.0], &[0.0, 0.5]), 7.0);
    }

    /// Beside a curve of centres the bound grows with the distance off the curve at the
    /// figure's rate of change, which no leave-out sees; amid a cloud of centres that term is
    /// zero.
    #[test]
    fn the_lateral_term_grows_off_a_curve_and_vanishes_amid_a_cloud() {
        // A slightly bent row of centres; the value changes by 2 per unit along it.
        let row: Vec<[f64; 2]> = (0..12)
            .map(|i| {
                let t = f64::from(i);
                [t, 0.01 * t * t]
            })
            .collect();
        let values: Vec<[f64; 2]> = row.iter().map(|c| [2.0 * c[0], 0.0]).collect();
        let params = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let net = Rbf::fit(&params, &row, &values).unwrap();
        let b = ErrorBound::estimate(&net, &values, &[], &[], 0.0, f64::INFINITY);
        assert!((b.slope() - 2.0).abs() < 0.05, "{}", b.slope());
        let centres = net.centres();
        let table = Neighbourhoods::new(centres, 2);
        // Off its outer side (its hull's inner side holds the chords).
        for h in [0.25, 0.5, 1.0] {
            let x = [5.5, 0.01 * 5.5 * 5.5 - h];
            let (d, outside) = Near::distances(table.near(centres, &x));
            assert!((outside - h).abs() < 0.05 * h + 0.01, "h {h}: {outside}");
            assert_eq!((d, outside), nearest_and_outside(centres, &x));
            assert!(b.at(centres, &x) >= b.at_distance(d) + 1.9 * h);
        }
        // On the curve, between two centres: the leave-out term alone.
        let on = [5.5, 0.01 * 5.5 * 5.5];
        let (d, outside) = Near::distances(table.near(centres, &on));
        assert!(outside < 0.02, "{outside}");
        assert!((b.at(centres, &on) - b.at_distances(d, outside)).abs() < 1e-12);
        // Amid a grid of centres, every point is inside its nearest centre's neighbourhood.
        let (grid, values) = grid_fit(1.0);
        let g = ErrorBound::estimate(&grid, &values, &[], &[], 0.0, f64::INFINITY);
        let table = Neighbourhoods::new(grid.centres(), 2);
        for x in [[1.3, 2.6], [2.5, 2.5], [3.9, 1.1], [4.5, 4.2]] {
            let (d, outside) = Near::distances(table.near(grid.centres(), &x));
            assert_eq!(outside, 0.0, "{x:?}");
            assert_eq!(g.at(grid.centres(), &x), g.at_distance(d));
            assert_eq!((d, outside), nearest_and_outside(grid.centres(), &x));
        }
        // Outside the grid, the lateral term is the distance to it.
        let (_, outside) = Near::distances(table.near(grid.centres(), &[2.5, 6.0]));
        assert!((outside - 1.0).abs() < 1e-9, "{outside}");
    }

    #[test]
    fn nearest_distance_matches_a_scan() {
        let centres: Vec<f64> = (0..23)
            .flat_map(|i| [f64::from(i) * 0.7, f64::from(i % 5)])
            .collect();
        for x in [[3.1, 2.2], [-4.0, 0.0], [100.0, -3.0]] {
            let want = centres
                .chunks(2)
                .map(|c| squared_distance(c, &x))
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert_eq!(nearest_distance(&centres, &x), want);
        }
        let three: Vec<f64> = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        assert_eq!(nearest_distance(&three, &[1.0, 1.0, 2.0]), 1.0);
        assert_eq!(nearest_distance(&[], &[1.0, 1.0]), f64::INFINITY);
    }

    #[test]
    fn the_diameter_bounds_every_pair() {
        let a: Vec<Vec<f64>> = (0..9)
            .map(|i| vec![f64::from(i), f64::from(i * i % 7), -f64::from(i), 2.0])
            .collect();
        let diameter = appearance_diameter(a.iter().map(Vec::as_slice));
        for x in &a {
            for y in &a {
                assert!((squared_distance(x, y) / 2.0).sqrt() <= diameter);
            }
        }
    }
}
