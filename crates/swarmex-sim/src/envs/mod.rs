//! The paper's four environments (SPEC 10): seeded generators with named parameters, and the maps
//! swarmex ships.
//!
//! A map is named by a string wherever a run or an experiment takes one:
//!
//! - a shipped map by its name: `maze`, `random`, `empty` and `chamber` are the instances the paper's
//!   study runs on, and `maze-loops`, `chamber-tree` and `random-2026` the maps of swarmex's first
//!   study ([`BUILTIN_MAPS`]);
//! - a generated map by its [`Recipe`]: the environment, `?`, and `key=value` pairs joined by `&`, as in
//!   `maze?seed=3&corridor=2` ([`PaperEnv::keys`] lists each environment's keys);
//! - anything else is a map file.
//!
//! The shipped maps live in `maps/paper/*.txt` at the root of the repository, in the ASCII format, and
//! are compiled in. Each starts with a comment that gives the recipe that made it, and a test checks
//! that the recipe still makes exactly that file.

mod chamber;
mod maze;
mod random;
mod recipe;
mod values;

pub use chamber::{ChamberLayout, ChamberParams};
pub use maze::MazeParams;
pub use random::RandomParams;
pub use recipe::{Params, Recipe, DEFAULT_SEED, PAPER_SIDE};
pub use values::{Shape, Widths, MAX_SIDE};

use std::fmt;
use std::str::FromStr;
use swarmex_grid::{ascii, Grid, Terrain};
use thiserror::Error;

/// Why a generator cannot make a map.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GenError {
    /// A name that is no environment.
    #[error("unknown environment {name:?}{}; expected maze, random, empty or chamber", crate::suggest::hint(name, ["maze", "random", "empty", "chamber"]))]
    UnknownEnv {
        /// The name given.
        name: String,
    },
    /// A key the environment's generator does not take.
    #[error("{env} has no key {key:?}{}; its keys are {keys}", crate::suggest::hint(key, keys.split(", ")))]
    UnknownKey {
        /// The environment.
        env: &'static str,
        /// The key given.
        key: String,
        /// The keys it takes.
        keys: String,
    },
    /// A value out of its range, or one that the map's size cannot fit.
    #[error("{key} = {value:?}: expected {expected}")]
    BadValue {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// A recipe that is not `ENV?key=value&...`.
    #[error("map {name:?}: {why}; expected ENV?KEY=VALUE&KEY=VALUE, e.g. maze?seed=3&corridor=2")]
    Malformed {
        /// The name as given.
        name: String,
        /// What is wrong.
        why: String,
    },
}

/// One key of a generator, for its documentation and `swarmex generate --help`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KeyDoc {
    /// The key.
    pub key: &'static str,
    /// Its default, as text.
    pub default: &'static str,
    /// The values it accepts, in words.
    pub accepts: &'static str,
    /// What it sets.
    pub meaning: &'static str,
    /// Whether its value is a share (0 to 1, or a percentage).
    pub share: bool,
}

/// One of the paper's environments: a family of maps, each made by its generator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PaperEnv {
    /// Narrow alleys: corridors joined as a tree, every branch a dead end.
    Maze,
    /// Scattered single cells and small blocks, the free space kept connected.
    Random,
    /// Only the border wall.
    Empty,
    /// Rooms joined by doorways, like an office floor.
    Chamber,
}

impl PaperEnv {
    /// All four, in the paper's order.
    pub const ALL: [PaperEnv; 4] = [
        PaperEnv::Maze,
        PaperEnv::Random,
        PaperEnv::Empty,
        PaperEnv::Chamber,
    ];

    /// Returns the lowercase name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PaperEnv::Maze => "maze",
            PaperEnv::Random => "random",
            PaperEnv::Empty => "empty",
            PaperEnv::Chamber => "chamber",
        }
    }

    /// Returns the generator's keys: `seed`, `width` and `height`, then the environment's own.
    pub fn keys(self) -> impl Iterator<Item = &'static KeyDoc> {
        let own: &'static [KeyDoc] = match self {
            PaperEnv::Maze => &maze::KEYS,
            PaperEnv::Random => &random::KEYS,
            PaperEnv::Empty => &[],
            PaperEnv::Chamber => &chamber::KEYS,
        };
        recipe::COMMON_KEYS.iter().chain(own)
    }

    /// Returns the shipped instance that the paper's study runs on.
    pub fn builtin(self) -> &'static BuiltinMap {
        builtin(self.name()).expect("every environment has a shipped map")
    }

    /// Returns the shipped 50 x 50 map file's text.
    pub fn shipped_text(self) -> &'static str {
        self.builtin().text
    }

    /// Returns the shipped 50 x 50 map.
    pub fn shipped(self) -> Grid<Terrain> {
        self.builtin().grid()
    }

    /// Generates a map of this environment with the generator's defaults, `width x height` with a border
    /// wall, from `seed`; fails when the defaults do not fit that size.
    pub fn generate(
        self,
        width: usize,
        height: usize,
        seed: u64,
    ) -> Result<Grid<Terrain>, GenError> {
        let mut r = Recipe::new(self).with_seed(seed);
        r.set("width", &width.to_string())?;
        r.set("height", &height.to_string())?;
        r.generate()
    }
}

