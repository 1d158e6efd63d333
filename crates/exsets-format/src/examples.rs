//! Examples files: records, their checks, images, parts.

use std::path::{Component, Path, PathBuf};

use anyhow::{Context, Result, bail};
use exsets_core::{Example, ExampleSeq};
use glam::DVec2;
use image::RgbaImage;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::read::{array_field, check_header, check_values, parse_json, read_text, regular_file};
use crate::write::{json_to_vec, write_atomic};
use crate::{
    EXAMPLES_FORMAT, Limits, MAX_IMAGE_SIDE, MAX_PARAM_DIM, MAX_SHAPE_POINTS, PARTS_VERSION,
    VERSION,
};

/// One example as stored: parameter, contour and maybe an image path relative to the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExampleRecord {
    /// The parameter vector.
    pub param: Vec<f64>,
    /// The contour, `[x, y]` points.
    pub shape: Vec<[f64; 2]>,
    /// Image path relative to the file's directory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<String>,
}

#[derive(Serialize)]
struct ExamplesFileOut<'a> {
    format: &'a str,
    version: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    parts: Option<&'a [usize]>,
    examples: &'a [ExampleRecord],
}

/// The version to write and the `parts` field for a figure of `parts`.
pub(crate) fn parts_header(parts: &[usize]) -> (u64, Option<&[usize]>) {
    if parts.len() > 1 {
        (PARTS_VERSION, Some(parts))
    } else {
        (VERSION, None)
    }
}

/// A loaded examples file.
#[derive(Debug, Clone)]
pub struct ExamplesFile {
    /// The records as stored (image paths kept for re-saving in a model file).
    pub records: Vec<ExampleRecord>,
    /// The validated examples, images decoded.
    pub seq: ExampleSeq,
}

/// Records for `seq`, images referenced by `image_paths` (one per example) when given.
pub fn records_of(seq: &ExampleSeq, image_paths: Option<&[String]>) -> Vec<ExampleRecord> {
    seq.examples()
        .iter()
        .enumerate()
        .map(|(i, ex)| ExampleRecord {
            param: ex.param.clone(),
            shape: ex.shape.iter().map(|p| [p.x, p.y]).collect(),
            image: image_paths.and_then(|p| p.get(i).cloned()),
        })
        .collect()
}

/// Parses and checks the example records of `value` (sizes, finiteness, equal dimensions).
pub(crate) fn parse_records(path: &Path, value: &Value) -> Result<Vec<ExampleRecord>> {
    let arr = array_field(path, value, "examples")?;
    let mut records = Vec::with_capacity(arr.len());
    for (i, v) in arr.iter().enumerate() {
        let rec: ExampleRecord = serde_json::from_value(v.clone())
            .with_context(|| format!("{}: examples[{i}]", path.display()))?;
        if rec.param.is_empty() || rec.param.len() > MAX_PARAM_DIM {
            bail!(
                "{}: examples[{i}].param has {} components, expected 1..={MAX_PARAM_DIM}",
                path.display(),
                rec.param.len()
            );
        }
        if rec.shape.is_empty() || rec.shape.len() > MAX_SHAPE_POINTS {
            bail!(
                "{}: examples[{i}].shape has {} points, expected 1..={MAX_SHAPE_POINTS}",
                path.display(),
                rec.shape.len()
            );
        }
        check_values(path, &format!("examples[{i}].param"), &rec.param)?;
        let flat: Vec<f64> = rec.shape.iter().flatten().copied().collect();
        check_values(path, &format!("examples[{i}].shape (flattened)"), &flat)?;
        if let Some(first) = records.first() {
            let first: &ExampleRecord = first;
            if rec.param.len() != first.param.len() {
                bail!(
                    "{}: examples[{i}].param has dimension {}, examples[0] has {}",
                    path.display(),
                    rec.param.len(),
                    first.param.len()
                );
            }
            if rec.shape.len() != first.shape.len() {
                bail!(
                    "{}: examples[{i}].shape has {} points, examples[0] has {}",
                    path.display(),
                    rec.shape.len(),
                    first.shape.len()
                );
            }
            if rec.image.is_some() != first.image.is_some() {
                bail!(
                    "{}: examples[{i}].image: either every example names an image or none does",
                    path.display()
                );
            }
        }
        records.push(rec);
    }
    Ok(records)
}

/// Resolves an image path of a record relative to the file's directory.
fn image_path(path: &Path, index: usize, rel: &str) -> Result<PathBuf> {
    let p = Path::new(rel);
    if p.is_absolute() || p.components().any(|c| matches!(c, Component::Prefix(_))) {
        bail!(
            "{}: examples[{index}].image {rel:?} must be a path relative to the file",
            path.display()
        );
    }
    if p.components().any(|c| matches!(c, Component::ParentDir)) {
        bail!(
            "{}: examples[{index}].image {rel:?} must stay inside the file's directory (no `..`)",
            path.display()
        );
    }
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    Ok(dir.join(p))
}

