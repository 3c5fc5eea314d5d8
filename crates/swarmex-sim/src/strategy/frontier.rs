//! What the frontier strategies share: frontier cells and their clusters, and one Self-Map per robot.
//!
//! A frontier cell is a known free cell with an unknown 4-neighbour (Yamauchi 1998). Frontier cells are
//! grouped into 8-connected clusters; clusters smaller than `min_frontier_size` are ignored. Each
//! robot's distances come from the same DT kernel as Tang-Jarvis's Self-Map: from the robot, with every
//! other robot's cell blocked, unknown cells passable. The sweeps go only as far as the frontier needs:
//! to the nearest frontier cell (`nearest_until`), or until every frontier cell is settled
//! (`compute_covering`), never over the unknown space beyond.

use super::{robot_mask, team_mask, Plan, SpaceMasks, TeamView};
use swarmex_dt::{path_down, Dist, DistanceTransform, Field, Mask, Node};
use swarmex_grid::{Grid, Knowledge};

/// Whether cell `c` of `known` is a frontier cell: known free, with an unknown 4-neighbour.
pub fn frontier_cell(known: &Grid<Knowledge>, c: usize) -> bool {
    let (x, y) = (c % known.width(), c / known.width());
    known[c] == Knowledge::Free
        && [(0, -1), (-1, 0), (1, 0), (0, 1)].iter().any(|&(dx, dy)| {
            known
                .checked_index(x as isize + dx, y as isize + dy)
                .is_some_and(|n| known[n].is_unknown())
        })
}

/// The frontier of a shared map: its cells (ascending) and their clusters.
#[derive(Default)]
pub(crate) struct Frontier {
    /// Frontier cells in clusters of at least the minimum size, ascending.
    pub cells: Vec<usize>,
    /// The cluster of each of `cells`, numbered from 0 in order of each cluster's smallest cell.
    pub cluster: Vec<usize>,
    /// The number of clusters kept.
    pub clusters: usize,
    /// Whether each cell is one of `cells`.
    pub member: Vec<bool>,
    /// The map and minimum size of the last `find`, to skip the work when neither changed.
    last: Option<(Grid<Knowledge>, usize)>,
    is_frontier: Vec<bool>,
    label: Vec<usize>,
    stack: Vec<usize>,
    members: Vec<usize>,
}

impl Frontier {
    /// Finds the frontier of `known`, keeping clusters of at least `min_size` cells, and returns true.
    /// When the map is the one of the last call (a team that learns nothing new), the last answer stands
    /// and it returns false.
    pub fn find(&mut self, known: &Grid<Knowledge>, min_size: usize) -> bool {
        if self
            .last
            .as_ref()
            .is_some_and(|(map, size)| *size == min_size && map == known)
        {
            return false;
        }
        self.last = Some((known.clone(), min_size));
        let (w, h) = (known.width(), known.height());
        self.is_frontier.clear();
        self.is_frontier
            .extend((0..known.len()).map(|c| frontier_cell(known, c)));
        self.label.clear();
        self.label.resize(known.len(), usize::MAX);
        self.cells.clear();
        self.cluster.clear();
        self.clusters = 0;
        let mut found: Vec<(usize, usize)> = Vec::new();
        for start in 0..known.len() {
            if !self.is_frontier[start] || self.label[start] != usize::MAX {
                continue;
            }
            // Flood the 8-connected cluster of `start`.
            self.members.clear();
            self.stack.push(start);
            self.label[start] = 0;
            while let Some(c) = self.stack.pop() {
                self.members.push(c);
                let (x, y) = (c % w, c / w);
                for dy in -1isize..=1 {
                    for dx in -1isize..=1 {
                        let (nx, ny) = (x as isize + dx, y as isize + dy);
                        if nx < 0 || ny < 0 || nx >= w as isize || ny >= h as isize {
                            continue;
                        }
                        let n = ny as usize * w + nx as usize;
                        if self.is_frontier[n] && self.label[n] == usize::MAX {
                            self.label[n] = 0;
                            self.stack.push(n);
                        }
                    }
                }
            }
            if self.members.len() >= min_size.max(1) {
                found.extend(self.members.iter().map(|&c| (c, self.clusters)));
                self.clusters += 1;
            }
        }
        found.sort_unstable();
        self.member.clear();
        self.member.resize(known.len(), false);
        for (c, k) in found {
            self.cells.push(c);
            self.cluster.push(k);
            self.member[c] = true;
        }
        true
    }
}

