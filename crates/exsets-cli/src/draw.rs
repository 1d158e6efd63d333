//! Drawing contours, dots, regions and colour cells with tiny-skia, and laying images out; the
//! one place with colours (the plots and their text are [`crate::plot`]'s).

use glam::DVec2;
use image::RgbaImage;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// The colours of every figure.
pub(crate) mod theme {
    /// Contour outline.
    pub(crate) const CONTOUR: [u8; 4] = [30, 30, 30, 255];
    /// Contour fill.
    pub(crate) const CONTOUR_FILL: [u8; 4] = [200, 60, 40, 90];
    /// Example dots.
    pub(crate) const DOT: [u8; 4] = [40, 40, 40, 140];
    /// Query markers.
    pub(crate) const QUERY: [u8; 4] = [220, 0, 120, 255];
    /// Plain background of contour drawings.
    pub(crate) const PAPER: [u8; 4] = [250, 250, 246, 255];
    /// An answered cell of the validity map.
    pub(crate) const VALID: [u8; 3] = [60, 170, 90];
    /// An invalid cell of the validity map.
    pub(crate) const INVALID: [u8; 3] = [215, 48, 39];
    /// A valid cell whose hand is off the query.
    pub(crate) const OFF: [u8; 3] = [240, 170, 40];
    /// A refused query in an outcome map.
    pub(crate) const REFUSED: [u8; 3] = [150, 150, 150];
    /// The invalid colour as a line.
    pub(crate) const INVALID_A: [u8; 4] = [215, 48, 39, 255];
    /// Plot grid lines.
    pub(crate) const GRID: [u8; 4] = [0, 0, 0, 40];
    /// Plot labels.
    pub(crate) const LABEL: [u8; 4] = [60, 60, 60, 255];
}

fn paint(c: [u8; 4]) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color(Color::from_rgba8(c[0], c[1], c[2], c[3]));
    p.anti_alias = true;
    p
}

/// A blank canvas of `w × h`.
///
/// # Errors
/// A zero or absurd size.
pub(crate) fn canvas(w: u32, h: u32) -> anyhow::Result<Pixmap> {
    let mut p = Pixmap::new(w, h).ok_or_else(|| anyhow::anyhow!("cannot make a {w}×{h} canvas"))?;
    let c = theme::PAPER;
    p.fill(Color::from_rgba8(c[0], c[1], c[2], c[3]));
    Ok(p)
}

/// A canvas holding `image` (opaque images only; alpha is taken as is).
///
/// # Errors
/// A zero-sized image.
pub(crate) fn from_image(image: &RgbaImage) -> anyhow::Result<Pixmap> {
    let (w, h) = image.dimensions();
    let size = tiny_skia::IntSize::from_wh(w, h)
        .ok_or_else(|| anyhow::anyhow!("cannot make a {w}×{h} canvas"))?;
    Pixmap::from_vec(image.as_raw().clone(), size)
        .ok_or_else(|| anyhow::anyhow!("cannot make a {w}×{h} canvas"))
}

/// The canvas as an image.
#[must_use]
pub(crate) fn to_image(pixmap: &Pixmap) -> RgbaImage {
    let (w, h) = (pixmap.width(), pixmap.height());
    let mut data = Vec::with_capacity(pixmap.data().len());
    for p in pixmap.pixels() {
        let c = p.demultiply();
        data.extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
    }
    RgbaImage::from_raw(w, h, data).unwrap_or_else(|| RgbaImage::new(w, h))
}

/// Draws a figure's shape, filled translucent and outlined, shifted by `offset`: each part (of
/// `parts` points, in order; see [`exsets_core::ExampleSeq::parts`]) a closed contour.
pub(crate) fn contour(
    pixmap: &mut Pixmap,
    shape: &[DVec2],
    parts: &[usize],
    offset: DVec2,
    fill: [u8; 4],
) {
    let mut pb = PathBuilder::new();
    let mut start = 0;
    for &n in parts {
        let Some(part) = shape.get(start..start + n) else {
            break;
        };
        start += n;
        for (i, p) in part.iter().enumerate() {
            let q = *p + offset;
            if i == 0 {
                pb.move_to(q.x as f32, q.y as f32);
            } else {
                pb.line_to(q.x as f32, q.y as f32);
            }
        }
        pb.close();
    }
    let Some(path) = pb.finish() else { return };
    pixmap.fill_path(
        &path,
        &paint(fill),
        FillRule::Winding,
        Transform::identity(),
        None,
    );
    let stroke = Stroke {
        width: 1.0,
        ..Stroke::default()
    };
    pixmap.stroke_path(
        &path,
        &paint(theme::CONTOUR),
        &stroke,
        Transform::identity(),
        None,
    );
}

