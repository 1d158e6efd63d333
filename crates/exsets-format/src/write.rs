//! Atomic writing, the registry of outputs under way (removed on an interrupt), and the
//! checks of an output path.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use image::RgbaImage;
use serde::Serialize;

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::read::not_a_file;

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed and
/// synced, then renamed over `path`. On error nothing is left at `path` (nor the temporary).
/// A `path` that names a symbolic link writes the file it points to (the link stays); one that
/// names a directory, device, FIFO or socket is refused.
///
/// # Errors
/// Any I/O failure, naming `path`.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    write_atomic_then(path, write, |_, _| {})
}

/// [`write_atomic`], calling `renamed` with the registry of [`unfinished`] outputs and the
/// written path in the same step as the rename (so no interrupt falls between them); returns
/// what `renamed` returns.
fn write_atomic_then<T>(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    renamed: impl FnOnce(&mut Vec<PathBuf>, &Path) -> T,
) -> Result<T> {
    let target = output_target(path)?;
    let path = target.as_path();
    let dir = directory_of(path);
    let ctx = |e| FormatError::file(path, Kind::Write(e));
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
        let tmp = builder.tempfile_in(dir).map_err(ctx)?;
        let guard = register(&mut list, tmp.path().to_path_buf());
        (tmp, guard)
    };
    {
        let mut w = BufWriter::new(tmp.as_file());
        write(&mut w).map_err(ctx)?;
        w.flush().map_err(ctx)?;
    }
    tmp.as_file().sync_all().map_err(ctx)?;
    let mut list = unfinished_list();
    tmp.persist(path).map_err(|e| ctx(e.error))?;
    Ok(renamed(&mut list, path))
}

/// Outputs under way: temporary files of [`write_atomic`], and whatever a command registers
/// with [`unfinished`] until it is complete. Its lock also serialises [`write_atomic`]'s
/// creating and renaming of a temporary file with [`exit_removing_unfinished`], so that an
/// interrupt never falls between a file's appearing and its registration.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

pub(crate) fn unfinished_list() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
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
pub(crate) fn remove_all(list: &mut Vec<PathBuf>) {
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
        return Err(FormatError::file(
            &target,
            Kind::NoDirectory(dir.to_path_buf()),
        ));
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
        return Err(FormatError::file(
            &target,
            Kind::NotReplaceable(not_a_file(&meta)),
        ));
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
                let next =
                    std::fs::read_link(&at).map_err(|e| FormatError::file(&at, Kind::Link(e)))?;
                at = match at.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(at),
        }
    }
    Err(FormatError::file(path, Kind::LinkLoop))
}

/// `value` as the bytes of a file: compact JSON and a newline.
pub(crate) fn json_to_vec<T: Serialize>(value: &T) -> serde_json::Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Saves `value` as JSON, atomically.
pub(crate) fn save_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let bytes = json_to_vec(value).map_err(|e| FormatError::file(path, Kind::Serialize(e)))?;
    write_atomic(path, |w| w.write_all(&bytes))
}

/// Saves any serializable value as JSON, atomically, serialized straight into the file (no
/// copy of the text in memory: a value that makes its parts as it is written stays small).
///
/// # Errors
/// As [`write_atomic`].
pub fn save_value<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    write_atomic(path, |w| {
        serde_json::to_writer(&mut *w, value)?;
        w.write_all(b"\n")
    })
}

/// Saves a PNG atomically.
///
/// # Errors
/// As [`write_atomic`], or an encoding failure.
pub fn save_png(path: &Path, image: &RgbaImage) -> Result<()> {
    let bytes = png_bytes(path, image)?;
    write_atomic(path, |w| w.write_all(&bytes))
}

/// [`save_png`] for one of several outputs of a command: the PNG stays registered as
/// unfinished (an interrupt removes it, see [`exit_removing_unfinished`]) until the guard
/// drops, when the command is done.
///
/// # Errors
/// As [`save_png`].
pub fn save_png_unfinished(path: &Path, image: &RgbaImage) -> Result<Unfinished> {
    let bytes = png_bytes(path, image)?;
    write_atomic_then(
        path,
        |w| w.write_all(&bytes),
        |list, written| register(list, written.to_path_buf()),
    )
}

/// `image` encoded as PNG; `path` names the output in the error.
fn png_bytes(path: &Path, image: &RgbaImage) -> Result<Vec<u8>> {
    let mut buf = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut buf, image::ImageFormat::Png)
        .map_err(|e| FormatError::file(path, Kind::Encode(e)))?;
    Ok(buf.into_inner())
}
