//! The margin of a validated region: the parts of its edge simplices where the set's error
//! bound stays below `ε`, kept where the examples vouch for them and where the figure keeps
//! what they keep.

use std::ops::ControlFlow;

use super::Vouch;
use crate::rbf::Rbf;
use crate::sets::constants::FigureRanges;
use crate::sets::error::SetError;
use crate::sets::mesh::ExampleMesh;
use crate::sets::problem::Problem;

/// The margin simplices (flat, `arity` indices into `points` each) the examples vouch for
/// ([`Vouch`]), in their order.
pub(super) fn vouched_margin(
    vouch: &Vouch<'_>,
    points: &[Vec<f64>],
    simplices: &[usize],
    arity: usize,
) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::with_capacity(simplices.len());
    let mut corners: Vec<&[f64]> = Vec::with_capacity(arity);
    for simplex in simplices.chunks_exact(arity) {
        corners.clear();
        corners.extend(simplex.iter().map(|&i| points[i].as_slice()));
        if vouch.holds(&corners) {
            kept.extend_from_slice(simplex);
        }
    }
    kept
}

/// The points the simplices `kept` use, in their first use's order, and the simplices over
/// them.
pub(super) fn compact(
    mut points: Vec<Vec<f64>>,
    mut kept: Vec<usize>,
) -> (Vec<Vec<f64>>, Vec<usize>) {
    // Only the points a kept simplex uses, in their first use's order.
    let mut renumbered = vec![usize::MAX; points.len()];
    let mut used = Vec::new();
    for i in &mut kept {
        if renumbered[*i] == usize::MAX {
            renumbered[*i] = used.len();
            used.push(*i);
        }
        *i = renumbered[*i];
    }
    let points = used
        .iter()
        .map(|&i| std::mem::take(&mut points[i]))
        .collect();
    (points, kept)
}

/// The simplices (flat, `arity` indices into `points` each) at whose centroid `net`'s figure
/// keeps what the examples keep.
pub(super) fn keeping_figure(
    problem: &Problem,
    net: &Rbf,
    figure: &FigureRanges,
    points: &[Vec<f64>],
    simplices: Vec<usize>,
    arity: usize,
) -> Result<Vec<usize>, SetError> {
    let dim = problem.dim();
    let share = 1.0 / arity as f64;
    let centroids: Vec<f64> = simplices
        .chunks_exact(arity)
        .flat_map(|t| (0..dim).map(move |k| t.iter().map(|&i| points[i][k]).sum::<f64>() * share))
        .collect();
    let mut kept = Vec::with_capacity(simplices.len());
    let count = simplices.len() / arity;
    problem.for_each_prediction(
        net,
        count,
        |k| &centroids[k * dim..(k + 1) * dim],
        |k, y| {
            if figure.holds(y) {
                kept.extend_from_slice(&simplices[k * arity..(k + 1) * arity]);
            }
            ControlFlow::Continue(())
        },
    )?;
    Ok(kept)
}

