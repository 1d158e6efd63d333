//! [`Load`]: how an examples or model file is loaded (its limits, its images decoded now or
//! deferred), and the one path from a file's text to its checked content.

use std::path::Path;

use exsets_core::SetModel;

use crate::document::{self, Expect};
use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::examples::{ExampleRecord, ExamplesFile, check_parts, to_seq};
use crate::images::ImageFiles;
use crate::model::ModelFile;
use crate::read::read_json_text;
use crate::{EXAMPLES_FORMAT, Limits, MODEL_FORMAT, PARTS_VERSION};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// When a file's images are decoded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
enum Images {
    /// At load, into the examples.
    #[default]
    Now,
    /// On demand ([`ImageFiles::load`]); the examples carry none.
    Deferred,
}

/// How to load an examples or model file: the [`Limits`] (the default ones unless given),
/// and whether the images are decoded at load (the default) or deferred. Every loader goes
/// through here, so a file is checked the same whatever the options.
///
/// ```no_run
/// # fn main() -> Result<(), exsets_format::FormatError> {
/// use exsets_format::{Limits, Load};
///
/// let examples = Load::new().examples("walk.json".as_ref())?;
/// // The shapes only: the images are checked (and their budget), not decoded.
/// let limits = Limits { image_pixels: 1 << 20 };
/// let model = Load::new().limits(limits).defer_images().model("model.json".as_ref())?;
/// let first = model.images.load(0)?;
/// # let _ = (examples, first);
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[must_use]
pub struct Load {
    limits: Limits,
    images: Images,
}

impl Load {
    /// The default limits, images decoded at load.
    pub fn new() -> Self {
        Self::default()
    }

    /// Loads under `limits`.
    pub fn limits(self, limits: Limits) -> Self {
        Self { limits, ..self }
    }

    /// Checks the images (paths, files, declared sizes, their budget) without decoding any:
    /// the examples carry none, and the file's [`ImageFiles::load`] decodes the ones asked for.
    pub fn defer_images(self) -> Self {
        Self {
            images: Images::Deferred,
            ..self
        }
    }

    /// Loads and validates an examples file.
    ///
    /// # Errors
    /// Unreadable or oversized file, invalid JSON, wrong `format`/`version`, a bad example
    /// (the message names its index and field), a missing or undecodable image (only checked,
    /// not decoded, when deferred).
    pub fn examples(&self, path: &Path) -> Result<ExamplesFile> {
        self.examples_from_str(path, &read_json_text(path)?)
    }

    /// Parses and validates the text of an examples file; `path` names it in messages and is
    /// where image paths are resolved from.
    ///
    /// # Errors
    /// As [`Self::examples`], less the reading.
    pub fn examples_from_str(&self, path: &Path, text: &str) -> Result<ExamplesFile> {
        let doc = document::parse(path, text, EXAMPLES_FORMAT, PARTS_VERSION, Expect::Examples)?;
        let parts = check_parts(path, doc.parts, doc.version)?;
        let now = self.images_now(path, &doc.records)?;
        let seq = to_seq(path, &doc.records, parts, now.as_ref())?;
        let images = self.images_after(path, &doc.records, now)?;
        Ok(ExamplesFile {
            records: doc.records,
            seq,
            images,
        })
    }

    /// Loads and validates a model file and rebuilds the query-time model.
    ///
    /// # Errors
    /// As [`Self::examples`], plus a `learned` value that does not parse or does not match the
    /// examples, or a set network that cannot be fitted.
    pub fn model(&self, path: &Path) -> Result<ModelFile> {
        self.model_from_str(path, &read_json_text(path)?)
    }

    /// Parses and validates the text of a model file and rebuilds the query-time model;
    /// `path` as for [`Self::examples_from_str`].
    ///
    /// # Errors
    /// As [`Self::model`], less the reading.
    pub fn model_from_str(&self, path: &Path, text: &str) -> Result<ModelFile> {
        let doc = document::parse(path, text, MODEL_FORMAT, PARTS_VERSION, Expect::Model)?;
        let parts = check_parts(path, doc.parts, doc.version)?;
        let error = |kind| FormatError::field(path, "learned", kind);
        let learned = doc.learned.ok_or_else(|| error(Kind::Missing))?;
        let now = self.images_now(path, &doc.records)?;
        let seq = to_seq(path, &doc.records, parts, now.as_ref())?;
        // The core's one check of learned sets against their examples, then the networks.
        let model = SetModel::new(&seq, &learned).map_err(|e| error(Kind::Select(e)))?;
        let images = self.images_after(path, &doc.records, now)?;
        Ok(ModelFile {
            seq,
            learned,
            model,
            images,
        })
    }

    /// The records' images checked before the examples are built, when they are decoded at
    /// load: every image's header and the budget first, then the decoding.
    fn images_now(&self, path: &Path, records: &[ExampleRecord]) -> Result<Option<ImageFiles>> {
        match self.images {
            Images::Now => ImageFiles::check(path, records, self.limits).map(Some),
            Images::Deferred => Ok(None),
        }
    }

    /// The records' images: those checked before, or, deferred, checked after the rest of the
    /// file.
    fn images_after(
        &self,
        path: &Path,
        records: &[ExampleRecord],
        now: Option<ImageFiles>,
    ) -> Result<ImageFiles> {
        match now {
            Some(images) => Ok(images),
            None => ImageFiles::check(path, records, self.limits),
        }
    }
}
