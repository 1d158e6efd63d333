//! Plane geometry on closed polygons: area, simplicity, inside tests and mean value coordinates.

use glam::DVec2;

use super::WarpError;

/// Twice the signed area of the closed polygon (positive for counter-clockwise in a y-up frame,
/// i.e. clockwise on screen).
#[must_use]
pub(crate) fn signed_area2(points: &[DVec2]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| points[i].perp_dot(points[(i + 1) % n]))
        .sum()
}

/// Checks that the closed polygon through `points` is simple: no repeated consecutive point,
/// no two edges crossing or touching except neighbours at their shared end, and no edge
/// doubling back along its predecessor.
///
/// # Errors
/// [`WarpError::DuplicatePoint`] or [`WarpError::SelfIntersection`].
pub(crate) fn check_simple(points: &[DVec2]) -> Result<(), WarpError> {
    let n = points.len();
    for i in 0..n {
        let j = (i + 1) % n;
        if points[i] == points[j] {
            return Err(WarpError::DuplicatePoint {
                first: i,
                second: j,
            });
        }
    }
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        // The next edge must not fold back onto this one.
        let c = points[(i + 2) % n];
        if (b - a).perp_dot(c - b) == 0.0 && (b - a).dot(c - b) < 0.0 {
            return Err(WarpError::SelfIntersection {
                first: i,
                second: (i + 1) % n,
            });
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // neighbours through the closing point
            }
            let (c, d) = (points[j], points[(j + 1) % n]);
            if segments_touch(a, b, c, d) {
                return Err(WarpError::SelfIntersection {
                    first: i,
                    second: j,
                });
            }
        }
    }
    Ok(())
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments `ab` and `cd` share a point.
fn segments_touch(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(c, d, a))
        || (d2 == 0.0 && on_segment(c, d, b))
        || (d3 == 0.0 && on_segment(a, b, c))
        || (d4 == 0.0 && on_segment(a, b, d))
}

/// Even-odd point-in-polygon test.
#[must_use]
pub(crate) fn contains(points: &[DVec2], p: DVec2) -> bool {
    let n = points.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the nearest polygon edge.
#[must_use]
pub(crate) fn distance_to_boundary(points: &[DVec2], p: DVec2) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            (a + ab * t).distance(p)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Mean value coordinates (Floater 2003, in the signed-angle form valid for non-convex simple
/// polygons) of a point strictly inside the polygon: weights `λ_i` with `Σ λ_i = 1` and
/// `Σ λ_i p_i = p`. Some weights are negative where the polygon is not convex.
#[must_use]
pub(crate) fn mean_value_coordinates(points: &[DVec2], p: DVec2) -> Vec<f64> {
    let n = points.len();
    let d: Vec<DVec2> = points.iter().map(|&v| v - p).collect();
    let r: Vec<f64> = d.iter().map(|v| v.length()).collect();
    // tan(α_i / 2) for the signed angle α_i between d_i and d_{i+1}.
    let tan_half: Vec<f64> = (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            d[i].perp_dot(d[j]) / (r[i] * r[j] + d[i].dot(d[j]))
        })
        .collect();
    let mut w: Vec<f64> = (0..n)
        .map(|i| (tan_half[(i + n - 1) % n] + tan_half[i]) / r[i])
        .collect();
    let sum: f64 = w.iter().sum();
    for wi in &mut w {
        *wi /= sum;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<DVec2> {
        vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(0.0, 4.0),
        ]
    }

    #[test]
    fn area_and_containment() {
        assert_eq!(signed_area2(&square()), 32.0);
        assert!(contains(&square(), DVec2::new(1.0, 3.0)));
        assert!(!contains(&square(), DVec2::new(5.0, 3.0)));
        assert!((distance_to_boundary(&square(), DVec2::new(1.0, 2.0)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn simplicity() {
        assert!(check_simple(&square()).is_ok());
        let bowtie = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(0.0, 4.0),
        ];
        assert_eq!(
            check_simple(&bowtie),
            Err(WarpError::SelfIntersection {
                first: 0,
                second: 2
            })
        );
        let mut dup = square();
        dup.insert(1, DVec2::new(0.0, 0.0));
        assert_eq!(
            check_simple(&dup),
            Err(WarpError::DuplicatePoint {
                first: 0,
                second: 1
            })
        );
        // A spike that doubles back along itself.
        let spike = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 3.0),
        ];
        assert!(check_simple(&spike).is_err());
    }

    #[test]
    fn mean_value_coordinates_reproduce_the_point_on_a_non_convex_polygon() {
        let l_shape = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(6.0, 0.0),
            DVec2::new(6.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 6.0),
            DVec2::new(0.0, 6.0),
        ];
        for p in [
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 5.0),
            DVec2::new(5.0, 1.5),
        ] {
            let w = mean_value_coordinates(&l_shape, p);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            let q: DVec2 = w.iter().zip(&l_shape).map(|(&wi, &v)| v * wi).sum();
            assert!(q.distance(p) < 1e-10, "{q} vs {p}");
        }
    }
}
