//! A hull's vertices: the ends of an interval, a polytope's extreme points by Wolfe's algorithm.
//!
//! In span coordinates. A polytope's vertices keep the witnesses that let a grown hull
//! ([`Hull::extended`]) skip their tests.

use super::{Hull, Shape};
use crate::region::points::dist2;
use crate::region::span::AffineSpan;
use crate::region::wolfe::nearest_in_hull;

/// Why a vertex of a polytope is one: every other point lies at least `margin` below it
/// along the unit direction `normal` (span coordinates). So it is farther than `margin` from
/// the hull of the others, and stays a vertex among more points as long as each lies that
/// far below it too.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Witness {
    normal: Vec<f64>,
    margin: f64,
}

/// What a hull of fewer of the points says about the vertices ([`Hull::extended`]).
pub(super) struct Before<'a> {
    /// The only points that can be vertices, ascending: the earlier hull's vertices, then
    /// every point after the earlier hull's.
    candidates: Vec<usize>,
    /// The earlier hull's witnesses, by vertex (its first vertices among `candidates`),
    /// where its span coordinates are these.
    witnesses: Option<&'a [Witness]>,
    /// The first point after the earlier hull's.
    first_new: usize,
}

impl Hull {
    /// What this hull says about the vertices of a hull of its points and then more, `len`
    /// in all (in `span`, with representatives `reps` of the duplicates within `eps`): only
    /// its vertices and the points after its own can be vertices. `None` when that does not
    /// follow: another span dimension, a smaller tolerance, or other duplicates among this
    /// hull's points.
    pub(super) fn before_extending(
        &self,
        span: &AffineSpan,
        reps: &[usize],
        eps: f64,
        len: usize,
    ) -> Option<Before<'_>> {
        let Shape::Polytope {
            witnesses,
            reps: old_reps,
            ..
        } = &self.shape
        else {
            return None;
        };
        let n = self.len();
        let same_reps = reps.iter().take_while(|&&r| r < n).eq(old_reps.iter());
        if self.span.k() != span.k() || eps < 0.5 * self.tol || !same_reps {
            return None;
        }
        let mut candidates = self.vertices.clone();
        candidates.extend(n..len);
        Some(Before {
            candidates,
            witnesses: (self.span == *span).then_some(witnesses.as_slice()),
            first_new: n,
        })
    }
}

/// Interval along a 1-D span: the lowest index within `eps` of each end stands for it.
pub(super) fn interval(t: &[f64], eps: f64) -> (Shape, Vec<usize>) {
    let (mut lo, mut hi) = (t[0], t[0]);
    for &v in t {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let first_near = |x: f64| t.iter().position(|&v| (v - x).abs() <= eps).unwrap_or(0);
    (
        Shape::Interval { lo, hi },
        vec![first_near(lo), first_near(hi)],
    )
}

/// General method: deduplicate (lowest index first), then keep the points whose distance to
/// the hull of the other representatives exceeds `eps` (Wolfe's algorithm).
///
/// With `before` ([`Hull::extended`]) only its candidates are tested, and an earlier vertex
/// whose witness still holds over the new points is kept without Wolfe's algorithm: its
/// distance to the hull of the others is at least the witness's margin, so the test would
/// keep it too.
pub(super) fn polytope(
    coords: &[f64],
    k: usize,
    eps: f64,
    reps: Vec<usize>,
    before: Option<&Before<'_>>,
) -> (Shape, Vec<usize>) {
    let row = |i: usize| &coords[i * k..(i + 1) * k];
    if reps.len() == 1 {
        let shape = Shape::Polytope {
            k,
            coords: row(reps[0]).to_vec(),
            witnesses: Vec::new(),
            reps: reps.clone(),
        };
        return (shape, reps);
    }
    let mut near = vec![0.0; k];
    let mut vertices = Vec::new();
    let mut witnesses = Vec::new();
    for &i in &reps {
        // The earlier witness of `i`, with the first point it has not seen.
        let old = match before {
            Some(b) => match b.candidates.binary_search(&i) {
                Err(_) => continue,
                Ok(at) if i < b.first_new => b
                    .witnesses
                    .and_then(|w| w.get(at))
                    .map(|w| (w, b.first_new)),
                Ok(_) => None,
            },
            None => None,
        };
        if let Some((w, first_new)) = old {
            let fresh = reps.iter().copied().filter(|&j| j >= first_new);
            let m = w.margin.min(lowest_below(coords, k, i, &w.normal, fresh));
            if m > eps {
                vertices.push(i);
                witnesses.push(Witness {
                    normal: w.normal.clone(),
                    margin: m,
                });
                continue;
            }
        }
        let d = nearest_in_hull(coords, k, &reps, Some(i), row(i), &mut near);
        if d > eps {
            let normal: Vec<f64> = row(i).iter().zip(&near).map(|(p, q)| (p - q) / d).collect();
            let m = lowest_below(coords, k, i, &normal, reps.iter().copied());
            vertices.push(i);
            witnesses.push(Witness { normal, margin: m });
        }
    }
    let vcoords = vertices
        .iter()
        .flat_map(|&i| row(i).iter().copied())
        .collect();
    let shape = Shape::Polytope {
        k,
        coords: vcoords,
        witnesses,
        reps,
    };
    (shape, vertices)
}

/// How far the lowest of the points `others` of `coords` (rows of `k`), point `i` aside, lies
/// below point `i` along `normal`.
fn lowest_below(
    coords: &[f64],
    k: usize,
    i: usize,
    normal: &[f64],
    others: impl Iterator<Item = usize>,
) -> f64 {
    let row = |j: usize| &coords[j * k..(j + 1) * k];
    others
        .filter(|&j| j != i)
        .map(|j| {
            normal
                .iter()
                .zip(row(i).iter().zip(row(j)))
                .map(|(n, (a, b))| n * (a - b))
                .sum::<f64>()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The points of `coords` (rows of `k`) that stand for their duplicates: each point with no
/// earlier representative within `eps`, in order.
pub(super) fn representatives(coords: &[f64], k: usize, eps: f64) -> Vec<usize> {
    let row = |i: usize| &coords[i * k..(i + 1) * k];
    let eps2 = eps * eps;
    let mut reps: Vec<usize> = Vec::new();
    for i in 0..coords.len() / k {
        if !reps.iter().any(|&r| dist2(row(r), row(i)) <= eps2) {
            reps.push(i);
        }
    }
    reps
}
