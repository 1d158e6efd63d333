//! Plots, titles and legends with plotters, their text in the font shipped under
//! `assets/fonts/`; the colours are [`draw::theme`]'s.

use std::ops::Range;
use std::sync::OnceLock;

use ab_glyph::{Font as _, FontRef, ScaleFont as _, point};
use anyhow::{Result, anyhow};
use image::RgbaImage;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};

use crate::draw::{self, theme};

/// DejaVu Sans (`assets/fonts/`, with its licence): all the text of every figure, the same
/// on every machine; no font is looked up on the system.
const FONT_TTF: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Size of titles, pixels.
const TITLE_PX: f64 = 15.0;
/// Size of axis labels and legends, pixels.
const TEXT_PX: f64 = 13.0;
/// Height of a title strip, pixels.
pub(crate) const STRIP_PX: u32 = 24;
/// Height of a legend row, pixels.
const ROW_PX: u32 = 20;

/// The bundled font.
fn face() -> Result<&'static FontRef<'static>> {
    static FACE: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FACE.get_or_init(|| FontRef::try_from_slice(FONT_TTF).ok())
        .as_ref()
        .ok_or_else(|| anyhow!("the bundled font does not parse"))
}

/// Width and height of `text` set at `px` pixels in `face`.
fn text_size(face: &FontRef<'_>, text: &str, px: f64) -> (u32, u32) {
    let font = face.as_scaled(px as f32);
    let mut prev = None;
    let mut width = 0.0;
    for c in text.chars() {
        let id = font.glyph_id(c);
        width += prev.map_or(0.0, |p| font.kern(p, id)) + font.h_advance(id);
        prev = Some(id);
    }
    (width.ceil() as u32, font.height().ceil() as u32)
}

/// plotters' bitmap backend with its text laid out and drawn by ab_glyph in the bundled font.
pub(crate) struct Paper<'a> {
    bitmap: BitMapBackend<'a>,
    face: &'static FontRef<'static>,
}

type Drawn = Result<(), DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

impl DrawingBackend for Paper<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.bitmap.get_size()
    }

    fn ensure_prepared(&mut self) -> Drawn {
        self.bitmap.ensure_prepared()
    }

    fn present(&mut self) -> Drawn {
        self.bitmap.present()
    }

    fn draw_pixel(&mut self, at: BackendCoord, colour: BackendColor) -> Drawn {
        self.bitmap.draw_pixel(at, colour)
    }

    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        s: &S,
    ) -> Drawn {
        self.bitmap.draw_line(from, to, s)
    }

    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        s: &S,
        fill: bool,
    ) -> Drawn {
        self.bitmap.draw_rect(upper_left, bottom_right, s, fill)
    }

    fn estimate_text_size<T: BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        Ok(text_size(self.face, text, style.size()))
    }

    /// Each glyph at its pen position plus its own bounds (its side bearing included), the
    /// text's box placed by the style's anchor and turned by its transform.
    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, at: BackendCoord) -> Drawn {
        let colour = style.color();
        let font = self.face.as_scaled(style.size() as f32);
        let (w, h) = text_size(self.face, text, style.size());
        let (w, h) = (w as i32, h as i32);
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => -w / 2,
            HPos::Right => -w,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let turn = style.transform();
        let (mut pen, mut prev, mut drawn) = (0.0, None, Ok(()));
        for c in text.chars() {
            let id = font.glyph_id(c);
            pen += prev.map_or(0.0, |p| font.kern(p, id));
            let glyph = id.with_scale_and_position(font.scale(), point(pen, font.ascent()));
            if let Some(outline) = font.outline_glyph(glyph) {
                let min = outline.px_bounds().min;
                outline.draw(|x, y, coverage| {
                    let (x, y) = (min.x as i32 + x as i32 + dx, min.y as i32 + y as i32 + dy);
                    let (x, y) = turn.transform(x, y);
                    let ink = BackendColor {
                        alpha: colour.alpha * f64::from(coverage),
                        rgb: colour.rgb,
                    };
                    if drawn.is_ok() {
                        drawn = self.bitmap.draw_pixel((at.0 + x, at.1 + y), ink);
                    }
                });
            }
            pen += font.h_advance(id);
            prev = Some(id);
        }
        drawn
    }
}

/// A plotters drawing area over a bitmap.
pub(crate) type Area<'a> = DrawingArea<Paper<'a>, Shift>;

/// A chart with linear axes of `f64`.
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, Paper<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A theme colour for plotters.
#[must_use]
pub(crate) fn colour([r, g, b, a]: [u8; 4]) -> RGBAColor {
    RGBAColor(r, g, b, f64::from(a) / 255.0)
}

