//! `swarmex figures`: the paper's figures 2-9 for any map and moment of a run: the run drawn with its
//! strategy (Tang-Jarvis unless `--strategy` says otherwise), the planner's maps always Tang-Jarvis's.

use crate::input::{apply_flag, bad, check_picture, ConfigArgs, MapChoice};
use crate::output::{check_folder_writable, write_png};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use swarmex_grid::{Grid, Knowledge};
use swarmex_lab::trace::{Keep, RunTrace};
use swarmex_render::figures::{self, robot_label};
use swarmex_sim::strategy::explain;
use swarmex_sim::{Config, Simulation, StrategyKind, TeamView};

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
    let mut sim = swarmex_lab::prepare(&config, Path::new(""))
        .map_err(bad)?
        .sim;
    let (width, height) = (sim.world().truth.width(), sim.world().truth.height());
    let px = args
        .cell_px
        .unwrap_or_else(|| swarmex_render::default_cell_px(width, height));
    check_picture(width, height, px)?;
    check_view(&args, &sim)?;
    let mut trace = RunTrace::new(Keep {
        trails: true,
        changes: false,
    });
    let mut moment = None;
    loop {
        trace.note(sim.world());
        if sim.world().steps == args.at {
            moment = Some(Moment::of(&sim, args.view));
        }
        if sim.end().is_some() {
            break;
        }
        sim.step();
    }
    let report = sim.report();
    let Some(moment) = moment else {
        return Err(bad(format!(
            "--at {}: the run ended after {} steps; choose a moment up to {}",
            args.at, report.steps, report.steps
        )));
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let outcome = super::outcome(&report);
    let figures = Figures {
        args: &args,
        sim: &sim,
        px,
    };
    let mut written = Vec::new();
    written.extend(figures.trajectories(trace.trails(), &outcome)?);
    written.extend(figures.moment(&moment)?);
    written.extend(figures.planner(&moment)?);
    println!(
        "{} figures of {} robots on {} after {} steps (the run: {outcome}) in {}: {}",
        written.len(),
        moment.positions.len(),
        config.map,
        args.at,
        args.out.display(),
        written.join(", ")
    );
    Ok(())
}

/// Refuses a `--view` of a robot the team does not have, or of a run whose robots share one map.
fn check_view(args: &Args, sim: &Simulation) -> Result<()> {
    let Some(v) = args.view else {
        return Ok(());
    };
    let n = sim.world().positions.len();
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
    Ok(())
}

/// The moment drawn: the map the team knows, its robots and the marks of the moment, and the viewed
/// robot's own map with its records of the others (their cells as it last heard them).
struct Moment {
    known: Grid<Knowledge>,
    positions: Vec<usize>,
    marks: swarmex_render::Marks,
    own: Option<(Grid<Knowledge>, Vec<usize>)>,
}

impl Moment {
    fn of(sim: &Simulation, view: Option<usize>) -> Moment {
        let w = sim.world();
        let own = match (view, &w.comm) {
            (Some(v), Some(net)) => {
                let mut map = w.truth.same_size(Knowledge::Unknown);
                net.maps.expand(v, &w.truth, &mut map);
                let heard = (0..w.positions.len())
                    .map(|k| {
                        let r = net.records.get(v, k);
                        if k == v || r.heard == swarmex_sim::comm::Heard::Never {
                            w.positions[k]
                        } else {
                            r.cell
                        }
                    })
                    .collect();
                Some((map, heard))
            }
            _ => None,
        };
        Moment {
            known: w.known.clone(),
            positions: w.positions.clone(),
            marks: super::marks(sim),
            own,
        }
    }
}

/// What every figure is drawn with: the flags, the run at its end, the pixels per cell.
struct Figures<'a> {
    args: &'a Args,
    sim: &'a Simulation,
    px: u32,
}

