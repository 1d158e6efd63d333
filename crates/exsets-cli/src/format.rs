//! The versioned JSON file formats (examples, model, queries) and their checked loading and
//! atomic saving. The formats are described in the crate README.
//!
//! Every `load_*` function reads a file and hands its text to the matching `*_from_str`
//! function, which does all the checking; the path given to those only names the file in
//! messages and anchors relative image paths. The `*_to_vec` functions give the exact bytes
//! the `save_*` functions write.

use std::io::{BufWriter, Read, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result, anyhow, bail};
use exsets_core::{Example, ExampleSeq, LearnedSets, SetModel};
use glam::DVec2;
use image::RgbaImage;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// `format` of an examples file.
pub const EXAMPLES_FORMAT: &str = "exsets-examples";
/// `format` of a model file.
pub const MODEL_FORMAT: &str = "exsets-model";
/// `format` of a queries file.
pub const QUERIES_FORMAT: &str = "exsets-queries";
/// The version of the queries file, the synthesis output and the bench's external file, and
/// of examples and model files whose figure is one part (the only kind before parts).
pub const VERSION: u64 = 1;
/// The version of examples and model files that give `parts`: the point count of each part
/// of the shapes, in draw order. Files of [`VERSION`] (one part) are read as before, and a
/// one-part figure is still written as version 1.
pub const PARTS_VERSION: u64 = 2;

/// Files larger than this are refused before reading (1 GiB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;
/// At most this many examples (or queries) in one file.
pub const MAX_EXAMPLES: usize = 1_000_000;
/// At most this many parameter components.
pub const MAX_PARAM_DIM: usize = 1_024;
/// At most this many contour points per shape.
pub const MAX_SHAPE_POINTS: usize = 100_000;
/// Images larger than this on a side are refused before decoding.
pub const MAX_IMAGE_SIDE: u32 = 16_384;
/// At most this many image pixels over all the images of one file (2 GiB decoded as RGBA),
/// checked from each image's header before it is decoded.
pub const MAX_TOTAL_IMAGE_PIXELS: u64 = 1 << 29;

/// What a file may make the program decode, where the caller may choose (the fixed limits
/// are the `MAX_*` constants).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// At most this many image pixels over all the images of one file (4 bytes each decoded);
    /// [`MAX_TOTAL_IMAGE_PIXELS`] by default (`--max-image-pixels` on the command line).
    pub image_pixels: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            image_pixels: MAX_TOTAL_IMAGE_PIXELS,
        }
    }
}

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

#[derive(Serialize)]
struct ModelFileOut<'a> {
    format: &'a str,
    version: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    parts: Option<&'a [usize]>,
    examples: &'a [ExampleRecord],
    learned: &'a LearnedSets,
}

/// The version to write and the `parts` field for a figure of `parts`.
fn parts_header(parts: &[usize]) -> (u64, Option<&[usize]>) {
    if parts.len() > 1 {
        (PARTS_VERSION, Some(parts))
    } else {
        (VERSION, None)
    }
}

#[derive(Serialize)]
struct QueriesFileOut<'a> {
    format: &'a str,
    version: u64,
    queries: &'a [Vec<f64>],
}

/// A loaded examples file.
#[derive(Debug, Clone)]
pub struct ExamplesFile {
    /// The records as stored (image paths kept for re-saving in a model file).
    pub records: Vec<ExampleRecord>,
    /// The validated examples, images decoded.
    pub seq: ExampleSeq,
}

/// A loaded model file: its examples, the learned sets, and the query-time model.
pub struct ModelFile {
    /// The validated examples.
    pub seq: ExampleSeq,
    /// The learned sets.
    pub learned: LearnedSets,
    /// The query-time model rebuilt from them.
    pub model: SetModel,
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

/// Reads `path` as text after checking its size ([`MAX_FILE_BYTES`]), naming the file in
/// every error. With the `*_from_str` functions, for callers that look at a file before
/// choosing its loader.
///
/// # Errors
/// A file that cannot be opened or read, is larger than the limit, or is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let meta = regular_file(path)?;
    if meta.len() > MAX_FILE_BYTES {
        bail!(
            "{}: file is {} bytes, more than the limit of {MAX_FILE_BYTES}",
            path.display(),
            meta.len()
        );
    }
    // The read is bounded too: a file that grows while it is read stops at the limit.
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .with_context(|| format!("{}: cannot open", path.display()))?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        bail!(
            "{}: file grew past the limit of {MAX_FILE_BYTES} bytes while it was read",
            path.display()
        );
    }
    String::from_utf8(bytes).map_err(|e| {
        anyhow!(
            "{}: cannot read: stream did not contain valid UTF-8 ({e})",
            path.display()
        )
    })
}