/// Loads one image, checking its declared size before decoding: each side at most
/// [`MAX_IMAGE_SIDE`], and `pixels` (the file's images so far) at most
/// [`crate::MAX_TOTAL_IMAGE_PIXELS`] with it.
fn load_image(
    path: &Path,
    index: usize,
    rel: &str,
    pixels: &mut u64,
    limit: u64,
) -> Result<RgbaImage> {
    let full = image_path(path, index, rel)?;
    let ctx = || {
        format!(
            "{}: examples[{index}].image {}",
            path.display(),
            full.display()
        )
    };
    regular_file(&full).with_context(ctx)?;
    let reader = image::ImageReader::open(&full)
        .with_context(ctx)?
        .with_guessed_format()
        .with_context(ctx)?;
    let (w, h) = reader.into_dimensions().with_context(ctx)?;
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        bail!(
            "{}: image is {w}×{h}, sides are limited to {MAX_IMAGE_SIDE}",
            ctx()
        );
    }
    *pixels += u64::from(w) * u64::from(h);
    if *pixels > limit {
        bail!(
            "{}: the file's images reach {} pixels with this one, more than the limit of \
             {limit} (4 bytes each decoded): raise it with --max-image-pixels if the memory is \
             there, or split the examples over several files, or use smaller images",
            ctx(),
            *pixels
        );
    }
    Ok(image::open(&full).with_context(ctx)?.to_rgba8())
}

/// The `parts` field of a file of `version`: absent (one part), or in version
/// [`PARTS_VERSION`] an array of point counts (checked against the shapes in [`to_seq`]).
pub(crate) fn parse_parts(path: &Path, value: &Value, version: u64) -> Result<Option<Vec<usize>>> {
    let Some(field) = value.get("parts") else {
        return Ok(None);
    };
    if version < PARTS_VERSION {
        bail!(
            "{}: field `parts` needs version {PARTS_VERSION}, the file says version {version}",
            path.display()
        );
    }
    let parts: Vec<usize> = serde_json::from_value(field.clone()).with_context(|| {
        format!(
            "{}: field `parts` must be an array of point counts",
            path.display()
        )
    })?;
    if parts.is_empty() || parts.len() > MAX_SHAPE_POINTS {
        bail!(
            "{}: field `parts` has {} entries, expected 1..={MAX_SHAPE_POINTS}",
            path.display(),
            parts.len()
        );
    }
    Ok(Some(parts))
}

/// Builds the validated sequence from records, loading images within `limits`, with the
/// shapes split into `parts` when given.
pub(crate) fn to_seq(
    path: &Path,
    records: &[ExampleRecord],
    parts: Option<Vec<usize>>,
    limits: Limits,
) -> Result<ExampleSeq> {
    let mut examples = Vec::with_capacity(records.len());
    let mut pixels = 0;
    for (i, rec) in records.iter().enumerate() {
        let shape = rec.shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
        let mut ex = Example::new(rec.param.clone(), shape);
        if let Some(rel) = &rec.image {
            ex = ex.with_image(load_image(path, i, rel, &mut pixels, limits.image_pixels)?);
        }
        examples.push(ex);
    }
    let seq = ExampleSeq::new(examples).with_context(|| format!("{}: examples", path.display()))?;
    match parts {
        Some(parts) => seq
            .with_parts(parts)
            .with_context(|| format!("{}: field `parts`", path.display())),
        None => Ok(seq),
    }
}

/// Loads and validates an examples file.
///
/// # Errors
/// Unreadable or oversized file, invalid JSON, wrong `format`/`version`, a bad example (the
/// message names its index and field), a missing or undecodable image.
pub fn load_examples(path: &Path) -> Result<ExamplesFile> {
    load_examples_with(path, Limits::default())
}

/// [`load_examples`] under `limits`.
///
/// # Errors
/// As [`load_examples`].
pub fn load_examples_with(path: &Path, limits: Limits) -> Result<ExamplesFile> {
    examples_from_str_with(path, &read_text(path)?, limits)
}

/// Parses and validates the text of an examples file; `path` names it in messages and is
/// where image paths are resolved from.
///
/// # Errors
/// As [`load_examples`], less the reading.
pub fn examples_from_str(path: &Path, text: &str) -> Result<ExamplesFile> {
    examples_from_str_with(path, text, Limits::default())
}

/// [`examples_from_str`] under `limits`.
///
/// # Errors
/// As [`examples_from_str`].
pub fn examples_from_str_with(path: &Path, text: &str, limits: Limits) -> Result<ExamplesFile> {
    let value = parse_json(path, text)?;
    let version = check_header(path, &value, EXAMPLES_FORMAT, PARTS_VERSION)?;
    let parts = parse_parts(path, &value, version)?;
    let records = parse_records(path, &value)?;
    let seq = to_seq(path, &records, parts, limits)?;
    Ok(ExamplesFile { records, seq })
}

/// The bytes [`save_examples`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn examples_to_vec(records: &[ExampleRecord], parts: &[usize]) -> Result<Vec<u8>> {
    let (version, parts) = parts_header(parts);
    json_to_vec(&ExamplesFileOut {
        format: EXAMPLES_FORMAT,
        version,
        parts,
        examples: records,
    })
}

/// Saves an examples file of a figure made of `parts` ([`ExampleSeq::parts`]): version 1
/// for one part, [`PARTS_VERSION`] with a `parts` field for more.
///
/// # Errors
/// As [`write_atomic`].
pub fn save_examples(path: &Path, records: &[ExampleRecord], parts: &[usize]) -> Result<()> {
    let bytes = examples_to_vec(records, parts)?;
    write_atomic(path, |w| Ok(w.write_all(&bytes)?))
}
