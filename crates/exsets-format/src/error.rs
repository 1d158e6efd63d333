//! [`FormatError`]: what is wrong with a file, and where.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

use exsets_core::{DataError, SelectError};

/// A file that cannot be read, parsed, checked or written: the file, the field and the index
/// at fault, and what is wrong.
///
/// Its message names all of them, e.g. `ex.json: examples[3].param has 0 components, expected
/// 1..=1024`; [`Self::reason`] is the same without the file. The message includes the text of
/// any error it wraps (an I/O error, a JSON syntax error, the core's check of the learned
/// sets), so printing the chain of a wrapping error shows each text once.
#[derive(Debug)]
pub struct FormatError {
    /// The file.
    pub path: PathBuf,
    /// The field at fault, as a path of JSON names: `examples`, `examples.param`,
    /// `examples.shape`, `examples.image`, `format`, `version`, `parts`, `learned`,
    /// `queries`; `line` for a line of a CSV file. `None` for the file as a whole.
    pub field: Option<&'static str>,
    /// The index in the field's array (the example or query), or the CSV line number (from 1).
    pub index: Option<usize>,
    /// What is wrong (boxed: an error is rare, and a small one keeps the `Result`s of the
    /// loaders small).
    pub kind: Box<FormatErrorKind>,
}

