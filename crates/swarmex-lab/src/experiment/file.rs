//! The experiment file as written, and its `maps` entries expanded into map names (a family of
//! generated maps into one recipe per combination of values and seed).

use super::{ExperimentError, MAX_RUNS};
use serde::Deserialize;
use swarmex_sim::envs::{NamedMap, PaperEnv, Recipe};
use swarmex_sim::ConfigError;

/// The file as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct File {
    pub(super) name: Option<String>,
    pub(super) description: Option<String>,
    #[serde(default = "default_maps")]
    pub(super) maps: Vec<MapEntry>,
    #[serde(default = "default_robots")]
    pub(super) robots: OneOrMany,
    #[serde(default = "default_trials")]
    pub(super) trials: usize,
    #[serde(default)]
    pub(super) seed: u64,
    pub(super) strategies: Option<Vec<String>>,
    #[serde(default)]
    pub(super) config: toml::Table,
}

impl File {
    /// Reads the file's TOML (the message names line and key, and the closest to a mistyped one).
    pub(super) fn parse(text: &str) -> Result<File, ExperimentError> {
        const FIELDS: [&str; 8] = [
            "name",
            "description",
            "maps",
            "robots",
            "trials",
            "seed",
            "strategies",
            "config",
        ];
        // serde names the type it wanted; a user wants to hear what to write.
        let plain = |message: String| {
            message.replace(
                "data did not match any variant of untagged enum OneOrMany",
                "robots: expected a team size (a whole number, at least 1) or a list of team sizes",
            )
        };
        toml::from_str(text).map_err(|e| match swarmex_sim::config::toml_error(&e, &FIELDS) {
            ConfigError::Toml(message) => ExperimentError::Toml(plain(message)),
            other => ExperimentError::Toml(plain(other.to_string())),
        })
    }

    /// Takes the strategies' names: the top-level `strategies`, or `[config] strategy` (one name or a
    /// list), or the paper's planner; with where they were given.
    pub(super) fn strategy_names(
        &mut self,
    ) -> Result<(Vec<String>, &'static str), ExperimentError> {
        let in_config = "[config] strategy";
        let not_a_name = |message: String| ExperimentError::UnknownStrategy {
            key: in_config,
            message,
        };
        match (self.strategies.take(), self.config.remove("strategy")) {
            (Some(_), Some(_)) => Err(ExperimentError::StrategiesTwice),
            (Some(names), None) => Ok((names, "strategies")),
            (None, Some(toml::Value::String(s))) => Ok((vec![s], in_config)),
            (None, Some(toml::Value::Array(values))) => {
                let names = values
                    .into_iter()
                    .map(|v| match v {
                        toml::Value::String(s) => Ok(s),
                        other => Err(not_a_name(format!("expected strategy names, got {other}"))),
                    })
                    .collect::<Result<_, _>>()?;
                Ok((names, in_config))
            }
            (None, Some(other)) => Err(not_a_name(format!(
                "expected a strategy name or a list, got {other}"
            ))),
            (None, None) => Ok((vec!["tang-jarvis".into()], "strategies")),
        }
    }

    /// Expands `maps` into map names, in order (a table into its family).
    pub(super) fn expand_maps(&mut self) -> Result<Vec<String>, ExperimentError> {
        if self.maps.is_empty() {
            return Err(ExperimentError::Empty("maps"));
        }
        let mut maps = Vec::new();
        for (i, entry) in std::mem::take(&mut self.maps).into_iter().enumerate() {
            maps.extend(expand_map(i + 1, entry)?);
        }
        Ok(maps)
    }
}

/// A team size or a list of them.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum OneOrMany {
    One(usize),
    Many(Vec<usize>),
}

