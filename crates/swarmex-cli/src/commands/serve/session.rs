//! One run a server holds and what its page has been sent: every step since the last frame (robots,
//! targets, known share, energy) and every cell whose knowledge changed, with the step it did, so that the
//! page can show any step already run.

use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};
use swarmex_grid::Knowledge;
use swarmex_lab::trace::{Keep, RunTrace};
use swarmex_render::animation::{Animation, AnimationOptions};
use swarmex_sim::{End, Simulation, World};

/// A cell as the page names it, `[x, y]`.
pub type Xy = [usize; 2];

/// One step as the page replays it.
#[derive(Debug, Serialize)]
pub struct StepRecord {
    pub step: u64,
    pub positions: Vec<Xy>,
    pub targets: Vec<Option<Xy>>,
    pub known_fraction: f64,
    pub energy: f64,
    /// Each robot's sensor where some robot has a field of view or beams (SPEC 13).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub views: Vec<Option<View>>,
}

/// A robot's sensor as the page draws it: heading and field of view in radians (grid coordinates: x
/// east, y south), range in cells, each beam as `[angle, length]`.
#[derive(Debug, Serialize)]
pub struct View {
    pub heading: f64,
    pub fov: f64,
    pub range: f64,
    pub rays: Vec<[f64; 2]>,
}

/// One frame for the page: the counters and plans of now, the steps run since the last frame, and the
/// cells whose knowledge changed since then.
#[derive(Debug, Serialize)]
pub struct Frame {
    pub step: u64,
    pub done: bool,
    pub complete: bool,
    pub reason: Option<&'static str>,
    pub known_fraction: f64,
    pub energy: f64,
    pub moves: Vec<u64>,
    pub stays: Vec<u64>,
    pub failed: Vec<usize>,
    pub positions: Vec<Xy>,
    pub targets: Vec<Option<Xy>>,
    pub paths: Vec<Vec<Xy>>,
    /// The steps since the last frame, oldest first, ending with this one.
    pub steps: Vec<StepRecord>,
    /// `[x, y, code, step]`: code 0 unknown, 1 free, 2 obstacle; the step at which it became so.
    pub changed: Vec<[u64; 4]>,
    /// In a team of kinds (SPEC 13): each robot's kind, an index into `kind_names`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub kinds: Vec<usize>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub kind_names: Vec<String>,
}

/// A run and what of it the page has not been sent yet.
pub struct Session {
    pub sim: Simulation,
    /// The run's moments: its coverage curve, and the cells changed since the last frame.
    pub trace: RunTrace,
    steps: Vec<StepRecord>,
}

fn code(k: Knowledge) -> u64 {
    match k {
        Knowledge::Unknown => 0,
        Knowledge::Free => 1,
        Knowledge::Obstacle => 2,
    }
}

/// Cell `cell` of `world` as the page names it.
pub fn xy(world: &World, cell: usize) -> Xy {
    let (x, y) = world.truth.xy(cell);
    [x, y]
}

fn energy(sim: &Simulation) -> f64 {
    sim.energies().iter().sum()
}

impl Session {
    /// A session of a run not yet stepped.
    pub fn new(sim: Simulation) -> Session {
        let mut session = Session {
            sim,
            trace: RunTrace::new(Keep {
                trails: false,
                changes: true,
            }),
            steps: Vec::new(),
        };
        session.note();
        session
    }

    /// Steps the run up to `n` times (fewer when it ends).
    /// Stops early once `gone` is set (the client went away).
    pub fn advance(&mut self, n: u64, gone: &AtomicBool) {
        for _ in 0..n {
            if self.sim.end().is_some() || gone.load(Ordering::Relaxed) {
                break;
            }
            self.sim.step();
            self.note();
        }
    }

    /// Records the step just run: its robots and counters, and the cells it made known.
    fn note(&mut self) {
        self.trace.note(self.sim.world());
        let w = self.sim.world();
        self.steps.push(StepRecord {
            step: w.steps,
            positions: w.positions.iter().map(|&p| xy(w, p)).collect(),
            targets: self.targets(),
            known_fraction: w.goal.known_fraction(),
            energy: energy(&self.sim),
            views: self
                .sim
                .sensor_views()
                .into_iter()
                .map(|v| {
                    v.map(|v| View {
                        heading: v.heading,
                        fov: v.fov,
                        range: v.range,
                        rays: v.rays.iter().map(|&(a, l)| [a, l]).collect(),
                    })
                })
                .collect(),
        });
    }

    fn targets(&self) -> Vec<Option<Xy>> {
        let (w, courses) = (self.sim.world(), self.sim.courses());
        (0..courses.len())
            .map(|r| courses.target(r).map(|t| xy(w, t)))
            .collect()
    }

    /// The frame of now, with the steps and cells not sent before.
    pub fn frame(&mut self) -> Frame {
        let (kinds, kind_names) = self.sim.config().named_kinds().unwrap_or_default();
        let w = self.sim.world();
        let end = self.sim.end();
        let reason = end.and_then(End::reason);
        Frame {
            step: w.steps,
            done: end.is_some(),
            complete: end.is_some() && reason.is_none(),
            reason,
            known_fraction: w.goal.known_fraction(),
            energy: energy(&self.sim),
            moves: w.robots.iter().map(|r| r.moves).collect(),
            stays: w.robots.iter().map(|r| r.stays).collect(),
            failed: (0..w.robots.len())
                .filter(|&r| w.robots[r].failed.is_some())
                .collect(),
            positions: w.positions.iter().map(|&p| xy(w, p)).collect(),
            targets: self.targets(),
            paths: (0..self.sim.courses().len())
                .map(|r| {
                    let ahead = self.sim.courses().remaining(r);
                    ahead.iter().map(|&c| xy(w, c)).collect()
                })
                .collect(),
            steps: std::mem::take(&mut self.steps),
            changed: self
                .trace
                .take_changes()
                .into_iter()
                .map(|c| {
                    let [x, y] = xy(w, c.cell);
                    [x as u64, y as u64, code(c.now), c.step]
                })
                .collect(),
            kinds,
            kind_names,
        }
    }

    /// A simulation of the same run from its start, to replay.
    pub fn restart(&self) -> Result<Simulation, swarmex_sim::SimError> {
        Simulation::from_settings(self.sim.world().truth.clone(), self.sim.config())
    }
}

/// The GIF of `sim`'s run from its start to step `until`, drawn as `swarmex run --gif` draws it.
/// Fails only when the encoder does, with its message.
/// Stops, with an error, once `gone` is set (the client went away).
pub fn animate(mut sim: Simulation, until: u64, gone: &AtomicBool) -> Result<Vec<u8>, String> {
    let truth = &sim.world().truth;
    let mut animation = Animation::new(truth.width(), truth.height(), AnimationOptions::default());
    let mut targets = Vec::new();
    loop {
        crate::commands::observe(&mut animation, &sim, &mut targets);
        if sim.end().is_some() || sim.world().steps >= until {
            break;
        }
        if gone.load(Ordering::Relaxed) {
            return Err("the client went away".into());
        }
        sim.step();
    }
    Ok(animation.finish().map_err(|e| e.to_string())?.bytes)
}
