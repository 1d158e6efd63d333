//! The side panel: learning settings, view toggles, playback, export, the frame's readout and
//! the transition log.

use armsim::Preset;
use exsets_core::{TransitionReason, rbf::Tail, sets::Seeds};

use crate::app::{LOG_SHOWN, ViewerApp};
use crate::config::{
    KernelChoice, ValidityChoice, kernel_shape, seed_spacing, tail_name, validity_value,
};
use crate::playback::PathKind;
use crate::state::ViewerState;
use crate::theme;

/// Walk lengths the panel offers. The single global network beside the sets solves a dense
/// system over every example (5,000 examples: a 200 MB matrix, seconds to factor), which
/// bounds the range; `--samples` on the command line goes beyond at the user's risk.
const SAMPLES: std::ops::RangeInclusive<usize> = 100..=5_000;

/// Most height the transition log's lines take (points): about six; the rest scrolls.
const LOG_HEIGHT: f32 = 110.0;

pub(crate) fn side_panel_ui(ui: &mut egui::Ui, app: &mut ViewerApp) {
    ui.heading("exsets viewer");
    match &app.state {
        Some(s) => ui.label(format!(
            "{}: {} examples, {} sets{}",
            s.name(),
            s.examples().len(),
            s.learned().sets().len(),
            if s.images().is_some() { ", images" } else { "" }
        )),
        None => ui.label("no model yet"),
    };
    egui::CollapsingHeader::new("learning")
        .default_open(true)
        .show(ui, |ui| learning_ui(ui, app));
    egui::CollapsingHeader::new("view")
        .default_open(true)
        .show(ui, |ui| {
            ui.checkbox(&mut app.options.show_texture, "textured figure");
            ui.checkbox(&mut app.options.show_global, "show global RBF");
            if app.state.as_ref().is_none_or(|s| s.scene().is_some()) {
                ui.checkbox(&mut app.options.show_truth, "show true arm");
            }
            ui.checkbox(&mut app.options.show_adjacency, "show adjacency");
            ui.horizontal(|ui| {
                ui.checkbox(&mut app.options.show_regions, "show all regions");
                ui.checkbox(&mut app.options.show_bound, "error bound")
                    .on_hover_text(
                        "colour where a set answers by its error bound: green below ε / 4, \
                         yellow at ε, red from 4 ε",
                    );
            });
            if ui.button("reset session").clicked()
                && let Some(s) = app.state.as_mut()
            {
                s.reset_session();
            }
        });
    if let Some(state) = app.state.as_mut()
        && !state.slice().is_empty()
    {
        egui::CollapsingHeader::new("slice")
            .default_open(true)
            .show(ui, |ui| {
                if let Err(e) = slice_ui(ui, state) {
                    app.last_error = Some(e.to_string());
                }
            });
    }
    egui::CollapsingHeader::new("playback")
        .default_open(true)
        .show(ui, |ui| playback_ui(ui, app));
    egui::CollapsingHeader::new("files")
        .default_open(false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                let label = ui.label("examples or model");
                ui.text_edit_singleline(&mut app.open_path)
                    .labelled_by(label.id);
            });
            let ctx = ui.ctx().clone();
            if ui.button("open file").clicked() {
                app.open_file(&ctx);
            }
            ui.label("(or drop a file on the window; the scene and parameters above apply)");
        });
    egui::CollapsingHeader::new("export")
        .default_open(false)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                let label = ui.label("PNG file");
                ui.text_edit_singleline(&mut app.export_path)
                    .labelled_by(label.id);
            });
            if ui.button("export PNG").clicked() {
                app.export();
            }
        });
}

/// The foot of the side panel, always in view: the last error or status, the frame's
/// readout and the transition log.
pub(crate) fn foot_ui(ui: &mut egui::Ui, app: &ViewerApp) {
    if let Some(e) = &app.last_error {
        ui.colored_label(theme::INVALID_TEXT, e.as_str());
    }
    if let Some(s) = &app.last_status {
        ui.label(s.as_str());
    }
    if let Some(state) = &app.state {
        frame_info_ui(ui, state);
    }
    if app.show_ui_time {
        ui.label(format!(
            "ui time: {:.2} ms",
            app.last_ui_time.as_secs_f64() * 1e3
        ));
    }
    if let Some(state) = &app.state {
        ui.separator();
        transition_log_ui(ui, state);
    }
}

