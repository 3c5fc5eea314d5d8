//! The table of configuration options: one [`OptionSpec`] a key, in the order a configuration writes
//! them. Everything about a key that is not its field in a section is here, and everything that needs
//! to know about keys reads it from here: the key list and "did you mean", the range checks and their
//! messages, which lengths [`super::Config::resolve`] converts and which defaults it fills in, how a
//! configuration is written (and which keys only when set), the experiments' classification of keys and
//! with it the columns of `runs.csv`, the viewer's form, the command line's help defaults, and the
//! README's table of options.
//!
//! Adding a key: its field (with its default) in a section of `sections.rs`, one entry here, and its use.

use super::fields::Field;
pub use super::table::OPTIONS;
use super::{Config, RunConfig};
use crate::strategy::StrategyInfo;
use serde::Serialize;

/// The section of [`Config`] that holds a key's field. Sections are how the code groups options, not how
/// users name them: every key is flat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Section {
    /// The top level: map, team, seeds, strategy.
    Run,
    /// [`super::StrategyParams`].
    Strategies,
    /// [`super::SensorConfig`].
    Sensor,
    /// [`super::MotionConfig`].
    Motion,
    /// [`super::TangJarvisConfig`].
    TangJarvis,
    /// [`super::ScheduleConfig`].
    Schedule,
    /// [`super::StartConfig`].
    Start,
    /// [`super::MapReading`].
    Reading,
    /// [`super::CommConfig`].
    Comm,
    /// [`super::FailureConfig`].
    Failure,
}

/// What a key is about, as users look for it (and as experiments classify it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Group {
    /// What is run: the map, the team, the seeds, the strategy. An experiment sets these at its top
    /// level ([`OptionSpec::run_set`]).
    Run,
    /// The paper's model as SPEC pins it down: sensor, motion, costs, congestion, schedule, starts.
    Model,
    /// A strategy's own parameter: the strategies that read it list it
    /// ([`crate::strategy::StrategyInfo::parameters`]).
    Strategy,
    /// How a map file is read and resampled.
    MapReading,
    /// Own maps and links (SPEC 11).
    Communication,
    /// Robot failures (SPEC 12).
    Failures,
    /// Options of Explore-Bench's grid model: experiments that use them get its metrics' columns.
    ExploreBench,
}

impl Group {
    /// The group's name in the documentation.
    pub fn title(self) -> &'static str {
        match self {
            Group::Run => "run",
            Group::Model => "model",
            Group::Strategy => "strategy parameter",
            Group::MapReading => "map reading",
            Group::Communication => "communication",
            Group::Failures => "failures",
            Group::ExploreBench => "Explore-Bench",
        }
    }
}

/// What a key's value is.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A length: a number of cells, or metres with a unit (`"1.5m"`) on a map with a resolution;
    /// `infinite`: `"inf"` is accepted.
    Length {
        /// Whether an infinite length is accepted.
        infinite: bool,
    },
    /// A number.
    Number,
    /// A whole number.
    Whole,
    /// `true` or `false`.
    Flag,
    /// One of a list of names.
    Choice(fn() -> Vec<&'static str>),
    /// Any text.
    Text,
    /// A list of cells `[x, y]`.
    CellList,
    /// One cell, `"x,y"`.
    Cell,
    /// A whole number, or `"inf"` for no limit.
    Limit,
    /// Failures, `"ROBOT@STEP,..."`.
    FailureList,
    /// Kinds of robots, a list of tables.
    Team,
}

impl Kind {
    /// The kind's name, as `/api/options` gives it.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Length { .. } => "length",
            Kind::Number => "number",
            Kind::Whole => "whole",
            Kind::Flag => "bool",
            Kind::Choice(_) => "choice",
            Kind::Text => "text",
            Kind::CellList => "cells",
            Kind::Cell => "cell",
            Kind::Limit => "limit",
            Kind::FailureList => "failures",
            Kind::Team => "team",
        }
    }

    /// The names a choice takes (empty for other kinds).
    pub fn choices(self) -> Vec<&'static str> {
        match self {
            Kind::Choice(names) => names(),
            _ => Vec::new(),
        }
    }
}

/// The values a numeric key accepts (beyond what its type accepts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Anything its type reads.
    Any,
    /// From `min` (inclusive) up: finite for numbers and lengths (unless the kind takes infinity).
    AtLeast(f64),
    /// Above `min`, finite.
    Above(f64),
    /// A whole number from `min` to `max`, inclusive.
    Between(u64, u64),
    /// A number in `[min, max]`.
    Closed(f64, f64),
    /// A number in `(min, max]`.
    LeftOpen(f64, f64),
    /// A number in `[min, max)`.
    RightOpen(f64, f64),
}

