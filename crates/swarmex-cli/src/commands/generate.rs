//! `swarmex generate`: a map of one of the paper's environments, made by its seeded generator.

use crate::input::{bad, shipped_names};
use crate::output::{check_writable, write_atomic};
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;
use swarmex_grid::ascii;
use swarmex_sim::envs::{NamedMap, PaperEnv, Recipe};

#[derive(clap::Args)]
#[command(after_long_help = keys_help())]
pub struct Args {
    /// maze, random, empty or chamber (a shipped map's name starts from its recipe, so `swarmex generate
    /// maze` writes the shipped Maze), or a recipe such as `maze?seed=3&corridor=2`.
    #[arg(value_name = "ENV")]
    env: String,
    /// Generator seed [default: the map's, else 2003].
    #[arg(long, allow_hyphen_values = true)]
    seed: Option<String>,
    /// Width in cells, border included (3 to 4096) [default: 50].
    #[arg(long, allow_hyphen_values = true)]
    width: Option<String>,
    /// Height in cells, border included (3 to 4096) [default: 50].
    #[arg(long, allow_hyphen_values = true)]
    height: Option<String>,
    /// Set a generator key, e.g. `--set corridor=2` (repeatable; keys below, or `--help`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Write the map to this file instead of standard output.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// The generators' keys, for `--help`.
fn keys_help() -> String {
    let mut out = String::from(
        "Generator keys (--set KEY=VALUE, or ENV?KEY=VALUE&... wherever a map is named):\n",
    );
    for env in PaperEnv::ALL {
        out.push_str(&format!("\n{env}:\n"));
        for k in env.keys() {
            out.push_str(&format!(
                "  {:<9} {} [default: {}; {}]\n",
                k.key, k.meaning, k.default, k.accepts
            ));
        }
    }
    out
}

/// The recipe the arguments name: the map's (shipped or generated), then --seed, --width, --height and
/// each --set in turn.
fn recipe(args: &Args) -> Result<Recipe> {
    let mut recipe = match NamedMap::parse(&args.env) {
        Ok(Some(map)) => map.recipe(),
        Ok(None) => match args.env.parse::<PaperEnv>() {
            Ok(env) => Recipe::new(env),
            Err(_) => {
                return Err(bad(format!(
                    "{:?}: expected maze, random, empty or chamber, a shipped map ({}), or a recipe such \
                     as maze?seed=3&corridor=2",
                    args.env,
                    shipped_names()
                )))
            }
        },
        Err(e) => return Err(bad(format!("{}: {e}", args.env))),
    };
    let flags = [
        ("seed", &args.seed),
        ("width", &args.width),
        ("height", &args.height),
    ];
    for (key, value) in flags {
        if let Some(value) = value {
            recipe
                .set(key, value)
                .map_err(|e| bad(format!("--{key} {value}: {e}")))?;
        }
    }
    for pair in &args.set {
        let (key, value) = pair
            .split_once('=')
            .ok_or_else(|| bad(format!("--set {pair}: expected KEY=VALUE")))?;
        let value = value.trim();
        let value = value
            .strip_prefix('"')
            .and_then(|v| v.strip_suffix('"'))
            .unwrap_or(value);
        recipe
            .set(key.trim(), value)
            .map_err(|e| bad(format!("--set {pair}: {e}")))?;
    }
    recipe.check().map_err(|e| bad(format!("{recipe}: {e}")))?;
    Ok(recipe)
}

pub fn run(args: Args) -> Result<()> {
    let recipe = recipe(&args)?;
    if let Some(path) = &args.output {
        check_writable(path)?;
    }
    let grid = recipe
        .generate()
        .map_err(|e| bad(format!("{recipe}: {e}")))?;
    let text = format!("{}{}", recipe.header(), ascii::to_string(&grid));
    match args.output {
        Some(path) => write_atomic(&path, text.as_bytes()),
        None => Ok(std::io::stdout().write_all(text.as_bytes())?),
    }
}
