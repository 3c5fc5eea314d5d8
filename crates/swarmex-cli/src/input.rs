//! Reading what the user gives: configuration layers and maps.

use anyhow::Result;
use std::fmt;
use std::path::Path;
use swarmex_lab::prepare::MapNameError;
use swarmex_sim::config::{DefaultIs, Kind, OptionSpec};
use swarmex_sim::Config;

/// An error in what the user gave (a file, a flag, a value): exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// A run that ended on the stall rule, with cells still to explore: exit code 3 (`run --allow-stall`
/// makes it a success).
#[derive(Debug)]
pub struct Stalled {
    /// The steps it ran.
    pub steps: u64,
    /// The cells of R and B still unknown.
    pub unknown: usize,
}

impl fmt::Display for Stalled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the run stalled after {} steps with {} cells to explore still unknown (no robot moved for \
             stall_steps); exit code 3, or 0 with --allow-stall",
            self.steps, self.unknown
        )
    }
}

impl std::error::Error for Stalled {}

/// Returns a bad-input error with the given message.
pub fn bad(message: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(message.to_string()))
}

/// Reads a text file, or fails with a bad-input error naming it.
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| bad(format!("cannot read {what} {}: {e}", path.display())))
}

/// The fields of an experiment file that TOML `text` has at its top level (`maps`, `trials`,
/// `strategies`, `[config]`), named as a message names them, or `None` when it has none.
fn experiment_fields(text: &str) -> Option<String> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let found: Vec<String> = ["maps", "trials", "strategies", "config"]
        .iter()
        .filter(|f| table.contains_key(**f))
        .map(|f| match *f {
            "config" => "[config]".to_string(),
            other => format!("`{other}`"),
        })
        .collect();
    (!found.is_empty()).then(|| found.join(", "))
}

/// Configuration options shared by every command that simulates or plans.
#[derive(clap::Args, Debug, Default)]
pub struct ConfigArgs {
    /// Read options from this TOML file (any key of the configuration; see README).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<std::path::PathBuf>,
    /// Override one option, e.g. `--set sensor_range=7` (repeatable; applied after --config).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ConfigArgs {
    /// Builds the configuration: defaults, then the TOML file, then each `--set` in order.
    pub fn load(&self) -> Result<Config> {
        let mut config = match &self.config {
            Some(path) => {
                let text = read_text(path, "config file")?;
                Config::from_toml(&text).map_err(|e| match experiment_fields(&text) {
                    Some(fields) => bad(format!(
                        "config file {}: it is an experiment file (it has {fields}): run it with \
                         `swarmex sweep {}`; --config takes the options of one run (see the \
                         README's Configuration)",
                        path.display(),
                        path.display()
                    )),
                    None => bad(format!("config file {}: {e}", path.display())),
                })?
            }
            None => Config::default(),
        };
        for pair in &self.set {
            config
                .set_pair(pair)
                .map_err(|e| bad(format!("--set {pair}: {e}")))?;
        }
        Ok(config)
    }
}

/// How a map file is read and resampled, wherever `--map` is accepted.
#[derive(clap::Args, Debug, Default)]
pub struct MapArgs {
    /// Make every K x K block of map pixels one cell (obstacle if any pixel is).
    #[arg(long, value_name = "K", allow_hyphen_values = true)]
    pub downsample: Option<String>,
    /// Make cells this many metres wide, on a map with a resolution (ROS YAML).
    #[arg(long, value_name = "METRES", allow_hyphen_values = true)]
    pub cell_size: Option<String>,
}

impl MapArgs {
    /// Applies `--map` (a file, named so that it is never taken for a shipped or generated map) and the
    /// resampling flags to a configuration.
    pub fn apply(&self, config: &mut Config, map: Option<&Path>) -> Result<()> {
        if let Some(path) = map {
            config.map = swarmex_lab::prepare::file_map_name(&path.to_string_lossy());
        }
        apply_flag(config, "downsample", "downsample", self.downsample.clone())?;
        apply_flag(config, "cell-size", "cell_size", self.cell_size.clone())
    }
}

/// Checks a shipped map's name or a recipe, for `--env`.
fn parse_env(name: &str) -> Result<String, String> {
    match swarmex_lab::prepare::shipped_or_generated(name) {
        Ok(name) => Ok(name),
        Err(e @ MapNameError::NotNamed) => Err(format!("{e}; for a map file use --map")),
        Err(e) => Err(e.to_string()),
    }
}

