//! Convex hulls and support regions on arbitrary points and queries.

use arbitrary::{Result, Unstructured};
use exsets_core::region::{Hull, Region, SupportRegion, Tolerance};

use super::input::{number, points};

/// Largest coordinate for which clamping is required to be idempotent here: beyond it the
/// tolerance (relative to the bounding box) is below the spacing of `f64`s near the points.
const MODERATE: f64 = 1e6;

/// Checks one region against one query: the checked calls fail exactly on bad queries, the
/// fast calls agree with them, and — with the default tolerance, which is far above rounding
/// error — a query inside clamps to itself and clamping a clamped point changes nothing. A
/// caller's tolerance may be below the rounding error at the points' scale
/// (`Tolerance::Absolute(1e-300)`, or 4 against coordinates of 1e36), and then containment
/// and the nearest point may disagree by that rounding.
fn check(
    region: &Region,
    q: &[f64],
    default_tolerance: bool,
    u: &mut Unstructured<'_>,
) -> Result<()> {
    let dim = region.dim();
    // Beyond ±1e150 distances overflow; such queries are refused like non-finite ones.
    let well_formed = q.len() == dim && q.iter().all(|v| v.abs() <= 1e150);
    let inside = region.try_contains(q);
    assert_eq!(
        inside.is_ok(),
        well_formed,
        "try_contains({q:?}): {inside:?}"
    );
    let near = region.try_nearest_point(q);
    assert_eq!(
        near.is_ok(),
        well_formed,
        "try_nearest_point({q:?}): {near:?}"
    );
    let mut wrong = vec![0.0; dim + 1];
    assert!(region.try_nearest_point_into(q, &mut wrong).is_err());
    let (Ok(inside), Ok((p, d))) = (inside, near) else {
        return Ok(());
    };
    assert_eq!(region.contains(q), inside);
    assert!(d >= 0.0, "distance {d} from {q:?}");
    if inside && default_tolerance {
        assert!(
            d == 0.0 && p == q,
            "{q:?} is inside but clamps to {p:?} at {d}"
        );
    }
    let moderate = q.iter().chain(&p).all(|v| v.abs() <= MODERATE);
    if default_tolerance && moderate && u.ratio(1, 2)? {
        let (p2, d2) = match region.try_nearest_point(&p) {
            Ok(r) => r,
            Err(e) => panic!("the clamped point {p:?} of {q:?} is refused: {e}"),
        };
        if dim <= 2 {
            // Exact paths (intervals, polygons): clamping again moves nothing.
            assert!(
                d2 == 0.0 && p2 == p,
                "clamping is not idempotent: {q:?} → {p:?} → {p2:?} (distance {d2}, tolerance {})",
                region.tolerance()
            );
        } else {
            // Wolfe's iteration (3-D and up) stops on a duality gap of 1e-13 of the largest
            // squared distance from the query to a point: the clamped point is good to about
            // 3e-7 of that distance, above the tolerance (1e-9 of the bounding-box diagonal);
            // fuzz/regressions/hull/wolfe-* is such a case. Checked: 1e-6 of the scale.
            let reach = q.iter().chain(&p).fold(0.0_f64, |m, v| m.max(v.abs()));
            let scale = region.tolerance() / Tolerance::DEFAULT_RELATIVE + reach;
            assert!(
                d2 <= 1e-6 * scale,
                "clamping moves again by {d2}: {q:?} → {p:?} → {p2:?} (tolerance {})",
                region.tolerance()
            );
        }
    }
    Ok(())
}

/// [`super::Target::Hull`].
pub(crate) fn hull(u: &mut Unstructured<'_>) -> Result<()> {
    let n = u.int_in_range(0..=16)?;
    let dim = *u.choose(&[0, 1, 2, 2, 2, 3, 4])?;
    let pts = points(u, n, dim, number)?;
    let tolerance = match u.int_in_range(0u8..=7)? {
        0 => Tolerance::Relative(number(u)?),
        1 => Tolerance::Absolute(number(u)?),
        _ => Tolerance::default(),
    };
    let max_edge = if u.ratio(1, 4)? {
        number(u)?
    } else {
        f64::from(u.int_in_range(1u8..=8)?)
    };
    let mut regions = Vec::new();
    if let Ok(h) = Hull::try_with_tolerance(&pts, tolerance) {
        regions.push(Region::from(h));
    }
    if let Ok(s) = SupportRegion::try_with_tolerance(&pts, max_edge, tolerance) {
        regions.push(Region::from(s));
    }
    let count = u.int_in_range(0..=4)?;
    let mut queries = points(u, count, dim, number)?;
    queries.extend(pts.iter().take(2).cloned());
    for region in &regions {
        let _ = region.area();
        for q in &queries {
            check(region, q, tolerance == Tolerance::default(), u)?;
        }
    }
    Ok(())
}
