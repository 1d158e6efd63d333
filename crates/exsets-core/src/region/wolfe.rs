//! Wolfe's minimum-norm-point algorithm: the nearest point of a convex hull of points in any
//! dimension (crate-private).
//!
//! P. Wolfe, *Finding the nearest point in a polytope*, Math. Programming 11 (1976). The active
//! set ("corral") stays affinely independent, so its size never exceeds `k + 1`; every minor
//! cycle solves a small least-squares problem over the corral.

use smallvec::SmallVec;

/// The dimensions up to which the algorithm's buffers live on the stack (beyond, on the heap):
/// the error bound's lateral term calls it at query time, which allocates nothing.
pub(crate) const INLINE_DIM: usize = 8;

/// A corral's worth (`k + 1`) of indices or weights.
type Corral<T> = SmallVec<[T; INLINE_DIM + 1]>;

/// Nearest point of `conv{pts[j] : j in members, j != skip}` to `q`, in dimension `k`.
///
/// `pts` is row-major with rows of length `k`. Writes the nearest point into `out` (length `k`)
/// and returns its distance to `q`. `members` must be non-empty after skipping.
pub(crate) fn nearest_in_hull(
    pts: &[f64],
    k: usize,
    members: &[usize],
    skip: Option<usize>,
    q: &[f64],
    out: &mut [f64],
) -> f64 {
    let live = || members.iter().copied().filter(|&j| Some(j) != skip);
    wolfe(pts, k, live, members.len(), q, out)
}

/// [`nearest_in_hull`] of every row of `pts`.
pub(crate) fn nearest_in_hull_of_all(pts: &[f64], k: usize, q: &[f64], out: &mut [f64]) -> f64 {
    let n = pts.len().checked_div(k).unwrap_or(0);
    wolfe(pts, k, || 0..n, n, q, out)
}

/// Wolfe's algorithm over the rows `live()` of `pts`, of which there are at most `count`.
fn wolfe<I: Iterator<Item = usize>>(
    pts: &[f64],
    k: usize,
    live: impl Fn() -> I,
    count: usize,
    q: &[f64],
    out: &mut [f64],
) -> f64 {
    let row = |j: usize| &pts[j * k..(j + 1) * k];
    let shifted_dot = |j: usize, x: &[f64]| -> f64 {
        row(j)
            .iter()
            .zip(q)
            .zip(x)
            .map(|((p, q), x)| (p - q) * x)
            .sum()
    };
    let norm2_shifted =
        |j: usize| -> f64 { row(j).iter().zip(q).map(|(p, q)| (p - q) * (p - q)).sum() };

    // Start at the member nearest to q.
    let mut start = None;
    let mut max_norm2 = 0.0_f64;
    for j in live() {
        let n2 = norm2_shifted(j);
        max_norm2 = max_norm2.max(n2);
        if start.is_none_or(|(_, b)| n2 < b) {
            start = Some((j, n2));
        }
    }
    let Some((j0, _)) = start else {
        out.copy_from_slice(q);
        return f64::INFINITY;
    };
    let mut corral: Corral<usize> = smallvec::smallvec![j0];
    let mut lambda: Corral<f64> = smallvec::smallvec![1.0];
    let mut x: SmallVec<[f64; INLINE_DIM]> = row(j0).iter().zip(q).map(|(p, q)| p - q).collect();
    let mut alpha: Corral<f64> = SmallVec::new();
    let mut scratch = Scratch::new(k);
    let tiny = 1e-28 * max_norm2.max(f64::MIN_POSITIVE);

    let max_major = 100 + 20 * count;
    for _ in 0..max_major {
        let xx: f64 = x.iter().map(|v| v * v).sum();
        if xx <= tiny {
            break;
        }
        // The member that most decreases <x, p>.
        let mut best = (f64::INFINITY, usize::MAX);
        for j in live() {
            let d = shifted_dot(j, &x);
            if d < best.0 {
                best = (d, j);
            }
        }
        let (dmin, j) = best;
        if xx - dmin <= 1e-13 * max_norm2 || corral.contains(&j) || corral.len() > k {
            break;
        }
        corral.push(j);
        lambda.push(0.0);
        // Minor cycles.
        loop {
            if !scratch.affine_minimiser(pts, k, &corral, q, &mut alpha) {
                // Numerically dependent corral: drop the newest point and stop.
                corral.pop();
                lambda.pop();
                combine(pts, k, &corral, &lambda, q, &mut x);
                return finish(&x, q, out);
            }
            if alpha.iter().all(|&a| a > 0.0) {
                lambda.clear();
                lambda.extend_from_slice(&alpha);
                break;
            }
            // Step from lambda towards alpha until the first weight reaches zero.
            let mut theta = f64::INFINITY;
            let mut arg = 0;
            for (i, (&a, &l)) in alpha.iter().zip(&lambda).enumerate() {
                if a <= 0.0 {
                    let t = if l - a > 0.0 { l / (l - a) } else { 0.0 };
                    if t < theta {
                        theta = t;
                        arg = i;
                    }
                }
            }
            let theta = theta.clamp(0.0, 1.0);
            for (l, &a) in lambda.iter_mut().zip(&alpha) {
                *l = theta * a + (1.0 - theta) * *l;
            }
            lambda[arg] = 0.0;
            let mut i = 0;
            while i < corral.len() {
                if lambda[i] <= 0.0 {
                    corral.swap_remove(i);
                    lambda.swap_remove(i);
                } else {
                    i += 1;
                }
            }
            if corral.is_empty() {
                // Only rounding gets here; x is still the last convex iterate.
                return finish(&x, q, out);
            }
            let sum: f64 = lambda.iter().sum();
            for l in &mut lambda {
                *l /= sum;
            }
        }
        combine(pts, k, &corral, &lambda, q, &mut x);
    }
    finish(&x, q, out)
}

