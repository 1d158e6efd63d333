//! The benchmark's figures: Fig. 1-style panels, outcome maps, the reach/validity frontier and
//! the bounds' calibration.

use anyhow::Result;
use armsim::Scene;
use exsets_core::{ExampleSeq, SetModel, Synthesizer};
use glam::DVec2;
use image::RgbaImage;
use plotters::prelude::{Circle, Color as _, DashedLineSeries, LineSeries};
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::score::{MethodScore, Outcome, Queries};
use crate::draw;
use crate::plot::{self, Axis, Key};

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
) -> Result<RgbaImage> {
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
) -> Result<RgbaImage> {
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

/// Panels side by side, each under its title, over a legend.
///
/// # Errors
/// A failed drawing.
pub(crate) fn row(panels: &[(&str, RgbaImage)], legend: &[(Key, String)]) -> Result<RgbaImage> {
    let titled = panels
        .iter()
        .map(|(title, panel)| plot::titled(panel, title))
        .collect::<Result<Vec<_>>>()?;
    let row = draw::side_by_side(&titled, 6);
    let legend = plot::legend(row.width(), legend)?;
    Ok(draw::stacked(&[row, legend], 0))
}

/// The legend of the Fig. 1-style panels.
pub(crate) fn panel_legend() -> Vec<(Key, String)> {
    vec![
        (Key::Dot(draw::theme::DOT, 2), "example".to_owned()),
        (Key::Dot(draw::theme::QUERY, 3), "query".to_owned()),
        (
            Key::Square(draw::theme::CONTOUR_FILL),
            "arm synthesized there".to_owned(),
        ),
        (
            Key::Square(draw::set_colour(1, 110)),
            "a set's valid region (a tint per set)".to_owned(),
        ),
    ]
}

/// The legend of the outcome maps.
pub(crate) fn outcome_legend() -> Vec<(Key, String)> {
    let square = |[r, g, b]: [u8; 3]| Key::Square([r, g, b, 230]);
    vec![
        (square(draw::theme::VALID), "answered".to_owned()),
        (square(draw::theme::OFF), "valid but off".to_owned()),
        (square(draw::theme::INVALID), "invalid".to_owned()),
        (square(draw::theme::REFUSED), "refused".to_owned()),
    ]
}

/// The frontier of `scene`, whose ε is `epsilon` (`unit`): invalid % (up) against answered %
/// inside the examples' hull (right), one marker per method and ε — colour by method (the
/// order of `points`' first appearance, as the report's table lists them), size by ε (smaller
/// below the scene's, larger above; the RBFs, with none, as the scene's) — and the dashed
/// 0.5 % invalid target, with a legend.
///
/// # Errors
/// A failed drawing.
pub(crate) fn frontier(
    scene: &str,
    (epsilon, unit): (f64, &str),
    points: &[&MethodScore],
) -> Result<RgbaImage> {
    let (w, h) = (640, 440);
    let worst = points
        .iter()
        .map(|m| m.invalid_fraction)
        .fold(0.0_f64, f64::max);
    let step = if worst > 0.1 { 0.05 } else { 0.01 };
    let y_max = ((worst / step).ceil().max(1.0) * step).max(0.02);
    let mut names: Vec<&str> = Vec::new();
    for m in points {
        if !names.contains(&m.method.as_str()) {
            names.push(&m.method);
        }
    }
    let colour_of = |name: &str| {
        let i = names.iter().position(|n| *n == name).unwrap_or(0);
        draw::set_colour(i, 230)
    };
    let radius = |e: Option<f64>| match e {
        Some(e) if e < epsilon => 4,
        Some(e) if e > epsilon => 8,
        _ => 6,
    };
    let percent = |v: &f64| format!("{v:.0}");
    let chart = plot::render(w, h, |area| {
        let mut chart = plot::chart(
            area,
            &format!("{scene}: reach against validity, per method and ε"),
            &Axis {
                title: "answered, of the queries in the examples' hull (%)",
                range: 0.0..100.0,
                ticks: 11,
                label: &percent,
            },
            &Axis {
                title: "invalid, of all queries (%)",
                range: 0.0..100.0 * y_max,
                ticks: (y_max / step).round() as usize + 1,
                label: &percent,
            },
        )?;
        let target = [(0.0, 0.5), (100.0, 0.5)];
        let dashes = plot::colour(draw::theme::INVALID_A).stroke_width(1);
        chart.draw_series(DashedLineSeries::new(target, 4, 4, dashes))?;
        chart.draw_series(points.iter().map(|m| {
            let at = (
                100.0 * m.answered_in_hull_fraction,
                100.0 * m.invalid_fraction,
            );
            let fill = plot::colour(colour_of(&m.method)).filled();
            Circle::new(at, radius(m.epsilon), fill)
        }))?;
        Ok(())
    })?;
    let mut legend: Vec<(Key, String)> = names
        .iter()
        .map(|&n| (Key::Dot(colour_of(n), 6), n.to_owned()))
        .collect();
    let mut epsilons: Vec<f64> = points.iter().filter_map(|m| m.epsilon).collect();
    epsilons.sort_by(f64::total_cmp);
    epsilons.dedup();
    if epsilons.len() > 1 {
        legend.extend(epsilons.iter().map(|&e| {
            let rbf = if e == epsilon { " (and the RBFs)" } else { "" };
            let key = Key::Dot(draw::theme::DOT, radius(Some(e)));
            (key, format!("ε = {e} {unit}{rbf}"))
        }));
    }
    legend.push((
        Key::Dashed(draw::theme::INVALID_A),
        "target: 0.5 % invalid".to_owned(),
    ));
    Ok(draw::stacked(&[chart, plot::legend(w, &legend)?], 0))
}

/// The calibration figure of `method` on `scene`: each answer's error bound (across) against
/// its true error (up), both in pixels on logarithmic axes from 10⁻³ to 10² (values outside
/// drawn at the edge), with the diagonal where the true error equals the bound. Answers above
/// it exceeded their bound (drawn in the invalid colour), below it they kept to it (the valid
/// colour).
///
/// # Errors
/// A failed drawing.
pub(crate) fn calibration(scene: &str, method: &str, points: &[(f64, f64)]) -> Result<RgbaImage> {
    let (w, h) = (480, 480);
    let (lo, hi) = (-3.0_f64, 2.0_f64);
    let log = |v: f64| v.max(1e-300).log10().clamp(lo, hi);
    let power = |v: &f64| format!("{}", 10f64.powi(v.round() as i32));
    let axis = |title| Axis {
        title,
        range: lo..hi,
        ticks: (hi - lo) as usize + 1,
        label: &power,
    };
    let rgba = |[r, g, b]: [u8; 3], a| [r, g, b, a];
    let chart = plot::render(w, h, |area| {
        let mut chart = plot::chart(
            area,
            &format!("{scene}, {method}: bound against true error"),
            &axis("error bound (px, log scale)"),
            &axis("true error: RMS distance to the true arm (px, log scale)"),
        )?;
        let diagonal = plot::colour(draw::theme::LABEL).stroke_width(1);
        chart.draw_series(LineSeries::new([(lo, lo), (hi, hi)], diagonal))?;
        let (x, y) = chart.backend_coord(&(1.4, 1.4));
        let label = plot::font(12.0).pos(Pos::new(HPos::Right, VPos::Bottom));
        area.draw_text("true error = bound", &label, (x - 2, y - 2))?;
        chart.draw_series(points.iter().map(|&(bound, error)| {
            let colour = if error > bound {
                draw::theme::INVALID
            } else {
                draw::theme::VALID
            };
            Circle::new(
                (log(bound), log(error)),
                2,
                plot::colour(rgba(colour, 150)).filled(),
            )
        }))?;
        Ok(())
    })?;
    let legend = [
        (
            Key::Line(draw::theme::LABEL),
            "true error = bound".to_owned(),
        ),
        (
            Key::Dot(rgba(draw::theme::VALID, 255), 3),
            "within its bound".to_owned(),
        ),
        (
            Key::Dot(rgba(draw::theme::INVALID, 255), 3),
            "above its bound".to_owned(),
        ),
    ];
    Ok(draw::stacked(&[chart, plot::legend(w, &legend)?], 0))
}
