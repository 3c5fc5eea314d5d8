//! A generated map, named by its recipe: `ENV?key=value&key=value`.

use super::chamber::ChamberParams;
use super::maze::MazeParams;
use super::random::RandomParams;
use super::values::{bad, whole, MAX_SIDE};
use super::{GenError, KeyDoc, PaperEnv};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::fmt;
use std::str::FromStr;
use swarmex_grid::{Grid, Terrain};

/// The seed a recipe uses when it names none.
pub const DEFAULT_SEED: u64 = 2003;
/// The side of the paper's maps, and of a recipe that names no size.
pub const PAPER_SIDE: usize = 50;

/// The keys every generator takes.
pub(crate) const COMMON_KEYS: [KeyDoc; 3] = [
    KeyDoc {
        key: "seed",
        default: "2003",
        accepts: "a whole number",
        meaning: "the seed of every random choice of the generator",
        share: false,
    },
    KeyDoc {
        key: "width",
        default: "50",
        accepts: "3 to 4096",
        meaning: "width in cells, the border wall included",
        share: false,
    },
    KeyDoc {
        key: "height",
        default: "50",
        accepts: "3 to 4096",
        meaning: "height in cells, the border wall included",
        share: false,
    },
];

/// The parameters of one environment's generator.
#[derive(Clone, Debug, PartialEq)]
pub enum Params {
    /// A maze of corridors.
    Maze(MazeParams),
    /// Blocks scattered at random.
    Random(RandomParams),
    /// Nothing but the border wall.
    Empty,
    /// Rooms joined by doorways.
    Chamber(ChamberParams),
}

/// Everything that makes one generated map: the environment with its parameters, the size and the seed.
///
/// A recipe is written `ENV?key=value&key=value` (say `maze?seed=3&corridor=2`): the environment's name,
/// then any of its keys ([`PaperEnv::keys`]) in any order. Its [`Display`](fmt::Display) is the canonical
/// name: the seed first, then the keys that were given, in the order of [`PaperEnv::keys`], so that two
/// spellings of one map get one name.
///
/// ```
/// use swarmex_sim::envs::Recipe;
/// let r: Recipe = "maze?corridor=3&seed=7".parse().unwrap();
/// assert_eq!(r.to_string(), "maze?seed=7&corridor=3");
/// let grid = r.generate().unwrap();
/// assert_eq!((grid.width(), grid.height()), (50, 50));
/// assert!("maze?corridor=0".parse::<Recipe>().is_err());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Recipe {
    seed: u64,
    width: usize,
    height: usize,
    params: Params,
    /// The keys given, besides the seed, in the order of [`PaperEnv::keys`].
    given: Vec<&'static str>,
}

impl Recipe {
    /// The generator's defaults for `env`, with [`DEFAULT_SEED`], [`PAPER_SIDE`] x [`PAPER_SIDE`].
    pub fn new(env: PaperEnv) -> Recipe {
        Recipe {
            seed: DEFAULT_SEED,
            width: PAPER_SIDE,
            height: PAPER_SIDE,
            params: match env {
                PaperEnv::Maze => Params::Maze(MazeParams::default()),
                PaperEnv::Random => Params::Random(RandomParams::default()),
                PaperEnv::Empty => Params::Empty,
                PaperEnv::Chamber => Params::Chamber(ChamberParams::default()),
            },
            given: Vec::new(),
        }
    }

    /// Returns the environment.
    pub fn env(&self) -> PaperEnv {
        match self.params {
            Params::Maze(_) => PaperEnv::Maze,
            Params::Random(_) => PaperEnv::Random,
            Params::Empty => PaperEnv::Empty,
            Params::Chamber(_) => PaperEnv::Chamber,
        }
    }

    /// Returns the environment's parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Returns the seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Returns the size, `(width, height)` in cells.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Returns the same recipe with another seed.
    pub fn with_seed(&self, seed: u64) -> Recipe {
        Recipe {
            seed,
            ..self.clone()
        }
    }

