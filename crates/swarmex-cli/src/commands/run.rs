//! `swarmex run`: one exploration, summarised, as JSON, or drawn.

use crate::input::{apply_flag, bad, check_picture, ConfigArgs, MapChoice};
use crate::output::{check_writable, write_atomic, write_png};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;
use swarmex_grid::Knowledge;
use swarmex_lab::document::{MapSize, RunDocument};
use swarmex_lab::prepare::PreparedRun;
use swarmex_lab::step_log::StepLog;
use swarmex_lab::trace::{Keep, RunTrace};
use swarmex_maps::{Extent, Format, Map, MapCell};
use swarmex_render::animation::{Animation, AnimationOptions};
use swarmex_sim::{Report, Simulation, StrategyKind};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    map: MapChoice,
    /// Number of robots.
    #[arg(long, allow_hyphen_values = true)]
    robots: Option<String>,
    /// Seed of every random choice.
    #[arg(long, allow_hyphen_values = true)]
    seed: Option<String>,
    /// The exploration strategy (see the README's Strategies).
    #[arg(long, value_name = "NAME")]
    strategy: Option<String>,
    /// What a robot with no candidate does.
    #[arg(long)]
    criterion: Option<String>,
    /// Which candidate the planner takes.
    #[arg(long)]
    selection: Option<String>,
    /// How the Tang-Jarvis planner finds each cell's nearest robots: one two-label sweep for the team,
    /// or one Self-Map per robot (the reference; same results, slower).
    #[arg(long)]
    kernel: Option<String>,
    /// Stop, incomplete, after this many steps.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    max_steps: Option<String>,
    #[command(flatten)]
    config: ConfigArgs,
    /// Print exactly one JSON object with the report and every configuration value used.
    #[arg(long)]
    json: bool,
    /// Draw the run (ground truth, what stayed unknown, trajectories) into this PNG file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Pixels per cell in the PNG and the GIF [default: about 500 px on the longer side for the PNG;
    /// 700 / the longer side, from 1 to 10, for the GIF].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..=64))]
    cell_px: Option<u32>,
    /// Draw the whole canvas in the PNG, not only the part the map knows (with a margin of 2 cells).
    #[arg(long)]
    no_crop: bool,
    /// Save the shared map at the end (what the robots know; cells never sensed unknown) as a map file,
    /// in the format of its extension (.yaml with its .pgm, .pgm, .png, .txt; .map has no unknown
    /// cells); with --max-steps, a partly explored map to plan on (`swarmex plan --map`).
    #[arg(long, value_name = "FILE")]
    save_map: Option<PathBuf>,
    /// Animate the run into this GIF file: what is known, each robot with its target and recent trail.
    /// Large maps are drawn at most 800 px on a side, and frames are thinned to keep it under 20 MB.
    #[arg(long, value_name = "FILE")]
    gif: Option<PathBuf>,
    /// Write the run step by step into this file as JSON lines: a line about the run (map size,
    /// starts, |R| + |B|, cells known), then one a step (positions, targets, cells known, coverage, the
    /// cells that became known), cells as [x, y].
    #[arg(long, value_name = "FILE")]
    trace: Option<PathBuf>,
    /// Frames per second of the GIF.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=50))]
    fps: u32,
    /// Exit 0 when the run ends on the stall rule (no robot moved for `stall_steps`), which otherwise
    /// exits with code 3.
    #[arg(long)]
    allow_stall: bool,
    /// Draw a GIF frame every K steps (more when the size limit demands).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
}

