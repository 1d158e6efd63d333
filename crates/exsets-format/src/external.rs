//! External contours files (`exsets-external`): contours synthesized by another program for
//! the bench's exported queries, one shape per query and method.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::read_json_text;
use crate::synthesis::check_header;
use crate::write::{json_to_vec, write_atomic};
use crate::{EXTERNAL_FORMAT, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// One method of an external file: its name, its contours (one per exported query) and the
/// time it took to fit, if it says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExternalMethod {
    /// The method's name, as the bench's table shows it.
    pub name: String,
    /// Per query, the contour, `[x, y]` points.
    pub shapes: Vec<Vec<[f64; 2]>>,
    /// Seconds it took to fit, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit_time_s: Option<f64>,
}

#[derive(Serialize)]
struct ExternalOut<'a> {
    format: &'a str,
    version: u64,
    methods: &'a [ExternalMethod],
}

#[derive(Deserialize)]
struct ExternalIn {
    #[serde(default)]
    format: Option<String>,
    #[serde(default)]
    version: Option<u64>,
    #[serde(default)]
    methods: Option<Vec<ExternalMethod>>,
}

/// Loads an external file: `{"format": "exsets-external", "version": 1, "methods": [{"name":
/// .., "shapes": [[[x, y], ..], ..], "fit_time_s": ..}]}`.
///
/// # Errors
/// As [`crate::read_text`]; invalid JSON, a wrong `format` or `version`.
pub fn load_external(path: &Path) -> Result<Vec<ExternalMethod>> {
    external_from_str(path, &read_json_text(path)?)
}

/// Parses the text of an external file; `path` names it in messages.
///
/// # Errors
/// As [`load_external`], less the reading.
pub fn external_from_str(path: &Path, text: &str) -> Result<Vec<ExternalMethod>> {
    let file: ExternalIn =
        serde_json::from_str(text).map_err(|e| FormatError::file(path, Kind::Json(e)))?;
    check_header(path, file.format, file.version, EXTERNAL_FORMAT)?;
    file.methods
        .ok_or_else(|| FormatError::field(path, "methods", Kind::NotAnArray))
}

/// The bytes [`save_external`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn external_to_vec(methods: &[ExternalMethod]) -> Result<Vec<u8>, serde_json::Error> {
    json_to_vec(&ExternalOut {
        format: EXTERNAL_FORMAT,
        version: VERSION,
        methods,
    })
}

/// Saves an external file.
///
/// # Errors
/// As [`crate::write_atomic`].
pub fn save_external(path: &Path, methods: &[ExternalMethod]) -> Result<()> {
    let bytes =
        external_to_vec(methods).map_err(|e| FormatError::file(path, Kind::Serialize(e)))?;
    write_atomic(path, |w| w.write_all(&bytes))
}
