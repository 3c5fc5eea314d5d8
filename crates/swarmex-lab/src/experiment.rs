//! Experiment files: what to run, as the product of maps, strategies, option values, team sizes and trials.
//!
//! ```toml
//! name = "sensor-range"
//! maps = ["random", "maps/office.txt"]   # shipped or generated maps, or files (relative to this file)
//! robots = [1, 2, 4, 8]                  # or a single number
//! trials = 50
//! seed = 1                               # the base seed every run's seeds derive from
//! strategies = ["tang-jarvis"]
//!
//! [config]                               # any configuration key; a list sweeps over its values
//! sensor_range = [3, 5, 8]
//! criterion = "energy"
//! ```
//!
//! A map is a name, as `map = "..."` takes it (a shipped map, a recipe such as `"maze?seed=3&corridor=2"`,
//! or a file), or a table of generated maps: `{ env = "maze", corridor = [2, 3], instances = 10 }` stands
//! for one recipe per combination of its values (any generator key, one value or a list) and per seed
//! from 1 to `instances` (or the seeds `seed` lists), seeds varying fastest.

use serde::{Deserialize, Serialize};
use swarmex_sim::envs::{NamedMap, PaperEnv, Recipe};
use swarmex_sim::{Config, ConfigError, StrategyKind};
use thiserror::Error;

/// The most runs an experiment may have: its run set is made whole, a configuration a run.
pub const MAX_RUNS: usize = 1_000_000;

/// Why an experiment file is not acceptable.
#[derive(Debug, Error)]
pub enum ExperimentError {
    /// The TOML does not parse or does not fit (the message names line and key, and for a mistyped key
    /// the closest one).
    #[error("{0}")]
    Toml(String),
    /// The run set is larger than [`MAX_RUNS`].
    #[error("the run set has {runs} runs, more than the {MAX_RUNS} an experiment may have: split it into several experiments")]
    TooLarge {
        /// The product of the run set's lists, as far as it was counted (or "more than 2^64").
        runs: String,
    },
    /// A list that the run set is a product of is empty.
    #[error("empty sweep: `{0}` has no values, so there is nothing to run")]
    Empty(&'static str),
    /// A strategy name that does not exist (the message lists the strategies).
    #[error("{key}: {message}")]
    UnknownStrategy {
        /// Where it was given: `strategies` or `[config] strategy`.
        key: &'static str,
        /// What is wrong, with every strategy's name.
        message: String,
    },
    /// A list names one value twice, which would run the same runs twice.
    #[error("{key}: {value} is listed twice")]
    Duplicate {
        /// The list.
        key: &'static str,
        /// The repeated value.
        value: String,
    },
    /// A map name or table that names no map.
    #[error("maps, entry {entry}: {message}")]
    Map {
        /// The entry's position in `maps`, from 1.
        entry: usize,
        /// What is wrong.
        message: String,
    },
    /// Strategies given twice, at the top level and in `[config]`.
    #[error("strategies are given twice: set either `strategies` at the top level or `strategy` in [config]")]
    StrategiesTwice,
    /// A key of `[config]` that belongs at the top level.
    #[error("[config] {key}: set `{top}` at the top level of the experiment file instead")]
    TopLevelKey {
        /// The key found in `[config]`.
        key: String,
        /// Where it belongs.
        top: &'static str,
    },
    /// An override (`--set`) of a key that is part of the run set, not an option of every run.
    #[error(
        "{key} is part of the run set, not an option of every run: it is the experiment's `{top}` (the \
         top level of an experiment file); `compare` takes --robots and --maps, and `reproduce` runs the \
         paper's set"
    )]
    RunSetKey {
        /// The key given.
        key: String,
        /// The experiment's field that holds it.
        top: &'static str,
    },
    /// An override of a key the experiment sweeps over.
    #[error("{0} is swept over by the experiment; change its list in the file instead")]
    Swept(String),
    /// A value of `[config]` that does not fit its key, alone or as a list of values.
    #[error("[config] {0}")]
    Config(ConfigError),
    /// A list value for a key that expects a single value of another kind, with a bad element.
    #[error("[config] {key}, value {index} of the list: {source}")]
    SweepValue {
        /// The key.
        key: String,
        /// The element's position, from 0.
        index: usize,
        /// What is wrong with it.
        source: ConfigError,
    },
}

