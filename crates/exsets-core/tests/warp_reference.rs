//! The synthesis fast path ([`BlendWarper`]: `f32` blend, fixed-point span stepping,
//! vectorised rounding) against a straightforward `f64` implementation of the documented
//! semantics, over random meshes, shapes, textures and weights.
//!
//! The reference blends in `f64`, finds for every pixel centre and every 4 × 4 subsample the
//! last triangle containing it (the same top-left tie rule on the same 1/256 px snapped
//! vertices), maps the point through barycentric coordinates and samples bilinearly in `f64`.
//! Pixels whose square meets a silhouette edge are shaded from the subsamples. The fast path
//! must agree within one level per channel everywhere (it rounds `f32` values that the
//! reference may see on the other side of a half-level), and exactly almost everywhere.

mod warp_support;

use exsets_core::warp::{
    BlendWarper, CanonicalMesh, CanonicalTexture, MeshOptions, PremulImage, TextureBlend,
};
use glam::DVec2;
use warp_support::{arm_contour, pattern, render};

/// Largest per-channel difference allowed between the fast path and the reference.
const MAX_ERROR: u8 = 1;

struct Lcg(u64);

impl Lcg {
    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn snap(p: DVec2) -> DVec2 {
    (p * 256.0).round() / 256.0
}

/// Edge function of `a → b` at `p`, positive on the left in y-down pixel coordinates of a
/// positively oriented triangle, with the top-left rule as the tie break. Exact: all inputs
/// are multiples of 1/256 with few significant bits.
fn edge_inside(a: DVec2, b: DVec2, p: DVec2) -> bool {
    let d = b - a;
    let e = d.x * (p.y - a.y) - d.y * (p.x - a.x);
    e > 0.0 || (e == 0.0 && (d.y < 0.0 || (d.y == 0.0 && d.x > 0.0)))
}

/// Barycentric coordinates of `p` in the (snapped) destination triangle, if inside.
fn barycentric(t: [DVec2; 3], p: DVec2) -> Option<[f64; 3]> {
    let area = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    // Inside tests on the positively oriented triangle.
    let ccw = if area > 0.0 { t } else { [t[0], t[2], t[1]] };
    if area == 0.0 || !(0..3).all(|k| edge_inside(ccw[k], ccw[(k + 1) % 3], p)) {
        return None;
    }
    let l1 = (p - t[0]).perp_dot(t[2] - t[0]) / area;
    let l2 = (t[1] - t[0]).perp_dot(p - t[0]) / area;
    Some([1.0 - l1 - l2, l1, l2])
}

/// Bilinear sample of a row-major `f64` RGBA grid at `(u, v)`, transparent outside.
fn bilinear(grid: &[[f64; 4]], (w, h): (usize, usize), u: f64, v: f64) -> [f64; 4] {
    let (fx, fy) = (u - 0.5, v - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let at = |x: f64, y: f64| {
        if x >= 0.0 && y >= 0.0 && x < w as f64 && y < h as f64 {
            grid[y as usize * w + x as usize]
        } else {
            [0.0; 4]
        }
    };
    let (a, b, c, d) = (
        at(x0, y0),
        at(x0 + 1.0, y0),
        at(x0, y0 + 1.0),
        at(x0 + 1.0, y0 + 1.0),
    );
    std::array::from_fn(|i| {
        let top = a[i] * (1.0 - tx) + b[i] * tx;
        let bottom = c[i] * (1.0 - tx) + d[i] * tx;
        top * (1.0 - ty) + bottom * ty
    })
}

/// Whether the closed segment `a b` meets the closed unit square at `(x, y)` (Liang–Barsky).
fn meets_square(a: DVec2, b: DVec2, x: f64, y: f64) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - x),
        (d.x, x + 1.0 - a.x),
        (-d.y, a.y - y),
        (d.y, y + 1.0 - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    t0 <= t1
}

fn clamp_round(c: [f64; 4]) -> [u8; 4] {
    let a = c[3].clamp(0.0, 255.0);
    let c = c.map(|v| v.clamp(0.0, a));
    [c[0], c[1], c[2], a].map(|v| (v + 0.5).floor() as u8)
}

/// The documented synthesis, straightforwardly, in `f64`.
fn reference(
    mesh: &CanonicalMesh,
    textures: &[&CanonicalTexture],
    weights: &[f64],
    dst: &[DVec2],
    (w, h): (usize, usize),
) -> Vec<[u8; 4]> {
    let frame = (
        mesh.frame().width() as usize,
        mesh.frame().height() as usize,
    );
    let mut blend = vec![[0.0f64; 4]; frame.0 * frame.1];
    for (t, &wt) in textures.iter().zip(weights) {
        for (b, p) in blend.iter_mut().zip(t.image().pixels()) {
            for c in 0..4 {
                b[c] += wt * f64::from(p[c]);
            }
        }
    }
    let dst: Vec<DVec2> = dst.iter().map(|&p| snap(p)).collect();
    let src = mesh.frame_vertices();
    // Per pixel, the last triangle containing each of its 17 points (centre, 16 subsamples),
    // with the point's source position.
    let mut hits = vec![[None::<DVec2>; 17]; w * h];
    for tri in mesh.triangles() {
        let d = tri.map(|i| dst[i as usize]);
        let s = tri.map(|i| src[i as usize]);
        let lo = d[0].min(d[1]).min(d[2]).floor().max(DVec2::ZERO);
        let hi = d[0].max(d[1]).max(d[2]).ceil();
        for y in lo.y as usize..(hi.y as usize + 1).min(h) {
            for x in lo.x as usize..(hi.x as usize + 1).min(w) {
                let points = std::iter::once(DVec2::new(0.5, 0.5)).chain((0..16).map(|k| {
                    DVec2::new(0.125 + 0.25 * (k % 4) as f64, 0.125 + 0.25 * (k / 4) as f64)
                }));
                for (slot, offset) in hits[y * w + x].iter_mut().zip(points) {
                    let p = DVec2::new(x as f64, y as f64) + offset;
                    if let Some(l) = barycentric(d, p) {
                        *slot = Some(s[0] * l[0] + s[1] * l[1] + s[2] * l[2]);
                    }
                }
            }
        }
    }
    let boundary: Vec<(DVec2, DVec2)> = mesh
        .boundary_edges()
        .iter()
        .map(|e| (dst[e[0] as usize], dst[e[1] as usize]))
        .collect();
    let sample = |q: DVec2| bilinear(&blend, frame, q.x, q.y);
    (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let on_silhouette = boundary.iter().any(|&(a, b)| meets_square(a, b, x, y));
            let centre = hits[i][0].map(sample);
            if !on_silhouette {
                return centre.map_or([0; 4], clamp_round);
            }
            let covered: Vec<[f64; 4]> =
                hits[i][1..].iter().flatten().map(|&q| sample(q)).collect();
            if covered.is_empty() {
                return [0; 4];
            }
            let colour = centre.unwrap_or_else(|| {
                std::array::from_fn(|c| {
                    covered.iter().map(|s| s[c]).sum::<f64>() / covered.len() as f64
                })
            });
            let coverage = covered.len() as f64 / 16.0;
            clamp_round(colour.map(|c| c * coverage))
        })
        .collect()
}

