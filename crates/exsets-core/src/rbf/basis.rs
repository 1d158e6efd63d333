//! Checked centres and the feature vector `v(x) = [φ(|x − x_i|)…, p(x)…]` of a query.

use super::error::RbfError;
use super::kernel::{Kernel, Tail};
use pulp::{Arch, Simd, WithSimd};

use super::simd::{Coefficient, combine4_rows_with};

/// Centres processed per stack-buffered chunk during evaluation.
const CHUNK: usize = 64;

/// The radial and polynomial basis of a network: centres (row-major `n × d`), kernel, tail and
/// the tail's coordinate normalisation `(x − shift) / scale` (scipy's, from the bounding box).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Basis {
    kernel: Kernel,
    tail: Tail,
    dim: usize,
    centres: Vec<f64>,
    shift: Vec<f64>,
    scale: Vec<f64>,
}

/// Checks that every vector in `rows` has the same length as row 0 and finite entries; returns
/// that length. `field` names them in errors.
pub(crate) fn check_rows<V: AsRef<[f64]>>(
    rows: &[V],
    field: &'static str,
) -> Result<usize, RbfError> {
    let Some(first) = rows.first() else {
        return Err(RbfError::NoCentres);
    };
    let width = first.as_ref().len();
    for (index, row) in rows.iter().enumerate() {
        let row = row.as_ref();
        if row.is_empty() {
            return Err(if field == "centres" {
                RbfError::ZeroDimension { index }
            } else {
                RbfError::ZeroWidth { index }
            });
        }
        if row.len() != width {
            return Err(if field == "centres" {
                RbfError::CentreDimension {
                    index,
                    expected: width,
                    found: row.len(),
                }
            } else {
                RbfError::ValueWidth {
                    index,
                    expected: width,
                    found: row.len(),
                }
            });
        }
        check_finite(row, field, index)?;
    }
    Ok(width)
}

/// Errors on the first non-finite entry of `row`.
pub(crate) fn check_finite(row: &[f64], field: &'static str, index: usize) -> Result<(), RbfError> {
    match row.iter().position(|v| !v.is_finite()) {
        Some(component) => Err(RbfError::NonFinite {
            field,
            index,
            component,
            value: row[component],
        }),
        None => Ok(()),
    }
}

