//! [`sniff`]: which kind of file a path holds, from as little of it as tells.

use std::cell::RefCell;
use std::fmt;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use serde::de::{self, Deserializer as _, MapAccess, Visitor};

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::regular_file;
use crate::scalar::{Scalar, Skip, Value};
use crate::{
    EXAMPLES_FORMAT, EXTERNAL_FORMAT, MAX_FILE_BYTES, MODEL_FORMAT, QUERIES_FORMAT,
    SYNTHESIS_FORMAT,
};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// What a file holds, by its `format` field ([`sniff`]).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileKind {
    /// An examples file ([`EXAMPLES_FORMAT`]).
    Examples,
    /// A model file ([`MODEL_FORMAT`]).
    Model,
    /// A JSON queries file ([`QUERIES_FORMAT`]).
    Queries,
    /// A synthesis file ([`SYNTHESIS_FORMAT`]).
    Synthesis,
    /// An external contours file ([`EXTERNAL_FORMAT`]).
    External,
    /// A JSON object of another `format`, which it names.
    Other(String),
    /// Text that is not a JSON object (a CSV file, say).
    Text,
}

impl FileKind {
    /// The `format` field of a file of this kind; `None` for [`Self::Text`].
    #[must_use]
    pub fn format(&self) -> Option<&str> {
        match self {
            Self::Examples => Some(EXAMPLES_FORMAT),
            Self::Model => Some(MODEL_FORMAT),
            Self::Queries => Some(QUERIES_FORMAT),
            Self::Synthesis => Some(SYNTHESIS_FORMAT),
            Self::External => Some(EXTERNAL_FORMAT),
            Self::Other(format) => Some(format),
            Self::Text => None,
        }
    }

    /// The kind of a file whose `format` field is `format`.
    fn of(format: String) -> Self {
        match format.as_str() {
            EXAMPLES_FORMAT => Self::Examples,
            MODEL_FORMAT => Self::Model,
            QUERIES_FORMAT => Self::Queries,
            SYNTHESIS_FORMAT => Self::Synthesis,
            EXTERNAL_FORMAT => Self::External,
            _ => Self::Other(format),
        }
    }
}

/// The kind of file at `path`: a JSON object is read up to its `format` field (the first, in
/// every file this crate writes), anything else is [`FileKind::Text`] from its first byte that
/// is not white space (after a UTF-8 byte-order mark). The file is checked as every loader
/// checks it (a regular file, at most [`MAX_FILE_BYTES`]).
///
/// # Errors
/// A file that cannot be opened or read, or is too large; a JSON object that is not valid
/// JSON before its `format` field, or has none, or one that is not a string.
pub fn sniff(path: &Path) -> Result<FileKind> {
    let error = |kind| FormatError::file(path, kind);
    let meta = regular_file(path).map_err(error)?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(error(Kind::TooLarge {
            bytes: meta.len(),
            limit: MAX_FILE_BYTES,
        }));
    }
    let file = std::fs::File::open(path).map_err(|e| error(Kind::Open(e)))?;
    let mut reader = BufReader::new(file.take(MAX_FILE_BYTES));
    let mut start = true;
    loop {
        let buf = reader.fill_buf().map_err(|e| error(Kind::Read(e)))?;
        if buf.is_empty() {
            return Ok(FileKind::Text);
        }
        let bom = if start && buf.starts_with(BOM) {
            BOM.len()
        } else {
            0
        };
        start = false;
        let rest = &buf[bom..];
        match rest.iter().position(|b| !b.is_ascii_whitespace()) {
            Some(k) if rest[k] == b'{' => {
                reader.consume(bom + k);
                break;
            }
            Some(_) => return Ok(FileKind::Text),
            None => {
                let all = buf.len();
                reader.consume(all);
            }
        }
    }
    let found = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_reader(reader);
    let read = de.deserialize_map(FormatField { found: &found });
    match (found.into_inner(), read) {
        (Some(Some(format)), _) => Ok(FileKind::of(format)),
        (Some(None), _) | (None, Ok(())) => {
            Err(FormatError::field(path, "format", Kind::NotAString))
        }
        (None, Err(e)) => Err(error(Kind::Json(e))),
    }
}

/// A UTF-8 byte-order mark.
const BOM: &[u8] = "\u{feff}".as_bytes();

/// Reads the top-level object up to its `format` field, keeping its value in `found` (`None`
/// for a value that is not a string), then stops the reading.
struct FormatField<'a> {
    found: &'a RefCell<Option<Option<String>>>,
}

impl<'de> Visitor<'de> for FormatField<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            if key == "format" {
                let format = match map.next_value_seed(Scalar)? {
                    Value::Str(format) => Some(format),
                    _ => None,
                };
                *self.found.borrow_mut() = Some(format);
                // Nothing more is read.
                return Err(de::Error::custom("the format is known"));
            }
            map.next_value_seed(Skip)?;
        }
        Ok(())
    }
}
