//! `swarmex run`: one exploration, summarised, as JSON, or drawn.

use crate::input::{apply_flag, bad, check_picture, load_map, ConfigArgs, LoadedMap, MapChoice};
use crate::output::{check_writable, write_atomic, write_png};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;
use swarmex_grid::{Grid, Knowledge};
use swarmex_lab::document::{MapSize, RunDocument};
use swarmex_maps::{Extent, Map, MapCell};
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
    /// Frames per second of the GIF.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=50))]
    fps: u32,
    /// Draw a GIF frame every K steps (more when the size limit demands).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
}

/// The JSON document of a run: the report, flattened, and the map it ran on.
pub fn run(args: Args) -> Result<()> {
    let mut config = args.config.load()?;
    args.map.apply(&mut config)?;
    apply_flag(&mut config, "robots", "robots", args.robots)?;
    apply_flag(&mut config, "seed", "seed", args.seed)?;
    apply_flag(&mut config, "strategy", "strategy", args.strategy)?;
    apply_flag(&mut config, "criterion", "criterion", args.criterion)?;
    apply_flag(&mut config, "selection", "selection", args.selection)?;
    apply_flag(&mut config, "kernel", "kernel", args.kernel)?;
    apply_flag(&mut config, "max-steps", "max_steps", args.max_steps)?;

    for path in [&args.png, &args.gif].into_iter().flatten() {
        check_writable(path)?;
    }
    let save_format = match &args.save_map {
        Some(path) => Some(super::maps::output_format(path)?),
        None => None,
    };
    let loaded = load_map(&config, Path::new(""))?;
    let (width, height) = (loaded.truth.width(), loaded.truth.height());
    let config = config
        .resolve(loaded.truth.len(), loaded.map.resolution)
        .map_err(|e| bad(format!("map {}: {e}", config.map)))?;
    let extent = super::maps::crop(&loaded.map, args.no_crop);
    let (map_resolution, map_origin) = (loaded.map.resolution, loaded.map.origin);
    let px = args
        .cell_px
        .unwrap_or_else(|| swarmex_render::default_cell_px(extent.width, extent.height));
    if args.png.is_some() {
        check_picture(extent.width, extent.height, px)?;
    }
    let started = Instant::now();
    let LoadedMap {
        truth,
        unknown,
        factor,
        ..
    } = loaded;
    let mut sim = Simulation::from_settings(truth, &config)
        .map_err(|e| bad(format!("map {}: {e}", config.map)))?;
    let mut trails: Vec<Vec<usize>> = vec![Vec::new(); sim.world().positions.len()];
    let mut coverage = Vec::new();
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
    loop {
        let w = sim.world();
        coverage.push(w.goal.known_fraction());
        if args.png.is_some() {
            swarmex_render::extend_trails(&mut trails, &w.positions);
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

    if let Some(path) = &args.png {
        let world = sim.world();
        // Only the part the map knows is drawn: the grids cut to it, the trails' cells renumbered.
        let cut = |i: usize| {
            let (x, y) = (i % width, i / width);
            (y - extent.y) * extent.width + (x - extent.x)
        };
        let trails: Vec<Vec<usize>> = trails
            .iter()
            .map(|t| t.iter().map(|&i| cut(i)).collect())
            .collect();
        let mut img = swarmex_render::trajectories(
            &within(&world.truth, extent),
            &within(&world.known, extent),
            &trails,
            px,
        );
        // Failed robots crossed out where they stopped, and the last links.
        swarmex_render::mark_trajectories(
            &mut img,
            extent.width,
            &trails,
            px,
            &super::marks(world),
        );
        write_png(path, &img)?;
    }
    let mut saved = None;
    if let (Some(path), Some(format)) = (&args.save_map, save_format) {
        let known = sim.world().known.map(|k| match k {
            Knowledge::Unknown => MapCell::Unknown,
            Knowledge::Free => MapCell::Free,
            Knowledge::Obstacle => MapCell::Obstacle,
        });
        let map = Map {
            cells: known,
            resolution: map_resolution,
            origin: map_origin,
        };
        super::maps::write_map(&map, format, path)?;
        saved = Some(path.display().to_string());
    }
    let mut gif_note = None;
    if let (Some(path), Some(a)) = (&args.gif, animation) {
        let (gw, gh) = a.size();
        let gif = a.finish().context("cannot encode the GIF")?;
        write_atomic(path, &gif.bytes)?;
        gif_note = Some(format!(
            "animation: {} ({} frames, one every {} steps, {gw}x{gh} px, {:.2} MB)",
            path.display(),
            gif.frames,
            gif.every,
            gif.bytes.len() as f64 / (1 << 20) as f64
        ));
    }

    if args.json {
        let doc = RunDocument {
            report: &report,
            map: MapSize { width, height },
            coverage: &coverage,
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
        if let Some(path) = &args.png {
            println!("picture: {}", path.display());
        }
        if let Some(note) = gif_note {
            println!("{note}");
        }
        if let Some(path) = saved {
            println!("shared map: {path}");
        }
    }
    // Under `check = true` a broken rule fails the command (the report above says where it stopped).
    if let Some(v) = &report.violation {
        anyhow::bail!("{v}");
    }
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

/// The cells of `grid` inside `extent`, as a grid of their own.
fn within<T: Clone>(grid: &Grid<T>, extent: Extent) -> Grid<T> {
    let cells = (extent.y..extent.y + extent.height)
        .flat_map(|y| (extent.x..extent.x + extent.width).map(move |x| (x, y)))
        .map(|(x, y)| grid[grid.index(x, y)].clone())
        .collect();
    Grid::from_vec(extent.width, extent.height, cells).expect("the extent lies within the grid")
}
