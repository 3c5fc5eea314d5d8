//! Communication and own maps (SPEC 11): with a finite `comm_range` every robot keeps its own map and its
//! own records of the others, and robots share them only over links.
//!
//! [`Network`] is that state, part of the [`World`](crate::World): the own maps ([`OwnMaps`], one bit a
//! cell a node), the records ([`Records`]), the links of the last exchange ([`Links`]), and the counts
//! the report gives. The nodes are the robots, robot 0 first, then the base station when there is one:
//! it links, relays and keeps a map as a robot does, and does nothing else. The shared map of the world
//! is the union of the working robots' maps: what the swarm as a whole knows, and what SPEC 8's end is
//! judged on.

mod links;
mod maps;
mod narrow;
mod records;

pub use links::{LinkRule, Links};
pub use maps::{bit_set, Bounds, OwnMaps};
pub use narrow::Bandwidth;
pub use records::{Heard, Record, Records};

use crate::config::{Cells, CommConfig, Hops, Limit, SharePositions};
use crate::goal::Goal;
use crate::sensor::{Heading, TeamSensors};
use crate::streams::{rng_for, Stream};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Grid, Knowledge, Terrain};

/// Copies `maps` into `before` (kept between exchanges, so its buffers are reused) and returns it.
fn snapshot<'a>(before: &'a mut Option<OwnMaps>, maps: &OwnMaps) -> &'a OwnMaps {
    let kept = before.get_or_insert_with(|| maps.clone());
    kept.clone_from(maps);
    kept
}

/// The robots' own maps and records, the links between them, and what the report counts of them.
#[derive(Clone, Debug)]
pub struct Network {
    rule: LinkRule,
    hops: Hops,
    share_positions: SharePositions,
    record_ttl: Limit,
    /// A link's chance to fail in a step, and the stream that decides.
    loss: Option<(f64, ChaCha8Rng)>,
    /// With a finite `comm_bandwidth`: what each link carries.
    bandwidth: Option<Bandwidth>,
    /// The robots in the team (the base, if any, is node `robots`).
    robots: usize,
    /// The base station's cell.
    base: Option<usize>,
    /// Each node's known cells.
    pub maps: OwnMaps,
    /// Each node's records of the others.
    pub records: Records,
    /// The links of the last exchange (or of the moment after the last failures), among the nodes.
    pub links: Links,
    /// The number of links at each step's exchange, step 1 first.
    pub links_per_step: Vec<u32>,
    /// The steps in which each robot was working and linked to another node.
    pub contact_steps: Vec<u64>,
    /// The steps each robot was working.
    pub working_steps: Vec<u64>,
    /// The cells that reached a node over the links (each cell once per node that gained it).
    pub cells_sent: u64,
    /// The ages (steps since heard of) summed over the records the robots planned with, and their
    /// number.
    pub record_ages: (u64, u64),
    /// The goal cells (R and B) as a bit set, and how many there are.
    goal: Vec<u64>,
    goal_total: usize,
    /// The goal cells each node's map does not hold.
    pub missing: Vec<usize>,
    /// The first step (0 for the start) at which every working robot's map held all of R and B.
    pub all_know: Option<u64>,
    /// The first steps at which the base's map held 90% and all of R and B.
    pub base_knows: [Option<u64>; 2],
    /// The step from which each robot has waited on robots it does not share with, while it does.
    waiting_since: Vec<Option<u64>>,
    /// The step the cells sensed from now on are learnt at (the next exchange's).
    now: u64,
    nodes_at: Vec<usize>,
    nodes_working: Vec<bool>,
    union: Vec<u64>,
    before: Option<OwnMaps>,
}