/// `x = Σ λ_i (p_i - q)`.
fn combine(pts: &[f64], k: usize, corral: &[usize], lambda: &[f64], q: &[f64], x: &mut [f64]) {
    x.fill(0.0);
    for (&j, &l) in corral.iter().zip(lambda) {
        for ((xi, p), qi) in x.iter_mut().zip(&pts[j * k..(j + 1) * k]).zip(q) {
            *xi += l * (p - qi);
        }
    }
}

fn finish(x: &[f64], q: &[f64], out: &mut [f64]) -> f64 {
    for ((o, xi), qi) in out.iter_mut().zip(x).zip(q) {
        *o = qi + xi;
    }
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Buffers for the corral's least-squares problem.
struct Scratch {
    diff: SmallVec<[f64; INLINE_DIM * INLINE_DIM]>,
    gram: SmallVec<[f64; INLINE_DIM * INLINE_DIM]>,
    rhs: Corral<f64>,
}

impl Scratch {
    fn new(k: usize) -> Self {
        // At most `k` difference vectors of `k` and a `k × k` system: the corral holds at most
        // `k + 1` points.
        Self {
            diff: SmallVec::with_capacity(k * k),
            gram: SmallVec::with_capacity(k * k),
            rhs: SmallVec::with_capacity(k + 1),
        }
    }

    /// Affine combination `alpha` (summing to 1) of the corral points minimising its norm
    /// (points shifted by `q`). Returns false when the corral is numerically affinely dependent.
    fn affine_minimiser(
        &mut self,
        pts: &[f64],
        k: usize,
        corral: &[usize],
        q: &[f64],
        alpha: &mut Corral<f64>,
    ) -> bool {
        let m = corral.len() - 1;
        let p0 = &pts[corral[0] * k..(corral[0] + 1) * k];
        alpha.clear();
        if m == 0 {
            alpha.push(1.0);
            return true;
        }
        // D columns: p_i - p_0; solve (DᵀD) β = -Dᵀ (p_0 - q).
        self.diff.clear();
        for &j in &corral[1..] {
            let p = &pts[j * k..(j + 1) * k];
            self.diff.extend(p.iter().zip(p0).map(|(a, b)| a - b));
        }
        self.gram.clear();
        self.rhs.clear();
        let mut trace = 0.0;
        for a in 0..m {
            let da = &self.diff[a * k..(a + 1) * k];
            for b in 0..m {
                let db = &self.diff[b * k..(b + 1) * k];
                self.gram.push(da.iter().zip(db).map(|(x, y)| x * y).sum());
            }
            trace += self.gram[a * m + a];
            self.rhs.push(
                -da.iter()
                    .zip(p0)
                    .zip(q)
                    .map(|((d, p), q)| d * (p - q))
                    .sum::<f64>(),
            );
        }
        if !solve_in_place(&mut self.gram, &mut self.rhs, m, 1e-13 * trace) {
            return false;
        }
        let sum: f64 = self.rhs.iter().sum();
        alpha.push(1.0 - sum);
        alpha.extend_from_slice(&self.rhs);
        true
    }
}

/// Gaussian elimination with partial pivoting on an `m × m` system; the solution replaces `b`.
/// Returns false if a pivot is at most `min_pivot`.
fn solve_in_place(a: &mut [f64], b: &mut [f64], m: usize, min_pivot: f64) -> bool {
    for col in 0..m {
        let piv = (col..m)
            .max_by(|&r, &s| a[r * m + col].abs().total_cmp(&a[s * m + col].abs()))
            .unwrap_or(col);
        if a[piv * m + col].abs() <= min_pivot {
            return false;
        }
        if piv != col {
            for c in 0..m {
                a.swap(piv * m + c, col * m + c);
            }
            b.swap(piv, col);
        }
        let d = a[col * m + col];
        for r in col + 1..m {
            let f = a[r * m + col] / d;
            if f != 0.0 {
                for c in col..m {
                    a[r * m + c] -= f * a[col * m + c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..m).rev() {
        let mut v = b[col];
        for c in col + 1..m {
            v -= a[col * m + c] * b[c];
        }
        b[col] = v / a[col * m + col];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nearest(pts: &[f64], k: usize, q: &[f64]) -> (Vec<f64>, f64) {
        let members: Vec<usize> = (0..pts.len() / k).collect();
        let mut out = vec![0.0; k];
        let d = nearest_in_hull(pts, k, &members, None, q, &mut out);
        (out, d)
    }

    #[test]
    fn unit_square_in_2d() {
        let sq = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let (p, d) = nearest(&sq, 2, &[0.5, 0.5]);
        assert!(d < 1e-12 && (p[0] - 0.5).abs() < 1e-12);
        let (p, d) = nearest(&sq, 2, &[2.0, 0.5]);
        assert!((d - 1.0).abs() < 1e-12, "{d}");
        assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 0.5).abs() < 1e-12);
        let (p, d) = nearest(&sq, 2, &[-1.0, -1.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-12 && p[0].abs() < 1e-12 && p[1].abs() < 1e-12);
    }

    #[test]
    fn tetrahedron_face_and_skip() {
        let t = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        // Nearest to (1,1,1) is the centroid of the face x+y+z=1.
        let (p, d) = nearest(&t, 3, &[1.0, 1.0, 1.0]);
        for v in &p {
            assert!((v - 1.0 / 3.0).abs() < 1e-12);
        }
        assert!((d - (3.0 * (2.0f64 / 3.0).powi(2)).sqrt()).abs() < 1e-12);
        // Vertex 0 against the hull of the other three: the face centroid again.
        let mut out = [0.0; 3];
        let d = nearest_in_hull(&t, 3, &[0, 1, 2, 3], Some(0), &[0.0; 3], &mut out);
        assert!((d - 1.0 / 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn solver_detects_singular() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        let mut b = [1.0, 2.0];
        assert!(!solve_in_place(&mut a, &mut b, 2, 1e-12));
        let mut a = [2.0, 1.0, 1.0, 3.0];
        let mut b = [3.0, 5.0];
        assert!(solve_in_place(&mut a, &mut b, 2, 1e-12));
        assert!((b[0] - 0.8).abs() < 1e-12 && (b[1] - 1.4).abs() < 1e-12);
    }
}
