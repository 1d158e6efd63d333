//! [`ViewerApp`]: the window. State is plain data ([`ViewerState`], [`ViewOptions`],
//! [`Playback`], the draft [`LearnConfig`]); drawing is the `*_ui` functions below, in `view`
//! (the arm view) and in `panel` (the side panel); colours are in `theme`.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use egui::Key;
use glam::DVec2;

use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::job::{LearnJob, Source};
use crate::panel::{foot_ui, side_panel_ui};
use crate::playback::Playback;
use crate::state::ViewerState;
use crate::view::{arm_view_ui, figure_pane_ui, plane_view_ui};

/// Transitions listed in the side panel, newest first.
pub const LOG_SHOWN: usize = 20;

/// How often the window repaints while a learning job runs, for the progress line's clock
/// (the job wakes it at each stage and when it is done). Seldom: with a software renderer a
/// repaint of the whole window takes CPU time from the job.
const JOB_REPAINT: Duration = Duration::from_millis(500);

/// What the arm view draws besides the sets' arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewOptions {
    /// Draw the sets' figure textured (the blended example images warped on the GPU) when the
    /// model has images; otherwise filled flat.
    pub show_texture: bool,
    /// Outline the single global RBF network's arm.
    pub show_global: bool,
    /// Outline the true arm at the dragged hand position (armsim's arm only).
    pub show_truth: bool,
    /// Draw lines between adjacent sets' median parameters.
    pub show_adjacency: bool,
    /// Draw every set's valid region faintly (the active one is always drawn).
    pub show_regions: bool,
    /// Colour the plane by the sets' error bound ([`crate::BoundMap`]).
    pub show_bound: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            show_texture: true,
            show_global: true,
            show_truth: true,
            show_adjacency: false,
            show_regions: true,
            show_bound: false,
        }
    }
}

/// A part's blended texture as egui uploads it (premultiplied RGBA, as blended), for
/// [`crate::figure_meshes`].
#[must_use]
pub fn texture_image(part: &crate::PartTexture) -> egui::ColorImage {
    let (w, h) = part.image.dimensions();
    egui::ColorImage::from_rgba_premultiplied(
        [w as usize, h as usize],
        part.image.pixels().as_flattened(),
    )
}

/// The viewer window: the state (once learned), a learning job, the panel's draft settings,
/// playback, the last error and the frame timing.
pub struct ViewerApp {
    /// What is shown; `None` until the first model is learned.
    pub state: Option<ViewerState>,
    /// The learning job running in the background, if any. While it runs the current state
    /// stays interactive; when it finishes its state replaces the current one.
    pub job: Option<LearnJob>,
    /// What the next "learn" uses (edited in the side panel).
    pub draft: LearnConfig,
    /// How it is shown.
    pub options: ViewOptions,
    /// Playing a hand path.
    pub playback: Playback,
    /// Where "export PNG" writes (edited in the side panel).
    pub export_path: String,
    /// The examples or model file "open" reads (edited in the side panel; a file dropped on
    /// the window is opened at once).
    pub open_path: String,
    /// The last error (shown in the side panel until the next good update).
    pub last_error: Option<String>,
    /// The last success message (an export, a finished learning job).
    pub last_status: Option<String>,
    /// CPU time of the last UI pass (state update and drawing).
    pub last_ui_time: Duration,
    /// Log each pass's UI time to stderr (`--timing` in the binary).
    pub log_timing: bool,
    /// Show the last pass's UI time in the side panel (off for reproducible snapshots).
    pub show_ui_time: bool,
    /// A job to start on the first pass (it needs the context to wake the window).
    pending: Option<Source>,
    /// The uploaded part textures and the frame serial they show.
    textures: Option<(Vec<egui::TextureHandle>, u64)>,
}

impl ViewerApp {
    /// A window over a learned `state`, with the default options.
    #[must_use]
    pub fn new(state: ViewerState) -> Self {
        let mut app = Self::empty(state.config().clone());
        app.state = Some(state);
        app
    }

    /// A window that starts by learning from `source` in the background (a progress line
    /// shows meanwhile).
    #[must_use]
    pub fn learning(source: Source) -> Self {
        let mut app = Self::empty(source.config().clone());
        app.pending = Some(source);
        app
    }

    fn empty(draft: LearnConfig) -> Self {
        Self {
            state: None,
            job: None,
            draft,
            options: ViewOptions::default(),
            playback: Playback::default(),
            export_path: "exsets-frame.png".to_owned(),
            open_path: String::new(),
            last_error: None,
            last_status: None,
            last_ui_time: Duration::ZERO,
            log_timing: false,
            show_ui_time: true,
            pending: None,
            textures: None,
        }
    }

