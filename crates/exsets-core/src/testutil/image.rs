//! A synthetic textured figure for the synth unit tests: a rectangle whose position and width
//! follow a 2-D parameter, painted with a colour ramp fixed to the rectangle.

use glam::DVec2;
use image::{Rgba, RgbaImage};

use crate::example::{Example, ExampleSeq};
use crate::sets::{LearnParams, LearnedSets, learn_trajectory};
use crate::testutil::walk;

/// Image size of the fixture.
pub(crate) const SIZE: (u32, u32) = (128, 96);
/// Points per rectangle side.
const PER_SIDE: usize = 6;

/// Corners `(x0, y0, x1, y1)` of the figure at parameter `p` in `[0, 10]²`.
pub(crate) fn rect(p: [f64; 2]) -> (f64, f64, f64, f64) {
    let (x0, y0) = (20.0 + 5.0 * p[0], 20.0 + 4.0 * p[1]);
    (x0, y0, x0 + 30.0 + 2.0 * p[0], y0 + 18.0)
}

/// The contour: `4 * PER_SIDE` points, counter-clockwise in image coordinates' sense of
/// a polygon, the same physical point at the same index for every parameter.
pub(crate) fn contour(p: [f64; 2]) -> Vec<DVec2> {
    let (x0, y0, x1, y1) = rect(p);
    let corners = [
        DVec2::new(x0, y0),
        DVec2::new(x1, y0),
        DVec2::new(x1, y1),
        DVec2::new(x0, y1),
    ];
    (0..4)
        .flat_map(|s| {
            let (a, b) = (corners[s], corners[(s + 1) % 4]);
            (0..PER_SIDE).map(move |k| a + (b - a) * (k as f64 / PER_SIDE as f64))
        })
        .collect()
}

/// The true colour at pixel centre `(x + 0.5, y + 0.5)`, or `None` outside the figure.
pub(crate) fn truth_at(p: [f64; 2], x: u32, y: u32) -> Option<[u8; 3]> {
    let (x0, y0, x1, y1) = rect(p);
    let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
    if !(x0..x1).contains(&cx) || !(y0..y1).contains(&cy) {
        return None;
    }
    let (u, v) = ((cx - x0) / (x1 - x0), (cy - y0) / (y1 - y0));
    Some([(40.0 + 200.0 * u) as u8, (220.0 - 180.0 * v) as u8, 128])
}

/// The example image at `p` (opaque figure on transparent, no antialiasing).
pub(crate) fn render(p: [f64; 2]) -> RgbaImage {
    RgbaImage::from_fn(SIZE.0, SIZE.1, |x, y| match truth_at(p, x, y) {
        Some([r, g, b]) => Rgba([r, g, b, 255]),
        None => Rgba([0, 0, 0, 0]),
    })
}

/// A walk of `n` textured examples.
pub(crate) fn examples(n: usize, images: bool) -> ExampleSeq {
    let seq = walk(n, 0.4, 7)
        .into_iter()
        .map(|p| {
            let e = Example::new(p.to_vec(), contour(p));
            if images { e.with_image(render(p)) } else { e }
        })
        .collect();
    ExampleSeq::new(seq).expect("valid fixture")
}

/// The badge of the two-part figure: a square drawn over the rectangle, sliding along it
/// with `p[1]`; corners `(x0, y0, x1, y1)`.
pub(crate) fn badge(p: [f64; 2]) -> (f64, f64, f64, f64) {
    let (x0, y0, _, _) = rect(p);
    let (bx, by) = (x0 + 6.0 + 1.5 * p[1], y0 + 3.0);
    (bx, by, bx + 12.0, by + 12.0)
}

/// The badge's colour.
pub(crate) const BADGE: [u8; 3] = [20, 40, 230];

/// A walk of `n` examples of the two-part figure: the rectangle, then the badge over it,
/// each a closed contour of `4 * PER_SIDE` points.
pub(crate) fn parted_examples(n: usize) -> ExampleSeq {
    let seq = walk(n, 0.4, 7)
        .into_iter()
        .map(|p| {
            let (bx0, by0, bx1, by1) = badge(p);
            let mut shape = contour(p);
            let corners = [
                DVec2::new(bx0, by0),
                DVec2::new(bx1, by0),
                DVec2::new(bx1, by1),
                DVec2::new(bx0, by1),
            ];
            shape.extend((0..4).flat_map(|s| {
                let (a, b) = (corners[s], corners[(s + 1) % 4]);
                (0..PER_SIDE).map(move |k| a + (b - a) * (k as f64 / PER_SIDE as f64))
            }));
            let mut image = render(p);
            for y in 0..SIZE.1 {
                for x in 0..SIZE.0 {
                    let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                    if (bx0..bx1).contains(&cx) && (by0..by1).contains(&cy) {
                        let [r, g, b] = BADGE;
                        image.put_pixel(x, y, Rgba([r, g, b, 255]));
                    }
                }
            }
            Example::new(p.to_vec(), shape).with_image(image)
        })
        .collect();
    ExampleSeq::new(seq)
        .and_then(|s| s.with_parts(vec![4 * PER_SIDE, 4 * PER_SIDE]))
        .expect("valid fixture")
}

/// Sets learned on [`examples`].
pub(crate) fn learned(examples: &ExampleSeq) -> LearnedSets {
    learn_trajectory(examples, LearnParams::new(0.5)).expect("learnable fixture")
}

/// Largest channel difference over pixels at least 2 px inside the true figure, and the
/// number of such pixels.
pub(crate) fn interior_error(p: [f64; 2], img: &crate::warp::PremulImage) -> (u8, usize) {
    let (x0, y0, x1, y1) = rect(p);
    let mut worst = 0u8;
    let mut count = 0;
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            if cx < x0 + 2.0 || cx > x1 - 2.0 || cy < y0 + 2.0 || cy > y1 - 2.0 {
                continue;
            }
            let (Some(t), Some(s)) = (truth_at(p, x, y), img.get(x, y)) else {
                continue;
            };
            count += 1;
            for c in 0..3 {
                worst = worst.max(t[c].abs_diff(s[c]));
            }
            worst = worst.max(255 - s[3]);
        }
    }
    (worst, count)
}
