//! PNG images, through the `image` crate: grey, grey and alpha, RGB, RGBA, 8 or 16 bits (palettes are
//! expanded to RGB).

use crate::raster::Raster;
use crate::{check_size, Place, Problem, ReadOptions};
use image::codecs::png::{PngDecoder, PngEncoder};
use image::{DynamicImage, ImageDecoder, ImageEncoder};
use std::io::Cursor;

/// Parses a PNG into a raster, checking its declared size before decoding the pixels.
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster, Problem> {
    let bad = |e: image::ImageError| Problem::file(format!("not a readable PNG image: {e}"));
    let decoder = PngDecoder::new(Cursor::new(bytes)).map_err(bad)?;
    let (width, height) = decoder.dimensions();
    check_size(width as u64, height as u64, options, Place::File)?;
    let image = DynamicImage::from_decoder(decoder).map_err(bad)?;
    let (width, height) = (width as usize, height as usize);
    let (channels, max, samples): (usize, u16, Vec<u16>) = match image {
        DynamicImage::ImageLuma8(i) => (1, 255, widen(i.into_raw())),
        DynamicImage::ImageLumaA8(i) => (2, 255, widen(i.into_raw())),
        DynamicImage::ImageRgb8(i) => (3, 255, widen(i.into_raw())),
        DynamicImage::ImageRgba8(i) => (4, 255, widen(i.into_raw())),
        DynamicImage::ImageLuma16(i) => (1, 65535, i.into_raw()),
        DynamicImage::ImageLumaA16(i) => (2, 65535, i.into_raw()),
        DynamicImage::ImageRgb16(i) => (3, 65535, i.into_raw()),
        DynamicImage::ImageRgba16(i) => (4, 65535, i.into_raw()),
        other => (4, 255, widen(other.to_rgba8().into_raw())),
    };
    Ok(Raster {
        width,
        height,
        channels,
        max,
        samples,
    })
}

fn widen(v: Vec<u8>) -> Vec<u16> {
    v.into_iter().map(u16::from).collect()
}

/// Writes one-channel 8-bit pixels as a grey PNG.
pub fn write_grey(pixels: &swarmex_grid::Grid<u8>) -> Vec<u8> {
    let mut out = Vec::new();
    PngEncoder::new(&mut out)
        .write_image(
            pixels.cells(),
            pixels.width() as u32,
            pixels.height() as u32,
            image::ExtendedColorType::L8,
        )
        .expect("encoding a PNG into memory cannot fail");
    out
}
