//! End-to-end tests of the warp module through the public API: identity and translation
//! warps, exact shared edges, folds, the example → canonical texture → example round trip,
//! blending, and bad input.

mod warp_support;

use std::slice;

use exsets_core::warp::{
    BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend,
    WarpError, Warper, blend_warp, warp,
};
use glam::DVec2;
use warp_support::{SIDE, arm_contour, boundary_distance, checker, inside, pattern, render};

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<DVec2> {
    vec![
        DVec2::new(x0, y0),
        DVec2::new(x1, y0),
        DVec2::new(x1, y1),
        DVec2::new(x0, y1),
    ]
}

/// A rectangle contour with `k` points per side, so the mesh has many shared edges.
fn grid_rect(x0: f64, y0: f64, x1: f64, y1: f64, k: usize) -> Vec<DVec2> {
    let c = rect(x0, y0, x1, y1);
    (0..4)
        .flat_map(|s| {
            let (a, b) = (c[s], c[(s + 1) % 4]);
            (0..k).map(move |i| a + (b - a) * (i as f64 / k as f64))
        })
        .collect()
}

/// Asserts two images are equal, reporting the first differing pixel rather than the images.
fn assert_same(a: &PremulImage, b: &PremulImage) {
    assert_eq!(a.dimensions(), b.dimensions());
    let w = a.width() as usize;
    let diff: Vec<usize> = (0..a.pixels().len())
        .filter(|&i| a.pixels()[i] != b.pixels()[i])
        .collect();
    if let Some(&i) = diff.first() {
        panic!(
            "{} pixels differ; first at ({}, {}): {:?} vs {:?}",
            diff.len(),
            i % w,
            i / w,
            a.pixels()[i],
            b.pixels()[i]
        );
    }
}

fn patterned(w: u32, h: u32) -> PremulImage {
    let px = (0..h)
        .flat_map(|y| {
            (0..w).map(move |x| {
                let [r, g, b] = pattern(DVec2::new(f64::from(x), f64::from(y)), 9.0);
                [r, g, b, 255]
            })
        })
        .collect();
    PremulImage::from_pixels(w, h, px).expect("w * h pixels")
}

#[test]
fn identity_warp_reproduces_the_image_exactly() {
    let src = patterned(40, 30);
    let mesh = CanonicalMesh::new(
        &grid_rect(0.0, 0.0, 40.0, 30.0, 5),
        MeshOptions::default().with_interior_spacing_px(6.0),
    )
    .unwrap();
    let v = mesh.canonical_vertices();
    let (out, stats) = warp(&src, v, v, mesh.triangles(), (40, 30)).unwrap();
    assert_eq!(stats.folded, 0);
    assert_eq!(stats.degenerate, 0);
    assert_eq!(stats.interior_pixels, 40 * 30);
    assert_same(&out, &src);
}

#[test]
fn integer_translation_shifts_the_image() {
    let src = patterned(40, 30);
    let mesh = CanonicalMesh::new(
        &rect(5.0, 5.0, 25.0, 20.0),
        MeshOptions::default().with_interior_spacing_px(4.0),
    )
    .unwrap();
    let v = mesh.canonical_vertices();
    let shift = DVec2::new(7.0, -3.0);
    let moved: Vec<DVec2> = v.iter().map(|&p| p + shift).collect();
    let (out, _) = warp(&src, v, &moved, mesh.triangles(), (40, 30)).unwrap();
    for y in 0..30u32 {
        for x in 0..40u32 {
            let inside = (12..32).contains(&x) && (2..17).contains(&y);
            let want = if inside {
                src.get(x - 7, y + 3).unwrap()
            } else {
                [0; 4]
            };
            assert_eq!(out.get(x, y).unwrap(), want, "pixel ({x}, {y})");
        }
    }
}

