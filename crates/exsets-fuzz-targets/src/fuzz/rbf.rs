//! RBF networks and cardinal weights on arbitrary inputs.

use arbitrary::{Result, Unstructured};
use exsets_core::rbf::{CardinalRbf, Kernel, Rbf, RbfError, RbfParams, SolveMethod, Tail};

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
            // Every output is finite, or a typed error says why not.
            match net.eval(q) {
                Ok(y) => {
                    assert!(well_formed(q, net.dim()), "eval at {q:?}");
                    assert!(y.iter().all(|v| v.is_finite()), "eval at {q:?}: {y:?}");
                }
                Err(RbfError::NonFiniteOutput) => assert!(well_formed(q, net.dim())),
                Err(e) => assert!(!well_formed(q, net.dim()), "eval at {q:?}: {e}"),
            }
            let w = net.weights(q);
            assert_eq!(
                w.is_ok(),
                well_formed(q, net.dim()),
                "weights at {q:?}: {w:?}"
            );
            let mut short = vec![0.0; net.n_outputs().saturating_sub(1)];
            assert!(net.eval_into(q, &mut short).is_err());
        }
        let all_well_formed = queries.iter().all(|q| well_formed(q, net.dim()));
        match net.eval_batch(&queries) {
            Ok(b) => {
                assert!(all_well_formed);
                assert_eq!(b.len(), queries.len() * net.n_outputs());
                assert!(b.iter().all(|v| v.is_finite()), "batch: {b:?}");
            }
            Err(RbfError::NonFiniteOutput) => assert!(all_well_formed),
            Err(e) => assert!(!all_well_formed, "batch: {e}"),
        }
    }
    if let Ok(card) = CardinalRbf::fit(&params, &centres) {
        for q in &queries {
            match card.weights(q) {
                Ok(b) => {
                    assert!(well_formed(q, card.dim()), "cardinal weights at {q:?}");
                    assert_eq!(b.len(), card.n_centres());
                    assert!(b.iter().all(|v| v.is_finite()), "weights at {q:?}: {b:?}");
                }
                Err(RbfError::NonFiniteOutput) => assert!(well_formed(q, card.dim())),
                Err(e) => assert!(!well_formed(q, card.dim()), "weights at {q:?}: {e}"),
            }
            let mut long = vec![0.0; card.n_centres() + 1];
            assert!(card.weights_into(q, &mut long).is_err());
        }
        let _ = card.weights_batch(&queries);
    }
    Ok(())
}
