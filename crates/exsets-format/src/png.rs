//! PNG encoding for outputs: a whole image, or one streamed from its rows.

use std::io::Write;
use std::path::Path;

use image::{GrayImage, RgbaImage};

use crate::error::{FormatError, FormatErrorKind as Kind};

type Result<T, E = FormatError> = std::result::Result<T, E>;

/// The largest image [`crate::Outputs::save_png_rows`] encodes whole, from one buffer (64 MiB: 4096²
/// RGBA), as the image crate does and as fast; a larger one is streamed a row at a time, so
/// that its memory is the rows', not a copy of the image.
pub(crate) const WHOLE_PNG_BYTES: usize = 1 << 26;

/// The image data [`crate::Outputs::save_png_rows`] streams to the codec at a time.
pub(crate) const STREAM_CHUNK: usize = 1 << 20;

/// Encodes a `width × height` RGBA PNG into `w` from the rows `fill` gives: whole when its
/// data is at most `whole_bytes`, else streamed a row at a time ([`crate::Outputs::save_png_rows`]).
pub(crate) fn encode_png_rows(
    w: &mut dyn Write,
    (width, height): (u32, u32),
    fill: &mut dyn FnMut(u32, &mut [u8]),
    whole_bytes: usize,
) -> std::io::Result<()> {
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    // What the image crate's default PNG encoder sets.
    encoder.set_compression(png::Compression::Fast);
    encoder.set_filter(png::Filter::Adaptive);
    let mut header = encoder.write_header().map_err(std::io::Error::other)?;
    let row_bytes = 4 * width as usize;
    if row_bytes * height as usize <= whole_bytes {
        // Small: encoded whole, as the image crate does.
        let mut data = vec![0; row_bytes * height as usize];
        for (y, row) in (0..height).zip(data.chunks_exact_mut(row_bytes)) {
            fill(y, row);
        }
        return header
            .write_image_data(&data)
            .map_err(std::io::Error::other);
    }
    let mut stream = header
        .stream_writer_with_size(STREAM_CHUNK)
        .map_err(std::io::Error::other)?;
    let mut row = vec![0; row_bytes];
    for y in 0..height {
        fill(y, &mut row);
        stream.write_all(&row)?;
    }
    stream.finish().map_err(std::io::Error::other)
}

/// `mask` encoded as an 8-bit grey PNG, with the image crate's default settings as
/// [`png_bytes`]; `path` names the output in the error.
pub(crate) fn grey_png_bytes(path: &Path, mask: &GrayImage) -> Result<Vec<u8>> {
    let mut buf = std::io::Cursor::new(Vec::new());
    mask.write_to(&mut buf, image::ImageFormat::Png)
        .map_err(|e| FormatError::file(path, Kind::Encode(e)))?;
    Ok(buf.into_inner())
}

/// `image` encoded as PNG; `path` names the output in the error.
pub(crate) fn png_bytes(path: &Path, image: &RgbaImage) -> Result<Vec<u8>> {
    let mut buf = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut buf, image::ImageFormat::Png)
        .map_err(|e| FormatError::file(path, Kind::Encode(e)))?;
    Ok(buf.into_inner())
}
