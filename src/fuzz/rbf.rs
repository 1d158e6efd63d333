//! RBF networks and cardinal weights on arbitrary inputs.

use arbitrary::{Result, Unstructured};
use exsets_core::{CardinalRbf, Kernel, Rbf, RbfParams, SolveMethod, Tail};

use super::input::{number, points};

fn params(u: &mut Unstructured<'_>) -> Result<RbfParams> {
    let kernel = match u.int_in_range(0u8..=5)? {
        0 => Kernel::Linear,
        1 => Kernel::ThinPlate,
        2 => Kernel::Cubic,
        3 => Kernel::Gaussian {
            epsilon: number(u)?,
        },
        4 => Kernel::Multiquadric {
            epsilon: number(u)?,
        },
        _ => Kernel::InverseMultiquadric {
            epsilon: number(u)?,
        },
    };
    let tail = *u.choose(&[Tail::None, Tail::Constant, Tail::Affine])?;
    let mut params = RbfParams::new(kernel).with_tail(tail);
    if u.ratio(1, 4)? {
        params = params.with_smoothing(number(u)?);
    }
    if u.ratio(1, 8)? {
        params = params.with_tolerance(number(u)?);
    }
    if u.ratio(1, 3)? {
        params = params.with_method(SolveMethod::PseudoInverse);
    }
    Ok(params)
}

/// [`super::Target::Rbf`]: fits must fail with an error or succeed; a fitted network answers
/// every finite query of its dimension, and refuses others with an error.
pub(crate) fn rbf(u: &mut Unstructured<'_>) -> Result<()> {
    let params = params(u)?;
    let n = u.int_in_range(0..=10)?;
    let dim = u.int_in_range(0..=3)?;
    let width = u.int_in_range(0..=3)?;
    let centres = points(u, n, dim, number)?;
    let value_count = if u.ratio(1, 16)? {
        u.int_in_range(0..=n + 1)?
    } else {
        n
    };
    let values = points(u, value_count, width, number)?;
    let count = u.int_in_range(0..=4)?;
    let queries = points(u, count, dim, number)?;
    let well_formed = |q: &[f64], dim: usize| q.len() == dim && q.iter().all(|v| v.is_finite());

    if let Ok(net) = Rbf::fit(&params, &centres, &values) {
        let _ = net.condition_estimate();
        for q in &queries {
            let y = net.eval(q);
            assert_eq!(y.is_ok(), well_formed(q, net.dim()), "eval at {q:?}: {y:?}");
            let w = net.weights(q);
            assert_eq!(
                w.is_ok(),
                well_formed(q, net.dim()),
                "weights at {q:?}: {w:?}"
            );
            let mut short = vec![0.0; net.n_outputs().saturating_sub(1)];
            assert!(net.eval_into(q, &mut short).is_err());
        }
        let batch = net.eval_batch(&queries);
        assert_eq!(
            batch.is_ok(),
            queries.iter().all(|q| well_formed(q, net.dim()))
        );
        if let Ok(b) = batch {
            assert_eq!(b.len(), queries.len() * net.n_outputs());
        }
    }
    if let Ok(card) = CardinalRbf::fit(&params, &centres) {
        for q in &queries {
            let b = card.weights(q);
            assert_eq!(
                b.is_ok(),
                well_formed(q, card.dim()),
                "cardinal weights at {q:?}: {b:?}"
            );
            if let Ok(b) = b {
                assert_eq!(b.len(), card.n_centres());
            }
            let mut long = vec![0.0; card.n_centres() + 1];
            assert!(card.weights_into(q, &mut long).is_err());
        }
        let _ = card.weights_batch(&queries);
    }
    Ok(())
}
