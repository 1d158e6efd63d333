//! A validated, flattened point set (crate-private).

use super::RegionError;

/// Largest coordinate magnitude accepted: squared distances between points of up to 1,024
/// components stay finite.
pub(crate) const MAX_COORD: f64 = 1e150;

/// `n` points of dimension `dim ≥ 1`, all finite and within [`MAX_COORD`], stored row-major.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PointSet {
    dim: usize,
    coords: Vec<f64>,
}

impl PointSet {
    /// Validates and copies caller points.
    ///
    /// # Errors
    /// [`RegionError::Empty`], [`RegionError::ZeroDimension`],
    /// [`RegionError::DimensionMismatch`], [`RegionError::NonFinite`] or
    /// [`RegionError::CoordinateTooLarge`], naming the first point at fault.
    pub(crate) fn try_from_points<P: AsRef<[f64]>>(points: &[P]) -> Result<Self, RegionError> {
        let first = points.first().ok_or(RegionError::Empty)?.as_ref();
        let dim = first.len();
        if dim == 0 {
            return Err(RegionError::ZeroDimension);
        }
        let mut coords = Vec::with_capacity(dim * points.len());
        for (index, p) in points.iter().enumerate() {
            let p = p.as_ref();
            if p.len() != dim {
                return Err(RegionError::DimensionMismatch {
                    index,
                    expected: dim,
                    found: p.len(),
                });
            }
            if let Some((component, &value)) = p.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(RegionError::NonFinite {
                    index,
                    component,
                    value,
                });
            }
            if let Some((component, &value)) =
                p.iter().enumerate().find(|(_, v)| v.abs() > MAX_COORD)
            {
                return Err(RegionError::CoordinateTooLarge {
                    index,
                    component,
                    value,
                    limit: MAX_COORD,
                });
            }
            coords.extend_from_slice(p);
        }
        Ok(Self { dim, coords })
    }

    pub(crate) fn dim(&self) -> usize {
        self.dim
    }

    pub(crate) fn len(&self) -> usize {
        self.coords.len() / self.dim
    }

    pub(crate) fn point(&self, i: usize) -> &[f64] {
        &self.coords[i * self.dim..(i + 1) * self.dim]
    }

    pub(crate) fn to_vecs(&self) -> Vec<Vec<f64>> {
        self.coords
            .chunks_exact(self.dim)
            .map(<[f64]>::to_vec)
            .collect()
    }

    /// Per-axis minimum and maximum.
    pub(crate) fn bbox(&self) -> (Vec<f64>, Vec<f64>) {
        bbox_of(self.dim, self.coords.chunks_exact(self.dim))
    }

    /// Diagonal of the bounding box and the largest absolute coordinate.
    pub(crate) fn scale(&self) -> (f64, f64) {
        let (lo, hi) = self.bbox();
        box_scale(&lo, &hi)
    }
}

/// Per-axis minimum and maximum of `points` of dimension `dim` (infinite for none).
pub(crate) fn bbox_of<'a>(
    dim: usize,
    points: impl IntoIterator<Item = &'a [f64]>,
) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    for p in points {
        for ((l, h), &v) in lo.iter_mut().zip(hi.iter_mut()).zip(p) {
            *l = l.min(v);
            *h = h.max(v);
        }
    }
    (lo, hi)
}

/// The diagonal of the box `lo..hi` and the largest magnitude of a coordinate inside it (of
/// its corners): the scale a relative [`super::Tolerance`] resolves against.
pub(crate) fn box_scale(lo: &[f64], hi: &[f64]) -> (f64, f64) {
    let diag = lo
        .iter()
        .zip(hi)
        .map(|(l, h)| (h - l) * (h - l))
        .sum::<f64>()
        .sqrt();
    let max_abs = lo.iter().chain(hi).fold(0.0_f64, |m, v| m.max(v.abs()));
    (diag, max_abs)
}

/// Lexicographic order of two finite points, with 0 and -0 equal as `==` has them: sorting by
/// it puts equal points next to each other, so `dedup_by` with `==` leaves one of each.
pub(crate) fn lexicographic(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal))
        .find(|o| o.is_ne())
        .unwrap_or(std::cmp::Ordering::Equal)
}

/// Squared Euclidean distance.
pub(crate) fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (fuzz target `hull`, `fuzz/regressions/hull/clamp-with-nan-bounds`): two
    /// collinear points at ±1e300 overflowed the hull's span to NaN, and the first query
    /// panicked in `f64::clamp`.
    #[test]
    fn coordinates_whose_distances_overflow_are_errors() {
        let far = [[1e300, 0.0], [-1e300, 0.0]];
        assert_eq!(
            super::super::Hull::try_new(&far).unwrap_err(),
            RegionError::CoordinateTooLarge {
                index: 0,
                component: 0,
                value: 1e300,
                limit: MAX_COORD
            }
        );
        let edge = [[MAX_COORD, 0.0], [-MAX_COORD, 1.0]];
        let hull = super::super::Hull::try_new(&edge).unwrap();
        assert!(hull.try_contains(&[0.0, 0.5]).unwrap());
        // Regression (fuzz target `hull`, `fuzz/regressions/hull/query-distance-overflows`): a
        // finite query at f64::MAX got a NaN distance; such queries are errors.
        assert_eq!(
            hull.try_nearest_point(&[f64::MAX, 0.0]).unwrap_err(),
            RegionError::QueryTooLarge {
                component: 0,
                value: f64::MAX,
                limit: MAX_COORD
            }
        );
    }

    #[test]
    fn errors_name_the_point() {
        let empty: [[f64; 2]; 0] = [];
        assert_eq!(PointSet::try_from_points(&empty), Err(RegionError::Empty));
        let zero: [Vec<f64>; 1] = [vec![]];
        assert_eq!(
            PointSet::try_from_points(&zero),
            Err(RegionError::ZeroDimension)
        );
        let mixed = [vec![0.0, 1.0], vec![1.0, 2.0], vec![3.0]];
        assert_eq!(
            PointSet::try_from_points(&mixed),
            Err(RegionError::DimensionMismatch {
                index: 2,
                expected: 2,
                found: 1
            })
        );
        let nan = [[0.0, 1.0], [1.0, f64::INFINITY]];
        assert!(matches!(
            PointSet::try_from_points(&nan),
            Err(RegionError::NonFinite {
                index: 1,
                component: 1,
                ..
            })
        ));
    }

    #[test]
    fn scale_and_access() {
        let s = PointSet::try_from_points(&[[0.0, 0.0], [3.0, 4.0]]).unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s.point(1), &[3.0, 4.0]);
        let (diag, max_abs) = s.scale();
        assert!((diag - 5.0).abs() < 1e-12);
        assert!((max_abs - 4.0).abs() < 1e-12);
    }
}
