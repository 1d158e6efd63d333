//! Choosing the canonical example, meshing it and warping example images to its frame.

use glam::DVec2;
use image::RgbaImage;
use rayon::prelude::*;

use super::{ImageOptions, ImagePart, SynthError, occlusion};
use crate::example::ExampleSeq;
use crate::warp::{CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, Warper};

/// The canonical example and one mesh per part of its shape, in draw order.
///
/// The canonical example is the one whose contour is closest (sum of squared point distances)
/// to the mean contour of all examples, the lower index on a tie: a "typical" pose, so every
/// other example's mesh is as little distorted as the data allow. If one of its parts cannot
/// be meshed (degenerate or not simple — an arm's single outline whose inner elbow side folds
/// over itself, say), the next closest is tried, and so on through every example.
pub(crate) fn canonical_meshes(
    examples: &ExampleSeq,
    options: &ImageOptions,
) -> Result<(usize, Vec<CanonicalMesh>), SynthError> {
    let ex = examples.examples();
    let points = examples.shape_len();
    let mut mean = vec![DVec2::ZERO; points];
    for e in ex {
        for (m, &p) in mean.iter_mut().zip(&e.shape) {
            *m += p;
        }
    }
    let n = ex.len() as f64;
    mean.iter_mut().for_each(|m| *m /= n);
    let mut order: Vec<(f64, usize)> = ex
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let d: f64 = e
                .shape
                .iter()
                .zip(&mean)
                .map(|(a, b)| a.distance_squared(*b))
                .sum();
            (d, i)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut first_error = None;
    'examples: for &(_, index) in &order {
        let mut meshes = Vec::with_capacity(examples.parts().len());
        for range in examples.part_ranges() {
            let contour = &ex[index].shape[range];
            let spacing = options.spacing_for(area(contour));
            match CanonicalMesh::new(
                contour,
                MeshOptions::default()
                    .with_interior_spacing_px(spacing)
                    .with_texels_per_px(options.texels_per_px()),
            ) {
                Ok(mesh) => meshes.push(mesh),
                Err(source) => {
                    first_error.get_or_insert((index, source));
                    continue 'examples;
                }
            }
        }
        return Ok((index, meshes));
    }
    match first_error {
        Some((index, source)) => Err(SynthError::DegenerateCanonical { index, source }),
        None => unreachable!("an example sequence holds at least one example"),
    }
}

