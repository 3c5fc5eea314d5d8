//! PGM images (Netpbm greymaps): P5 (binary) and P2 (plain text), with `#` comments in the header and
//! maxval up to 65535 (two bytes per sample, most significant first, in P5).

use crate::raster::Raster;
use crate::{check_size, Place, Problem, ReadOptions};

/// Reads the header tokens of a PGM: skips whitespace and `#` comments, tracking lines.
struct Header<'a> {
    bytes: &'a [u8],
    at: usize,
    line: usize,
}

impl<'a> Header<'a> {
    fn skip_space(&mut self) {
        while let Some(&b) = self.bytes.get(self.at) {
            if b == b'#' {
                while self.bytes.get(self.at).is_some_and(|&b| b != b'\n') {
                    self.at += 1;
                }
            } else if b.is_ascii_whitespace() {
                if b == b'\n' {
                    self.line += 1;
                }
                self.at += 1;
            } else {
                break;
            }
        }
    }

    /// Returns the next whole number, named `what` in errors.
    fn number(&mut self, what: &str) -> Result<u64, Problem> {
        self.skip_space();
        let start = self.at;
        while self.bytes.get(self.at).is_some_and(u8::is_ascii_digit) {
            self.at += 1;
        }
        if start == self.at {
            let found = match self.bytes.get(self.at) {
                None => "the end of the file".to_string(),
                Some(&b) => format!("{:?}", b as char),
            };
            return Err(Problem::line(
                self.line,
                format!("expected the {what} (a whole number), found {found}"),
            ));
        }
        let digits = std::str::from_utf8(&self.bytes[start..self.at]).expect("ASCII digits");
        digits
            .parse()
            .map_err(|_| Problem::line(self.line, format!("the {what} {digits} is too large")))
    }
}

/// Parses a P5 or P2 PGM into a one-channel raster.
pub fn parse(bytes: &[u8], options: &ReadOptions) -> Result<Raster, Problem> {
    let plain = match bytes.get(..2) {
        Some(b"P5") => false,
        Some(b"P2") => true,
        Some([b'P', d]) if d.is_ascii_digit() => {
            return Err(Problem::line(
                1,
                format!(
                "Netpbm type P{} is not supported: expected a greymap, P5 (binary) or P2 (plain)",
                *d as char
            ),
            ))
        }
        _ => {
            return Err(Problem::line(
                1,
                "not a PGM image: expected the magic number P5 or P2",
            ))
        }
    };
    let mut header = Header {
        bytes,
        at: 2,
        line: 1,
    };
    if !bytes
        .get(2)
        .is_some_and(|b| b.is_ascii_whitespace() || *b == b'#')
    {
        return Err(Problem::line(
            1,
            "expected whitespace after the magic number",
        ));
    }
    let width = header.number("width")?;
    let height = header.number("height")?;
    let size_line = header.line;
    let maxval = header.number("maxval")?;
    if !(1..=65535).contains(&maxval) {
        return Err(Problem::line(
            header.line,
            format!("maxval {maxval}: expected 1 to 65535"),
        ));
    }
    check_size(width, height, options, Place::Line(size_line))?;
    // Every sample takes at least a byte of the file (two for 16-bit binary samples): a header larger
    // than the file is refused before anything is allocated for it.
    let least = if !plain && maxval > 255 { 2 } else { 1 };
    let rest = bytes.len().saturating_sub(header.at) as u64;
    if width.saturating_mul(height).saturating_mul(least) > rest {
        return Err(Problem::line(
            size_line,
            format!(
                "the header says {width} x {height} pixels, but only {rest} bytes follow it: the file is \
                 truncated or its header wrong"
            ),
        ));
    }
    let (width, height) = (width as usize, height as usize);
    let count = width * height;
    let mut samples = Vec::with_capacity(count);
    if plain {
        for i in 0..count {
            let what = format!("sample of pixel ({}, {})", i % width, i / width);
            let v = header.number(&what).map_err(|p| {
                if header.at >= bytes.len() {
                    Problem::line(
                        header.line,
                        format!("the file ends after {i} of {count} samples ({width} x {height})"),
                    )
                } else {
                    p
                }
            })?;
            if v > maxval {
                return Err(Problem::line(
                    header.line,
                    format!("{what} is {v}, over maxval {maxval}"),
                ));
            }
            samples.push(v as u16);
        }
    } else {
        // Exactly one whitespace byte separates maxval from the samples.
        match bytes.get(header.at) {
            Some(b) if b.is_ascii_whitespace() => header.at += 1,
            _ => {
                return Err(Problem::line(
                    header.line,
                    "expected one whitespace byte after maxval, then the samples",
                ))
            }
        }
        let wide = maxval > 255;
        let size = if wide { 2 } else { 1 };
        let data = &bytes[header.at..];
        let need = count * size;
        if data.len() < need {
            return Err(Problem::file(format!(
                "the image data holds {} of {count} samples ({width} x {height}, {size} byte(s) each): \
                 the file is truncated",
                data.len() / size
            )));
        }
        for i in 0..count {
            let v = if wide {
                u16::from_be_bytes([data[2 * i], data[2 * i + 1]])
            } else {
                data[i] as u16
            };
            if v as u64 > maxval {
                return Err(Problem::file(format!(
                    "the sample of pixel ({}, {}) is {v}, over maxval {maxval}",
                    i % width,
                    i / width
                )));
            }
            samples.push(v);
        }
    }
    Ok(Raster {
        width,
        height,
        channels: 1,
        max: maxval as u16,
        samples,
    })
}