fn learning_ui(ui: &mut egui::Ui, app: &mut ViewerApp) {
    if let Some(path) = app.state.as_ref().and_then(ViewerState::file) {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        ui.label(format!(
            "showing {name}, with its own settings below; \"learn\" makes a new walk of the scene"
        ));
    }
    let d = &mut app.draft;
    egui::ComboBox::from_label("scene")
        .selected_text(d.preset.name())
        .show_ui(ui, |ui| {
            for p in [Preset::Paper, Preset::Cluttered, Preset::Free] {
                ui.selectable_value(&mut d.preset, p, p.name());
            }
        });
    ui.add(
        egui::Slider::new(&mut d.samples, SAMPLES)
            .text("examples")
            .logarithmic(true),
    );
    ui.horizontal(|ui| {
        let label = ui.label("walk seed");
        ui.add(egui::DragValue::new(&mut d.seed))
            .labelled_by(label.id);
    });
    ui.add(
        egui::Slider::new(&mut d.params.epsilon, 0.1..=10.0)
            .text("ε (px)")
            .logarithmic(true),
    );
    let mut every = seed_spacing(d.params.seeds, d.samples);
    if ui
        .add(egui::Slider::new(&mut every, 1..=64).text("seed every"))
        .changed()
    {
        d.params.seeds = Seeds::Every(every);
    }
    let kernel = d.params.rbf.kernel();
    let mut choice = KernelChoice::of(kernel);
    egui::ComboBox::from_label("kernel")
        .selected_text(choice.name())
        .show_ui(ui, |ui| {
            for c in KernelChoice::ALL {
                ui.selectable_value(&mut choice, c, c.name());
            }
        });
    let mut shape = kernel_shape(kernel).unwrap_or(0.05);
    if choice.has_shape() {
        ui.add(
            egui::Slider::new(&mut shape, 0.001..=1.0)
                .text("kernel shape")
                .logarithmic(true),
        );
    }
    let new_kernel = choice.kernel(shape);
    if new_kernel != kernel {
        d.params.rbf = d.params.rbf.with_kernel(new_kernel);
    }
    let mut tail = d.params.rbf.tail();
    egui::ComboBox::from_label("tail")
        .selected_text(tail_name(tail))
        .show_ui(ui, |ui| {
            for t in [Tail::None, Tail::Constant, Tail::Affine] {
                ui.selectable_value(&mut tail, t, tail_name(t));
            }
        });
    if tail != d.params.rbf.tail() {
        d.params.rbf = d.params.rbf.with_tail(tail);
    }
    let mut validity = ValidityChoice::of(d.params.validity);
    let was = validity;
    egui::ComboBox::from_label("validity")
        .selected_text(validity.name())
        .show_ui(ui, |ui| {
            for v in ValidityChoice::ALL {
                ui.selectable_value(&mut validity, v, v.name());
            }
        });
    let mut value = validity_value(d.params.validity).unwrap_or(4.0);
    if validity != was {
        value = if validity == ValidityChoice::Support {
            12.0
        } else {
            4.0
        };
    }
    match validity {
        ValidityChoice::Support => {
            ui.add(egui::Slider::new(&mut value, 1.0..=100.0).text("max edge (px)"));
        }
        ValidityChoice::SupportRelative => {
            ui.add(egui::Slider::new(&mut value, 1.0..=32.0).text("max edge (steps)"));
        }
        ValidityChoice::ConvexHull | ValidityChoice::Validated | ValidityChoice::ValidatedCore => {}
    }
    d.params.validity = validity.mode(value);
    ui.checkbox(&mut d.images, "images (textured arm, export)");
    ui.horizontal(|ui| {
        let ctx = ui.ctx().clone();
        if ui.button("learn").clicked() {
            app.learn_draft(&ctx);
        }
        if app.job.is_some() && ui.button("cancel").clicked() {
            app.job = None;
        }
    });
    if let Some(job) = &app.job {
        ui.label(job.progress_line());
        ui.add(egui::ProgressBar::new(job.stage().fraction()));
    }
}

/// A slider for each parameter coordinate the plane's slice fixes, over the examples' range
/// of it.
fn slice_ui(ui: &mut egui::Ui, state: &mut ViewerState) -> Result<(), crate::ViewerError> {
    ui.label("the plane shows parameters 0 and 1 where the others are:");
    for k in 2..state.plane().dim() {
        let Some([lo, hi]) = state.plane().bounds(k) else {
            continue;
        };
        let mut value = state.slice()[k - 2];
        if ui
            .add(egui::Slider::new(&mut value, lo..=hi).text(format!("parameter {k}")))
            .changed()
        {
            state.set_slice(k, value)?;
        }
    }
    Ok(())
}

