//! Lengths: in the configuration a number of cells or metres ([`Length`]), in a run's settings cells
//! ([`Cells`]).

use serde::{Deserialize, Serialize};

/// A length: a number of cells, or metres on a map that has a resolution.
///
/// In TOML and `--set`, a number is cells (`sensor_range = 5`) and a string with the unit `m` is metres
/// (`sensor_range = "1.5m"`); `"5 cells"` is also cells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Length {
    /// A number of cells.
    Cells(f64),
    /// Metres: converted to cells with the map's resolution before a run.
    Metres(f64),
}

impl Length {
    /// Returns the number of cells, or `None` for metres (which [`super::Config::resolve`] converts with
    /// the map's resolution).
    pub fn cells(self) -> Option<f64> {
        match self {
            Length::Cells(c) => Some(c),
            Length::Metres(_) => None,
        }
    }

    /// Returns the length in cells, converting metres with `resolution` (metres per cell); `None` when
    /// the length is in metres and there is no resolution.
    pub fn in_cells(self, resolution: Option<f64>) -> Option<Cells> {
        match (self, resolution) {
            (Length::Cells(c), _) => Some(Cells(c)),
            (Length::Metres(m), Some(r)) => Some(Cells(m / r)),
            (Length::Metres(_), None) => None,
        }
    }

    pub(crate) fn value(self) -> f64 {
        match self {
            Length::Cells(v) | Length::Metres(v) => v,
        }
    }
}

impl std::fmt::Display for Length {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Length::Cells(c) => write!(f, "{c}"),
            Length::Metres(m) => write!(f, "{m}m"),
        }
    }
}

impl std::str::FromStr for Length {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let expected =
            || format!("{s:?}: expected a number of cells, metres like \"1.5m\", or \"inf\"");
        let number = |v: &str| v.trim().parse::<f64>().map_err(|_| expected());
        if let Some(v) = t.strip_suffix("cells").or_else(|| t.strip_suffix("cell")) {
            Ok(Length::Cells(number(v)?))
        } else if let Some(v) = t.strip_suffix('m') {
            Ok(Length::Metres(number(v)?))
        } else {
            Ok(Length::Cells(number(t)?))
        }
    }
}

impl Serialize for Length {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Length::Cells(c) => s.serialize_f64(*c),
            Length::Metres(_) => s.serialize_str(&self.to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for Length {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Length;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number of cells, or metres like \"1.5m\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Length, E> {
                Ok(Length::Cells(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Length, E> {
                Ok(Length::Cells(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Length, E> {
                Ok(Length::Cells(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Length, E> {
                v.parse().map_err(E::custom)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A length in cells: what a run's settings hold once [`super::Config::resolve`] has converted metres.
/// It reads and writes as a plain number, as a [`Length`] in cells does.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Cells(pub f64);

impl std::fmt::Display for Cells {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// What a length of the configuration can be: [`Length`] as given, [`Cells`] once resolved. The
/// defaults are in cells.
pub trait LengthIn: Copy {
    /// A length of `c` cells.
    fn cells(c: f64) -> Self;
    /// True for an infinite length (`"inf"`, in cells or metres).
    fn is_infinite(&self) -> bool;
}

impl LengthIn for Length {
    fn cells(c: f64) -> Self {
        Length::Cells(c)
    }
    fn is_infinite(&self) -> bool {
        self.value().is_infinite()
    }
}

impl LengthIn for Cells {
    fn cells(c: f64) -> Self {
        Cells(c)
    }
    fn is_infinite(&self) -> bool {
        self.0.is_infinite()
    }
}