    /// Starts learning from `source` in the background; a job already running is cancelled.
    pub fn start_learning(&mut self, ctx: &egui::Context, source: Source) {
        let ctx = ctx.clone();
        self.job = Some(LearnJob::spawn(source, move || ctx.request_repaint()));
    }

    /// Learns the panel's draft settings in the background.
    pub fn learn_draft(&mut self, ctx: &egui::Context) {
        self.start_learning(ctx, Source::Builtin(self.draft.clone()));
    }

    /// Opens [`Self::open_path`] (an examples or model file) in the background, over the
    /// draft's scene and with its learning parameters.
    pub fn open_file(&mut self, ctx: &egui::Context) {
        let path = PathBuf::from(self.open_path.trim());
        self.start_learning(ctx, Source::File(path, self.draft.clone()));
    }

    /// Writes the current frame as PNG to [`Self::export_path`].
    pub fn export(&mut self) {
        let path = PathBuf::from(self.export_path.trim());
        let result = match &self.state {
            Some(state) => state.export_png(&path),
            None => Err(ViewerError::NoFrame),
        };
        match result {
            Ok(()) => {
                self.last_error = None;
                self.last_status = Some(format!("exported {}", path.display()));
            }
            Err(e) => self.last_error = Some(e.to_string()),
        }
    }

    /// One UI pass: a finished job, the side panel, the arm view, playback and the keyboard.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let start = Instant::now();
        let ctx = ui.ctx().clone();
        if let Some(source) = self.pending.take() {
            self.start_learning(&ctx, source);
        }
        self.finish_job();
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_path_buf()));
        if let Some(path) = dropped {
            self.open_path = path.display().to_string();
            self.open_file(&ctx);
        }
        egui::Panel::right("exsets_side_panel")
            .resizable(false)
            .exact_size(310.0)
            .show(ui, |ui| {
                // The readout and the log keep the panel's foot; the settings above scroll.
                egui::Panel::bottom("exsets_side_panel_foot")
                    .resizable(false)
                    .show(ui, |ui| foot_ui(ui, self));
                egui::ScrollArea::vertical().show(ui, |ui| side_panel_ui(ui, self));
            });
        let mut request = None;
        let textures = if self.options.show_texture {
            self.upload_textures(&ctx)
        } else {
            None
        };
        egui::CentralPanel::default().show(ui, |ui| match &self.state {
            Some(state) => {
                let textures = textures.as_deref();
                request = match state.scene() {
                    Some(scene) => arm_view_ui(ui, state, scene, self.options, textures),
                    None => {
                        // The plane and, beside it, the figure: the plane takes three
                        // fifths of the width, the figure the rest, both square.
                        let room =
                            ui.available_size() - egui::vec2(ui.spacing().item_spacing.x, 0.0);
                        let plane = (room.x * 0.6).min(room.y).max(64.0);
                        let figure = (room.x - plane).min(room.y).max(64.0);
                        ui.horizontal_top(|ui| {
                            let request =
                                plane_view_ui(ui, state, self.options, egui::Vec2::splat(plane));
                            let size = egui::Vec2::splat(figure);
                            figure_pane_ui(ui, state, self.options, textures, size);
                            request
                        })
                        .inner
                    }
                };
            }
            None => learning_placeholder_ui(ui, self.job.as_ref()),
        });
        let moved = self.update_state(ui, request);
        if moved || self.playback.playing {
            // This pass drew the previous frame; draw the new one at once (and keep the
            // playback moving).
            ctx.request_repaint();
        } else if self.job.is_some() {
            // The progress line's clock only needs to tick: repainting at the display's rate
            // would take a core from the job.
            ctx.request_repaint_after(JOB_REPAINT);
        }
        self.last_ui_time = start.elapsed();
        if self.log_timing {
            eprintln!(
                "exsets-viewer: ui {:.3} ms{}",
                self.last_ui_time.as_secs_f64() * 1e3,
                if moved { " (moved)" } else { "" }
            );
        }
    }

    /// Takes a finished job's state (or error).
    fn finish_job(&mut self) {
        let Some(result) = self.job.as_mut().and_then(LearnJob::poll) else {
            return;
        };
        let elapsed = self.job.take().map(|j| j.elapsed()).unwrap_or_default();
        match result {
            Ok(mut state) => {
                // Keep the query where it was, answered by the new model, when it means the
                // same there (the same kind of figure and dimension, inside the new plane);
                // otherwise start at the first example.
                let kept = self
                    .state
                    .as_ref()
                    .and_then(|old| Some((old.frame()?.query.clone(), old.scene().is_some())))
                    .filter(|(q, arm)| {
                        *arm == state.scene().is_some()
                            && q.len() == state.plane().dim()
                            && (*arm || state.plane().shows(DVec2::new(q[0], q[1])))
                    })
                    .map(|(q, _)| q);
                let start =
                    kept.or_else(|| state.examples().examples().first().map(|e| e.param.clone()));
                if let Some(query) = start {
                    self.last_error = state.go_to(&query).err().map(|e| e.to_string());
                }
                self.last_status = Some(format!(
                    "learned {} sets from {} examples in {:.2} s",
                    state.learned().sets().len(),
                    state.examples().len(),
                    elapsed.as_secs_f64()
                ));
                if self.log_timing
                    && let Some(status) = &self.last_status
                {
                    eprintln!("exsets-viewer: {status}");
                }
                self.playback.forget_path();
                self.textures = None;
                // The panel shows what this model was learned with: an opened model's own
                // settings, not the ones it was opened with.
                self.draft = state.config().clone();
                self.state = Some(state);
            }
            Err(e) => self.last_error = Some(e.to_string()),
        }
    }

    /// Applies this pass's input (a drag, the arrow keys, playback) to the state; whether the
    /// hand moved.
    fn update_state(&mut self, ui: &egui::Ui, request: Option<DVec2>) -> bool {
        let Some(state) = self.state.as_mut() else {
            return false;
        };
        // A held button that did not move asks for nothing (no busy repaint while holding).
        let request = request.filter(|&h| state.frame().map(|f| f.hand) != Some(h));
        let nudge = keyboard_nudge(ui);
        if request.is_some() || nudge != DVec2::ZERO {
            // The user takes the hand.
            self.playback.playing = false;
        }
        let played = if self.playback.playing {
            self.playback.advance(state)
        } else {
            None
        };
        let result = match (request, played) {
            (Some(hand), _) => Some(state.drag_to(hand)),
            (None, Some(param)) => Some(state.go_to(&param)),
            (None, None) => (nudge != DVec2::ZERO).then(|| state.nudge(nudge)),
        };
        let moved = result.is_some();
        if let Some(r) = result {
            self.last_error = r.err().map(|e| e.to_string());
        }
        moved
    }

    /// Uploads the current frame's blended textures, one per part (once per frame); the
    /// textures to draw, in draw order.
    fn upload_textures(&mut self, ctx: &egui::Context) -> Option<Vec<egui::TextureId>> {
        let state = self.state.as_ref()?;
        let frame = state.frame()?;
        let texture = frame.texture.as_ref()?;
        if let Some((handles, serial)) = &self.textures
            && *serial == frame.serial
            && handles.len() == texture.parts.len()
        {
            return Some(handles.iter().map(egui::TextureHandle::id).collect());
        }
        let options = egui::TextureOptions::LINEAR;
        let mut handles = match self.textures.take() {
            Some((handles, _)) if handles.len() == texture.parts.len() => handles,
            _ => Vec::new(),
        };
        for (k, part) in texture.parts.iter().enumerate() {
            let image = texture_image(part);
            match handles.get_mut(k) {
                Some(handle) => handle.set(image, options),
                None => handles.push(ctx.load_texture(
                    format!("exsets-arm-texture-{k}"),
                    image,
                    options,
                )),
            }
        }
        let ids = handles.iter().map(egui::TextureHandle::id).collect();
        self.textures = Some((handles, frame.serial));
        Some(ids)
    }
}

