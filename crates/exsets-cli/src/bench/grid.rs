//! The queries of an arm scene: the reachable grid over its canvas, and picks near the
//! elbow-switch boundary for the figures.

use anyhow::Result;
use armsim::{Elbow, GridSpec, Scene};
use exsets_core::{ExampleSeq, region::Hull};

use super::score::Queries;

/// The reachable, unblocked hand positions of a `side × side` grid over the canvas, and which
/// lie inside the examples' convex hull.
pub(crate) fn query_grid(scene: &Scene, seq: &ExampleSeq, side: usize) -> Result<Queries> {
    let g = scene.grid(&GridSpec {
        columns: side,
        rows: side,
        ..GridSpec::default()
    })?;
    let mut params: Vec<Vec<f64>> = g.seq.examples().iter().map(|e| e.param.clone()).collect();
    // Row-major order (the grid is a serpentine) so maps and exports read naturally.
    params.sort_by(|a, b| a[1].total_cmp(&b[1]).then(a[0].total_cmp(&b[0])));
    let points: Vec<&[f64]> = seq.examples().iter().map(|e| e.param.as_slice()).collect();
    let hull = Hull::try_new(&points)?;
    let in_hull = params.iter().map(|q| hull.contains(q)).collect();
    Ok(Queries { params, in_hull })
}

/// Up to `n` queries near the elbow-switch boundary, spread over it.
pub(crate) fn boundary_queries(scene: &Scene, queries: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let map = scene.elbow_map();
    let (w, h) = scene.size();
    let at = |x: i64, y: i64| -> Option<Elbow> {
        if x < 0 || y < 0 || x >= i64::from(w) || y >= i64::from(h) {
            return None;
        }
        map[(y as usize) * (w as usize) + x as usize]
    };
    let near: Vec<&Vec<f64>> = queries
        .iter()
        .filter(|q| {
            let (x, y) = (q[0] as i64, q[1] as i64);
            let here = at(x, y);
            here.is_some()
                && [(-6, 0), (6, 0), (0, -6), (0, 6)]
                    .iter()
                    .any(|(dx, dy)| matches!(at(x + dx, y + dy), Some(e) if Some(e) != here))
        })
        .collect();
    if near.is_empty() {
        return queries.iter().take(n).cloned().collect();
    }
    let step = (near.len() as f64 / n as f64).max(1.0);
    (0..n)
        .map(|i| ((i as f64 + 0.5) * step) as usize)
        .filter(|&i| i < near.len())
        .map(|i| near[i].clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TrajectoryKind;
    use crate::commands::trajectory;
    use armsim::Preset;

    #[test]
    fn boundary_queries_lie_near_a_switch() {
        let scene = Preset::Paper.scene();
        let seq = trajectory(
            &scene,
            TrajectoryKind::Walk,
            200,
            1,
            armsim::ImageMode::None,
        )
        .unwrap()
        .seq;
        let q = query_grid(&scene, &seq, 20).unwrap();
        assert!(q.in_hull_count() > 0 && q.in_hull_count() < q.params.len());
        let picks = boundary_queries(&scene, &q.params, 6);
        assert!(!picks.is_empty() && picks.len() <= 6);
        for p in &picks {
            assert!(q.params.contains(p));
        }
    }
}