/// One Self-Map per robot over a shared map, and the paths down them.
#[derive(Default)]
pub(crate) struct Fields {
    /// The shared map as a mask, every robot's cell blocked.
    pub mask: Mask,
    /// Each robot's node.
    pub robots: Vec<Node>,
    /// Robot i's Self-Map (with [`Fields::one_at_a_time`], the last robot's swept, in slot 0).
    pub maps: Vec<Field>,
    /// Whether only the last robot swept keeps its Self-Map, for users that head each robot for its
    /// target before sweeping the next: one field the size of the map instead of one a robot.
    one_at_a_time: bool,
    /// With robots on different configuration spaces (SPEC 13's footprints), each robot's own mask,
    /// which its Self-Map and paths take.
    spaces: Option<SpaceMasks>,
    dt: DistanceTransform,
    found: Vec<Node>,
}

impl Fields {
    /// Returns fields that keep only the last robot's Self-Map ([`Fields::nearest_until`] then
    /// [`Fields::head_for`] for one robot at a time).
    pub fn one_at_a_time() -> Self {
        Fields {
            one_at_a_time: true,
            ..Fields::default()
        }
    }

    /// The slot of robot i's Self-Map in `maps`.
    fn slot(&self, i: usize) -> usize {
        if self.one_at_a_time {
            0
        } else {
            i
        }
    }

    /// Builds the mask of a view (every robot's cell blocked) without any Self-Map, for strategies that
    /// run their own sweeps on it.
    pub fn mask_only(&mut self, view: &TeamView<'_>) {
        team_mask(view, &mut self.mask, &mut self.robots);
        match view.own_spaces() {
            Some(closed) => self
                .spaces
                .get_or_insert_with(SpaceMasks::default)
                .build(view, closed),
            None => self.spaces = None,
        }
    }

    /// Robot i's mask: the view's, or its own space's.
    fn mask_of(&self, i: usize) -> &Mask {
        robot_mask(self.spaces.as_ref(), &self.mask, i)
    }

    /// Builds the mask of a view and every robot's Self-Map, each exact on the frontier cells of
    /// `frontier` and on every cell nearer than the farthest of them (enough to rank them and head for
    /// any): each sweep stops once it has settled them all, instead of covering the map.
    pub fn compute_covering(&mut self, view: &TeamView<'_>, frontier: &Frontier) {
        self.mask_only(view);
        let n = self.robots.len();
        self.maps.resize_with(n.max(self.maps.len()), Field::new);
        let member = &frontier.member;
        for i in 0..n {
            let mask = robot_mask(self.spaces.as_ref(), &self.mask, i);
            self.dt.run_covering(
                mask,
                &[self.robots[i]],
                &mut self.maps[i],
                |node| member[mask.cell(node)],
                frontier.cells.len(),
            );
        }
    }

    /// Returns robot i's nearest cell among those `target` accepts, other than its own, smallest index
    /// on a tie; its Self-Map is then exact up to that distance, enough to head for
    /// it. The sweep stops at the first such cells it settles, instead of covering the map. Needs
    /// [`Fields::mask_only`] first.
    pub fn nearest_until(&mut self, i: usize, target: impl Fn(usize) -> bool) -> Option<usize> {
        let slot = self.slot(i);
        if self.maps.len() <= slot {
            self.maps.resize_with(slot + 1, Field::new);
        }
        let from = self.robots[i];
        let mask = robot_mask(self.spaces.as_ref(), &self.mask, i);
        let stop = |node: Node| node != from && target(mask.cell(node));
        self.dt
            .run_until(mask, &[from], &mut self.maps[slot], stop, &mut self.found);
        self.found.iter().map(|&node| mask.cell(node)).min()
    }

    /// Returns robot i's distance to cell `c`.
    pub fn dist(&self, i: usize, c: usize) -> Dist {
        self.maps[self.slot(i)].at(self.mask_of(i), c)
    }

    /// Makes `plan` robot i's shortest path to cell `goal` on its Self-Map.
    pub fn head_for(&mut self, i: usize, goal: usize, plan: &mut Plan) {
        let (mask, map) = (self.mask_of(i), &self.maps[self.slot(i)]);
        let (from, to) = (self.robots[i], mask.node(goal));
        path_down(mask, |node| map[node], from, to, &mut plan.path);
        plan.target = Some(goal);
        plan.fallback = false;
    }
}

/// Returns robot i's nearest reachable cell among `cells` (distance > 0), smallest index on a tie.
pub(crate) fn nearest(fields: &Fields, i: usize, cells: &[usize]) -> Option<usize> {
    cells
        .iter()
        .map(|&c| (fields.dist(i, c), c))
        .filter(|(d, _)| d.is_reachable() && *d > Dist::ZERO)
        .min()
        .map(|(_, c)| c)
}