impl std::fmt::Debug for ViewerApp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ViewerApp")
            .field("state", &self.state)
            .field("job", &self.job)
            .field("draft", &self.draft)
            .field("options", &self.options)
            .field("playback", &self.playback)
            .field("last_error", &self.last_error)
            .field("last_ui_time", &self.last_ui_time)
            .finish_non_exhaustive()
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }
}

/// The arrow keys' nudge this pass, 1 px per press (repeats included).
fn keyboard_nudge(ui: &egui::Ui) -> DVec2 {
    ui.input(|i| {
        let mut d = DVec2::ZERO;
        for (key, step) in [
            (Key::ArrowLeft, DVec2::NEG_X),
            (Key::ArrowRight, DVec2::X),
            (Key::ArrowUp, DVec2::NEG_Y),
            (Key::ArrowDown, DVec2::Y),
        ] {
            let presses = i
                .events
                .iter()
                .filter(
                    |e| matches!(e, egui::Event::Key { key: k, pressed: true, .. } if *k == key),
                )
                .count();
            d += step * presses as f64;
        }
        d
    })
}

/// The central panel before the first model exists.
fn learning_placeholder_ui(ui: &mut egui::Ui, job: Option<&LearnJob>) {
    ui.centered_and_justified(|ui| match job {
        Some(job) => {
            ui.vertical_centered(|ui| {
                ui.add_space(ui.available_height() / 2.0 - 40.0);
                ui.label(job.progress_line());
                ui.add(egui::ProgressBar::new(job.stage().fraction()).desired_width(240.0));
            });
        }
        None => {
            ui.label("no model: choose settings in the side panel and press \"learn\"");
        }
    });
}
