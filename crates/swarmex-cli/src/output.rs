//! Writing files so that an interrupted or failed write never leaves a half-written file behind.

use anyhow::{Context, Result};
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    swarmex_lab::store::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Encodes an image as PNG and writes it atomically.
pub fn write_png(path: &Path, img: &swarmex_render::image::RgbImage) -> Result<()> {
    let bytes = swarmex_render::png_bytes(img).context("cannot encode PNG")?;
    write_atomic(path, &bytes)
}
