//! The benchmark's figures: Fig. 1-style panels, outcome maps and the reach/validity frontier.

use anyhow::Result;
use armsim::Scene;
use exsets_core::{ExampleSeq, SetModel, Synthesizer};
use glam::DVec2;

use super::score::{MethodScore, Outcome, Queries};
use crate::draw;

/// A Fig. 1-style panel: the scene, the sets' valid regions, the examples and the contours
/// synthesized at the boundary queries.
///
/// # Errors
/// A failed synthesis.
pub(crate) fn panel(
    scene: &Scene,
    seq: &ExampleSeq,
    model: Option<&SetModel>,
    s: &dyn Synthesizer,
    picks: &[Vec<f64>],
) -> Result<image::RgbaImage> {
    let mut pix = draw::from_image(&scene.render_figure(&[], &[]))?;
    if let Some(model) = model {
        let (w, h) = scene.size();
        let step = 2;
        for y in (0..h).step_by(step) {
            for x in (0..w).step_by(step) {
                let q = [f64::from(x) + 1.0, f64::from(y) + 1.0];
                if let Some(i) = (0..model.set_count()).find(|&i| model.covers(i, &q)) {
                    draw::cell(
                        &mut pix,
                        x as f32,
                        y as f32,
                        2.0,
                        2.0,
                        draw::set_colour(i, 110),
                    );
                }
            }
        }
    }
    for ex in seq.examples() {
        draw::dot(
            &mut pix,
            DVec2::new(ex.param[0], ex.param[1]),
            0.8,
            draw::theme::DOT,
        );
    }
    for q in picks {
        let out = s.synthesize(q)?;
        draw::contour(
            &mut pix,
            &out.shape,
            seq.parts(),
            DVec2::ZERO,
            draw::theme::CONTOUR_FILL,
        );
        draw::dot(&mut pix, DVec2::new(q[0], q[1]), 2.5, draw::theme::QUERY);
    }
    Ok(draw::to_image(&pix))
}

/// The outcome map of one method: a cell per query, green when answered, amber when valid but
/// off, red when invalid, grey when refused.
///
/// # Errors
/// A canvas that cannot be made.
pub(crate) fn outcome_map(
    scene: &Scene,
    queries: &Queries,
    score: &MethodScore,
    cell: f32,
) -> Result<image::RgbaImage> {
    let mut pix = draw::from_image(&scene.render_figure(&[], &[]))?;
    for (q, o) in queries.params.iter().zip(&score.outcomes) {
        let [r, g, b] = match o {
            Outcome::Answered => draw::theme::VALID,
            Outcome::ValidOff => draw::theme::OFF,
            Outcome::Invalid => draw::theme::INVALID,
            Outcome::Refused => draw::theme::REFUSED,
        };
        let half = cell / 2.0;
        draw::cell(
            &mut pix,
            q[0] as f32 - half,
            q[1] as f32 - half,
            cell,
            cell,
            [r, g, b, 230],
        );
    }
    Ok(draw::to_image(&pix))
}

