//! `swarmex figures`: the paper's figures 2-9 for any map and moment of a run: the run drawn with its
//! strategy (Tang-Jarvis unless `--strategy` says otherwise), the planner's maps always Tang-Jarvis's.

use crate::input::{apply_flag, bad, check_picture, load_map, ConfigArgs, LoadedMap, MapChoice};
use crate::output::{check_folder_writable, write_png};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use swarmex_grid::{Grid, Knowledge};
use swarmex_render::figures::{self, robot_label, Label, Legend};
use swarmex_sim::strategy::{self, explain};
use swarmex_sim::{rng_for, Config, Plan, Simulation, StrategyKind, Stream, TeamView};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    map: MapChoice,
    /// Number of robots.
    #[arg(long, default_value = "3", allow_hyphen_values = true)]
    robots: String,
    /// Seed of every random choice.
    #[arg(long, allow_hyphen_values = true)]
    seed: Option<String>,
    /// The strategy that runs. The Self-Map, Others-Map, candidates and gaps are
    /// Tang-Jarvis's at that moment, with the target Tang-Jarvis would pick.
    #[arg(long, value_name = "NAME")]
    strategy: Option<String>,
    /// The moment drawn: after this many steps (the paper's figure 3 is after 5).
    #[arg(long, default_value_t = 5)]
    at: u64,
    /// The folder to write into.
    #[arg(long, value_name = "DIR", default_value = "figures")]
    out: PathBuf,
    /// Also draw this robot's own map at the moment (`view-X.png`, X its letter), beside the union of
    /// the working robots' maps: for runs with a finite `comm_range` (robots from 0).
    #[arg(long, value_name = "ROBOT")]
    view: Option<usize>,
    /// Pixels per cell [default: about 500 px on the longer side].
    #[arg(long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..=64))]
    cell_px: Option<u32>,
    #[command(flatten)]
    config: ConfigArgs,
}