/// The margin of a grown region: the part of every simplex with vertices on both sides of the
/// region's edge (some admitted, some not) where the set's error bound stays below `epsilon`.
///
/// The set's error `e_v` at each vertex `v` is the distance from the network's prediction to
/// `v`'s appearance: about 0 at the network's centres, below `ε` at the other members and
/// admitted examples, measured at the rest. Over the simplex the bound is the error
/// interpolated linearly between its vertices, `Σ λ_v e_v` in barycentric coordinates, and the
/// margin is where it is below `ε`: the simplex cut by one plane, which crosses each edge
/// from a vertex below `ε` to one above where the interpolated error reaches `ε`. A vertex the
/// network predicts badly (another pass, the other configuration of the arm, a fold) pulls the
/// cut close to the admitted side; one it nearly predicts leaves most of the simplex.
///
/// `within` is the region's examples, ascending; `known` holds errors `net` already gave at
/// some examples (the last round of growth), ascending by example.
///
/// Returns the margin's points and its simplices (triangles in 2-D, tetrahedra in 3-D) over
/// them, flat. Simplices whose vertices are all admitted belong to the region or were refused
/// by its centroid check, and get no margin.
///
/// # Errors
/// [`SetError::Rbf`] when the network cannot be evaluated.
pub(super) fn margin(
    problem: &Problem,
    mesh: &ExampleMesh,
    net: &Rbf,
    within: &[usize],
    known: &[(usize, f64)],
    epsilon: f64,
) -> Result<(Vec<Vec<f64>>, Vec<usize>), SetError> {
    let dim = problem.dim();
    let inside = |v: usize| within.binary_search(&v).is_ok();
    let mut border: Vec<usize> = within
        .iter()
        .flat_map(|&i| mesh.incident(i).iter().copied())
        .filter(|&t| !mesh.simplex(t).iter().all(|&v| inside(v)))
        .collect();
    border.sort_unstable();
    border.dedup();
    // The border's vertices, ascending, and the error at each.
    let mut vertices: Vec<usize> = border
        .iter()
        .flat_map(|&t| mesh.simplex(t).iter().copied())
        .collect();
    vertices.sort_unstable();
    vertices.dedup();
    // The errors `known` holds, and the vertices still to predict (`NaN` until then).
    let mut errors: Vec<f64> = Vec::with_capacity(vertices.len());
    let mut unknown: Vec<usize> = Vec::new();
    for (k, &i) in vertices.iter().enumerate() {
        match known.binary_search_by_key(&i, |&(v, _)| v) {
            Ok(j) => errors.push(known[j].1),
            Err(_) => {
                unknown.push(k);
                errors.push(f64::NAN);
            }
        }
    }
    let at = |k: usize| {
        let i = vertices[unknown[k]];
        (problem.param(i), problem.appearance(i))
    };
    problem.for_each_error(net, unknown.len(), at, |k, e| {
        errors[unknown[k]] = e;
        ControlFlow::Continue(())
    })?;
    for e in &mut errors {
        if e.is_nan() {
            *e = f64::INFINITY;
        }
    }
    let error = |i: usize| errors[vertices.binary_search(&i).unwrap_or_default()];
    let mut points: Vec<Vec<f64>> = Vec::new();
    // Shared points: an example's parameter, or the cut on an edge (lower, higher example).
    let mut at_example: std::collections::HashMap<usize, usize> = Default::default();
    let mut at_cut: std::collections::HashMap<(usize, usize), usize> = Default::default();
    let mut simplices = Vec::new();
    let mut corners: Vec<usize> = Vec::new();
    for t in border {
        let v = mesh.simplex(t);
        corners.clear();
        for (a, &i) in v.iter().enumerate() {
            if error(i) < epsilon {
                let k = *at_example.entry(i).or_insert_with(|| {
                    points.push(problem.param(i).to_vec());
                    points.len() - 1
                });
                corners.push(k);
                continue;
            }
            for &j in v.iter().take(a).chain(v.iter().skip(a + 1)) {
                if error(j) >= epsilon {
                    continue;
                }
                // From j (below ε) towards i (at or above): the error reaches ε at `s`.
                let s = (epsilon - error(j)) / (error(i) - error(j));
                let key = (i.min(j), i.max(j));
                let k = *at_cut.entry(key).or_insert_with(|| {
                    let (pj, pi) = (problem.param(j), problem.param(i));
                    points.push((0..dim).map(|c| pj[c] + s * (pi[c] - pj[c])).collect());
                    points.len() - 1
                });
                corners.push(k);
            }
        }
        split_convex(&points, &corners, dim, &mut simplices);
    }
    Ok((points, simplices))
}

/// Appends simplices filling the convex polytope with vertices `points[corners]` (the cut
/// simplex: 3 or 4 corners in 2-D, 4 to 6 in 3-D), dropping degenerate ones.
fn split_convex(points: &[Vec<f64>], corners: &[usize], dim: usize, out: &mut Vec<usize>) {
    if dim == 2 {
        // A convex polygon: order the corners by angle around their centroid, then fan.
        let m = corners.len() as f64;
        let cx = corners.iter().map(|&k| points[k][0]).sum::<f64>() / m;
        let cy = corners.iter().map(|&k| points[k][1]).sum::<f64>() / m;
        let mut ring = corners.to_vec();
        ring.sort_by(|&a, &b| {
            let angle = |k: usize| (points[k][1] - cy).atan2(points[k][0] - cx);
            angle(a).total_cmp(&angle(b))
        });
        for w in 1..ring.len().saturating_sub(1) {
            let (a, b, c) = (&points[ring[0]], &points[ring[w]], &points[ring[w + 1]]);
            let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            if area.abs() > 0.0 {
                out.extend([ring[0], ring[w], ring[w + 1]]);
            }
        }
        return;
    }
    // 3-D: the corners are in convex position, so their Delaunay tetrahedra fill the polytope.
    let coords: Vec<[f64; 3]> = corners
        .iter()
        .map(|&k| [points[k][0], points[k][1], points[k][2]])
        .collect();
    for tet in crate::region::tetrahedralize(&coords) {
        out.extend(tet.map(|k| corners[k]));
    }
}
