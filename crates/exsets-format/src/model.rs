//! Model files: an examples file's records plus the learned sets, rebuilt into a
//! [`SetModel`] on load.

use std::path::Path;

use exsets_core::{ExampleSeq, LearnedSets, SetModel};
use serde::Serialize;

use crate::MODEL_FORMAT;
use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::examples::{ExampleRecord, parts_header};
use crate::images::ImageFiles;
use crate::write::{check_readable_size, json_to_vec, write_atomic};

type Result<T, E = FormatError> = std::result::Result<T, E>;

#[derive(Serialize)]
struct ModelFileOut<'a> {
    format: &'a str,
    version: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    parts: Option<&'a [usize]>,
    examples: &'a [ExampleRecord],
    learned: &'a LearnedSets,
}

/// A loaded model file ([`crate::Load::model`]): its examples, the learned sets, and the
/// query-time model.
pub struct ModelFile {
    /// The validated examples.
    pub seq: ExampleSeq,
    /// The learned sets.
    pub learned: LearnedSets,
    /// The query-time model rebuilt from them.
    pub model: SetModel,
    /// The examples' images, checked; with [`crate::Load::defer_images`], the seq carries
    /// none and [`ImageFiles::load`] decodes the ones asked for (an image model's textured
    /// examples, with `exsets_core::ImageModel::from_set_model_with_images`).
    pub images: ImageFiles,
}

/// The bytes [`save_model`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn model_to_vec(
    records: &[ExampleRecord],
    parts: &[usize],
    learned: &LearnedSets,
) -> Result<Vec<u8>, serde_json::Error> {
    let (version, parts) = parts_header(parts);
    json_to_vec(&ModelFileOut {
        format: MODEL_FORMAT,
        version,
        parts,
        examples: records,
        learned,
    })
}

/// Saves a model file, with `parts` as for [`crate::save_examples`].
///
/// # Errors
/// As [`write_atomic`].
pub fn save_model(
    path: &Path,
    records: &[ExampleRecord],
    parts: &[usize],
    learned: &LearnedSets,
) -> Result<()> {
    let bytes = model_to_vec(records, parts, learned)
        .map_err(|e| FormatError::file(path, Kind::Serialize(e)))?;
    check_readable_size(path, &bytes)?;
    write_atomic(path, |w| w.write_all(&bytes))
}
