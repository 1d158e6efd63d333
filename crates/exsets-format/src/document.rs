//! One streaming pass from a file's JSON text to its typed records: the header, the examples
//! or queries and the learned sets are checked as they are read, so no JSON tree of the file
//! is ever built, and a file is refused at its first fault (a record of the wrong shape, the
//! entry past the limit) without reading on.
//!
//! Errors inside the pass are serde's, which carry no type of ours; the pass notes what it was
//! reading when one happened (a [`Fault`]), and [`parse`] turns the two into a
//! [`FormatError`] naming the field and index.

use std::cell::RefCell;
use std::collections::HashSet;
use std::fmt;
use std::path::Path;

use exsets_core::LearnedSets;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::examples::{ExampleRecord, check_record};
use crate::queries::check_query_row;
use crate::scalar::{Scalar, Skip, Value};
use crate::{MAX_EXAMPLES, MAX_SHAPE_POINTS, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// What kind of file is read, and what it may hold.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Expect {
    /// An examples file: `parts` and `examples`.
    Examples,
    /// A model file: an examples file plus `learned`.
    Model,
    /// A queries file of queries of this dimension.
    Queries(usize),
}

/// A file's typed content.
#[derive(Debug, Default)]
pub(crate) struct Document {
    /// Its `version`.
    pub version: u64,
    /// Its `parts`, when given.
    pub parts: Option<Vec<usize>>,
    /// Its `examples` (examples and model files).
    pub records: Vec<ExampleRecord>,
    /// Its `learned` (model files).
    pub learned: Option<LearnedSets>,
    /// Its `queries` (queries files).
    pub queries: Vec<Vec<f64>>,
}

/// What the pass was reading when serde's error happened, or the error of ours it stopped on.
#[derive(Debug, Default)]
enum Fault {
    /// Nothing noted: a syntax error, named by serde alone.
    #[default]
    None,
    /// Our own check failed; serde's error only stopped the pass.
    Ours(FormatError),
    /// Serde's error happened in `field` (entry `index`), and means `kind`.
    At {
        field: Option<&'static str>,
        index: Option<usize>,
        kind: fn(serde_json::Error) -> Kind,
    },
}

/// Parses `text` (the content of `path`) in one pass into the content `expect`s, checking
/// `format` and `version` (1 to `newest`) and every entry as it goes.
pub(crate) fn parse(
    path: &Path,
    text: &str,
    format: &'static str,
    newest: u64,
    expect: Expect,
) -> Result<Document> {
    let fault = RefCell::new(Fault::None);
    let seed = Top {
        path,
        format,
        newest,
        expect,
        fault: &fault,
    };
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = seed
        .deserialize(&mut de)
        .and_then(|doc| de.end().map(|()| doc));
    let (doc, seen) = match parsed {
        Ok(parsed) => parsed,
        Err(e) => {
            return Err(match fault.into_inner() {
                // A syntax error is the text's, whatever was being read; it is named by the
                // entry it fell in, where there is one (a number out of range in a record).
                Fault::At { field, index, .. } if e.is_syntax() => FormatError {
                    path: path.to_owned(),
                    field,
                    index,
                    kind: Box::new(Kind::Json(e)),
                },
                _ if e.is_syntax() || e.is_eof() || e.is_io() => {
                    FormatError::file(path, Kind::Json(e))
                }
                Fault::Ours(error) => error,
                Fault::At { field, index, kind } => FormatError {
                    path: path.to_owned(),
                    field,
                    index,
                    kind: Box::new(kind(e)),
                },
                Fault::None => FormatError::file(path, Kind::Json(e)),
            });
        }
    };
    let missing = |field, kind| Err(FormatError::field(path, field, kind));
    if !seen.format {
        return missing("format", Kind::NotAString);
    }
    if !seen.version {
        return missing("version", Kind::NotAnInteger);
    }
    match expect {
        Expect::Examples | Expect::Model if !seen.entries => {
            return missing("examples", Kind::NotAnArray);
        }
        Expect::Queries(_) if !seen.entries => return missing("queries", Kind::NotAnArray),
        Expect::Model if doc.learned.is_none() => return missing("learned", Kind::Missing),
        _ => {}
    }
    Ok(doc)
}

/// Which top-level fields the file gave.
#[derive(Debug, Default)]
struct Seen {
    format: bool,
    version: bool,
    entries: bool,
}

/// The top-level object.
struct Top<'a> {
    path: &'a Path,
    format: &'static str,
    newest: u64,
    expect: Expect,
    fault: &'a RefCell<Fault>,
}

impl Top<'_> {
    /// Notes what a serde error from here on would mean.
    fn at(
        &self,
        field: Option<&'static str>,
        index: Option<usize>,
        kind: fn(serde_json::Error) -> Kind,
    ) {
        *self.fault.borrow_mut() = Fault::At { field, index, kind };
    }

    /// Stops the pass on our own error.
    fn stop<E: de::Error>(&self, error: FormatError) -> E {
        let message = error.to_string();
        *self.fault.borrow_mut() = Fault::Ours(error);
        E::custom(message)
    }
}