impl Basis {
    /// Checks and copies the centres.
    pub(crate) fn new<P: AsRef<[f64]>>(
        kernel: Kernel,
        tail: Tail,
        centres: &[P],
    ) -> Result<Self, RbfError> {
        let dim = check_rows(centres, "centres")?;
        let n = centres.len();
        let needed = tail.terms(dim);
        if n < needed {
            return Err(RbfError::TooFewCentres {
                tail,
                dim,
                needed,
                found: n,
            });
        }
        let mut flat = Vec::with_capacity(n * dim);
        for c in centres {
            flat.extend_from_slice(c.as_ref());
        }
        let mut lo = flat[..dim].to_vec();
        let mut hi = lo.clone();
        for c in flat.chunks_exact(dim) {
            for k in 0..dim {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
        let shift = lo.iter().zip(&hi).map(|(a, b)| (a + b) / 2.0).collect();
        let scale = lo
            .iter()
            .zip(&hi)
            .map(|(a, b)| if b > a { (b - a) / 2.0 } else { 1.0 })
            .collect();
        Ok(Self {
            kernel,
            tail,
            dim,
            centres: flat,
            shift,
            scale,
        })
    }

    /// This basis with centre `x` after the others, in the same normalisation of the tail
    /// (not the grown box's). `x` must have the basis's dimension.
    pub(crate) fn with_centre(&self, x: &[f64]) -> Self {
        debug_assert_eq!(x.len(), self.dim);
        let mut grown = self.clone();
        grown.centres.extend_from_slice(x);
        grown
    }

    pub(crate) fn kernel(&self) -> Kernel {
        self.kernel
    }

    pub(crate) fn tail(&self) -> Tail {
        self.tail
    }

    pub(crate) fn dim(&self) -> usize {
        self.dim
    }

    /// Number of centres `n`.
    pub(crate) fn n(&self) -> usize {
        self.centres.len() / self.dim
    }

    /// Number of tail terms `q`.
    pub(crate) fn q(&self) -> usize {
        self.tail.terms(self.dim)
    }

    /// System size `n + q`.
    pub(crate) fn size(&self) -> usize {
        self.n() + self.q()
    }

    /// Centre `i`.
    pub(crate) fn centre(&self, i: usize) -> &[f64] {
        &self.centres[i * self.dim..(i + 1) * self.dim]
    }

    /// Row-major centres.
    pub(crate) fn centres(&self) -> &[f64] {
        &self.centres
    }

    /// Checks an input point's dimension and finiteness (`index`: its place in a batch).
    pub(crate) fn check_input(&self, x: &[f64], index: usize) -> Result<(), RbfError> {
        if x.len() != self.dim {
            return Err(RbfError::QueryDimension {
                index,
                expected: self.dim,
                found: x.len(),
            });
        }
        check_finite(x, "query", index)
    }

    /// Squared distance between `x` and centre slice `c`.
    #[inline(always)]
    fn dist_sq(x: &[f64], c: &[f64]) -> f64 {
        match (x, c) {
            ([x0, x1], [c0, c1]) => {
                let (a, b) = (x0 - c0, x1 - c1);
                a * a + b * b
            }
            _ => x.iter().zip(c).map(|(a, b)| (a - b) * (a - b)).sum(),
        }
    }

    /// `φ(|x − x_i|)` for the centres in `centres` (a row-major block) into `out`.
    #[inline(always)]
    fn radial_into(&self, x: &[f64], centres: &[f64], out: &mut [f64]) {
        // The squared distances first, then the kernel over them in place
        // ([`Kernel::phi_sq_in_place`]), so that both loops vectorise.
        let dim = self.dim;
        let count = out.len().min(centres.len() / dim);
        let out = &mut out[..count];
        // The planar case with a width known at compile time: faster than `dist_sq` per
        // centre over runtime-width chunks, for the same values.
        if let &[x0, x1] = x {
            for (o, c) in out.iter_mut().zip(centres.chunks_exact(2)) {
                let (a, b) = (x0 - c[0], x1 - c[1]);
                *o = a * a + b * b;
            }
        } else {
            for (o, c) in out.iter_mut().zip(centres.chunks_exact(dim)) {
                *o = Basis::dist_sq(x, c);
            }
        }
        self.kernel.phi_sq_in_place(out);
    }

    /// `φ(|x_j − x_i|)` for every centre `i` after `j` into `out` (centre `j + 1 + k` into
    /// `out[k]`): the kernel matrix's column `j` below its diagonal, compiled for the detected
    /// CPU.
    pub(crate) fn radial_below_into(&self, j: usize, out: &mut [f64]) {
        Arch::new().dispatch(RadialColumn {
            basis: self,
            x: self.centre(j),
            centres: &self.centres[(j + 1) * self.dim..],
            out,
        });
    }

    /// The tail's monomials at `x` (`q` entries: 1, then the normalised coordinates).
    #[inline(always)]
    pub(crate) fn poly_into(&self, x: &[f64], out: &mut [f64]) {
        if let Some((one, rest)) = out.split_first_mut() {
            *one = 1.0;
            for (o, ((xk, s), sc)) in rest
                .iter_mut()
                .zip(x.iter().zip(&self.shift).zip(&self.scale))
            {
                *o = (xk - s) / sc;
            }
        }
    }

    /// The full feature vector `v(x)` (`n + q` entries) into `out`.
    pub(crate) fn features_into(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n();
        let (radial, poly) = out.split_at_mut(n);
        self.radial_into(x, &self.centres, radial);
        self.poly_into(x, poly);
    }

    /// The largest `|v_k(x)|` of each feature `k` (`n + q` of them) over the box `lo ..= hi`
    /// (per dimension): how much each coefficient row can weigh at a query in it.
    pub(crate) fn feature_bounds(&self, lo: &[f64], hi: &[f64]) -> Vec<f64> {
        let mut bounds = Vec::with_capacity(self.size());
        for c in self.centres.chunks_exact(self.dim) {
            // The box's farthest corner from the centre.
            let r2 = c
                .iter()
                .zip(lo.iter().zip(hi))
                .map(|(&ck, (&l, &h))| (ck - l).abs().max((h - ck).abs()).powi(2))
                .sum();
            bounds.push(self.kernel.max_abs_phi_sq(r2));
        }
        if self.q() > 0 {
            bounds.push(1.0);
        }
        if self.tail == Tail::Affine {
            for ((&l, &h), (&s, &sc)) in lo.iter().zip(hi).zip(self.shift.iter().zip(&self.scale)) {
                bounds.push((l - s).abs().max((h - s).abs()) / sc);
            }
        }
        bounds
    }

    /// `out = Σ_k v_k(x) · coeffs[k]`, `coeffs` row-major `(n + q) × out.len()`, stored in
    /// double or single precision. No allocation: features are produced in stack chunks of
    /// [`CHUNK`] centres. One SIMD dispatch per query.
    pub(crate) fn combine<C: Coefficient>(&self, x: &[f64], coeffs: &[C], out: &mut [f64]) {
        Arch::new().dispatch(CombineQuery {
            basis: self,
            x,
            coeffs,
            out,
        });
    }

    /// [`Basis::combine`] at four queries at once, `out` row-major `4 × m`: each output bit for
    /// bit what `combine` gives it, with every coefficient loaded once for all four.
    pub(crate) fn combine4(&self, xs: [&[f64]; 4], coeffs: &[f64], out: &mut [f64]) {
        Arch::new().dispatch(CombineQueries {
            basis: self,
            xs,
            coeffs,
            out,
        });
    }

    /// The `n × q` polynomial matrix's numerical rank (numpy's `matrix_rank` tolerance).
    pub(crate) fn tail_rank(&self) -> Result<usize, RbfError> {
        let (n, q) = (self.n(), self.q());
        match self.tail {
            // A column of ones always has rank 1.
            Tail::None | Tail::Constant => return Ok(q),
            Tail::Affine => {}
        }
        let mut row = vec![0.0; q];
        if self.tail_rank_is_clearly_full(&mut row) {
            return Ok(q);
        }
        let mut p = faer::Mat::<f64>::zeros(n, q);
        for i in 0..n {
            self.poly_into(self.centre(i), &mut row);
            for (k, &v) in row.iter().enumerate() {
                p[(i, k)] = v;
            }
        }
        let sv = p.singular_values().map_err(|_| RbfError::SolveFailed {
            reason: "SVD of the polynomial matrix did not converge",
        })?;
        let max = sv.iter().copied().fold(0.0_f64, f64::max);
        let tol = max * n.max(q) as f64 * f64::EPSILON;
        Ok(sv.iter().filter(|&&s| s > tol).count())
    }
}

impl Basis {
    /// Whether the `n × q` polynomial matrix `P` has full column rank by so wide a margin that
    /// its SVD (in [`Basis::tail_rank`]) cannot find otherwise: its smallest singular value is
    /// at least 10⁻⁴ of its largest, where the SVD's tolerance is about `n · 2⁻⁵²` of it.
    /// `false` leaves the question to the SVD.
    ///
    /// With `G = PᵀP` (q ≤ 4), `λ_min(G) ≥ det G / λ_max^(q−1) ≥ det G / (tr G)^(q−1)`; the test
    /// asks that bound, from a Cholesky factorisation of `G`, to be at least `10⁻⁸ tr G`
    /// (`≥ 10⁻⁸ σ_max²`). Rounding in forming and factoring `G` moves its eigenvalues by about
    /// `n q 2⁻⁵² tr G`, far below that margin.
    fn tail_rank_is_clearly_full(&self, row: &mut [f64]) -> bool {
        const MAX_Q: usize = 4;
        let q = row.len();
        if q > MAX_Q {
            return false;
        }
        let mut g = [[0.0_f64; MAX_Q]; MAX_Q];
        for i in 0..self.n() {
            self.poly_into(self.centre(i), row);
            for a in 0..q {
                for b in 0..=a {
                    g[a][b] += row[a] * row[b];
                }
            }
        }
        let trace: f64 = (0..q).map(|a| g[a][a]).sum();
        if !(trace.is_finite() && trace > 0.0) {
            return false;
        }
        // Cholesky in place (lower triangle); det G is the product of the squared pivots.
        let mut det = 1.0;
        for k in 0..q {
            let d = g[k][k] - g[k][..k].iter().map(|v| v * v).sum::<f64>();
            if d.is_nan() || d <= 0.0 {
                return false;
            }
            det *= d;
            let root = d.sqrt();
            g[k][k] = root;
            for i in k + 1..q {
                let dot: f64 = g[i][..k].iter().zip(&g[k][..k]).map(|(a, b)| a * b).sum();
                g[i][k] = (g[i][k] - dot) / root;
            }
        }
        let lower = det / trace.powi(q as i32 - 1);
        lower >= 1e-8 * trace
    }
}

/// A column of the kernel matrix as a SIMD-dispatched operation.
struct RadialColumn<'a> {
    basis: &'a Basis,
    x: &'a [f64],
    centres: &'a [f64],
    out: &'a mut [f64],
}

impl WithSimd for RadialColumn<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        self.basis.radial_into(self.x, self.centres, self.out);
    }
}