/// Writes one-channel 8-bit pixels as a P5 PGM.
pub fn write_p5(pixels: &swarmex_grid::Grid<u8>) -> Vec<u8> {
    let mut out = format!(
        "P5\n# swarmex\n{} {}\n255\n",
        pixels.width(),
        pixels.height()
    )
    .into_bytes();
    out.extend_from_slice(pixels.cells());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_default(bytes: &[u8]) -> Result<Raster, Problem> {
        parse(bytes, &ReadOptions::default())
    }

    #[test]
    fn reads_p5_and_p2_with_comments() {
        let p5 = b"P5\n# made by hand\n3 2 # width height\n255\n\x00\x10\x20\x30\x40\xff";
        let r = parse_default(p5).unwrap();
        assert_eq!((r.width, r.height, r.max), (3, 2, 255));
        assert_eq!(r.samples, vec![0, 16, 32, 48, 64, 255]);
        let p2 = b"P2\n# plain\n3 2\n15\n0 1 2\n# a comment inside\n3 4 15\n";
        let r = parse_default(p2).unwrap();
        assert_eq!((r.max, r.samples.clone()), (15, vec![0, 1, 2, 3, 4, 15]));
    }

    #[test]
    fn reads_sixteen_bit_samples() {
        let r = parse_default(b"P5 2 1 65535\n\x01\x00\xff\xff").unwrap();
        assert_eq!(r.samples, vec![256, 65535]);
    }

    #[test]
    fn names_what_is_wrong() {
        let msg = |b: &[u8]| parse_default(b).unwrap_err();
        assert_eq!(msg(b"P6\n1 1\n255\n\0").place, Place::Line(1));
        assert!(msg(b"P5\n2 2\n255\n\0\0\0").message.contains("truncated"));
        assert!(msg(b"P5\n2\n").message.contains("height"));
        assert!(msg(b"P5\n0 3\n255\n").message.contains("at least one cell"));
        assert!(msg(b"P5\n1 1\n0\n\0").message.contains("maxval 0"));
        assert!(msg(b"P2\n2 1\n9\n3 10\n").message.contains("over maxval"));
        assert!(msg(b"P2\n2 1\n9\n3\n")
            .message
            .contains("ends after 1 of 2"));
        let big = ReadOptions {
            max_cells: 10,
            ..ReadOptions::default()
        };
        assert!(parse(b"P5\n4 4\n255\n", &big)
            .unwrap_err()
            .message
            .contains("over the limit"));
        assert!(msg(b"P5\n99999999999999999999 1\n255\n")
            .message
            .contains("too large"));
    }
}
