//! The values of the communication keys that are neither lengths nor choices: [`Limit`] (a whole number
//! or no limit, as `record_ttl` and `comm_bandwidth` take) and [`BaseCell`] (where a base station stands).

use serde::{Deserialize, Serialize};

/// A whole number, or no limit (`"inf"`): `record_ttl` in steps, `comm_bandwidth` in cells a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// At most this many.
    Finite(u64),
    /// No limit.
    Unlimited,
}

impl Limit {
    /// Returns the limit, or `None` when there is none.
    pub fn finite(self) -> Option<u64> {
        match self {
            Limit::Finite(n) => Some(n),
            Limit::Unlimited => None,
        }
    }

    /// Returns true when `value` is within the limit.
    pub fn allows(self, value: u64) -> bool {
        self.finite().is_none_or(|n| value <= n)
    }
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::Finite(n) => write!(f, "{n}"),
            Limit::Unlimited => f.write_str("inf"),
        }
    }
}

impl Serialize for Limit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Limit::Finite(n) => s.serialize_u64(*n),
            Limit::Unlimited => s.serialize_str("inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Limit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        const EXPECTED: &str = "a whole number or \"inf\"";
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Limit;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Limit, E> {
                u64::try_from(v)
                    .map(Limit::Finite)
                    .map_err(|_| E::custom(format!("{v}: expected {EXPECTED}")))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Limit, E> {
                Ok(Limit::Finite(v))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Limit, E> {
                if v == f64::INFINITY {
                    Ok(Limit::Unlimited)
                } else if v >= 0.0 && v.fract() == 0.0 && v < 2f64.powi(63) {
                    Ok(Limit::Finite(v as u64))
                } else {
                    Err(E::custom(format!("{v}: expected {EXPECTED}")))
                }
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Limit, E> {
                match v.trim() {
                    "inf" => Ok(Limit::Unlimited),
                    text => text
                        .parse::<u64>()
                        .map(Limit::Finite)
                        .map_err(|_| E::custom(format!("{text:?}: expected {EXPECTED}"))),
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl super::fields::AsNumber for Limit {
    fn as_number(&self) -> Option<f64> {
        Some(self.finite().map_or(f64::INFINITY, |n| n as f64))
    }
    fn shown(&self) -> String {
        self.to_string()
    }
}

/// The cell a base station stands on, written `"x,y"` (or `[x, y]`), columns and rows from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BaseCell {
    /// The column.
    pub x: usize,
    /// The row.
    pub y: usize,
}

impl std::fmt::Display for BaseCell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{}", self.x, self.y)
    }
}

impl std::str::FromStr for BaseCell {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?}: expected a cell \"x,y\" (column and row from 0)");
        let (x, y) = s.split_once(',').ok_or_else(bad)?;
        Ok(BaseCell {
            x: x.trim().parse().map_err(|_| bad())?,
            y: y.trim().parse().map_err(|_| bad())?,
        })
    }
}

impl Serialize for BaseCell {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for BaseCell {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Written {
            Text(String),
            Pair([usize; 2]),
        }
        match Written::deserialize(d).map_err(|_| {
            serde::de::Error::custom("expected a cell \"x,y\" (column and row from 0)")
        })? {
            Written::Text(text) => text.parse().map_err(serde::de::Error::custom),
            Written::Pair([x, y]) => Ok(BaseCell { x, y }),
        }
    }
}

impl super::fields::AsNumber for BaseCell {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_read_whole_numbers_and_inf() {
        let read = |text: &str| {
            toml::from_str::<toml::Table>(&format!("v = {text}")).unwrap()["v"]
                .clone()
                .try_into::<Limit>()
        };
        assert_eq!(read("20").unwrap(), Limit::Finite(20));
        assert_eq!(read("\"inf\"").unwrap(), Limit::Unlimited);
        assert_eq!(read("inf").unwrap(), Limit::Unlimited);
        assert_eq!(read("\"7\"").unwrap(), Limit::Finite(7));
        assert!(read("-1").unwrap_err().to_string().contains("whole number"));
        assert!(read("2.5").is_err());
        assert!(Limit::Finite(3).allows(3) && !Limit::Finite(3).allows(4));
        assert!(Limit::Unlimited.allows(u64::MAX));
    }

    #[test]
    fn base_cells_read_as_text_or_pairs() {
        assert_eq!("3, 4".parse::<BaseCell>().unwrap(), BaseCell { x: 3, y: 4 });
        assert!("3".parse::<BaseCell>().is_err());
        assert!("a,4".parse::<BaseCell>().is_err());
        let pair: BaseCell = toml::Value::Array(vec![1.into(), 2.into()])
            .try_into()
            .unwrap();
        assert_eq!(pair.to_string(), "1,2");
    }
}
