//! Shape baselines behind the [`Synthesizer`] interface: one global network, and a local
//! network on the nearest examples.

use crate::example::ExampleSeq;
use crate::rbf::{Rbf, RbfParams};
use crate::select::{SelectError, Synthesis, Synthesizer, check_query, squared_distance};

/// The paper's "full network": one RBF over all examples. It blends incompatible examples
/// (elbow up with elbow down) and extrapolates outside the examples.
#[derive(Debug, Clone)]
pub struct GlobalRbf {
    net: Rbf,
    points: usize,
}

impl GlobalRbf {
    /// Fits one network on every example.
    ///
    /// # Errors
    /// [`SelectError::Rbf`] when the network cannot be fitted.
    pub fn new(examples: &ExampleSeq, rbf: &RbfParams) -> Result<Self, SelectError> {
        let params: Vec<&[f64]> = examples
            .examples()
            .iter()
            .map(|e| e.param.as_slice())
            .collect();
        let values: Vec<Vec<f64>> = examples.examples().iter().map(|e| e.shape_flat()).collect();
        Ok(Self {
            net: Rbf::fit(rbf, &params, &values)?,
            points: examples.shape_len(),
        })
    }
}

impl Synthesizer for GlobalRbf {
    fn name(&self) -> String {
        "global RBF".to_owned()
    }

    fn param_dim(&self) -> usize {
        self.net.dim()
    }

    fn shape_len(&self) -> usize {
        self.points
    }

    fn synthesize_into(&self, x: &[f64], out: &mut Synthesis) -> Result<(), SelectError> {
        check_query(x, self.net.dim())?;
        out.prepare(self.points, x.len());
        out.param_used.copy_from_slice(x);
        out.set = None;
        out.clamped = false;
        out.from_nearest = false;
        out.clamp_distance = 0.0;
        out.bound = None;
        self.net.eval_into(x, out.shape_flat_mut())?;
        Ok(())
    }
}

/// A network fitted per query on the `k` examples nearest in parameter space (what scipy's
/// `RBFInterpolator(neighbors=k)` does).
#[derive(Debug, Clone)]
pub struct LocalRbf {
    params: Vec<Vec<f64>>,
    shapes: Vec<Vec<f64>>,
    rbf: RbfParams,
    k: usize,
    points: usize,
}

impl LocalRbf {
    /// A local network on the `k` nearest examples.
    ///
    /// # Errors
    /// [`SelectError::Neighbours`] when `k` is smaller than the tail needs (`d + 1` for an
    /// affine tail, 1 otherwise) or larger than the number of examples; [`SelectError::Rbf`]
    /// for invalid network parameters.
    pub fn new(examples: &ExampleSeq, rbf: &RbfParams, k: usize) -> Result<Self, SelectError> {
        let checked = rbf.validate()?;
        let min = checked.tail().terms(examples.param_dim()).max(1);
        if k < min || k > examples.len() {
            return Err(SelectError::Neighbours {
                min,
                max: examples.len(),
                found: k,
            });
        }
        Ok(Self {
            params: examples
                .examples()
                .iter()
                .map(|e| e.param.clone())
                .collect(),
            shapes: examples.examples().iter().map(|e| e.shape_flat()).collect(),
            rbf: *rbf,
            k,
            points: examples.shape_len(),
        })
    }
}

impl Synthesizer for LocalRbf {
    fn name(&self) -> String {
        format!("local RBF (k = {})", self.k)
    }

    fn param_dim(&self) -> usize {
        self.params[0].len()
    }

    fn shape_len(&self) -> usize {
        self.points
    }

    fn synthesize_into(&self, x: &[f64], out: &mut Synthesis) -> Result<(), SelectError> {
        check_query(x, self.param_dim())?;
        let mut order: Vec<(f64, usize)> = self
            .params
            .iter()
            .enumerate()
            .map(|(i, p)| (squared_distance(p, x), i))
            .collect();
        order.select_nth_unstable_by(self.k - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut near: Vec<usize> = order[..self.k].iter().map(|&(_, i)| i).collect();
        near.sort_unstable();
        let centres: Vec<&[f64]> = near.iter().map(|&i| self.params[i].as_slice()).collect();
        let values: Vec<&[f64]> = near.iter().map(|&i| self.shapes[i].as_slice()).collect();
        let net = Rbf::fit(&self.rbf, &centres, &values)?;
        out.prepare(self.points, x.len());
        out.param_used.copy_from_slice(x);
        out.set = None;
        out.clamped = false;
        out.from_nearest = false;
        out.clamp_distance = 0.0;
        out.bound = None;
        net.eval_into(x, out.shape_flat_mut())?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rbf::{Kernel, Tail};
    use crate::testutil::{toy_examples, toy_shape, two_blocks, walk};

    #[test]
    fn the_global_network_blends_incompatible_examples() {
        let examples = two_blocks();
        let rbf = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let global = GlobalRbf::new(&examples, &rbf).unwrap();
        let s = global.synthesize(&[5.1, 5.5]).unwrap();
        let a = toy_shape([5.1, 5.5], 100.0);
        let b = toy_shape([5.1, 5.5], -100.0);
        let err = |t: &[glam::DVec2]| {
            s.shape
                .iter()
                .zip(t)
                .map(|(p, q)| p.distance(*q))
                .fold(0.0, f64::max)
        };
        assert!(err(&a) > 1.0 && err(&b) > 1.0, "{} {}", err(&a), err(&b));
    }

    #[test]
    fn local_networks_interpolate_smooth_data() {
        let examples = toy_examples(&walk(300, 0.4, 1), 100.0);
        let rbf = RbfParams::new(Kernel::Linear).with_tail(Tail::Affine);
        let local = LocalRbf::new(&examples, &rbf, 12).unwrap();
        let s = local.synthesize(&[5.0, 5.0]).unwrap();
        for (p, q) in s.shape.iter().zip(toy_shape([5.0, 5.0], 100.0)) {
            assert!(p.distance(q) < 0.05);
        }
        assert!(matches!(
            LocalRbf::new(&examples, &rbf, 2),
            Err(SelectError::Neighbours { min: 3, .. })
        ));
        assert!(local.synthesize(&[1.0]).is_err());
    }
}
