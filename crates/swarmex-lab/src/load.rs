//! Loading the map a configuration names, as every front end (the command line, Python) does: a
//! shipped map, a generated one named by its recipe, or a map file in any format swarmex reads,
//! resampled as the configuration says.

use crate::runner::RunMap;
use std::path::Path;
use swarmex_grid::{Grid, Terrain};
use swarmex_maps::{Map, MapCell, MapError, ReadOptions, Water};
use swarmex_sim::envs::NamedMap;
use swarmex_sim::{Config, WaterRule};
use thiserror::Error;

/// Why the map a configuration names cannot be loaded.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The name is no shipped map, recipe or existing file, or its recipe does not generate.
    #[error("map {name:?}: {reason}")]
    Named {
        /// The name given.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The file does not read (the error names the file and what is wrong).
    #[error(transparent)]
    File(#[from] MapError),
    /// `cell_size` on a map without a resolution.
    #[error("cell_size = {size} needs a map with a resolution (a ROS YAML map), and {name} has none: use downsample instead")]
    NoResolution {
        /// The cell size asked for, in metres.
        size: f64,
        /// The map's name.
        name: String,
    },
}

impl LoadError {
    fn named(name: &str, reason: impl std::fmt::Display) -> Self {
        LoadError::Named {
            name: name.to_string(),
            reason: reason.to_string(),
        }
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
            unmapped: (self.unknown > 0).then(|| self.map.unknown_cells()),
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

/// Loads the map a configuration names (a shipped or generated map, or a map file in any format
/// swarmex reads, relative paths from `base`), resampled as the configuration says.
pub fn load_map(config: &Config, base: &Path) -> Result<LoadedMap, LoadError> {
    let name = config.map.as_str();
    let joined = base.join(name);
    let path = joined.as_path();
    let named = match NamedMap::parse(name) {
        // A file whose name looks like a recipe is still read as the file.
        Err(_) if path.exists() => None,
        named => named.map_err(|e| LoadError::named(name, e))?,
    };
    let map = if let Some(named) = named {
        // A recipe's size is known before it is generated: held to max_cells as a file's is.
        let (w, h) = named.recipe().size();
        let cells = (w as u64).saturating_mul(h as u64);
        if cells > config.reading.max_cells {
            return Err(LoadError::named(
                name,
                format!(
                    "{w} x {h} = {cells} cells, more than max_cells = {}",
                    config.reading.max_cells
                ),
            ));
        }
        let grid = named.grid().map_err(|e| LoadError::named(name, e))?;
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
            return Err(LoadError::named(name, why));
        }
        swarmex_maps::read(path, &read_options(config))?
    };
    let (map, factor) = convert(map, config)?;
    let truth = map.truth();
    let unknown = map.counts().unknown;
    Ok(LoadedMap {
        map,
        truth,
        unknown,
        factor,
    })
}

/// Applies the configuration's `downsample` or `cell_size` to a map just read: returns the map and the
/// factor it was shrunk by (blocks of factor x factor cells become one).
pub fn convert(map: Map, config: &Config) -> Result<(Map, usize), LoadError> {
    let factor = match config.reading.cell_size {
        None => config.reading.downsample as usize,
        Some(size) => {
            let Some(resolution) = map.resolution else {
                return Err(LoadError::NoResolution {
                    size,
                    name: config.map.clone(),
                });
            };
            ((size / resolution).round() as usize).max(1)
        }
    };
    Ok((map.downsample(factor), factor))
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
