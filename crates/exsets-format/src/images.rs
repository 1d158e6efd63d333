//! The images an examples or model file names: their paths resolved and checked, their
//! headers against the limits, and their decoding, now or on demand ([`ImageFiles`]).

use std::path::{Component, Path, PathBuf};

use image::RgbaImage;

use crate::error::{FormatError, FormatErrorKind as Kind, ImageProblem};
use crate::examples::ExampleRecord;
use crate::read::regular_file;
use crate::{Limits, MAX_IMAGE_SIDE};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// Resolves an image path of a record relative to the file's directory.
fn image_path(path: &Path, rel: &str) -> Result<PathBuf, Kind> {
    let p = Path::new(rel);
    if p.is_absolute() || p.components().any(|c| matches!(c, Component::Prefix(_))) {
        return Err(Kind::ImageAbsolute(rel.to_owned()));
    }
    if p.components().any(|c| matches!(c, Component::ParentDir)) {
        return Err(Kind::ImageEscapes(rel.to_owned()));
    }
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    Ok(dir.join(p))
}

/// A [`Kind::Image`] for the image at `full`.
fn image_problem(full: &Path, problem: ImageProblem) -> Kind {
    Kind::Image {
        file: full.to_path_buf(),
        problem,
    }
}

/// The size an image file declares, checked against [`MAX_IMAGE_SIDE`] (the file must be a
/// regular file; only its header is read).
fn image_header(full: &Path) -> Result<(u32, u32), Kind> {
    let problem = |p| image_problem(full, p);
    regular_file(full).map_err(|kind| match kind {
        Kind::NotAFile(what) => problem(ImageProblem::NotAFile(what)),
        Kind::Open(e) => problem(ImageProblem::Open(e)),
        other => other,
    })?;
    let reader = image::ImageReader::open(full)
        .map_err(|e| problem(ImageProblem::Open(e)))?
        .with_guessed_format()
        .map_err(|e| problem(ImageProblem::Open(e)))?;
    let (width, height) = reader
        .into_dimensions()
        .map_err(|e| problem(ImageProblem::Decode(e)))?;
    if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(problem(ImageProblem::TooLarge {
            width,
            height,
            max: MAX_IMAGE_SIDE,
        }));
    }
    Ok((width, height))
}

/// Decodes the image at `full` (its header was checked).
fn decode_image(full: &Path) -> Result<RgbaImage, Kind> {
    Ok(decode(full).map_err(|e| image_problem(full, e))?.to_rgba8())
}

/// Decodes the image at `full`, whose header was checked against [`MAX_IMAGE_SIDE`] and the
/// caller's pixel budget: the codec's own allocation cap (512 MiB) would refuse images the
/// limits allow, up to 16,384² RGBA (1 GiB).
fn decode(full: &Path) -> Result<image::DynamicImage, ImageProblem> {
    let mut reader = image::ImageReader::open(full)
        .map_err(ImageProblem::Open)?
        .with_guessed_format()
        .map_err(ImageProblem::Open)?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    // Up to 16 bits per channel, four channels, at the largest side allowed.
    limits.max_alloc = Some(8 * u64::from(MAX_IMAGE_SIDE) * u64::from(MAX_IMAGE_SIDE));
    reader.limits(limits);
    reader.decode().map_err(ImageProblem::Decode)
}

/// Reads one image file as it is stored (grey, RGB or RGBA), with the checks an examples
/// file's images get: a regular file, at most [`MAX_IMAGE_SIDE`] px on a side by its header
/// before any pixel is decoded, decodable.
///
/// # Errors
/// What is wrong with the file, for the caller to name it.
pub fn read_image(path: &Path) -> Result<image::DynamicImage, ImageProblem> {
    let problem = |kind| match kind {
        Kind::Image { problem, .. } => problem,
        // The header check reports nothing but images' problems.
        other => ImageProblem::Open(std::io::Error::other(other.to_string())),
    };
    image_header(path).map_err(problem)?;
    decode(path)
}

/// The images an examples or model file names, decoded one at a time on demand
/// ([`crate::Load::defer_images`]): for image synthesis, which needs only the images of the examples it takes textures from. Every
/// image's path, file and declared size were checked at load; [`Self::load`] decodes one,
/// within the file's pixel budget ([`Limits::image_pixels`]) over the images decoded so far.
#[derive(Debug)]
pub struct ImageFiles {
    path: PathBuf,
    /// Per example: its image file, and the size its header declares.
    images: Vec<(PathBuf, (u32, u32))>,
    limit: u64,
    decoded: std::sync::atomic::AtomicU64,
}

impl Clone for ImageFiles {
    /// A copy with the budget spent so far.
    fn clone(&self) -> Self {
        Self {
            path: self.path.clone(),
            images: self.images.clone(),
            limit: self.limit,
            decoded: std::sync::atomic::AtomicU64::new(
                self.decoded.load(std::sync::atomic::Ordering::Relaxed),
            ),
        }
    }
}

impl ImageFiles {
    /// Checks every record's image (path, file, declared size) without decoding any, and
    /// their declared pixels together against the budget ([`Limits::image_pixels`]): a file
    /// whose images are over it is refused before any is decoded.
    pub(crate) fn check(path: &Path, records: &[ExampleRecord], limits: Limits) -> Result<Self> {
        let mut pixels = 0_u64;
        let images = records
            .iter()
            .enumerate()
            .filter_map(|(i, rec)| rec.image.as_ref().map(|rel| (i, rel)))
            .map(|(i, rel)| {
                let at = |kind| FormatError::entry(path, "examples.image", i, kind);
                let full = image_path(path, rel).map_err(at)?;
                let (w, h) = image_header(&full).map_err(at)?;
                pixels = pixels.saturating_add(u64::from(w) * u64::from(h));
                if pixels > limits.image_pixels {
                    let (total, limit) = (pixels, limits.image_pixels);
                    return Err(at(image_problem(
                        &full,
                        ImageProblem::Pixels { total, limit },
                    )));
                }
                Ok((full, (w, h)))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            path: path.to_owned(),
            images,
            limit: limits.image_pixels,
            decoded: std::sync::atomic::AtomicU64::new(0),
        })
    }

    /// Number of examples with an image (all of them, or none).
    #[must_use]
    pub fn len(&self) -> usize {
        self.images.len()
    }

    /// Whether the examples have no images.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.images.is_empty()
    }

    /// Decodes example `index`'s image. It may be called from several threads at once.
    ///
    /// # Errors
    /// An example without an image ([`Kind::Missing`]), an image over the file's pixel budget
    /// with those decoded before it, or one that cannot be decoded; the error names the file,
    /// `examples.image` and the index.
    pub fn load(&self, index: usize) -> Result<RgbaImage> {
        let at = |kind| FormatError::entry(&self.path, "examples.image", index, kind);
        let (full, (w, h)) = self.images.get(index).ok_or_else(|| at(Kind::Missing))?;
        let pixels = u64::from(*w) * u64::from(*h);
        let total = self
            .decoded
            .fetch_add(pixels, std::sync::atomic::Ordering::Relaxed)
            .saturating_add(pixels);
        if total > self.limit {
            let limit = self.limit;
            return Err(at(image_problem(
                full,
                ImageProblem::Pixels { total, limit },
            )));
        }
        decode_image(full).map_err(at)
    }
}
