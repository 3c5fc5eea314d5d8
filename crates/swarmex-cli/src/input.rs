//! Reading what the user gives: configuration layers and maps.

use anyhow::Result;
use std::fmt;
use std::path::Path;
use swarmex_grid::{Grid, Terrain};
use swarmex_lab::runner::RunMap;
use swarmex_maps::{Map, MapCell, ReadOptions, Water};
use swarmex_sim::envs::NamedMap;
use swarmex_sim::{Config, WaterRule};

/// An error in what the user gave (a file, a flag, a value): exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Returns a bad-input error with the given message.
pub fn bad(message: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(message.to_string()))
}

/// Reads a text file, or fails with a bad-input error naming it.
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| bad(format!("cannot read {what} {}: {e}", path.display())))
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
                Config::from_toml(&text)
                    .map_err(|e| bad(format!("config file {}: {e}", path.display())))?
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
    /// Make every K x K block of map pixels one cell (obstacle if any pixel is) [default: 1].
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
            let mut name = path.to_string_lossy().into_owned();
            if names_a_generator(&name) {
                name = format!("./{name}");
            }
            config.map = name;
        }
        apply_flag(config, "downsample", "downsample", self.downsample.clone())?;
        apply_flag(config, "cell-size", "cell_size", self.cell_size.clone())
    }
}

/// Whether a name would be read as a shipped or generated map rather than a file.
fn names_a_generator(name: &str) -> bool {
    !matches!(NamedMap::parse(name), Ok(None))
}

/// Checks a shipped map's name or a recipe, for `--env`.
fn parse_env(name: &str) -> Result<String, String> {
    match NamedMap::parse(name) {
        Ok(Some(map)) => Ok(map.name()),
        Ok(None) => Err(format!(
            "expected a shipped map ({}) or a recipe such as maze?seed=3&corridor=2; for a map file use --map",
            shipped_names()
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// The names of the shipped maps, for messages.
pub fn shipped_names() -> String {
    swarmex_sim::envs::BUILTIN_MAPS
        .iter()
        .map(|m| m.name)
        .collect::<Vec<_>>()
        .join(", ")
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

/// The strategy names, for `--strategy`'s help and checks.
pub fn strategy_parser() -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(swarmex_sim::StrategyKind::ALL.map(|k| k.name()))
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

/// A map as a run takes it: read, resampled, and made ground truth.
pub struct LoadedMap {
    /// The map's cells after resampling (unknown-in-the-map cells kept, for `maps show`).
    pub map: Map,
    /// The ground truth: unknown cells of the map are obstacles.
    pub truth: Grid<Terrain>,
    /// How many cells the map itself marked unknown (outside the world).
    pub unknown: usize,
    /// The downsampling factor applied.
    pub factor: usize,
}

impl LoadedMap {
    /// Returns the map as the experiment runner takes it.
    pub fn run_map(&self) -> RunMap {
        RunMap {
            truth: self.truth.clone(),
            resolution: self.map.resolution,
        }
    }
}

/// Returns how a configuration says map files are read.
pub fn read_options(config: &Config) -> ReadOptions {
    ReadOptions {
        max_cells: config.reading.max_cells,
        water: match config.reading.water {
            WaterRule::Obstacle => Water::Obstacle,
            WaterRule::Free => Water::Free,
        },
        occupied_thresh: config.reading.occupied_thresh,
        free_thresh: config.reading.free_thresh,
        negate: config.reading.negate,
    }
}

/// Returns a key that is equal for two configurations exactly when they load the same map.
pub fn map_key(config: &Config) -> String {
    format!(
        "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{}",
        config.map,
        config.reading.downsample,
        config.reading.cell_size,
        config.reading.water,
        config.reading.occupied_thresh,
        config.reading.free_thresh,
        config.reading.negate,
        config.reading.max_cells
    )
}

/// Loads the map a configuration names (a shipped or generated map, or a map file in any format
/// swarmex reads, relative paths from `base`), resampled as the configuration says.
pub fn load_map(config: &Config, base: &Path) -> Result<LoadedMap> {
    let name = config.map.as_str();
    let joined = base.join(name);
    let path = joined.as_path();
    let named = match NamedMap::parse(name) {
        // A file whose name looks like a recipe is still read as the file.
        Err(_) if path.exists() => None,
        named => named.map_err(|e| bad(format!("map {name:?}: {e}")))?,
    };
    let map = if let Some(named) = named {
        let grid = named
            .grid()
            .map_err(|e| bad(format!("map {name:?}: {e}")))?;
        Map::new(grid.map(|t| match t {
            Terrain::Free => MapCell::Free,
            Terrain::Obstacle => MapCell::Obstacle,
        }))
    } else {
        if !path.exists() && !name.contains(['/', '.', '\\']) {
            let why = match name.split_once('?') {
                Some((env, _)) => format!(
                    "{env:?} is no environment (maze, random, empty or chamber) to generate from, and no \
                     such file exists"
                ),
                None => format!(
                    "it is neither a shipped map ({}) nor an existing file{}",
                    shipped_names(),
                    swarmex_sim::suggest::hint(
                        name,
                        swarmex_sim::envs::BUILTIN_MAPS.iter().map(|m| m.name)
                    )
                ),
            };
            return Err(bad(format!("map {name:?}: {why}")));
        }
        swarmex_maps::read(path, &read_options(config)).map_err(bad)?
    };
    let factor = match config.reading.cell_size {
        None => config.reading.downsample as usize,
        Some(size) => {
            let Some(resolution) = map.resolution else {
                return Err(bad(format!(
                    "cell_size = {size} needs a map with a resolution (a ROS YAML map), and {name} has \
                     none: use downsample instead"
                )));
            };
            ((size / resolution).round() as usize).max(1)
        }
    };
    let map = map.downsample(factor);
    let truth = map.truth();
    let unknown = map.counts().unknown;
    Ok(LoadedMap {
        map,
        truth,
        unknown,
        factor,
    })
}