impl fmt::Display for PaperEnv {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PaperEnv {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        PaperEnv::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| {
                format!("unknown environment {s:?}; expected maze, random, empty or chamber")
            })
    }
}

/// A map that swarmex ships, compiled in.
#[derive(Debug)]
pub struct BuiltinMap {
    /// Its name, as `map = "..."` takes it.
    pub name: &'static str,
    /// What it is, in a few words.
    pub about: &'static str,
    /// The file's text: the recipe's comment, then the ASCII map.
    pub text: &'static str,
}

impl BuiltinMap {
    /// Returns the map.
    pub fn grid(&self) -> Grid<Terrain> {
        ascii::parse(self.text).expect("shipped maps are valid")
    }

    /// Returns the recipe recorded in the file's first comment, which makes exactly this map.
    pub fn recipe(&self) -> Recipe {
        Recipe::from_header(self.text).expect("shipped maps record their recipe")
    }
}

/// Every shipped map: the paper study's four instances, then the maps of swarmex's first study.
pub const BUILTIN_MAPS: [BuiltinMap; 7] = [
    BuiltinMap {
        name: "maze",
        about: "corridors 3 cells wide, 1-cell walls, a spanning tree without loops",
        text: include_str!("../../../../maps/paper/maze.txt"),
    },
    BuiltinMap {
        name: "random",
        about: "single cells and small blocks, the free space connected",
        text: include_str!("../../../../maps/paper/random.txt"),
    },
    BuiltinMap {
        name: "empty",
        about: "the border wall only",
        text: include_str!("../../../../maps/paper/empty.txt"),
    },
    BuiltinMap {
        name: "chamber",
        about: "3 x 3 rooms, a 3-cell doorway in every wall between two rooms",
        text: include_str!("../../../../maps/paper/chamber.txt"),
    },
    BuiltinMap {
        name: "maze-loops",
        about: "swarmex's first Maze: corridors 1-3 cells wide with a few loops",
        text: include_str!("../../../../maps/paper/maze-loops.txt"),
    },
    BuiltinMap {
        name: "chamber-tree",
        about: "swarmex's first Chamber: a tree of rooms, one 2-cell doorway per wall",
        text: include_str!("../../../../maps/paper/chamber-tree.txt"),
    },
    BuiltinMap {
        name: "random-2026",
        about: "swarmex's first Random: 17% of the interior in blocks of up to 3 cells",
        text: include_str!("../../../../maps/paper/random-2026.txt"),
    },
];

/// Returns the shipped map of that name.
pub fn builtin(name: &str) -> Option<&'static BuiltinMap> {
    BUILTIN_MAPS.iter().find(|m| m.name == name)
}

/// A map named by a string that is not a file: a shipped map, or a generated one.
#[derive(Clone, Debug)]
pub enum NamedMap {
    /// A shipped map.
    Builtin(&'static BuiltinMap),
    /// A map generated from its recipe.
    Generated(Recipe),
}

impl NamedMap {
    /// Reads a map's name: a shipped map's name, or a recipe (`ENV?...`, checked); `Ok(None)` for
    /// anything else, which names a file.
    pub fn parse(name: &str) -> Result<Option<NamedMap>, GenError> {
        if let Some(b) = builtin(name) {
            return Ok(Some(NamedMap::Builtin(b)));
        }
        match name.split_once('?') {
            Some((env, _)) if env.parse::<PaperEnv>().is_ok() => {
                Ok(Some(NamedMap::Generated(name.parse()?)))
            }
            _ => Ok(None),
        }
    }

    /// Returns the canonical name: the shipped map's, or the recipe's canonical form.
    pub fn name(&self) -> String {
        match self {
            NamedMap::Builtin(b) => b.name.into(),
            NamedMap::Generated(r) => r.to_string(),
        }
    }

    /// Returns the recipe that makes the map.
    pub fn recipe(&self) -> Recipe {
        match self {
            NamedMap::Builtin(b) => b.recipe(),
            NamedMap::Generated(r) => r.clone(),
        }
    }

    /// Returns the map.
    pub fn grid(&self) -> Result<Grid<Terrain>, GenError> {
        match self {
            NamedMap::Builtin(b) => Ok(b.grid()),
            NamedMap::Generated(r) => r.generate(),
        }
    }
}

/// Makes the outermost cells obstacles.
fn border(grid: &mut Grid<Terrain>) {
    let (w, h) = (grid.width(), grid.height());
    for x in 0..w {
        let (top, bottom) = (grid.index(x, 0), grid.index(x, h - 1));
        grid[top] = Terrain::Obstacle;
        grid[bottom] = Terrain::Obstacle;
    }
    for y in 0..h {
        let (left, right) = (grid.index(0, y), grid.index(w - 1, y));
        grid[left] = Terrain::Obstacle;
        grid[right] = Terrain::Obstacle;
    }
}

#[cfg(test)]
mod tests;
