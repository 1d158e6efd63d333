//! Choosing the canonical example, meshing it and warping example images to its frame.

use glam::DVec2;
use rayon::prelude::*;

use super::{ImageOptions, SynthError};
use crate::example::ExampleSeq;
use crate::warp::{CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, Warper};

/// The canonical example and its mesh.
///
/// The canonical example is the one whose contour is closest (sum of squared point distances)
/// to the mean contour of all examples, the lower index on a tie: a "typical" pose, so every
/// other example's mesh is as little distorted as the data allow. If its contour cannot be
/// meshed (degenerate or not simple — an arm contour whose inner elbow side folds over
/// itself, say), the next closest is tried, and so on through every example.
pub(crate) fn canonical_mesh(
    examples: &ExampleSeq,
    options: &ImageOptions,
) -> Result<(usize, CanonicalMesh), SynthError> {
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
    for &(_, index) in &order {
        let contour = &ex[index].shape;
        let spacing = options.spacing_for(area(contour));
        match CanonicalMesh::new(
            contour,
            MeshOptions::default().with_interior_spacing_px(spacing),
        ) {
            Ok(mesh) => return Ok((index, mesh)),
            Err(source) => {
                first_error.get_or_insert((index, source));
            }
        }
    }
    match first_error {
        Some((index, source)) => Err(SynthError::DegenerateCanonical { index, source }),
        None => unreachable!("an example sequence holds at least one example"),
    }
}

/// Canonical textures of the examples `indices`, in that order (built in parallel), from
/// the images `image_of(index)` gives, which must all be of one size (returned).
/// [`example_image`] reads them from the examples.
pub(crate) fn textures<F>(
    mesh: &CanonicalMesh,
    examples: &ExampleSeq,
    indices: &[usize],
    image_of: F,
) -> Result<(Vec<CanonicalTexture>, (u32, u32)), SynthError>
where
    F: Fn(usize) -> Result<PremulImage, SynthError> + Sync,
{
    let ex = examples.examples();
    let textures: Vec<(CanonicalTexture, (u32, u32))> = indices
        .par_iter()
        .map_init(
            || (Warper::new(), Vec::new()),
            |(warper, vertices), &index| {
                let wrap = |source| SynthError::Texture { index, source };
                let premul: PremulImage = image_of(index)?;
                mesh.vertices_for(&ex[index].shape, vertices)
                    .map_err(wrap)?;
                let texture =
                    CanonicalTexture::new_with(warper, mesh, &premul, vertices).map_err(wrap)?;
                Ok::<_, SynthError>((texture, premul.dimensions()))
            },
        )
        .collect::<Result<_, _>>()?;
    let Some(&(_, size)) = textures.first() else {
        return Err(SynthError::NoSets);
    };
    if let Some((k, &(_, found))) = textures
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
    Ok((textures.into_iter().map(|(t, _)| t).collect(), size))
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
        let (index, mesh) = canonical_mesh(&seq, &ImageOptions::new()).unwrap();
        assert_eq!(index, 1);
        assert!(mesh.vertex_count() > 4, "interior vertices expected");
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
            canonical_mesh(&seq, &ImageOptions::new()),
            Err(SynthError::DegenerateCanonical { index: 0, .. })
        ));
    }
}
