//! The output policy every writer follows ([`Outputs`]) and the checks of an output path (the
//! registry of outputs under way, which an interrupt removes, is `unfinished.rs`).
//!
//! The policy, for every file a command writes:
//! - it is written to a temporary file beside its target, and renamed into place only when
//!   the whole command has succeeded ([`Outputs::commit`]), all its outputs together;
//! - the rename replaces a regular file only: never a symbolic link (nothing is written
//!   through a link, and the link stays), a directory, a device, a FIFO or a socket, nor a
//!   file the run reads (see [`crate::guard_inputs`]);
//! - a replaced file keeps its permissions;
//! - a commit that fails halfway puts back every file it had replaced, and removes the ones
//!   it had added; one that succeeds syncs the folders, so that the renames last;
//! - a run that fails, or is interrupted ([`crate::exit_removing_unfinished`]), removes only what it
//!   created: its temporary files, and the folders it made once they are empty again;
//! - a run that is killed outright cannot: its temporary names say whose they are, and the
//!   next run that writes into the folder removes those whose run is gone
//!   ([`crate::leftovers`]).
//!
//! Links in the folders of a path the caller names are followed, as the system does: the
//! policy is about the files a command makes, not the way to them.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use image::{GrayImage, RgbaImage};
use serde::Serialize;

use crate::error::{FormatError, FormatErrorKind as Kind};
use crate::leftovers;
use crate::png::{WHOLE_PNG_BYTES, encode_png_rows, grey_png_bytes, png_bytes};
use crate::read::{is_input, not_a_file};
use crate::unfinished::{Leftover, unfinished_list, unregister};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// The outputs of one command, staged as temporary files beside their targets and put in
/// place together by [`Self::commit`]. Dropped uncommitted (a later step failed), it removes
/// its temporary files and the folders it created, when empty: a failed command leaves no
/// output of its own behind, and every file that was there before is as it was.
#[derive(Debug, Default)]
#[must_use = "outputs are put in place by `commit`; dropped, they are removed"]
pub struct Outputs {
    /// Per output: its temporary file and its target, in the order written.
    staged: Vec<(PathBuf, PathBuf)>,
    /// Folders this command created, outermost first.
    dirs: Vec<PathBuf>,
}

impl Outputs {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Creates `dir` and its missing parents, noting each folder made (removed again, when
    /// empty, if the command fails or is interrupted).
    ///
    /// # Errors
    /// A part of the path that exists and is not a folder, or a folder that cannot be made.
    pub fn create_dir_all(&mut self, dir: &Path) -> Result<()> {
        let missing: Vec<&Path> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.is_dir())
            .collect();
        for d in missing.into_iter().rev() {
            // Something not a folder is in the way (a file, or a link that leads to none).
            if let Ok(meta) = std::fs::symlink_metadata(d) {
                let kind = if meta.is_symlink() {
                    Kind::Symlink
                } else if meta.is_file() {
                    Kind::NotReplaceable("a file where a folder goes")
                } else {
                    Kind::NotReplaceable(not_a_file(&meta))
                };
                return Err(FormatError::file(d, kind));
            }
            let mut list = unfinished_list();
            std::fs::create_dir(d).map_err(|e| FormatError::file(d, Kind::Write(e)))?;
            list.push(Leftover::Folder(d.to_path_buf()));
            self.dirs.push(d.to_path_buf());
        }
        Ok(())
    }

    /// Writes one output: `write` fills a temporary file beside `path`, flushed and synced,
    /// which [`Self::commit`] renames to `path`.
    ///
    /// # Errors
    /// A target that may not be replaced (see [`check_output`]), or any I/O failure, naming
    /// `path`.
    pub fn write(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<()> {
        check_output(path)?;
        let ctx = |e| FormatError::file(path, Kind::Write(e));
        leftovers::sweep(directory_of(path));
        let prefix = leftovers::file_prefix();
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(leftovers::TEMP_SUFFIX);
        // Ordinary permissions for a new output file (tempfile's default is owner-only); a
        // file it replaces gives its own at the rename.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt as _;
            builder.permissions(std::fs::Permissions::from_mode(0o644));
        }
        // Created and registered as one step against an interrupt (see [`UNFINISHED`]).
        let tmp = {
            let mut list = unfinished_list();
            let tmp = builder.tempfile_in(directory_of(path)).map_err(ctx)?;
            list.push(Leftover::File(tmp.path().to_path_buf()));
            tmp
        };
        // From here the registry (and this value, below) removes it.
        let (file, temp) = tmp.keep().map_err(|e| ctx(e.error))?;
        self.staged.push((temp, path.to_path_buf()));
        let mut w = BufWriter::new(&file);
        write(&mut w).map_err(ctx)?;
        w.flush().map_err(ctx)?;
        drop(w);
        file.sync_all().map_err(ctx)
    }

