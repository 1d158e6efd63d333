//! The learning problem: parameters and appearance vectors of the examples, and the
//! paper's criterion `E(s, p) = max(E_I(s ∪ {p}), E_E(s, p))` over them.

use std::ops::ControlFlow;

use super::error::SetError;
use crate::example::ExampleSeq;
use crate::rbf::{Bordered, Rbf, RbfError, RbfParams};
use crate::region::Hull;

/// Examples flattened for learning: row-major parameters (`n × d`) and appearances (`n × m`).
///
/// The appearance of an example is its contour `[x0, y0, x1, y1, …]`; the appearance norm is
/// the RMS distance between corresponding points, `‖Δy‖₂ / √P` for `P` points, so `ε` is in
/// the shape's units (pixels).
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    dim: usize,
    width: usize,
    params: Vec<f64>,
    appearance: Vec<f64>,
    norm_scale: f64,
    /// Points per part of the shapes, in draw order.
    parts: Vec<usize>,
}

impl Problem {
    pub(crate) fn new(examples: &ExampleSeq) -> Self {
        let dim = examples.param_dim();
        let points = examples.shape_len();
        let mut params = Vec::with_capacity(examples.len() * dim);
        let mut appearance = Vec::with_capacity(examples.len() * 2 * points);
        for ex in examples.examples() {
            params.extend_from_slice(&ex.param);
            appearance.extend(ex.shape.iter().flat_map(|p| [p.x, p.y]));
        }
        Self {
            dim,
            width: 2 * points,
            params,
            appearance,
            norm_scale: 1.0 / (points as f64).sqrt(),
            parts: examples.parts().to_vec(),
        }
    }

    /// A problem with no example (what an empty incremental learner holds).
    pub(crate) fn empty() -> Self {
        Self {
            dim: 1,
            width: 0,
            params: Vec::new(),
            appearance: Vec::new(),
            norm_scale: 1.0,
            parts: Vec::new(),
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.params.len() / self.dim
    }

    pub(crate) fn dim(&self) -> usize {
        self.dim
    }

    pub(crate) fn width(&self) -> usize {
        self.width
    }

    /// Points per part of the shapes, in draw order.
    pub(crate) fn parts(&self) -> &[usize] {
        &self.parts
    }

    pub(crate) fn param(&self, i: usize) -> &[f64] {
        &self.params[i * self.dim..(i + 1) * self.dim]
    }

    pub(crate) fn appearance(&self, i: usize) -> &[f64] {
        &self.appearance[i * self.width..(i + 1) * self.width]
    }

    /// Median parameter distance between consecutive examples (1 when there are fewer than
    /// two, or when every step is zero).
    pub(crate) fn median_step(&self) -> f64 {
        crate::example::median_step((0..self.len()).map(|i| self.param(i)))
    }

    /// The appearance norm of `a − b`.
    pub(crate) fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let sq: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
        sq.sqrt() * self.norm_scale
    }

    /// Whether `distance(a, b) < limit`, exactly as that comparison decides it, but stopping
    /// as soon as the partial sum of squares alone reaches `limit` (it only grows, and so does
    /// its root).
    pub(crate) fn is_within(&self, a: &[f64], b: &[f64], limit: f64) -> bool {
        const CHUNK: usize = 16;
        let mut sq = 0.0;
        for (ca, cb) in a.chunks(CHUNK).zip(b.chunks(CHUNK)) {
            for (x, y) in ca.iter().zip(cb) {
                sq += (x - y) * (x - y);
            }
            if sq.sqrt() * self.norm_scale >= limit {
                return false;
            }
        }
        sq.sqrt() * self.norm_scale < limit
    }

    /// Appends `param`/`shape_flat` as a new example.
    pub(crate) fn push(&mut self, param: &[f64], appearance: &[f64]) {
        self.params.extend_from_slice(param);
        self.appearance.extend_from_slice(appearance);
    }

    /// The examples `keep` (indices, ascending) as a problem of their own, in that order.
    pub(crate) fn subset(&self, keep: &[usize]) -> Self {
        let mut params = Vec::with_capacity(keep.len() * self.dim);
        let mut appearance = Vec::with_capacity(keep.len() * self.width);
        for &i in keep {
            params.extend_from_slice(self.param(i));
            appearance.extend_from_slice(self.appearance(i));
        }
        Self {
            dim: self.dim,
            width: self.width,
            params,
            appearance,
            norm_scale: self.norm_scale,
            parts: self.parts.clone(),
        }
    }