/// What is wrong with a file ([`FormatError::kind`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FormatErrorKind {
    /// The file cannot be opened.
    #[error("cannot open: {0}")]
    Open(io::Error),
    /// The file cannot be read.
    #[error("cannot read: {0}")]
    Read(io::Error),
    /// The file is not UTF-8 text.
    #[error("cannot read: stream did not contain valid UTF-8 ({0})")]
    NotUtf8(std::string::FromUtf8Error),
    /// The file is larger than the limit.
    #[error("file is {bytes} bytes, more than the limit of {limit}")]
    TooLarge {
        /// The file's size.
        bytes: u64,
        /// The limit ([`crate::MAX_FILE_BYTES`]).
        limit: u64,
    },
    /// An output would be larger than its reader accepts: it is not written.
    #[error(
        "would be {bytes} bytes, more than the limit of {limit} its reader accepts; nothing \
         was written: write fewer examples, or fewer points per shape"
    )]
    WouldBeTooLarge {
        /// The output's size.
        bytes: u64,
        /// The limit ([`crate::MAX_FILE_BYTES`]).
        limit: u64,
    },
    /// The file grew past the limit while it was read.
    #[error("file grew past the limit of {limit} bytes while it was read")]
    Grew {
        /// The limit ([`crate::MAX_FILE_BYTES`]).
        limit: u64,
    },
    /// The path names a directory, a device, a FIFO or a socket.
    #[error("is {0}; give a file")]
    NotAFile(&'static str),
    /// The text is not JSON (or repeats a key, or holds a number out of range).
    #[error("not valid JSON: {0}")]
    Json(serde_json::Error),
    /// The top level is not a JSON object.
    #[error("top level must be a JSON object")]
    NotAnObject,
    /// The `format` field names another kind of file.
    #[error("is {found:?}, expected {expected:?}")]
    WrongFormat {
        /// The `format` the file gives.
        found: String,
        /// The one expected.
        expected: &'static str,
    },
    /// A field that must be a string is missing or is not one.
    #[error("missing or not a string")]
    NotAString,
    /// The `version` field is one this program does not read.
    #[error("is {found}, this program reads {}", versions(*newest))]
    Version {
        /// The version the file gives.
        found: u64,
        /// The newest version read.
        newest: u64,
    },
    /// A field that must be a non-negative integer is missing or is not one.
    #[error("missing or not a non-negative integer")]
    NotAnInteger,
    /// A field that must be an array is missing or is not one.
    #[error("missing or not an array")]
    NotAnArray,
    /// A required field is missing.
    #[error("missing")]
    Missing,
    /// An array that needs entries has none.
    #[error("is empty")]
    Empty,
    /// An array has more entries than the limit (it is not read past the first one over).
    #[error("has more entries than the limit of {limit}")]
    TooMany {
        /// The limit ([`crate::MAX_EXAMPLES`]).
        limit: usize,
    },
    /// An entry does not have the shape of a record (a wrong type, an unknown field).
    #[error("{0}")]
    Record(serde_json::Error),
    /// A value is NaN or infinite.
    #[error("[{component}] is not finite ({value})")]
    NonFinite {
        /// Index of the value in its vector.
        component: usize,
        /// The value.
        value: f64,
    },
    /// A contour point is NaN or infinite.
    #[error("[{point}] is not finite ({x}, {y})")]
    NonFinitePoint {
        /// Index of the point.
        point: usize,
        /// Its coordinates.
        x: f64,
        /// Its coordinates.
        y: f64,
    },
    /// A parameter has no components or more than the limit.
    #[error("has {found} components, expected 1..={max}")]
    Components {
        /// Its components.
        found: usize,
        /// The limit ([`crate::MAX_PARAM_DIM`]).
        max: usize,
    },
    /// A shape has no points or more than the limit, or `parts` no entries or too many.
    #[error("has {found} {what}, expected 1..={max}")]
    Count {
        /// What is counted: `points`, `entries`.
        what: &'static str,
        /// How many there are.
        found: usize,
        /// The limit.
        max: usize,
    },
    /// An example's parameter dimension differs from the first example's.
    #[error("has dimension {found}, examples[0] has {first}")]
    DimensionMismatch {
        /// This example's.
        found: usize,
        /// The first example's.
        first: usize,
    },
    /// An example's point count differs from the first example's.
    #[error("has {found} points, examples[0] has {first}")]
    PointsMismatch {
        /// This example's.
        found: usize,
        /// The first example's.
        first: usize,
    },
    /// Some examples name an image and others do not.
    #[error("either every example names an image or none does")]
    ImagesMixed,
    /// An image path is absolute.
    #[error("{0:?} must be a path relative to the file")]
    ImageAbsolute(String),
    /// An image path leaves the file's directory.
    #[error("{0:?} must stay inside the file's directory (no `..`)")]
    ImageEscapes(String),
    /// An output would name an image outside its own folder, which its reader refuses.
    #[error(
        "would name the image {} outside the output's folder {}: a file names its images \
         inside its own folder; write it beside the examples file, or in a folder that holds \
         their images",
        .image.display(),
        .folder.display()
    )]
    ImagesOutside {
        /// The image.
        image: PathBuf,
        /// The output's folder.
        folder: PathBuf,
    },
    /// An image cannot be used.
    #[error("{}: {problem}", .file.display())]
    Image {
        /// The image file.
        file: PathBuf,
        /// What is wrong with it.
        problem: ImageProblem,
    },
    /// `parts` in a file of a version without parts.
    #[error("needs version {needs}, the file says version {version}")]
    PartsVersion {
        /// The version that has parts ([`crate::PARTS_VERSION`]).
        needs: u64,
        /// The file's version.
        version: u64,
    },
    /// `parts` is not an array of point counts.
    #[error("must be an array of point counts: {0}")]
    NotCounts(serde_json::Error),
    /// The examples or their parts fail the core's checks.
    #[error("{0}")]
    Data(DataError),
    /// The learned sets do not parse.
    #[error("{0}")]
    Learned(serde_json::Error),
    /// The learned sets fail the core's checks against the examples.
    #[error("{0}")]
    Select(SelectError),
    /// A query's dimension is not the model's.
    #[error("has dimension {found}, the model's parameters have {expected}")]
    QueryDimension {
        /// The query's.
        found: usize,
        /// The model's.
        expected: usize,
    },
    /// A CSV field is not a number.
    #[error("{0}")]
    NotANumber(std::num::ParseFloatError),
    /// A first CSV line with a number in it that is not all numbers.
    #[error("{0} (a header line holds no number; this one does, so it is read as a query)")]
    BadFirstLine(std::num::ParseFloatError),
    /// A CSV file's first line holds numbers separated by another character than commas.
    #[error(
        "holds numbers separated by {separator:?}; the fields of a CSV line are separated by commas"
    )]
    CsvSeparator {
        /// The separator found.
        separator: char,
    },
    /// A header field that is a number with a letter typed for a digit (`l50`).
    #[error(
        "field {field} ({text:?}) reads as a number with a letter typed for a digit; a header's \
         fields name their columns"
    )]
    MistypedNumber {
        /// The field, from 1.
        field: usize,
        /// Its text (the first 40 characters).
        text: String,
    },
    /// A header field that does not start as a name does.
    #[error(
        "field {field} ({text:?}) is neither a number nor a name: a header's fields name their \
         columns, a letter or `_` first"
    )]
    NotAName {
        /// The field, from 1.
        field: usize,
        /// Its text (the first 40 characters).
        text: String,
    },
    /// More queries than the limit.
    #[error("more than {limit} queries")]
    TooManyQueries {
        /// The limit ([`crate::MAX_EXAMPLES`]).
        limit: usize,
    },
    /// A queries file with no query.
    #[error("no query")]
    NoQuery,
    /// A field of a CSV of numbers that is not a finite number.
    #[error("field {field} ({text}) is not a finite number")]
    NotFiniteField {
        /// The field, from 1.
        field: usize,
        /// Its text (the first 40 characters).
        text: String,
    },
    /// A CSV row with another number of fields than the first row.
    #[error("{found} fields, line {first_line} has {first}")]
    FieldsMismatch {
        /// This row's.
        found: usize,
        /// The first row's line.
        first_line: usize,
        /// The first row's.
        first: usize,
    },
    /// More CSV rows than the limit.
    #[error("more than {limit} rows")]
    TooManyRows {
        /// The limit ([`crate::MAX_EXAMPLES`]).
        limit: usize,
    },
    /// A CSV of numbers with no row of them.
    #[error("no row of numbers")]
    NoRow,
    /// A keypoints CSV whose first line does not name its columns.
    #[error("the first line must name the columns, `<name>_x,<name>_y` for each keypoint")]
    NoKeypointNames,
    /// Two header columns of a keypoints CSV that are not `<name>_x,<name>_y`.
    #[error(
        "columns {} and {} ({}, {}) are not `<name>_x,<name>_y`",
        .columns.0, .columns.1, .names.0, .names.1
    )]
    NotKeypointColumns {
        /// The columns, from 1.
        columns: (usize, usize),
        /// Their names.
        names: (String, String),
    },
    /// A keypoints CSV header of an odd number of columns, or none.
    #[error("{columns} columns; keypoints take two each, `<name>_x,<name>_y`")]
    KeypointColumns {
        /// The header's columns.
        columns: usize,
    },
    /// A keypoints CSV row of another length than its header.
    #[error("{found} fields, the header names {header}")]
    RowLength {
        /// The row's fields.
        found: usize,
        /// The header's columns.
        header: usize,
    },
    /// The output cannot be written.
    #[error("cannot write: {0}")]
    Write(io::Error),
    /// The output's directory does not exist.
    #[error("cannot write: directory {} does not exist", .0.display())]
    NoDirectory(PathBuf),
    /// The output path names something that is not a regular file.
    #[error("is {0}; refusing to replace it")]
    NotReplaceable(&'static str),
    /// The output path is `-`, which names standard output, not a file.
    #[error("names standard output, not a file: give a file name")]
    Dash,
    /// The output path names a symbolic link: nothing is written through a link, nor is the
    /// link replaced.
    #[error(
        "is a symbolic link; outputs are never written through a link: remove the link, or \
         give the path of the file it names"
    )]
    Symlink,
    /// The output path names a file this run reads (the same file, by any name).
    #[error("is an input of this run; refusing to replace it: write the output elsewhere")]
    ReplacesInput,
    /// An image cannot be encoded.
    #[error("cannot write: {0}")]
    Encode(image::ImageError),
    /// A value cannot be written as JSON.
    #[error("cannot write: {0}")]
    Serialize(serde_json::Error),
}

