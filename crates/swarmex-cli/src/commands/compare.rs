//! `swarmex compare`: every strategy of the paper's model head to head (`experiments/compare.toml`), a
//! sweep whose summary puts strategies against team sizes.

use super::study::{self, RunArgs};
use crate::input::bad;
use anyhow::Result;
use std::path::Path;
use swarmex_lab::{Experiment, COMPARE_EXPERIMENT};
use swarmex_sim::StrategyKind;

#[derive(clap::Args)]
pub struct Args {
    /// Maps, comma-separated: shipped maps, recipes or map files [default: maze,random,empty,chamber].
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    maps: Vec<String>,
    /// Strategies, comma-separated [default: all of them].
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = parse_strategy)]
    strategies: Vec<StrategyKind>,
    /// Team sizes, comma-separated numbers or ranges like 1-10 [default: 1-10]. Efficiencies need 1.
    #[arg(long, value_name = "LIST", value_parser = parse_robots)]
    robots: Option<TeamSizes>,
    /// Trials per map, strategy and team size.
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..))]
    trials: u32,
    #[command(flatten)]
    run: RunArgs,
}

fn parse_strategy(s: &str) -> Result<StrategyKind, String> {
    s.parse()
}

/// Team sizes as `--robots` lists them.
#[derive(Clone)]
struct TeamSizes(Vec<usize>);

/// Reads "1-10", "1,2,4,8" or a mix such as "1,4-6".
fn parse_robots(s: &str) -> Result<TeamSizes, String> {
    let number = |t: &str| {
        t.trim()
            .parse::<usize>()
            .ok()
            .filter(|&n| n >= 1)
            .ok_or_else(|| format!("{t:?} in {s:?}: expected a team size of at least 1"))
    };
    let mut out = Vec::new();
    for part in s.split(',') {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if a > b {
                    return Err(format!(
                        "{part:?}: a range runs from low to high, e.g. 1-10"
                    ));
                }
                out.extend(a..=b);
            }
            None => out.push(number(part)?),
        }
    }
    Ok(TeamSizes(out))
}

pub fn run(mut args: Args) -> Result<()> {
    let mut file: toml::Table =
        toml::from_str(COMPARE_EXPERIMENT).expect("the shipped file is TOML");
    let list = |items: Vec<toml::Value>| toml::Value::Array(items);
    if !args.maps.is_empty() {
        let maps = args
            .maps
            .iter()
            .map(|m| toml::Value::String(m.trim().into()));
        file.insert("maps".into(), list(maps.collect()));
    }
    if !args.strategies.is_empty() {
        let names = args
            .strategies
            .iter()
            .map(|s| toml::Value::String(s.name().into()));
        file.insert("strategies".into(), list(names.collect()));
    }
    if let Some(TeamSizes(robots)) = &args.robots {
        let sizes = robots.iter().map(|&n| toml::Value::Integer(n as i64));
        file.insert("robots".into(), list(sizes.collect()));
    }
    file.insert("trials".into(), toml::Value::Integer(args.trials as i64));
    let text = toml::to_string(&file).expect("a table serialises");
    let mut experiment = Experiment::from_toml(&text).map_err(|e| bad(format!("compare: {e}")))?;
    if args.run.out.is_none() {
        args.run.out = Some(Path::new("results").join("compare"));
    }
    let started = std::time::Instant::now();
    let (dir, records, _lock) = study::run(&mut experiment, Path::new(""), None, &args.run)?;
    let summaries = study::write_outputs(&dir, &experiment, &records, &[])?;
    study::print_summary(&experiment, &summaries);
    println!(
        "\ncompare took {:.1} s; written to {}: {}",
        started.elapsed().as_secs_f64(),
        dir.display(),
        study::outputs(&dir)?
    );
    Ok(())
}
