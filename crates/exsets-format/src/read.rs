//! Size-capped reading of regular files, and the check of finite values every file shares.

use std::io::Read;
use std::path::Path;

use crate::MAX_FILE_BYTES;
use crate::error::{FormatError, FormatErrorKind as Kind};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// The path that names standard input: read under the same cap as a file (and relative image
/// paths resolved from the working directory).
pub const STDIN: &str = "-";

/// Reads `path` as text after checking its size ([`MAX_FILE_BYTES`]), naming the file in
/// every error; `-` ([`STDIN`]) reads standard input, stopping at the same limit. With the `*_from_str` functions, for callers that look at a file before
/// choosing its loader.
///
/// # Errors
/// A file that cannot be opened or read, is larger than the limit, or is not UTF-8.
pub fn read_text(path: &Path) -> Result<String> {
    let error = |kind| FormatError::file(path, kind);
    let mut bytes = Vec::new();
    if path == Path::new(STDIN) {
        std::io::stdin()
            .lock()
            .take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| error(Kind::Read(e)))?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(error(Kind::TooLarge {
                bytes: bytes.len() as u64,
                limit: MAX_FILE_BYTES,
            }));
        }
        return String::from_utf8(bytes).map_err(|e| error(Kind::NotUtf8(e)));
    }
    let meta = regular_file(path).map_err(error)?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(error(Kind::TooLarge {
            bytes: meta.len(),
            limit: MAX_FILE_BYTES,
        }));
    }
    // The read is bounded too: a file that grows while it is read stops at the limit.
    std::fs::File::open(path)
        .map_err(|e| error(Kind::Open(e)))?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| error(Kind::Read(e)))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(error(Kind::Grew {
            limit: MAX_FILE_BYTES,
        }));
    }
    String::from_utf8(bytes).map_err(|e| error(Kind::NotUtf8(e)))
}

/// The metadata of `path` when it is a regular file (after symbolic links). A device (such as
/// `/dev/zero`), a FIFO (whose open would wait for a writer) or a directory is refused before
/// it is opened.
pub(crate) fn regular_file(path: &Path) -> Result<std::fs::Metadata, Kind> {
    let meta = std::fs::metadata(path).map_err(Kind::Open)?;
    if !meta.is_file() {
        return Err(Kind::NotAFile(not_a_file(&meta)));
    }
    Ok(meta)
}

/// What a path that is not a regular file names, for messages.
pub(crate) fn not_a_file(meta: &std::fs::Metadata) -> &'static str {
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file (a device, FIFO or socket)"
    }
}

/// Checks that every value is finite, naming the first that is not.
pub(crate) fn check_values(values: &[f64]) -> Result<(), Kind> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((component, &value)) => Err(Kind::NonFinite { component, value }),
        None => Ok(()),
    }
}
