//! Where an episode's map comes from: one map, a family of generated maps drawn by the episode's seed
//! (a recipe with ranges, or a frozen split of seeds), or a folder of map files of one size.

use crate::settings_and_map;
use std::borrow::Cow;
use std::path::Path;
use swarmex_lab::runner::RunMap;
use swarmex_sim::{Config, RunConfig};

/// The maps a vector environment's episodes are played on, chosen once at construction.
pub(super) enum MapSource {
    /// Every episode on one map.
    One(RunConfig, RunMap),
    /// A member of a family each episode, drawn by its seed: the options before a map resolves them,
    /// and the first member (whose size every member must have).
    Family(Box<Config>, Family, RunConfig, RunMap),
    /// A map of a folder each episode: each map's name, settings and cells.
    Folder(Vec<(String, RunConfig, RunMap)>),
}

/// One episode's map: its name, settings and cells.
pub(super) struct Drawn<'a> {
    pub name: String,
    pub settings: Cow<'a, RunConfig>,
    pub map: Cow<'a, RunMap>,
}

impl MapSource {
    /// A family of the recipe `name`, whose first member is drawn by `seed`; `None` when the name is no
    /// family (a plain recipe or a map).
    pub fn family(config: &Config, name: &str, seed: u64) -> Result<Option<MapSource>, String> {
        let Some(family) = Family::parse(name)? else {
            return Ok(None);
        };
        let (settings, map) = load_episode(config, &family.pick(seed))?;
        Ok(Some(MapSource::Family(
            Box::new(config.clone()),
            family,
            settings,
            map,
        )))
    }

    /// Every map of the folder `dir`.
    pub fn folder(config: &Config, dir: &Path) -> Result<MapSource, String> {
        load_folder(config, dir).map(MapSource::Folder)
    }

    /// The settings and map of the first episode (the size and team every episode shares).
    pub fn first(&self) -> (&RunConfig, &RunMap) {
        match self {
            MapSource::One(settings, map) | MapSource::Family(_, _, settings, map) => {
                (settings, map)
            }
            MapSource::Folder(maps) => (&maps[0].1, &maps[0].2),
        }
    }

    /// The map of the episode of seed `seed`.
    pub fn draw(&self, seed: u64) -> Result<Drawn<'_>, String> {
        match self {
            MapSource::One(settings, map) => Ok(Drawn {
                name: settings.map.clone(),
                settings: Cow::Borrowed(settings),
                map: Cow::Borrowed(map),
            }),
            MapSource::Folder(maps) => {
                let (name, settings, map) = &maps[(mix(seed, 0) % maps.len() as u64) as usize];
                Ok(Drawn {
                    name: name.clone(),
                    settings: Cow::Borrowed(settings),
                    map: Cow::Borrowed(map),
                })
            }
            MapSource::Family(config, family, _, first) => {
                let name = family.pick(seed);
                let (settings, map) = load_episode(config, &name)?;
                let (w, h) = (map.truth.width(), map.truth.height());
                let (w0, h0) = (first.truth.width(), first.truth.height());
                if (w, h) != (w0, h0) {
                    return Err(format!(
                        "map {name} is {w} x {h}, the environments' maps {w0} x {h0}: a family's maps must share one size"
                    ));
                }
                Ok(Drawn {
                    name,
                    settings: Cow::Owned(settings),
                    map: Cow::Owned(map),
                })
            }
        }
    }
}

/// The settings and map of one episode's map, `name` (a recipe).
fn load_episode(config: &Config, name: &str) -> Result<(RunConfig, RunMap), String> {
    let mut config = config.clone();
    config.map = name.to_string();
    settings_and_map(&config, None).map_err(|e| format!("map {name}: {e}"))
}