    /// Sets one key (`seed`, `width`, `height` or one of the environment's own), checking its value.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), GenError> {
        let env = self.env();
        let Some(doc) = env.keys().find(|k| k.key == key) else {
            return Err(GenError::UnknownKey {
                env: env.name(),
                key: key.into(),
                keys: env.keys().map(|k| k.key).collect::<Vec<_>>().join(", "),
            });
        };
        match key {
            "seed" => {
                self.seed = value
                    .trim()
                    .parse()
                    .map_err(|_| bad(key, value, "a whole number from 0 to 2^64 - 1"))?
            }
            "width" => self.width = whole(key, value, 3, MAX_SIDE)?,
            "height" => self.height = whole(key, value, 3, MAX_SIDE)?,
            _ => match &mut self.params {
                Params::Maze(p) => p.set(key, value)?,
                Params::Random(p) => p.set(key, value)?,
                Params::Empty => {}
                Params::Chamber(p) => p.set(key, value)?,
            },
        }
        if key != "seed" && !self.given.contains(&doc.key) {
            self.given.push(doc.key);
            let order: Vec<&str> = env.keys().map(|k| k.key).collect();
            self.given
                .sort_by_key(|k| order.iter().position(|o| o == k));
        }
        Ok(())
    }

    /// Returns the value of a key as the canonical name writes it.
    pub fn value(&self, key: &str) -> Option<String> {
        match key {
            "seed" => Some(self.seed.to_string()),
            "width" => Some(self.width.to_string()),
            "height" => Some(self.height.to_string()),
            _ => match &self.params {
                Params::Maze(p) => p.value(key),
                Params::Random(p) => p.value(key),
                Params::Empty => None,
                Params::Chamber(p) => p.value(key),
            },
        }
    }

    /// Returns the keys given besides the seed, with their values, in canonical order.
    pub fn given(&self) -> Vec<(&'static str, String)> {
        self.given
            .iter()
            .map(|&k| (k, self.value(k).expect("a given key has a value")))
            .collect()
    }

    /// Returns the canonical name without its seed: the same for every instance of one family.
    pub fn family(&self) -> String {
        let mut name = self.env().name().to_string();
        for (i, (k, v)) in self.given().into_iter().enumerate() {
            name.push(if i == 0 { '?' } else { '&' });
            name.push_str(&format!("{k}={v}"));
        }
        name
    }

    /// Checks that the parameters fit the size, without generating.
    pub fn check(&self) -> Result<(), GenError> {
        let size = (self.width, self.height);
        match &self.params {
            Params::Maze(p) => p.fit(size),
            Params::Random(p) => p.fit(size),
            Params::Empty => Ok(()),
            Params::Chamber(p) => p.fit(size, &self.given),
        }
    }

    /// Generates the map: `width x height` with a border wall, every choice drawn from the seed.
    pub fn generate(&self) -> Result<Grid<Terrain>, GenError> {
        self.check()?;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut grid = Grid::new(self.width, self.height, Terrain::Free);
        match &self.params {
            Params::Maze(p) => p.carve(&mut grid, &mut rng),
            Params::Random(p) => p.carve(&mut grid, &mut rng)?,
            Params::Empty => {}
            Params::Chamber(p) => p.carve(&mut grid, &mut rng),
        }
        super::border(&mut grid);
        Ok(grid)
    }

    /// Returns the `swarmex generate` command that writes this map.
    pub fn command(&self) -> String {
        let mut cmd = format!("swarmex generate {} --seed {}", self.env(), self.seed);
        for (k, v) in self.given() {
            match k {
                "width" | "height" => cmd.push_str(&format!(" --{k} {v}")),
                _ => cmd.push_str(&format!(" --set {k}={v}")),
            }
        }
        cmd
    }

    /// Returns the comment lines a generated map file starts with: its recipe and the command.
    pub fn header(&self) -> String {
        format!("; swarmex map: {self}\n; made by: {}\n", self.command())
    }

    /// Reads the recipe from the header of a map file that [`Recipe::header`] wrote.
    pub fn from_header(text: &str) -> Option<Recipe> {
        swarmex_grid::ascii::comments(text)
            .first()?
            .strip_prefix("swarmex map:")?
            .trim()
            .parse()
            .ok()
    }
}

impl fmt::Display for Recipe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}?seed={}", self.env(), self.seed)?;
        for (k, v) in self.given() {
            write!(f, "&{k}={v}")?;
        }
        Ok(())
    }
}

impl FromStr for Recipe {
    type Err = GenError;

    /// Reads `ENV?key=value&...`, or a bare `ENV` (its defaults); checks every value and the fit.
    fn from_str(text: &str) -> Result<Recipe, GenError> {
        let (name, query) = text.split_once('?').unwrap_or((text, ""));
        let env: PaperEnv = name.parse().map_err(|_| GenError::UnknownEnv {
            name: name.to_string(),
        })?;
        let mut recipe = Recipe::new(env);
        let mut seen: Vec<&str> = Vec::new();
        for pair in query.split('&').filter(|p| !p.is_empty()) {
            let Some((key, value)) = pair.split_once('=') else {
                return Err(GenError::Malformed {
                    name: text.into(),
                    why: format!("{pair:?} is not KEY=VALUE"),
                });
            };
            let key = key.trim();
            if seen.contains(&key) {
                return Err(GenError::Malformed {
                    name: text.into(),
                    why: format!("{key} is given twice"),
                });
            }
            seen.push(key);
            recipe.set(key, value)?;
        }
        recipe.check()?;
        Ok(recipe)
    }
}