/// Text of `px` pixels in the label colour (its family is a placeholder: [`Paper`] sets all
/// text in the bundled font).
pub(crate) fn font(px: f64) -> TextStyle<'static> {
    ("sans-serif", px).into_font().color(&colour(theme::LABEL))
}

/// Width of `text` at `px` pixels, pixels.
fn text_width(text: &str, px: f64) -> Result<u32> {
    Ok(text_size(face()?, text, px).0)
}

/// An image of `w × h` on paper, drawn by `draw`.
///
/// # Errors
/// A font that does not parse, a zero size or a failed drawing.
pub(crate) fn render(
    w: u32,
    h: u32,
    draw: impl FnOnce(&Area<'_>) -> Result<()>,
) -> Result<RgbaImage> {
    let face = face()?;
    let mut rgb = vec![0; 3 * w as usize * h as usize];
    {
        let bitmap = BitMapBackend::with_buffer(&mut rgb, (w, h));
        let area = Paper { bitmap, face }.into_drawing_area();
        area.fill(&colour(theme::PAPER))?;
        draw(&area)?;
        area.present()?;
    }
    let rgba = rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]);
    RgbaImage::from_raw(w, h, rgba.collect()).ok_or_else(|| anyhow!("cannot make a {w}×{h} image"))
}

/// A strip `w` pixels wide with `title` centred in it, smaller where it would not fit.
///
/// # Errors
/// As [`render`].
pub(crate) fn strip(w: u32, title: &str) -> Result<RgbaImage> {
    render(w, STRIP_PX, |area| {
        let mut px = TITLE_PX;
        while px > 8.0 && text_width(title, px)? + 8 > w {
            px -= 1.0;
        }
        let centre = Pos::new(HPos::Center, VPos::Center);
        let at = ((w / 2) as i32, (STRIP_PX / 2) as i32);
        area.draw_text(title, &font(px).pos(centre), at)?;
        Ok(())
    })
}

/// `image` under a [`strip`] holding `title`.
///
/// # Errors
/// As [`render`].
pub(crate) fn titled(image: &RgbaImage, title: &str) -> Result<RgbaImage> {
    Ok(draw::stacked(
        &[strip(image.width(), title)?, image.clone()],
        0,
    ))
}

/// What a legend entry shows before its label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Key {
    /// A filled square: an area of that colour.
    Square([u8; 4]),
    /// A dot of that radius, pixels.
    Dot([u8; 4], u32),
    /// A line.
    Line([u8; 4]),
    /// A dashed line.
    Dashed([u8; 4]),
}

/// A legend `w` pixels wide: each key and its label, in as many columns as fit.
///
/// # Errors
/// As [`render`].
pub(crate) fn legend(w: u32, entries: &[(Key, String)]) -> Result<RgbaImage> {
    const KEY_PX: i32 = 20;
    const GAP_PX: i32 = 18;
    const MARGIN_PX: i32 = 10;
    // Columns as wide as the widest entry, as many as fit.
    let mut widest = 0;
    for (_, label) in entries {
        widest = widest.max(KEY_PX + 6 + text_width(label, TEXT_PX)? as i32);
    }
    let column = widest + GAP_PX;
    let columns = ((w as i32 - 2 * MARGIN_PX + GAP_PX) / column).max(1) as usize;
    let rows = entries.len().div_ceil(columns) as u32;
    let places: Vec<(i32, i32)> = (0..entries.len())
        .map(|i| {
            let (col, row) = ((i % columns) as i32, (i / columns) as i32);
            (MARGIN_PX + col * column, 4 + row * ROW_PX as i32)
        })
        .collect();
    render(w, rows * ROW_PX + 8, |area| {
        for ((key, label), &(x, y)) in entries.iter().zip(&places) {
            let mid = y + ROW_PX as i32 / 2;
            match *key {
                Key::Square(c) => {
                    let square = [(x + 3, mid - 7), (x + KEY_PX - 3, mid + 7)];
                    area.draw(&Rectangle::new(square, colour(c).filled()))?;
                }
                Key::Dot(c, r) => {
                    let centre = (x + KEY_PX / 2, mid);
                    area.draw(&Circle::new(centre, r, colour(c).filled()))?;
                }
                Key::Line(c) => {
                    let line = vec![(x, mid), (x + KEY_PX, mid)];
                    area.draw(&PathElement::new(line, colour(c).stroke_width(2)))?;
                }
                Key::Dashed(c) => {
                    for dash in [x, x + 8, x + 16] {
                        let line = vec![(dash, mid), (dash + 4, mid)];
                        area.draw(&PathElement::new(line, colour(c).stroke_width(1)))?;
                    }
                }
            }
            let left = Pos::new(HPos::Left, VPos::Center);
            area.draw_text(label, &font(TEXT_PX).pos(left), (x + KEY_PX + 6, mid))?;
        }
        Ok(())
    })
}