#[test]
fn fast_path_matches_the_f64_reference() {
    let size = (200u32, 170u32);
    let mut rng = Lcg(0x0005_eed0_fa11);
    let (mut worst, mut differing, mut total) = (0u8, 0usize, 0usize);
    let mut synth = BlendWarper::new();
    for case in 0..8 {
        let arm = |rng: &mut Lcg, bend: f64| {
            arm_contour(
                DVec2::new(rng.range(25.0, 40.0), rng.range(70.0, 100.0)),
                rng.range(70.0, 90.0),
                rng.range(60.0, 80.0),
                rng.range(-0.3, 0.2),
                bend,
                rng.range(25.0, 40.0),
            )
        };
        let canonical = arm(&mut rng, 0.0);
        let spacing = rng.range(6.0, 14.0);
        let mesh = CanonicalMesh::new(
            &canonical,
            MeshOptions::default().with_interior_spacing_px(spacing),
        )
        .unwrap();
        let k = 1 + case % 4 * 3;
        let textures: Vec<CanonicalTexture> = (0..k)
            .map(|_| {
                let bend = rng.range(-0.8, 0.8);
                let c = arm(&mut rng, bend);
                let period = rng.range(6.0, 20.0);
                let img = render(&c, size, |p| pattern(p, period));
                CanonicalTexture::from_rgba(&mesh, &img, &c).unwrap()
            })
            .collect();
        // Weights summing to 1, some negative (extrapolation, so clamping is exercised).
        let mut weights: Vec<f64> = (0..k).map(|_| rng.range(-0.4, 1.0)).collect();
        let sum: f64 = weights.iter().sum();
        weights
            .iter_mut()
            .for_each(|w| *w += (1.0 - sum) / k as f64);
        let bend = rng.range(-1.0, 1.0);
        let shape = arm(&mut rng, bend);
        let mut dst = Vec::new();
        mesh.vertices_for(&shape, &mut dst).unwrap();

        let refs: Vec<&CanonicalTexture> = textures.iter().collect();
        let mut out = PremulImage::new(size.0, size.1).unwrap();
        let stats = synth
            .warp_into(
                &mesh,
                TextureBlend::new(&textures, &weights),
                &dst,
                &mut out,
            )
            .unwrap();
        assert_eq!(stats.folded, 0, "case {case}");
        let want = reference(
            &mesh,
            &refs,
            &weights,
            &dst,
            (size.0 as usize, size.1 as usize),
        );
        for (i, (got, want)) in out.pixels().iter().zip(&want).enumerate() {
            let err = got
                .iter()
                .zip(want)
                .map(|(&a, &b)| a.abs_diff(b))
                .max()
                .unwrap_or(0);
            assert!(
                err <= MAX_ERROR,
                "case {case}, pixel ({}, {}): {got:?} vs reference {want:?}",
                i % size.0 as usize,
                i / size.0 as usize
            );
            worst = worst.max(err);
            differing += usize::from(err > 0);
            total += usize::from(want[3] > 0);
        }
    }
    println!("reference: {total} drawn pixels, {differing} differ (by at most {worst})");
    assert!(total > 35_000, "{total}");
    assert!(
        differing * 200 < total,
        "{differing} of {total} pixels differ"
    );
}
