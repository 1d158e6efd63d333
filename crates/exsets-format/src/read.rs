//! Size-capped reading and the JSON checks every file shares: one key per object, the
//! `format` and `version` header, bounded arrays, finite values.

use std::io::Read;
use std::path::Path;

use serde::Deserialize;
use serde_json::Value;

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::{MAX_EXAMPLES, MAX_FILE_BYTES, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// Reads `path` as text after checking its size ([`MAX_FILE_BYTES`]), naming the file in
/// every error. With the `*_from_str` functions, for callers that look at a file before
/// choosing its loader.
///
/// # Errors
/// A file that cannot be opened or read, is larger than the limit, or is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let error = |kind| FormatError::file(path, kind);
    let meta = regular_file(path).map_err(error)?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(error(Kind::TooLarge {
            bytes: meta.len(),
            limit: MAX_FILE_BYTES,
        }));
    }
    // The read is bounded too: a file that grows while it is read stops at the limit.
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(|e| error(Kind::Open(e)))?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| error(Kind::Read(e)))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(error(Kind::Grew {
            limit: MAX_FILE_BYTES,
        }));
    }
    String::from_utf8(bytes).map_err(|e| error(Kind::NotUtf8(e)))
}

/// The metadata of `path` when it is a regular file (after symbolic links). A device (such as
/// `/dev/zero`), a FIFO (whose open would wait for a writer) or a directory is refused before
/// it is opened.
pub(crate) fn regular_file(path: &Path) -> Result<std::fs::Metadata, Kind> {
    let meta = std::fs::metadata(path).map_err(Kind::Open)?;
    if !meta.is_file() {
        return Err(Kind::NotAFile(not_a_file(&meta)));
    }
    Ok(meta)
}

/// What a path that is not a regular file names, for messages.
pub(crate) fn not_a_file(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file (a device, FIFO or socket)"
    }
}

/// Parses `text` (the content of `path`) as JSON, naming the file in the error. An object
/// that repeats a key is an error (serde_json would keep the last value silently).
pub(crate) fn parse_json(path: &Path, text: &str) -> Result<Value> {
    serde_json::from_str::<Unique>(text)
        .map(|u| u.0)
        .map_err(|e| FormatError::file(path, Kind::Json(e)))
}

/// A JSON value whose objects hold each key once.
struct Unique(Value);

impl<'de> Deserialize<'de> for Unique {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(UniqueVisitor).map(Unique)
    }
}

struct UniqueVisitor;

impl<'de> serde::de::Visitor<'de> for UniqueVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Value, E> {
        serde_json::Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom("a number that is not finite"))
    }

    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        while let Some(Unique(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = serde_json::Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format_args!(
                    "duplicate key {key:?}"
                )));
            }
            let Unique(v) = map.next_value()?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// Checks `format` and `version` of a parsed file (1 to `newest`) and returns the version.
pub(crate) fn check_header(
    path: &Path,
    value: &Value,
    format: &'static str,
    newest: u64,
) -> Result<u64> {
    let obj = value
        .as_object()
        .ok_or_else(|| FormatError::file(path, Kind::NotAnObject))?;
    match obj.get("format").and_then(Value::as_str) {
        Some(f) if f == format => {}
        Some(f) => {
            return Err(FormatError::field(
                path,
                "format",
                Kind::WrongFormat {
                    found: f.to_owned(),
                    expected: format,
                },
            ));
        }
        None => return Err(FormatError::field(path, "format", Kind::NotAString)),
    }
    match obj.get("version").and_then(Value::as_u64) {
        Some(v) if (VERSION..=newest).contains(&v) => Ok(v),
        Some(found) => Err(FormatError::field(
            path,
            "version",
            Kind::Version { found, newest },
        )),
        None => Err(FormatError::field(path, "version", Kind::NotAnInteger)),
    }
}

/// The array under `field`, checked against [`MAX_EXAMPLES`].
pub(crate) fn array_field<'a>(
    path: &Path,
    value: &'a Value,
    field: &'static str,
) -> Result<&'a Vec<Value>> {
    let error = |kind| FormatError::field(path, field, kind);
    let arr = value
        .get(field)
        .and_then(Value::as_array)
        .ok_or_else(|| error(Kind::NotAnArray))?;
    if arr.is_empty() {
        return Err(error(Kind::Empty));
    }
    if arr.len() > MAX_EXAMPLES {
        return Err(error(Kind::TooMany {
            len: arr.len(),
            limit: MAX_EXAMPLES,
        }));
    }
    Ok(arr)
}

/// Checks that every value is finite, naming the first that is not.
pub(crate) fn check_values(values: &[f64]) -> Result<(), Kind> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((component, &value)) => Err(Kind::NonFinite { component, value }),
        None => Ok(()),
    }
}