/// The file as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    description: Option<String>,
    #[serde(default = "default_maps")]
    maps: Vec<MapEntry>,
    #[serde(default = "default_robots")]
    robots: OneOrMany,
    #[serde(default = "default_trials")]
    trials: usize,
    #[serde(default)]
    seed: u64,
    strategies: Option<Vec<String>>,
    #[serde(default)]
    config: toml::Table,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(usize),
    Many(Vec<usize>),
}

/// One entry of `maps`: a name, or a table of generated maps.
#[derive(Deserialize)]
#[serde(untagged)]
enum MapEntry {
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

/// One option swept over a list of values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sweep {
    /// The configuration key.
    pub key: String,
    /// Its values, in the file's order.
    pub values: Vec<toml::Value>,
}

/// A checked experiment: the run set and everything each run needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    /// A short name, used for the default results folder.
    pub name: String,
    /// What the experiment is for.
    pub description: String,
    /// Maps by name: shipped and generated maps by their canonical names (tables expanded), files as
    /// written.
    pub maps: Vec<String>,
    /// Team sizes.
    pub robots: Vec<usize>,
    /// Trials per combination.
    pub trials: usize,
    /// The base seed.
    pub seed: u64,
    /// Strategies.
    pub strategies: Vec<StrategyKind>,
    /// The options every run shares (defaults, then the single values of `[config]`).
    pub base: Config,
    /// The options swept over, in key order.
    pub sweeps: Vec<Sweep>,
}

/// The configuration keys of own maps, links and failures.
/// The keys of Explore-Bench's model options (its planners' parameters start `mmpf_`).
const EBENCH_KEYS: [&str; 4] = [
    "stop_coverage",
    "motion",
    "sensor_shape",
    "robots_share_cells",
];

const COMM_KEYS: [&str; 7] = [
    "comm_range",
    "comm_line_of_sight",
    "comm_hops",
    "share_positions",
    "failures",
    "failure_rate",
    "failure_detection",
];

/// One run of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Which map, by index into [`Experiment::maps`].
    pub map: usize,
    /// Which strategy, by index into [`Experiment::strategies`].
    pub strategy: usize,
    /// Which value of each sweep, by index, in [`Experiment::sweeps`] order.
    pub values: Vec<usize>,
    /// Team size.
    pub robots: usize,
    /// Trial number, from 0.
    pub trial: usize,
    /// The complete configuration of the run, seeds included (its `map` is the map's name).
    pub config: Config,
}

/// Keys of `[config]` that are set at the top level of an experiment instead. (`strategy` may be given in
/// `[config]`, one name or a list, as the top-level `strategies` is.)
const TOP_LEVEL: [(&str, &str); 4] = [
    ("map", "maps"),
    ("robots", "robots"),
    ("seed", "seed"),
    ("start_seed", "seed"),
];

