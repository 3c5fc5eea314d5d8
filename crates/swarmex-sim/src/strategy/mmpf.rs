//! `mmpf`: the multi-robot potential field of Explore-Bench (Xu et al., "Explore-Bench: Data Sets,
//! Metrics and Evaluations for Frontier-based and Deep-reinforcement-learning-based Autonomous
//! Exploration", ICRA 2022; efc-robot/Explore-Bench, `GridEnv.py`, `get_goal_for_mmpf` and
//! `step_for_mmpf`).
//!
//! Rule, for each robot, every step:
//! 1. Find the frontier clusters of the map with their sizes and centres (see the `ebench` module).
//! 2. Each cluster `k` pulls on every known free cell `c` it reaches by a breadth-first path over known
//!    free cells (4 neighbours, from its centre): the potential of `c` is
//!    `-sum_k attract x size_k / d_k(c)` over the clusters that reach it (0 where none does).
//! 3. A descent from the robot's cell looks at its four neighbours in Explore-Bench's order (up, left,
//!    down, right) and steps to the one of least potential, the first on a tie, while that is less than
//!    the potential of the cell it stands on; a cell the descent has already passed costs
//!    `revisit_penalty` more per pass (times one plus the number of times it was stuck). It ends on a
//!    cell one step from a cluster's centre, on a cell that is not known free, when no neighbour is
//!    lower, or after `max_iterations`.
//! 4. The cell where it ends is the robot's goal, and the robot takes a shortest path there under the
//!    run's motion rule. A goal on the robot's own cell, or on a cell not known free, means it stays
//!    (Explore-Bench prints "finish exploration" or "Choose a non-free frontier" and does not move it).
//!    With `paths = "explore-bench"` the goal is the target whatever is known of it, and the run walks
//!    Explore-Bench's A* to it on the ground truth, or stays where the truth has no free cell there.
//!
//! Parameters, with Explore-Bench's values as defaults: `mmpf_cluster_distance` (3),
//! `mmpf_attract` (`K_ATTRACT`, 1), `mmpf_revisit_penalty` (5), `mmpf_max_iterations` (3000).
//!
//! Where swarmex differs, and why:
//! - As in Explore-Bench, the frontier comes from the map the robot plans from (the shared map, or
//!   its group's under own maps, SPEC 11) and the clusters' distances from the cells the robot sensed
//!   itself (Explore-Bench's per-robot `built_map`), known free. A goal the descent ends on must be
//!   known free in the map the robot plans from; Explore-Bench checks the ground truth, which a
//!   swarmex strategy never sees, and plans its A* path on the ground truth too, where swarmex plans on
//!   the known map with unknown cells passable (SPEC 4).
//! - Once the descent is stuck it stays stuck (a higher penalty only raises cells it has passed), so
//!   it ends there instead of counting its iterations up to the limit: the same goal, sooner.
//! - The descent never leaves the grid (Explore-Bench's arrays would wrap round at their edges).
//! - The robot moves by swarmex's rules (SPEC 2, 6: one cell a step, conflicts resolved, on the
//!   paths of the motion rule), where Explore-Bench's robots follow an A* path and share cells.

use super::ebench::{Clusters, FreeBfs, UP_LEFT_DOWN_RIGHT};
use super::frontier::Fields;
use super::{Needs, Plan, Strategy, StrategyInfo, TeamView};
use crate::config::{MmpfConfig, PathRule};
use rand::RngCore;
use swarmex_grid::{Grid, Knowledge};

/// The potential at or above which Explore-Bench's descent starts and takes no neighbour.
const START_POTENTIAL: f64 = 10000.0;