/// The frontier: invalid % (up) against answered % inside the examples' hull (right), one
/// marker per method and ε — colour by method (the order of `methods`' first appearance),
/// size by ε (larger ε, larger marker). Grid lines every 10 % answered (labelled every 20 %)
/// and every 1 % invalid (5 % when the axis runs past 10 %), labelled; the dashed line is the
/// 0.5 % invalid target.
///
/// # Errors
/// A canvas that cannot be made.
pub(crate) fn frontier(points: &[&MethodScore]) -> Result<image::RgbaImage> {
    let (w, h) = (360_u32, 300_u32);
    let (left, right, top, bottom) = (34.0_f32, 20.0_f32, 12.0_f32, 22.0_f32);
    let (pw, ph) = (w as f32 - left - right, h as f32 - top - bottom);
    let worst = points
        .iter()
        .map(|m| m.invalid_fraction)
        .fold(0.0_f64, f64::max);
    let step = if worst > 0.1 { 0.05 } else { 0.01 };
    let y_max = ((worst / step).ceil().max(1.0) * step).max(0.02);
    let at = |answered: f64, invalid: f64| {
        DVec2::new(
            f64::from(left) + answered * f64::from(pw),
            f64::from(top) + (1.0 - invalid / y_max) * f64::from(ph),
        )
    };
    let mut pix = draw::canvas(w, h)?;
    let grid = draw::theme::GRID;
    let label = draw::theme::LABEL;
    for k in 0..=10 {
        let x = left + pw * k as f32 / 10.0;
        draw::cell(&mut pix, x, top, 1.0, ph, grid);
        if k % 2 == 0 {
            let t = format!("{}%", 10 * k);
            let w = draw::text_width(&t, 2.0);
            draw::text(&mut pix, x - w / 2.0, top + ph + 6.0, &t, 2.0, label);
        }
    }
    let lines = (y_max / step).round() as usize;
    for k in 0..=lines {
        let y = top + ph * (1.0 - (k as f64 * step / y_max) as f32);
        draw::cell(&mut pix, left, y, pw, 1.0, grid);
        let t = format!("{}%", (100.0 * k as f64 * step).round());
        let w = draw::text_width(&t, 2.0);
        draw::text(&mut pix, left - w - 4.0, y - 5.0, &t, 2.0, label);
    }
    let target = at(0.0, 0.005).y as f32;
    for k in (0..pw as u32).step_by(8) {
        draw::cell(
            &mut pix,
            left + k as f32,
            target,
            4.0,
            1.0,
            draw::theme::INVALID_A,
        );
    }
    let mut names: Vec<&str> = Vec::new();
    for m in points {
        if !names.contains(&m.method.as_str()) {
            names.push(&m.method);
        }
    }
    for m in points {
        let i = names.iter().position(|n| *n == m.method).unwrap_or(0);
        let radius = match m.epsilon {
            Some(e) if e < 1.0 => 3.0,
            Some(e) if e > 1.0 => 6.5,
            _ => 4.5,
        };
        draw::dot(
            &mut pix,
            at(m.answered_in_hull_fraction, m.invalid_fraction),
            radius,
            draw::set_colour(i, 230),
        );
    }
    Ok(draw::to_image(&pix))
}

/// The calibration figure of one method: each answer's error bound (across) against its true
/// error (up), both in pixels on logarithmic axes from 10⁻³ to 10² (values outside drawn at
/// the edge), with the diagonal where the true error equals the bound. Answers above it
/// exceeded their bound (drawn in the invalid colour), below it they kept to it (the valid
/// colour).
pub(crate) fn calibration(points: &[(f64, f64)]) -> Result<image::RgbaImage> {
    let (w, h) = (320_u32, 320_u32);
    let (left, right, top, bottom) = (40.0_f32, 14.0_f32, 12.0_f32, 26.0_f32);
    let (pw, ph) = (w as f32 - left - right, h as f32 - top - bottom);
    let (lo, hi) = (-3.0_f64, 2.0_f64);
    let frac = |v: f64| ((v.max(1e-300).log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
    let at = |bound: f64, error: f64| {
        DVec2::new(
            f64::from(left) + frac(bound) * f64::from(pw),
            f64::from(top) + (1.0 - frac(error)) * f64::from(ph),
        )
    };
    let mut pix = draw::canvas(w, h)?;
    let (grid, label) = (draw::theme::GRID, draw::theme::LABEL);
    let decades = (hi - lo) as i32;
    for k in 0..=decades {
        let t = k as f32 / decades as f32;
        let (x, y) = (left + pw * t, top + ph * (1.0 - t));
        draw::cell(&mut pix, x, top, 1.0, ph, grid);
        draw::cell(&mut pix, left, y, pw, 1.0, grid);
        let exponent = lo as i32 + k;
        let text = if exponent < 0 {
            format!(
                "{:.*}",
                exponent.unsigned_abs() as usize,
                10f64.powi(exponent)
            )
        } else {
            format!("{}", 10_i64.pow(exponent.unsigned_abs()))
        };
        let tw = draw::text_width(&text, 2.0);
        draw::text(&mut pix, x - tw / 2.0, top + ph + 6.0, &text, 2.0, label);
        draw::text(&mut pix, left - tw - 4.0, y - 5.0, &text, 2.0, label);
    }
    // The diagonal: true error = bound.
    for k in 0..(pw as u32) {
        let t = f64::from(k) / f64::from(pw);
        let v = 10f64.powf(lo + t * (hi - lo));
        let p = at(v, v);
        draw::cell(&mut pix, p.x as f32, p.y as f32, 1.5, 1.5, label);
    }
    for &(bound, error) in points {
        let [r, g, b] = if error > bound {
            draw::theme::INVALID
        } else {
            draw::theme::VALID
        };
        let colour = [r, g, b, 150];
        draw::dot(&mut pix, at(bound, error), 1.8, colour);
    }
    Ok(draw::to_image(&pix))
}
