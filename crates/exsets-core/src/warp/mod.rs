//! Dense correspondence and image warping (paper §2, Fig. 3).
//!
//! Texture lives in shape-normalised (canonical) coordinates; shape is the displacement from a
//! canonical example; an image is a blended texture warped by an interpolated shape.
//!
//! * [`CanonicalMesh`] triangulates the canonical example's contour once. Every example's mesh
//!   vertices are its contour points plus fixed linear combinations of them, so the same
//!   triangle list gives the dense correspondence between all examples.
//! * [`Warper`] / [`warp`] draw a piecewise-affine warp of a [`PremulImage`] (premultiplied
//!   RGBA8) with exact shared edges, bilinear sampling, pixel centres at `(x + 0.5, y + 0.5)`
//!   and a 4 × 4 supersampled silhouette.
//! * [`CanonicalTexture`] is an example image warped back to the canonical frame.
//! * [`BlendWarper`] / [`blend_warp`] blend textures with given weights and warp the blend to
//!   a new shape — the per-frame fast path.

mod blend;
mod check;
mod error;
mod frame;
mod mesh;
mod polygon;
mod premul;
mod raster;
mod sample;
mod stats;
mod texture;
mod triangle;

pub use blend::{BlendWarper, TermPruner, TextureBlend, blend_warp};
pub use error::WarpError;
pub use frame::CanonicalFrame;
pub use mesh::{
    CanonicalMesh, DEFAULT_TEXELS_PER_PX, MAX_FRAME_TEXELS, MAX_TEXELS_PER_PX, MeshOptions,
};
pub(crate) use mesh::{TEXELS_PER_PX_RULE, texels_per_px_ok};
pub(crate) use polygon::signed_area2;
pub(crate) use premul::check_size;
pub use premul::{PremulImage, rgba_opaque};
pub use raster::{Warper, warp};
pub use stats::WarpStats;
pub use texture::CanonicalTexture;
