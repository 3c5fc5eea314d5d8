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

mod file;

use file::File;
use serde::Serialize;
use swarmex_sim::config::{option, Group, OptionSpec, OPTIONS};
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
    /// A name that cannot be one folder's name: the results go to `results/NAME`.
    #[error("name = {name:?}: {why}; an experiment's name becomes the folder results/NAME, so it must be one folder name")]
    BadName {
        /// The name given.
        name: String,
        /// What is wrong with it.
        why: &'static str,
    },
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

/// One option swept over a list of values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweptOption {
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
    pub swept: Vec<SweptOption>,
}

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

impl Experiment {
    /// Reads and checks an experiment file.
    pub fn from_toml(text: &str) -> Result<Experiment, ExperimentError> {
        let mut file = File::parse(text)?;
        let (names, key) = file.strategy_names()?;
        let robots = file.robots.to_vec();
        let maps = file.expand_maps()?;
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
        once("maps", &maps)?;
        once("robots", &robots)?;
        once(key, &strategies)?;
        let (base, swept) = options(&file.config, &robots)?;
        // The run set's size, before anything of that size is made.
        let runs = [maps.len(), strategies.len(), robots.len(), file.trials]
            .into_iter()
            .chain(swept.iter().map(|s| s.values.len()))
            .try_fold(1usize, usize::checked_mul);
        if runs.is_none_or(|n| n > MAX_RUNS) {
            return Err(ExperimentError::TooLarge {
                runs: runs.map_or("more than 2^64".into(), |n| n.to_string()),
            });
        }
        // Listed failures must name robots of every team, the smallest included.
        let smallest = robots.iter().copied().min().unwrap_or(1);
        check_failures(&base, &swept, smallest)?;
        check_teams(&base, &swept, &robots)?;
        Ok(Experiment {
            name: match file.name {
                Some(name) => check_name(name)?,
                None => "experiment".into(),
            },
            description: file.description.unwrap_or_default(),
            maps,
            robots,
            trials: file.trials,
            seed: file.seed,
            strategies,
            base,
            swept,
        })
    }