/// The map of a run: a paper environment or a map file, and how the file is resampled.
#[derive(clap::Args, Debug, Default)]
pub struct MapChoice {
    /// A shipped map (maze, random, empty, chamber, maze-loops, chamber-tree, random-2026) or a generated
    /// one, e.g. `maze?seed=3&corridor=2` [default: random].
    #[arg(long, value_name = "NAME", value_parser = parse_env, conflicts_with = "map")]
    pub env: Option<String>,
    /// A map file: MovingAI `.map`, ROS map_server `.yaml`, a `.pgm`/`.png` image, or ASCII `.txt`.
    #[arg(long, value_name = "FILE")]
    pub map: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub resample: MapArgs,
}

impl MapChoice {
    /// Applies `--env`, or `--map` and its resampling flags, to a configuration.
    pub fn apply(&self, config: &mut Config) -> Result<()> {
        apply_flag(config, "env", "map", self.env.clone())?;
        self.resample.apply(config, self.map.as_deref())
    }
}

/// Gives every flag that sets a configuration key (its id is the key, in a command that takes `--set`)
/// what the table of options says of it: its default at the end of its help, and for a choice the values
/// it accepts. Flags with a default of their own (`figures --robots`), or whose help states one, keep
/// theirs.
pub fn describe_option_flags(command: clap::Command) -> clap::Command {
    let subcommands: Vec<String> = command
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    let mut command = subcommands.iter().fold(command, |command, name| {
        command.mut_subcommand(name, describe_option_flags)
    });
    if command.get_arguments().all(|a| a.get_id() != "set") {
        return command;
    }
    let flags: Vec<(String, &'static OptionSpec)> = command
        .get_arguments()
        .filter(|a| a.get_default_values().is_empty())
        .filter(|a| {
            !a.get_help()
                .is_some_and(|h| h.to_string().contains("[default:"))
        })
        .filter_map(|a| {
            let id = a.get_id().as_str();
            swarmex_sim::config::option(id).map(|spec| (id.to_string(), spec))
        })
        // `--map` is a file, not the key's name of a map; a key with no default says none.
        .filter(|(_, spec)| {
            !matches!(spec.kind, Kind::Text) && !matches!(spec.default, DefaultIs::Absent(_))
        })
        .collect();
    for (id, spec) in flags {
        command = command.mut_arg(id, |arg| {
            let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
            let arg = arg.help(format!("{help} [default: {}]", spec.default_text()));
            match spec.kind.choices() {
                choices if choices.is_empty() => arg,
                choices => arg.value_parser(clap::builder::PossibleValuesParser::new(choices)),
            }
        });
    }
    command
}

/// The largest picture drawn cell by cell, in pixels (64 Mi: 192 MiB of RGB).
pub const MAX_PICTURE_PIXELS: u64 = 64 << 20;

/// Checks that a `width` x `height` map drawn at `px` pixels per cell stays within
/// [`MAX_PICTURE_PIXELS`], before anything is run or drawn.
pub fn check_picture(width: usize, height: usize, px: u32) -> Result<()> {
    let pixels = (width as u64 * px as u64) * (height as u64 * px as u64);
    if pixels > MAX_PICTURE_PIXELS {
        return Err(bad(format!(
            "--cell-px {px}: a {width} x {height} map would be a {} x {} pixel picture; at most {} \
             megapixels, so choose a smaller --cell-px",
            width as u64 * px as u64,
            height as u64 * px as u64,
            MAX_PICTURE_PIXELS >> 20
        )));
    }
    Ok(())
}

/// Applies a named flag's value through the same path as `--set`, so it is checked the same way.
pub fn apply_flag(config: &mut Config, flag: &str, key: &str, value: Option<String>) -> Result<()> {
    if let Some(value) = value {
        config
            .set(key, &value)
            .map_err(|e| bad(format!("--{flag} {value}: {e}")))?;
    }
    Ok(())
}

pub use swarmex_lab::load::{shipped_names, LoadedMap};

/// Loads the map a configuration names (relative paths from `base`); a map that does not load is bad
/// input (exit 2).
pub fn load_map(config: &Config, base: &Path) -> Result<LoadedMap> {
    swarmex_lab::load_map(config, base).map_err(bad)
}
