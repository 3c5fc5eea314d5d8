//! Stage 1 when the robots do not all plan from one shared map: with own maps (SPEC 11) each group of
//! robots that share plans from its map and its records of the others; with failures (SPEC 12) the
//! failed robots stay, and the others plan without them (detected: their cells known obstacles) or
//! with them (undetected: still robots, in the Others-Map).
//!
//! A group is a component of the links with relaying (`comm_hops = "multi"`): its robots hold one map
//! and one set of records after the exchange, so it plans once. With `comm_hops = 1` each robot plans
//! with the robots it hears directly, from its own map, and keeps its own plan.

use crate::comm::{Heard, Network};
use crate::config::Hops;
use crate::strategy::{Plan, Strategy, TeamView};
use crate::world::World;
use rand::RngCore;
use swarmex_grid::{Corners, Grid, Knowledge};

/// The scratch of planning by groups: one group's map, robots and plans at a time.
#[derive(Default)]
pub(crate) struct GroupPlanner {
    known: Option<Grid<Knowledge>>,
    positions: Vec<usize>,
    ids: Vec<usize>,
    plans: Vec<Plan>,
    team: Vec<usize>,
    in_team: Vec<bool>,
    taken: Vec<bool>,
}

impl GroupPlanner {
    /// Writes every robot's plan into `plans`: failed robots stay, the others plan by groups.
    pub fn plan(
        &mut self,
        world: &World,
        detection: bool,
        corners: Corners,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        plans: &mut [Plan],
    ) {
        let n = world.positions.len();
        let working: Vec<bool> = world.robots.iter().map(|r| r.failed.is_none()).collect();
        for (plan, _) in plans.iter_mut().zip(&working).filter(|(_, &w)| !w) {
            plan.stay(false);
        }
        self.in_team.resize(n, false);
        self.taken.resize(world.truth.len(), false);
        let Some(net) = &world.comm else {
            // One shared map: the working robots plan together.
            self.team.clear();
            self.team.extend((0..n).filter(|&i| working[i]));
            let known = self.known.get_or_insert_with(|| world.known.clone());
            known.clone_from(&world.known);
            self.gather(world, None, detection);
            self.run(strategy, rng, corners, plans, None);
            return;
        };
        match net.hops() {
            Hops::Multi => {
                for group in net.links.groups() {
                    self.team.clone_from(&group);
                    self.own_map(world, net, group[0]);
                    self.gather(world, Some((net, group[0])), detection);
                    self.run(strategy, rng, corners, plans, None);
                }
            }
            Hops::One => {
                for i in (0..n).filter(|&i| working[i]) {
                    self.team.clear();
                    self.team.push(i);
                    self.team.extend(&net.links.neighbours[i]);
                    self.team.sort_unstable();
                    self.own_map(world, net, i);
                    self.gather(world, Some((net, i)), detection);
                    self.run(strategy, rng, corners, plans, Some(i));
                }
            }
        }
    }

    /// Makes the group's map robot `observer`'s own map.
    fn own_map(&mut self, world: &World, net: &Network, observer: usize) {
        let known = self
            .known
            .get_or_insert_with(|| world.truth.same_size(Knowledge::Unknown));
        net.maps.expand(observer, &world.truth, known);
    }

    /// Lists the group's robots (the team, then the others it knows of) and marks the failed robots it
    /// knows of as obstacles on its map. `records` is `None` under the shared map (everyone knows every
    /// cell; a failure is known to all with detection, to none without).
    fn gather(&mut self, world: &World, records: Option<(&Network, usize)>, detection: bool) {
        let known = self.known.as_mut().expect("the group's map is made first");
        self.positions.clear();
        self.ids.clear();
        for &i in &self.team {
            self.in_team[i] = true;
            self.taken[world.positions[i]] = true;
            self.positions.push(world.positions[i]);
            self.ids.push(i);
        }
        for k in 0..world.positions.len() {
            if self.in_team[k] {
                continue;
            }
            let (cell, heard) = match records {
                Some((net, observer)) => {
                    let r = net.records.get(observer, k);
                    (r.cell, r.heard)
                }
                None if world.robots[k].failed.is_some() && detection => {
                    (world.positions[k], Heard::Failed)
                }
                None => (world.positions[k], Heard::Working),
            };
            if heard == Heard::Never || self.taken[cell] {
                continue;
            }
            self.taken[cell] = true;
            if heard == Heard::Failed {
                known[cell] = Knowledge::Obstacle;
            } else {
                // A robot stands there, so the cell is free.
                known[cell] = Knowledge::Free;
                self.positions.push(cell);
                self.ids.push(k);
            }
        }
        for &i in &self.team {
            self.in_team[i] = false;
        }
        for c in world.positions.iter().copied() {
            self.taken[c] = false;
        }
        if let Some((net, observer)) = records {
            for k in 0..world.positions.len() {
                let r = net.records.get(observer, k);
                if r.heard != Heard::Never {
                    self.taken[r.cell] = false;
                }
            }
        }
    }

    /// Plans the gathered group and moves its plans into `plans` (only robot `keep`'s, when given).
    fn run(
        &mut self,
        strategy: &mut dyn Strategy,
        rng: &mut dyn RngCore,
        corners: Corners,
        plans: &mut [Plan],
        keep: Option<usize>,
    ) {
        let team = self.team.len();
        if team == 0 {
            return;
        }
        if self.plans.len() < team {
            self.plans.resize_with(team, Plan::default);
        }
        let view = TeamView {
            known: self.known.as_ref().expect("the group's map is made first"),
            positions: &self.positions,
            ids: &self.ids,
            corners,
        };
        strategy.plan(&view, rng, &mut self.plans[..team]);
        for (k, &id) in self.team.iter().enumerate() {
            if keep.is_none_or(|i| i == id) {
                std::mem::swap(&mut plans[id], &mut self.plans[k]);
            }
        }
    }
}