impl Figures<'_> {
    fn save(&self, name: &str, img: &swarmex_render::image::RgbImage) -> Result<String> {
        write_png(&self.args.out.join(name), img)?;
        Ok(name.to_string())
    }

    /// Figure 2: the whole run, each robot's trail from its start (labelled) to its end.
    fn trajectories(&self, trails: &[Vec<usize>], outcome: &str) -> Result<Vec<String>> {
        let (world, px) = (self.sim.world(), self.px);
        let raster = swarmex_render::trajectories(&world.truth, &world.known, trails, px);
        let img = super::framed_trajectories(
            raster,
            world.truth.width(),
            trails,
            px,
            &super::marks(self.sim),
            self.sim.config(),
            outcome,
        );
        Ok(vec![self.save("trajectories.png", &img)?])
    }

    /// Figure 3: the moment; with `--view`, the viewed robot's own map beside it.
    fn moment(&self, moment: &Moment) -> Result<Vec<String>> {
        let (args, n) = (self.args, moment.positions.len());
        let shared = if self.sim.world().comm.is_some() {
            "The union of the robots' maps"
        } else {
            "The shared map"
        };
        let img = figures::snapshot(
            &moment.known,
            &moment.positions,
            &moment.marks,
            self.px,
            &format!(
                "{shared} after {} steps: {n} robots on {}",
                args.at,
                self.sim.config().map
            ),
        );
        let mut written = vec![self.save("snapshot.png", &img)?];
        if let (Some(v), Some((map_v, heard))) = (args.view, &moment.own) {
            let x = robot_label(v);
            let mine = figures::snapshot(
                map_v,
                heard,
                &swarmex_render::Marks::default(),
                self.px,
                &format!(
                    "Robot {x}'s own map after {} steps, the others as {x} last heard",
                    args.at
                ),
            );
            written.push(self.save(&format!("view-{x}.png"), &figures::beside(&mine, &img))?);
        }
        Ok(written)
    }

    /// Figures 4-9, per robot, with the target the Tang-Jarvis planner picks at this moment (whatever
    /// strategy ran).
    fn planner(&self, moment: &Moment) -> Result<Vec<String>> {
        let mut written = Vec::new();
        for (name, img) in
            planner_figures(&moment.known, &moment.positions, self.sim.config(), self.px)
        {
            written.push(self.save(&name, &img)?);
        }
        Ok(written)
    }
}

/// Figures 4-9 of a moment (the known map and the robots' cells), per robot: the Tang-Jarvis
/// Self-Map, Others-Map, candidates and gaps, with the target Tang-Jarvis picks (whatever strategy
/// `config` names).
pub fn planner_figures(
    known: &Grid<Knowledge>,
    positions: &[usize],
    config: &swarmex_sim::RunConfig,
    px: u32,
) -> Vec<(String, swarmex_render::image::RgbImage)> {
    let width = known.width();
    let paper = Config {
        strategy: StrategyKind::TANG_JARVIS,
        ..config.clone()
    };
    let would = if config.strategy == StrategyKind::TANG_JARVIS {
        "target"
    } else {
        "Tang-Jarvis would head for"
    };
    let plans = swarmex_lab::plan_once(&paper, known, positions);
    let view = TeamView {
        known,
        positions,
        ids: &TeamView::identity(positions.len()),
        corners: config.motion.corners(),
        robots_share_cells: config.motion.robots_share_cells,
        window: swarmex_sim::window::Window::whole(known.width(), known.height()),
        closed: None,
        own_sensing: None,
    };
    let mut written = Vec::new();
    for (i, plan) in plans.iter().enumerate() {
        let x = robot_label(i);
        let e = explain(&view, i);
        let gap_title = match plan.target {
            Some(t) => format!(
                "O - S for robot {x}: {would} ({}, {})",
                t % width,
                t / width
            ),
            None => format!("O - S for robot {x}: no candidate, it stays"),
        };
        let pictures = [
            (
                format!("self-{x}.png"),
                figures::distance_map(
                    &e.self_map,
                    known,
                    positions,
                    px,
                    &format!("Self-Map S of robot {x}: distance from {x}, other robots blocked"),
                    "S",
                ),
            ),
            (
                format!("others-{x}.png"),
                figures::distance_map(
                    &e.others_map,
                    known,
                    positions,
                    px,
                    &format!("Others-Map O of robot {x}: distance from the nearest other robot"),
                    "O",
                ),
            ),
            (
                format!("candidates-{x}.png"),
                figures::candidates(
                    known,
                    positions,
                    &e.candidates,
                    px,
                    &format!("Candidates of robot {x}: {} cells", e.candidates.len()),
                ),
            ),
            (
                format!("gap-{x}.png"),
                figures::gaps(
                    known,
                    positions,
                    i,
                    |c| e.gap(c),
                    plan.target,
                    px,
                    &gap_title,
                ),
            ),
        ];
        written.extend(pictures);
    }
    written
}
