//! Property tests of RBF networks and cardinal weights.

use exsets_core::rbf::{CardinalRbf, Kernel, Rbf, RbfParams, Tail};
use proptest::prelude::*;

/// Centres in the unit square, pairwise at least `0.05` apart (so systems stay well posed).
fn spread_centres(dim: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(0.0..1.0_f64, dim), 4..24).prop_map(|pts| {
        let mut kept: Vec<Vec<f64>> = Vec::new();
        for p in pts {
            let far = kept.iter().all(|q| {
                q.iter()
                    .zip(&p)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    >= 0.05 * 0.05
            });
            if far {
                kept.push(p);
            }
        }
        kept
    })
}

fn kernels() -> impl Strategy<Value = Kernel> {
    prop_oneof![
        Just(Kernel::Linear),
        Just(Kernel::ThinPlate),
        Just(Kernel::Cubic),
        // Shape parameters large enough for the 0.05 minimum spacing (smaller ones approach the
        // ill-conditioned flat limit, where no solver keeps these tolerances).
        (4.0..10.0_f64).prop_map(|epsilon| Kernel::Gaussian { epsilon }),
        (4.0..10.0_f64).prop_map(|epsilon| Kernel::Multiquadric { epsilon }),
        (4.0..10.0_f64).prop_map(|epsilon| Kernel::InverseMultiquadric { epsilon }),
    ]
}

/// Affinely independent in 2-D: three corners always present.
fn with_corners(mut c: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    c.retain(|p| p.iter().all(|v| (0.06..0.94).contains(v)));
    c.extend([vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]]);
    c
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn reproduces_its_centres(
        centres in spread_centres(2),
        kernel in kernels(),
        seed in 0u64..1000,
    ) {
        let centres = with_corners(centres);
        let values: Vec<[f64; 3]> = (0..centres.len())
            .map(|i| {
                let t = (i as f64 + seed as f64) * 0.37;
                [t.sin(), t.cos(), (2.0 * t).sin()]
            })
            .collect();
        let params = RbfParams::new(kernel).with_tail(kernel.minimum_tail());
        let rbf = Rbf::fit(&params, &centres, &values).unwrap();
        // A backward-stable solve leaves a residual of order ε_machine · condition.
        let tol = 1e-9 + 1e-14 * rbf.condition_estimate();
        for (c, v) in centres.iter().zip(&values) {
            let y = rbf.eval(c).unwrap();
            for j in 0..3 {
                prop_assert!((y[j] - v[j]).abs() <= tol, "{kernel:?} at {c:?}: {} vs {}", y[j], v[j]);
            }
        }
    }

    #[test]
    fn cardinal_weights_sum_to_one_with_a_tail(
        centres in spread_centres(2),
        kernel in kernels(),
        affine in any::<bool>(),
        x in prop::collection::vec(-0.2..1.2_f64, 2),
    ) {
        let centres = with_corners(centres);
        let tail = if affine || kernel.minimum_tail() == Tail::Affine { Tail::Affine } else { Tail::Constant };
        let card = CardinalRbf::fit(&RbfParams::new(kernel).with_tail(tail), &centres).unwrap();
        let mut b = vec![0.0; card.n_centres()];
        card.weights_into(&x, &mut b).unwrap();
        let sum: f64 = b.iter().sum();
        let tol = 1e-9 + 1e-14 * card.condition_estimate();
        prop_assert!((sum - 1.0).abs() <= tol, "{kernel:?} {tail:?}: sum {sum}");
    }

    #[test]
    fn affine_tail_reproduces_affine_functions(
        centres in spread_centres(3),
        kernel in kernels(),
        coef in prop::collection::vec(-3.0..3.0_f64, 4),
        x in prop::collection::vec(-0.5..1.5_f64, 3),
    ) {
        let mut centres = centres;
        centres.extend([
            vec![0.0, 0.0, 0.0],
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ]);
        let f = |p: &[f64]| coef[0] + coef[1] * p[0] + coef[2] * p[1] + coef[3] * p[2];
        let values: Vec<[f64; 1]> = centres.iter().map(|c| [f(c)]).collect();
        let rbf = Rbf::fit(&RbfParams::new(kernel).with_tail(Tail::Affine), &centres, &values).unwrap();
        let y = rbf.eval(&x).unwrap()[0];
        let tol = (1e-9 + 1e-14 * rbf.condition_estimate()) * (1.0 + f(&x).abs());
        prop_assert!((y - f(&x)).abs() <= tol, "{kernel:?}: {y} vs {}", f(&x));
        // The fitted network's own weights blend the values to the same answer.
        let b = rbf.weights(&x).unwrap();
        let blended: f64 = b.iter().zip(&values).map(|(w, v)| w * v[0]).sum();
        prop_assert!((blended - y).abs() <= tol);
    }
}