/// The metadata of `path` when it is a regular file (after symbolic links). A device (such as
/// `/dev/zero`), a FIFO (whose open would wait for a writer) or a directory is refused before
/// it is opened.
fn regular_file(path: &Path) -> Result<std::fs::Metadata> {
    let meta =
        std::fs::metadata(path).with_context(|| format!("{}: cannot open", path.display()))?;
    if !meta.is_file() {
        bail!("{}: is {}; give a file", path.display(), not_a_file(&meta));
    }
    Ok(meta)
}

/// What a path that is not a regular file names, for messages.
fn not_a_file(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file (a device, FIFO or socket)"
    }
}

/// Parses `text` (the content of `path`) as JSON, naming the file in the error. An object
/// that repeats a key is an error (serde_json would keep the last value silently).
fn parse_json(path: &Path, text: &str) -> Result<Value> {
    serde_json::from_str::<Unique>(text)
        .map(|u| u.0)
        .with_context(|| format!("{}: not valid JSON", path.display()))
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
fn check_header(path: &Path, value: &Value, format: &str, newest: u64) -> Result<u64> {
    let obj = value
        .as_object()
        .ok_or_else(|| anyhow!("{}: top level must be a JSON object", path.display()))?;
    match obj.get("format").and_then(Value::as_str) {
        Some(f) if f == format => {}
        Some(f) => bail!(
            "{}: field `format` is {f:?}, expected {format:?}",
            path.display()
        ),
        None => bail!("{}: field `format` missing or not a string", path.display()),
    }
    match obj.get("version").and_then(Value::as_u64) {
        Some(v) if (VERSION..=newest).contains(&v) => Ok(v),
        Some(v) if newest == VERSION => bail!(
            "{}: field `version` is {v}, this program reads version {VERSION}",
            path.display()
        ),
        Some(v) => bail!(
            "{}: field `version` is {v}, this program reads versions {VERSION} to {newest}",
            path.display()
        ),
        None => bail!(
            "{}: field `version` missing or not a non-negative integer",
            path.display()
        ),
    }
}

/// The array under `field`, checked against [`MAX_EXAMPLES`].
fn array_field<'a>(path: &Path, value: &'a Value, field: &str) -> Result<&'a Vec<Value>> {
    let arr = value.get(field).and_then(Value::as_array).ok_or_else(|| {
        anyhow!(
            "{}: field `{field}` missing or not an array",
            path.display()
        )
    })?;
    if arr.is_empty() {
        bail!("{}: field `{field}` is empty", path.display());
    }
    if arr.len() > MAX_EXAMPLES {
        bail!(
            "{}: field `{field}` has {} entries, more than the limit of {MAX_EXAMPLES}",
            path.display(),
            arr.len()
        );
    }
    Ok(arr)
}

/// Checks that every value is finite, naming the first that is not.
fn check_values(path: &Path, at: &str, values: &[f64]) -> Result<()> {
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        bail!("{}: {at}[{i}] is not finite ({v})", path.display());
    }
    Ok(())
}