    /// Writes `bytes` ([`Self::write`]): the bytes of a `*_to_vec` function, say.
    ///
    /// # Errors
    /// As [`Self::write`].
    pub fn save_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.write(path, |w| w.write_all(bytes))
    }

    /// Writes `value` as JSON ([`Self::write`]), serialized straight into the file.
    ///
    /// # Errors
    /// As [`Self::write`].
    pub fn save_value<T: Serialize>(&mut self, path: &Path, value: &T) -> Result<()> {
        self.write(path, |w| {
            serde_json::to_writer(&mut *w, value)?;
            w.write_all(b"\n")
        })
    }

    /// Writes `image` as PNG ([`Self::write`]).
    ///
    /// # Errors
    /// As [`Self::write`], or an encoding failure.
    pub fn save_png(&mut self, path: &Path, image: &RgbaImage) -> Result<()> {
        let bytes = png_bytes(path, image)?;
        self.write(path, |w| w.write_all(&bytes))
    }

    /// Takes on `other`'s outputs, to be put in place with these by one [`Self::commit`].
    pub fn append(&mut self, mut other: Self) {
        self.staged.append(&mut other.staged);
        self.dirs.append(&mut other.dirs);
    }

    /// Writes a `width × height` RGBA PNG ([`Self::write`]) a row at a time: `fill(y, row)`
    /// puts row `y`'s straight 8-bit RGBA into `row` (`4 × width` bytes). An image past
    /// `WHOLE_PNG_BYTES` (64 MiB) is streamed, so no copy of the whole is made. The same codec and
    /// settings as [`Self::save_png`].
    ///
    /// # Errors
    /// As [`Self::write`], or an encoding failure.
    pub fn save_png_rows(
        &mut self,
        path: &Path,
        (width, height): (u32, u32),
        mut fill: impl FnMut(u32, &mut [u8]),
    ) -> Result<()> {
        self.write(path, |w| {
            encode_png_rows(w, (width, height), &mut fill, WHOLE_PNG_BYTES)
        })
    }

    /// Puts every output in place: checks each target again, then renames each temporary
    /// file over its target, giving it the permissions of the file it replaces, and syncs
    /// the folders. An interrupt waits until all are in place.
    ///
    /// While a target is replaced, the file that was there is kept aside (a hard link, or a
    /// rename where the file system has none): should a later rename fail, every file
    /// already replaced is put back and every one added removed, so that the command's
    /// outputs appear all together or not at all.
    ///
    /// # Errors
    /// A target that may no longer be replaced (checked for all before any is renamed), or a
    /// rename that fails: then no output is in place, and every target is as it was.
    pub fn commit(mut self) -> Result<()> {
        let mut list = unfinished_list();
        let mut replaced = Vec::with_capacity(self.staged.len());
        for (_, target) in &self.staged {
            match check_target(target) {
                Ok(meta) => replaced.push(meta),
                Err(e) => {
                    self.remove(&mut list);
                    return Err(e);
                }
            }
        }
        let staged = std::mem::take(&mut self.staged);
        // Per output in place: its target, and where the file it replaced waits.
        let mut done: Vec<(&Path, Option<PathBuf>)> = Vec::with_capacity(staged.len());
        let mut result = Ok(());
        for ((temp, target), meta) in staged.iter().zip(replaced) {
            match put_in_place(temp, target, meta.as_ref()) {
                Ok(aside) => {
                    unregister(&mut list, temp);
                    done.push((target, aside));
                }
                Err(e) => {
                    result = Err(e);
                    break;
                }
            }
        }
        if result.is_err() {
            let renamed = done.len();
            // Newest first, so that a target named twice gets its first file back.
            for (target, aside) in done.drain(..).rev() {
                let _ = match aside {
                    Some(aside) => std::fs::rename(&aside, target),
                    None => std::fs::remove_file(target),
                };
            }
            self.staged = staged.into_iter().skip(renamed).collect();
            self.remove(&mut list);
            return result;
        }
        for (_, aside) in &done {
            if let Some(aside) = aside {
                let _ = std::fs::remove_file(aside);
            }
        }
        // The renames last only once their folders are on disk; the new folders' names too.
        let mut folders: Vec<&Path> = staged.iter().map(|(_, t)| directory_of(t)).collect();
        folders.extend(self.dirs.iter().map(|d| directory_of(d)));
        folders.sort();
        folders.dedup();
        for folder in folders {
            sync_folder(folder);
        }
        // The folders stay with what is now in them.
        for d in std::mem::take(&mut self.dirs) {
            unregister(&mut list, &d);
        }
        Ok(())
    }

    /// Removes the temporary files and, when empty, the folders made, holding the registry.
    fn remove(&mut self, list: &mut Vec<Leftover>) {
        for (temp, _) in self.staged.drain(..) {
            let _ = std::fs::remove_file(&temp);
            unregister(list, &temp);
        }
        for d in self.dirs.drain(..).rev() {
            // Only an empty folder goes: another process may have put files there.
            let _ = std::fs::remove_dir(&d);
            unregister(list, &d);
        }
    }
}