impl Experiment {
    /// Reads and checks an experiment file.
    pub fn from_toml(text: &str) -> Result<Experiment, ExperimentError> {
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
        let mut file: File =
            toml::from_str(text).map_err(|e| {
                match swarmex_sim::config::toml_error(&e, &FIELDS) {
                    ConfigError::Toml(message) => ExperimentError::Toml(message),
                    other => ExperimentError::Toml(other.to_string()),
                }
            })?;
        let (names, key) = match (file.strategies.take(), file.config.remove("strategy")) {
            (Some(_), Some(_)) => return Err(ExperimentError::StrategiesTwice),
            (Some(names), None) => (names, "strategies"),
            (None, Some(value)) => {
                let names = match value {
                    toml::Value::String(s) => vec![s],
                    toml::Value::Array(values) => values
                        .into_iter()
                        .map(|v| match v {
                            toml::Value::String(s) => Ok(s),
                            other => Err(ExperimentError::UnknownStrategy {
                                key: "[config] strategy",
                                message: format!("expected strategy names, got {other}"),
                            }),
                        })
                        .collect::<Result<_, _>>()?,
                    other => {
                        return Err(ExperimentError::UnknownStrategy {
                            key: "[config] strategy",
                            message: format!("expected a strategy name or a list, got {other}"),
                        })
                    }
                };
                (names, "[config] strategy")
            }
            (None, None) => (vec!["tang-jarvis".into()], "strategies"),
        };
        let robots = match file.robots {
            OneOrMany::One(n) => vec![n],
            OneOrMany::Many(v) => v,
        };
        if file.maps.is_empty() {
            return Err(ExperimentError::Empty("maps"));
        }
        let mut maps = Vec::new();
        for (i, entry) in file.maps.into_iter().enumerate() {
            maps.extend(expand_map(i + 1, entry)?);
        }
        if robots.is_empty() {
            return Err(ExperimentError::Empty("robots"));
        }
        if file.trials == 0 {
            return Err(ExperimentError::Empty("trials"));
        }
        if names.is_empty() {
            return Err(ExperimentError::Empty("strategies"));
        }
        let strategies = names
            .iter()
            .map(|s| {
                s.parse::<StrategyKind>()
                    .map_err(|message| ExperimentError::UnknownStrategy { key, message })
            })
            .collect::<Result<Vec<_>, _>>()?;
        fn once<T: std::fmt::Display>(
            key: &'static str,
            list: &[T],
        ) -> Result<(), ExperimentError> {
            let mut seen = std::collections::HashSet::new();
            match list.iter().find(|v| !seen.insert(v.to_string())) {
                Some(v) => Err(ExperimentError::Duplicate {
                    key,
                    value: v.to_string(),
                }),
                None => Ok(()),
            }
        }
        once("maps", &maps)?;
        once("robots", &robots)?;
        once(key, &strategies)?;
        // The run set's size, before anything of that size is made.
        let lists = [maps.len(), strategies.len(), robots.len(), file.trials];
        let mut base = Config::default();
        for &n in &robots {
            let mut c = base.clone();
            c.set_value("robots", toml::Value::Integer(n as i64), &n.to_string())
                .map_err(ExperimentError::Config)?;
        }
        let mut sweeps = Vec::new();
        for (key, value) in &file.config {
            if let Some(&(_, top)) = TOP_LEVEL.iter().find(|(k, _)| k == key) {
                return Err(ExperimentError::TopLevelKey {
                    key: key.clone(),
                    top,
                });
            }
            let single = base.set_value(key, value.clone(), &value.to_string());
            match (single, value) {
                (Ok(()), _) => {}
                (Err(ConfigError::UnknownKey { key }), _) => {
                    return Err(ExperimentError::Config(ConfigError::UnknownKey { key }))
                }
                (Err(_), toml::Value::Array(values)) => {
                    if values.is_empty() {
                        return Err(ExperimentError::Empty("[config] list"));
                    }
                    for (index, v) in values.iter().enumerate() {
                        let mut probe = base.clone();
                        probe
                            .set_value(key, v.clone(), &v.to_string())
                            .map_err(|source| ExperimentError::SweepValue {
                                key: key.clone(),
                                index,
                                source,
                            })?;
                    }
                    sweeps.push(Sweep {
                        key: key.clone(),
                        values: values.clone(),
                    });
                }
                (Err(e), _) => return Err(ExperimentError::Config(e)),
            }
        }
        let runs = lists
            .into_iter()
            .chain(sweeps.iter().map(|s| s.values.len()))
            .try_fold(1usize, usize::checked_mul);
        if runs.is_none_or(|n| n > MAX_RUNS) {
            return Err(ExperimentError::TooLarge {
                runs: runs.map_or("more than 2^64".into(), |n| n.to_string()),
            });
        }
        // Listed failures must name robots of every team, the smallest included.
        let smallest = robots.iter().copied().min().unwrap_or(1);
        base.check_failures(smallest)
            .map_err(ExperimentError::Config)?;
        for sweep in sweeps.iter().filter(|s| s.key == "failures") {
            for (index, v) in sweep.values.iter().enumerate() {
                let mut probe = base.clone();
                probe
                    .set_value(&sweep.key, v.clone(), &v.to_string())
                    .and_then(|()| probe.check_failures(smallest))
                    .map_err(|source| ExperimentError::SweepValue {
                        key: sweep.key.clone(),
                        index,
                        source,
                    })?;
            }
        }
        Ok(Experiment {
            name: file.name.unwrap_or_else(|| "experiment".into()),
            description: file.description.unwrap_or_default(),
            maps,
            robots,
            trials: file.trials,
            seed: file.seed,
            strategies,
            base,
            sweeps,
        })
    }