/// One axis of a [`chart`].
pub(crate) struct Axis<'a> {
    /// The axis title, with its unit.
    pub(crate) title: &'a str,
    pub(crate) range: Range<f64>,
    /// How many tick labels at most.
    pub(crate) ticks: usize,
    /// A tick's label.
    pub(crate) label: &'a dyn Fn(&f64) -> String,
}

/// A chart filling `area`: `title` above, axes `x` and `y` with their titles, tick labels and
/// grid.
///
/// # Errors
/// A failed drawing.
pub(crate) fn chart<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    x: &Axis<'_>,
    y: &Axis<'_>,
) -> Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, font(TITLE_PX))
        .margin(12)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(x.range.clone(), y.range.clone())?;
    chart
        .configure_mesh()
        .x_desc(x.title)
        .y_desc(y.title)
        .x_labels(x.ticks)
        .y_labels(y.ticks)
        .x_label_formatter(x.label)
        .y_label_formatter(y.label)
        .label_style(font(TEXT_PX))
        .axis_desc_style(font(TEXT_PX))
        .bold_line_style(colour(theme::GRID))
        .light_line_style(TRANSPARENT)
        .axis_style(colour(theme::LABEL))
        .draw()?;
    Ok(chart)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inked(image: &RgbaImage) -> usize {
        let paper = image::Rgba(theme::PAPER);
        image.pixels().filter(|p| **p != paper).count()
    }

    #[test]
    fn a_title_is_drawn_above_the_image() {
        let image = RgbaImage::from_pixel(120, 30, image::Rgba(theme::PAPER));
        let out = titled(&image, "sets, support").unwrap();
        assert_eq!(out.dimensions(), (120, 30 + STRIP_PX));
        let top = image::imageops::crop_imm(&out, 0, 0, 120, STRIP_PX).to_image();
        let below = image::imageops::crop_imm(&out, 0, STRIP_PX, 120, 30).to_image();
        assert!(inked(&top) > 50, "the title draws text");
        assert_eq!(inked(&below), 0, "the image is left as it was");
        // A title too long for its strip is drawn smaller, still inside it.
        let title = "global RBF, refusing beyond 5 steps";
        assert!(text_width(title, TITLE_PX).unwrap() > 180);
        let long = strip(180, title).unwrap();
        assert!(inked(&long) > 50);
        for y in 0..STRIP_PX {
            for x in [0, 1, 178, 179] {
                assert_eq!(*long.get_pixel(x, y), image::Rgba(theme::PAPER));
            }
        }
    }

    #[test]
    fn a_glyph_keeps_its_side_bearing() {
        // "l" starts a pixel and more right of its pen position in DejaVu Sans at 13 px:
        // plotters' own ab_glyph text drew it from the pen position.
        let top_left = font(TEXT_PX).pos(Pos::new(HPos::Left, VPos::Top));
        let image = render(12, 20, |area| {
            area.draw_text("l", &top_left, (0, 0))?;
            Ok(())
        })
        .unwrap();
        let column = |x| {
            (0..image.height())
                .filter(|&y| image.get_pixel(x, y).0 != theme::PAPER)
                .count()
        };
        assert_eq!(column(0), 0);
        assert!(column(1) + column(2) > 10);
    }

    #[test]
    fn a_legend_wraps_into_rows_and_shows_its_keys() {
        let entries = [
            (Key::Square(theme::CONTOUR), "answered".to_owned()),
            (Key::Dot([0, 0, 255, 255], 5), "invalid".to_owned()),
        ];
        let one_row = legend(400, &entries).unwrap();
        let two_rows = legend(120, &entries).unwrap();
        assert_eq!(one_row.height() + ROW_PX, two_rows.height());
        // The square's middle, a row's middle down.
        let mid = 4 + ROW_PX / 2;
        assert_eq!(one_row.get_pixel(10 + 10, mid).0, theme::CONTOUR);
        assert!(one_row.pixels().any(|p| p.0 == [0, 0, 255, 255]));
    }

    #[test]
    fn a_chart_draws_its_axes_and_titles() {
        let label = |v: &f64| format!("{v:.0}");
        let axis = Axis {
            title: "answered (%)",
            range: 0.0..100.0,
            ticks: 6,
            label: &label,
        };
        let image = render(300, 200, |area| {
            chart(area, "title", &axis, &axis)?;
            Ok(())
        })
        .unwrap();
        assert!(inked(&image) > 500);
    }
}