/// One query's evaluation as a SIMD-dispatched operation (so the distance and kernel loops are
/// compiled for the detected CPU too).
struct CombineQuery<'a, C> {
    basis: &'a Basis,
    x: &'a [f64],
    coeffs: &'a [C],
    out: &'a mut [f64],
}

impl<C: Coefficient> WithSimd for CombineQuery<'_, C> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Self {
            basis,
            x,
            coeffs,
            out,
        } = self;
        let m = out.len();
        let n = basis.n();
        let mut buf = [0.0_f64; CHUNK];
        for (block, centres) in basis.centres.chunks(CHUNK * basis.dim).enumerate() {
            let len = centres.len() / basis.dim;
            let w = &mut buf[..len];
            basis.radial_into(x, centres, w);
            let start = block * CHUNK * m;
            C::combine_rows(simd, w, &coeffs[start..start + len * m], out, block > 0);
        }
        let q = basis.q();
        if q > 0 {
            let w = &mut buf[..q];
            basis.poly_into(x, w);
            C::combine_rows(simd, w, &coeffs[n * m..(n + q) * m], out, true);
        }
    }
}

struct CombineQueries<'a> {
    basis: &'a Basis,
    xs: [&'a [f64]; 4],
    coeffs: &'a [f64],
    out: &'a mut [f64],
}

