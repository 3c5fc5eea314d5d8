//! `swarmex bag`: a swarmex run written as an MCAP bag (a reproducer anyone can replay), or a bag shrunk
//! to the topics a replay needs.

use crate::input::{bad, ConfigArgs, MapChoice};
use anyhow::Result;
use std::path::{Path, PathBuf};
use swarmex_bag::record::{write_run, RunBag};
use swarmex_bag::{Bag, BagWriter};

#[derive(clap::Args)]
pub struct Args {
    /// The bag written (MCAP).
    #[arg(long, value_name = "FILE.mcap")]
    out: PathBuf,
    /// Instead of a run: copy this bag, keeping only --topics.
    #[arg(long, value_name = "BAG")]
    shrink: Option<PathBuf>,
    /// With --shrink: the topics kept (comma-separated) [default: the map, its updates, /tf,
    /// /tf_static, every /<ns>/tf and odometry].
    #[arg(long, value_name = "TOPIC,...", value_delimiter = ',')]
    topics: Vec<String>,
    /// Seconds a step of the run.
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0)]
    step_seconds: f64,
    /// Metres a cell, where the map gives none.
    #[arg(long, value_name = "METRES", default_value_t = 0.05)]
    resolution: f64,
    /// A whole map every this many steps (updates between).
    #[arg(long, value_name = "STEPS", default_value_t = 50)]
    full_every: u64,
    #[command(flatten)]
    map: MapChoice,
    #[command(flatten)]
    config: ConfigArgs,
}

pub fn run(args: Args) -> Result<()> {
    if let Some(from) = &args.shrink {
        return shrink(from, &args.out, &args.topics);
    }
    let positive = |v: f64| v > 0.0 && v.is_finite();
    if !positive(args.step_seconds) || !positive(args.resolution) {
        return Err(bad(format!(
            "--step-seconds {} --resolution {}: expected numbers above 0",
            args.step_seconds, args.resolution
        )));
    }
    let mut config = args.config.load()?;
    args.map.apply(&mut config)?;
    let mut prepared =
        swarmex_lab::prepare::prepare(&config, Path::new("")).map_err(|e| bad(e.to_string()))?;
    let resolution = prepared.map.resolution.unwrap_or(args.resolution);
    let mut out = BagWriter::create(&args.out).map_err(bad)?;
    let written = write_run(
        &mut prepared.sim,
        &mut out,
        RunBag {
            step_seconds: args.step_seconds,
            resolution,
            full_every: args.full_every,
        },
    )?;
    out.finish()?;
    println!(
        "{}: {} steps, {} messages ({})",
        args.out.display(),
        written.steps,
        written.messages,
        prepared
            .sim
            .end()
            .map_or("not ended".to_string(), |e| format!("{e:?}"))
    );
    Ok(())
}

fn shrink(from: &Path, to: &Path, topics: &[String]) -> Result<()> {
    let bag = Bag::open(from).map_err(bad)?;
    let wanted = |topic: &str, type_name: &str| {
        if topics.is_empty() {
            type_name == swarmex_bag::recording::MAP_TYPE
                || type_name == swarmex_bag::recording::UPDATE_TYPE
                || type_name == swarmex_bag::recording::TF_TYPE
                || type_name == swarmex_bag::recording::ODOM_TYPE
        } else {
            topics
                .iter()
                .any(|t| t.trim_start_matches('/') == topic.trim_start_matches('/'))
        }
    };
    let mut out = BagWriter::create(to).map_err(bad)?;
    let (mut kept, mut all) = (0u64, 0u64);
    bag.read(|msg| {
        all += 1;
        if wanted(msg.topic, msg.type_name) {
            kept += 1;
            out.write_raw(msg.topic, msg.type_name, msg.time_ns, msg.data)?;
        }
        Ok(())
    })
    .map_err(bad)?;
    out.finish()?;
    println!("{}: {kept} of {all} messages kept", to.display());
    Ok(())
}
