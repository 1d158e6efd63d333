//! Synthesis speed: a 512 × 512 frame from 16 (and from 1) canonical textures through an
//! arm-like mesh (64 contour points, interior grid every 16 px).
//!
//! Run with `cargo bench -p exsets-bench --bench warp`. The setup also writes the mesh, the
//! weights, the textures and our 16-texture frame to `target/warp-bench/` for
//! `scripts/bench_warp_python.py`, which times scikit-image and OpenCV on the same data and
//! compares OpenCV's frame, an independent piecewise-affine warp, with ours.

#[path = "../../exsets-core/tests/warp_support/mod.rs"]
mod warp_support;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use exsets_core::warp::{
    BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend,
};
use glam::DVec2;
use warp_support::{arm_contour, pattern, render};

const SIZE: u32 = 512;
const EXAMPLES: usize = 16;

fn arm(a1: f64, bend: f64) -> Vec<DVec2> {
    arm_contour(DVec2::new(70.0, 300.0), 230.0, 200.0, a1, bend, 110.0)
}

struct Fixture {
    mesh: CanonicalMesh,
    textures: Vec<CanonicalTexture>,
    weights: Vec<f64>,
    dst: Vec<DVec2>,
}

fn fixture() -> Fixture {
    let mesh = CanonicalMesh::new(
        &arm(-0.2, 0.0),
        MeshOptions::default().with_interior_spacing_px(16.0),
    )
    .expect("the arm contour is a simple polygon");
    let textures = (0..EXAMPLES)
        .map(|i| {
            let t = i as f64 / (EXAMPLES - 1) as f64;
            let c = arm(-0.3 + 0.2 * t, -0.9 + 1.4 * t);
            let img = render(&c, (SIZE, SIZE), |p| pattern(p, 9.0 + 6.0 * t));
            CanonicalTexture::from_rgba(&mesh, &img, &c).expect("valid example")
        })
        .collect();
    // Cardinal-like weights: sum 1, two slightly negative.
    let mut weights: Vec<f64> = (0..EXAMPLES).map(|i| 1.0 + 0.05 * i as f64).collect();
    weights[3] = -0.1;
    weights[11] = -0.05;
    let sum: f64 = weights.iter().sum();
    weights.iter_mut().for_each(|w| *w /= sum);
    let mut dst = Vec::new();
    mesh.vertices_for(&arm(-0.35, 0.7), &mut dst)
        .expect("valid shape");
    Fixture {
        mesh,
        textures,
        weights,
        dst,
    }
}

/// Writes the fixture for the Python comparison (premultiplied RGBA stored as PNG bytes).
fn export(f: &Fixture) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/warp-bench");
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    for (i, t) in f.textures.iter().enumerate() {
        let (w, h) = t.dimensions();
        let raw: Vec<u8> = t.image().pixels().iter().flatten().copied().collect();
        if let Some(img) = image::RgbaImage::from_raw(w, h, raw) {
            let _ = img.save(dir.join(format!("texture_{i:02}.png")));
        }
    }
    let xy = |v: &[DVec2]| v.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>();
    let json = serde_json::json!({
        "output_size": [SIZE, SIZE],
        "src_vertices_frame_px": xy(f.mesh.frame_vertices()),
        "dst_vertices_px": xy(&f.dst),
        "triangles": f.mesh.triangles(),
        "weights": f.weights,
        "textures": EXAMPLES,
        "convention": "pixel centres at (x + 0.5, y + 0.5); textures premultiplied RGBA8",
    });
    let _ = std::fs::write(dir.join("mesh.json"), json.to_string());
}

/// Writes our 16-texture frame (premultiplied RGBA stored as PNG bytes) beside the fixture.
fn export_frame(frame: &PremulImage) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/warp-bench");
    let (w, h) = frame.dimensions();
    let raw: Vec<u8> = frame.pixels().iter().flatten().copied().collect();
    if let Some(img) = image::RgbaImage::from_raw(w, h, raw) {
        let _ = img.save(dir.join("exsets_16_textures.png"));
    }
}

fn bench(c: &mut Criterion) {
    let f = fixture();
    export(&f);
    let mut synth = BlendWarper::new();
    let mut out = PremulImage::new(SIZE, SIZE).expect("non-empty");
    synth
        .warp_into(
            &f.mesh,
            TextureBlend::new(&f.textures, &f.weights),
            &f.dst,
            &mut out,
        )
        .expect("valid input");
    export_frame(&out);
    let covered: f64 = out.pixels().iter().map(|p| f64::from(p[3]) / 255.0).sum();
    eprintln!(
        "warp bench: {} vertices, {} triangles, silhouette covers {:.1}% of the {SIZE}x{SIZE} frame, canonical frame {:?}",
        f.mesh.vertex_count(),
        f.mesh.triangles().len(),
        100.0 * covered / f64::from(SIZE * SIZE),
        f.mesh.frame().dimensions(),
    );
    c.bench_function("synthesize_512_16_textures", |b| {
        b.iter(|| {
            synth
                .warp_into(
                    &f.mesh,
                    TextureBlend::new(black_box(&f.textures), &f.weights),
                    &f.dst,
                    &mut out,
                )
                .expect("valid input")
        });
    });
    c.bench_function("synthesize_512_1_texture", |b| {
        b.iter(|| {
            synth
                .warp_into(
                    &f.mesh,
                    TextureBlend::new(black_box(&f.textures[..1]), &[1.0]),
                    &f.dst,
                    &mut out,
                )
                .expect("valid input")
        });
    });
    let mut verts = Vec::new();
    let contour = arm(-0.35, 0.7);
    c.bench_function("mesh_vertices_for", |b| {
        b.iter(|| f.mesh.vertices_for(black_box(&contour), &mut verts))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