impl<'de> DeserializeSeed<'de> for Top<'_> {
    type Value = (Document, Seen);

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        // Anything but an object fails in serde's visitor before `visit_map` runs.
        self.at(None, None, |_| Kind::NotAnObject);
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Top<'_> {
    type Value = (Document, Seen);

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        *self.fault.borrow_mut() = Fault::None;
        let path = self.path;
        let mut doc = Document::default();
        let mut seen = Seen::default();
        let mut keys: HashSet<String> = HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            if keys.contains(&key) {
                self.at(None, None, Kind::Json);
                return Err(de::Error::custom(format_args!("duplicate key {key:?}")));
            }
            match (key.as_str(), self.expect) {
                ("format", _) => {
                    seen.format = true;
                    match map.next_value_seed(Scalar)? {
                        Value::Str(found) if found == self.format => {}
                        Value::Str(found) => {
                            return Err(self.stop(FormatError::field(
                                path,
                                "format",
                                Kind::WrongFormat {
                                    found,
                                    expected: self.format,
                                },
                            )));
                        }
                        _ => {
                            return Err(self.stop(FormatError::field(
                                path,
                                "format",
                                Kind::NotAString,
                            )));
                        }
                    }
                }
                ("version", _) => {
                    seen.version = true;
                    doc.version = match map.next_value_seed(Scalar)? {
                        Value::U64(v) if (VERSION..=self.newest).contains(&v) => v,
                        Value::U64(found) => {
                            let newest = self.newest;
                            return Err(self.stop(FormatError::field(
                                path,
                                "version",
                                Kind::Version { found, newest },
                            )));
                        }
                        _ => {
                            return Err(self.stop(FormatError::field(
                                path,
                                "version",
                                Kind::NotAnInteger,
                            )));
                        }
                    };
                }
                ("parts", Expect::Examples | Expect::Model) => {
                    self.at(Some("parts"), None, Kind::NotCounts);
                    doc.parts = Some(map.next_value_seed(Parts { top: &self })?);
                }
                ("examples", Expect::Examples | Expect::Model) => {
                    seen.entries = true;
                    self.at(Some("examples"), None, |_| Kind::NotAnArray);
                    let check = |i, rec: &_, first: Option<&_>| check_record(path, i, rec, first);
                    doc.records = map.next_value_seed(Entries::new(&self, "examples", check))?;
                }
                ("learned", Expect::Model) => {
                    self.at(Some("learned"), None, Kind::Learned);
                    doc.learned = Some(map.next_value()?);
                }
                ("queries", Expect::Queries(dim)) => {
                    seen.entries = true;
                    self.at(Some("queries"), None, |_| Kind::NotAnArray);
                    let check = |i, q: &Vec<f64>, _: Option<&_>| {
                        check_query_row(q, dim)
                            .map_err(|kind| FormatError::entry(path, "queries", i, kind))
                    };
                    doc.queries = map.next_value_seed(Entries::new(&self, "queries", check))?;
                }
                // Other fields are read past, without being kept (their objects are still
                // checked for repeated keys).
                _ => {
                    *self.fault.borrow_mut() = Fault::None;
                    map.next_value_seed(Skip)?;
                }
            }
            *self.fault.borrow_mut() = Fault::None;
            keys.insert(key);
        }
        Ok((doc, seen))
    }
}

/// The `parts` array, at most [`MAX_SHAPE_POINTS`] entries.
struct Parts<'a, 'b> {
    top: &'a Top<'b>,
}

impl<'de> DeserializeSeed<'de> for Parts<'_, '_> {
    type Value = Vec<usize>;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Vec<usize>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Parts<'_, '_> {
    type Value = Vec<usize>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("an array of point counts")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<usize>, A::Error> {
        let mut parts = Vec::new();
        while let Some(n) = seq.next_element::<usize>()? {
            parts.push(n);
            if parts.len() > MAX_SHAPE_POINTS {
                break;
            }
        }
        if parts.is_empty() || parts.len() > MAX_SHAPE_POINTS {
            let error = FormatError::field(
                self.top.path,
                "parts",
                Kind::Count {
                    what: "entries",
                    found: parts.len(),
                    max: MAX_SHAPE_POINTS,
                },
            );
            return Err(self.top.stop(error));
        }
        Ok(parts)
    }
}

/// A top-level array of entries (`examples`, `queries`), each checked as it is read by
/// `check(index, entry, first entry)`, at most [`MAX_EXAMPLES`] of them and at least one.
struct Entries<'a, 'b, T, C> {
    top: &'a Top<'b>,
    field: &'static str,
    check: C,
    entry: std::marker::PhantomData<T>,
}

impl<'a, 'b, T, C> Entries<'a, 'b, T, C>
where
    C: Fn(usize, &T, Option<&T>) -> Result<()>,
{
    fn new(top: &'a Top<'b>, field: &'static str, check: C) -> Self {
        Self {
            top,
            field,
            check,
            entry: std::marker::PhantomData,
        }
    }
}

impl<'de, T, C> DeserializeSeed<'de> for Entries<'_, '_, T, C>
where
    T: de::Deserialize<'de>,
    C: Fn(usize, &T, Option<&T>) -> Result<()>,
{
    type Value = Vec<T>;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Vec<T>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de, T, C> Visitor<'de> for Entries<'_, '_, T, C>
where
    T: de::Deserialize<'de>,
    C: Fn(usize, &T, Option<&T>) -> Result<()>,
{
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of {}", self.field)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let (top, field) = (self.top, self.field);
        let mut entries: Vec<T> = Vec::new();
        loop {
            let i = entries.len();
            top.at(Some(field), Some(i), Kind::Record);
            let Some(entry) = seq.next_element::<T>()? else {
                break;
            };
            (self.check)(i, &entry, entries.first()).map_err(|e| top.stop(e))?;
            entries.push(entry);
            // Only a further entry is refused: exactly the limit is allowed.
            if entries.len() == MAX_EXAMPLES && seq.next_element_seed(Skip)?.is_some() {
                let limit = MAX_EXAMPLES;
                let error = FormatError::field(top.path, field, Kind::TooMany { limit });
                return Err(top.stop(error));
            }
        }
        if entries.is_empty() {
            return Err(top.stop(FormatError::field(top.path, field, Kind::Empty)));
        }
        Ok(entries)
    }
}
