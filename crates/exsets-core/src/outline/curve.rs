//! [`Outline`]: a closed outline, with the arc length to locate and sample points along it.

use glam::DVec2;

/// A closed outline: a polygon without its closing point repeated, clockwise on screen, with the
/// arc length at each vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    points: Vec<DVec2>,
    /// `arc[i]`: arc length from point 0 to point `i`; `arc[n]`: the whole length.
    arc: Vec<f64>,
}

impl Outline {
    /// The outline through `points` (closed: the last joins the first), turned clockwise on
    /// screen if it is not. Repeated consecutive points are dropped.
    ///
    /// Returns `None` for fewer than three distinct points or a non-finite one.
    #[must_use]
    pub fn new(points: &[DVec2]) -> Option<Self> {
        let mut pts: Vec<DVec2> = Vec::with_capacity(points.len());
        for &p in points {
            if !p.is_finite() {
                return None;
            }
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if pts.len() < 3 {
            return None;
        }
        if signed_area(&pts) < 0.0 {
            pts.reverse();
        }
        let mut arc = Vec::with_capacity(pts.len() + 1);
        let mut s = 0.0;
        arc.push(0.0);
        for (i, p) in pts.iter().enumerate() {
            s += p.distance(pts[(i + 1) % pts.len()]);
            arc.push(s);
        }
        (s > 0.0).then_some(Self { points: pts, arc })
    }

    /// The vertices.
    #[must_use]
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// The whole length.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.arc[self.points.len()]
    }

    /// The area enclosed (positive).
    #[must_use]
    pub fn area(&self) -> f64 {
        signed_area(&self.points)
    }

    /// The arc length, from point 0, of the outline's point nearest `p`.
    #[must_use]
    pub fn locate(&self, p: DVec2) -> f64 {
        let n = self.points.len();
        let mut best = (f64::INFINITY, 0.0);
        for i in 0..n {
            let (a, b) = (self.points[i], self.points[(i + 1) % n]);
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
            let d = p.distance_squared(a + t * ab);
            if d < best.0 {
                best = (d, self.arc[i] + t * (self.arc[i + 1] - self.arc[i]));
            }
        }
        best.1
    }

    /// The point at arc length `s` from point 0 (taken modulo the length).
    #[must_use]
    pub fn at(&self, s: f64) -> DVec2 {
        let s = s.rem_euclid(self.length());
        // The segment holding `s`: the last vertex whose arc length is ≤ s.
        let i = self
            .arc
            .partition_point(|&a| a <= s)
            .saturating_sub(1)
            .min(self.points.len() - 1);
        let (a, b) = (self.points[i], self.points[(i + 1) % self.points.len()]);
        let span = self.arc[i + 1] - self.arc[i];
        let t = if span > 0.0 {
            (s - self.arc[i]) / span
        } else {
            0.0
        };
        a.lerp(b, t)
    }
}

/// The shoelace area, positive for an outline clockwise on screen (`y` down).
fn signed_area(points: &[DVec2]) -> f64 {
    crate::warp::signed_area2(points) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outlines_run_clockwise_on_screen_from_either_order() {
        let square = [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 0.0),
        ];
        let a = Outline::new(&square).unwrap();
        let mut reversed = square;
        reversed.reverse();
        let b = Outline::new(&reversed).unwrap();
        assert!(a.area() > 0.0 && (a.area() - 4.0).abs() < 1e-12);
        assert!((b.area() - 4.0).abs() < 1e-12);
        assert!((a.at(3.0) - a.at(3.0 + a.length())).length() < 1e-12);
        assert!((a.locate(a.at(5.5)) - 5.5).abs() < 1e-12);
        assert!(Outline::new(&square[..2]).is_none());
        assert!(Outline::new(&[square[0], square[1], DVec2::NAN]).is_none());
    }
}
