//! Queries files: JSON (`exsets-queries`) and CSV.

use std::path::Path;

use serde::Serialize;

use crate::document::{self, Expect};
use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::{check_values, read_json_text, read_text};
use crate::write::{json_to_vec, write_atomic};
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
/// As [`crate::Load::examples`]; a query of another dimension or with a non-finite value.
pub fn load_queries_json(path: &Path, dim: usize) -> Result<Vec<Vec<f64>>> {
    queries_from_json_str(path, &read_json_text(path)?, dim)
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
                check_query_row(&q, dim).map_err(at)?;
                out.push(q);
            }
            // A header names its columns: a first line with a number in it is a mistyped
            // query, not a header.
            Err(e) if line_no == 0 && line.split(',').any(|f| f.trim().parse::<f64>().is_ok()) => {
                return Err(at(Kind::BadFirstLine(e)));
            }
            Err(_) if line_no == 0 => check_csv_header(line).map_err(at)?,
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

/// Checks the first line of a CSV file of numbers, none of whose comma-separated fields is a
/// number, as a header: each field must name its column (a letter or `_` first). A line of
/// numbers separated by something else than commas (`150;190`, `150 190`), or a field that
/// is a number with a letter typed for a digit (`l50`), is refused rather than dropped as a
/// header.
///
/// # Errors
/// [`Kind::CsvSeparator`], [`Kind::MistypedNumber`] or [`Kind::NotAName`], for the caller to
/// place (at line 1).
pub fn check_csv_header(line: &str) -> Result<(), Kind> {
    for separator in [';', '\t', ' ', '|'] {
        let mut fields = line
            .split(separator)
            .map(str::trim)
            .filter(|f| !f.is_empty());
        let numbers = fields.clone().count();
        if numbers >= 2 && fields.all(|f| f.parse::<f64>().is_ok()) {
            return Err(Kind::CsvSeparator { separator });
        }
    }
    for (k, field) in line.split(',').map(str::trim).enumerate() {
        let text = || shortened(field);
        let typed_for_digit = |c: char| match c {
            'l' | 'I' => '1',
            'O' | 'o' => '0',
            c => c,
        };
        if field.chars().any(|c| c.is_ascii_digit())
            && field
                .chars()
                .map(typed_for_digit)
                .collect::<String>()
                .parse::<f64>()
                .is_ok()
        {
            return Err(Kind::MistypedNumber {
                field: k + 1,
                text: text(),
            });
        }
        if !field
            .chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_')
        {
            return Err(Kind::NotAName {
                field: k + 1,
                text: text(),
            });
        }
    }
    Ok(())
}

/// `text`, cut to its first 40 characters (with `…`), for a message that quotes what a user
/// gave (a 300-digit number is not echoed whole).
#[must_use]
pub fn shortened(text: &str) -> String {
    const KEEP: usize = 40;
    match text.char_indices().nth(KEEP) {
        Some((at, _)) => format!("{}…", &text[..at]),
        None => text.to_owned(),
    }
}

/// Checks one query of a queries file (a row of the CSV, an entry of the JSON): its dimension
/// (`dim`) and values.
///
/// # Errors
/// [`Kind::QueryDimension`] or [`Kind::NonFinite`], for the caller to place.
pub fn check_query_row(q: &[f64], dim: usize) -> Result<(), Kind> {
    if q.len() != dim {
        return Err(Kind::QueryDimension {
            found: q.len(),
            expected: dim,
        });
    }
    check_values(q)
}

/// The bytes [`save_queries`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn queries_to_vec(queries: &[Vec<f64>]) -> Result<Vec<u8>, serde_json::Error> {
    json_to_vec(&QueriesFileOut {
        format: QUERIES_FORMAT,
        version: VERSION,
        queries,
    })
}

/// Saves a queries file.
///
/// # Errors
/// As [`crate::write_atomic`].
pub fn save_queries(path: &Path, queries: &[Vec<f64>]) -> Result<()> {
    let bytes = queries_to_vec(queries).map_err(|e| FormatError::file(path, Kind::Serialize(e)))?;
    write_atomic(path, |w| w.write_all(&bytes))
}