/// What is wrong with an image of an examples file ([`FormatErrorKind::Image`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ImageProblem {
    /// The path names a directory, a device, a FIFO or a socket.
    #[error("is {0}; give a file")]
    NotAFile(&'static str),
    /// The image cannot be opened.
    #[error("cannot open: {0}")]
    Open(io::Error),
    /// The image cannot be decoded.
    #[error("{0}")]
    Decode(image::ImageError),
    /// A side is over [`crate::MAX_IMAGE_SIDE`].
    #[error("image is {width}×{height}, sides are limited to {max}")]
    TooLarge {
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The limit.
        max: u32,
    },
    /// The file's images, with this one, are over the pixel limit.
    #[error(
        "the file's images reach {total} pixels with this one, more than the limit of {limit} \
         (4 bytes each decoded): raise it with --max-image-pixels if the memory is there, or \
         split the examples over several files, or use smaller images"
    )]
    Pixels {
        /// The pixels so far.
        total: u64,
        /// The limit ([`crate::Limits::image_pixels`]).
        limit: u64,
    },
}

fn versions(newest: u64) -> String {
    if newest == crate::VERSION {
        format!("version {newest}")
    } else {
        format!("versions {} to {newest}", crate::VERSION)
    }
}

impl FormatError {
    /// An error of the file as a whole.
    pub(crate) fn file(path: &Path, kind: FormatErrorKind) -> Self {
        Self {
            path: path.to_owned(),
            field: None,
            index: None,
            kind: Box::new(kind),
        }
    }