/// Explore-Bench's multi-robot potential field.
pub struct Mmpf {
    params: MmpfConfig,
    clusters: Clusters,
    /// The map the clusters were found on with where it lies in the grid, and how many times they
    /// have been found (from 1).
    clustered: Option<(Grid<Knowledge>, (usize, usize))>,
    generation: u64,
    bfs: FreeBfs,
    /// The field of the map's free cells (views without own sensing), then one per robot number: a
    /// field stays while the clusters and the cells it was measured on stay.
    cache: Vec<CachedField>,
    free: Vec<bool>,
    descent: Descent,
    fields: Fields,
    /// With `paths = "explore-bench"`: every goal off the robot's cell is its target, for the run's
    /// A* on the ground truth to walk to or refuse (as Explore-Bench's `step_for_mmpf` does), with no
    /// path of its own.
    goals_as_targets: bool,
}

/// A potential field with the free cells and the clusters (their generation) it was measured on.
#[derive(Default)]
struct CachedField {
    free: Vec<bool>,
    generation: u64,
    field: PotentialField,
}

/// The most cells (robots x map cells) for which `mmpf` keeps one field a robot between plans; beyond,
/// it measures each robot's field anew every plan.
const CACHED_CELLS: usize = 1 << 24;

/// The clusters' pull on every cell, and which cells lie one step from a centre.
#[derive(Default)]
struct PotentialField {
    /// By cell: the sum of the clusters' pulls (negative), 0 where no cluster reaches.
    potential: Vec<f64>,
    /// By cell: one breadth-first step from some cluster's centre.
    next_to_centre: Vec<bool>,
}

/// One robot's descent: the cells it passed, with a count per cell.
#[derive(Default)]
struct Descent {
    path: Vec<usize>,
    passes: Vec<u32>,
}

impl Mmpf {
    /// Returns the strategy with the given parameters.
    pub fn new(params: MmpfConfig) -> Self {
        Mmpf {
            params,
            clusters: Clusters::default(),
            clustered: None,
            generation: 0,
            bfs: FreeBfs::default(),
            cache: Vec::new(),
            free: Vec::new(),
            descent: Descent::default(),
            fields: Fields::default(),
            goals_as_targets: false,
        }
    }

    /// Finds the clusters of `known` unless they are those of the last plan's map.
    fn find_clusters(&mut self, known: &Grid<Knowledge>, origin: (usize, usize)) {
        if self
            .clustered
            .as_ref()
            .is_none_or(|(map, at)| map != known || *at != origin)
        {
            self.clusters
                .find(known, origin, self.params.cluster_distance);
            self.clustered = Some((known.clone(), origin));
            self.generation += 1;
        }
    }

    /// Makes cache slot `slot` hold the field measured on the free cells in `self.free`: measured anew
    /// when the clusters or those cells changed since it was.
    fn refresh(&mut self, slot: usize, known: &Grid<Knowledge>) {
        if self.cache.len() <= slot {
            self.cache.resize_with(slot + 1, CachedField::default);
        }
        let cached = &mut self.cache[slot];
        if cached.generation != self.generation || cached.free != self.free {
            cached.generation = self.generation;
            std::mem::swap(&mut cached.free, &mut self.free);
            pull(
                &mut cached.field,
                &self.clusters,
                &mut self.bfs,
                self.params.attract,
                known,
                &cached.free,
            );
        }
    }
}

/// Fills `field` with the pull of `clusters` on `known`, their distances over the cells `free` holds.
fn pull(
    field: &mut PotentialField,
    clusters: &Clusters,
    bfs: &mut FreeBfs,
    attract: f64,
    known: &Grid<Knowledge>,
    free: &[bool],
) {
    field.potential.clear();
    field.potential.resize(known.len(), 0.0);
    field.next_to_centre.clear();
    field.next_to_centre.resize(known.len(), false);
    for cluster in &clusters.clusters {
        let pull = attract * cluster.size as f64;
        bfs.run(
            known,
            cluster.centre,
            |c| free[c],
            |c, d| {
                field.potential[c] -= pull / f64::from(d);
                if d == 1 {
                    field.next_to_centre[c] = true;
                }
            },
        );
    }
}

