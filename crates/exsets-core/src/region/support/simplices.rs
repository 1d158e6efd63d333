//! Support regions made of given simplices: triangles in 2-D, tetrahedra in 3-D.

use super::{Kind, Made, SupportRegion};
#[cfg(doc)]
use crate::region::Hull;
use crate::region::planar::Planar;
use crate::region::points::{PointSet, dist2};
use crate::region::solid::Solid;
use crate::region::{RegionError, Tolerance};

impl SupportRegion {
    /// The region made of the given triangles of 2-D `points` (input indices, either
    /// orientation) and of the points in none of them: for a region whose triangles were
    /// chosen elsewhere, such as the examples' triangles a set's network was checked on
    /// ([`RegionRule::Validated`](crate::RegionRule::Validated)).
    /// [`max_edge`](Self::max_edge) is then the longest edge of the triangles (0 for none).
    ///
    /// # Errors
    /// The point errors of [`Hull::try_new`]; [`RegionError::TrianglesNotPlanar`] for points
    /// that are not 2-D; [`RegionError::TriangleIndex`] for a triangle naming a point out of
    /// range or one point twice; [`RegionError::InvalidTolerance`].
    pub fn try_from_triangles<P: AsRef<[f64]>>(
        points: &[P],
        triangles: Vec<[usize; 3]>,
        tolerance: Tolerance,
    ) -> Result<Self, RegionError> {
        let tolerance = tolerance.check()?;
        let points = PointSet::try_from_points(points)?;
        if points.dim() != 2 {
            return Err(RegionError::TrianglesNotPlanar { dim: points.dim() });
        }
        let planar = Planar::from_triangles(&points, triangles)?;
        let simplices: Vec<&[usize]> = planar.triangles().iter().map(|t| &t[..]).collect();
        let max_edge = longest_edge(&points, &simplices);
        Ok(Self::of_simplices(
            points,
            tolerance,
            max_edge,
            Kind::Planar(planar),
        ))
    }

    /// A region of given simplices: the tolerance resolved on `points`, `max_edge` the
    /// simplices' longest edge.
    fn of_simplices(points: PointSet, tolerance: Tolerance, max_edge: f64, kind: Kind) -> Self {
        let (diag, max_abs) = points.scale();
        let tol = tolerance.resolve(diag, max_abs);
        Self {
            points,
            max_edge,
            tolerance,
            tol,
            kind,
            made: Made::FromSimplices,
        }
    }

    /// The 3-D region made of the given tetrahedra of `points` (input indices, either
    /// orientation) and of the points in none of them: the 3-D counterpart of
    /// [`try_from_triangles`](Self::try_from_triangles), for the examples' tetrahedra a set's
    /// network was checked on ([`RegionRule::Validated`](crate::RegionRule::Validated)).
    /// [`max_edge`](Self::max_edge) is the longest edge of the tetrahedra (0 for none).
    ///
    /// # Errors
    /// The point errors of [`Hull::try_new`]; [`RegionError::TetrahedraNotSolid`] for points
    /// that are not 3-D; [`RegionError::TriangleIndex`] for a tetrahedron naming a point out of
    /// range or one point twice; [`RegionError::InvalidTolerance`].
    pub fn try_from_tetrahedra<P: AsRef<[f64]>>(
        points: &[P],
        tetrahedra: Vec<[usize; 4]>,
        tolerance: Tolerance,
    ) -> Result<Self, RegionError> {
        let tolerance = tolerance.check()?;
        let points = PointSet::try_from_points(points)?;
        if points.dim() != 3 {
            return Err(RegionError::TetrahedraNotSolid { dim: points.dim() });
        }
        let solid = Solid::from_tetrahedra(&points, tetrahedra)?;
        let simplices: Vec<&[usize]> = solid.tetrahedra().iter().map(|t| &t[..]).collect();
        let max_edge = longest_edge(&points, &simplices);
        Ok(Self::of_simplices(
            points,
            tolerance,
            max_edge,
            Kind::Solid(solid),
        ))
    }
}

/// The longest edge of any of `simplices` (index lists into `points`); 0 for none.
fn longest_edge(points: &PointSet, simplices: &[&[usize]]) -> f64 {
    let mut longest = 0.0_f64;
    for v in simplices {
        for (k, &a) in v.iter().enumerate() {
            for &b in &v[k + 1..] {
                longest = longest.max(dist2(points.point(a), points.point(b)));
            }
        }
    }
    longest.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::region::support::tests::l_shape;

    #[test]
    fn a_region_of_given_triangles_round_trips_and_checks_its_input() {
        let pts = l_shape();
        let by_edge = SupportRegion::try_new(&pts, 1.5).unwrap();
        let given = by_edge.triangles().to_vec();
        let made = SupportRegion::try_from_triangles(&pts, given, Tolerance::default()).unwrap();
        assert_eq!(made.triangles(), by_edge.triangles());
        assert!(
            made.max_edge() > 0.0 && made.max_edge() <= 1.5,
            "{}",
            made.max_edge()
        );
        for q in [[3.0, 1.0], [4.0, 2.5], [0.5, 0.0], [9.0, 9.0]] {
            assert_eq!(made.contains(&q), by_edge.contains(&q), "{q:?}");
        }
        // Saved with its triangles, loaded as the same region; a region made by `max_edge`
        // saves as before, without them.
        let json = serde_json::to_string(&made).unwrap();
        assert!(json.contains("\"triangles\""), "{json}");
        let back: SupportRegion = serde_json::from_str(&json).unwrap();
        assert_eq!(back.triangles(), made.triangles());
        assert_eq!(serde_json::to_string(&back).unwrap(), json);
        assert!(
            !serde_json::to_string(&by_edge)
                .unwrap()
                .contains("triangles")
        );
        let bad = r#"{"points":[[0.0,0.0],[1.0,0.0],[0.0,1.0]],"max_edge":1.0,"tolerance":{"Relative":1e-9},"triangles":[[0,1,3]]}"#;
        let err = serde_json::from_str::<SupportRegion>(bad).unwrap_err();
        assert!(err.to_string().contains("triangles[0]"), "{err}");
        assert_eq!(
            SupportRegion::try_from_triangles(
                &[[0.0], [1.0], [2.0]],
                vec![[0, 1, 2]],
                Tolerance::default()
            )
            .unwrap_err(),
            RegionError::TrianglesNotPlanar { dim: 1 }
        );
    }
}
