//! The CSV files of numbers `exsets import` reads: per-frame parameters and named keypoints.

use std::path::Path;

use glam::DVec2;

use crate::MAX_EXAMPLES;
use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::queries::{check_csv_header, shortened};
use crate::read::read_text;

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// One row of a parameters CSV ([`load_params_csv`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamsRow {
    /// Its line in the file, from 1.
    pub line: usize,
    /// Its values.
    pub values: Vec<f64>,
}

/// One row of a keypoints CSV ([`load_keypoints_csv`]).
#[derive(Debug, Clone, PartialEq)]
pub struct KeypointsRow {
    /// Its line in the file, from 1.
    pub line: usize,
    /// Its points, in the header's order.
    pub points: Vec<DVec2>,
}

/// A keypoints CSV: the keypoints' names and a row of points per frame.
#[derive(Debug, Clone, PartialEq)]
pub struct KeypointsCsv {
    /// The keypoints' names, from the header.
    pub names: Vec<String>,
    /// Per frame, its line in the file and its points.
    pub rows: Vec<KeypointsRow>,
}

/// A CSV of numbers: its header, if any, and each row's line number and values.
struct NumericCsv {
    header: Option<Vec<String>>,
    rows: Vec<ParamsRow>,
}

/// Loads a CSV of parameters, one row per frame: comma-separated numbers, blank lines
/// skipped, an optional first line with no number in it a header; every row as many values as
/// the first and every value finite.
///
/// # Errors
/// As [`crate::read_text`]; a bad header, a field that is not a finite number, a row of
/// another length than the first, more than [`MAX_EXAMPLES`] rows or none; naming the line.
pub fn load_params_csv(path: &Path) -> Result<Vec<ParamsRow>> {
    numeric_csv(path).map(|csv| csv.rows)
}

/// Reads a CSV of numbers: comma-separated, blank lines skipped, an optional first line with
/// no number in it a header; every row as many values as the first and every value finite.
fn numeric_csv(path: &Path) -> Result<NumericCsv> {
    let text = read_text(path)?;
    let mut header = None;
    let mut rows: Vec<ParamsRow> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let at = |kind| FormatError::entry(path, "line", line_no, kind);
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let values: Vec<Option<f64>> = fields.iter().map(|f| f.parse().ok()).collect();
        if rows.is_empty() && header.is_none() && values.iter().all(Option::is_none) {
            check_csv_header(line).map_err(at)?;
            header = Some(fields.iter().map(|&f| f.to_owned()).collect());
            continue;
        }
        let mut row = Vec::with_capacity(fields.len());
        for (k, (field, value)) in fields.iter().zip(&values).enumerate() {
            match value {
                Some(v) if v.is_finite() => row.push(*v),
                _ => {
                    return Err(at(Kind::NotFiniteField {
                        field: k + 1,
                        text: shortened(field),
                    }));
                }
            }
        }
        if let Some(first) = rows.first()
            && first.values.len() != row.len()
        {
            return Err(at(Kind::FieldsMismatch {
                found: row.len(),
                first_line: first.line,
                first: first.values.len(),
            }));
        }
        if rows.len() >= MAX_EXAMPLES {
            return Err(FormatError::file(
                path,
                Kind::TooManyRows {
                    limit: MAX_EXAMPLES,
                },
            ));
        }
        rows.push(ParamsRow {
            line: line_no,
            values: row,
        });
    }
    if rows.is_empty() {
        return Err(FormatError::file(path, Kind::NoRow));
    }
    Ok(NumericCsv { header, rows })
}

/// Loads a CSV of named 2-D keypoints: a header `name_x,name_y,...` naming each keypoint's
/// two columns, then one row of numbers per frame, as [`load_params_csv`] reads them.
///
/// # Errors
/// As [`load_params_csv`]; no header, a header whose columns are not `<name>_x,<name>_y`
/// pairs, a row of another length than the header.
pub fn load_keypoints_csv(path: &Path) -> Result<KeypointsCsv> {
    let csv = numeric_csv(path)?;
    let line_1 = |kind| FormatError::entry(path, "line", 1, kind);
    let Some(header) = &csv.header else {
        return Err(FormatError::file(path, Kind::NoKeypointNames));
    };
    let pairs = header.len() / 2;
    let names: Vec<&str> = (0..pairs)
        .map(|k| {
            let (x, y) = (&header[2 * k], &header[2 * k + 1]);
            match (x.strip_suffix("_x"), y.strip_suffix("_y")) {
                (Some(a), Some(b)) if a == b && !a.is_empty() => Ok(a),
                _ => Err(line_1(Kind::NotKeypointColumns {
                    columns: (2 * k + 1, 2 * k + 2),
                    names: (x.clone(), y.clone()),
                })),
            }
        })
        .collect::<Result<_>>()?;
    if header.len() % 2 != 0 || names.is_empty() {
        return Err(line_1(Kind::KeypointColumns {
            columns: header.len(),
        }));
    }
    let mut rows = Vec::with_capacity(csv.rows.len());
    for row in &csv.rows {
        if row.values.len() != header.len() {
            return Err(FormatError::entry(
                path,
                "line",
                row.line,
                Kind::RowLength {
                    found: row.values.len(),
                    header: header.len(),
                },
            ));
        }
        rows.push(KeypointsRow {
            line: row.line,
            points: row
                .values
                .chunks_exact(2)
                .map(|xy| DVec2::new(xy[0], xy[1]))
                .collect(),
        });
    }
    Ok(KeypointsCsv {
        names: names.iter().map(|&n| n.to_owned()).collect(),
        rows,
    })
}
