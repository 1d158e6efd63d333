//! Opening an examples or model file as a [`ViewerState`], shown as armsim's arm when it is one.

use std::path::Path;

use armsim::{Preset, Scene};
use exsets_core::ExampleSeq;

use super::learn::Pictures;
use super::{ViewerState, hand_of};
use crate::config::LearnConfig;
use crate::error::ViewerError;
use crate::job::{Progress, Stage};
#[cfg(doc)]
use crate::plane::ParamPlane;

/// How far, in pixels, an opened file's examples may lie from armsim's arm (the contour from
/// the nearest valid arm, the hand from the parameter) for the file to be shown as that arm:
/// the reach metric's tolerance.
const ARM_TOLERANCE_PX: f64 = 1.5;

impl ViewerState {
    /// Opens an examples file (learned with `config`'s parameters) or a model file (its sets
    /// as saved), in the command line's formats (`exsets gen`, `exsets import` / `exsets fit`).
    /// The file's images, if any, make the textured figure when `config.images` is on.
    ///
    /// A file of armsim's arm (2-D hand positions, armsim's contour layout, and examples that
    /// are the arm at their hand positions, within 1.5 px) is shown over `config`'s scene, with
    /// the true arm and validity. Any other figure — other units, other contours, parameters
    /// of any dimension ≥ 2 — is shown on its [`ParamPlane`], beside the synthesized figure;
    /// above 2-D the plane is a slice through the other coordinates.
    ///
    /// # Errors
    /// [`ViewerError::File`] for a file that cannot be read or is not a valid examples or
    /// model file (the message names the field at fault), or whose parameters are 1-D; then
    /// as [`Self::build`].
    pub fn open(
        path: &Path,
        config: &LearnConfig,
        progress: &Progress,
    ) -> Result<Self, ViewerError> {
        progress.enter(Stage::Examples)?;
        // The viewer's error names the file; the reason says where in it and what is wrong.
        let file_error = |e: exsets_format::FormatError| ViewerError::File {
            reason: e.reason(),
            path: e.path,
        };
        let load = exsets_format::Load::new();
        let (seq, learned) = match exsets_format::sniff(path).map_err(file_error)? {
            exsets_format::FileKind::Model => {
                let file = load.model(path).map_err(file_error)?;
                (file.seq, Some(file.learned))
            }
            exsets_format::FileKind::Examples => {
                let file = load.examples(path).map_err(file_error)?;
                (file.seq, None)
            }
            other => {
                let opens = format!(
                    "the viewer opens {:?} and {:?} files",
                    exsets_format::EXAMPLES_FORMAT,
                    exsets_format::MODEL_FORMAT
                );
                return Err(ViewerError::File {
                    path: path.to_owned(),
                    reason: match other.format() {
                        Some(format) => format!("field `format` is {format:?}; {opens}"),
                        None => format!("not an exsets file (not a JSON object); {opens}"),
                    },
                });
            }
        };
        if seq.param_dim() < 2 {
            return Err(ViewerError::File {
                path: path.to_owned(),
                reason: format!(
                    "parameters are {}-dimensional; the viewer shows a plane of two \
                     parameters (and slices of more)",
                    seq.param_dim()
                ),
            });
        }
        let scene = arm_scene(config.preset, &seq);
        let file_name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let name = match &scene {
            Some(_) => format!("{file_name} ({})", config.preset.name()),
            None => file_name,
        };
        let images = if config.images && seq.image_size().is_some() {
            Pictures::Examples
        } else {
            Pictures::None
        };
        let mut config = config.clone();
        config.samples = seq.len();
        if let Some(l) = &learned {
            config.params = l.params().clone();
        }
        let mut state = Self::assemble(&config, name, scene, seq, learned, images, progress)?;
        state.file = Some(path.to_owned());
        Ok(state)
    }
}