#[test]
fn shared_edges_leave_no_seam_and_no_double_cover() {
    // A bent arm with many interior vertices: hundreds of shared edges at all slopes.
    let contour = arm_contour(DVec2::new(20.3, 60.7), 70.0, 60.0, 0.1, 0.9, 30.0);
    let mesh = CanonicalMesh::new(
        &contour,
        MeshOptions::default().with_interior_spacing_px(5.0),
    )
    .unwrap();
    assert!(mesh.triangles().len() > 200, "{}", mesh.triangles().len());
    let opaque = PremulImage::from_pixels(200, 200, vec![[200, 100, 50, 255]; 200 * 200]).unwrap();
    let v = mesh.canonical_vertices();
    let (out, stats) = warp(&opaque, v, v, mesh.triangles(), (200, 200)).unwrap();
    let mut centres_inside = 0;
    for y in 0..200u32 {
        for x in 0..200u32 {
            let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let px = out.get(x, y).unwrap();
            if inside(&contour, c) {
                centres_inside += 1;
            }
            if inside(&contour, c) && boundary_distance(&contour, c) > 0.75 {
                assert_eq!(px, [200, 100, 50, 255], "interior pixel ({x}, {y})");
            } else if !inside(&contour, c) && boundary_distance(&contour, c) > 0.75 {
                assert_eq!(px, [0; 4], "exterior pixel ({x}, {y})");
            }
        }
    }
    // Every centre inside the silhouette is drawn exactly once.
    assert_eq!(stats.interior_pixels, centres_inside);
    assert_eq!(stats.folded, 0);
}

#[test]
fn antialiased_silhouette_matches_the_covered_area() {
    let contour = arm_contour(DVec2::new(20.3, 60.7), 70.0, 60.0, 0.1, 0.9, 30.0);
    let mesh = CanonicalMesh::new(&contour, MeshOptions::default()).unwrap();
    let opaque = PremulImage::from_pixels(200, 200, vec![[255; 4]; 200 * 200]).unwrap();
    let v = mesh.canonical_vertices();
    let (out, _) = warp(&opaque, v, v, mesh.triangles(), (200, 200)).unwrap();
    let total: f64 = out.pixels().iter().map(|p| f64::from(p[3]) / 255.0).sum();
    let n = contour.len();
    let area: f64 = (0..n)
        .map(|i| contour[i].perp_dot(contour[(i + 1) % n]) / 2.0)
        .sum::<f64>()
        .abs();
    // 4 × 4 supersampling: per boundary pixel at most 1/32 px² error on average, far less in sum.
    assert!((total - area).abs() < 0.002 * area, "{total} vs {area}");
}

#[test]
fn folded_triangles_are_counted() {
    let mesh = CanonicalMesh::new(&rect(2.0, 2.0, 12.0, 12.0), MeshOptions::default()).unwrap();
    let src = patterned(16, 16);
    let v = mesh.canonical_vertices().to_vec();
    // Mirror the rectangle: every triangle flips orientation.
    let mirrored: Vec<DVec2> = v.iter().map(|p| DVec2::new(14.0 - p.x, p.y)).collect();
    let (out, stats) = warp(&src, &v, &mirrored, mesh.triangles(), (16, 16)).unwrap();
    assert_eq!(stats.folded, 2);
    assert_eq!(stats.triangles_drawn, 2);
    // Folded triangles are still drawn: the mirrored image.
    assert_eq!(out.get(3, 5), src.get(10, 5));
    // Collapse one corner onto another: one triangle loses its area.
    let mut collapsed = v.clone();
    collapsed[1] = collapsed[0];
    let (_, stats) = warp(&src, &v, &collapsed, mesh.triangles(), (16, 16)).unwrap();
    assert_eq!(stats.degenerate, 1);
}