impl WithSimd for CombineQueries<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Self {
            basis,
            xs,
            coeffs,
            out,
        } = self;
        let m = out.len() / 4;
        let (o0, rest) = out.split_at_mut(m);
        let (o1, rest) = rest.split_at_mut(m);
        let (o2, o3) = rest.split_at_mut(m);
        let n = basis.n();
        let mut buf = [[0.0_f64; CHUNK]; 4];
        for (block, centres) in basis.centres.chunks(CHUNK * basis.dim).enumerate() {
            let len = centres.len() / basis.dim;
            for (w, x) in buf.iter_mut().zip(xs) {
                basis.radial_into(x, centres, &mut w[..len]);
            }
            let [w0, w1, w2, w3] = &buf;
            let start = block * CHUNK * m;
            combine4_rows_with(
                simd,
                [&w0[..len], &w1[..len], &w2[..len], &w3[..len]],
                &coeffs[start..start + len * m],
                [&mut *o0, &mut *o1, &mut *o2, &mut *o3],
                block > 0,
            );
        }
        let q = basis.q();
        if q > 0 {
            for (w, x) in buf.iter_mut().zip(xs) {
                basis.poly_into(x, &mut w[..q]);
            }
            let [w0, w1, w2, w3] = &buf;
            combine4_rows_with(
                simd,
                [&w0[..q], &w1[..q], &w2[..q], &w3[..q]],
                &coeffs[n * m..(n + q) * m],
                [o0, o1, o2, o3],
                true,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn basis(centres: &[[f64; 2]]) -> Basis {
        Basis::new(Kernel::Linear, Tail::Affine, centres).unwrap()
    }

    #[test]
    fn the_quick_rank_test_passes_only_where_the_svd_finds_full_rank() {
        let spread = basis(&[[0.0, 0.0], [3.0, 0.5], [1.0, 2.0], [2.5, 2.5]]);
        assert!(spread.tail_rank_is_clearly_full(&mut [0.0; 3]));
        assert_eq!(spread.tail_rank().unwrap(), 3);
        // Collinear, and all but collinear: left to the SVD.
        for off in [0.0, 1e-9] {
            let thin = basis(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0 + off], [3.0, 3.0]]);
            assert!(!thin.tail_rank_is_clearly_full(&mut [0.0; 3]), "{off}");
        }
        let line = basis(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]);
        assert_eq!(line.tail_rank().unwrap(), 2);
    }
}