/// Runs one exploration as the flags say: prepares it, steps it to the end while noting what the
/// pictures need, then writes the pictures and the map asked for and prints the report.
pub fn run(args: Args) -> Result<()> {
    let config = configure(&args)?;
    for path in [&args.png, &args.gif, &args.trace].into_iter().flatten() {
        check_writable(path)?;
    }
    let save_format = match &args.save_map {
        Some(path) => Some(super::maps::output_format(path)?),
        None => None,
    };
    let PreparedRun {
        mut sim,
        map,
        unknown,
        factor,
    } = swarmex_lab::prepare(&config, Path::new("")).map_err(bad)?;
    let (width, height) = (map.cells.width(), map.cells.height());
    let extent = super::maps::crop(&map, args.no_crop);
    let px = args
        .cell_px
        .unwrap_or_else(|| swarmex_render::default_cell_px(extent.width, extent.height));
    if args.png.is_some() {
        check_picture(extent.width, extent.height, px)?;
    }
    let started = Instant::now();
    let mut trace = RunTrace::new(Keep {
        trails: args.png.is_some(),
        changes: false,
    });
    let mut animation = args.gif.as_ref().map(|_| {
        Animation::new(
            width,
            height,
            AnimationOptions {
                fps: args.fps,
                every: args.every,
                cell_px: args.cell_px,
                ..AnimationOptions::default()
            },
        )
    });
    let mut targets = Vec::new();
    let mut steps = args.trace.as_ref().map(|_| StepLog::new());
    loop {
        trace.note(sim.world());
        if let Some(log) = &mut steps {
            log.note(&sim);
        }
        if let Some(a) = &mut animation {
            super::observe(a, &sim, &mut targets);
        }
        if sim.end().is_some() {
            break;
        }
        sim.step();
    }
    let report = sim.report();
    let elapsed = started.elapsed();

    let mut notes = Vec::new();
    if let Some(path) = &args.png {
        draw_trajectories(path, &sim, &report, trace.trails(), extent, px)?;
        notes.push(format!("picture: {}", path.display()));
    }
    if let (Some(path), Some(a)) = (&args.gif, animation) {
        notes.push(write_gif(path, a)?);
    }
    if let (Some(path), Some(log)) = (&args.trace, &steps) {
        write_atomic(path, log.text().as_bytes())?;
        notes.push(format!("trace: {}", path.display()));
    }
    if let (Some(path), Some(format)) = (&args.save_map, save_format) {
        save_known(path, format, &sim, &map)?;
        notes.push(format!("shared map: {}", path.display()));
    }

    if args.json {
        let doc = RunDocument {
            report: &report,
            map: MapSize { width, height },
            coverage: trace.coverage(),
        };
        println!("{}", serde_json::to_string(&doc)?);
    } else {
        print_summary(&report, width, height, elapsed.as_secs_f64());
        if factor > 1 {
            println!("map downsampled {factor} x {factor} pixels per cell");
        }
        if unknown > 0 {
            println!(
                "{unknown} cells unknown in the map were taken as obstacles (outside the world)"
            );
        }
        println!("stages: {}", sim.stage_times().shares());
        for note in notes {
            println!("{note}");
        }
    }
    // Under `check = true` a broken rule fails the command (the report above says where it stopped).
    if let Some(v) = &report.violation {
        anyhow::bail!("{v}");
    }
    // A run that stalled did not explore its map: a script should hear of it.
    if report.reason == Some("stall") && !args.allow_stall {
        return Err(anyhow::Error::new(crate::input::Stalled {
            steps: report.steps,
            unknown: report.goal_unknown,
        }));
    }
    Ok(())
}

/// The run's configuration: the files and `--set`s, the map flags, then the named flags.
fn configure(args: &Args) -> Result<swarmex_sim::Config> {
    let mut config = args.config.load()?;
    args.map.apply(&mut config)?;
    for (flag, key, value) in [
        ("robots", "robots", &args.robots),
        ("seed", "seed", &args.seed),
        ("strategy", "strategy", &args.strategy),
        ("criterion", "criterion", &args.criterion),
        ("selection", "selection", &args.selection),
        ("kernel", "kernel", &args.kernel),
        ("max-steps", "max_steps", &args.max_steps),
    ] {
        apply_flag(&mut config, flag, key, value.clone())?;
    }
    Ok(config)
}

/// Draws the run's trajectories into a PNG: only the part of the map inside `extent`, the trails' cells
/// renumbered to it, failed robots crossed out where they stopped, and the last links; with a title and
/// a legend.
fn draw_trajectories(
    path: &Path,
    sim: &Simulation,
    report: &Report,
    trails: &[Vec<usize>],
    extent: Extent,
    px: u32,
) -> Result<()> {
    let world = sim.world();
    let width = world.truth.width();
    let cut = |i: usize| {
        let (x, y) = (i % width, i / width);
        (y - extent.y) * extent.width + (x - extent.x)
    };
    let trails: Vec<Vec<usize>> = trails
        .iter()
        .map(|t| t.iter().map(|&i| cut(i)).collect())
        .collect();
    let raster = swarmex_render::trajectories(
        &super::maps::within(&world.truth, extent),
        &super::maps::within(&world.known, extent),
        &trails,
        px,
    );
    // Framed as `figures` frames its trajectories: a title, the robots' letters, a legend.
    let img = super::framed_trajectories(
        raster,
        extent.width,
        &trails,
        px,
        &super::marks(sim),
        sim.config(),
        &super::outcome(report),
    );
    write_png(path, &img)
}

