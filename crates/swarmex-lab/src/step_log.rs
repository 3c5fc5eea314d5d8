//! A run step by step as JSON lines (`swarmex run --trace FILE`), for comparing swarmex with another
//! simulator and for tests: a first line about the run, then one line a step.
//!
//! - Line 1: `map` (`width`, `height`), `robots`, `starts` (each robot's cell), `goal` (|R| + |B|),
//!   `known` (cells known after the first sensing).
//! - Then, for each step: `step`, `positions` (each robot's cell after the step), `targets` (the cell
//!   each robot was heading for in the step, `null` to stay), `known` (cells known after it), `coverage`
//!   (the known share of R and B) and `new` (the cells that became known in the step, in index order).
//!
//! Cells are `[x, y]`: column and row, from the top-left corner.

use serde::Serialize;
use swarmex_grid::{Grid, Knowledge};
use swarmex_sim::Simulation;

/// A cell as `[x, y]`.
type Xy = [usize; 2];

#[derive(Serialize)]
struct Header {
    map: Size,
    robots: usize,
    starts: Vec<Xy>,
    goal: usize,
    known: usize,
}

#[derive(Serialize)]
struct Size {
    width: usize,
    height: usize,
}

#[derive(Serialize)]
struct StepLine {
    step: u64,
    positions: Vec<Xy>,
    targets: Vec<Option<Xy>>,
    known: usize,
    coverage: f64,
    new: Vec<Xy>,
}

/// The JSON lines of a run as it steps: note the simulation after it is made and after every step.
#[derive(Debug, Default)]
pub struct StepLog {
    text: String,
    /// What the lines so far have said is known.
    seen: Option<Grid<Knowledge>>,
}

impl StepLog {
    /// An empty log.
    pub fn new() -> StepLog {
        StepLog::default()
    }

    /// Notes the simulation as it is now: the first line at the first note, a step's line after.
    pub fn note(&mut self, sim: &Simulation) {
        let world = sim.world();
        let known = &world.known;
        let xy = |c: usize| -> Xy {
            let (x, y) = known.xy(c);
            [x, y]
        };
        let positions = world.positions.iter().map(|&p| xy(p)).collect();
        let count = known.cells().iter().filter(|k| !k.is_unknown()).count();
        let line = match &mut self.seen {
            None => {
                self.seen = Some(known.clone());
                serde_json::to_string(&Header {
                    map: Size {
                        width: known.width(),
                        height: known.height(),
                    },
                    robots: world.positions.len(),
                    starts: positions,
                    goal: world.goal.total(),
                    known: count,
                })
            }
            Some(seen) => {
                let mut new = Vec::new();
                for (c, (now, was)) in known.cells().iter().zip(seen.cells_mut()).enumerate() {
                    if now != was {
                        *was = *now;
                        new.push(xy(c));
                    }
                }
                let courses = sim.courses();
                serde_json::to_string(&StepLine {
                    step: world.steps,
                    positions,
                    targets: (0..courses.len())
                        .map(|r| courses.target(r).map(xy))
                        .collect(),
                    known: count,
                    coverage: world.goal.known_fraction(),
                    new,
                })
            }
        };
        self.text
            .push_str(&line.expect("a step's line is plain data"));
        self.text.push('\n');
    }

    /// Returns the lines so far.
    pub fn text(&self) -> &str {
        &self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_sim::config::Config;

    #[test]
    fn the_lines_rebuild_the_known_map_and_follow_the_robots() {
        let mut config = Config::default();
        config.set("robots", "3").unwrap();
        let truth = swarmex_sim::envs::builtin("maze").unwrap().grid();
        let mut sim = Simulation::new(truth, &config).unwrap();
        let mut log = StepLog::new();
        log.note(&sim);
        while sim.step().is_none() {
            log.note(&sim);
        }
        log.note(&sim);
        let lines: Vec<serde_json::Value> = log
            .text()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len() as u64, sim.world().steps + 1);
        assert_eq!(lines[0]["robots"], 3);
        let mut known = lines[0]["known"].as_u64().unwrap() as usize;
        for (k, line) in lines.iter().enumerate().skip(1) {
            assert_eq!(line["step"], k as u64);
            known += line["new"].as_array().unwrap().len();
            assert_eq!(line["known"], known as u64);
        }
        let last = &lines[lines.len() - 1];
        let end: Vec<Xy> = sim
            .world()
            .positions
            .iter()
            .map(|&p| {
                let (x, y) = sim.world().known.xy(p);
                [x, y]
            })
            .collect();
        assert_eq!(last["positions"], serde_json::json!(end));
        assert_eq!(last["coverage"], 1.0);
    }
}
