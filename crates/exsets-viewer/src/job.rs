//! [`LearnJob`]: learning a [`ViewerState`] on a background thread, with its progress.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::state::ViewerState;

/// Where a learning job is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// Walking the arm to collect examples (or reading them from a file).
    Examples,
    /// Learning the example sets.
    Sets,
    /// Fitting the sets' networks and the single global one.
    Networks,
    /// Rendering the centres' images and warping them to the canonical frame.
    Textures,
    /// Finished (successfully or not).
    Done,
}

impl Stage {
    const ALL: [Self; 5] = [
        Self::Examples,
        Self::Sets,
        Self::Networks,
        Self::Textures,
        Self::Done,
    ];

    /// What the stage does, for the progress line.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            Self::Examples => "collecting examples",
            Self::Sets => "learning example sets",
            Self::Networks => "fitting networks",
            Self::Textures => "building textures",
            Self::Done => "done",
        }
    }

    /// The stage's position in the job, from 0 (first) to 1 (done).
    #[must_use]
    pub fn fraction(self) -> f32 {
        let i = Self::ALL
            .iter()
            .position(|&s| s == self)
            .unwrap_or_default();
        i as f32 / (Self::ALL.len() - 1) as f32
    }
}

/// Progress shared between a job's thread and whoever watches it; also carries cancellation,
/// and wakes the watcher (if it gave a waker) whenever the stage changes.
#[derive(Default)]
pub struct Progress {
    stage: AtomicU8,
    cancelled: AtomicBool,
    waker: Option<Box<dyn Fn() + Send + Sync>>,
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Progress")
            .field("stage", &self.stage())
            .field("cancelled", &self.cancelled.load(Ordering::Relaxed))
            .field("waker", &self.waker.is_some())
            .finish()
    }
}

impl Progress {
    /// Progress that calls `wake` after every change of stage (on the job's thread).
    #[must_use]
    pub fn with_waker(wake: impl Fn() + Send + Sync + 'static) -> Self {
        Self {
            waker: Some(Box::new(wake)),
            ..Self::default()
        }
    }

    /// Marks the start of `stage`.
    ///
    /// # Errors
    /// [`ViewerError::Cancelled`] when the job was cancelled: the caller stops there.
    pub fn enter(&self, stage: Stage) -> Result<(), ViewerError> {
        if self.cancelled.load(Ordering::Relaxed) {
            return Err(ViewerError::Cancelled);
        }
        self.set(stage);
        Ok(())
    }

    fn set(&self, stage: Stage) {
        let i = Stage::ALL
            .iter()
            .position(|&s| s == stage)
            .unwrap_or_default();
        // Five stages fit a u8.
        self.stage.store(i as u8, Ordering::Relaxed);
        if let Some(wake) = &self.waker {
            wake();
        }
    }

    /// The current stage.
    #[must_use]
    pub fn stage(&self) -> Stage {
        let i = usize::from(self.stage.load(Ordering::Relaxed));
        Stage::ALL.get(i).copied().unwrap_or(Stage::Done)
    }

    /// Asks the job to stop at its next stage.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Relaxed);
    }
}

/// What a job builds its state from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A built-in scene, walked and learned.
    Builtin(LearnConfig),
    /// An examples file (learned with the configuration's parameters) or a model file, over
    /// the configuration's scene ([`ViewerState::open`]).
    File(PathBuf, LearnConfig),
}

impl Source {
    /// The configuration (for a file: its scene and parameters).
    #[must_use]
    pub fn config(&self) -> &LearnConfig {
        match self {
            Self::Builtin(c) | Self::File(_, c) => c,
        }
    }
}

/// A [`ViewerState`] being learned on its own thread. Dropping the job cancels it.
#[derive(Debug)]
pub struct LearnJob {
    source: Source,
    progress: Arc<Progress>,
    result: mpsc::Receiver<Result<ViewerState, ViewerError>>,
    started: Instant,
}

impl LearnJob {
    /// Starts learning from `source`; `wake` runs on the job's thread at every change of stage
    /// and once the result is ready (the window asks for a repaint there, so the progress line
    /// moves and the result is picked up at once).
    #[must_use]
    pub fn spawn(source: Source, wake: impl Fn() + Send + Sync + 'static) -> Self {
        let progress = Arc::new(Progress::with_waker(wake));
        let (tx, result) = mpsc::channel();
        let job_source = source.clone();
        let job_progress = Arc::clone(&progress);
        std::thread::spawn(move || {
            let state = match &job_source {
                Source::Builtin(config) => ViewerState::build(config, &job_progress),
                Source::File(path, config) => ViewerState::open(path, config, &job_progress),
            };
            // The receiver is gone when the job was dropped: nobody wants the state.
            let _ = tx.send(state);
            // After the send, so that the wake finds the result.
            job_progress.set(Stage::Done);
        });
        Self {
            source,
            progress,
            result,
            started: Instant::now(),
        }
    }

    /// The finished state (or error), once; `None` while the job runs.
    pub fn poll(&mut self) -> Option<Result<ViewerState, ViewerError>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(Err(ViewerError::JobFailed)),
        }
    }

    /// Blocks until the job finishes.
    ///
    /// # Errors
    /// The job's error, or [`ViewerError::JobFailed`] when its thread died.
    pub fn wait(self) -> Result<ViewerState, ViewerError> {
        self.result.recv().unwrap_or(Err(ViewerError::JobFailed))
    }

    /// What the job learns from.
    #[must_use]
    pub fn source(&self) -> &Source {
        &self.source
    }

    /// The job's current stage.
    #[must_use]
    pub fn stage(&self) -> Stage {
        self.progress.stage()
    }

    /// Time since the job started.
    #[must_use]
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// What the window shows of the job: its stage and time so far.
    #[must_use]
    pub fn progress_line(&self) -> String {
        format!(
            "{} ({:.1} s)",
            self.stage().describe(),
            self.elapsed().as_secs_f64()
        )
    }
}

impl Drop for LearnJob {
    fn drop(&mut self) {
        self.progress.cancel();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_job_learns_in_the_background_and_reports_its_stage() {
        let config = LearnConfig {
            samples: 300,
            images: false,
            ..LearnConfig::default()
        };
        let (tx, rx) = mpsc::channel();
        let mut job = LearnJob::spawn(Source::Builtin(config), move || {
            let _ = tx.send(());
        });
        // A wake for each stage (no textures without images), the last once the result is
        // there.
        for _ in 0..4 {
            rx.recv().unwrap();
        }
        let state = job
            .poll()
            .expect("the result is ready at the last wake")
            .unwrap();
        assert!(rx.try_recv().is_err(), "one wake a stage");
        assert!(
            job.progress_line().starts_with("done ("),
            "{}",
            job.progress_line()
        );
        assert!(!state.learned().sets().is_empty());
        assert!(state.images().is_none());
    }

    #[test]
    fn errors_and_cancellation_come_back_as_errors() {
        let mut bad = LearnConfig::default();
        bad.params.epsilon = f64::NAN;
        let job = LearnJob::spawn(Source::Builtin(bad), || {});
        assert!(matches!(job.wait(), Err(ViewerError::Learn(_))));

        let progress = Progress::default();
        progress.enter(Stage::Sets).unwrap();
        assert_eq!(progress.stage(), Stage::Sets);
        progress.cancel();
        assert_eq!(progress.enter(Stage::Networks), Err(ViewerError::Cancelled));
        assert!((Stage::Done.fraction() - 1.0).abs() < 1e-6);
        assert_eq!(Stage::Examples.fraction(), 0.0);
    }
}
