//! The centres near a parameter: its nearest one, that centre's neighbourhood
//! ([`Neighbourhoods`]) and how far the parameter lies off its hull, for the bound's terms.

use crate::select::squared_distance;

/// How many centres around a parameter's nearest one span the hull [`Neighbourhoods`]
/// measures against, per parameter component: enough that a parameter amid a cloud of
/// centres lies inside theirs, few enough that one beside a curve of them does not.
const HULL_CENTRES_PER_DIM: usize = 2;

/// The most centres around a nearest one that [`Neighbourhoods`] keeps.
const MAX_HULL_CENTRES: usize = 2 * 8 + 1;

/// Each centre's nearest other centres, for the lateral term of [`ErrorBound::at`]: a
/// parameter lies `h` off what the centres around it span when `h` is its distance to the
/// convex hull of its nearest centre and that centre's `2 · dim + 1` nearest others.
/// Precomputed once per set, so that a query finds them from its nearest centre alone.
#[derive(Debug, Clone, Default)]
pub(crate) struct Neighbourhoods {
    /// Per centre, `per` indices of others, nearest first (`u32::MAX` past the last).
    others: Vec<u32>,
    per: usize,
}

/// A parameter's nearest centre and how far it lies from it and off the hull of its
/// neighbourhood ([`Neighbourhoods`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Near {
    /// The nearest centre's index (the first of equally near ones).
    pub centre: usize,
    /// The distance to it.
    pub distance: f64,
    /// The distance to the hull of its neighbourhood (0 inside; at most `distance`).
    pub outside: f64,
}

impl Near {
    /// `(distance, outside)` of `near`, or of a parameter with no centre at all.
    pub(crate) fn distances(near: Option<Self>) -> (f64, f64) {
        near.map_or((f64::INFINITY, 0.0), |n| (n.distance, n.outside))
    }
}

/// How many others [`Neighbourhoods`] keeps around each centre, in dimension `dim`.
fn neighbours_per_centre(dim: usize) -> usize {
    (HULL_CENTRES_PER_DIM * dim + 1).min(MAX_HULL_CENTRES)
}

/// The `per` nearest other centres of centre `k`, nearest first (fewer where there are
/// fewer), as indices.
fn neighbours_of(centres: &[f64], dim: usize, k: usize, per: usize) -> impl Iterator<Item = usize> {
    k_nearest(centres, &centres[k * dim..(k + 1) * dim], per + 1)
        .into_iter()
        .filter(move |&(d2, i)| d2.is_finite() && i != k)
        .take(per)
        .map(|(_, i)| i)
}

/// [`Near`] for `x`, its nearest centre `nearest` at `distance`, whose neighbourhood is the
/// `count` centres `member(j)` (`member(0)` the nearest itself).
fn near_with(
    centres: &[f64],
    x: &[f64],
    (nearest, distance): (usize, f64),
    member: impl Fn(usize) -> usize,
    count: usize,
) -> Near {
    let dim = x.len();
    let outside = if distance == 0.0 {
        0.0
    } else {
        let centre = |j: usize| &centres[member(j) * dim..(member(j) + 1) * dim];
        outside_hull(&centre, count, x).min(distance)
    };
    Near {
        centre: nearest,
        distance,
        outside,
    }
}

impl Neighbourhoods {
    /// The neighbourhoods of `centres` (row-major, `dim` coordinates each).
    pub(crate) fn new(centres: &[f64], dim: usize) -> Self {
        if dim == 0 {
            return Self::default();
        }
        let per = neighbours_per_centre(dim);
        let n = centres.len() / dim;
        let mut others = Vec::with_capacity(n * per);
        for k in 0..n {
            others.extend(neighbours_of(centres, dim, k, per).map(|i| i as u32));
            others.resize((k + 1) * per, u32::MAX);
        }
        Self { others, per }
    }

