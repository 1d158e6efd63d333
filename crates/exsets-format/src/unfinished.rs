//! The registry of outputs under way, which an interrupt removes
//! ([`exit_removing_unfinished`]): the temporary files and folders of [`crate::Outputs`], and
//! the folders a command registers with [`unfinished`] until they are complete.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// What an interrupt removes ([`exit_removing_unfinished`]).
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Leftover {
    /// A temporary file of [`crate::Outputs`].
    File(PathBuf),
    /// A folder [`crate::Outputs`] created: removed when empty.
    Folder(PathBuf),
    /// A folder registered by [`unfinished`]: removed with what it holds.
    Tree(PathBuf),
}

impl Leftover {
    pub(crate) fn path(&self) -> &Path {
        match self {
            Self::File(p) | Self::Folder(p) | Self::Tree(p) => p,
        }
    }
}

/// Outputs under way: the temporary files and folders of [`crate::Outputs`], and whatever a command
/// registers with [`unfinished`] until it is complete. Its lock also serialises creating,
/// renaming and removing them with [`exit_removing_unfinished`], so that an interrupt never
/// falls between a file's appearing and its registration, nor within a commit.
static UNFINISHED: Mutex<Vec<Leftover>> = Mutex::new(Vec::new());

pub(crate) fn unfinished_list() -> std::sync::MutexGuard<'static, Vec<Leftover>> {
    UNFINISHED
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Takes the last entry for `path` off the locked registry `list`.
pub(crate) fn unregister(list: &mut Vec<Leftover>, path: &Path) {
    if let Some(k) = list.iter().rposition(|p| p.path() == path) {
        list.remove(k);
    }
}

/// Keeps a folder registered as unfinished output until dropped (see
/// [`exit_removing_unfinished`]).
#[derive(Debug)]
#[must_use = "the folder is unregistered when the guard drops"]
pub struct Unfinished {
    path: PathBuf,
}

/// Registers `dir`, a folder this command created and fills (a temporary folder, renamed into
/// place when complete), as output under way: an interrupt removes it with what it holds.
pub fn unfinished(dir: PathBuf) -> Unfinished {
    unfinished_list().push(Leftover::Tree(dir.clone()));
    Unfinished { path: dir }
}

impl Drop for Unfinished {
    fn drop(&mut self) {
        unregister(&mut unfinished_list(), &self.path);
    }
}

/// Removes every registered output, newest first (files before the folders that hold them).
/// Errors are ignored.
pub(crate) fn remove_all(list: &mut Vec<Leftover>) {
    while let Some(leftover) = list.pop() {
        let _ = match &leftover {
            Leftover::File(p) => std::fs::remove_file(p),
            Leftover::Folder(p) => std::fs::remove_dir(p),
            Leftover::Tree(p) => std::fs::remove_dir_all(p),
        };
    }
}

/// For the binary's Ctrl-C / SIGTERM handler: removes every output still under way and exits
/// with `code`, holding the registry, so that no save completes or starts in between: an
/// interrupted command leaves no temporary file and no half-written output behind, and
/// removes nothing it did not create.
pub fn exit_removing_unfinished(code: i32) -> ! {
    let mut list = unfinished_list();
    remove_all(&mut list);
    std::process::exit(code)
}