/// Draws a filled dot.
pub(crate) fn dot(pixmap: &mut Pixmap, at: DVec2, radius: f32, colour: [u8; 4]) {
    if let Some(path) = PathBuilder::from_circle(at.x as f32, at.y as f32, radius) {
        pixmap.fill_path(
            &path,
            &paint(colour),
            FillRule::Winding,
            Transform::identity(),
            None,
        );
    }
}

/// Fills an axis-aligned rectangle without anti-aliasing.
pub(crate) fn cell(pixmap: &mut Pixmap, x: f32, y: f32, w: f32, h: f32, colour: [u8; 4]) {
    if let Some(rect) = Rect::from_xywh(x, y, w, h) {
        let mut p = paint(colour);
        p.anti_alias = false;
        pixmap.fill_rect(rect, &p, Transform::identity(), None);
    }
}

/// A distinct translucent colour for set `i`.
#[must_use]
pub(crate) fn set_colour(i: usize, alpha: u8) -> [u8; 4] {
    // Golden-angle hues, fixed saturation and value.
    let h = (i as f64 * 137.507_764) % 360.0;
    let (s, v) = (0.65, 0.85);
    let c = v * s;
    let x = c * (1.0 - ((h / 60.0) % 2.0 - 1.0).abs());
    let (r, g, b) = match (h / 60.0) as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    let to = |f: f64| ((f + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    [to(r), to(g), to(b), alpha]
}

/// Places images side by side with a `gap` (px) between them.
#[must_use]
pub(crate) fn side_by_side(images: &[RgbaImage], gap: u32) -> RgbaImage {
    let h = images.iter().map(RgbaImage::height).max().unwrap_or(1);
    let w: u32 = images.iter().map(RgbaImage::width).sum::<u32>()
        + gap * (images.len().saturating_sub(1) as u32);
    let mut out = RgbaImage::from_pixel(w.max(1), h, image::Rgba([255, 255, 255, 255]));
    let mut x = 0;
    for im in images {
        image::imageops::overlay(&mut out, im, i64::from(x), 0);
        x += im.width() + gap;
    }
    out
}

/// Places images one under the other with a `gap` (px) between them.
#[must_use]
pub(crate) fn stacked(images: &[RgbaImage], gap: u32) -> RgbaImage {
    let w = images.iter().map(RgbaImage::width).max().unwrap_or(1);
    let h: u32 = images.iter().map(RgbaImage::height).sum::<u32>()
        + gap * (images.len().saturating_sub(1) as u32);
    let mut out = RgbaImage::from_pixel(w, h.max(1), image::Rgba([255, 255, 255, 255]));
    let mut y = 0;
    for im in images {
        image::imageops::overlay(&mut out, im, 0, i64::from(y));
        y += im.height() + gap;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contour_changes_pixels_inside_it() {
        let mut p = canvas(20, 20).unwrap();
        let square = [
            DVec2::new(5.0, 5.0),
            DVec2::new(15.0, 5.0),
            DVec2::new(15.0, 15.0),
            DVec2::new(5.0, 15.0),
        ];
        contour(&mut p, &square, &[4], DVec2::ZERO, [255, 0, 0, 255]);
        let im = to_image(&p);
        assert_eq!(im.get_pixel(10, 10).0, [255, 0, 0, 255]);
        assert_eq!(im.get_pixel(1, 1).0, theme::PAPER);
        // Two parts: two squares, nothing drawn between them.
        let mut p = canvas(40, 20).unwrap();
        let two: Vec<DVec2> = square
            .iter()
            .copied()
            .chain(square.iter().map(|q| *q + DVec2::new(20.0, 0.0)))
            .collect();
        contour(&mut p, &two, &[4, 4], DVec2::ZERO, [255, 0, 0, 255]);
        let im = to_image(&p);
        assert_eq!(im.get_pixel(30, 10).0, [255, 0, 0, 255]);
        assert_eq!(im.get_pixel(18, 10).0, theme::PAPER);
    }

    #[test]
    fn set_colours_differ() {
        assert_ne!(set_colour(0, 255), set_colour(1, 255));
    }
}