/// Parses and checks the example records of `value` (sizes, finiteness, equal dimensions).
fn parse_records(path: &Path, value: &Value) -> Result<Vec<ExampleRecord>> {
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
/// [`MAX_TOTAL_IMAGE_PIXELS`] with it.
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
fn parse_parts(path: &Path, value: &Value, version: u64) -> Result<Option<Vec<usize>>> {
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
fn to_seq(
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

/// Checks that `learned` refers only to examples and sets that exist.
fn check_learned(path: &Path, learned: &LearnedSets, seq: &ExampleSeq) -> Result<()> {
    let n = seq.len();
    if learned.example_count() != n {
        bail!(
            "{}: learned sets were learned from {} examples, the file has {n}",
            path.display(),
            learned.example_count()
        );
    }
    if learned.sets().is_empty() {
        bail!("{}: learned.sets is empty", path.display());
    }
    learned
        .params()
        .clone()
        .check()
        .with_context(|| format!("{}: learned.params", path.display()))?;
    let sets = learned.sets().len();
    for (s, set) in learned.sets().iter().enumerate() {
        for (field, ids) in [
            ("members", set.members()),
            ("hull_members", set.hull_members()),
        ] {
            if ids.is_empty() {
                bail!("{}: learned.sets[{s}].{field} is empty", path.display());
            }
            if let Some((k, &m)) = ids.iter().enumerate().find(|(_, m)| **m >= n) {
                bail!(
                    "{}: learned.sets[{s}].{field}[{k}] = {m} is not an example index (< {n})",
                    path.display()
                );
            }
        }
        if set.region().dim() != seq.param_dim() || set.median_param().len() != seq.param_dim() {
            bail!(
                "{}: learned.sets[{s}] has dimension {}, the examples have {}",
                path.display(),
                set.region().dim(),
                seq.param_dim()
            );
        }
        check_values(
            path,
            &format!("learned.sets[{s}].median_param"),
            set.median_param(),
        )?;
        if !set.interior_error().is_finite() {
            bail!(
                "{}: learned.sets[{s}].interior_error is not finite",
                path.display()
            );
        }
        if let Some(&a) = learned.adjacent(s).iter().find(|&&a| a >= sets) {
            bail!(
                "{}: learned.adjacency[{s}] names set {a}, there are {sets}",
                path.display()
            );
        }
    }
    Ok(())
}

/// Loads and validates a model file and rebuilds the query-time model.
///
/// # Errors
/// As [`load_examples`], plus a `learned` value that does not parse or does not match the
/// examples, or a set network that cannot be fitted.
pub fn load_model(path: &Path) -> Result<ModelFile> {
    load_model_with(path, Limits::default())
}

/// [`load_model`] under `limits`.
///
/// # Errors
/// As [`load_model`].
pub fn load_model_with(path: &Path, limits: Limits) -> Result<ModelFile> {
    model_from_str_with(path, &read_text(path)?, limits)
}

/// Parses and validates the text of a model file and rebuilds the query-time model; `path`
/// as for [`examples_from_str`].
///
/// # Errors
/// As [`load_model`], less the reading.
pub fn model_from_str(path: &Path, text: &str) -> Result<ModelFile> {
    model_from_str_with(path, text, Limits::default())
}

/// [`model_from_str`] under `limits`.
///
/// # Errors
/// As [`model_from_str`].
pub fn model_from_str_with(path: &Path, text: &str, limits: Limits) -> Result<ModelFile> {
    let value = parse_json(path, text)?;
    let version = check_header(path, &value, MODEL_FORMAT, PARTS_VERSION)?;
    let parts = parse_parts(path, &value, version)?;
    let records = parse_records(path, &value)?;
    let learned_value = value
        .get("learned")
        .ok_or_else(|| anyhow!("{}: field `learned` missing", path.display()))?;
    let learned: LearnedSets = serde_json::from_value(learned_value.clone())
        .with_context(|| format!("{}: field `learned`", path.display()))?;
    let seq = to_seq(path, &records, parts, limits)?;
    check_learned(path, &learned, &seq)?;
    let model = SetModel::new(&seq, &learned)
        .with_context(|| format!("{}: rebuilding the set model", path.display()))?;
    Ok(ModelFile {
        seq,
        learned,
        model,
    })
}

/// Loads a queries file: `{"format": "exsets-queries", "version": 1, "queries": [[..], ..]}`,
/// each query of dimension `dim`.
///
/// # Errors
/// As [`load_examples`]; a query of another dimension or with a non-finite value.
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

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed and
/// synced, then renamed over `path`. On error nothing is left at `path` (nor the temporary).
/// A `path` that names a symbolic link writes the file it points to (the link stays); one that
/// names a directory, device, FIFO or socket is refused.
///
/// # Errors
/// Any I/O failure, naming `path`.
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    write_atomic_then(path, write, |_, _| {})
}

/// [`write_atomic`], calling `renamed` with the registry of [`unfinished`] outputs and the
/// written path in the same step as the rename (so no interrupt falls between them); returns
/// what `renamed` returns.
fn write_atomic_then<T>(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<()>,
    renamed: impl FnOnce(&mut Vec<PathBuf>, &Path) -> T,
) -> Result<T> {
    let target = output_target(path)?;
    let path = target.as_path();
    let dir = directory_of(path);
    let ctx = || format!("{}: cannot write", path.display());
    let mut builder = tempfile::Builder::new();
    builder.prefix(".exsets-").suffix(".tmp");
    // Ordinary permissions for an output file (tempfile's default is owner-only).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    // Created and registered as one step against an interrupt (see [`UNFINISHED`]).
    let (tmp, _unfinished) = {
        let mut list = unfinished_list();
        let tmp = builder.tempfile_in(dir).with_context(ctx)?;
        let guard = register(&mut list, tmp.path().to_path_buf());
        (tmp, guard)
    };
    {
        let mut w = BufWriter::new(tmp.as_file());
        write(&mut w).with_context(ctx)?;
        w.flush().with_context(ctx)?;
    }
    tmp.as_file().sync_all().with_context(ctx)?;
    let mut list = unfinished_list();
    tmp.persist(path).map_err(|e| e.error).with_context(ctx)?;
    Ok(renamed(&mut list, path))
}

/// Outputs under way: temporary files of [`write_atomic`], and whatever a command registers
/// with [`unfinished`] until it is complete. Its lock also serialises [`write_atomic`]'s
/// creating and renaming of a temporary file with [`exit_removing_unfinished`], so that an
/// interrupt never falls between a file's appearing and its registration.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unfinished_list() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Keeps `path` registered as unfinished output until dropped (see
/// [`exit_removing_unfinished`]).
#[derive(Debug)]
#[must_use = "the path is unregistered when the guard drops"]
pub struct Unfinished {
    path: PathBuf,
}

/// Registers `path` (a file or a folder, existing or about to be written) as output under
/// way.
pub fn unfinished(path: PathBuf) -> Unfinished {
    register(&mut unfinished_list(), path)
}

/// Adds `path` to the locked registry `list`, returning its guard.
fn register(list: &mut Vec<PathBuf>, path: PathBuf) -> Unfinished {
    list.push(path.clone());
    Unfinished { path }
}

impl Drop for Unfinished {
    fn drop(&mut self) {
        let mut list = unfinished_list();
        if let Some(k) = list.iter().rposition(|p| *p == self.path) {
            list.swap_remove(k);
        }
    }
}

/// Removes every registered output (files, and folders with what they hold). Errors are
/// ignored.
fn remove_all(list: &mut Vec<PathBuf>) {
    for path in list.drain(..) {
        if path.is_dir() {
            let _ = std::fs::remove_dir_all(&path);
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// For the binary's Ctrl-C / SIGTERM handler: removes every output still under way and exits
/// with `code`, holding the registry, so that no save completes or starts in between: an
/// interrupted command leaves no temporary file and no half-written output behind.
pub fn exit_removing_unfinished(code: i32) -> ! {
    let mut list = unfinished_list();
    remove_all(&mut list);
    std::process::exit(code)
}

/// Checks, before any work, that [`write_atomic`] can be asked to write `path`: its directory
/// exists and it names no directory, device, FIFO or socket (a link is followed).
///
/// # Errors
/// A missing directory or a target that is not a regular file, naming `path`.
pub fn check_output(path: &Path) -> Result<()> {
    let target = output_target(path)?;
    let dir = directory_of(&target);
    if !dir.is_dir() {
        bail!(
            "{}: cannot write: directory {} does not exist",
            target.display(),
            dir.display()
        );
    }
    Ok(())
}

/// The file an output `path` writes: the end of its chain of symbolic links (a link stays; the
/// file it names is written), which must be a regular file or not exist yet. Replacing a
/// device node, a FIFO or a directory by a regular file would break what the name stood for
/// (`--out /dev/null` as root).
fn output_target(path: &Path) -> Result<PathBuf> {
    let target = link_target(path)?;
    if let Ok(meta) = std::fs::symlink_metadata(&target)
        && !meta.is_file()
    {
        bail!(
            "{}: is {}; refusing to replace it",
            target.display(),
            not_a_file(&meta)
        );
    }
    Ok(target)
}

/// The directory `path` is in (`.` for a bare file name).
pub fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// The path a chain of symbolic links at `path` ends at (which need not exist yet).
fn link_target(path: &Path) -> Result<PathBuf> {
    let mut at = path.to_path_buf();
    // As the kernel does (`ELOOP`), give up on a chain this long: it is a loop.
    for _ in 0..40 {
        match std::fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let next = std::fs::read_link(&at)
                    .with_context(|| format!("{}: cannot read the link", at.display()))?;
                at = match at.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(at),
        }
    }
    bail!("{}: too many levels of symbolic links", path.display())
}

/// `value` as the bytes of a file: compact JSON and a newline.
fn json_to_vec<T: Serialize>(value: &T) -> Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Saves `value` as JSON, atomically.
fn save_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let bytes = json_to_vec(value)?;
    write_atomic(path, |w| Ok(w.write_all(&bytes)?))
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

/// The bytes [`save_model`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn model_to_vec(
    records: &[ExampleRecord],
    parts: &[usize],
    learned: &LearnedSets,
) -> Result<Vec<u8>> {
    let (version, parts) = parts_header(parts);
    json_to_vec(&ModelFileOut {
        format: MODEL_FORMAT,
        version,
        parts,
        examples: records,
        learned,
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

/// Saves a model file, with `parts` as for [`save_examples`].
///
/// # Errors
/// As [`write_atomic`].
pub fn save_model(
    path: &Path,
    records: &[ExampleRecord],
    parts: &[usize],
    learned: &LearnedSets,
) -> Result<()> {
    let bytes = model_to_vec(records, parts, learned)?;
    write_atomic(path, |w| Ok(w.write_all(&bytes)?))
}

/// Saves a queries file.
///
/// # Errors
/// As [`write_atomic`].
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

/// Saves any serializable value as JSON, atomically.
///
/// # Errors
/// As [`write_atomic`].
pub fn save_value<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    save_json(path, value)
}

/// Saves a PNG atomically.
///
/// # Errors
/// As [`write_atomic`], or an encoding failure.
pub fn save_png(path: &Path, image: &RgbaImage) -> Result<()> {
    write_atomic(path, |w| write_png(w, image))
}

/// [`save_png`] for one of several outputs of a command: the PNG stays registered as
/// unfinished (an interrupt removes it, see [`exit_removing_unfinished`]) until the guard
/// drops, when the command is done.
///
/// # Errors
/// As [`save_png`].
pub fn save_png_unfinished(path: &Path, image: &RgbaImage) -> Result<Unfinished> {
    write_atomic_then(
        path,
        |w| write_png(w, image),
        |list, written| register(list, written.to_path_buf()),
    )
}

fn write_png(w: &mut dyn Write, image: &RgbaImage) -> Result<()> {
    let mut buf = std::io::Cursor::new(Vec::new());
    image.write_to(&mut buf, image::ImageFormat::Png)?;
    w.write_all(buf.get_ref())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    const GOOD: &str = r#"{"format":"exsets-examples","version":1,"examples":[
        {"param":[0,0],"shape":[[0,0],[1,1]]},{"param":[1,0],"shape":[[1,0],[2,1]]}]}"#;

    /// A repeated key is an error, at any depth, not a silent "last one wins".
    #[test]
    fn a_repeated_key_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let top = GOOD.replacen(r#""version":1"#, r#""version":1,"version":1"#, 1);
        let inner = GOOD.replacen(r#""param":[0,0]"#, r#""param":[0,0],"param":[5,5]"#, 1);
        for (name, text) in [("top.json", top), ("inner.json", inner)] {
            let p = write(dir.path(), name, &text);
            let err = format!("{:#}", load_examples(&p).unwrap_err());
            assert!(err.contains(name) && err.contains("duplicate key"), "{err}");
        }
        // Without repeats the same text loads.
        assert!(load_examples(&write(dir.path(), "good.json", GOOD)).is_ok());
    }

    /// Images are budgeted over the whole file, from their headers, before decoding.
    #[test]
    fn the_images_of_a_file_share_one_pixel_budget() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["a.png", "b.png"] {
            save_png(&dir.path().join(name), &RgbaImage::new(8, 8)).unwrap();
        }
        let records: Vec<ExampleRecord> = ["a.png", "b.png"]
            .iter()
            .enumerate()
            .map(|(i, name)| ExampleRecord {
                param: vec![i as f64, 0.0],
                shape: vec![[0.0, 0.0], [1.0, 1.0]],
                image: Some((*name).to_owned()),
            })
            .collect();
        let path = dir.path().join("ex.json");
        let within = |image_pixels| to_seq(&path, &records, None, Limits { image_pixels });
        assert!(within(128).is_ok());
        let err = format!("{:#}", within(100).unwrap_err());
        assert!(
            err.contains("examples[1].image")
                && err.contains("128 pixels")
                && err.contains("limit of 100"),
            "{err}"
        );
    }

    /// A device, a FIFO or a directory is refused before it is opened (a FIFO's open would
    /// wait for a writer for ever), and so is an image path that leaves the file's directory.
    #[test]
    fn only_regular_files_are_read() {
        let err = format!("{:#}", read_text(Path::new("/dev/zero")).unwrap_err());
        assert!(
            err.contains("/dev/zero") && err.contains("not a regular file"),
            "{err}"
        );
        let dir = tempfile::tempdir().unwrap();
        let err = format!("{:#}", read_text(dir.path()).unwrap_err());
        assert!(err.contains("a directory"), "{err}");
        #[cfg(unix)]
        {
            let fifo = dir.path().join("pipe");
            let made = std::process::Command::new("mkfifo").arg(&fifo).status();
            if made.is_ok_and(|s| s.success()) {
                let err = format!("{:#}", read_text(&fifo).unwrap_err());
                assert!(err.contains("not a regular file"), "{err}");
            }
        }
        let up = r#"{"format":"exsets-examples","version":1,"examples":[
            {"param":[0,0],"shape":[[0,0],[1,1]],"image":"../x.png"},
            {"param":[1,0],"shape":[[1,0],[2,1]],"image":"../x.png"}]}"#;
        let p = write(dir.path(), "up.json", up);
        let err = format!("{:#}", load_examples(&p).unwrap_err());
        assert!(
            err.contains("examples[0].image") && err.contains("inside the file's directory"),
            "{err}"
        );
    }

    #[test]
    fn a_good_file_loads_and_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "a.json", GOOD);
        let f = load_examples(&p).unwrap();
        assert_eq!(f.seq.len(), 2);
        let q = dir.path().join("b.json");
        save_examples(&q, &f.records, f.seq.parts()).unwrap();
        let g = load_examples(&q).unwrap();
        assert_eq!(g.records, f.records);
        // One part: written as version 1, byte for byte what older programs read.
        assert!(
            std::fs::read_to_string(&q)
                .unwrap()
                .contains("\"version\":1,")
        );
    }

    #[test]
    fn parts_need_version_2_and_add_up_to_the_shape() {
        let dir = tempfile::tempdir().unwrap();
        let four = r#"{"format":"exsets-examples","version":2,"parts":[3,3],"examples":[
            {"param":[0,0],"shape":[[0,0],[1,0],[0,1],[5,5],[6,5],[5,6]]},
            {"param":[1,0],"shape":[[1,0],[2,0],[1,1],[6,5],[7,5],[6,6]]}]}"#;
        let p = write(dir.path(), "parts.json", four);
        let f = load_examples(&p).unwrap();
        assert_eq!(f.seq.parts(), [3, 3]);
        let bytes = examples_to_vec(&f.records, f.seq.parts()).unwrap();
        let text = std::str::from_utf8(&bytes).unwrap();
        assert!(text.starts_with(r#"{"format":"exsets-examples","version":2,"parts":[3,3],"#));
        let again = examples_from_str(&p, text).unwrap();
        assert_eq!(again.seq, f.seq);
        for (text, needle) in [
            (
                four.replace("\"version\":2", "\"version\":1"),
                "`parts` needs version 2",
            ),
            (four.replace("[3,3]", "[3,4]"), "parts hold 7 points in all"),
            (four.replace("[3,3]", "[4,2]"), "parts[1] has 2 points"),
            (four.replace("[3,3]", "[]"), "`parts` has 0 entries"),
            (four.replace("[3,3]", "[3,-3]"), "`parts` must be an array"),
        ] {
            let p = write(dir.path(), "bad.json", &text);
            let msg = format!("{:#}", load_examples(&p).unwrap_err());
            assert!(msg.contains(needle), "{needle:?} not in {msg:?}");
            assert!(msg.contains("bad.json"), "{msg}");
        }
    }

    /// Regression (fuzz target `examples_file`): serde_json's default float parser read this
    /// value one ulp off, so a saved file did not load back to the values saved.
    #[test]
    fn numbers_load_back_exactly() {
        let v = -2.380_607_778_672_297_4e-258;
        let records = vec![ExampleRecord {
            param: vec![v, 1.0],
            shape: vec![[v, 0.1]],
            image: None,
        }];
        let bytes = examples_to_vec(&records, &[1]).unwrap();
        let text = std::str::from_utf8(&bytes).unwrap();
        let f = examples_from_str(Path::new("a.json"), text).unwrap();
        assert_eq!(f.records[0].param[0].to_bits(), v.to_bits());
        assert_eq!(examples_to_vec(&f.records, f.seq.parts()).unwrap(), bytes);
    }

    #[test]
    fn errors_name_the_field_and_index() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            (GOOD.replace("\"version\":1", "\"version\":3"), "version"),
            (GOOD.replace("exsets-examples", "exsets-model"), "format"),
            // serde_json refuses an overflowing number itself, with line and column.
            (
                GOOD.replace("[1,0],\"shape\"", "[1e999,0],\"shape\""),
                "number out of range at line 2",
            ),
            (
                GOOD.replace("[1,0],\"shape\"", "[1,0,3],\"shape\""),
                "examples[1].param",
            ),
            (
                GOOD.replace("[[1,0],[2,1]]", "[[1,0]]"),
                "examples[1].shape",
            ),
            (GOOD[..40].to_owned(), "not valid JSON"),
        ];
        for (text, needle) in cases {
            let p = write(dir.path(), "bad.json", &text);
            let msg = format!("{:#}", load_examples(&p).unwrap_err());
            assert!(msg.contains(needle), "{needle:?} not in {msg:?}");
            assert!(msg.contains("bad.json"), "{msg}");
        }
    }

    #[test]
    fn an_oversized_file_is_refused_before_reading() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("huge.json");
        // Sparse: no disk is used.
        std::fs::File::create(&p)
            .unwrap()
            .set_len(MAX_FILE_BYTES + 1)
            .unwrap();
        let msg = format!("{:#}", load_examples(&p).unwrap_err());
        assert!(
            msg.contains("more than the limit") && msg.contains("huge.json"),
            "{msg}"
        );
    }

    #[test]
    fn unfinished_outputs_are_registered_until_done_and_removed_whole() {
        let dir = tempfile::tempdir().unwrap();
        let (file, folder, done) = (
            dir.path().join("part.tmp"),
            dir.path().join("images.tmp"),
            dir.path().join("done.png"),
        );
        std::fs::write(&file, b"half").unwrap();
        std::fs::create_dir(&folder).unwrap();
        std::fs::write(folder.join("000000.png"), b"x").unwrap();
        std::fs::write(&done, b"whole").unwrap();
        let mine = || -> Vec<PathBuf> {
            let mut v: Vec<PathBuf> = unfinished_list()
                .iter()
                .filter(|p| p.starts_with(dir.path()))
                .cloned()
                .collect();
            v.sort();
            v
        };
        let guards = [unfinished(file.clone()), unfinished(folder.clone())];
        // A guard that dropped: its output was finished.
        drop(unfinished(done.clone()));
        assert_eq!(mine(), vec![folder.clone(), file.clone()]);
        // What the interrupt handler does with the list (the global one is other tests' too).
        remove_all(&mut mine());
        assert!(!file.exists() && !folder.exists() && done.exists());
        drop(guards);
        assert!(mine().is_empty());
        // A PNG saved as one of several outputs stays registered until its guard drops.
        let png = dir.path().join("frame.png");
        let guard = save_png_unfinished(&png, &RgbaImage::new(2, 2)).unwrap();
        assert!(png.is_file() && mine() == vec![png.clone()]);
        drop(guard);
        assert!(png.is_file() && mine().is_empty());
    }

    #[test]
    fn a_failed_write_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.json");
        let r = write_atomic(&p, |w| {
            w.write_all(b"partial")?;
            bail!("boom")
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn csv_queries_accept_a_header_and_check_dimensions() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(dir.path(), "q.csv", "x,y\n1,2\n\n3,4\n");
        assert_eq!(
            load_queries_csv(&p, 2).unwrap(),
            vec![vec![1.0, 2.0], vec![3.0, 4.0]]
        );
        let msg = format!("{:#}", load_queries_csv(&p, 3).unwrap_err());
        assert!(msg.contains("line 2"), "{msg}");
    }
}
