//! `exsets-viewer`: learns the paper preset's example sets and opens the viewer window.
//!
//! Environment: `EXSETS_VIEWER_SAMPLES` (walk length, default 1500), `EXSETS_VIEWER_TIMING=1`
//! (log each UI pass's CPU time to stderr).

use std::process::ExitCode;
use std::time::Instant;

use armsim::Preset;
use exsets_core::LearnParams;
use exsets_viewer::{ViewerApp, ViewerState};

/// Walk length learned at start-up.
const DEFAULT_SAMPLES: usize = 1500;
/// The learning threshold ε, pixels.
const EPSILON: f64 = 1.0;
/// The walk's seed.
const SEED: u64 = 1;

fn main() -> ExitCode {
    let samples = match std::env::var("EXSETS_VIEWER_SAMPLES") {
        Ok(s) => match s.parse::<usize>() {
            Ok(n) => n,
            Err(e) => {
                eprintln!("exsets-viewer: EXSETS_VIEWER_SAMPLES={s:?}: {e}");
                return ExitCode::FAILURE;
            }
        },
        Err(_) => DEFAULT_SAMPLES,
    };
    let start = Instant::now();
    let state = match ViewerState::learn(Preset::Paper, LearnParams::new(EPSILON), samples, SEED) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("exsets-viewer: {e}");
            return ExitCode::FAILURE;
        }
    };
    eprintln!(
        "exsets-viewer: learned {} sets from {samples} examples in {:.2} s",
        state.learned().sets().len(),
        start.elapsed().as_secs_f64()
    );
    let mut app = ViewerApp::new(state);
    app.log_timing = std::env::var_os("EXSETS_VIEWER_TIMING").is_some_and(|v| v == "1");
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("exsets viewer")
            .with_inner_size([1100.0, 780.0]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    match eframe::run_native(
        "exsets viewer",
        options,
        Box::new(move |_cc| Ok(Box::new(app))),
    ) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("exsets-viewer: {e}");
            ExitCode::FAILURE
        }
    }
}
