//! Communication and own maps (SPEC 11): with a finite `comm_range` every robot keeps its own map and its
//! own records of the others, and robots share them only over links.
//!
//! [`Network`] is that state, part of the [`World`](crate::World): the own maps ([`OwnMaps`], one bit a
//! cell a robot), the records ([`Records`]), the links of the last exchange ([`Links`]), and the counts
//! the report gives. The shared map of the world is then the union of the working robots' maps: what the
//! swarm as a whole knows, and what SPEC 8's end is judged on.

mod links;
mod maps;
mod records;

pub use links::{LinkRule, Links};
pub use maps::{bit_set, Bounds, OwnMaps};
pub use records::{Heard, Record, Records};

use crate::config::{Cells, CommConfig, Hops, SharePositions};
use crate::goal::Goal;
use swarmex_grid::{Grid, Knowledge, Terrain};

/// The robots' own maps and records, the links between them, and what the report counts of them.
#[derive(Clone, Debug)]
pub struct Network {
    rule: LinkRule,
    hops: Hops,
    share_positions: SharePositions,
    /// Each robot's known cells.
    pub maps: OwnMaps,
    /// Each robot's records of the others.
    pub records: Records,
    /// The links of the last exchange (or of the moment after the last failures).
    pub links: Links,
    /// The number of links at each step's exchange, step 1 first.
    pub links_per_step: Vec<u32>,
    /// The steps in which each robot was working and linked to another.
    pub contact_steps: Vec<u64>,
    /// The steps each robot was working.
    pub working_steps: Vec<u64>,
    /// The goal cells (R and B) as a bit set.
    goal: Vec<u64>,
    /// The goal cells each robot's map does not hold.
    pub missing: Vec<usize>,
    /// The first step (0 for the start) at which every working robot's map held all of R and B.
    pub all_know: Option<u64>,
    union: Vec<u64>,
    before: Option<OwnMaps>,
}

impl Network {
    /// Returns the network of a team of `robots` on a map of `cells` cells, under `config`, before
    /// anyone has sensed.
    pub fn new(config: &CommConfig<Cells>, robots: usize, width: usize, cells: usize) -> Self {
        Network {
            rule: LinkRule {
                range: config.range.0,
                line_of_sight: config.line_of_sight,
            },
            hops: config.hops,
            share_positions: config.share_positions,
            maps: OwnMaps::new(robots, width, cells),
            records: Records::new(robots),
            links: Links::default(),
            links_per_step: Vec::new(),
            contact_steps: vec![0; robots],
            working_steps: vec![0; robots],
            goal: Vec::new(),
            missing: vec![0; robots],
            all_know: None,
            union: Vec::new(),
            before: None,
        }
    }

    /// Returns how robots share: over a component of the links, or over direct links only.
    pub fn hops(&self) -> Hops {
        self.hops
    }

    /// Records that robot `r` sensed cell `c`.
    #[inline]
    pub fn sensed(&mut self, r: usize, c: usize) {
        if self.maps.learn(r, c)
            && self
                .goal
                .get(c / 64)
                .is_some_and(|w| w >> (c % 64) & 1 == 1)
        {
            self.missing[r] -= 1;
        }
    }

    /// Links the working robots where they stand, without exchanging anything (after failures).
    pub fn relink(&mut self, truth: &Grid<Terrain>, positions: &[usize], working: &[bool]) {
        self.links.compute(truth, positions, working, self.rule);
    }

