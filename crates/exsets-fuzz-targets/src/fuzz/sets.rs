//! Set learning on small arbitrary sequences, then queries on what was learned.

use arbitrary::{Result, Unstructured};
use exsets_core::{
    Example, ExampleSeq, LearnParams, RegionRule, SelectError, Session, SetModel, Synthesizer,
    learn_trajectory, learn_unordered,
    rbf::{Kernel, RbfError, RbfParams, Tail},
    sets::{Centres, Learner, Seeds},
};
use glam::DVec2;

use super::input::{finite, number};

fn params(u: &mut Unstructured<'_>) -> Result<LearnParams> {
    let epsilon = if u.ratio(1, 4)? {
        number(u)?
    } else {
        f64::from(u.int_in_range(1u8..=20)?) * 0.05
    };
    let seeds = if u.ratio(1, 2)? {
        Seeds::Every(u.int_in_range(0..=6)?)
    } else {
        Seeds::Count(u.int_in_range(0..=6)?)
    };
    let validity = match u.int_in_range(0u8..=3)? {
        0 => RegionRule::ConvexHull,
        1 => RegionRule::Support {
            max_edge: number(u)?,
        },
        2 => RegionRule::SupportRelative {
            step_multiple: number(u)?,
        },
        _ => RegionRule::DEFAULT,
    };
    let kernel = *u.choose(&[Kernel::Linear, Kernel::ThinPlate, Kernel::Cubic])?;
    let tail = *u.choose(&[Tail::Affine, Tail::Affine, Tail::Constant, Tail::None])?;
    let centres = *u.choose(&[Centres::HullMembers, Centres::AllMembers])?;
    let mut p = LearnParams::new(epsilon)
        .with_seeds(seeds)
        .with_rbf(RbfParams::new(kernel).with_tail(tail))
        .with_validity(validity)
        .with_centres(centres);
    if u.ratio(1, 8)? {
        p.max_seed_len = u.int_in_range(0..=8)?;
    }
    Ok(p)
}

/// Up to 24 examples: parameters on a coarse grid (duplicates and collinear runs are common),
/// rarely non-finite; contours of 1–4 points that depend on the parameter, with a jump.
fn examples(u: &mut Unstructured<'_>) -> Result<Vec<Example>> {
    let n = u.int_in_range(0..=24)?;
    let dim = *u.choose(&[1, 2, 2, 2, 3])?;
    let points = u.int_in_range(1..=4)?;
    let jump = finite(u)?;
    (0..n)
        .map(|_| {
            let param: Vec<f64> = (0..dim)
                .map(|_| {
                    if u.ratio(1, 32)? {
                        number(u)
                    } else {
                        Ok(f64::from(u.int_in_range(0u8..=12)?) * 0.5)
                    }
                })
                .collect::<Result<_>>()?;
            let flip = if param[0] < jump { 1.0 } else { -1.0 };
            let shape = (0..points)
                .map(|k| {
                    let a = f64::from(k as u8) * 1.7;
                    let noise = if u.ratio(1, 8)? { finite(u)? } else { 0.0 };
                    Ok(DVec2::new(
                        param[0] + flip * a.cos() + noise,
                        param.get(1).copied().unwrap_or(0.0) + a.sin(),
                    ))
                })
                .collect::<Result<_>>()?;
            Ok(Example::new(param, shape))
        })
        .collect()
}

/// A model that was built answers every finite query of its dimension with a finite shape, and
/// a session over it answers a sequence of them (both refuse only queries beyond ±1e150, as
/// [`SelectError::QueryTooLarge`], and queries where the network overflows, as
/// `RbfError::NonFiniteOutput`).
fn check_model(model: &SetModel, queries: &[Vec<f64>]) {
    let mut session = Session::new(model).with_patience(1);
    for q in queries {
        if q.iter().any(|v| v.abs() > 1e150) {
            assert!(matches!(
                model.synthesize(q),
                Err(SelectError::QueryTooLarge { .. })
            ));
            continue;
        }
        // Every answer is finite, or a typed error says the network overflows there.
        for (who, answer) in [
            ("model", model.synthesize(q)),
            ("session", session.synthesize(q)),
        ] {
            match answer {
                Ok(out) => assert!(
                    out.shape.iter().all(|p| p.is_finite()),
                    "the {who} gave a non-finite shape at {q:?}"
                ),
                Err(SelectError::Rbf(RbfError::NonFiniteOutput)) => {}
                Err(e) => panic!("the {who} refused the finite query {q:?}: {e}"),
            }
        }
    }
}

/// [`super::Target::Sets`].
pub(crate) fn sets(u: &mut Unstructured<'_>) -> Result<()> {
    let params = params(u)?;
    let examples = examples(u)?;
    let unordered = u.ratio(1, 3)?;
    let incremental = u.ratio(1, 3)?;
    let dim = examples.first().map_or(0, |e| e.param.len());
    let queries: Vec<Vec<f64>> = (0..u.int_in_range(1..=4)?)
        .map(|_| (0..dim).map(|_| finite(u)).collect())
        .collect::<Result<_>>()?;

    if incremental && let Ok(mut learner) = Learner::new(params.clone()) {
        for ex in &examples {
            if learner.push(ex).is_err() {
                break;
            }
        }
        let _ = learner.finish();
    }
    let Ok(seq) = ExampleSeq::new(examples) else {
        return Ok(());
    };
    let learned = if unordered {
        learn_unordered(&seq, params)
    } else {
        learn_trajectory(&seq, params)
    };
    let Ok(learned) = learned else {
        return Ok(());
    };
    for set in learned.sets() {
        assert!(set.members().iter().all(|&m| m < seq.len()));
        assert!(set.hull_members().iter().all(|m| set.members().contains(m)));
    }
    let _ = learned.report(&seq, 4);
    if let Ok(model) = SetModel::new(&seq, &learned) {
        check_model(&model, &queries);
    }
    Ok(())
}