impl OneOrMany {
    pub(super) fn to_vec(&self) -> Vec<usize> {
        match self {
            OneOrMany::One(n) => vec![*n],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

/// One entry of `maps`: a name, or a table of generated maps.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum MapEntry {
    Name(String),
    Generated(toml::Table),
}

fn default_maps() -> Vec<MapEntry> {
    vec![MapEntry::Name("random".into())]
}

/// Returns the names an entry of `maps` stands for: a shipped or generated map's canonical name, a file's
/// path as written, or every recipe of a table.
fn expand_map(entry: usize, map: MapEntry) -> Result<Vec<String>, ExperimentError> {
    let fail = |message: String| ExperimentError::Map { entry, message };
    let table = match map {
        MapEntry::Name(name) => {
            return match NamedMap::parse(&name) {
                Ok(Some(named)) => Ok(vec![named.name()]),
                Ok(None) => Ok(vec![name]),
                Err(e) => Err(fail(format!("{name:?}: {e}"))),
            }
        }
        MapEntry::Generated(table) => table,
    };
    let env: PaperEnv = match table.get("env") {
        Some(toml::Value::String(name)) => name.parse().map_err(fail)?,
        Some(other) => {
            return Err(fail(format!(
                "env = {other}: expected maze, random, empty or chamber"
            )))
        }
        None => return Err(fail(
            "a table of generated maps needs env = \"maze\", \"random\", \"empty\" or \"chamber\""
                .into(),
        )),
    };
    let mut seeds: Option<Vec<String>> = None;
    let mut lists: Vec<(&'static str, Vec<String>)> = Vec::new();
    for (key, value) in &table {
        let values: Vec<&toml::Value> = match value {
            toml::Value::Array(items) if items.is_empty() => {
                return Err(fail(format!("{key} has no values")))
            }
            toml::Value::Array(items) => items.iter().collect(),
            one => vec![one],
        };
        let texts = values
            .iter()
            .map(|v| match v {
                toml::Value::String(s) => Ok(s.clone()),
                toml::Value::Integer(_) | toml::Value::Float(_) | toml::Value::Boolean(_) => {
                    Ok(v.to_string())
                }
                other => Err(fail(format!(
                    "{key} = {other}: expected a value or a list of values"
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        match key.as_str() {
            "env" => {}
            "instances" => {
                let count = match value {
                    toml::Value::Integer(n) if (1..=MAX_RUNS as i64).contains(n) => *n as u64,
                    other => {
                        return Err(fail(format!(
                            "instances = {other}: expected a whole number from 1 to {MAX_RUNS}"
                        )))
                    }
                };
                if seeds.is_some() {
                    return Err(fail("give either instances or seed, not both".into()));
                }
                seeds = Some((1..=count).map(|s| s.to_string()).collect());
            }
            "seed" => {
                if seeds.is_some() {
                    return Err(fail("give either instances or seed, not both".into()));
                }
                seeds = Some(texts);
            }
            other => {
                let Some(doc) = env.keys().find(|k| k.key == other) else {
                    let keys: Vec<&str> = env.keys().map(|k| k.key).collect();
                    return Err(fail(format!(
                        "{env} has no key {other:?}; its keys are {}, and a table also takes env and instances",
                        keys.join(", ")
                    )));
                };
                lists.push((doc.key, texts));
            }
        }
    }
    // The family's size, before it is made.
    let size = lists
        .iter()
        .map(|(_, v)| v.len())
        .chain(seeds.as_ref().map(Vec::len))
        .try_fold(1usize, usize::checked_mul);
    if size.is_none_or(|n| n > MAX_RUNS) {
        return Err(fail(format!(
            "the table makes {} maps, more than the {MAX_RUNS} runs an experiment may have",
            size.map_or("more than 2^64".into(), |n| n.to_string())
        )));
    }
    // Keys in the generator's order, the seed last so that it varies fastest.
    let order: Vec<&str> = env.keys().map(|k| k.key).collect();
    lists.sort_by_key(|(k, _)| order.iter().position(|o| o == k));
    lists.push((
        "seed",
        seeds.unwrap_or_else(|| vec![swarmex_sim::envs::DEFAULT_SEED.to_string()]),
    ));
    let mut recipes = vec![Recipe::new(env)];
    for (key, values) in &lists {
        let mut next = Vec::with_capacity(recipes.len() * values.len());
        for recipe in &recipes {
            for value in values {
                let mut r = recipe.clone();
                r.set(key, value).map_err(|e| fail(e.to_string()))?;
                next.push(r);
            }
        }
        recipes = next;
    }
    recipes
        .into_iter()
        .map(|r| {
            r.check()
                .map(|()| r.to_string())
                .map_err(|e| fail(format!("{r}: {e}")))
        })
        .collect()
}
fn default_robots() -> OneOrMany {
    OneOrMany::One(4)
}
fn default_trials() -> usize {
    1
}
