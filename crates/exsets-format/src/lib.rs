//! The versioned file formats of exsets (examples, model, queries, synthesis output, external
//! contours, and import's CSVs), with their checked, size-capped loading and atomic saving:
//! the one place the command line, the viewer, the benchmark and the tests read and write
//! files. The formats are specified below (the crate's `README.md`).
//!
//! Examples and model files are loaded through one [`Load`] value, which says the limits and
//! whether images are decoded now or deferred: [`Load::examples`] reads a file and hands its
//! text to [`Load::examples_from_str`], which does all the checking (the path given to it
//! only names the file in messages and anchors relative image paths); likewise for models.
//! The `*_to_vec` functions give the exact bytes the `save_*` functions write.
//!
//! ```
//! use std::path::Path;
//! use exsets_format::Load;
//!
//! let text = r#"{"format": "exsets-examples", "version": 1, "examples": [
//!     {"param": [0.0, 0.0], "shape": [[0.0, 0.0], [1.0, 1.0]]}]}"#;
//! let file = Load::new().examples_from_str(Path::new("ex.json"), text)?;
//! assert_eq!(file.seq.len(), 1);
//! // Saving gives canonical bytes: loading and saving them again changes nothing.
//! let bytes = exsets_format::examples_to_vec(&file.records, file.seq.parts())?;
//! let again = Load::new().examples_from_str(Path::new("ex.json"), std::str::from_utf8(&bytes)?)?;
//! assert_eq!(exsets_format::examples_to_vec(&again.records, again.seq.parts())?, bytes);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![doc = ""]
#![doc = include_str!("../README.md")]
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod csv;
mod document;
mod error;
mod examples;
mod external;
mod images;
mod inspect;
mod leftovers;
mod load;
mod model;
mod png;
mod queries;
mod read;
mod scalar;
mod sniff;
mod synthesis;
mod unfinished;
mod write;

pub use csv::{KeypointsCsv, KeypointsRow, ParamsRow, load_keypoints_csv, load_params_csv};
pub use error::{FormatError, FormatErrorKind, ImageProblem};
pub use examples::{
    ExampleRecord, ExamplesFile, examples_to_vec, records_of, relocate_images, save_examples,
};
pub use external::{
    ExternalMethod, external_from_str, external_to_vec, load_external, save_external,
};
pub use images::{ImageFiles, read_image};
pub use inspect::{BoundSummary, InspectReport, write_inspect_json};
pub use load::Load;
pub use model::{ModelFile, model_to_vec, save_model};
pub use queries::{
    check_csv_header, check_query_row, load_queries_csv, load_queries_json, queries_from_csv_str,
    queries_from_json_str, queries_to_vec, save_queries, shortened,
};
pub use read::{STDIN, guard_inputs, note_inputs, read_text};
pub use sniff::{FileKind, sniff};
pub use synthesis::{
    SynthesisRecord, TextureWeight, load_synthesis, save_synthesis, synthesis_from_str,
    write_synthesis_pretty,
};
pub use unfinished::{Unfinished, exit_removing_unfinished, unfinished};
pub use write::{
    Outputs, check_output, directory_of, save_grey_png, save_png, save_value, temp_dir_in,
    write_atomic,
};

/// `format` of an examples file.
pub const EXAMPLES_FORMAT: &str = "exsets-examples";
/// `format` of a model file.
pub const MODEL_FORMAT: &str = "exsets-model";
/// `format` of a queries file.
pub const QUERIES_FORMAT: &str = "exsets-queries";
/// `format` of a synthesis file (the output of `exsets synth`).
pub const SYNTHESIS_FORMAT: &str = "exsets-synthesis";
/// `format` of an external contours file (scored by `exsets bench --score-external`).
pub const EXTERNAL_FORMAT: &str = "exsets-external";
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

#[cfg(test)]
mod tests;
