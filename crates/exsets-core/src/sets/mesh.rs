//! The Delaunay triangulation of all examples' parameters (triangles in 2-D, tetrahedra in
//! 3-D), over which validated regions grow
//! ([`RegionRule::Validated`](super::RegionRule::Validated)).

use spade::{DelaunayTriangulation, Point2, Triangulation};

use super::error::SetError;
use super::problem::Problem;
use crate::region::RegionError;

/// Simplices (triangles or tetrahedra) of the examples' Delaunay triangulation, and the
/// simplices around each example.
///
/// Vertices are example indices; examples at one parameter are represented by the lowest
/// index (the others belong to no simplex). Collinear (2-D) or coplanar (3-D) examples have no
/// simplex at all.
#[derive(Debug, Clone)]
pub(crate) struct ExampleMesh {
    /// Vertices per simplex: `d + 1`.
    arity: usize,
    /// Simplex `t` is `vertices[arity·t..arity·(t + 1)]`, positively oriented.
    vertices: Vec<usize>,
    /// Per example, the simplices it is a vertex of (`incident[start[i]..start[i + 1]]`).
    start: Vec<usize>,
    incident: Vec<usize>,
}

impl ExampleMesh {
    /// Whether parameters of dimension `dim` have a mesh: 2 and 3.
    pub(crate) fn supports(dim: usize) -> bool {
        matches!(dim, 2 | 3)
    }

    /// The triangulation of the 2-D or 3-D parameters of `problem`.
    ///
    /// # Errors
    /// [`RegionError::CoordinateOutOfRange`] for a 2-D parameter beyond spade's range.
    pub(crate) fn new(problem: &Problem) -> Result<Self, SetError> {
        debug_assert!(
            Self::supports(problem.dim()),
            "the example mesh is 2-D or 3-D"
        );
        if problem.dim() == 3 {
            let points: Vec<[f64; 3]> = (0..problem.len())
                .map(|i| {
                    let p = problem.param(i);
                    [p[0], p[1], p[2]]
                })
                .collect();
            let tets = crate::region::tetrahedralize(&points);
            return Ok(Self::from_simplices(problem.len(), 4, tets.concat()));
        }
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
                SetError::Region(RegionError::CoordinateOutOfRange {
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
        let mut vertices = Vec::with_capacity(3 * tri.num_inner_faces());
        for f in tri.inner_faces() {
            vertices.extend(f.vertices().map(|v| owner[v.fix().index()]));
        }
        Ok(Self::from_simplices(n, 3, vertices))
    }

    fn from_simplices(n: usize, arity: usize, vertices: Vec<usize>) -> Self {
        let mut count = vec![0_usize; n + 1];
        for &v in &vertices {
            count[v + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let start = count.clone();
        let mut fill = count;
        let mut incident = vec![0; start[n]];
        for (k, t) in vertices.chunks_exact(arity).enumerate() {
            for &v in t {
                incident[fill[v]] = k;
                fill[v] += 1;
            }
        }
        Self {
            arity,
            vertices,
            start,
            incident,
        }
    }

    /// Vertices per simplex: 3 in 2-D, 4 in 3-D.
    pub(crate) fn arity(&self) -> usize {
        self.arity
    }

    pub(crate) fn simplex(&self, t: usize) -> &[usize] {
        &self.vertices[self.arity * t..self.arity * (t + 1)]
    }

    /// The simplices example `i` is a vertex of.
    pub(crate) fn incident(&self, i: usize) -> &[usize] {
        &self.incident[self.start[i]..self.start[i + 1]]
    }
}
