//! Texels a part's texture cannot see: where a part drawn later covered it in the example, and
//! how they are completed from the other examples that do see them.
//!
//! A part's texture is read from the example's image inside the part's contour. Where a later
//! part (the forearm) lies over it (the upper arm near the elbow, or across it where the arm
//! folds), the image shows the later part, and a blend of such textures would show a ghost of
//! it wherever the later part has moved. The texel is the same physical point of the part in
//! every example's texture (that is what the canonical frame is for), so it is taken from the
//! nearest examples, in parameter space, whose images do show it.

use glam::DVec2;
use rayon::prelude::*;

use crate::warp::{CanonicalMesh, CanonicalTexture, PremulImage, WarpError, Warper};

/// At most this many nearest examples are asked for an occluded texel; beyond them it keeps
/// what the example's own image shows (bounded work on textures no example sees at all).
pub(crate) const MAX_DONORS: usize = 32;

/// Opaque white at the pixels (centres) inside any of `polygons` (even-odd, per polygon),
/// transparent elsewhere: the pixels of the example image that later parts were drawn on.
pub(crate) fn occluder_mask(
    (width, height): (u32, u32),
    polygons: &[&[DVec2]],
) -> Result<PremulImage, WarpError> {
    let mut mask = PremulImage::new(width, height)?;
    let w = width as usize;
    let mut crossings = Vec::new();
    for polygon in polygons {
        let (lo, hi) = polygon
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        let rows =
            (lo.floor().max(0.0) as usize)..(hi.ceil().clamp(0.0, f64::from(height)) as usize);
        for row in rows {
            let y = row as f64 + 0.5;
            crossings.clear();
            for (k, &a) in polygon.iter().enumerate() {
                let b = polygon[(k + 1) % polygon.len()];
                if (a.y <= y) != (b.y <= y) {
                    crossings.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            crossings.sort_by(f64::total_cmp);
            for span in crossings.chunks_exact(2) {
                // Pixel centres x + 0.5 inside [span[0], span[1]).
                let x0 = (span[0] - 0.5).ceil().clamp(0.0, f64::from(width)) as usize;
                let x1 = (span[1] - 0.5).ceil().clamp(0.0, f64::from(width)) as usize;
                if x0 < x1 {
                    mask.pixels_mut()[row * w + x0..row * w + x1].fill([255; 4]);
                }
            }
        }
    }
    Ok(mask)
}

/// Which texels of `mesh`'s frame the occluder `mask` (an example image's pixels, see
/// [`occluder_mask`]) reaches, through the same warp as the example's texture: any texel the
/// bilinear footprint of a masked pixel touches.
pub(crate) fn unknown_texels(
    warper: &mut Warper,
    mesh: &CanonicalMesh,
    mask: &PremulImage,
    vertices: &[DVec2],
) -> Result<Vec<bool>, WarpError> {
    // The bleed colours only uncovered texels, which are never unknown: it is left out.
    let warped = CanonicalTexture::unbled(warper, mesh, mask, vertices)?;
    Ok(warped
        .pixels()
        .iter()
        .zip(mesh.coverage().iter())
        .map(|(p, &c)| c > 0 && p[3] > 0)
        .collect())
}

/// Replaces each texture's unknown texels with the texel of the nearest example (by
/// parameter distance, at most [`MAX_DONORS`] of them) whose texel is known. `unknown[k]` is
/// empty when texture `k` has none.
pub(crate) fn complete(
    textures: &mut [CanonicalTexture],
    unknown: &[Vec<bool>],
    params: &[&[f64]],
) {
    // A texel is taken only from a texture that knows it, and only unknown texels are
    // replaced: what is read is never written, so every texture's replacements can be found
    // at once (in parallel) on the textures as they are, then written.
    let dist2 =
        |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum() };
    let read: &[CanonicalTexture] = textures;
    let taken: Vec<Vec<(usize, [u8; 4])>> = (0..read.len())
        .into_par_iter()
        .map_init(Vec::new, |donors: &mut Vec<(f64, usize)>, k| {
            if !unknown[k].contains(&true) {
                return Vec::new();
            }
            donors.clear();
            donors.extend(
                (0..params.len())
                    .filter(|&j| j != k)
                    .map(|j| (dist2(params[k], params[j]), j)),
            );
            let keep = donors.len().min(MAX_DONORS);
            if keep < donors.len() {
                donors.select_nth_unstable_by(keep, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                donors.truncate(keep);
            }
            donors.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            unknown[k]
                .iter()
                .enumerate()
                .filter(|(_, u)| **u)
                .filter_map(|(t, _)| {
                    let &(_, j) = donors
                        .iter()
                        .find(|&&(_, j)| unknown[j].get(t).is_none_or(|u| !u))?;
                    Some((t, read[j].image().pixels()[t]))
                })
                .collect()
        })
        .collect();
    for (texture, taken) in textures.iter_mut().zip(taken) {
        let pixels = texture.pixels_mut();
        for (t, texel) in taken {
            pixels[t] = texel;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mask_covers_the_pixel_centres_inside() {
        let square = [
            DVec2::new(2.0, 1.0),
            DVec2::new(6.0, 1.0),
            DVec2::new(6.0, 4.0),
            DVec2::new(2.0, 4.0),
        ];
        let mask = occluder_mask((8, 6), &[&square]).unwrap();
        for y in 0..6 {
            for x in 0..8 {
                let inside = (2..6).contains(&x) && (1..4).contains(&y);
                assert_eq!(mask.get(x, y).unwrap()[3] == 255, inside, "({x}, {y})");
            }
        }
        // Off the image: clipped, no panic.
        let far = square.map(|p| p + DVec2::new(-4.0, 3.5));
        let clipped = occluder_mask((8, 6), &[&far]).unwrap();
        assert_eq!(clipped.get(0, 5).unwrap()[3], 255);
        assert_eq!(clipped.get(2, 5).unwrap()[3], 0);
    }
}
