//! Examples files: records, their checks, parts, and saving.

use std::path::Path;

use exsets_core::{Example, ExampleSeq};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::images::ImageFiles;
use crate::read::check_values;
use crate::write::{check_readable_size, json_to_vec, write_atomic};
use crate::{EXAMPLES_FORMAT, MAX_PARAM_DIM, MAX_SHAPE_POINTS, PARTS_VERSION, VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// One example as stored: parameter, contour and maybe an image path relative to the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExampleRecord {
    /// The parameter vector.
    pub param: Vec<f64>,
    /// The contour, `[x, y]` points.
    #[serde(deserialize_with = "points")]
    pub shape: Vec<[f64; 2]>,
    /// Image path relative to the file's directory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<String>,
}

/// `[x, y]` points, a point of another length refused by its length (serde's arrays, read
/// from a stream, would call the rest of the point trailing characters).
fn points<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    struct Point([f64; 2]);

    impl<'de> Deserialize<'de> for Point {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_seq(PointVisitor)
        }
    }

    struct PointVisitor;

    impl<'de> serde::de::Visitor<'de> for PointVisitor {
        type Value = Point;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a point [x, y]")
        }

        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Point, A::Error> {
            let mut xy = [0.0; 2];
            let mut len = 0;
            while let Some(v) = seq.next_element::<f64>()? {
                if let Some(c) = xy.get_mut(len) {
                    *c = v;
                }
                len += 1;
            }
            if len == 2 {
                Ok(Point(xy))
            } else {
                Err(serde::de::Error::invalid_length(len, &self))
            }
        }
    }

    let points: Vec<Point> = Deserialize::deserialize(d)?;
    Ok(points.into_iter().map(|p| p.0).collect())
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

/// A loaded examples file ([`crate::Load::examples`]).
#[derive(Debug, Clone)]
pub struct ExamplesFile {
    /// The records as stored (image paths kept for re-saving in a model file).
    pub records: Vec<ExampleRecord>,
    /// The validated examples, images decoded (unless they were deferred).
    pub seq: ExampleSeq,
    /// The examples' images, checked; with [`crate::Load::defer_images`], the seq carries
    /// none and [`ImageFiles::load`] decodes the ones asked for.
    pub images: ImageFiles,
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

/// Checks record `i` as read (sizes, finiteness, and against the first record `first`:
/// equal dimensions, images on all or none).
pub(crate) fn check_record(
    path: &Path,
    i: usize,
    rec: &ExampleRecord,
    first: Option<&ExampleRecord>,
) -> Result<()> {
    let at = |field, kind| FormatError::entry(path, field, i, kind);
    if rec.param.is_empty() || rec.param.len() > MAX_PARAM_DIM {
        return Err(at(
            "examples.param",
            Kind::Components {
                found: rec.param.len(),
                max: MAX_PARAM_DIM,
            },
        ));
    }
    if rec.shape.is_empty() || rec.shape.len() > MAX_SHAPE_POINTS {
        return Err(at(
            "examples.shape",
            Kind::Count {
                what: "points",
                found: rec.shape.len(),
                max: MAX_SHAPE_POINTS,
            },
        ));
    }
    check_values(&rec.param).map_err(|kind| at("examples.param", kind))?;
    if let Some((point, &[x, y])) = rec
        .shape
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(at("examples.shape", Kind::NonFinitePoint { point, x, y }));
    }
    if let Some(first) = first {
        if rec.param.len() != first.param.len() {
            return Err(at(
                "examples.param",
                Kind::DimensionMismatch {
                    found: rec.param.len(),
                    first: first.param.len(),
                },
            ));
        }
        if rec.shape.len() != first.shape.len() {
            return Err(at(
                "examples.shape",
                Kind::PointsMismatch {
                    found: rec.shape.len(),
                    first: first.shape.len(),
                },
            ));
        }
        if rec.image.is_some() != first.image.is_some() {
            return Err(at("examples.image", Kind::ImagesMixed));
        }
    }
    Ok(())
}

/// Rewrites the records' image paths, relative to the file `from`, to name the same images
/// relative to the file `to`: for an output written to another folder than its input's. A
/// file names its images inside its own folder (no `..`), so `to`'s folder must hold them.
///
/// # Errors
/// A folder that cannot be resolved, or an image outside `to`'s folder
/// ([`Kind::ImagesOutside`]), naming `to`.
pub fn relocate_images(records: &mut [ExampleRecord], from: &Path, to: &Path) -> Result<()> {
    if records.iter().all(|r| r.image.is_none()) {
        return Ok(());
    }
    let folder = |file: &Path| {
        std::fs::canonicalize(crate::directory_of(file))
            .map_err(|e| FormatError::file(to, Kind::Open(e)))
    };
    let (source, target) = (folder(from)?, folder(to)?);
    if source == target {
        return Ok(());
    }
    for (i, record) in records.iter_mut().enumerate() {
        let Some(image) = &mut record.image else {
            continue;
        };
        let full = source.join(&*image);
        let outside = || {
            FormatError::entry(
                to,
                "examples.image",
                i,
                Kind::ImagesOutside {
                    image: full.clone(),
                    folder: target.clone(),
                },
            )
        };
        let inside = full.strip_prefix(&target).map_err(|_| outside())?;
        *image = inside
            .components()
            .map(|c| c.as_os_str().to_str())
            .collect::<Option<Vec<_>>>()
            .ok_or_else(outside)?
            .join("/");
    }
    Ok(())
}

/// The `parts` a file of `version` gives: none, or in version [`PARTS_VERSION`] point counts
/// (checked against the shapes in [`to_seq`]).
pub(crate) fn check_parts(
    path: &Path,
    parts: Option<Vec<usize>>,
    version: u64,
) -> Result<Option<Vec<usize>>> {
    if parts.is_some() && version < PARTS_VERSION {
        let needs = PARTS_VERSION;
        return Err(FormatError::field(
            path,
            "parts",
            Kind::PartsVersion { needs, version },
        ));
    }
    Ok(parts)
}

/// Builds the validated sequence from records, decoding their images from `images` (checked
/// already: every image's header and the budget first, then the decoding; none without them),
/// with the shapes split into `parts` when given.
pub(crate) fn to_seq(
    path: &Path,
    records: &[ExampleRecord],
    parts: Option<Vec<usize>>,
    images: Option<&ImageFiles>,
) -> Result<ExampleSeq> {
    let images = images.filter(|files| !files.is_empty());
    let mut examples = Vec::with_capacity(records.len());
    for (i, rec) in records.iter().enumerate() {
        let shape = rec.shape.iter().map(|&[x, y]| DVec2::new(x, y)).collect();
        let mut ex = Example::new(rec.param.clone(), shape);
        if let Some(files) = images {
            ex = ex.with_image(files.load(i)?);
        }
        examples.push(ex);
    }
    let seq = ExampleSeq::new(examples)
        .map_err(|e| FormatError::field(path, "examples", Kind::Data(e)))?;
    match parts {
        Some(parts) => seq
            .with_parts(parts)
            .map_err(|e| FormatError::field(path, "parts", Kind::Data(e))),
        None => Ok(seq),
    }
}

/// The bytes [`save_examples`] writes.
///
/// # Errors
/// A value JSON cannot represent (none is expected).
pub fn examples_to_vec(
    records: &[ExampleRecord],
    parts: &[usize],
) -> Result<Vec<u8>, serde_json::Error> {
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
    let bytes =
        examples_to_vec(records, parts).map_err(|e| FormatError::file(path, Kind::Serialize(e)))?;
    check_readable_size(path, &bytes)?;
    write_atomic(path, |w| w.write_all(&bytes))
}