impl Network {
    /// Returns the network of a team of `robots` on a map of `cells` cells, under `config`, with a base
    /// station on cell `base` if given, before anyone has sensed (the base knows its own cell).
    pub fn new(
        config: &CommConfig<Cells>,
        seed: u64,
        robots: usize,
        base: Option<usize>,
        width: usize,
        cells: usize,
    ) -> Self {
        let nodes = robots + usize::from(base.is_some());
        let mut net = Network {
            rule: LinkRule {
                range: config.range.0,
                line_of_sight: config.line_of_sight,
            },
            hops: config.hops,
            share_positions: config.share_positions,
            record_ttl: config.record_ttl,
            loss: (config.loss > 0.0).then(|| (config.loss, rng_for(seed, Stream::LinkLoss))),
            bandwidth: config
                .bandwidth
                .finite()
                .map(|b| Bandwidth::new(b, nodes, width, cells)),
            robots,
            base,
            maps: OwnMaps::new(nodes, width, cells),
            records: Records::new(nodes),
            links: Links::default(),
            links_per_step: Vec::new(),
            contact_steps: vec![0; robots],
            working_steps: vec![0; robots],
            cells_sent: 0,
            record_ages: (0, 0),
            goal: Vec::new(),
            goal_total: 0,
            missing: vec![0; nodes],
            all_know: None,
            base_knows: [None; 2],
            waiting_since: vec![None; robots],
            now: 0,
            nodes_at: Vec::new(),
            nodes_working: Vec::new(),
            union: Vec::new(),
            before: None,
        };
        if let Some(b) = base {
            net.sensed(robots, b);
        }
        net
    }

    /// Returns how robots share: over a component of the links, or over direct links only.
    pub fn hops(&self) -> Hops {
        self.hops
    }

    /// Returns true when the robots of a component of the links hold one map after each exchange
    /// (relaying, links of unlimited bandwidth), so that they plan as one.
    pub fn component_shares_map(&self) -> bool {
        self.hops == Hops::Multi && self.bandwidth.is_none()
    }

    /// Returns how long a record of a robot stands for it in planning.
    pub fn record_ttl(&self) -> Limit {
        self.record_ttl
    }

    /// Returns the base station's node and cell, when there is one.
    pub fn base(&self) -> Option<(usize, usize)> {
        self.base.map(|cell| (self.robots, cell))
    }

    /// Returns true when the base station's map holds all of R and B.
    pub fn base_knows_all(&self) -> bool {
        self.base.is_some() && self.missing[self.robots] == 0
    }

    /// Records that robot `r` sensed cell `c`.
    #[inline]
    pub fn sensed(&mut self, r: usize, c: usize) {
        if self.maps.learn(r, c) {
            if let Some(bw) = &mut self.bandwidth {
                bw.learnt(r, c, self.now);
            }
            if self
                .goal
                .get(c / 64)
                .is_some_and(|w| w >> (c % 64) & 1 == 1)
            {
                self.missing[r] -= 1;
            }
        }
    }

    /// Drops the links of robots that failed since the last exchange, exchanging nothing.
    pub fn relink(&mut self, working: &[bool]) {
        self.set_nodes_working(working);
        self.links.retain_working(&self.nodes_working);
    }

    /// Sets which nodes work: the robots as `working` says, and the base, which always does.
    fn set_nodes_working(&mut self, working: &[bool]) {
        self.nodes_working.clear();
        self.nodes_working.extend_from_slice(working);
        if self.base.is_some() {
            self.nodes_working.push(true);
        }
    }

    /// Returns the step from which robot `r` has waited on robots it does not share with, if it does.
    pub fn waiting_since(&self, r: usize) -> Option<u64> {
        self.waiting_since[r]
    }

    /// Notes, after planning at `step`, whether robot `r` now waits on robots it does not share with.
    pub fn note_wait(&mut self, r: usize, waits: bool, step: u64) {
        let since = &mut self.waiting_since[r];
        *since = if waits { since.or(Some(step)) } else { None };
    }

    /// Notes the ages of the records a group planned with: their sum and number.
    pub fn note_record_ages(&mut self, sum: u64, count: u64) {
        self.record_ages.0 += sum;
        self.record_ages.1 += count;
    }