/// Encodes and writes the GIF; returns the line that describes it.
pub fn write_gif(path: &Path, animation: Animation) -> Result<String> {
    let (gw, gh) = animation.size();
    let gif = animation.finish().context("cannot encode the GIF")?;
    write_atomic(path, &gif.bytes)?;
    let still = match gif.unchanged {
        Some((since, until)) => {
            format!("; nothing changed from step {since} to the end at {until}, so it ends there")
        }
        None => String::new(),
    };
    Ok(format!(
        "animation: {} ({} frames, one every {} steps, {gw}x{gh} px, {:.2} MB{still})",
        path.display(),
        gif.frames,
        gif.every,
        gif.bytes.len() as f64 / (1 << 20) as f64
    ))
}

/// Saves what the team knows at the end as a map file, with the map's resolution and origin.
fn save_known(path: &Path, format: Format, sim: &Simulation, map: &Map) -> Result<()> {
    let cells = sim.world().known.map(|k| match k {
        Knowledge::Unknown => MapCell::Unknown,
        Knowledge::Free => MapCell::Free,
        Knowledge::Obstacle => MapCell::Obstacle,
    });
    let known = Map {
        cells,
        resolution: map.resolution,
        origin: map.origin,
    };
    super::maps::write_map(&known, format, path)?;
    Ok(())
}

fn print_summary(r: &Report, width: usize, height: usize, seconds: f64) {
    let c = &r.config;
    // Criterion and selection are the Tang-Jarvis planner's own options.
    let options = if c.strategy == StrategyKind::TANG_JARVIS {
        format!(
            " (criterion {}, selection {})",
            c.tang_jarvis.criterion, c.tang_jarvis.selection
        )
    } else {
        String::new()
    };
    println!(
        "swarmex run: {} robots on {} ({width}x{height}), seed {}, strategy {}{options}",
        r.robots.len(),
        c.map,
        c.seed,
        c.strategy,
    );
    match r.reason {
        None if r.stop == Some("coverage") => println!(
            "complete after {} steps (stop_coverage = {} of R and B reached; {} of {} cells still unknown)",
            r.steps, c.schedule.stop_coverage, r.goal_unknown, r.goal_cells
        ),
        None => println!("complete after {} steps", r.steps),
        Some(reason) => println!(
            "INCOMPLETE after {} steps ({reason}): {} of {} cells to explore still unknown",
            r.steps, r.goal_unknown, r.goal_cells
        ),
    }
    println!(
        "energy {:.1} ({} moves, {} stays); {} of {} cells known; {:.3} s",
        r.energy,
        r.moves,
        r.stays,
        r.explored_cells,
        width * height,
        seconds
    );
    if let Some(comm) = &r.comm {
        println!(
            "own maps: {:.2} links per step, robots in contact {:.0}% of their steps, all knew R and B {}",
            comm.links_per_step,
            100.0 * comm.contact,
            comm.all_know_step
                .map_or("never".to_string(), |s| format!("at step {s}"))
        );
        println!(
            "  {} cells sent over the links; records planned with were {:.1} steps old on average",
            comm.cells_sent, comm.record_age
        );
        if let Some(base) = &comm.base_knows {
            let at = |s: Option<u64>| s.map_or("never".to_string(), |s| format!("at step {s}"));
            println!(
                "  base at ({},{}): knew 90% of R and B {}, all {}; {:.0}% at the end",
                base.cell[0],
                base.cell[1],
                at(base.step_90),
                at(base.step_100),
                100.0 * base.goal_known
            );
        }
    }
    for (i, robot) in r.robots.iter().enumerate() {
        let mut extra = String::new();
        if let Some(known) = robot.goal_known {
            extra += &format!("  its map {:.0}% of R and B", 100.0 * known);
        }
        if let Some(step) = robot.failed {
            extra += &format!("  failed at step {step}");
        }
        println!(
            "  robot {:>2}: ({:>3},{:>3}) -> ({:>3},{:>3})  {:>5} moves  {:>5} stays  energy {:.1}{extra}",
            i,
            robot.start[0],
            robot.start[1],
            robot.end[0],
            robot.end[1],
            robot.moves,
            robot.stays,
            robot.energy
        );
    }
}