/// What a key's default is.
#[derive(Clone, Copy)]
pub enum DefaultIs {
    /// The value of `Config::default()` (the section's `Default`).
    Value,
    /// No value: the rule that applies instead, in words (`the YAML's, else 0.65`).
    Absent(&'static str),
    /// Filled in when a run's settings are made, by a rule given in words and as code (`cells` is the
    /// map's number of cells).
    Resolved {
        /// The rule in words (`20 × W × H`).
        doc: &'static str,
        /// The rule.
        fill: fn(&mut RunConfig, usize),
    },
}

/// When a configuration writes a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Written {
    /// Always.
    Always,
    /// Only when it differs from its default, so that configurations, reports and results folders that
    /// do not use it read and write as they did before it existed.
    WhenSet,
}

/// One configuration option.
pub struct OptionSpec {
    /// The flat key, as TOML, JSON and `--set` name it.
    pub key: &'static str,
    /// The section whose field holds it.
    pub section: Section,
    /// What it is about.
    pub group: Group,
    /// What its value is.
    pub kind: Kind,
    /// What values it accepts beyond its type.
    pub range: Range,
    /// What a value is, as its range's message names it (`probability`); `None`: `number`, `length`
    /// or `whole number`, by its kind.
    pub noun: Option<&'static str>,
    /// Its default.
    pub default: DefaultIs,
    /// When a configuration writes it.
    pub written: Written,
    /// Where an experiment file sets it instead of `[config]` (`maps`, `robots`, `seed`,
    /// `strategies`): part of the run set, not an option of every run.
    pub run_set: Option<&'static str>,
    /// What it means, in one line.
    pub doc: &'static str,
    pub(crate) field: Field,
}

/// A table entry with the common settings: always written, no range, the section's default, not part
/// of the run set.
pub(super) const fn spec(
    key: &'static str,
    section: Section,
    group: Group,
    kind: Kind,
    doc: &'static str,
    field: Field,
) -> OptionSpec {
    OptionSpec {
        key,
        section,
        group,
        kind,
        range: Range::Any,
        noun: None,
        default: DefaultIs::Value,
        written: Written::Always,
        run_set: None,
        doc,
        field,
    }
}

impl OptionSpec {
    pub(super) const fn range(self, range: Range) -> Self {
        OptionSpec { range, ..self }
    }

    pub(super) const fn noun(self, noun: &'static str) -> Self {
        OptionSpec {
            noun: Some(noun),
            ..self
        }
    }

    pub(super) const fn default(self, default: DefaultIs) -> Self {
        OptionSpec { default, ..self }
    }

    pub(super) const fn when_set(self) -> Self {
        OptionSpec {
            written: Written::WhenSet,
            ..self
        }
    }

    pub(super) const fn run_set(self, field: &'static str) -> Self {
        OptionSpec {
            run_set: Some(field),
            ..self
        }
    }

    /// Returns what the key accepts, as its range error says it (`a finite number >= 0`), or `None` for
    /// any value of its kind.
    pub fn expected(&self) -> Option<String> {
        let noun = self.noun.unwrap_or(match self.kind {
            Kind::Length { .. } => "length",
            Kind::Whole => "whole number",
            _ => "number",
        });
        Some(match self.range {
            Range::Any => return None,
            Range::AtLeast(min) => match self.kind {
                Kind::Whole => format!("at least {min}"),
                Kind::Limit => format!("a whole number >= {min} or \"inf\""),
                Kind::Length { infinite: true } => {
                    format!("a length >= {min} (cells, metres like \"5m\") or \"inf\"")
                }
                _ => format!("a finite {noun} >= {min}"),
            },
            Range::Above(min) => format!("a finite {noun} > {min}"),
            Range::Between(min, max) => format!("a {noun} from {min} to {max}"),
            Range::Closed(min, max) => format!("a {noun} in [{min}, {max}]"),
            Range::LeftOpen(min, max) => format!("a {noun} in ({min}, {max}]"),
            Range::RightOpen(min, max) => format!("a {noun} in [{min}, {max})"),
        })
    }

    /// Returns the least and greatest value the key's range takes, where it has them (a form's `min` and
    /// `max`; an open end is given as the bound it approaches).
    pub fn bounds(&self) -> (Option<f64>, Option<f64>) {
        match self.range {
            Range::Any => (None, None),
            Range::AtLeast(min) | Range::Above(min) => (Some(min), None),
            Range::Between(min, max) => (Some(min as f64), Some(max as f64)),
            Range::Closed(min, max) | Range::LeftOpen(min, max) | Range::RightOpen(min, max) => {
                (Some(min), Some(max))
            }
        }
    }