impl Descent {
    /// Runs the descent from `from` on `field` and returns the cell where it ends; `free` says which
    /// cells the robot's map holds free.
    fn run(
        &mut self,
        known: &Grid<Knowledge>,
        field: &PotentialField,
        params: &MmpfConfig,
        from: usize,
        free: impl Fn(usize) -> bool,
    ) -> usize {
        if self.passes.len() != known.len() {
            self.passes.clear();
            self.passes.resize(known.len(), 0);
        }
        self.path.clear();
        self.path.push(from);
        self.passes[from] += 1;
        let (mut current, mut current_potential) = (from, START_POTENTIAL);
        let gain = 1.0;
        let mut iteration = 1;
        while iteration < params.max_iterations {
            let (x, y) = known.xy(current);
            let mut best: Option<(f64, usize)> = None;
            for &(dx, dy) in &UP_LEFT_DOWN_RIGHT {
                let Some(n) = known.checked_index(x as isize + dx, y as isize + dy) else {
                    continue;
                };
                let mut p = field.potential[n];
                for _ in 0..self.passes[n] {
                    p += gain * params.revisit_penalty;
                }
                if p < best.map_or(START_POTENTIAL, |b| b.0) {
                    best = Some((p, n));
                }
            }
            match best {
                Some((p, n)) if current_potential > p => {
                    self.path.push(n);
                    self.passes[n] += 1;
                    current_potential = p;
                    current = n;
                }
                // Stuck for good: see the module doc.
                _ => break,
            }
            if !free(current) || field.next_to_centre[current] {
                break;
            }
            iteration += 1;
        }
        for &c in &self.path {
            self.passes[c] = 0;
        }
        current
    }
}

/// Explore-Bench's multi-robot potential field. It plans from the cells each robot sensed itself, and its
/// descent may step onto any cell, so it plans on the whole grid.
pub const INFO: StrategyInfo = StrategyInfo {
    name: "mmpf",
    source: "Explore-Bench (Xu et al. 2022), GridEnv.py",
    build: |c| {
        let mut mmpf = Mmpf::new(c.strategies.mmpf.clone());
        mmpf.goals_as_targets = c.motion.paths == PathRule::ExploreBench;
        Box::new(mmpf)
    },
    parameters: &[
        "mmpf_cluster_distance",
        "mmpf_attract",
        "mmpf_revisit_penalty",
        "mmpf_max_iterations",
    ],
    needs: Needs {
        own_sensing: true,
        view_margin: None,
        plans_in_part: 0,
        independent_plans: false,
    },
    explore_bench: true,
    reference: None,
};

impl Strategy for Mmpf {
    fn plan(&mut self, view: &TeamView<'_>, _rng: &mut dyn RngCore, plans: &mut [Plan]) {
        let known = view.known;
        self.find_clusters(known, view.window.origin());
        if self.clusters.clusters.is_empty() {
            for plan in plans.iter_mut() {
                plan.stay(true);
            }
            return;
        }
        self.fields.mask_only(view);
        let keep = view.positions.len().saturating_mul(known.len()) <= CACHED_CELLS;
        for (i, plan) in plans.iter_mut().enumerate() {
            let from = view.positions[i];
            // Explore-Bench measures each robot's distances on the cells it sensed itself.
            let own = view.own_sensing.map(|own| (own, view.ids[i]));
            self.free.clear();
            // A robot with a footprint measures and descends only over the cells its radius fits.
            self.free
                .extend(known.cells().iter().enumerate().map(|(c, k)| {
                    *k == Knowledge::Free
                        && own.is_none_or(|(own, id)| own.sensed(id, c))
                        && !view.closed_to(i, c)
                }));
            let slot = match own {
                Some((_, id)) if keep => id + 1,
                Some(_) => {
                    // Too many to keep: one slot, measured for each robot.
                    if let Some(c) = self.cache.first_mut() {
                        c.free.clear();
                    }
                    0
                }
                None => 0,
            };
            self.refresh(slot, known);
            let cached = &self.cache[slot];
            let goal = self
                .descent
                .run(known, &cached.field, &self.params, from, |c| cached.free[c]);
            if goal == from {
                plan.stay(false);
                continue;
            }
            if self.goals_as_targets {
                plan.aim(goal);
                continue;
            }
            if known[goal] != Knowledge::Free {
                plan.stay(true);
                continue;
            }
            match self.fields.nearest_until(i, |c| c == goal) {
                Some(_) => self.fields.head_for(i, goal, plan),
                None => plan.stay(true),
            }
        }
    }
}

