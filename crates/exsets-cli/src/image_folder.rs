//! The folder of an examples file's images (`<stem>_images-<digest>/`), written whole under a
//! temporary name and renamed when complete, and the digest that names it.

use anyhow::{Context, Result};

use crate::format;

/// The folder of an examples file's images, `<stem>_images-<digest>/` next to the file, written
/// as a temporary folder and renamed when complete: a folder of that name is always complete,
/// and one already there under the same digest (the same images) is kept.
pub(crate) struct ImageFolder {
    pub(crate) parent: std::path::PathBuf,
    stem: String,
}

/// An [`ImageFolder`] being written.
pub(crate) struct OpenImageFolder {
    temp: tempfile::TempDir,
    _unfinished: format::Unfinished,
    parent: std::path::PathBuf,
}

impl ImageFolder {
    /// The image folder of the examples file `out`.
    pub(crate) fn next_to(out: &std::path::Path) -> Result<Self> {
        let stem = out.file_stem().map_or_else(
            || "examples".to_owned(),
            |s| s.to_string_lossy().into_owned(),
        );
        Ok(Self {
            parent: format::directory_of(out).to_path_buf(),
            stem,
        })
    }

    /// The folder's name for `digest`.
    pub(crate) fn name(&self, digest: u64) -> String {
        format!("{}_images-{digest:016x}", self.stem)
    }

    /// Checks that the folder `dir`, found where a run's image folder goes, is one: a folder
    /// (not a link) holding exactly the images `0..count`, each a regular file. Its name's
    /// digest says they are this run's images; anything else in its place is refused, not
    /// reused or replaced (it is not this run's to remove).
    pub(crate) fn check_complete(dir: &std::path::Path, count: usize) -> Result<()> {
        let refuse = |what: String| {
            anyhow::anyhow!(
                "{}: {what}; an image folder of that name holds this run's {count} images: \
                 remove or rename it",
                dir.display()
            )
        };
        let meta = std::fs::symlink_metadata(dir)
            .with_context(|| format!("{}: cannot read", dir.display()))?;
        if !meta.is_dir() {
            return Err(refuse(if meta.is_symlink() {
                "is a symbolic link".to_owned()
            } else {
                "is not a folder".to_owned()
            }));
        }
        let mut found = 0;
        for entry in
            std::fs::read_dir(dir).with_context(|| format!("{}: cannot list", dir.display()))?
        {
            let entry = entry.with_context(|| format!("{}: cannot list", dir.display()))?;
            let name = entry.file_name();
            let index = name
                .to_str()
                .and_then(|n| n.strip_suffix(".png"))
                .filter(|n| n.len() == 6 && n.bytes().all(|b| b.is_ascii_digit()))
                .and_then(|n| n.parse::<usize>().ok())
                .filter(|&i| i < count);
            let is_file = entry.file_type().is_ok_and(|t| t.is_file());
            if index.is_none() || !is_file {
                return Err(refuse(format!(
                    "holds {}, which is not one of its images",
                    name.to_string_lossy()
                )));
            }
            found += 1;
        }
        if found != count {
            return Err(refuse(format!("holds {found} images")));
        }
        Ok(())
    }

    /// The file name of image `i`.
    pub(crate) fn file_name(i: usize) -> String {
        format!("{i:06}.png")
    }

    /// Starts writing: a temporary folder next to the examples file, removed on an interrupt
    /// or an error.
    pub(crate) fn create(self) -> Result<OpenImageFolder> {
        let temp = format::temp_dir_in(&self.parent, &format!("{}_images", self.stem))
            .with_context(|| format!("{}: cannot create a folder", self.parent.display()))?;
        Ok(OpenImageFolder {
            _unfinished: format::unfinished(temp.path().to_path_buf()),
            temp,
            parent: self.parent,
        })
    }
}

impl OpenImageFolder {
    /// Writes image `i`.
    pub(crate) fn save(&self, i: usize, image: &image::RgbaImage) -> Result<()> {
        format::save_png(&self.temp.path().join(ImageFolder::file_name(i)), image)?;
        Ok(())
    }

    /// Renames the complete folder of `count` images to `dir_name`, or keeps the folder of
    /// that name that is already there when it holds them (another run of the same images
    /// got there first).
    pub(crate) fn finish(self, dir_name: &str, count: usize) -> Result<()> {
        let dir = self.parent.join(dir_name);
        let written = self.temp.keep();
        if let Err(e) = std::fs::rename(&written, &dir) {
            let _ = std::fs::remove_dir_all(&written);
            if std::fs::symlink_metadata(&dir).is_err() {
                return Err(e).with_context(|| format!("{}: cannot create", dir.display()));
            }
            ImageFolder::check_complete(&dir, count)?;
        }
        Ok(())
    }
}

/// 64-bit FNV-1a: a digest that stays the same across Rust releases (unlike std's hasher).
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
