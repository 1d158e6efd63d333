//! Synthetic fixtures shared by the warp tests and the warp benchmark: an arm-like bent strip
//! contour and a renderer for it.

#![allow(
    dead_code,
    reason = "each test crate uses a different part of the fixtures"
)]

use glam::DVec2;
use image::{Rgba, RgbaImage};

/// Contour points per side of the strip; the contour has `2 * SIDE` points.
pub(crate) const SIDE: usize = 32;

/// A bent two-link strip ("arm"): shoulder at `shoulder`, links of lengths `l1`, `l2` at
/// absolute angles `a1` and `a1 + bend` (radians), width `width`. Each side is a mitered offset
/// of the centreline; points 0..16 of a side run along link 1 to the elbow miter (point 16),
/// 16..32 along link 2. The contour walks the left side out and the right side back:
/// `2 * SIDE` points, point `k` the same physical point for every bend.
pub(crate) fn arm_contour(
    shoulder: DVec2,
    l1: f64,
    l2: f64,
    a1: f64,
    bend: f64,
    width: f64,
) -> Vec<DVec2> {
    let d1 = DVec2::from_angle(a1);
    let d2 = DVec2::from_angle(a1 + bend);
    let (n1, n2) = (d1.perp(), d2.perp());
    let elbow = shoulder + d1 * l1;
    let hand = elbow + d2 * l2;
    let side = |o: f64| -> Vec<DVec2> {
        let a = shoulder + n1 * o;
        let m = elbow + (n1 + n2) * (o / (1.0 + n1.dot(n2)));
        let b = hand + n2 * o;
        (0..SIDE)
            .map(|i| {
                if i < SIDE / 2 {
                    a + (m - a) * (i as f64 / (SIDE / 2) as f64)
                } else {
                    m + (b - m) * ((i - SIDE / 2) as f64 / (SIDE / 2 - 1) as f64)
                }
            })
            .collect()
    };
    let mut out = side(width / 2.0);
    out.extend(side(-width / 2.0).into_iter().rev());
    out
}

/// Points per part of [`two_part_arm`]: 12 per side and 4 per cap of each capsule.
pub(crate) const PART_POINTS: usize = 32;

/// The same arm as two parts, each link a capsule of radius `width / 2` around its segment
/// (caps at both joints), upper link first: `2 * PART_POINTS` points, concatenated.
pub(crate) fn two_part_arm(
    shoulder: DVec2,
    l1: f64,
    l2: f64,
    a1: f64,
    bend: f64,
    width: f64,
) -> Vec<DVec2> {
    let r = width / 2.0;
    let capsule = |from: DVec2, angle: f64, len: f64| -> Vec<DVec2> {
        let (d, n) = (DVec2::from_angle(angle), DVec2::from_angle(angle).perp());
        let mut out = Vec::with_capacity(PART_POINTS);
        for i in 0..12 {
            out.push(from + d * (len * (i as f64 + 0.5) / 12.0) - n * r);
        }
        for i in 0..4 {
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / 4.0;
            out.push(from + d * len + d.rotate(DVec2::from_angle(a)) * r);
        }
        for i in 0..12 {
            out.push(from + d * (len * (1.0 - (i as f64 + 0.5) / 12.0)) + n * r);
        }
        for i in 0..4 {
            let a = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * (i as f64 + 0.5) / 4.0;
            out.push(from + d.rotate(DVec2::from_angle(a)) * r);
        }
        out
    };
    let elbow = shoulder + DVec2::from_angle(a1) * l1;
    let mut out = capsule(shoulder, a1, l1);
    out.extend(capsule(elbow, a1 + bend, l2));
    out
}

/// Renders `polygons` in order, each over the ones before, as [`render`] does one.
pub(crate) fn render_parts(
    polygons: &[&[DVec2]],
    size: (u32, u32),
    paint: impl Fn(usize, DVec2) -> [u8; 3],
) -> RgbaImage {
    let mut img = RgbaImage::new(size.0, size.1);
    for (k, poly) in polygons.iter().enumerate() {
        let layer = render(poly, size, |p| paint(k, p));
        for (dst, src) in img.pixels_mut().zip(layer.pixels()) {
            let a = f32::from(src[3]) / 255.0;
            let below = f32::from(dst[3]) / 255.0 * (1.0 - a);
            let out_a = a + below;
            if out_a > 0.0 {
                for c in 0..3 {
                    let v = (f32::from(src[c]) * a + f32::from(dst[c]) * below) / out_a;
                    dst[c] = v.round() as u8;
                }
                dst[3] = (out_a * 255.0).round() as u8;
            }
        }
    }
    img
}

/// Even-odd point-in-polygon test.
pub(crate) fn inside(poly: &[DVec2], p: DVec2) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

/// Distance from `p` to the polygon's boundary.
pub(crate) fn boundary_distance(poly: &[DVec2], p: DVec2) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        })
        .fold(f64::INFINITY, f64::min)
}

/// A smooth, non-separable colour pattern (period ≈ `period` px), opaque.
pub(crate) fn pattern(p: DVec2, period: f64) -> [u8; 3] {
    let s = |v: f64| (127.5 + 127.5 * v.sin()) as u8;
    let k = std::f64::consts::TAU / period;
    [
        s(p.x * k),
        s(p.y * k * 1.3 + 1.0),
        s((p.x + p.y) * k * 0.7 + 2.0),
    ]
}

/// A checker of `cell` px squares in two colours.
pub(crate) fn checker(p: DVec2, cell: f64) -> [u8; 3] {
    if ((p.x / cell).floor() as i64 + (p.y / cell).floor() as i64) % 2 == 0 {
        [230, 40, 30]
    } else {
        [20, 60, 220]
    }
}

/// Renders the polygon, straight alpha, coverage by 4 × 4 supersampling (near the boundary
/// only), colour from `paint` at the pixel centre.
pub(crate) fn render(
    poly: &[DVec2],
    size: (u32, u32),
    paint: impl Fn(DVec2) -> [u8; 3],
) -> RgbaImage {
    let mut img = RgbaImage::new(size.0, size.1);
    let (lo, hi) = poly
        .iter()
        .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let x0 = (lo.x.floor().max(0.0)) as u32;
    let y0 = (lo.y.floor().max(0.0)) as u32;
    let x1 = (hi.x.ceil() as u32).min(size.0);
    let y1 = (hi.y.ceil() as u32).min(size.1);
    for y in y0..y1 {
        for x in x0..x1 {
            let c = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let n = if boundary_distance(poly, c) < 0.75 {
                let mut n = 0;
                for j in 0..4 {
                    for i in 0..4 {
                        let q = DVec2::new(
                            f64::from(x) + (f64::from(i) + 0.5) / 4.0,
                            f64::from(y) + (f64::from(j) + 0.5) / 4.0,
                        );
                        n += u32::from(inside(poly, q));
                    }
                }
                n
            } else if inside(poly, c) {
                16
            } else {
                0
            };
            if n > 0 {
                let [r, g, b] = paint(c);
                img.put_pixel(x, y, Rgba([r, g, b, ((n * 255 + 8) / 16) as u8]));
            }
        }
    }
    img
}