/// Renames `temp` over `target`, with the permissions of `replaced`, the file there (if any),
/// which is kept aside: the path it waits at is returned, for [`Outputs::commit`] to put back
/// or remove.
fn put_in_place(
    temp: &Path,
    target: &Path,
    replaced: Option<&std::fs::Metadata>,
) -> Result<Option<PathBuf>> {
    let ctx = |e| FormatError::file(target, Kind::Write(e));
    let Some(meta) = replaced else {
        std::fs::rename(temp, target).map_err(ctx)?;
        return Ok(None);
    };
    std::fs::set_permissions(temp, meta.permissions()).map_err(ctx)?;
    let aside = aside_path(target);
    if std::fs::hard_link(target, &aside).is_ok() {
        if let Err(e) = std::fs::rename(temp, target) {
            let _ = std::fs::remove_file(&aside);
            return Err(ctx(e));
        }
    } else {
        // No hard links here: the old file moves aside for the moment of the rename.
        std::fs::rename(target, &aside).map_err(ctx)?;
        if let Err(e) = std::fs::rename(temp, target) {
            let _ = std::fs::rename(&aside, target);
            return Err(ctx(e));
        }
    }
    Ok(Some(aside))
}

/// A name beside `target` for the file it replaces while a commit is under way: this run's
/// mark and a count, so that no two are alike and a killed run's are known as its own.
fn aside_path(target: &Path) -> PathBuf {
    static COUNT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    directory_of(target).join(format!(
        "{}{n}{}",
        leftovers::file_prefix(),
        leftovers::BACKUP_SUFFIX
    ))
}

/// Syncs `folder`'s entries to disk, as far as the system allows: the outputs are in place
/// already, and a folder that cannot be synced (some file systems refuse) is no reason to
/// call the command failed.
fn sync_folder(folder: &Path) {
    #[cfg(unix)]
    if let Ok(f) = std::fs::File::open(folder) {
        let _ = f.sync_all();
    }
    #[cfg(not(unix))]
    let _ = folder;
}

/// Creates a temporary folder in `parent`, named `.<label>.exsets-<mark>-…` (the run's
/// mark, by which a later run knows a killed one's leftovers), after removing the leftovers
/// of killed runs there: for outputs that are whole folders, filled and then renamed into
/// place. Register it with [`crate::unfinished()`].
///
/// # Errors
/// The folder cannot be created.
pub fn temp_dir_in(parent: &Path, label: &str) -> std::io::Result<tempfile::TempDir> {
    leftovers::sweep(parent);
    tempfile::Builder::new()
        .prefix(&leftovers::folder_prefix(label))
        .tempdir_in(parent)
}

