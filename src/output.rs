//! Writing files so that nothing is ever left half-written: a temporary file, then a rename.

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

/// Encodes `img` as PNG and writes it atomically.
pub fn write_png(path: &Path, img: &RgbImage) -> Result<()> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| Error::new(format!("{}: cannot encode PNG: {e}", path.display())))?;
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
