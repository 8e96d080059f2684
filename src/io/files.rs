//! Writing files so that nothing is ever left half-written (a temporary file, then a rename):
//! images in the format their name says, CSV tables from serde rows.

use crate::error::{Error, Result};
use image::RgbImage;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically, creating parent folders.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |what: &str, e: std::io::Error| {
        Error::new(format!("{}: cannot {what}: {e}", path.display()))
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail("create its folder", e))?;
    }
    let tmp = temporary_name(path);
    std::fs::write(&tmp, bytes).map_err(|e| fail("write", e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail("replace", e)
    })
}

/// The image formats smoothray writes, as a user names them.
pub const IMAGE_EXTENSIONS: &str = ".png, .jpg or .jpeg";

/// The format a file name asks for: PNG or JPEG, by its extension (any case).
pub fn image_format(path: &Path) -> Result<image::ImageFormat> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("png") => Ok(image::ImageFormat::Png),
        Some("jpg" | "jpeg") => Ok(image::ImageFormat::Jpeg),
        Some(other) => Err(Error::new(format!(
            "{}: cannot write .{other} images; name the file {IMAGE_EXTENSIONS}",
            path.display()
        ))),
        None => Err(Error::new(format!(
            "{}: no extension to say the image format; name the file {IMAGE_EXTENSIONS}",
            path.display()
        ))),
    }
}

/// Encodes `img` in the format `path` names (PNG, or JPEG at quality 95) and writes it
/// atomically.
pub fn write_image(path: &Path, img: &RgbImage) -> Result<()> {
    let format = image_format(path)?;
    let mut bytes = Vec::new();
    let mut cursor = std::io::Cursor::new(&mut bytes);
    let encoded = match format {
        image::ImageFormat::Jpeg => img.write_with_encoder(
            image::codecs::jpeg::JpegEncoder::new_with_quality(&mut cursor, 95),
        ),
        _ => img.write_to(&mut cursor, format),
    };
    encoded.map_err(|e| Error::new(format!("{}: cannot encode the image: {e}", path.display())))?;
    write_atomic(path, &bytes)
}

/// Writes `rows` as CSV with a header from their field names, atomically.
pub fn write_csv<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    let fail = |e: csv::Error| Error::new(format!("{}: cannot write CSV: {e}", path.display()));
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer.serialize(row).map_err(fail)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| Error::new(format!("{}: cannot write CSV: {e}", path.display())))?;
    write_atomic(path, &bytes)
}

/// Reads a PNG (any colour type) as 8-bit RGB.
pub fn read_png(path: &Path) -> Result<RgbImage> {
    let img = image::open(path)
        .map_err(|e| Error::new(format!("{}: cannot read image: {e}", path.display())))?;
    Ok(img.into_rgb8())
}

/// A file beside `base` named after it: `out/ch06.png` with `flat`, `png` is `out/ch06_flat.png`.
pub fn beside(base: &Path, suffix: &str, extension: &str) -> PathBuf {
    let stem = base
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    base.with_file_name(format!("{stem}_{suffix}.{extension}"))
}

/// A sibling name unique to this process: `.name.png.tmp-<pid>`.
fn temporary_name(path: &Path) -> PathBuf {
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{file}.tmp-{}", std::process::id()))
}
