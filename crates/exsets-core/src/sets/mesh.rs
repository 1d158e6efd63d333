//! The Delaunay triangulation of all examples' parameters (2-D), over which validated regions
//! grow ([`ValidityMode::Validated`](super::ValidityMode::Validated)).

use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::error::SetError;
use super::problem::Problem;
use crate::hull::HullError;

/// Triangles of the examples' Delaunay triangulation, and the triangles around each example.
///
/// Vertices are example indices; examples at one parameter are represented by the lowest
/// index (the others belong to no triangle). Collinear examples have no triangle at all.
#[derive(Debug, Clone)]
pub(crate) struct ExampleMesh {
    /// Counter-clockwise, as example indices.
    triangles: Vec<[usize; 3]>,
    /// Per example, the triangles it is a vertex of (`incident[start[i]..start[i + 1]]`).
    start: Vec<usize>,
    incident: Vec<usize>,
}

impl ExampleMesh {
    /// The triangulation of the 2-D parameters of `problem`.
    ///
    /// # Errors
    /// [`HullError::CoordinateOutOfRange`] for a parameter beyond spade's range.
    pub(crate) fn new(problem: &Problem) -> Result<Self, SetError> {
        debug_assert_eq!(problem.dim(), 2, "the example mesh is 2-D");
        let n = problem.len();
        let mut tri: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        // Vertex handle index -> lowest example index at that position.
        let mut owner: Vec<usize> = Vec::with_capacity(n);
        for index in 0..n {
            let p = problem.param(index);
            let flush = |v: f64| {
                if v.abs() < spade::MIN_ALLOWED_VALUE {
                    0.0
                } else {
                    v
                }
            };
            let out_of_range = |component: usize| {
                SetError::Hull(HullError::CoordinateOutOfRange {
                    index,
                    component,
                    value: p[component],
                })
            };
            if let Some(component) = (0..2).find(|&k| p[k].abs() > spade::MAX_ALLOWED_VALUE) {
                return Err(out_of_range(component));
            }
            let h = tri
                .insert(Point2::new(flush(p[0]), flush(p[1])))
                .map_err(|_| out_of_range(0))?;
            if h.index() >= owner.len() {
                owner.resize(h.index() + 1, usize::MAX);
            }
            if owner[h.index()] == usize::MAX {
                owner[h.index()] = index;
            }
        }
        let mut triangles = Vec::with_capacity(tri.num_inner_faces());
        for f in tri.inner_faces() {
            let v = f.vertices();
            triangles.push([
                owner[v[0].fix().index()],
                owner[v[1].fix().index()],
                owner[v[2].fix().index()],
            ]);
        }
        let mut count = vec![0_usize; n + 1];
        for t in &triangles {
            for &v in t {
                count[v + 1] += 1;
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let start = count.clone();
        let mut fill = count;
        let mut incident = vec![0; start[n]];
        for (k, t) in triangles.iter().enumerate() {
            for &v in t {
                incident[fill[v]] = k;
                fill[v] += 1;
            }
        }
        Ok(Self {
            triangles,
            start,
            incident,
        })
    }

    pub(crate) fn triangle(&self, t: usize) -> [usize; 3] {
        self.triangles[t]
    }

    /// The triangles example `i` is a vertex of.
    pub(crate) fn incident(&self, i: usize) -> &[usize] {
        &self.incident[self.start[i]..self.start[i + 1]]
    }
}