    /// An error of a top-level field.
    pub(crate) fn field(path: &Path, field: &'static str, kind: FormatErrorKind) -> Self {
        Self {
            field: Some(field),
            ..Self::file(path, kind)
        }
    }

    /// An error of entry `index` of a field (`field` may name a member: `examples.param`).
    pub(crate) fn entry(
        path: &Path,
        field: &'static str,
        index: usize,
        kind: FormatErrorKind,
    ) -> Self {
        Self {
            index: Some(index),
            ..Self::field(path, field, kind)
        }
    }

    /// The message without the file: where in it, and what is wrong.
    #[must_use]
    pub fn reason(&self) -> String {
        Reason(self).to_string()
    }
}

impl FormatErrorKind {
    /// What joins a location (`examples[3].param`, `line 2`) and this kind's text: nothing
    /// before a component's index (`[1] is not finite`), a colon before another error's text
    /// or a remark on a whole entry, a space before the rest of a sentence (`has dimension 3`).
    #[must_use]
    pub fn separator(&self) -> &'static str {
        match self {
            Self::NonFinite { .. } | Self::NonFinitePoint { .. } => "",
            Self::Record(_)
            | Self::Data(_)
            | Self::Learned(_)
            | Self::Select(_)
            | Self::ImagesMixed
            | Self::NotANumber(_)
            | Self::Json(_)
            | Self::BadFirstLine(_)
            | Self::FieldsMismatch { .. }
            | Self::KeypointColumns { .. }
            | Self::RowLength { .. } => ": ",
            _ => " ",
        }
    }
}

/// [`FormatError`]'s message after `path: `.
struct Reason<'a>(&'a FormatError);

impl fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = self.0;
        let sep = e.kind.separator();
        match (e.field, e.index) {
            (None, _) => {}
            (Some("line"), Some(n)) => write!(f, "line {n}{sep}")?,
            (Some(field), Some(i)) => match field.split_once('.') {
                Some((head, member)) => write!(f, "{head}[{i}].{member}{sep}")?,
                None => write!(f, "{field}[{i}]{sep}")?,
            },
            (Some(field), None) => write!(f, "field `{field}`{sep}")?,
        }
        write!(f, "{}", e.kind)
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), Reason(self))
    }
}

impl std::error::Error for FormatError {}