    /// Sets one option of every run, as `--set KEY=VALUE` does; the key must not be swept or belong at
    /// the top level.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ExperimentError> {
        if let Some(top) = option(key).and_then(|o| o.run_set) {
            return Err(ExperimentError::RunSetKey {
                key: key.into(),
                top,
            });
        }
        if self.swept.iter().any(|s| s.key == key) {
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
        for run_set in OPTIONS.iter().filter(|o| o.run_set.is_some()) {
            config.remove(run_set.key);
        }
        for sweep in &self.swept {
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
    /// configuration keeps own maps or fails robots, or a key of those groups is swept. `runs.csv` and
    /// `summary.csv` then have their columns ([`crate::record::COMM_COLUMNS`]).
    pub fn tracks_comm(&self) -> bool {
        self.base.comm.is_limited()
            || self.base.failure.any()
            || self
                .swept_options()
                .any(|o| matches!(o.group, Group::Communication | Group::Failures))
    }

    /// Returns true when it uses Explore-Bench's options or planners: the base configuration sets a key
    /// of that group, a sweep sets one or a parameter of Explore-Bench's planners, or one of its
    /// strategies is Explore-Bench's. `runs.csv` and `summary.csv` then have the columns of its
    /// per-robot metrics ([`crate::record::BALANCE_COLUMNS`]).
    pub fn tracks_balance(&self) -> bool {
        let explore_bench = |o: &OptionSpec| o.group == Group::ExploreBench;
        self.strategies.iter().any(|s| s.info().explore_bench)
            || OPTIONS
                .iter()
                .any(|o| explore_bench(o) && !o.is_default(&self.base))
            || self
                .swept_options()
                .any(|o| explore_bench(o) || o.strategies().iter().any(|s| s.explore_bench))
    }

    /// The table entries of the swept keys.
    fn swept_options(&self) -> impl Iterator<Item = &'static OptionSpec> + '_ {
        self.swept.iter().filter_map(|s| option(&s.key))
    }

    /// Returns the number of runs: maps x strategies x sweep values x team sizes x trials.
    pub fn run_count(&self) -> usize {
        self.maps.len()
            * self.strategies.len()
            * self.swept.iter().map(|s| s.values.len()).product::<usize>()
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
                    for (sweep, &v) in self.swept.iter().zip(values) {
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
        for sweep in &self.swept {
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
    /// A team (`team`) is named by its kinds, `scout 1 + carrier`.
    pub fn value_text(&self, k: usize, v: usize) -> String {
        let value = &self.swept[k].values[v];
        let team = (self.swept[k].key == "team")
            .then(|| value.clone().try_into::<swarmex_sim::config::Team>().ok())
            .flatten();
        match team {
            Some(team) => team.name(),
            None => value_text(value),
        }
    }
}

/// Refuses a list that names one value twice (it would run the same runs twice).
fn once<T: std::fmt::Display>(key: &'static str, list: &[T]) -> Result<(), ExperimentError> {
    let mut seen = std::collections::HashSet::new();
    match list.iter().find(|v| !seen.insert(v.to_string())) {
        Some(v) => Err(ExperimentError::Duplicate {
            key,
            value: v.to_string(),
        }),
        None => Ok(()),
    }
}

/// Reads `[config]`: the options every run shares (its single values over the defaults) and the keys
/// swept over a list, each value checked; every team size must be a valid `robots`.
fn options(
    table: &toml::Table,
    robots: &[usize],
) -> Result<(Config, Vec<SweptOption>), ExperimentError> {
    let mut base = Config::default();
    for &n in robots {
        let mut c = base.clone();
        c.set_value("robots", toml::Value::Integer(n as i64), &n.to_string())
            .map_err(ExperimentError::Config)?;
    }
    let mut swept = Vec::new();
    for (key, value) in table {
        if let Some(top) = option(key).and_then(|o| o.run_set) {
            return Err(ExperimentError::TopLevelKey {
                key: key.clone(),
                top,
            });
        }
        let single = base.set_value(key, value.clone(), &value.to_string());
        match (single, value) {
            // One team of kinds for every run is a sweep of one value, so that runs.csv names it.
            (Ok(()), _) if key == "team" && !base.team.is_uniform() => {
                base.team = Default::default();
                swept.push(SweptOption {
                    key: key.clone(),
                    values: vec![value.clone()],
                });
            }
            (Ok(()), _) => {}
            (Err(ConfigError::UnknownKey { key }), _) => {
                return Err(ExperimentError::Config(ConfigError::UnknownKey { key }))
            }
            (Err(_), toml::Value::Array(values)) => {
                if values.is_empty() {
                    return Err(ExperimentError::Empty("[config] list"));
                }
                for (index, v) in values.iter().enumerate() {
                    base.clone()
                        .set_value(key, v.clone(), &v.to_string())
                        .map_err(|source| ExperimentError::SweepValue {
                            key: key.clone(),
                            index,
                            source,
                        })?;
                }
                swept.push(SweptOption {
                    key: key.clone(),
                    values: values.clone(),
                });
            }
            (Err(e), _) => return Err(ExperimentError::Config(e)),
        }
    }
    Ok((base, swept))
}

/// Checks that the team, given once or swept, adds up to every team size.
fn check_teams(
    base: &Config,
    swept: &[SweptOption],
    robots: &[usize],
) -> Result<(), ExperimentError> {
    let teams: Vec<(Option<usize>, Config)> = match swept.iter().find(|s| s.key == "team") {
        None => vec![(None, base.clone())],
        Some(sweep) => sweep
            .values
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut c = base.clone();
                c.set_value("team", v.clone(), "")
                    .expect("sweep values were checked");
                (Some(i), c)
            })
            .collect(),
    };
    for (index, team) in teams {
        for &n in robots {
            let mut c = team.clone();
            c.robots = n;
            if let Err(source) = c.validate() {
                return Err(match index {
                    Some(index) => ExperimentError::SweepValue {
                        key: "team".into(),
                        index,
                        source,
                    },
                    None => ExperimentError::Config(source),
                });
            }
        }
    }
    Ok(())
}

/// Checks that listed failures, given once or swept, name robots of a team of `robots`.
fn check_failures(
    base: &Config,
    swept: &[SweptOption],
    robots: usize,
) -> Result<(), ExperimentError> {
    base.check_failures(robots)
        .map_err(ExperimentError::Config)?;
    for sweep in swept.iter().filter(|s| s.key == "failures") {
        for (index, v) in sweep.values.iter().enumerate() {
            let mut probe = base.clone();
            probe
                .set_value(&sweep.key, v.clone(), &v.to_string())
                .and_then(|()| probe.check_failures(robots))
                .map_err(|source| ExperimentError::SweepValue {
                    key: sweep.key.clone(),
                    index,
                    source,
                })?;
        }
    }
    Ok(())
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
/// Returns `name` when it can be one folder's name: not empty, not `.` or `..`, no separator, no
/// control character, not absolute or a drive.
pub fn check_name(name: String) -> Result<String, ExperimentError> {
    let why = if name.is_empty() {
        Some("it is empty")
    } else if name == "." || name == ".." {
        Some("it names a folder relative to another")
    } else if name.contains(['/', '\\']) {
        Some("it holds a path separator")
    } else if name.contains(':') && cfg!(windows) {
        Some("it names a drive")
    } else if name.chars().any(char::is_control) {
        Some("it holds a control character")
    } else {
        None
    };
    match why {
        Some(why) => Err(ExperimentError::BadName { name, why }),
        None => Ok(name),
    }
}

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
mod tests;