    /// SPEC 11's exchange at `step` (0 at the start): links, then maps and records shared among the
    /// robots that share, then, with global positions, every working robot's cell to everyone.
    pub fn exchange(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        working: &[bool],
        step: u64,
    ) {
        self.relink(truth, positions, working);
        let n = positions.len();
        for i in (0..n).filter(|&i| working[i]) {
            self.records.hear(i, i, positions[i], step);
        }
        let Network {
            maps,
            goal,
            missing,
            union,
            links,
            records,
            before,
            hops,
            ..
        } = &mut *self;
        let mut gained = |r: usize, k: usize, bits: u64| {
            missing[r] -= (bits & goal[k]).count_ones() as usize;
        };
        match hops {
            Hops::Multi => {
                for group in links.groups().iter().filter(|g| g.len() > 1) {
                    maps.share(group, union, &mut gained);
                    records.share(group);
                }
            }
            Hops::One => {
                let before = before.get_or_insert_with(|| maps.clone());
                before.clone_from(maps);
                for (i, near) in links.neighbours.iter().enumerate() {
                    if !near.is_empty() {
                        let bounds = before.union_of(near.iter().copied(), union);
                        maps.add(i, union, bounds, &mut gained);
                    }
                }
                records.share_with_neighbours(&links.neighbours);
            }
        }
        if self.share_positions == SharePositions::Global {
            for o in (0..n).filter(|&o| working[o]) {
                for (k, &cell) in positions.iter().enumerate() {
                    if working[k] || self.records.get(o, k).heard != Heard::Never {
                        self.records.hear(o, k, cell, step);
                    }
                }
            }
        }
        if step > 0 {
            self.links_per_step.push(self.links.pairs.len() as u32);
            for i in (0..n).filter(|&i| working[i]) {
                self.working_steps[i] += 1;
                self.contact_steps[i] += self.links.in_contact(i) as u64;
            }
        }
        self.note_all_know(working, step);
    }

    /// Tells the robots that share with robot `f` (its component, or its direct links with one hop, as
    /// of the last links) that it failed at `step` on `cell`.
    pub fn detect_failure(&mut self, f: usize, cell: usize, step: u64) {
        let sharers: Vec<usize> = match self.hops {
            Hops::Multi => {
                let c = self.links.component.get(f).copied().flatten();
                (0..self.links.component.len())
                    .filter(|&i| i != f && c.is_some() && self.links.component[i] == c)
                    .collect()
            }
            Hops::One => self.links.neighbours.get(f).cloned().unwrap_or_default(),
        };
        for m in sharers {
            self.records.set(
                m,
                f,
                Record {
                    cell,
                    step,
                    heard: Heard::Failed,
                },
            );
        }
    }

    /// Takes `goal` as R and B: each robot's count of goal cells its map lacks is recounted.
    pub fn set_goal(&mut self, goal: &Goal, cells: usize, working: &[bool], step: u64) {
        self.goal = bit_set(cells, |c| goal.contains(c));
        let total = goal.total();
        for (r, m) in self.missing.iter_mut().enumerate() {
            *m = total - self.maps.count_in(r, &self.goal);
        }
        self.note_all_know(working, step);
    }

    /// Writes into `known` the union of the working robots' maps.
    pub fn union_known(
        &mut self,
        truth: &Grid<Terrain>,
        working: &[bool],
        known: &mut Grid<Knowledge>,
    ) {
        let robots = (0..working.len()).filter(|&r| working[r]);
        self.maps.union_of(robots, &mut self.union);
        let (out, t) = (known.cells_mut(), truth.cells());
        for (c, k) in out.iter_mut().enumerate() {
            *k = if self.union[c / 64] >> (c % 64) & 1 == 1 {
                Knowledge::sensed(t[c])
            } else {
                Knowledge::Unknown
            };
        }
    }

    /// Returns robot `r`'s share of R and B (its map's goal cells over `total`).
    pub fn goal_share(&self, r: usize, total: usize) -> f64 {
        if total == 0 {
            1.0
        } else {
            (total - self.missing[r]) as f64 / total as f64
        }
    }

    fn note_all_know(&mut self, working: &[bool], step: u64) {
        let all = (0..working.len()).all(|r| !working[r] || self.missing[r] == 0);
        if self.all_know.is_none() && all && working.contains(&true) {
            self.all_know = Some(step);
        }
    }
}
