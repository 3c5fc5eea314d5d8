//! What a vector environment shows each step: the shared map (whole, or a window around each robot), the
//! robots' cells, and the channels asked for: the frontier, and each robot's Self-Map and Others-Map,
//! the two distance transforms Tang-Jarvis plans on.

use crate::{knowledge_code, OBSTACLE};
use swarmex_dt::Dist;
use swarmex_grid::{Grid, Knowledge};
use swarmex_sim::strategy::frontier_cell;
use swarmex_sim::Simulation;

/// The distance a Self-Map or Others-Map channel shows where no path reaches (and off the map).
const UNREACHED: f32 = -1.0;

/// The optional channels of an observation.
#[derive(Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct Channels {
    /// Known free cells with an unknown 4-neighbour (1), other cells (0).
    pub frontier: bool,
    /// Each robot's Self-Map: path distance in cells from the robot, other robots' cells closed.
    pub self_map: bool,
    /// Each robot's Others-Map: path distance from the nearest other robot, its own cell closed.
    pub others_map: bool,
}

/// The names `channels=` takes, in the order their fields are listed.
pub(super) const CHANNELS: [&str; 3] = ["frontier", "self_map", "others_map"];

impl Channels {
    /// The channels named in `names` (each one of [`CHANNELS`], at most once).
    pub fn parse(names: &[String]) -> Result<Channels, String> {
        let mut out = Channels::default();
        for name in names {
            let flag = match name.as_str() {
                "frontier" => &mut out.frontier,
                "self_map" => &mut out.self_map,
                "others_map" => &mut out.others_map,
                other => {
                    return Err(format!(
                        "channel {other:?}: expected one of {}",
                        CHANNELS.join(", ")
                    ))
                }
            };
            if *flag {
                return Err(format!("channel {name:?} named twice"));
            }
            *flag = true;
        }
        Ok(out)
    }
}

/// One environment's part of each observation buffer; a channel not asked for has an empty part.
pub(super) struct Slots<'a> {
    pub map: &'a mut [u8],
    pub positions: &'a mut [i64],
    pub frontier: &'a mut [u8],
    pub self_map: &'a mut [f32],
    pub others_map: &'a mut [f32],
}

/// How observations are drawn: whole maps or windows of radius `view`, and which channels.
pub(super) struct Observer {
    pub view: Option<usize>,
    pub channels: Channels,
}

impl Observer {
    /// Writes the observation of `sim` into `out`.
    pub fn observe(&self, sim: &Simulation, out: Slots<'_>) {
        let world = sim.world();
        let known = &world.known;
        let frontier = |c: usize| frontier_cell(known, c) as u8;
        self.draw(known, &world.positions, out.map, OBSTACLE, |c| {
            knowledge_code(known[c])
        });
        if self.channels.frontier {
            self.draw(known, &world.positions, out.frontier, 0, frontier);
        }
        if self.channels.self_map || self.channels.others_map {
            let per_robot = out
                .self_map
                .len()
                .max(out.others_map.len())
                .div_ceil(world.positions.len());
            for i in 0..world.positions.len() {
                let e = sim.explain(i).expect("a robot of the team");
                let me = [world.positions[i]];
                let part = i * per_robot..(i + 1) * per_robot;
                if self.channels.self_map {
                    let slot = &mut out.self_map[part.clone()];
                    self.draw(known, &me, slot, UNREACHED, |c| cells(e.self_map[c]));
                }
                if self.channels.others_map {
                    let slot = &mut out.others_map[part];
                    self.draw(known, &me, slot, UNREACHED, |c| cells(e.others_map[c]));
                }
            }
        }
        for (i, &cell) in world.positions.iter().enumerate() {
            let (x, y) = known.xy(cell);
            out.positions[2 * i] = x as i64;
            out.positions[2 * i + 1] = y as i64;
        }
    }

    /// Writes a map-shaped layer: the whole map once, or one window around each robot.
    fn draw<T: Copy>(
        &self,
        known: &Grid<Knowledge>,
        positions: &[usize],
        out: &mut [T],
        off_map: T,
        value: impl Fn(usize) -> T,
    ) {
        match self.view {
            None => {
                for (c, slot) in out.iter_mut().enumerate() {
                    *slot = value(c);
                }
            }
            Some(r) => {
                let side = 2 * r + 1;
                for (&cell, window) in positions.iter().zip(out.chunks_mut(side * side)) {
                    draw_window(known, cell, r, window, off_map, &value);
                }
            }
        }
    }
}

/// Writes the `(2r + 1)²` cells around `centre`, row by row; cells off the map are `off_map`.
fn draw_window<T: Copy>(
    known: &Grid<Knowledge>,
    centre: usize,
    r: usize,
    out: &mut [T],
    off_map: T,
    value: &impl Fn(usize) -> T,
) {
    let side = 2 * r + 1;
    let (w, h) = (known.width() as i64, known.height() as i64);
    let (cx, cy) = known.xy(centre);
    for (row, line) in out.chunks_mut(side).enumerate() {
        let y = cy as i64 + row as i64 - r as i64;
        for (col, slot) in line.iter_mut().enumerate() {
            let x = cx as i64 + col as i64 - r as i64;
            *slot = if x < 0 || y < 0 || x >= w || y >= h {
                off_map
            } else {
                value((y * w + x) as usize)
            };
        }
    }
}

/// A distance in cells, or [`UNREACHED`].
fn cells(d: Dist) -> f32 {
    d.to_cells().map_or(UNREACHED, |v| v as f32)
}
