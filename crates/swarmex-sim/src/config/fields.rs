//! How the option table reaches one field of a configuration: [`Field`], made by [`field!`] from the
//! field's path, and [`AsNumber`], the numeric reading a range is checked on.
//!
//! A field has the same path in a [`Config`] and in its resolved form, a [`RunConfig`]; only lengths
//! change type (a [`Length`] given, [`Cells`] resolved), and `field!(length PATH)` converts them.

use super::{Cells, Config, FailureList, Length, RunConfig, Team};
use std::sync::LazyLock;

/// One option's field, reached from the table: written, read from TOML, compared with its default,
/// checked against its range, and carried into a run's settings.
pub(crate) struct Field {
    /// The value as a configuration writes it.
    pub given: for<'a> fn(&'a Config) -> &'a dyn erased_serde::Serialize,
    /// The value as a run's settings write it.
    pub resolved: for<'a> fn(&'a RunConfig) -> &'a dyn erased_serde::Serialize,
    /// Sets the field from a TOML value, read as the field's type reads it (serde's message on error).
    pub set: fn(&mut Config, toml::Value) -> Result<(), toml::de::Error>,
    /// Whether the field holds its default.
    pub is_default: fn(&Config) -> bool,
    /// Whether the field of a run's settings holds its default.
    pub is_default_resolved: fn(&RunConfig) -> bool,
    /// The field as a number, for its range; `None` when absent or not a number.
    pub number: fn(&Config) -> Option<f64>,
    /// The field as an error message shows it.
    pub shown: fn(&Config) -> String,
    /// Carries the field into a run's settings, a length converted to cells with the map's resolution
    /// (metres per cell); false for a length in metres on a map without one.
    pub resolve: fn(&Config, &mut RunConfig, Option<f64>) -> bool,
}

/// The [`Field`] at a path of [`Config`]: `field!(motion.stay_cost)`, `field!(length sensor.range)`
/// for a length, which a run's settings hold in cells, or `field!(seed seed)` for a seed, which may be
/// above TOML's largest integer (`runs.csv` writes any u64) and is then read from its digits.
macro_rules! field {
    (length $($path:ident).+) => {
        field!(@with $($path).+; |c, r, resolution| match c.$($path).+.in_cells(resolution) {
            Some(cells) => {
                r.$($path).+ = cells;
                true
            }
            None => false,
        }; serde::Deserialize::deserialize)
    };
    (team $($path:ident).+) => {
        field!(@with $($path).+; |c, r, resolution| match c.$($path).+.in_cells(resolution) {
            Some(team) => {
                r.$($path).+ = team;
                true
            }
            None => false,
        }; serde::Deserialize::deserialize)
    };
    (seed $($path:ident).+) => {
        field!(@with $($path).+; |c, r, _| {
            r.$($path).+ = c.$($path).+.clone();
            true
        }; $crate::config::fields::SeedValue::read)
    };
    ($($path:ident).+) => {
        field!(@with $($path).+; |c, r, _| {
            r.$($path).+ = c.$($path).+.clone();
            true
        }; serde::Deserialize::deserialize)
    };
    (@with $($path:ident).+; $resolve:expr; $read:path) => {
        $crate::config::fields::Field {
            given: |c| &c.$($path).+,
            resolved: |c| &c.$($path).+,
            set: |c, v| {
                c.$($path).+ = $read(v)?;
                Ok(())
            },
            is_default: |c| c.$($path).+ == $crate::config::fields::defaults().$($path).+,
            is_default_resolved: |c| {
                c.$($path).+ == $crate::config::fields::resolved_defaults().$($path).+
            },
            number: |c| $crate::config::fields::AsNumber::as_number(&c.$($path).+),
            shown: |c| $crate::config::fields::AsNumber::shown(&c.$($path).+),
            resolve: $resolve,
        }
    };
}
pub(crate) use field;

/// A seed as a configuration reads it: a TOML integer, or (above TOML's `i64`) the number's digits,
/// as `--set seed=N` passes a number too large for TOML.
pub(crate) trait SeedValue: Sized {
    fn read(value: toml::Value) -> Result<Self, toml::de::Error>;
}

impl SeedValue for u64 {
    fn read(value: toml::Value) -> Result<Self, toml::de::Error> {
        use serde::de::Error;
        match value {
            toml::Value::String(digits)
                if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) =>
            {
                digits.parse().map_err(|_| {
                    toml::de::Error::custom(format!(
                        "invalid value: {digits}, expected a whole number up to {}",
                        u64::MAX
                    ))
                })
            }
            other => serde::Deserialize::deserialize(other),
        }
    }
}

impl SeedValue for Option<u64> {
    fn read(value: toml::Value) -> Result<Self, toml::de::Error> {
        u64::read(value).map(Some)
    }
}

/// The default configuration, made once.
pub(crate) fn defaults() -> &'static Config {
    static DEFAULTS: LazyLock<Config> = LazyLock::new(Config::default);
    &DEFAULTS
}

/// The default configuration in its resolved form, made once.
pub(crate) fn resolved_defaults() -> &'static RunConfig {
    static DEFAULTS: LazyLock<RunConfig> = LazyLock::new(RunConfig::default);
    &DEFAULTS
}

/// A field's value as a number, for the range checks; fields that are no number keep the defaults
/// (`None`).
pub(crate) trait AsNumber {
    /// The number, or `None`.
    fn as_number(&self) -> Option<f64> {
        None
    }
    /// The value as an error about its range shows it.
    fn shown(&self) -> String {
        String::new()
    }
}

macro_rules! numbers {
    ($($t:ty),+) => {$(
        impl AsNumber for $t {
            fn as_number(&self) -> Option<f64> {
                Some(*self as f64)
            }
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )+};
}
numbers!(f64, u32, u64, usize);

impl AsNumber for Length {
    fn as_number(&self) -> Option<f64> {
        Some(self.value())
    }
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl AsNumber for Cells {
    fn as_number(&self) -> Option<f64> {
        Some(self.0)
    }
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl<T: AsNumber> AsNumber for Option<T> {
    fn as_number(&self) -> Option<f64> {
        self.as_ref().and_then(T::as_number)
    }
    fn shown(&self) -> String {
        self.as_ref().map(T::shown).unwrap_or_default()
    }
}

impl AsNumber for bool {}
impl AsNumber for String {}
impl AsNumber for Vec<[usize; 2]> {}
impl AsNumber for FailureList {}
impl AsNumber for Team {}
