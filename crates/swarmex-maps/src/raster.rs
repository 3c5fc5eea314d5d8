//! A decoded image: samples of one to four channels, before map_server's rule makes cells of them.

/// Pixels in rows from the top, each of `channels` samples in `0..=max` (grey; grey and alpha; RGB;
/// RGB and alpha).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Raster {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Samples per pixel: 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA).
    pub channels: usize,
    /// The largest sample value (255 for 8-bit images, up to 65535).
    pub max: u16,
    /// `width * height * channels` samples.
    pub samples: Vec<u16>,
}

impl Raster {
    /// Returns true when the last channel is alpha.
    pub fn has_alpha(&self) -> bool {
        self.channels == 2 || self.channels == 4
    }

    /// Returns the samples of pixel `i`.
    pub fn pixel(&self, i: usize) -> &[u16] {
        &self.samples[i * self.channels..(i + 1) * self.channels]
    }
}