/// armsim's scene of `preset` when `seq` is its arm: 2-D hand positions, the arm's contour
/// layout, and the first, middle and last examples within [`ARM_TOLERANCE_PX`] of the nearest
/// valid arm, whose hand is within as much of the example's parameter.
fn arm_scene(preset: Preset, seq: &ExampleSeq) -> Option<Scene> {
    if seq.param_dim() != 2 {
        return None;
    }
    let scene = preset.scene().with_contour_points(seq.shape_len()).ok()?;
    if seq.parts() != scene.layout().parts() {
        return None;
    }
    let examples = seq.examples();
    let is_arm = [0, examples.len() / 2, examples.len().saturating_sub(1)]
        .iter()
        .all(|&i| {
            let Some(e) = examples.get(i) else {
                return false;
            };
            scene.validity(&e.shape).is_ok_and(|v| {
                let hand = scene.arm().forward(&v.fitted).hand;
                v.rms_px <= ARM_TOLERANCE_PX
                    && hand_of(&e.param).is_some_and(|p| p.distance(hand) <= ARM_TOLERANCE_PX)
            })
        });
    is_arm.then_some(scene)
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;

    #[test]
    fn examples_and_model_files_open_and_bad_files_say_why() {
        let dir = tempfile::tempdir().unwrap();
        let config = LearnConfig {
            samples: 400,
            images: false,
            ..LearnConfig::default()
        };
        let built = ViewerState::build(&config, &Progress::default()).unwrap();
        let records = exsets_format::records_of(built.examples(), None);
        let examples = dir.path().join("ex.json");
        exsets_format::save_examples(&examples, &records, built.examples().parts()).unwrap();
        let model = dir.path().join("model.json");
        exsets_format::save_model(&model, &records, built.examples().parts(), built.learned())
            .unwrap();

        // An examples file learned with the same parameters is the built model again.
        let from_examples = ViewerState::open(&examples, &config, &Progress::default()).unwrap();
        let members = |v: &ViewerState| -> Vec<Vec<usize>> {
            v.learned()
                .sets()
                .iter()
                .map(|s| s.members().to_vec())
                .collect()
        };
        assert_eq!(members(&from_examples), members(&built));
        // A model file keeps its sets, whatever the panel's ε says.
        let mut other = config.clone();
        other.params.epsilon = 5.0;
        let mut from_model = ViewerState::open(&model, &other, &Progress::default()).unwrap();
        assert_eq!(members(&from_model), members(&built));
        assert_eq!(from_model.config().params.epsilon, config.params.epsilon);
        from_model.drag_to(DVec2::new(150.0, 150.0)).unwrap();

        let write = |name: &str, text: &str| {
            let p = dir.path().join(name);
            std::fs::write(&p, text).unwrap();
            p
        };
        let cases = [
            (dir.path().join("missing.json"), "cannot open"),
            (write("garbage.json", "{not json"), "not valid JSON"),
            (write("text.csv", "1,2\n"), "not an exsets file"),
            (
                write(
                    "queries.json",
                    r#"{"format": "exsets-queries", "version": 1}"#,
                ),
                "the viewer opens",
            ),
            (
                write(
                    "one.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [0], "shape": [[0, 0], [1, 0], [1, 1]]},
                        {"param": [1], "shape": [[0, 0], [2, 0], [1, 1]]}]}"#,
                ),
                "1-dimensional",
            ),
            (
                write(
                    "nan.json",
                    r#"{"format": "exsets-examples", "version": 1, "examples": [
                        {"param": [0, "x"], "shape": [[0, 0], [1, 0], [1, 1]]}]}"#,
                ),
                "examples[0]",
            ),
        ];
        for (path, expected) in cases {
            let err = ViewerState::open(&path, &config, &Progress::default()).unwrap_err();
            assert!(matches!(err, ViewerError::File { .. }), "{path:?}: {err:?}");
            let msg = err.to_string();
            assert!(msg.contains(expected), "{path:?}: {msg}");
            let name = path.display().to_string();
            assert!(msg.starts_with(&name), "{msg}");
            assert_eq!(msg.matches(&name).count(), 1, "the path said once: {msg}");
        }
    }

    #[test]
    fn an_arm_file_in_other_units_is_a_figure_of_its_own() {
        // armsim's arm, its hand positions in centimetres (0.5 cm per pixel, y up): the arm's
        // contours, but parameters that are not its hand in pixels.
        let config = LearnConfig {
            samples: 300,
            images: false,
            ..LearnConfig::default()
        };
        let built = ViewerState::build(&config, &Progress::default()).unwrap();
        let cm: Vec<exsets_core::Example> = built
            .examples()
            .examples()
            .iter()
            .map(|e| {
                let param = vec![e.param[0] * 0.5, (256.0 - e.param[1]) * 0.5];
                exsets_core::Example::new(param, e.shape.clone())
            })
            .collect();
        let cm = ExampleSeq::new(cm)
            .and_then(|s| s.with_parts(built.examples().parts().to_vec()))
            .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let save = |name: &str, seq: &ExampleSeq| {
            let path = dir.path().join(name);
            let records = exsets_format::records_of(seq, None);
            exsets_format::save_examples(&path, &records, seq.parts()).unwrap();
            ViewerState::open(&path, &config, &Progress::default()).unwrap()
        };
        let px = save("px.json", built.examples());
        assert!(px.scene().is_some());
        assert_eq!(px.name(), "px.json (paper)");
        let cm = save("cm.json", &cm);
        assert!(cm.scene().is_none());
        assert_eq!(cm.learned().sets().len(), px.learned().sets().len());
    }
}
