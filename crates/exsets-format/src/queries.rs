//! Queries files: JSON (`exsets-queries`) and CSV.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use crate::read::{array_field, check_header, check_values, parse_json, read_text};
use crate::write::save_json;
use crate::{MAX_EXAMPLES, QUERIES_FORMAT, VERSION};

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
    let value = parse_json(path, text)?;
    check_header(path, &value, QUERIES_FORMAT, VERSION)?;
    let arr = array_field(path, &value, "queries")?;
    let mut out = Vec::with_capacity(arr.len());
    for (i, v) in arr.iter().enumerate() {
        let q: Vec<f64> = serde_json::from_value(v.clone())
            .with_context(|| format!("{}: queries[{i}]", path.display()))?;
        check_query(path, &format!("queries[{i}]"), &q, dim)?;
        out.push(q);
    }
    Ok(out)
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
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let parsed: Result<Vec<f64>, _> =
            line.split(',').map(|f| f.trim().parse::<f64>()).collect();
        match parsed {
            Ok(q) => {
                check_query(path, &format!("line {}", line_no + 1), &q, dim)?;
                out.push(q);
            }
            // A header names its columns: a first line with a number in it is a mistyped
            // query, not a header.
            Err(e) if line_no == 0 && line.split(',').any(|f| f.trim().parse::<f64>().is_ok()) => {
                bail!(
                    "{}: line 1: {e} (a header line holds no number; this one does, so it is read as a query)",
                    path.display()
                )
            }
            Err(_) if line_no == 0 => {}
            Err(e) => bail!("{}: line {}: {e}", path.display(), line_no + 1),
        }
        if out.len() > MAX_EXAMPLES {
            bail!("{}: more than {MAX_EXAMPLES} queries", path.display());
        }
    }
    if out.is_empty() {
        bail!("{}: no query", path.display());
    }
    Ok(out)
}

/// Checks one query's dimension and values.
pub fn check_query(path: &Path, at: &str, q: &[f64], dim: usize) -> Result<()> {
    if q.len() != dim {
        bail!(
            "{}: {at} has dimension {}, the model's parameters have {dim}",
            path.display(),
            q.len()
        );
    }
    check_values(path, at, q)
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