    /// Returns true when `value` lies in the key's range (infinity only for lengths that take it).
    pub fn accepts(&self, value: f64) -> bool {
        let infinite_ok = matches!(self.kind, Kind::Length { infinite: true } | Kind::Limit);
        let finite = value.is_finite() || (infinite_ok && value == f64::INFINITY);
        match self.range {
            Range::Any => true,
            Range::AtLeast(min) => finite && value >= min,
            Range::Above(min) => finite && value > min,
            Range::Between(min, max) => value >= min as f64 && value <= max as f64,
            Range::Closed(min, max) => value >= min && value <= max,
            Range::LeftOpen(min, max) => value > min && value <= max,
            Range::RightOpen(min, max) => value >= min && value < max,
        }
    }

    /// Returns the key's default as TOML writes it (`5.0`, `"tang-jarvis"`), or `None` when it has no
    /// value of its own ([`DefaultIs::Absent`], [`DefaultIs::Resolved`]).
    pub fn default_toml(&self) -> Option<toml::Value> {
        match self.default {
            DefaultIs::Value => {
                let value = (self.field.given)(super::fields::defaults());
                Some(toml::Value::try_from(value).expect("a default writes as TOML"))
            }
            DefaultIs::Absent(_) | DefaultIs::Resolved { .. } => None,
        }
    }

    /// Returns the key's default in words: the value as a user writes it (`5`, `tang-jarvis`, `inf`), or
    /// the rule that stands for it (`20 × W × H`).
    pub fn default_text(&self) -> String {
        match self.default {
            DefaultIs::Absent(doc) | DefaultIs::Resolved { doc, .. } => doc.to_string(),
            DefaultIs::Value => match self.default_toml() {
                Some(toml::Value::String(s)) => s,
                Some(toml::Value::Float(f)) if f.is_infinite() => "inf".into(),
                // Whole numbers of cells or units read as such (`5`, not `5.0`).
                Some(toml::Value::Float(f)) if f.fract() == 0.0 && f.abs() < 1e15 => {
                    format!("{}", f as i64)
                }
                Some(other) => other.to_string(),
                None => String::new(),
            },
        }
    }

    /// Returns the strategies whose parameter this key is (none for other groups).
    pub fn strategies(&self) -> Vec<&'static StrategyInfo> {
        crate::strategy::STRATEGIES
            .iter()
            .copied()
            .filter(|s| s.parameters.contains(&self.key))
            .collect()
    }

    /// Returns true when `config` holds the key's default.
    pub fn is_default(&self, config: &Config) -> bool {
        (self.field.is_default)(config)
    }
}

/// Returns the option of `key`.
pub fn option(key: &str) -> Option<&'static OptionSpec> {
    OPTIONS.iter().find(|o| o.key == key)
}

/// Returns every key, in the order a configuration writes them.
pub fn keys() -> impl Iterator<Item = &'static str> {
    OPTIONS.iter().map(|o| o.key)
}

/// Returns the README's table of options: one row a key, in the table's order, with its group, its
/// default as a configuration writes it (or the rule that stands for it) and its doc, a strategy's
/// parameter led by the strategies that read it.
pub fn markdown_table() -> String {
    let mut out = String::from("| key | group | default | meaning |\n|---|---|---|---|\n");
    for spec in OPTIONS {
        let default = match spec.default {
            DefaultIs::Value => format!("`{}`", markdown_value(spec)),
            DefaultIs::Absent(doc) | DefaultIs::Resolved { doc, .. } => doc.to_string(),
        };
        let users: Vec<String> = spec
            .strategies()
            .iter()
            .map(|s| format!("`{}`", s.name))
            .collect();
        let doc = match users.is_empty() {
            true => spec.doc.to_string(),
            false => format!("{}: {}", users.join(", "), spec.doc),
        };
        let doc = match spec.expected() {
            Some(expected) => format!("{doc}; {expected}"),
            None => doc,
        };
        out += &format!(
            "| `{}` | {} | {default} | {} |\n",
            spec.key,
            spec.group.title(),
            doc.replace('|', "\\|")
        );
    }
    out
}

/// A default as a configuration file writes it (`5.0`, `4`, `"inf"`, `"tang-jarvis"`).
fn markdown_value(spec: &OptionSpec) -> String {
    match spec.default_toml() {
        Some(toml::Value::Float(f)) if f.is_infinite() => "\"inf\"".into(),
        Some(value) => value.to_string(),
        None => String::new(),
    }
}