    /// Pairs `(i, j)`, `i < j`, of examples whose parameters lie within `tol` of each other
    /// (Euclidean), ascending.
    pub(crate) fn near_pairs(&self, tol: f64) -> Vec<(usize, usize)> {
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.sort_by(|&a, &b| {
            self.param(a)[0]
                .total_cmp(&self.param(b)[0])
                .then(a.cmp(&b))
        });
        let mut pairs = Vec::new();
        for (k, &i) in order.iter().enumerate() {
            // Only examples within `tol` along the first axis can be within `tol`.
            for &j in order[k + 1..]
                .iter()
                .take_while(|&&j| self.param(j)[0] - self.param(i)[0] <= tol)
            {
                let d2: f64 = self
                    .param(i)
                    .iter()
                    .zip(self.param(j))
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                if d2.sqrt() <= tol {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
        pairs.sort_unstable();
        pairs
    }

    /// The diagonal of the parameters' bounding box (0 for one example or all equal).
    pub(crate) fn param_diagonal(&self) -> f64 {
        let mut lo = vec![f64::INFINITY; self.dim];
        let mut hi = vec![f64::NEG_INFINITY; self.dim];
        for p in self.params.chunks_exact(self.dim) {
            for k in 0..self.dim {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        lo.iter()
            .zip(&hi)
            .map(|(l, h)| (h - l) * (h - l))
            .sum::<f64>()
            .sqrt()
    }

    /// Fits the network of `centres` (global indices).
    pub(crate) fn fit(&self, rbf: &RbfParams, centres: &[usize]) -> Result<Rbf, RbfError> {
        let params: Vec<&[f64]> = centres.iter().map(|&i| self.param(i)).collect();
        let values: Vec<&[f64]> = centres.iter().map(|&i| self.appearance(i)).collect();
        Rbf::fit(rbf, &params, &values)
    }

    /// Error of `net`'s prediction at example `i`, using `scratch` as the output buffer.
    fn error_at(&self, net: &Rbf, i: usize, scratch: &mut [f64]) -> Result<f64, SetError> {
        net.eval_into(self.param(i), scratch)?;
        Ok(self.distance(scratch, self.appearance(i)))
    }

    /// The errors of `net`'s predictions at `count` points, `at(k)` giving point `k`'s
    /// parameter and the appearance to compare with, passed to `each` in order until it
    /// breaks; evaluated as [`Self::for_each_prediction`] evaluates them.
    pub(crate) fn for_each_error<'a>(
        &self,
        net: &Rbf,
        count: usize,
        at: impl Fn(usize) -> (&'a [f64], &'a [f64]),
        mut each: impl FnMut(usize, f64) -> ControlFlow<()>,
    ) -> Result<(), SetError> {
        self.for_each_prediction(
            net,
            count,
            |k| at(k).0,
            |k, y| each(k, self.distance(y, at(k).1)),
        )
    }

    /// `net`'s predictions at `count` parameters, `at(k)` giving parameter `k`, passed to
    /// `each` in order until it breaks. Evaluated four at a time ([`Rbf::eval4_into`]), but
    /// each prediction is what one evaluation gives, and an evaluation error is returned only
    /// where one at a time would have reached it.
    pub(crate) fn for_each_prediction<'a>(
        &self,
        net: &Rbf,
        count: usize,
        at: impl Fn(usize) -> &'a [f64],
        mut each: impl FnMut(usize, &[f64]) -> ControlFlow<()>,
    ) -> Result<(), SetError> {
        let w = self.width;
        let mut out = vec![0.0; 4 * w];
        let mut k = 0;
        while k < count {
            if k + 4 <= count {
                let xs = [at(k), at(k + 1), at(k + 2), at(k + 3)];
                if net.eval4_into(xs, &mut out).is_ok() {
                    for r in 0..4 {
                        if each(k + r, &out[r * w..(r + 1) * w]).is_break() {
                            return Ok(());
                        }
                    }
                    k += 4;
                    continue;
                }
            }
            // The last few, or a group with a failed evaluation: one at a time.
            net.eval_into(at(k), &mut out[..w])?;
            if each(k, &out[..w]).is_break() {
                return Ok(());
            }
            k += 1;
        }
        Ok(())
    }

    /// [`Self::evaluate_hull`] with the hull built from scratch.
    #[cfg(test)]
    pub(crate) fn evaluate(
        &self,
        rbf: &RbfParams,
        members: Vec<usize>,
        epsilon: f64,
    ) -> Result<Option<Candidate>, SetError> {
        let hull = self.hull_of(&members, None)?;
        self.evaluate_hull(rbf, members, hull, epsilon)
    }

    /// The hull of the parameters of `members`. Given `shorter`, the hull of all but the last
    /// of them, it is grown by that one ([`Hull::extended`], which in 3 or more dimensions
    /// tests only `shorter`'s vertices and the new point); otherwise built from scratch. The
    /// hull is the same either way.
    pub(crate) fn hull_of(
        &self,
        members: &[usize],
        shorter: Option<&Hull>,
    ) -> Result<Hull, SetError> {
        let points: Vec<&[f64]> = members.iter().map(|&i| self.param(i)).collect();
        Ok(match shorter {
            Some(h) => h.extended(&points)?,
            None => Hull::try_new(&points)?,
        })
    }

    /// Evaluates the set `members` (global indices), given `hull`, the hull of their
    /// parameters ([`Self::hull_of`]): the network on the hull members, and `E_I`. Returns
    /// `None` when the set cannot be used: empty interior, or hull members that do not
    /// determine the network (too few, or affinely dependent for the tail). Stops early,
    /// returning `None`, as soon as an interior error reaches `epsilon`.
    pub(crate) fn evaluate_hull(
        &self,
        rbf: &RbfParams,
        members: Vec<usize>,
        hull: Hull,
        epsilon: f64,
    ) -> Result<Option<Candidate>, SetError> {
        if hull.interior().is_empty() {
            return Ok(None);
        }
        let Some(network) = self.network_on(rbf, &members, &hull, None)? else {
            return Ok(None);
        };
        self.evaluate_network(members, hull, network, epsilon)
    }

    /// The network on the vertices of `hull`, the hull of `members`' parameters: bordered
    /// from `previous`, the network on the vertices of the hull of all members but the last,
    /// where the hull only gained that last member ([`Rbf::bordered`]); fitted otherwise, or
    /// where bordering declines. `None` where the vertices do not determine a network (too
    /// few, or affinely dependent for the tail).
    pub(crate) fn network_on(
        &self,
        rbf: &RbfParams,
        members: &[usize],
        hull: &Hull,
        previous: Option<&HullNetwork>,
    ) -> Result<Option<HullNetwork>, SetError> {
        let hull_members: Vec<usize> = hull.vertices().iter().map(|&v| members[v]).collect();
        if let Some(prev) = previous
            && let Some((&last, first)) = hull_members.split_last()
            && members.last() == Some(&last)
            && first == prev.hull_members.as_slice()
            && let Some((net, kept)) = prev.net.bordered(
                prev.bordered.as_ref(),
                self.param(last),
                self.appearance(last),
            )
        {
            return Ok(Some(HullNetwork {
                hull_members,
                net,
                bordered: Some(kept),
            }));
        }
        match self.fit(rbf, &hull_members) {
            Ok(net) => Ok(Some(HullNetwork {
                hull_members,
                net,
                bordered: None,
            })),
            Err(RbfError::TooFewCentres { .. } | RbfError::TailRankDeficient { .. }) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }

    /// `E_I` of `network` over the interior of `hull` (of `members`): `None` for an empty
    /// interior, or as soon as an interior error reaches `epsilon`.
    pub(crate) fn interior_error(
        &self,
        network: &HullNetwork,
        members: &[usize],
        hull: &Hull,
        epsilon: f64,
    ) -> Result<Option<f64>, SetError> {
        let interior = hull.interior();
        if interior.is_empty() {
            return Ok(None);
        }
        let mut interior_error = 0.0_f64;
        let mut rejected = false;
        let at = |k: usize| {
            let i = members[interior[k]];
            (self.param(i), self.appearance(i))
        };
        self.for_each_error(&network.net, interior.len(), at, |_, e| {
            rejected = e >= epsilon;
            if rejected {
                return ControlFlow::Break(());
            }
            interior_error = interior_error.max(e);
            ControlFlow::Continue(())
        })?;
        Ok((!rejected).then_some(interior_error))
    }

    /// [`Self::evaluate_hull`] with the network on the hull members given.
    pub(crate) fn evaluate_network(
        &self,
        members: Vec<usize>,
        hull: Hull,
        network: HullNetwork,
        epsilon: f64,
    ) -> Result<Option<Candidate>, SetError> {
        Ok(self
            .interior_error(&network, &members, &hull, epsilon)?
            .map(|interior_error| Candidate::new(members, hull, network, interior_error)))
    }

    /// Tries to add example `p` to `set`: accepted when
    /// `E(s, p) = max(E_I(s ∪ {p}), E_E(s, p)) < epsilon`.
    pub(crate) fn propose(
        &self,
        rbf: &RbfParams,
        set: &Candidate,
        p: usize,
        epsilon: f64,
    ) -> Result<Option<Proposal>, SetError> {
        let mut scratch = vec![0.0; self.width];
        let extrapolation = self.error_at(&set.network.net, p, &mut scratch)?;
        if extrapolation >= epsilon {
            return Ok(None);
        }
        if set.hull.contains(self.param(p)) {
            // `p` lies in the hull of `s`, so it is not extreme in `s ∪ {p}`: the hull, its
            // network and the other interior errors are unchanged.
            return Ok(Some(Proposal::Inside {
                p,
                error: set.interior_error.max(extrapolation),
            }));
        }
        let mut members = set.members.clone();
        members.push(p);
        // The hull was built when the set last grew outwards; the members added since lie in it.
        let points: Vec<&[f64]> = members.iter().map(|&i| self.param(i)).collect();
        let hull = set.hull.extended(&points)?;
        if hull.interior().is_empty() {
            return Ok(None);
        }
        // Where the hull only gains `p`, the network gains it as a centre by bordering.
        let Some(network) = self.network_on(rbf, &members, &hull, Some(&set.network))? else {
            return Ok(None);
        };
        let evaluated = self.evaluate_network(members, hull, network, epsilon)?;
        Ok(evaluated.map(|c| {
            let error = c.interior_error.max(extrapolation);
            Proposal::NewHull(Box::new(c), error)
        }))
    }
}

/// A candidate that passed the criterion, and how it changes the set.
#[derive(Debug)]
pub(crate) enum Proposal {
    /// The candidate falls inside the current hull.
    Inside {
        /// The candidate.
        p: usize,
        /// `E(s, p)`.
        error: f64,
    },
    /// The candidate extends the hull: the whole set was re-evaluated.
    NewHull(Box<Candidate>, f64),
}

impl Proposal {
    /// `E(s, p)`.
    pub(crate) fn error(&self) -> f64 {
        match self {
            Self::Inside { error, .. } | Self::NewHull(_, error) => *error,
        }
    }

    /// Applies the proposal to `set`.
    pub(crate) fn apply(self, set: &mut Candidate) {
        match self {
            Self::Inside { p, error } => {
                // Local hull indices refer to the first members, which appending keeps.
                set.members.push(p);
                set.interior_error = error;
            }
            // `p` is extreme in `s ∪ {p}`, so `E_I` is the re-evaluated set's own.
            Self::NewHull(c, _) => *set = *c,
        }
    }
}

/// A set under construction.
#[derive(Debug, Clone)]
pub(crate) struct Candidate {
    /// Global indices, in the order they were added.
    pub(crate) members: Vec<usize>,
    /// The hull of the members' parameters (local indices into `members`).
    pub(crate) hull: Hull,
    /// The network on the hull members.
    pub(crate) network: HullNetwork,
    /// `E_I(s)`.
    pub(crate) interior_error: f64,
}

impl Candidate {
    pub(crate) fn new(
        members: Vec<usize>,
        hull: Hull,
        network: HullNetwork,
        interior_error: f64,
    ) -> Self {
        Self {
            members,
            hull,
            network,
            interior_error,
        }
    }
}

/// The network on a hull's vertices ([`Problem::network_on`]).
#[derive(Debug, Clone)]
pub(crate) struct HullNetwork {
    /// Global indices of the hull members, `H_x(s)`, in hull order: the network's centres.
    pub(crate) hull_members: Vec<usize>,
    /// The network: fitted, or grown from the previous hull's by bordering
    /// ([`Rbf::bordered`]).
    pub(crate) net: Rbf,
    /// What a bordered `net` keeps for the next bordering; `None` for a fitted one.
    pub(crate) bordered: Option<Bordered>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::toy_examples;

    /// Where a hull only gains its last member, the network on its vertices is the previous
    /// one bordered, and answers as a new fit does; where the previous network is not on the
    /// hull of all but the last member, it is fitted.
    #[test]
    fn a_hull_that_only_gains_its_last_member_borders_its_network() {
        use crate::{Example, ExampleSeq};
        // A helix: every point is a vertex of the hull of those before it.
        let examples: Vec<Example> = (0..24)
            .map(|i| {
                let t = f64::from(i) * 0.5;
                let x = [t.cos(), t.sin(), 0.2 * t];
                let shape = (0..5)
                    .map(|k| {
                        let k = f64::from(k);
                        glam::DVec2::new(x[0] * k + (x[2] * k).sin(), x[1] - k * x[2] * x[0])
                    })
                    .collect();
                Example::new(x.to_vec(), shape)
            })
            .collect();
        let examples = ExampleSeq::new(examples).unwrap();
        let problem = Problem::new(&examples);
        let rbf = RbfParams::new(crate::rbf::Kernel::Linear).with_tail(crate::rbf::Tail::Affine);
        let members: Vec<usize> = (0..12).collect();
        let shorter = problem.hull_of(&members[..11], None).unwrap();
        let previous = problem
            .network_on(&rbf, &members[..11], &shorter, None)
            .unwrap()
            .unwrap();
        assert!(previous.bordered.is_none());
        let hull = problem.hull_of(&members, Some(&shorter)).unwrap();
        assert_eq!(hull.vertices().len(), 12);
        let grown = problem
            .network_on(&rbf, &members, &hull, Some(&previous))
            .unwrap()
            .unwrap();
        assert!(grown.bordered.is_some());
        let fitted = problem
            .network_on(&rbf, &members, &hull, None)
            .unwrap()
            .unwrap();
        assert!(fitted.bordered.is_none());
        assert_eq!(grown.hull_members, fitted.hull_members);
        for e in examples.examples() {
            let (a, b) = (
                grown.net.eval(&e.param).unwrap(),
                fitted.net.eval(&e.param).unwrap(),
            );
            for (u, v) in a.iter().zip(&b) {
                assert!((u - v).abs() <= 1e-9 * (1.0 + v.abs()), "{u} against {v}");
            }
        }
        // The network of another hull is not bordered from.
        let other: Vec<usize> = (1..13).collect();
        let other_hull = problem.hull_of(&other, None).unwrap();
        let refitted = problem
            .network_on(&rbf, &other, &other_hull, Some(&previous))
            .unwrap()
            .unwrap();
        assert!(refitted.bordered.is_none());
    }

    fn grid(x0: f64, x1: f64) -> Vec<[f64; 2]> {
        let mut pts = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                pts.push([
                    x0 + (x1 - x0) * f64::from(i) / 4.0,
                    3.0 + 0.5 * f64::from(j),
                ]);
            }
        }
        pts
    }

    #[test]
    fn a_set_straddling_the_discontinuity_is_rejected() {
        let rbf = crate::sets::LearnParams::new(1.0).rbf;
        let across = Problem::new(&toy_examples(&grid(4.0, 6.0), 5.0));
        assert!(
            across
                .evaluate(&rbf, (0..25).collect(), 0.5)
                .unwrap()
                .is_none()
        );
        let one_side = Problem::new(&toy_examples(&grid(1.0, 3.0), 5.0));
        let c = one_side
            .evaluate(&rbf, (0..25).collect(), 0.5)
            .unwrap()
            .unwrap();
        assert_eq!(c.network.hull_members, vec![0, 4, 20, 24]);
        assert!(c.interior_error < 0.05, "{}", c.interior_error);
    }

    #[test]
    fn errors_four_at_a_time_are_the_errors_one_at_a_time() {
        let rbf = crate::sets::LearnParams::new(1.0).rbf;
        let p = Problem::new(&toy_examples(&grid(1.0, 3.0), 5.0));
        let net = p.fit(&rbf, &[0, 4, 20, 24, 12]).unwrap();
        let mut scratch = vec![0.0; p.width()];
        let one_at_a_time: Vec<f64> = (0..25)
            .map(|i| p.error_at(&net, i, &mut scratch).unwrap())
            .collect();
        for count in [0, 1, 3, 4, 5, 9, 25] {
            let mut errors = Vec::new();
            let at = |k: usize| (p.param(k), p.appearance(k));
            p.for_each_error(&net, count, at, |k, e| {
                errors.push((k, e));
                ControlFlow::Continue(())
            })
            .unwrap();
            let expected: Vec<(usize, f64)> =
                one_at_a_time[..count].iter().copied().enumerate().collect();
            assert_eq!(errors, expected, "count {count}");
        }
        // A break stops the errors, inside a group of four too.
        let mut seen = Vec::new();
        let at = |k: usize| (p.param(k), p.appearance(k));
        p.for_each_error(&net, 25, at, |k, _| {
            seen.push(k);
            if k == 5 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
        assert_eq!(seen, (0..=5).collect::<Vec<_>>());
    }

    #[test]
    fn extending_inside_the_hull_keeps_the_network() {
        let rbf = crate::sets::LearnParams::new(1.0).rbf;
        let p = Problem::new(&toy_examples(&grid(1.0, 3.0), 5.0));
        let mut c = p
            .evaluate(&rbf, vec![0, 4, 20, 24, 6], 0.5)
            .unwrap()
            .unwrap();
        let proposal = p.propose(&rbf, &c, 12, 0.5).unwrap().unwrap();
        assert!(matches!(proposal, Proposal::Inside { p: 12, .. }));
        proposal.apply(&mut c);
        assert_eq!(c.members, vec![0, 4, 20, 24, 6, 12]);
        assert_eq!(c.network.hull_members, vec![0, 4, 20, 24]);
    }

    #[test]
    fn appearance_distance_is_rms_over_points() {
        let p = Problem::new(&toy_examples(&grid(1.0, 3.0), 5.0));
        let a = vec![0.0; 16];
        let mut b = vec![0.0; 16];
        b[0] = 3.0;
        b[1] = 4.0; // one of 8 points moved by 5
        assert!((p.distance(&a, &b) - 5.0 / 8f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn is_within_decides_as_the_distance_does() {
        let p = Problem::new(&toy_examples(&grid(1.0, 3.0), 5.0));
        let a: Vec<f64> = (0..40).map(|k| f64::from(k) * 0.1).collect();
        for k in 0..40 {
            let mut b = a.clone();
            b[k] += 0.7;
            b[39 - k] -= 0.05 * f64::from(k as u32);
            let d = p.distance(&a, &b);
            for limit in [d, d.next_up(), d.next_down(), 0.5 * d, 2.0 * d, 0.0] {
                assert_eq!(p.is_within(&a, &b, limit), d < limit, "k={k} limit={limit}");
            }
        }
        let nan = vec![f64::NAN; 40];
        assert!(!p.is_within(&a, &nan, 1.0));
    }

    #[test]
    fn a_hull_grown_a_member_at_a_time_is_the_hull_built_from_scratch() {
        // 3-D parameters in a deterministic scatter, some inside the others' hull and some
        // repeated, grown one member at a time as the seed searches do.
        let mut state = 7_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 11) as f64 / (1_u64 << 53) as f64
        };
        let params: Vec<Vec<f64>> = (0..60)
            .map(|i| {
                if i % 13 == 12 {
                    vec![0.5, 0.5, 0.5]
                } else {
                    vec![next(), next(), 0.3 * next()]
                }
            })
            .collect();
        let examples = ExampleSeq::new(
            params
                .iter()
                .map(|x| crate::Example::new(x.clone(), vec![glam::DVec2::new(x[0], x[1]); 3]))
                .collect(),
        )
        .unwrap();
        let p = Problem::new(&examples);
        let mut grown: Option<Hull> = None;
        let mut interior = 0;
        for len in 1..=examples.len() {
            let members: Vec<usize> = (0..len).collect();
            let scratch = p.hull_of(&members, None).unwrap();
            let hull = p.hull_of(&members, grown.as_ref()).unwrap();
            assert_eq!(hull.vertices(), scratch.vertices(), "{len} members");
            assert_eq!(hull.interior(), scratch.interior(), "{len} members");
            interior = hull.interior().len();
            grown = Some(hull);
        }
        assert!(interior > 20, "{interior} interior");
    }
}