/// Returns the goal Explore-Bench's MMPF gives a robot at `from` on `known` with `params`, for tests
/// that check it against goals derived by hand.
#[cfg(test)]
pub(crate) fn goal_of(known: &Grid<Knowledge>, from: usize, params: MmpfConfig) -> usize {
    let mut m = Mmpf::new(params);
    let free = |c: usize| known[c] == Knowledge::Free;
    m.find_clusters(known, (0, 0));
    m.free = (0..known.len()).map(free).collect();
    m.refresh(0, known);
    m.descent
        .run(known, &m.cache[0].field, &m.params, from, free)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::ebench::snapshot;

    /// A corridor with a frontier at each end, the expected goals worked out by hand from Explore-Bench's
    /// rule (see each test).
    fn corridor() -> Grid<Knowledge> {
        snapshot("##########\n??.......?\n##########\n")
    }

    #[test]
    fn the_descent_ends_one_step_from_the_nearer_centre() {
        // (0, 1) is no frontier cell (its only neighbour (1, 1) is unknown); (1, 1) and (9, 1) are, each
        // a cluster of one. The potential of (x, 1) is -1/(x - 1) - 1/(9 - x): from (4, 1) the left
        // neighbour (3, 1) is lowest (-1/2 - 1/6 < -1/4 - 1/4 to the right), then (2, 1) (-1 - 1/7),
        // which is one step from the centre (1, 1): the goal.
        let known = corridor();
        let goal = goal_of(&known, known.index(4, 1), MmpfConfig::default());
        assert_eq!(known.xy(goal), (2, 1));
    }

    #[test]
    fn a_larger_cluster_pulls_harder_and_ties_go_to_the_first_neighbour() {
        // A cluster of one at (0, 1), five steps from the robot at (5, 1), and one of three at
        // x = 10, rows 1 to 3 (centre (10, 2), the member nearest their mean), six steps away:
        //   (4, 1): -1/4 - 3/7 = -0.679;  (6, 1): -1/6 - 3/5 = -0.767, so right, to (6, 1), then (7, 1)
        //   (-1/7 - 3/4). From (7, 1), down (7, 2) and right (8, 1) tie at -1/8 - 3/3: down comes first
        //   in the order up, left, down, right. From (7, 2): right (8, 2), -1/9 - 3/2; from there right
        //   (9, 2), -1/10 - 3/1, one step from the centre: the goal.
        let known = snapshot("###########\n?.........?\n#######...?\n#######...?\n###########\n");
        let mut m = Mmpf::new(MmpfConfig::default());
        let free = |c: usize| known[c] == Knowledge::Free;
        m.find_clusters(&known, (0, 0));
        m.free = (0..known.len()).map(free).collect();
        m.refresh(0, &known);
        let goal = m.descent.run(
            &known,
            &m.cache[0].field,
            &m.params,
            known.index(5, 1),
            free,
        );
        let passed: Vec<(usize, usize)> = m.descent.path.iter().map(|&c| known.xy(c)).collect();
        assert_eq!(passed, [(5, 1), (6, 1), (7, 1), (7, 2), (8, 2), (9, 2)]);
        assert_eq!(known.xy(goal), (9, 2));
    }

    #[test]
    fn no_pull_means_no_move_beyond_the_first_cell() {
        // On a map with no cluster reachable over known free cells the field is flat: the descent takes
        // the first neighbour in order (potential 0 < 10000), then is stuck.
        let known = snapshot("###\n#.#\n###\n");
        let goal = goal_of(&known, known.index(1, 1), MmpfConfig::default());
        assert_eq!(
            known.xy(goal),
            (1, 0),
            "the cell above, not known free: the robot stays"
        );
    }
}