    /// Centre `k`'s nearest other centres, nearest first: all the others when there are
    /// fewer than a neighbourhood holds.
    pub(crate) fn others(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        self.row(k).iter().map(|&i| i as usize)
    }

    /// Centre `k`'s nearest other centre, if any.
    pub(crate) fn nearest_other(&self, k: usize) -> Option<usize> {
        self.others(k).next()
    }

    /// Centre `k`'s row of nearest others, without the padding (empty for no such centre).
    #[inline]
    fn row(&self, k: usize) -> &[u32] {
        let row = self
            .others
            .get(k * self.per..(k + 1) * self.per)
            .unwrap_or_default();
        &row[..row.iter().take_while(|&&i| i != u32::MAX).count()]
    }

    /// [`Near`] for `x` among `centres`; `None` for no centre. (Queries find the nearest
    /// centre first and the rest only where they need it: [`Self::nearest`], then
    /// [`Self::near_from`].)
    #[cfg(test)]
    pub(crate) fn near(&self, centres: &[f64], x: &[f64]) -> Option<Near> {
        let nearest = Self::nearest(centres, x)?;
        Some(self.near_from(centres, x, nearest))
    }

    /// The nearest of `centres` to `x` and its distance (the first of equally near ones), the
    /// cheap part of [`Near`]; `None` for no centre.
    #[inline]
    pub(crate) fn nearest(centres: &[f64], x: &[f64]) -> Option<(usize, f64)> {
        let dim = x.len();
        if dim == 0 {
            return None;
        }
        let mut best = (usize::MAX, f64::INFINITY);
        if let &[x0, x1] = x {
            for (i, c) in centres.chunks_exact(2).enumerate() {
                let (dx, dy) = (c[0] - x0, c[1] - x1);
                let d2 = dx * dx + dy * dy;
                if d2 < best.1 {
                    best = (i, d2);
                }
            }
        } else {
            for (i, c) in centres.chunks_exact(dim).enumerate() {
                let d2 = squared_distance(c, x);
                if d2 < best.1 {
                    best = (i, d2);
                }
            }
        }
        (best.0 != usize::MAX).then(|| (best.0, best.1.sqrt()))
    }

    /// [`Near`] for `x`, given what [`Self::nearest`] found for it.
    #[inline]
    pub(crate) fn near_from(&self, centres: &[f64], x: &[f64], nearest: (usize, f64)) -> Near {
        let row = self.row(nearest.0);
        let count = 1 + row.len();
        let member = |j: usize| {
            if j == 0 {
                nearest.0
            } else {
                row[j - 1] as usize
            }
        };
        near_with(centres, x, nearest, member, count)
    }
}

/// Distance from `x` to its nearest centre, and from `x` to the hull of that centre and its
/// nearest others ([`Neighbourhoods`], the one row found by a scan: for one query).
pub(crate) fn nearest_and_outside(centres: &[f64], x: &[f64]) -> (f64, f64) {
    let dim = x.len();
    let near = Neighbourhoods::nearest(centres, x).map(|nearest| {
        let mut members = [nearest.0; MAX_HULL_CENTRES + 1];
        let mut count = 1;
        for i in neighbours_of(centres, dim, nearest.0, neighbours_per_centre(dim)) {
            members[count] = i;
            count += 1;
        }
        near_with(centres, x, nearest, |j| members[j], count)
    });
    Near::distances(near)
}

/// The `k` (at most `MAX_HULL_CENTRES + 1`) nearest of `centres` to `x`, nearest first, as
/// (squared distance, index); infinite past the last centre.
fn k_nearest(centres: &[f64], x: &[f64], k: usize) -> [(f64, usize); MAX_HULL_CENTRES + 1] {
    let dim = x.len();
    let mut near = [(f64::INFINITY, usize::MAX); MAX_HULL_CENTRES + 1];
    let k = k.clamp(1, near.len());
    for (i, c) in centres.chunks_exact(dim).enumerate() {
        let d2 = squared_distance(c, x);
        if d2 < near[k - 1].0 {
            let mut j = k - 1;
            while j > 0 && near[j - 1].0 > d2 {
                near[j] = near[j - 1];
                j -= 1;
            }
            near[j] = (d2, i);
        }
    }
    near
}