#[test]
fn example_round_trips_through_its_canonical_texture() {
    let size = (220, 200);
    let canonical = arm_contour(DVec2::new(20.0, 40.0), 90.0, 80.0, 0.15, 0.0, 34.0);
    let mesh = CanonicalMesh::new(
        &canonical,
        MeshOptions::default().with_interior_spacing_px(9.0),
    )
    .unwrap();
    let example = arm_contour(DVec2::new(22.0, 45.0), 90.0, 80.0, 0.2, 0.8, 34.0);
    assert_eq!(example.len(), 2 * SIDE);
    let image = render(&example, size, |p| checker(p, 8.0));
    let texture = CanonicalTexture::from_rgba(&mesh, &image, &example).unwrap();
    assert_eq!(texture.dimensions(), mesh.frame().dimensions());

    let mut vertices = Vec::new();
    mesh.vertices_for(&example, &mut vertices).unwrap();
    let (back, stats) = blend_warp(
        &mesh,
        TextureBlend::new(slice::from_ref(&texture), &[1.0]),
        &vertices,
        size,
    )
    .unwrap();
    assert_eq!(stats.folded, 0);
    let original = PremulImage::from_rgba(&image).unwrap();

    // Away from the silhouette, the only loss is bilinear resampling twice across checker
    // edges: pixels whose 5 × 5 neighbourhood is one checker colour come back within 2 levels,
    // and the mean error over all interior pixels is small.
    let (mut sum, mut count) = (0.0, 0usize);
    for y in 0..size.1 {
        for x in 0..size.0 {
            let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            if !inside(&example, c) || boundary_distance(&example, c) < 2.0 {
                continue;
            }
            let (a, b) = (original.get(x, y).unwrap(), back.get(x, y).unwrap());
            let err = a
                .iter()
                .zip(&b)
                .map(|(&p, &q)| p.abs_diff(q))
                .max()
                .unwrap_or(0);
            let flat = (-2..=2).all(|dy: i32| {
                (-2..=2).all(|dx: i32| {
                    let q = DVec2::new(c.x + f64::from(dx), c.y + f64::from(dy));
                    checker(q, 8.0) == checker(c, 8.0)
                })
            });
            if flat {
                assert!(err <= 2, "pixel ({x}, {y}): {a:?} vs {b:?}");
            }
            sum += f64::from(err);
            count += 1;
        }
    }
    let mean = sum / count as f64;
    println!("round trip: {count} interior pixels, mean max-channel error {mean:.2}");
    assert!(count > 4000, "{count}");
    // Checker edges resampled twice dominate this mean.
    assert!(mean < 20.0, "mean max-channel error {mean}");
    // At the silhouette, alpha is the example's coverage within a quarter.
    for y in 0..size.1 {
        for x in 0..size.0 {
            let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            if boundary_distance(&example, c) < 2.0 {
                let (a, b) = (original.get(x, y).unwrap()[3], back.get(x, y).unwrap()[3]);
                assert!(a.abs_diff(b) <= 80, "alpha at ({x}, {y}): {a} vs {b}");
            }
        }
    }
}

#[test]
fn smooth_example_round_trips_within_a_few_levels() {
    let size = (220, 200);
    let canonical = arm_contour(DVec2::new(20.0, 40.0), 90.0, 80.0, 0.15, 0.0, 34.0);
    let mesh = CanonicalMesh::new(
        &canonical,
        MeshOptions::default().with_interior_spacing_px(9.0),
    )
    .unwrap();
    let example = arm_contour(DVec2::new(22.0, 45.0), 90.0, 80.0, 0.2, -0.7, 34.0);
    let image = render(&example, size, |p| pattern(p, 24.0));
    let texture = CanonicalTexture::from_rgba(&mesh, &image, &example).unwrap();
    let mut vertices = Vec::new();
    mesh.vertices_for(&example, &mut vertices).unwrap();
    let (back, _) = blend_warp(
        &mesh,
        TextureBlend::new(slice::from_ref(&texture), &[1.0]),
        &vertices,
        size,
    )
    .unwrap();
    let original = PremulImage::from_rgba(&image).unwrap();
    let (mut worst, mut sum, mut count) = (0u8, 0.0, 0usize);
    for y in 0..size.1 {
        for x in 0..size.0 {
            let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            if inside(&example, c) && boundary_distance(&example, c) >= 2.0 {
                let (a, b) = (original.get(x, y).unwrap(), back.get(x, y).unwrap());
                let err = a
                    .iter()
                    .zip(&b)
                    .map(|(&p, &q)| p.abs_diff(q))
                    .max()
                    .unwrap_or(0);
                worst = worst.max(err);
                sum += f64::from(err);
                count += 1;
            }
        }
    }
    println!(
        "smooth round trip: {count} pixels, max error {worst}, mean {:.2}",
        sum / count as f64
    );
    // Pixels ≥ 2 px inside the silhouette; nearer, the example's own antialiased rim is
    // resampled into the texture and costs up to ~30 levels.
    assert!(worst <= 8, "max error {worst}");
    assert!(sum / (count as f64) < 2.5);
}

