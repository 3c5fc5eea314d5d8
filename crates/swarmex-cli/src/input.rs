//! Reading what the user gives: configuration layers and maps.

use anyhow::Result;
use std::fmt;
use std::path::Path;
use swarmex_grid::{ascii, Grid, Terrain};
use swarmex_sim::envs::PaperEnv;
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

/// Applies a named flag's value through the same path as `--set`, so it is checked the same way.
pub fn apply_flag(config: &mut Config, flag: &str, key: &str, value: Option<String>) -> Result<()> {
    if let Some(value) = value {
        config
            .set(key, &value)
            .map_err(|e| bad(format!("--{flag} {value}: {e}")))?;
    }
    Ok(())
}

/// Loads the map a configuration names: a built-in environment, or an ASCII map file.
pub fn load_map(name: &str) -> Result<Grid<Terrain>> {
    load_map_from(name, Path::new(""))
}

/// Like [`load_map`], with relative file paths taken relative to `base`.
pub fn load_map_from(name: &str, base: &Path) -> Result<Grid<Terrain>> {
    if let Ok(env) = name.parse::<PaperEnv>() {
        return Ok(env.shipped());
    }
    let joined = base.join(name);
    let path = joined.as_path();
    if !path.exists() && !name.contains(['/', '.', '\\']) {
        return Err(bad(format!(
            "map {name:?} is neither a built-in environment (maze, random, empty, chamber) nor an existing file"
        )));
    }
    let text = read_text(path, "map file")?;
    ascii::parse(&text).map_err(|e| bad(format!("map file {}: {e}", path.display())))
}
