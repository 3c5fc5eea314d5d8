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

/// Checks, before any work is done, that files can be written into the folder `dir`, which may not exist
/// yet: the nearest folder that exists takes a new file.
pub fn check_folder_writable(dir: &Path) -> Result<()> {
    let mut at = dir;
    while !at.exists() {
        match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => at = p,
            _ => return check_writable(&Path::new(".").join(".swarmex")),
        }
    }
    if !at.is_dir() {
        anyhow::bail!(
            "cannot write into {}: {} is not a folder",
            dir.display(),
            at.display()
        );
    }
    check_writable(&at.join(".swarmex"))
}

/// Checks, before any work is done, that `path` can be written: it is not a folder, and its folder exists
/// and takes a new file (tried with a probe file, removed at once). So a run never computes for minutes
/// to fail at its last step.
pub fn check_writable(path: &Path) -> Result<()> {
    let fail = |why: String| anyhow::anyhow!("cannot write {}: {why}", path.display());
    if path.is_dir() {
        return Err(fail("it is a folder".into()));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !folder.is_dir() {
        return Err(fail(format!("no folder {}", folder.display())));
    }
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let probe = folder.join(format!(".{name}.{}.probe", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| fail(e.to_string()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}