impl Drop for Outputs {
    fn drop(&mut self) {
        if !(self.staged.is_empty() && self.dirs.is_empty()) {
            self.remove(&mut unfinished_list());
        }
    }
}

/// Writes one output now: [`Outputs::write`] then [`Outputs::commit`]. On error nothing is
/// left at `path` (nor the temporary), and a file that was there is unchanged.
///
/// # Errors
/// As [`Outputs::write`] and [`Outputs::commit`].
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let mut outputs = Outputs::new();
    outputs.write(path, write)?;
    outputs.commit()
}

/// Checks, before any work, that an output may be written at `path`: its directory exists,
/// and `path` names nothing, or a regular file that is not an input of the run (see
/// [`crate::guard_inputs`]): not a symbolic link, a directory, a device, a FIFO or a socket.
/// `-` is refused: it names standard output, which is no file to rename into place.
///
/// # Errors
/// A missing directory or a target that may not be replaced, naming `path`.
pub fn check_output(path: &Path) -> Result<()> {
    if path == Path::new(crate::STDIN) {
        return Err(FormatError::file(path, Kind::Dash));
    }
    let dir = directory_of(path);
    if !dir.is_dir() {
        return Err(FormatError::file(
            path,
            Kind::NoDirectory(dir.to_path_buf()),
        ));
    }
    check_target(path).map(|_| ())
}

/// The metadata of the regular file an output at `path` replaces (`None` where there is
/// none), or why it may not be replaced.
fn check_target(path: &Path) -> Result<Option<std::fs::Metadata>> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(FormatError::file(path, Kind::Write(e))),
    };
    let refuse = |kind| Err(FormatError::file(path, kind));
    if meta.file_type().is_symlink() {
        refuse(Kind::Symlink)
    } else if !meta.is_file() {
        // Replacing a device node, a FIFO or a directory by a regular file would break what
        // the name stood for (`--out /dev/null` as root).
        refuse(Kind::NotReplaceable(not_a_file(&meta)))
    } else if is_input(path, &meta) {
        refuse(Kind::ReplacesInput)
    } else {
        Ok(Some(meta))
    }
}

/// The directory `path` is in (`.` for a bare file name).
pub fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Checks that `bytes` of a file for `path` are within what its reader accepts
/// ([`crate::MAX_FILE_BYTES`]): a writer never writes a file its reader refuses.
///
/// # Errors
/// [`Kind::WouldBeTooLarge`], naming `path`.
pub(crate) fn check_readable_size(path: &Path, bytes: &[u8]) -> Result<()> {
    let len = bytes.len() as u64;
    if len > crate::MAX_FILE_BYTES {
        return Err(FormatError::file(
            path,
            Kind::WouldBeTooLarge {
                bytes: len,
                limit: crate::MAX_FILE_BYTES,
            },
        ));
    }
    Ok(())
}

/// `value` as the bytes of a file: compact JSON and a newline.
pub(crate) fn json_to_vec<T: Serialize>(value: &T) -> serde_json::Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Saves any serializable value as JSON, atomically, serialized straight into the file (no
/// copy of the text in memory: a value that makes its parts as it is written stays small).
///
/// # Errors
/// As [`write_atomic`].
pub fn save_value<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut outputs = Outputs::new();
    outputs.save_value(path, value)?;
    outputs.commit()
}

/// Saves a PNG atomically.
///
/// # Errors
/// As [`write_atomic`], or an encoding failure.
pub fn save_png(path: &Path, image: &RgbaImage) -> Result<()> {
    let mut outputs = Outputs::new();
    outputs.save_png(path, image)?;
    outputs.commit()
}

/// Saves an 8-bit grey PNG (a mask: coverage per pixel) atomically.
///
/// # Errors
/// As [`write_atomic`], or an encoding failure.
pub fn save_grey_png(path: &Path, mask: &GrayImage) -> Result<()> {
    let bytes = grey_png_bytes(path, mask)?;
    let mut outputs = Outputs::new();
    outputs.write(path, |w| w.write_all(&bytes))?;
    outputs.commit()
}
