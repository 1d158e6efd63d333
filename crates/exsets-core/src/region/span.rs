//! The affine span of a point set, fitted within a tolerance (crate-private).

use super::points::PointSet;

/// An affine flat `origin + span(basis)` of dimension `k ≤ d` that every point of a set lies
/// within `eps` of. When `k = d` the flat is the whole space and coordinates are the raw ones.
///
/// The fit is greedy: start at point 0, repeatedly add the direction to the point farthest from
/// the current flat while that distance exceeds `eps`. The basis is orthonormal (Gram–Schmidt
/// applied twice for stability).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AffineSpan {
    dim: usize,
    k: usize,
    origin: Vec<f64>,
    /// `k × dim`, row-major, orthonormal rows. Empty when `k == dim`.
    basis: Vec<f64>,
}

impl AffineSpan {
    pub(crate) fn fit(points: &PointSet, eps: f64) -> Self {
        let dim = points.dim();
        let origin = points.point(0).to_vec();
        let mut basis: Vec<f64> = Vec::new();
        let mut k = 0;
        let mut r = vec![0.0; dim];
        while k < dim {
            let mut best = (0.0, None);
            for i in 0..points.len() {
                let d2 = residual(points.point(i), &origin, &basis, k, &mut r);
                if d2 > best.0 {
                    best = (d2, Some(i));
                }
            }
            let Some(i) = best.1 else { break };
            if best.0.sqrt() <= eps {
                break;
            }
            // Re-orthogonalise the residual of the farthest point and append it.
            let _ = residual(points.point(i), &origin, &basis, k, &mut r);
            reorthogonalise(&mut r, &basis, k);
            let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm <= 0.0 {
                break;
            }
            basis.extend(r.iter().map(|v| v / norm));
            k += 1;
        }
        if k == dim {
            Self {
                dim,
                k,
                origin: vec![0.0; dim],
                basis: Vec::new(),
            }
        } else {
            Self {
                dim,
                k,
                origin,
                basis,
            }
        }
    }

    /// Dimension of the flat.
    pub(crate) fn k(&self) -> usize {
        self.k
    }

    /// Whether the flat is the whole space (coordinates are the raw ones).
    pub(crate) fn is_full(&self) -> bool {
        self.k == self.dim
    }

    /// Writes the flat coordinates of `q` into `t` (length `k`) and returns the squared distance
    /// of `q` from the flat. For a full span, copies `q` and returns 0.
    pub(crate) fn project(&self, q: &[f64], t: &mut [f64]) -> f64 {
        if self.is_full() {
            t.copy_from_slice(q);
            return 0.0;
        }
        for (j, tj) in t.iter_mut().enumerate() {
            let u = &self.basis[j * self.dim..(j + 1) * self.dim];
            *tj = q
                .iter()
                .zip(&self.origin)
                .zip(u)
                .map(|((q, o), u)| (q - o) * u)
                .sum();
        }
        let mut off2 = 0.0;
        for (i, (qi, oi)) in q.iter().zip(&self.origin).enumerate() {
            let mut v = qi - oi;
            for (j, tj) in t.iter().enumerate() {
                v -= tj * self.basis[j * self.dim + i];
            }
            off2 += v * v;
        }
        off2
    }

    /// Writes the point with flat coordinates `t` into `out` (length `dim`).
    pub(crate) fn lift(&self, t: &[f64], out: &mut [f64]) {
        if self.is_full() {
            out.copy_from_slice(t);
            return;
        }
        for (i, o) in out.iter_mut().enumerate() {
            let mut v = self.origin[i];
            for (j, tj) in t.iter().enumerate() {
                v += tj * self.basis[j * self.dim + i];
            }
            *o = v;
        }
    }
}

/// Residual of `p - origin` against the first `k` basis rows, written to `r`; returns `|r|²`.
fn residual(p: &[f64], origin: &[f64], basis: &[f64], k: usize, r: &mut [f64]) -> f64 {
    for ((ri, pi), oi) in r.iter_mut().zip(p).zip(origin) {
        *ri = pi - oi;
    }
    reorthogonalise(r, basis, k);
    r.iter().map(|v| v * v).sum()
}

fn reorthogonalise(r: &mut [f64], basis: &[f64], k: usize) {
    let dim = r.len();
    for j in 0..k {
        let u = &basis[j * dim..(j + 1) * dim];
        let c: f64 = r.iter().zip(u).map(|(a, b)| a * b).sum();
        for (ri, ui) in r.iter_mut().zip(u) {
            *ri -= c * ui;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(p: &[Vec<f64>]) -> PointSet {
        PointSet::try_from_points(p).unwrap()
    }

    #[test]
    fn dimensions_of_degenerate_sets() {
        let single = set(&[vec![1.0, 2.0, 3.0]]);
        assert_eq!(AffineSpan::fit(&single, 1e-9).k(), 0);
        let line = set(&[
            vec![0.0, 0.0, 0.0],
            vec![1.0, 1.0, 1.0],
            vec![2.0, 2.0, 2.0],
        ]);
        assert_eq!(AffineSpan::fit(&line, 1e-9).k(), 1);
        let plane = set(&[
            vec![0.0, 0.0, 1.0],
            vec![1.0, 0.0, 1.0],
            vec![0.0, 1.0, 1.0],
            vec![1.0, 1.0, 1.0],
        ]);
        let s = AffineSpan::fit(&plane, 1e-9);
        assert_eq!(s.k(), 2);
        let mut t = [0.0; 2];
        let off2 = s.project(&[0.5, 0.5, 3.0], &mut t);
        assert!((off2 - 4.0).abs() < 1e-12);
        let mut back = [0.0; 3];
        s.lift(&t, &mut back);
        assert!((back[0] - 0.5).abs() < 1e-12 && (back[1] - 0.5).abs() < 1e-12);
        assert!((back[2] - 1.0).abs() < 1e-12);
        let full = set(&[vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]]);
        assert!(AffineSpan::fit(&full, 1e-9).is_full());
    }

    #[test]
    fn points_within_eps_do_not_add_a_dimension() {
        let nearly = set(&[vec![0.0, 0.0], vec![1.0, 1e-12], vec![2.0, 0.0]]);
        assert_eq!(AffineSpan::fit(&nearly, 1e-9).k(), 1);
    }
}