fn playback_ui(ui: &mut egui::Ui, app: &mut ViewerApp) {
    let p = &mut app.playback;
    let kinds = app
        .state
        .as_ref()
        .map_or(&PathKind::ALL[..], PathKind::available);
    if !kinds.contains(&p.kind) {
        p.kind = kinds[0];
    }
    egui::ComboBox::from_label("path")
        .selected_text(p.kind.name())
        .show_ui(ui, |ui| {
            for &k in kinds {
                ui.selectable_value(&mut p.kind, k, k.name());
            }
        });
    let mut speed = p.speed.max(1);
    ui.add(egui::Slider::new(&mut speed, 1..=20).text("points per frame"));
    p.speed = speed;
    ui.horizontal(|ui| {
        let label = if p.playing { "pause" } else { "play" };
        if ui.button(label).clicked() {
            p.playing = !p.playing;
        }
        if ui.button("rewind").clicked() {
            p.position = 0;
        }
        if !p.is_empty() {
            ui.label(format!("{} / {}", p.position, p.len()));
        }
    });
}

fn frame_info_ui(ui: &mut egui::Ui, state: &ViewerState) {
    let Some(f) = state.frame() else {
        ui.label("drag on the canvas (or use the arrow keys)");
        return;
    };
    let coordinates = |p: &[f64]| {
        p.iter()
            .map(|v| format!("{v:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if state.scene().is_some() {
        ui.label(format!("hand: ({:.1}, {:.1}) px", f.hand.x, f.hand.y));
    } else {
        ui.label(format!("query: ({})", coordinates(&f.query)));
    }
    ui.label(match f.synthesis.set {
        Some(s) => format!("set: {s}"),
        None => "set: none".to_owned(),
    });
    let units = if state.scene().is_some() {
        " px"
    } else {
        " (parameter units)"
    };
    // The answer's error bound, on the clamping line: in the contour's units (pixels for
    // armsim's arm and for contours traced from images).
    let bound = f
        .synthesis
        .bound
        .map_or_else(String::new, |b| format!("; error bound: {}", bound_text(b)));
    // An unclamped answer outside every region and margin: where the figure the set draws
    // there keeps what every example keeps.
    let clamping = if f.synthesis.clamped {
        format!("clamped by {:.2}{units}{bound}", f.synthesis.clamp_distance)
    } else if f
        .synthesis
        .set
        .is_some_and(|s| !state.model().covers(s, &f.synthesis.param_used))
    {
        format!("beyond the regions, the figure kept{bound}")
    } else {
        format!("not clamped{bound}")
    };
    ui.label(clamping).on_hover_text(
        "the error bound: how far the figure may be off the true one at the parameter \
         used (RMS over the contour's points), estimated from the set's own examples by \
         leaving each out",
    );
    if f.synthesis.clamped && state.scene().is_none() {
        ui.label(format!("to ({})", coordinates(&f.synthesis.param_used)));
    }
    let Some(score) = f.score else {
        ui.label("a figure of its own: no ground truth to judge it by");
        return;
    };
    let err = |valid: bool| {
        if valid {
            egui::Color32::GRAY
        } else {
            theme::INVALID_TEXT
        }
    };
    ui.colored_label(
        err(score.valid),
        format!("sets' arm error: {:.4} upper-arm", score.error),
    );
    ui.colored_label(
        err(score.global_error <= score.error.max(0.02)),
        format!("global RBF error: {:.4} upper-arm", score.global_error),
    );
    if f.truth.is_none() {
        ui.label("hand out of reach: no true arm");
    }
}

fn reason_name(r: TransitionReason) -> &'static str {
    match r {
        TransitionReason::Initial => "initial",
        TransitionReason::LeftRegion => "left region",
        TransitionReason::Clamped => "clamped",
        TransitionReason::Jump => "jump",
        _ => "other",
    }
}

/// The transition log, newest first, in a scroll area of its own.
fn transition_log_ui(ui: &mut egui::Ui, state: &ViewerState) {
    ui.label(format!(
        "transitions ({} logged)",
        state.transitions().len()
    ));
    egui::ScrollArea::vertical()
        .id_salt("transition log")
        .max_height(LOG_HEIGHT)
        .min_scrolled_height(LOG_HEIGHT)
        .auto_shrink([false, true])
        .show(ui, |ui| {
            for t in state.transitions().rev().take(LOG_SHOWN) {
                let from = t.from.map_or_else(|| "—".to_owned(), |f| f.to_string());
                ui.monospace(format!(
                    "{:>6}  {from:>3} → {:<3} {}",
                    t.frame,
                    t.to,
                    reason_name(t.reason)
                ));
            }
        });
}

/// An error bound for the panel: three decimals, or "< 0.001" below them (an answer at an
/// example).
fn bound_text(bound: f64) -> String {
    if bound < 0.001 {
        "< 0.001".to_owned()
    } else {
        format!("{bound:.3}")
    }
}
