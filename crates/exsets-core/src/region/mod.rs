//! Parameter-space hulls and valid regions.
//!
//! Example sets are judged by the examples on their convex hull in parameter space (the
//! paper's `H_x(s)`), and at query time a set is chosen when its *valid region* contains the
//! query, else the query is clamped to the nearest point of a valid region (§3–§4).
//!
//! * [`Hull`] — the convex hull of a point set in any dimension: vertices / interior members,
//!   containment, nearest point; exact and allocation-free in 2-D.
//! * [`SupportRegion`] — a valid region that follows the examples: in 2-D, the union of the
//!   members' short Delaunay triangles, short edges and the members themselves.
//! * [`Region`] — either of the two behind one API, so set learning and selection treat both
//!   alike.
//!
//! Tolerances are absolute lengths resolved from a [`Tolerance`] (default `1e-9 ×` the
//! bounding-box diagonal); errors are [`RegionError`].

mod bvh;
mod convex;
mod delaunay3;
mod error;
mod geometry;
mod grid;
mod grid3;
mod intervals;
mod planar;
mod points;
mod polygon;
mod set_region;
mod solid;
mod span;
mod support;
mod tolerance;
mod wolfe;

pub use convex::Hull;
pub use error::RegionError;
pub use set_region::Region;
pub use support::SupportRegion;
pub use tolerance::Tolerance;

pub(crate) use delaunay3::tetrahedralize;
pub(crate) use points::{MAX_COORD, bbox_of, box_scale, dist2, lexicographic};
pub(crate) use wolfe::nearest_in_hull_of_all;
