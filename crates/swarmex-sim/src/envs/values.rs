//! The text of generator parameters: whole numbers, widths or ranges of widths, shares, block shapes.
//!
//! Every reader takes the key and the text as the user wrote them and fails with a [`GenError::BadValue`]
//! that names both and says what is accepted.

use super::GenError;
use std::fmt;

/// The longest side a generator makes.
pub const MAX_SIDE: usize = 4096;

/// Returns the error for `key = value`, expecting `expected`.
pub(crate) fn bad(key: &str, value: &str, expected: impl fmt::Display) -> GenError {
    GenError::BadValue {
        key: key.into(),
        value: value.into(),
        expected: expected.to_string(),
    }
}

/// Reads a whole number from `lo` to `hi`.
pub(crate) fn whole(key: &str, value: &str, lo: usize, hi: usize) -> Result<usize, GenError> {
    let expected = || bad(key, value, format!("a whole number from {lo} to {hi}"));
    let n: usize = value.trim().parse().map_err(|_| expected())?;
    if (lo..=hi).contains(&n) {
        Ok(n)
    } else {
        Err(expected())
    }
}

/// Inclusive bounds on a width, in cells: one width (`lo == hi`) or a range to draw from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Widths {
    /// The narrowest.
    pub lo: usize,
    /// The widest.
    pub hi: usize,
}

impl Widths {
    /// Exactly `w` cells.
    pub const fn exactly(w: usize) -> Widths {
        Widths { lo: w, hi: w }
    }

    /// Reads `W` or `LO-HI`, each from 1 to `max`.
    pub(crate) fn parse(key: &str, value: &str, max: usize) -> Result<Widths, GenError> {
        let expected = || {
            bad(
                key,
                value,
                format!("a width from 1 to {max}, or a range LO-HI such as 2-3"),
            )
        };
        let number = |t: &str| t.trim().parse::<usize>().map_err(|_| expected());
        let (lo, hi) = match value.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => {
                let w = number(value)?;
                (w, w)
            }
        };
        if lo == 0 || hi > max || lo > hi {
            return Err(expected());
        }
        Ok(Widths { lo, hi })
    }
}

impl fmt::Display for Widths {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.lo == self.hi {
            write!(f, "{}", self.lo)
        } else {
            write!(f, "{}-{}", self.lo, self.hi)
        }
    }
}

/// Reads a share from `0` to `max` (at most 1): a decimal such as `0.1`, or a percentage such as `10%`.
pub(crate) fn share(key: &str, value: &str, max: f64) -> Result<f64, GenError> {
    let expected = || {
        bad(
            key,
            value,
            format!(
                "a share from 0 to {max} ({}%), as a decimal such as 0.1 or a percentage such as 10%",
                100.0 * max
            ),
        )
    };
    let text = value.trim();
    let x = match text.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().map_err(|_| expected())? / 100.0,
        None => text.parse::<f64>().map_err(|_| expected())?,
    };
    if x.is_finite() && (0.0..=max).contains(&x) {
        Ok(x)
    } else {
        Err(expected())
    }
}

/// A block shape, `W x H` cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    /// Width in cells.
    pub width: usize,
    /// Height in cells.
    pub height: usize,
}

/// Reads a comma-separated list of shapes `WxH` (a shape listed twice is drawn twice as often), each side
/// from 1 to `max`.
pub(crate) fn shapes(key: &str, value: &str, max: usize) -> Result<Vec<Shape>, GenError> {
    let expected = || {
        bad(
            key,
            value,
            format!("block shapes WxH, each side from 1 to {max}, separated by commas, e.g. 1x1,2x1,1x2"),
        )
    };
    let side = |t: &str| match t.trim().parse::<usize>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        _ => Err(expected()),
    };
    value
        .split(',')
        .map(|item| {
            let (w, h) = item.split_once(['x', 'X']).ok_or_else(expected)?;
            Ok(Shape {
                width: side(w)?,
                height: side(h)?,
            })
        })
        .collect()
}

/// Writes shapes as [`shapes`] reads them.
pub(crate) fn shapes_text(shapes: &[Shape]) -> String {
    shapes
        .iter()
        .map(|s| format!("{}x{}", s.width, s.height))
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_it_writes_and_names_what_it_refuses() {
        assert_eq!(whole("doors", " 2", 1, 4).unwrap(), 2);
        let e = whole("doors", "0", 1, 4).unwrap_err().to_string();
        assert_eq!(e, "doors = \"0\": expected a whole number from 1 to 4");
        assert_eq!(
            Widths::parse("corridor", "2-3", 9).unwrap(),
            Widths { lo: 2, hi: 3 }
        );
        assert_eq!(Widths::parse("corridor", "2", 9).unwrap().to_string(), "2");
        assert_eq!(
            Widths::parse("corridor", "2-3", 9).unwrap().to_string(),
            "2-3"
        );
        for no in ["0", "3-2", "1-10", "x", "", "-"] {
            assert!(Widths::parse("corridor", no, 9).is_err(), "{no}");
        }
        assert_eq!(share("loops", "10%", 1.0).unwrap(), 0.1);
        assert_eq!(share("loops", "0.3", 1.0).unwrap(), 0.3);
        for no in ["100%", "-0.1", "nan", "inf", "a"] {
            assert!(share("density", no, 0.5).is_err(), "{no}");
        }
        let s = shapes("blocks", "1x1, 2X1,1x3", 3).unwrap();
        assert_eq!(shapes_text(&s), "1x1,2x1,1x3");
        for no in ["", "1x", "0x1", "1x4", "2", "1x1,,1x1"] {
            assert!(shapes("blocks", no, 3).is_err(), "{no}");
        }
    }
}