/// The parts of the figure: each part's points, its mesh (of `meshes`, in order) and the
/// canonical textures of the examples `indices` on it (texture `k` of a part is example
/// `indices[k]`'s; built in parallel), from the images `image_of(index)` gives, which must all
/// be of one size (returned). Each image is read once and warped to every part's
/// frame. [`example_image`] reads them from the examples. Texels a later part covered in an
/// example's image are taken from the nearest examples that show them
/// ([`occlusion::complete`]).
pub(crate) fn image_parts<F>(
    meshes: Vec<CanonicalMesh>,
    examples: &ExampleSeq,
    indices: &[usize],
    image_of: F,
) -> Result<(Vec<ImagePart>, (u32, u32)), SynthError>
where
    F: Fn(usize) -> Result<PremulImage, SynthError> + Sync,
{
    let ex = examples.examples();
    let ranges: Vec<_> = examples.part_ranges().collect();
    type Built = (Vec<(CanonicalTexture, Vec<bool>)>, (u32, u32));
    let per_example: Vec<Built> = indices
        .par_iter()
        .map_init(
            || (Warper::new(), Vec::new()),
            |(warper, vertices), &index| {
                let wrap = |source| SynthError::Texture { index, source };
                let premul: PremulImage = image_of(index)?;
                let shape = &ex[index].shape;
                let mut parts = Vec::with_capacity(meshes.len());
                for (k, (mesh, range)) in meshes.iter().zip(&ranges).enumerate() {
                    mesh.vertices_for(&shape[range.clone()], vertices)
                        .map_err(wrap)?;
                    let texture = CanonicalTexture::new_with(warper, mesh, &premul, vertices)
                        .map_err(wrap)?;
                    let later: Vec<&[DVec2]> =
                        ranges[k + 1..].iter().map(|r| &shape[r.clone()]).collect();
                    let unknown = if later.is_empty() {
                        Vec::new()
                    } else {
                        let mask =
                            occlusion::occluder_mask(premul.dimensions(), &later).map_err(wrap)?;
                        occlusion::unknown_texels(warper, mesh, &mask, vertices).map_err(wrap)?
                    };
                    parts.push((texture, unknown));
                }
                Ok::<_, SynthError>((parts, premul.dimensions()))
            },
        )
        .collect::<Result<_, _>>()?;
    let Some(&(_, size)) = per_example.first() else {
        return Err(SynthError::NoSets);
    };
    if let Some((k, &(_, found))) = per_example
        .iter()
        .enumerate()
        .find(|(_, (_, found))| *found != size)
    {
        return Err(SynthError::ImageSize {
            index: indices[k],
            expected: size,
            found,
        });
    }
    let mut by_part: Vec<(Vec<CanonicalTexture>, Vec<Vec<bool>>)> = meshes
        .iter()
        .map(|_| {
            (
                Vec::with_capacity(indices.len()),
                Vec::with_capacity(indices.len()),
            )
        })
        .collect();
    for (parts, _) in per_example {
        for ((textures, unknown), (texture, hidden)) in by_part.iter_mut().zip(parts) {
            textures.push(texture);
            unknown.push(hidden);
        }
    }
    let params: Vec<&[f64]> = indices.iter().map(|&i| ex[i].param.as_slice()).collect();
    by_part
        .par_iter_mut()
        .for_each(|(textures, unknown)| occlusion::complete(textures, unknown, &params));
    let parts = ranges
        .into_iter()
        .zip(meshes)
        .zip(by_part)
        .map(|((points, mesh), (textures, _))| ImagePart {
            points,
            mesh,
            textures,
        })
        .collect();
    Ok((parts, size))
}

/// Example `index`'s own image, premultiplied.
pub(crate) fn example_image(
    examples: &ExampleSeq,
    index: usize,
) -> Result<PremulImage, SynthError> {
    let image = examples
        .examples()
        .get(index)
        .and_then(|e| e.image.as_ref())
        .ok_or(SynthError::NoImages)?;
    premultiplied(index, image)
}

/// Example `index`'s image, premultiplied for its textures.
pub(crate) fn premultiplied(index: usize, image: &RgbaImage) -> Result<PremulImage, SynthError> {
    PremulImage::from_rgba(image).map_err(|source| SynthError::Texture { index, source })
}

/// Absolute area of a polygon, px².
fn area(contour: &[DVec2]) -> f64 {
    let n = contour.len();
    let twice: f64 = (0..n)
        .map(|i| contour[i].perp_dot(contour[(i + 1) % n]))
        .sum();
    twice.abs() / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::Example;

    fn square(x0: f64, side: f64) -> Vec<DVec2> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(x, y)| DVec2::new(x0 + x * side, 10.0 + y * side))
            .to_vec()
    }

    #[test]
    fn the_canonical_example_is_closest_to_the_mean() {
        let seq = ExampleSeq::new(
            [0.0, 10.0, 4.0, 30.0]
                .iter()
                .enumerate()
                .map(|(i, &x0)| Example::new(vec![i as f64], square(x0, 20.0)))
                .collect(),
        )
        .unwrap();
        // Mean x0 = 11: example 1 (x0 = 10) is closest.
        let (index, meshes) = canonical_meshes(&seq, &ImageOptions::new()).unwrap();
        assert_eq!(index, 1);
        assert_eq!(meshes.len(), 1);
        assert!(meshes[0].vertex_count() > 4, "interior vertices expected");
        assert!((area(&square(0.0, 20.0)) - 400.0).abs() < 1e-9);
    }

    #[test]
    fn degenerate_contours_are_an_error() {
        let flat = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            DVec2::new(20.0, 0.0),
        ];
        let seq = ExampleSeq::new(vec![Example::new(vec![0.0], flat)]).unwrap();
        assert!(matches!(
            canonical_meshes(&seq, &ImageOptions::new()),
            Err(SynthError::DegenerateCanonical { index: 0, .. })
        ));
    }
}
