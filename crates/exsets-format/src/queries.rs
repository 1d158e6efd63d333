//! Queries files: JSON (`exsets-queries`) and CSV.

use std::path::Path;

use serde::Serialize;

use crate::document::{self, Expect};
use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::{check_values, read_text};
use crate::write::save_json;
use crate::{MAX_EXAMPLES, QUERIES_FORMAT, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

#[derive(Serialize)]
struct QueriesFileOut<'a> {
    format: &'a str,
    version: u64,
    queries: &'a [Vec<f64>],
}

/// Loads a queries file: `{"format": "exsets-queries", "version": 1, "queries": [[..], ..]}`,
/// each query of dimension `dim`.
///
/// # Errors
/// As [`crate::load_examples`]; a query of another dimension or with a non-finite value.
pub fn load_queries_json(path: &Path, dim: usize) -> Result<Vec<Vec<f64>>> {
    queries_from_json_str(path, &read_text(path)?, dim)
}

/// Parses and checks the text of a JSON queries file; `path` names it in messages.
///
/// # Errors
/// As [`load_queries_json`], less the reading.
pub fn queries_from_json_str(path: &Path, text: &str, dim: usize) -> Result<Vec<Vec<f64>>> {
    let doc = document::parse(path, text, QUERIES_FORMAT, VERSION, Expect::Queries(dim))?;
    Ok(doc.queries)
}

/// Loads queries from CSV: one query per line, comma-separated numbers; an optional first line
/// with no number in it is a header; blank lines are skipped.
///
/// # Errors
/// Unreadable or oversized file, a field that is not a number, a wrong dimension.
pub fn load_queries_csv(path: &Path, dim: usize) -> Result<Vec<Vec<f64>>> {
    queries_from_csv_str(path, &read_text(path)?, dim)
}

/// Parses and checks the text of a CSV queries file; `path` names it in messages.
///
/// # Errors
/// As [`load_queries_csv`], less the reading.
pub fn queries_from_csv_str(path: &Path, text: &str, dim: usize) -> Result<Vec<Vec<f64>>> {
    let mut out = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let at = |kind| FormatError::entry(path, "line", line_no + 1, kind);
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let parsed: Result<Vec<f64>, _> =
            line.split(',').map(|f| f.trim().parse::<f64>()).collect();
        match parsed {
            Ok(q) => {
                check_query(&q, dim).map_err(at)?;
                out.push(q);
            }
            // A header names its columns: a first line with a number in it is a mistyped
            // query, not a header.
            Err(e) if line_no == 0 && line.split(',').any(|f| f.trim().parse::<f64>().is_ok()) => {
                return Err(at(Kind::BadFirstLine(e)));
            }
            Err(_) if line_no == 0 => {}
            Err(e) => return Err(at(Kind::NotANumber(e))),
        }
        if out.len() > MAX_EXAMPLES {
            return Err(FormatError::file(
                path,
                Kind::TooManyQueries {
                    limit: MAX_EXAMPLES,
                },
            ));
        }
    }
    if out.is_empty() {
        return Err(FormatError::file(path, Kind::NoQuery));
    }
    Ok(out)
}

/// Checks one query's dimension (`dim`) and values.
///
/// # Errors
/// [`Kind::QueryDimension`] or [`Kind::NonFinite`], for the caller to place.
pub fn check_query(q: &[f64], dim: usize) -> Result<(), Kind> {
    if q.len() != dim {
        return Err(Kind::QueryDimension {
            found: q.len(),
            expected: dim,
        });
    }
    check_values(q)
}

/// Saves a queries file.
///
/// # Errors
/// As [`crate::write_atomic`].
pub fn save_queries(path: &Path, queries: &[Vec<f64>]) -> Result<()> {
    save_json(
        path,
        &QueriesFileOut {
            format: QUERIES_FORMAT,
            version: VERSION,
            queries,
        },
    )
}
