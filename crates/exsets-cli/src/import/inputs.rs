//! The files `exsets import` reads: the frames (a folder's or those given), their masks, and
//! the keypoints CSV checked against the frames.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use exsets_core::outline::Mask;
use glam::DVec2;

use crate::format;

/// The mask of `frame` in the folder `dir` (of the frame's file name and size).
pub(crate) fn read_mask(dir: &Path, frame: &Path, (width, height): (u32, u32)) -> Result<Mask> {
    let mask_path = dir.join(frame.file_name().unwrap_or_default());
    if !mask_path.exists() {
        bail!(
            "{}: no mask for the frame {} (--masks holds one per frame, of the frame's file name)",
            mask_path.display(),
            frame.display()
        );
    }
    let image = read_image(&mask_path)?;
    if (image.width(), image.height()) != (width, height) {
        bail!(
            "{}: the mask is {}×{}, its frame {} is {width}×{height}",
            mask_path.display(),
            image.width(),
            image.height(),
            frame.display()
        );
    }
    Mask::from_image(&image).with_context(|| mask_path.display().to_string())
}

/// Reads an image, naming the file in the error.
pub(crate) fn read_image(path: &Path) -> Result<image::DynamicImage> {
    format::read_image(path).with_context(|| path.display().to_string())
}

/// The frames: the files of one folder named `*.png` (not hidden), in file-name order, or the
/// files given. A frame of the folder must be a regular file in it: a link, which may lead
/// outside the folder or to a device, is refused, as is anything else of that name.
pub(crate) fn frame_paths(given: &[PathBuf]) -> Result<Vec<PathBuf>> {
    if let [dir] = given
        && dir.is_dir()
    {
        let listing = || format!("{}: cannot list", dir.display());
        let mut frames = Vec::new();
        for entry in std::fs::read_dir(dir).with_context(listing)? {
            let entry = entry.with_context(listing)?;
            let name = entry.file_name();
            let is_frame = name
                .to_str()
                .is_some_and(|n| !n.starts_with('.') && n.ends_with(".png"));
            if !is_frame {
                continue;
            }
            let path = entry.path();
            let kind = entry.file_type().with_context(listing)?;
            if kind.is_symlink() {
                bail!(
                    "{}: a frame that is a symbolic link; frames are read from the folder \
                     itself (a link may lead outside it): copy the file in",
                    path.display()
                );
            }
            if !kind.is_file() {
                bail!("{}: a frame that is not a regular file", path.display());
            }
            frames.push(path);
        }
        frames.sort();
        if frames.is_empty() {
            bail!(
                "{}: no frames in the folder (files named *.png, not hidden)",
                dir.display()
            );
        }
        return Ok(frames);
    }
    if let Some(dir) = given.iter().find(|p| p.is_dir()) {
        bail!(
            "{}: a folder among several frames; give one folder, or image files",
            dir.display()
        );
    }
    Ok(given.to_vec())
}

/// Named 2-D keypoints per frame: the correspondence anchors.
pub(crate) struct Keypoints {
    path: PathBuf,
    /// The keypoints' names, from the header.
    names: Vec<String>,
    /// Per frame, its line in the file and its points in the header's order.
    pub(crate) points: Vec<(usize, Vec<DVec2>)>,
}

impl Keypoints {
    /// Reads `path` ([`format::load_keypoints_csv`]): one row per frame.
    pub(crate) fn load(path: &Path, frames: usize) -> Result<Self> {
        let csv = format::load_keypoints_csv(path).context("--keypoints")?;
        if csv.rows.len() != frames {
            bail!(
                "{}: {} keypoint rows for {frames} frames (one row per frame, in the frames' order)",
                path.display(),
                csv.rows.len()
            );
        }
        Ok(Self {
            path: path.to_path_buf(),
            names: csv.names,
            points: csv.rows.into_iter().map(|r| (r.line, r.points)).collect(),
        })
    }
    /// Checks that frame `i`'s keypoints lie inside its `width × height` image.
    pub(crate) fn check_inside(
        &self,
        i: usize,
        frame: &Path,
        (width, height): (u32, u32),
    ) -> Result<()> {
        let (line_no, points) = &self.points[i];
        let inside = |p: &DVec2| {
            (0.0..=f64::from(width)).contains(&p.x) && (0.0..=f64::from(height)).contains(&p.y)
        };
        if let Some(k) = points.iter().position(|p| !inside(p)) {
            bail!(
                "{} line {line_no}: keypoint `{}` at ({}, {}) is outside its frame {} ({width}×{height})",
                self.path.display(),
                crate::printable(&self.names[k]),
                points[k].x,
                points[k].y,
                frame.display()
            );
        }
        Ok(())
    }
}