/// Distance from `x` to the convex hull of the `count` points `centre(j)`: exact in 1-D and
/// 2-D, Wolfe's algorithm above.
fn outside_hull<'a>(centre: &impl Fn(usize) -> &'a [f64], count: usize, x: &[f64]) -> f64 {
    let dim = x.len();
    match dim {
        1 => {
            let (lo, hi) = (0..count).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), j| {
                (lo.min(centre(j)[0]), hi.max(centre(j)[0]))
            });
            (lo - x[0]).max(x[0] - hi).max(0.0)
        }
        2 => outside_hull_2d(centre, count, [x[0], x[1]]),
        _ => {
            let mut pts = [0.0; (MAX_HULL_CENTRES + 1) * 8];
            if dim > 8 {
                return 0.0;
            }
            for j in 0..count {
                pts[j * dim..(j + 1) * dim].copy_from_slice(centre(j));
            }
            let mut nearest = [0.0; 8];
            crate::region::nearest_in_hull_of_all(&pts[..count * dim], dim, x, &mut nearest[..dim])
        }
    }
}

/// Distance from `x` to the convex hull of the `count` points `centre(j)` in the plane: 0
/// unless all of them lie on one side of a line through `x` (one through `x` and one of
/// them, if any), else the distance to the nearest segment between two.
fn outside_hull_2d<'a>(centre: &impl Fn(usize) -> &'a [f64], count: usize, x: [f64; 2]) -> f64 {
    let mut p = [[0.0; 2]; MAX_HULL_CENTRES + 1];
    for (j, q) in p.iter_mut().enumerate().take(count) {
        let c = centre(j);
        *q = [c[0] - x[0], c[1] - x[1]];
    }
    let p = &p[..count];
    let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
    let one_side = p.iter().any(|&a| {
        let (mut left, mut right) = (false, false);
        for &b in p {
            let c = cross(a, b);
            left |= c > 0.0;
            right |= c < 0.0;
            if left && right {
                return false;
            }
        }
        true
    });
    if !one_side {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (i, &a) in p.iter().enumerate() {
        for &b in &p[i + 1..] {
            let ab = [b[0] - a[0], b[1] - a[1]];
            let len2 = ab[0] * ab[0] + ab[1] * ab[1];
            let t = if len2 > 0.0 {
                (-(a[0] * ab[0] + a[1] * ab[1]) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
            best = best.min(q[0] * q[0] + q[1] * q[1]);
        }
    }
    best.sqrt()
}

/// Distance from `x` to the nearest of `centres` (row-major, `x.len()` coordinates each;
/// infinite for none). Four centres at a time in independent lanes, so the loop vectorises.
#[must_use]
#[inline]
pub(crate) fn nearest_distance(centres: &[f64], x: &[f64]) -> f64 {
    let dim = x.len();
    let mut best = [f64::INFINITY; 4];
    if let &[x0, x1] = x {
        let mut quads = centres.chunks_exact(8);
        for q in quads.by_ref() {
            for (lane, b) in best.iter_mut().enumerate() {
                let (dx, dy) = (q[2 * lane] - x0, q[2 * lane + 1] - x1);
                let d = dx * dx + dy * dy;
                *b = if d < *b { d } else { *b };
            }
        }
        for c in quads.remainder().chunks_exact(2) {
            let (dx, dy) = (c[0] - x0, c[1] - x1);
            best[0] = best[0].min(dx * dx + dy * dy);
        }
    } else if dim > 0 {
        for c in centres.chunks_exact(dim) {
            best[0] = best[0].min(squared_distance(c, x));
        }
    }
    best.into_iter().fold(f64::INFINITY, f64::min).sqrt()
}
