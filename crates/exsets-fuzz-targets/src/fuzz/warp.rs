//! Meshes, textures and warps on arbitrary contours, triangles and images.

use arbitrary::{Result, Unstructured};
use exsets_core::warp::{
    BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend, Warper,
};
use glam::DVec2;

use super::input::number;

/// A small image (0–12 px a side; zero sizes are refused with an error).
fn image(u: &mut Unstructured<'_>) -> Result<Option<PremulImage>> {
    let (w, h) = (u.int_in_range(0u32..=12)?, u.int_in_range(0u32..=12)?);
    let len = if u.ratio(1, 16)? {
        u.int_in_range(0..=200)?
    } else {
        (w * h) as usize
    };
    let pixels = (0..len)
        .map(|_| u.arbitrary::<[u8; 4]>())
        .collect::<Result<Vec<_>>>()?;
    Ok(PremulImage::from_pixels(w, h, pixels).ok())
}

/// A contour: mostly a star-shaped polygon around a centre (so meshes often build), else
/// arbitrary points.
fn contour(u: &mut Unstructured<'_>) -> Result<Vec<DVec2>> {
    let n = u.int_in_range(0..=9)?;
    if u.ratio(1, 3)? {
        return (0..n)
            .map(|_| Ok(DVec2::new(number(u)?, number(u)?)))
            .collect();
    }
    let centre = DVec2::new(
        f64::from(u.int_in_range(0u8..=16)?),
        f64::from(u.int_in_range(0u8..=16)?),
    );
    (0..n)
        .map(|k| {
            let angle = std::f64::consts::TAU * k as f64 / n as f64;
            let radius = f64::from(u.int_in_range(1u8..=12)?);
            Ok(centre + radius * DVec2::from_angle(angle))
        })
        .collect()
}

/// `points` moved a little, or arbitrary points of any count.
fn moved(u: &mut Unstructured<'_>, points: &[DVec2]) -> Result<Vec<DVec2>> {
    if u.ratio(1, 8)? {
        let n = u.int_in_range(0..=points.len() + 1)?;
        return (0..n)
            .map(|_| Ok(DVec2::new(number(u)?, number(u)?)))
            .collect();
    }
    points
        .iter()
        .map(|&p| {
            Ok(if u.ratio(1, 4)? {
                p + DVec2::new(number(u)?, number(u)?)
            } else {
                p
            })
        })
        .collect()
}

/// [`super::Target::Warp`].
pub(crate) fn warp(u: &mut Unstructured<'_>) -> Result<()> {
    let canonical = contour(u)?;
    let mut options = MeshOptions::default();
    if u.ratio(1, 3)? {
        options = options.with_interior_spacing_px(if u.ratio(1, 2)? {
            number(u)?
        } else {
            f64::from(u.int_in_range(1u8..=6)?)
        });
    }
    let Some(src) = image(u)? else {
        return Ok(());
    };
    let Some(mut out) = image(u)? else {
        return Ok(());
    };

    // A raw warp with arbitrary vertices and triangles.
    let src_vertices = moved(u, &canonical)?;
    let dst_vertices = moved(u, &canonical)?;
    let triangles = (0..u.int_in_range(0..=6)?)
        .map(|_| {
            Ok([
                u.int_in_range(0u32..=9)?,
                u.int_in_range(0u32..=9)?,
                u.int_in_range(0u32..=9)?,
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    let _ = Warper::new().warp_into(&src, &src_vertices, &dst_vertices, &triangles, &mut out);

    // The mesh pipeline: mesh, textures from moved contours, a blend warped to another.
    let Ok(mesh) = CanonicalMesh::new(&canonical, options) else {
        return Ok(());
    };
    let mut textures = Vec::new();
    for _ in 0..u.int_in_range(1..=3)? {
        let example = moved(u, &canonical)?;
        let mut vertices = Vec::new();
        if mesh.vertices_for(&example, &mut vertices).is_err() {
            continue;
        }
        if let Ok(t) = CanonicalTexture::new(&mesh, &src, &vertices) {
            textures.push(t);
        }
    }
    let weights = (0..textures.len() + usize::from(u.ratio(1, 16)?))
        .map(|_| number(u))
        .collect::<Result<Vec<_>>>()?;
    let target = moved(u, &canonical)?;
    let mut dst = Vec::new();
    if mesh.vertices_for(&target, &mut dst).is_ok() {
        let mut warper = BlendWarper::new();
        let _ = warper.warp_into(
            &mesh,
            TextureBlend::new(&textures, &weights),
            &dst,
            &mut out,
        );
        // The same by index, some indices possibly naming no texture.
        let indices = (0..weights.len())
            .map(|_| u.int_in_range(0..=textures.len()))
            .collect::<Result<Vec<_>>>()?;
        let chosen = TextureBlend::chosen(&textures, &indices, &weights);
        let _ = warper.warp_into(&mesh, chosen, &dst, &mut out);
    }
    Ok(())
}