#[test]
fn blending_with_a_unit_weight_equals_the_single_texture() {
    let size = (220, 200);
    let canonical = arm_contour(DVec2::new(20.0, 40.0), 90.0, 80.0, 0.15, 0.0, 34.0);
    let mesh = CanonicalMesh::new(
        &canonical,
        MeshOptions::default().with_interior_spacing_px(9.0),
    )
    .unwrap();
    let textures: Vec<CanonicalTexture> = [0.0, 0.4, 0.8]
        .iter()
        .map(|&bend| {
            let c = arm_contour(DVec2::new(20.0, 40.0), 90.0, 80.0, 0.15, bend, 34.0);
            let img = render(&c, size, |p| pattern(p, 11.0 + 5.0 * bend));
            CanonicalTexture::from_rgba(&mesh, &img, &c).unwrap()
        })
        .collect();
    let shape = arm_contour(DVec2::new(25.0, 30.0), 90.0, 80.0, 0.3, 0.5, 34.0);
    let mut vertices = Vec::new();
    mesh.vertices_for(&shape, &mut vertices).unwrap();
    let mut synth = BlendWarper::new();
    let mut blended = PremulImage::new(size.0, size.1).unwrap();
    synth
        .warp_into(
            &mesh,
            TextureBlend::new(&textures, &[0.0, 1.0, 0.0]),
            &vertices,
            &mut blended,
        )
        .unwrap();
    let (single, _) = blend_warp(
        &mesh,
        TextureBlend::chosen(&textures, &[1], &[1.0]),
        &vertices,
        size,
    )
    .unwrap();
    assert_same(&blended, &single);
    // And the single-texture synthesis is the plain warp of that texture.
    let (warped, _) = warp(
        textures[1].image(),
        mesh.frame_vertices(),
        &vertices,
        mesh.triangles(),
        size,
    )
    .unwrap();
    assert_same(&single, &warped);
    // Weights (0.5, 0.5) give the mean of the two images within rounding.
    synth
        .warp_into(
            &mesh,
            TextureBlend::new(&textures, &[0.5, 0.0, 0.5]),
            &vertices,
            &mut blended,
        )
        .unwrap();
    let (a, _) = blend_warp(
        &mesh,
        TextureBlend::chosen(&textures, &[0], &[1.0]),
        &vertices,
        size,
    )
    .unwrap();
    let (b, _) = blend_warp(
        &mesh,
        TextureBlend::chosen(&textures, &[2], &[1.0]),
        &vertices,
        size,
    )
    .unwrap();
    for ((m, p), q) in blended.pixels().iter().zip(a.pixels()).zip(b.pixels()) {
        for c in 0..4 {
            let mean = (f64::from(p[c]) + f64::from(q[c])) / 2.0;
            assert!(
                (f64::from(m[c]) - mean).abs() <= 1.0,
                "{m:?} vs {p:?}, {q:?}"
            );
        }
    }
    // Extrapolating weights are clamped to the valid premultiplied range.
    synth
        .warp_into(
            &mesh,
            TextureBlend::new(&textures, &[-1.0, 3.0, -1.0]),
            &vertices,
            &mut blended,
        )
        .unwrap();
    assert!(
        blended
            .pixels()
            .iter()
            .all(|p| p[..3].iter().all(|&c| c <= p[3]))
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let canonical = arm_contour(DVec2::new(20.0, 40.0), 90.0, 80.0, 0.15, 0.0, 34.0);
    let mesh = CanonicalMesh::new(&canonical, MeshOptions::default()).unwrap();
    let img = render(&canonical, (220, 200), |p| checker(p, 8.0));
    let tex = CanonicalTexture::from_rgba(&mesh, &img, &canonical).unwrap();
    let v = mesh.canonical_vertices().to_vec();
    let size = (220, 200);

    assert_eq!(
        CanonicalTexture::from_rgba(&mesh, &img, &canonical[1..]).unwrap_err(),
        WarpError::PointCount {
            field: "contour",
            expected: 64,
            found: 63
        }
    );
    assert_eq!(
        blend_warp(&mesh, TextureBlend::new(&[], &[]), &v, size).unwrap_err(),
        WarpError::NoTextures
    );
    assert_eq!(
        blend_warp(
            &mesh,
            TextureBlend::new(slice::from_ref(&tex), &[0.5, 0.5]),
            &v,
            size
        )
        .unwrap_err(),
        WarpError::WeightCount {
            textures: 1,
            weights: 2
        }
    );
    assert!(matches!(
        blend_warp(
            &mesh,
            TextureBlend::new(slice::from_ref(&tex), &[f64::NAN]),
            &v,
            size
        )
        .unwrap_err(),
        WarpError::NonFiniteWeight { index: 0, .. }
    ));
    let mut bad = v.clone();
    bad[10].y = f64::INFINITY;
    assert!(matches!(
        blend_warp(
            &mesh,
            TextureBlend::new(slice::from_ref(&tex), &[1.0]),
            &bad,
            size
        )
        .unwrap_err(),
        WarpError::NonFinite {
            field: "dst_vertices",
            index: 10,
            ..
        }
    ));
    assert!(matches!(
        blend_warp(
            &mesh,
            TextureBlend::new(slice::from_ref(&tex), &[1.0]),
            &v[..10],
            size
        )
        .unwrap_err(),
        WarpError::PointCount {
            field: "dst_vertices",
            ..
        }
    ));
    assert!(matches!(
        blend_warp(
            &mesh,
            TextureBlend::new(slice::from_ref(&tex), &[1.0]),
            &v,
            (0, 5)
        )
        .unwrap_err(),
        WarpError::EmptyImage { .. }
    ));
    let other = CanonicalMesh::new(&rect(0.0, 0.0, 10.0, 10.0), MeshOptions::default()).unwrap();
    assert_eq!(
        blend_warp(
            &other,
            TextureBlend::new(slice::from_ref(&tex), &[1.0]),
            other.canonical_vertices(),
            size
        )
        .unwrap_err(),
        WarpError::ForeignTexture { index: 0 }
    );
    let src = PremulImage::new(4, 4).unwrap();
    assert!(matches!(
        warp(&src, &v, &v[..5], mesh.triangles(), size).unwrap_err(),
        WarpError::PointCount {
            field: "dst_vertices",
            ..
        }
    ));
    assert_eq!(
        warp(&src, &v[..3], &v[..3], &[[0, 1, 7]], size).unwrap_err(),
        WarpError::BadTriangle {
            triangle: 0,
            vertex: 7,
            vertex_count: 3
        }
    );
    let mut far = v.clone();
    far[0].x = 1e9;
    assert!(matches!(
        Warper::new()
            .warp_into(
                &src,
                &v,
                &far,
                mesh.triangles(),
                &mut PremulImage::new(8, 8).unwrap()
            )
            .unwrap_err(),
        WarpError::OutOfRange { index: 0, .. }
    ));
}