    /// SPEC 11's exchange at `step` (0 at the start): links (each surviving its loss draw); each robot
    /// sees the robots in its sensor's view (`sensor`); maps shared among the nodes that share (merged
    /// over a component, or carried over each link by its bandwidth) and records likewise; then, with
    /// global positions, every working robot's cell to everyone.
    pub fn exchange(
        &mut self,
        truth: &Grid<Terrain>,
        sensors: &TeamSensors,
        positions: &[usize],
        headings: &[Heading],
        working: &[bool],
        step: u64,
    ) {
        let n = positions.len();
        self.nodes_at.clear();
        self.nodes_at.extend_from_slice(positions);
        self.nodes_at.extend(self.base);
        self.set_nodes_working(working);
        let loss = &mut self.loss;
        let holds = || {
            loss.as_mut()
                .is_none_or(|(p, rng)| rng.random::<f64>() >= *p)
        };
        self.links
            .compute(truth, &self.nodes_at, &self.nodes_working, self.rule, holds);
        for i in (0..self.nodes_at.len()).filter(|&i| self.nodes_working[i]) {
            self.records.hear(i, i, self.nodes_at[i], step);
        }
        self.sight(truth, sensors, positions, headings, working, step);
        let Network {
            maps,
            goal,
            missing,
            union,
            links,
            records,
            before,
            hops,
            bandwidth,
            cells_sent,
            nodes_at,
            ..
        } = &mut *self;
        let mut gained = |r: usize, k: usize, bits: u64| {
            missing[r] -= (bits & goal[k]).count_ones() as usize;
            *cells_sent += u64::from(bits.count_ones());
        };
        // A component that relays over links of unlimited bandwidth merges at once; otherwise each
        // node takes from its links what they knew before this exchange.
        let groups = match hops {
            Hops::Multi => links.groups(),
            Hops::One => Vec::new(),
        };
        match bandwidth {
            None if *hops == Hops::Multi => {
                for group in groups.iter().filter(|g| g.len() > 1) {
                    maps.share(group, union, &mut gained);
                }
            }
            None => {
                let before = snapshot(before, maps);
                for (i, near) in links.neighbours.iter().enumerate() {
                    if !near.is_empty() {
                        let bounds = before.union_of(near.iter().copied(), union);
                        maps.add(i, union, bounds, &mut gained);
                    }
                }
            }
            Some(bw) => {
                let before = snapshot(before, maps);
                bw.carry(&links.pairs, before, nodes_at, maps, step, &mut gained);
            }
        }
        match hops {
            Hops::Multi => {
                for group in groups.iter().filter(|g| g.len() > 1) {
                    records.share(group);
                }
            }
            Hops::One => records.share_with_neighbours(&links.neighbours),
        }
        if self.share_positions == SharePositions::Global {
            for o in (0..self.nodes_at.len()).filter(|&o| self.nodes_working[o]) {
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
        self.now = step + 1;
    }

    /// SPEC 11's sight: each working robot knows the cell of every robot its sensor would sense there.
    fn sight(
        &mut self,
        truth: &Grid<Terrain>,
        sensors: &TeamSensors,
        positions: &[usize],
        headings: &[Heading],
        working: &[bool],
        step: u64,
    ) {
        for i in (0..positions.len()).filter(|&i| working[i]) {
            for (k, &cell) in positions.iter().enumerate() {
                if k != i
                    && sensors
                        .robot(i)
                        .sees(truth, positions[i], headings[i], cell)
                {
                    self.records.hear(i, k, cell, step);
                }
            }
        }
    }

    /// Tells the nodes that share with robot `f` (its component, or its direct links with one hop, as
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

    /// Takes `goal` as R and B: each node's count of goal cells its map lacks is recounted.
    pub fn set_goal(&mut self, goal: &Goal, cells: usize, working: &[bool], step: u64) {
        self.goal = bit_set(cells, |c| goal.contains(c));
        self.goal_total = goal.total();
        for (r, m) in self.missing.iter_mut().enumerate() {
            *m = self.goal_total - self.maps.count_in(r, &self.goal);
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

    /// Returns node `r`'s share of R and B (its map's goal cells over `total`).
    pub fn goal_share(&self, r: usize, total: usize) -> f64 {
        if total == 0 {
            1.0
        } else {
            (total - self.missing[r]) as f64 / total as f64
        }
    }

    /// Returns the mean age of the records the robots planned with (0 when none).
    pub fn mean_record_age(&self) -> f64 {
        match self.record_ages {
            (_, 0) => 0.0,
            (sum, count) => sum as f64 / count as f64,
        }
    }

    fn note_all_know(&mut self, working: &[bool], step: u64) {
        let all = (0..working.len()).all(|r| !working[r] || self.missing[r] == 0);
        if self.all_know.is_none() && all && working.contains(&true) {
            self.all_know = Some(step);
        }
        if self.base.is_some() {
            let known = self.goal_total - self.missing[self.robots];
            for (k, share) in [(0, 9), (1, 10)] {
                if self.base_knows[k].is_none() && known * 10 >= self.goal_total * share {
                    self.base_knows[k] = Some(step);
                }
            }
        }
    }
}
