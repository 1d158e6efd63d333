//! The library half of the `exsets` command line: its versioned JSON file formats, with their
//! checked loading and atomic saving, shared by the binary, the end-to-end tests and the fuzz
//! targets.
//!
//! ```
//! use std::path::Path;
//!
//! let text = r#"{"format": "exsets-examples", "version": 1, "examples": [
//!     {"param": [0.0, 0.0], "shape": [[0.0, 0.0], [1.0, 1.0]]}]}"#;
//! let file = exsets_cli::format::examples_from_str(Path::new("ex.json"), text)?;
//! assert_eq!(file.seq.len(), 1);
//! // Saving gives canonical bytes: loading and saving them again changes nothing.
//! let bytes = exsets_cli::format::examples_to_vec(&file.records, file.seq.parts())?;
//! let again = exsets_cli::format::examples_from_str(Path::new("ex.json"), std::str::from_utf8(&bytes)?)?;
//! assert_eq!(exsets_cli::format::examples_to_vec(&again.records, again.seq.parts())?, bytes);
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! It sits on top of `exsets-core`; only the binary, the end-to-end tests and the fuzz targets
//! depend on it.

pub mod format;