pub fn run(args: Args) -> Result<()> {
    let mut config = args.config.load()?;
    args.map.apply(&mut config)?;
    apply_flag(&mut config, "robots", "robots", Some(args.robots.clone()))?;
    apply_flag(&mut config, "seed", "seed", args.seed.clone())?;
    apply_flag(&mut config, "strategy", "strategy", args.strategy.clone())?;
    check_folder_writable(&args.out)?;
    let loaded = load_map(&config, Path::new(""))?;
    let config = config
        .resolve(loaded.truth.len(), loaded.map.resolution)
        .map_err(|e| bad(format!("map {}: {e}", config.map)))?;
    let LoadedMap { truth, .. } = loaded;
    let (width, height) = (truth.width(), truth.height());
    let px = args
        .cell_px
        .unwrap_or_else(|| swarmex_render::default_cell_px(width, height));
    check_picture(width, height, px)?;
    let mut sim = Simulation::from_settings(truth, &config)
        .map_err(|e| bad(format!("map {}: {e}", config.map)))?;
    let n = sim.world().positions.len();
    let mut trails: Vec<Vec<usize>> = vec![Vec::new(); n];
    if let Some(v) = args.view {
        if v >= n {
            return Err(bad(format!(
                "--view {v}: the team has robots 0 to {}",
                n.saturating_sub(1)
            )));
        }
        if sim.world().comm.is_none() {
            return Err(bad(format!(
                "--view {v}: robots keep their own maps only with a finite comm_range (or \
                 comm_line_of_sight); under the shared map every robot's map is the snapshot"
            )));
        }
    }
    let mut moment: Option<(Grid<Knowledge>, Vec<usize>, swarmex_render::Marks)> = None;
    // The viewed robot's own map and its records of the others (their cells as it last heard them).
    let mut own: Option<(Grid<Knowledge>, Vec<usize>)> = None;
    let report = sim.run_observed(|w| {
        swarmex_render::extend_trails(&mut trails, &w.positions);
        if w.steps == args.at {
            moment = Some((w.known.clone(), w.positions.clone(), super::marks(w)));
            if let (Some(v), Some(net)) = (args.view, &w.comm) {
                let mut map = w.truth.same_size(Knowledge::Unknown);
                net.maps.expand(v, &w.truth, &mut map);
                let heard = (0..n)
                    .map(|k| {
                        let r = net.records.get(v, k);
                        if k == v || r.heard == swarmex_sim::comm::Heard::Never {
                            w.positions[k]
                        } else {
                            r.cell
                        }
                    })
                    .collect();
                own = Some((map, heard));
            }
        }
    });
    let Some((known, positions, marks)) = moment else {
        return Err(bad(format!(
            "--at {}: the run ended after {} steps; choose a moment up to {}",
            args.at, report.steps, report.steps
        )));
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let save = |name: &str, img: &swarmex_render::image::RgbImage| -> Result<()> {
        write_png(&args.out.join(name), img)
    };
    let map = &config.map;
    let mut written = Vec::new();

    // Figure 2: the whole run.
    let world = sim.world();
    let mut raster = swarmex_render::trajectories(&world.truth, &world.known, &trails, px);
    let end_marks = super::marks(world);
    swarmex_render::mark_trajectories(&mut raster, width, &trails, px, &end_marks);
    let labels: Vec<Label> = trails
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let &start = t.first()?;
            let (x, y) = (start % width, start / width);
            Some(Label {
                text: robot_label(i),
                at: ((x as f32 + 0.5) * px as f32, (y as f32 + 0.5) * px as f32),
            })
        })
        .collect();
    let outcome = match report.reason {
        None => format!("complete after {} steps", report.steps),
        Some(reason) => format!("incomplete after {} steps ({reason})", report.steps),
    };
    let mut keys = vec![
        (Some(swarmex_render::FREE), "free".to_string()),
        (Some(swarmex_render::OBSTACLE), "obstacle".to_string()),
        (
            Some(swarmex_render::UNKNOWN_FREE),
            "never sensed".to_string(),
        ),
    ];
    keys.extend((0..n).map(|i| {
        let colour = swarmex_render::robot_colour(i);
        (Some(colour), format!("robot {}", robot_label(i)))
    }));
    keys.push((
        None,
        "discs: large at the start, small at the end".to_string(),
    ));
    let img = figures::frame(
        &raster,
        &format!(
            "Trajectories: {n} robots ({}) on {map}, {outcome}",
            config.strategy
        ),
        &Legend::Keys(keys),
        &labels,
    );
    save("trajectories.png", &img)?;
    written.push("trajectories.png".to_string());

    // Figure 3: the moment.
    let shared = if sim.world().comm.is_some() {
        "The union of the robots' maps"
    } else {
        "The shared map"
    };
    let img = figures::snapshot(
        &known,
        &positions,
        &marks,
        px,
        &format!("{shared} after {} steps: {n} robots on {map}", args.at),
    );
    save("snapshot.png", &img)?;
    written.push("snapshot.png".to_string());
    if let (Some(v), Some((map_v, heard))) = (args.view, &own) {
        let x = robot_label(v);
        let mine = figures::snapshot(
            map_v,
            heard,
            &swarmex_render::Marks::default(),
            px,
            &format!(
                "Robot {x}'s own map after {} steps, the others as {x} last heard",
                args.at
            ),
        );
        let name = format!("view-{x}.png");
        save(&name, &figures::beside(&mine, &img))?;
        written.push(name);
    }

    // Figures 4-9, per robot, with the target the Tang-Jarvis planner picks at this moment (whatever
    // strategy ran).
    let view = TeamView {
        known: &known,
        positions: &positions,
        ids: &TeamView::identity(positions.len()),
        corners: config.motion.corners(),
        robots_share_cells: config.motion.robots_share_cells,
        own_sensing: None,
    };
    let paper = Config {
        strategy: StrategyKind::TANG_JARVIS,
        ..config.clone()
    };
    let would = if config.strategy == StrategyKind::TANG_JARVIS {
        "target"
    } else {
        "Tang-Jarvis would head for"
    };
    let mut plans = vec![Plan::default(); n];
    strategy::from_config(&paper).plan(
        &view,
        &mut rng_for(config.seed, Stream::Strategy),
        &mut plans,
    );
    for (i, plan) in plans.iter().enumerate() {
        let x = robot_label(i);
        let e = explain(&view, i);
        let pictures = [
            (
                format!("self-{x}.png"),
                figures::distance_map(
                    &e.self_map,
                    &known,
                    &positions,
                    px,
                    &format!("Self-Map S of robot {x}: distance from {x}, other robots blocked"),
                    "S",
                ),
            ),
            (
                format!("others-{x}.png"),
                figures::distance_map(
                    &e.others_map,
                    &known,
                    &positions,
                    px,
                    &format!("Others-Map O of robot {x}: distance from the nearest other robot"),
                    "O",
                ),
            ),
            (
                format!("candidates-{x}.png"),
                figures::candidates(
                    &known,
                    &positions,
                    &e.candidates,
                    px,
                    &format!("Candidates of robot {x}: {} cells", e.candidates.len()),
                ),
            ),
            (
                format!("gap-{x}.png"),
                figures::gaps(
                    &known,
                    &positions,
                    i,
                    |c| e.gap(c),
                    plan.target,
                    px,
                    &match plan.target {
                        Some(t) => {
                            format!(
                                "O - S for robot {x}: {would} ({}, {})",
                                t % width,
                                t / width
                            )
                        }
                        None => format!("O - S for robot {x}: no candidate, it stays"),
                    },
                ),
            ),
        ];
        for (name, img) in pictures {
            save(&name, &img)?;
            written.push(name);
        }
    }
    println!(
        "{} figures of {n} robots on {map} after {} steps (the run: {outcome}) in {}: {}",
        written.len(),
        args.at,
        args.out.display(),
        written.join(", ")
    );
    Ok(())
}