/// Every map file of the folder `dir` (`.map`, `.yaml`/`.yml`, `.pgm`, `.png`, `.txt`; a `.pgm` or `.png`
/// beside a `.yaml` of its name is that map's image), in name order, each with its settings; all of one
/// size, so that observations keep their shape.
fn load_folder(config: &Config, dir: &Path) -> Result<Vec<(String, RunConfig, RunMap)>, String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("map folder {}: {e}", dir.display()))?;
    let mut files: Vec<std::path::PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && swarmex_maps::Format::from_extension(p).is_some())
        .collect();
    files.sort();
    let yaml = |p: &std::path::PathBuf| {
        ["yaml", "yml"]
            .iter()
            .any(|ext| p.with_extension(ext).is_file())
    };
    files.retain(|p| {
        let image = matches!(
            swarmex_maps::Format::from_extension(p),
            Some(swarmex_maps::Format::Pgm | swarmex_maps::Format::Png)
        );
        !(image && yaml(p))
    });
    if files.is_empty() {
        return Err(format!(
            "map folder {}: no map files in it (expected .map, .yaml, .pgm, .png, .txt or .ascii)",
            dir.display()
        ));
    }
    let mut maps: Vec<(String, RunConfig, RunMap)> = Vec::with_capacity(files.len());
    for path in files {
        let name = path.display().to_string();
        let (settings, map) = load_episode(config, &name)?;
        if let Some((first, _, m)) = maps.first() {
            let (w0, h0) = (m.truth.width(), m.truth.height());
            let (w, h) = (map.truth.width(), map.truth.height());
            if (w, h) != (w0, h0) {
                return Err(format!(
                    "map folder {}: {name} is {w} x {h}, {first} {w0} x {h0}: its maps must share one size",
                    dir.display()
                ));
            }
        }
        maps.push((name, settings, map));
    }
    Ok(maps)
}

/// The frozen splits of a family's seeds, so that studies train, tune and test on the same maps.
pub(crate) const SPLITS: [(&str, u64, u64); 3] = [
    ("train", 0, 99_999),
    ("val", 100_000, 100_999),
    ("test", 101_000, 101_999),
];

/// A family of generated maps: a recipe whose parameters may be ranges (`maze?seed=0..9999&corridor=1..3`)
/// or whose seeds are a named split (`maze?split=test`); each episode draws one member from its seed.
pub(super) struct Family {
    recipe: String,
    params: Vec<(String, Pick)>,
}

/// One parameter of a family: a value, or a whole-number range drawn from.
enum Pick {
    Value(String),
    Range(u64, u64),
}

impl Family {
    /// Reads a family from a recipe name; `None` when no parameter is a range or a split (one map).
    fn parse(name: &str) -> Result<Option<Family>, String> {
        let Some((recipe, query)) = name.split_once('?') else {
            return Ok(None);
        };
        let mut params = Vec::new();
        let mut drawn = false;
        for pair in query.split('&') {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| format!("{name}: {pair:?}: expected KEY=VALUE"))?;
            if key == "split" {
                let (_, lo, hi) = SPLITS.iter().find(|(s, _, _)| *s == value).ok_or_else(|| {
                    format!("{name}: split {value:?}: expected train, val or test")
                })?;
                if params.iter().any(|(k, _): &(String, Pick)| k == "seed") {
                    return Err(format!("{name}: give seed or split, not both"));
                }
                params.push(("seed".to_string(), Pick::Range(*lo, *hi)));
                drawn = true;
                continue;
            }
            if key == "seed" && params.iter().any(|(k, _)| k == "seed") {
                return Err(format!("{name}: give seed or split, not both"));
            }
            match value.split_once("..") {
                Some((lo, hi)) => {
                    let bad = || {
                        format!(
                            "{name}: {key}={value}: expected a range LO..HI of whole numbers with LO <= HI"
                        )
                    };
                    let lo: u64 = lo.trim().parse().map_err(|_| bad())?;
                    let hi: u64 = hi.trim().parse().map_err(|_| bad())?;
                    if lo > hi {
                        return Err(bad());
                    }
                    params.push((key.to_string(), Pick::Range(lo, hi)));
                    drawn = true;
                }
                None => params.push((key.to_string(), Pick::Value(value.to_string()))),
            }
        }
        if !drawn {
            return Ok(None);
        }
        let family = Family {
            recipe: recipe.to_string(),
            params,
        };
        // Every member must be a recipe: check the first.
        swarmex_lab::prepare::shipped_or_generated(&family.pick(0))
            .map_err(|e| format!("{name}: {e}"))?;
        Ok(Some(family))
    }

    /// The member an episode of seed `seed` draws: each ranged parameter from its own hash of the seed.
    fn pick(&self, seed: u64) -> String {
        let query: Vec<String> = self
            .params
            .iter()
            .enumerate()
            .map(|(i, (key, pick))| match pick {
                Pick::Value(v) => format!("{key}={v}"),
                Pick::Range(lo, hi) => {
                    let span = hi - lo + 1;
                    format!("{key}={}", lo + mix(seed, i as u64) % span)
                }
            })
            .collect();
        format!("{}?{}", self.recipe, query.join("&"))
    }
}

/// SplitMix64 of a seed and a parameter's place: the same draw on every machine.
fn mix(seed: u64, salt: u64) -> u64 {
    let mut z = seed
        .wrapping_add(salt.wrapping_mul(0xA076_1D64_78BD_642F))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