    /// Sets one option of every run, as `--set KEY=VALUE` does; the key must not be swept or belong at
    /// the top level.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ExperimentError> {
        let strategy = ("strategy", "strategies");
        if let Some(&(_, top)) = TOP_LEVEL.iter().chain([&strategy]).find(|(k, _)| *k == key) {
            return Err(ExperimentError::RunSetKey {
                key: key.into(),
                top,
            });
        }
        if self.sweeps.iter().any(|s| s.key == key) {
            return Err(ExperimentError::Swept(key.into()));
        }
        self.base.set(key, value).map_err(ExperimentError::Config)
    }

    /// Returns the experiment's identity as TOML: everything that decides what its runs compute, but not
    /// the number of trials (more trials only add runs) nor its name. Two results folders can be merged,
    /// and a folder resumed, only under the same identity.
    pub fn identity(&self) -> String {
        #[derive(Serialize)]
        struct Identity<'a> {
            maps: &'a [String],
            robots: &'a [usize],
            seed: u64,
            strategies: &'a [StrategyKind],
            config: toml::Table,
        }
        let mut config = toml::Table::try_from(&self.base).expect("a Config always serialises");
        for key in ["map", "robots", "seed", "strategy", "start_seed"] {
            config.remove(key);
        }
        for sweep in &self.sweeps {
            config.insert(sweep.key.clone(), toml::Value::Array(sweep.values.clone()));
        }
        toml::to_string(&Identity {
            maps: &self.maps,
            robots: &self.robots,
            seed: self.seed,
            strategies: &self.strategies,
            config,
        })
        .expect("an identity always serialises")
    }

    /// Returns the text of a results folder's identity file: the experiment's name and description (which
    /// [`Experiment::same_as`] ignores), then its [`Experiment::identity`]. It reads back as an experiment
    /// with no trials beyond the first.
    pub fn identity_file(&self) -> String {
        let quote = |s: &str| toml::Value::String(s.into()).to_string();
        format!(
            "name = {}\ndescription = {}\n{}",
            quote(&self.name),
            quote(&self.description),
            self.identity()
        )
    }

    /// Returns true when `text` (an identity file) describes this experiment: the same identity, whatever
    /// the name, description and number of trials. Text that is not an experiment describes none.
    pub fn same_as(&self, text: &str) -> bool {
        Experiment::from_toml(text).is_ok_and(|e| e.identity() == self.identity())
    }

    /// Returns true when some of its runs may keep own maps or fail robots (SPEC 11 and 12): the base
    /// configuration or a sweep sets a communication or failure key. `runs.csv` and `summary.csv` then
    /// have their columns ([`crate::record::COMM_COLUMNS`]).
    pub fn tracks_comm(&self) -> bool {
        self.base.comm.is_limited()
            || self.base.failure.any()
            || self
                .sweeps
                .iter()
                .any(|s| COMM_KEYS.contains(&s.key.as_str()))
    }

    /// Returns true when it uses Explore-Bench's options or planners: the base configuration sets one of
    /// its keys, a sweep does, or a strategy is `mmpf` or `ebench-cost`. `runs.csv` and `summary.csv`
    /// then have the columns of its per-robot metrics ([`crate::record::BALANCE_COLUMNS`]).
    pub fn tracks_balance(&self) -> bool {
        let b = &self.base;
        self.strategies
            .iter()
            .any(|s| matches!(s, StrategyKind::Mmpf | StrategyKind::EbenchCost))
            || b.schedule.stop_coverage < 1.0
            || b.sensor.sensor_shape != swarmex_sim::config::SensorShape::Disc
            || b.motion.motion != swarmex_sim::config::Connectivity::Eight
            || b.motion.robots_share_cells
            || self
                .sweeps
                .iter()
                .any(|s| EBENCH_KEYS.contains(&s.key.as_str()) || s.key.starts_with("mmpf_"))
    }

    /// Returns the number of runs: maps x strategies x sweep values x team sizes x trials.
    pub fn run_count(&self) -> usize {
        self.maps.len()
            * self.strategies.len()
            * self
                .sweeps
                .iter()
                .map(|s| s.values.len())
                .product::<usize>()
            * self.robots.len()
            * self.trials
    }

    /// Returns every run, in a fixed order: by map, strategy, sweep values (last key fastest), team size,
    /// then trial.
    pub fn runs(&self) -> Vec<RunSpec> {
        let mut out = Vec::with_capacity(self.run_count());
        let combos = self.combinations();
        for (m, map) in self.maps.iter().enumerate() {
            for (s, &strategy) in self.strategies.iter().enumerate() {
                for values in &combos {
                    let mut config = self.base.clone();
                    for (sweep, &v) in self.sweeps.iter().zip(values) {
                        config
                            .set_value(&sweep.key, sweep.values[v].clone(), "")
                            .expect("sweep values were checked");
                    }
                    config.map = map.clone();
                    config.strategy = strategy;
                    for &robots in &self.robots {
                        for trial in 0..self.trials {
                            let mut config = config.clone();
                            config.robots = robots;
                            config.seed = run_seed(self.seed, map, robots, trial);
                            config.start_seed = Some(start_seed(self.seed, map, trial));
                            out.push(RunSpec {
                                map: m,
                                strategy: s,
                                values: values.clone(),
                                robots,
                                trial,
                                config,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Every combination of sweep value indices, last key fastest.
    fn combinations(&self) -> Vec<Vec<usize>> {
        let mut combos = vec![Vec::new()];
        for sweep in &self.sweeps {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    (0..sweep.values.len()).map(move |v| {
                        let mut next = c.clone();
                        next.push(v);
                        next
                    })
                })
                .collect();
        }
        combos
    }

    /// Returns the text of sweep value `v` of sweep `k`, as runs.csv records it.
    pub fn value_text(&self, k: usize, v: usize) -> String {
        value_text(&self.sweeps[k].values[v])
    }
}

/// A configuration value as text: strings bare, everything else as TOML writes it.
pub fn value_text(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// SplitMix64's finaliser: a well-mixed 64-bit function of a 64-bit input.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a over the bytes of a name: stable across platforms and versions.
fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// The seed of one run, from the base seed, the map, the team size and the trial (SPEC 9).
pub fn run_seed(base: u64, map: &str, robots: usize, trial: usize) -> u64 {
    mix(mix(mix(base ^ name_hash(map)) ^ robots as u64) ^ trial as u64)
}

/// The start seed of a trial: the same for every team size, strategy and option value, so that they all
/// start from the same cluster centre (SPEC 9's common random numbers).
pub fn start_seed(base: u64, map: &str, trial: usize) -> u64 {
    mix(mix(base ^ name_hash(map) ^ 0x5354_4152_5453) ^ trial as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: &str = include_str!("../../../experiments/paper.toml");

    #[test]
    fn the_paper_study_has_8000_runs() {
        let e = Experiment::from_toml(PAPER).unwrap();
        assert_eq!(e.run_count(), 8000);
        let runs = e.runs();
        assert_eq!(runs.len(), 8000);
        // Common random numbers: one start seed per (map, trial), whatever the team size.
        let a = &runs[0];
        let b = runs
            .iter()
            .find(|r| r.map == 0 && r.trial == 0 && r.robots == 7)
            .unwrap();
        assert_eq!(a.config.start_seed, b.config.start_seed);
        assert_ne!(a.config.seed, b.config.seed);
        assert_eq!(b.config.robots, 7);
        assert_eq!(b.config.map, "maze");
    }

    #[test]
    fn the_comparison_runs_every_strategy_of_the_papers_model() {
        // Explore-Bench's planners have their own experiment, on its maps and settings.
        let e = Experiment::from_toml(crate::COMPARE_EXPERIMENT).unwrap();
        let papers: Vec<StrategyKind> = StrategyKind::ALL
            .into_iter()
            .filter(|s| !matches!(s, StrategyKind::Mmpf | StrategyKind::EbenchCost))
            .collect();
        assert_eq!(e.strategies, papers);
        assert_eq!(e.run_count(), 4 * 8 * 10 * 50);
    }

    #[test]
    fn lists_in_config_are_swept() {
        let e = Experiment::from_toml(
            "maps = ['empty']\nrobots = 2\ntrials = 3\n[config]\nsensor_range = [3, 5]\nstarts = [[1, 1], [2, 2]]\nstart = 'fixed'\nselection = ['max-gap', 'nearest-own']\n",
        )
        .unwrap();
        assert_eq!(e.sweeps.len(), 2, "starts is one value, not a sweep");
        assert_eq!(e.base.start.starts, vec![[1, 1], [2, 2]]);
        assert_eq!(e.run_count(), 2 * 2 * 3);
        // Sweeps go in key order (selection, sensor_range), the last fastest, then robots, then trials.
        let runs = e.runs();
        assert_eq!(e.sweeps[0].key, "selection");
        let at = |i: usize| {
            (
                runs[i].config.tang_jarvis.selection,
                runs[i].config.sensor.range.cells().unwrap(),
                runs[i].trial,
            )
        };
        use swarmex_sim::Selection::{MaxGap, NearestOwn};
        assert_eq!(at(0), (MaxGap, 3.0, 0));
        assert_eq!(at(2), (MaxGap, 3.0, 2));
        assert_eq!(at(3), (MaxGap, 5.0, 0));
        assert_eq!(at(6), (NearestOwn, 3.0, 0));
        assert_eq!(e.value_text(0, 1), "nearest-own");
        assert_eq!(e.value_text(1, 1), "5");
        // The identity reads back as the same experiment.
        assert_eq!(
            Experiment::from_toml(&e.identity()).unwrap().identity(),
            e.identity()
        );
    }

    #[test]
    fn tables_of_generated_maps_expand_into_recipes() {
        let e = Experiment::from_toml(
            "maps = ['maze?corridor=3&seed=2', { env = 'chamber', doorway = [2, 3], instances = 2 }, 'maze-loops', 'maps/x.txt']",
        )
        .unwrap();
        assert_eq!(
            e.maps,
            [
                "maze?seed=2&corridor=3",
                "chamber?seed=1&doorway=2",
                "chamber?seed=2&doorway=2",
                "chamber?seed=1&doorway=3",
                "chamber?seed=2&doorway=3",
                "maze-loops",
                "maps/x.txt"
            ]
        );
        let tables = Experiment::from_toml(
            "[[maps]]\nenv = 'random'\ndensity = ['10%', 0.2]\nseed = [7]\n[[maps]]\nenv = 'empty'\n",
        )
        .unwrap();
        assert_eq!(
            tables.maps,
            [
                "random?seed=7&density=0.1",
                "random?seed=7&density=0.2",
                "empty?seed=2003"
            ]
        );
        let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
        assert!(err("maps = [{ env = 'maze', corridor = 0 }]")
            .starts_with("maps, entry 1: corridor = \"0\": expected a width"));
        assert!(err("maps = ['empty', { corridor = 2 }]")
            .contains("entry 2: a table of generated maps needs env"));
        assert!(
            err("maps = [{ env = 'maze', doorway = 2 }]").contains("maze has no key \"doorway\"")
        );
        assert!(err("maps = [{ env = 'maze', instances = 2, seed = [1] }]")
            .contains("either instances or seed"));
        assert!(err("maps = [{ env = 'maze', instances = 0 }]").contains("instances = 0"));
        // Found by the fuzzer: a family of 222 million maps was made whole before anything refused it.
        assert!(err("maps = [{ env = 'chamber', instances = 222222270 }]")
            .contains("instances = 222222270: expected a whole number from 1 to 1000000"));
        assert!(
            err("maps = [{ env = 'maze', corridor = [2, 3], instances = 999999 }]")
                .contains("the table makes 1999998 maps, more than the 1000000 runs")
        );
        assert!(
            err("maps = ['maze']\nrobots = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\ntrials = 100001")
                .contains("the run set has 1000010 runs, more than the 1000000")
        );
        assert!(err("maps = ['maze']\ntrials = 9223372036854775807\nrobots = [1, 2]\n[config]\nsensor_range = [1, 2, 3]")
            .contains("the run set has more than 2^64 runs"));
        assert!(err("maps = [{ env = 'maze', corridor = [] }]").contains("corridor has no values"));
        assert!(err("maps = [{ env = 'office' }]").contains("unknown environment \"office\""));
        assert!(err("maps = ['maze?seed=1', { env = 'maze', seed = 1 }]")
            .contains("maps: maze?seed=1 is listed twice"));
        assert!(err("maps = ['maze?corridor=0']")
            .contains("maps, entry 1: \"maze?corridor=0\": corridor"));
        assert!(err("maps = [{ env = 'maze', corridor = 40 }]").contains("at most 23 wide"));
    }

    #[test]
    fn strategy_is_a_sweepable_key() {
        let a = Experiment::from_toml("[config]\nstrategy = ['minpos', 'burgard']\n").unwrap();
        let b = Experiment::from_toml("strategies = ['minpos', 'burgard']\n").unwrap();
        assert_eq!(a, b);
        assert_eq!(a.strategies, [StrategyKind::Minpos, StrategyKind::Burgard]);
        let one = Experiment::from_toml("[config]\nstrategy = 'potential-field'\n").unwrap();
        assert_eq!(one.strategies, [StrategyKind::PotentialField]);
        let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
        assert!(err("strategies = ['minpos']\n[config]\nstrategy = 'burgard'\n").contains("twice"));
        assert!(err("[config]\nstrategy = ['minpos', 'x']\n")
            .contains("[config] strategy: unknown strategy \"x\""));
        assert!(err("[config]\nstrategy = 3\n").contains("expected a strategy name"));
        assert!(err("[config]\nstrategy = []\n").contains("`strategies` has no values"));
        let mut e = a.clone();
        assert!(matches!(
            e.set("strategy", "minpos"),
            Err(ExperimentError::RunSetKey { .. })
        ));
    }

    #[test]
    fn overrides_change_the_identity_and_refuse_swept_keys() {
        let mut e = Experiment::from_toml("[config]\nsensor_range = [3, 5]\n").unwrap();
        let before = e.identity();
        e.set("stay_cost", "0.5").unwrap();
        assert_eq!(e.base.motion.stay_cost, 0.5);
        assert_ne!(e.identity(), before);
        assert!(matches!(
            e.set("sensor_range", "4"),
            Err(ExperimentError::Swept(_))
        ));
        assert!(matches!(
            e.set("robots", "4"),
            Err(ExperimentError::RunSetKey { .. })
        ));
        assert!(matches!(
            e.set("stay_cost", "-1"),
            Err(ExperimentError::Config(_))
        ));
    }

    #[test]
    fn the_identity_file_keeps_the_name_and_matches_by_identity() {
        let a = Experiment::from_toml("name = 'a \"quoted\"'\ndescription = 'x'\ntrials = 3\n")
            .unwrap();
        let file = a.identity_file();
        let back = Experiment::from_toml(&file).unwrap();
        assert_eq!(
            (back.name.as_str(), back.description.as_str()),
            ("a \"quoted\"", "x")
        );
        assert_eq!(back.identity(), a.identity());
        let b = Experiment::from_toml("name = 'b'\ntrials = 9\n").unwrap();
        assert!(
            b.same_as(&file) && a.same_as(&a.identity()),
            "names and trials do not count"
        );
        let c = Experiment::from_toml("[config]\nsensor_range = 4\n").unwrap();
        assert!(!c.same_as(&file));
        assert!(!a.same_as("not toml ["));
    }

    #[test]
    fn identity_ignores_trials_and_name_only() {
        let a = Experiment::from_toml("name = 'a'\ntrials = 3\n").unwrap();
        let b = Experiment::from_toml("name = 'b'\ntrials = 9\n").unwrap();
        let c = Experiment::from_toml("trials = 3\n[config]\nsensor_range = 4\n").unwrap();
        assert_eq!(a.identity(), b.identity());
        assert_ne!(a.identity(), c.identity());
    }

    #[test]
    fn bad_experiments_are_rejected() {
        let err = |t: &str| Experiment::from_toml(t).unwrap_err().to_string();
        assert!(err("maps = []").contains("`maps` has no values"));
        assert!(err("robots = []").contains("`robots` has no values"));
        assert!(err("trials = 0").contains("`trials` has no values"));
        assert!(
            err("strategies = ['frontier-magic']")
                .contains("strategies: unknown strategy \"frontier-magic\"; the strategies are: tang-jarvis, nearest-frontier")
        );
        assert!(err("[config]\nrobots = 3").contains("set `robots` at the top level"));
        assert!(err("[config]\nsensor_rang = 3").contains("unknown key \"sensor_rang\""));
        assert!(err("[config]\nsensor_range = 'far'").contains("sensor_range"));
        assert!(err("[config]\nsensor_range = [3, 'far']").contains("value 1 of the list"));
        assert!(err("[config]\nsensor_range = []").contains("no values"));
        assert!(err("mapz = ['x']").contains("unknown field `mapz`"));
        assert!(err("mapz = ['x']").contains("(did you mean \"maps\"?)"));
        assert!(err("robots = [0]").contains("robots"));
        assert!(err("trials = 'many'").contains("line 1"));
        assert!(err("maps = ['maze', 'empty', 'maze']").contains("maps: maze is listed twice"));
        assert!(err("robots = [1, 2, 1]").contains("robots: 1 is listed twice"));
        assert!(err("strategies = ['minpos', 'minpos']").contains("minpos is listed twice"));
    }

    #[test]
    fn seeds_are_stable() {
        // These values are part of the results' identity: changing them changes every published run.
        assert_eq!(run_seed(0, "random", 4, 0), run_seed(0, "random", 4, 0));
        assert_ne!(run_seed(0, "random", 4, 0), run_seed(0, "random", 4, 1));
        assert_ne!(run_seed(0, "random", 4, 0), run_seed(0, "maze", 4, 0));
        assert_ne!(start_seed(0, "random", 0), start_seed(1, "random", 0));
        assert_eq!(name_hash(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(name_hash("a"), 0xaf63_dc4c_8601_ec8c);
    }
}
