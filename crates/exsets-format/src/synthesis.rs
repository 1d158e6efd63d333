//! Synthesis output files (`exsets-synthesis`): the answers to queries, written as they are
//! made, and read back.

use std::cell::RefCell;
use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::read_json_text;
use crate::write::Outputs;
use crate::{SYNTHESIS_FORMAT, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// One answered query in a synthesis file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SynthesisRecord {
    /// The query.
    pub query: Vec<f64>,
    /// The synthesized contour, `[x, y]` points.
    pub shape: Vec<[f64; 2]>,
    /// The set that answered, if any.
    pub set: Option<usize>,
    /// The parameter answered: the query, or where it was clamped to.
    pub param_used: Vec<f64>,
    /// Whether the query was clamped.
    pub clamped: bool,
    /// How far it was clamped, in the parameter's units.
    pub clamp_distance: f64,
    /// Whether, outside its set's region, a network on the examples nearest the query answered
    /// rather than the set's own (`exsets_core::Synthesis::from_nearest`). Absent in files
    /// written before it: `false`.
    #[serde(default)]
    pub from_nearest: bool,
    /// How far `shape` may be off the figure at `param_used`, in the contour's units.
    pub bound: Option<f64>,
    /// With `--images`: the examples whose textures were blended, and their weights.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub textures: Vec<TextureWeight>,
}

/// One texture of a synthesized image: its example and its cardinal weight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TextureWeight {
    /// The example whose image was blended.
    pub example: usize,
    /// Its weight.
    pub weight: f64,
}

#[derive(Serialize)]
#[serde(bound = "")]
struct SynthOut<'a, E> {
    format: &'a str,
    version: u64,
    results: Answers<'a, E>,
}

/// Makes the record of query `i`.
type Answer<'a, E> = dyn FnMut(usize) -> Result<SynthesisRecord, E> + 'a;

/// The results, each made when it is written: `answer(i)` for every query `i`. The first
/// error stops the writing and is kept in `failure`.
struct Answers<'a, E> {
    count: usize,
    answer: RefCell<&'a mut Answer<'a, E>>,
    failure: &'a RefCell<Option<E>>,
}

impl<E> Serialize for Answers<'_, E> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error as _, SerializeSeq as _};
        let mut seq = s.serialize_seq(Some(self.count))?;
        let mut answer = self.answer.borrow_mut();
        for i in 0..self.count {
            match answer(i) {
                Ok(record) => seq.serialize_element(&record)?,
                Err(e) => {
                    *self.failure.borrow_mut() = Some(e);
                    return Err(S::Error::custom(format_args!("result {i} failed")));
                }
            }
        }
        seq.end()
    }
}

/// Writes the synthesis document of `count` results, `answer(i)` making result `i` as it is
/// written, with `write` (given the document to serialize); an error of `answer` stops the
/// writing and is the one returned.
fn write_with<E, W>(
    count: usize,
    mut answer: impl FnMut(usize) -> Result<SynthesisRecord, E>,
    write: impl FnOnce(&SynthOut<'_, E>) -> Result<(), W>,
) -> Result<(), E>
where
    E: From<W>,
{
    let failure = RefCell::new(None);
    let doc = SynthOut {
        format: SYNTHESIS_FORMAT,
        version: VERSION,
        results: Answers {
            count,
            answer: RefCell::new(&mut answer),
            failure: &failure,
        },
    };
    let written = write(&doc);
    // A result that failed stopped the writing: its error is the one to report.
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    written.map_err(E::from)
}

/// Stages a synthesis file of `count` results at `path` in `outputs` (compact JSON, put in
/// place by [`Outputs::commit`]), `answer(i)` making result `i` as it is written: no list of
/// the results is kept.
///
/// # Errors
/// The first error of `answer`, which stops the writing; else as [`Outputs::write`].
pub fn save_synthesis<E: From<FormatError>>(
    outputs: &mut Outputs,
    path: &Path,
    count: usize,
    answer: impl FnMut(usize) -> Result<SynthesisRecord, E>,
) -> Result<(), E> {
    write_with(count, answer, |doc| outputs.save_value(path, doc))
}

/// Writes a synthesis document of `count` results to `w` as indented JSON and a newline (for
/// a terminal or a pipe), `answer(i)` making result `i` as it is written; `w` is flushed.
///
/// # Errors
/// The first error of `answer`, which stops the writing short; else an I/O error of `w`.
pub fn write_synthesis_pretty<E: From<std::io::Error>>(
    w: &mut dyn Write,
    count: usize,
    answer: impl FnMut(usize) -> Result<SynthesisRecord, E>,
) -> Result<(), E> {
    write_with(count, answer, |doc| {
        serde_json::to_writer_pretty(&mut *w, doc)?;
        w.write_all(b"\n")?;
        w.flush()
    })
}

/// The content of a synthesis file.
#[derive(Deserialize)]
struct SynthIn {
    #[serde(default)]
    format: Option<String>,
    #[serde(default)]
    version: Option<u64>,
    #[serde(default)]
    results: Option<Vec<SynthesisRecord>>,
}

/// Loads a synthesis file: `{"format": "exsets-synthesis", "version": 1, "results": [..]}`.
///
/// # Errors
/// As [`crate::read_text`]; invalid JSON, a wrong `format` or `version`.
pub fn load_synthesis(path: &Path) -> Result<Vec<SynthesisRecord>> {
    synthesis_from_str(path, &read_json_text(path)?)
}

/// Parses the text of a synthesis file; `path` names it in messages.
///
/// # Errors
/// As [`load_synthesis`], less the reading.
pub fn synthesis_from_str(path: &Path, text: &str) -> Result<Vec<SynthesisRecord>> {
    let file: SynthIn =
        serde_json::from_str(text).map_err(|e| FormatError::file(path, Kind::Json(e)))?;
    check_header(path, file.format, file.version, SYNTHESIS_FORMAT)?;
    file.results
        .ok_or_else(|| FormatError::field(path, "results", Kind::NotAnArray))
}

/// Checks the `format` and `version` of a file read whole by serde, of version [`VERSION`].
pub(crate) fn check_header(
    path: &Path,
    format: Option<String>,
    version: Option<u64>,
    expected: &'static str,
) -> Result<()> {
    let Some(found) = format else {
        return Err(FormatError::field(path, "format", Kind::NotAString));
    };
    let Some(version) = version else {
        return Err(FormatError::field(path, "version", Kind::NotAnInteger));
    };
    if found != expected {
        return Err(FormatError::field(
            path,
            "format",
            Kind::WrongFormat { found, expected },
        ));
    }
    if version != VERSION {
        let (found, newest) = (version, VERSION);
        return Err(FormatError::field(
            path,
            "version",
            Kind::Version { found, newest },
        ));
    }
    Ok(())
}
