//! Why robots stop exploring: every frontier region of a map, how far it is from each robot, whether the
//! robot's footprint can reach it, and why it is not a target; and what explore_lite's rule would pick
//! on the same map (its ternary reading, its minimum frontier size, its cost).

use serde::Serialize;
use swarmex_dt::{Dist, DistanceTransform};
use swarmex_grid::{Corners, Grid, Knowledge, Terrain};
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{
    neighbours4, neighbours8, OccupancyMap, PlanningMap, Reading, Thresholds,
};

/// What the diagnosis assumes.
#[derive(Clone, Debug)]
pub struct Assumptions {
    /// map_server's thresholds, as swarmex reads the map.
    pub thresholds: Thresholds,
    /// The robots' radius, metres.
    pub robot_radius: f64,
    /// explore_lite's `min_frontier_size`, metres (its default 0.75).
    pub min_frontier_size: f64,
    /// explore_lite's `potential_scale` (default 3.0).
    pub potential_scale: f64,
    /// explore_lite's `gain_scale` (default 1.0).
    pub gain_scale: f64,
    /// A boundary exploration keeps within (metres, global frame).
    pub boundary: Option<Vec<(f64, f64)>>,
    /// Blacklisted goals (metres): a region whose centroid lies within 5 cells of one, in x and in y,
    /// is blacklisted, as explore_lite tests it.
    pub blacklist: Vec<(f64, f64)>,
}

impl Default for Assumptions {
    fn default() -> Self {
        Assumptions {
            thresholds: Thresholds::default(),
            robot_radius: 0.0,
            min_frontier_size: 0.75,
            potential_scale: 3.0,
            gain_scale: 1.0,
            boundary: None,
            blacklist: Vec::new(),
        }
    }
}

/// Why a region is not a target.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason")]
pub enum WhyNot {
    /// Smaller than `min_frontier_size`.
    TooSmall {
        /// Its size, metres (cells x resolution, as explore_lite measures it).
        size: f64,
        /// The minimum.
        min: f64,
    },
    /// Its centroid lies outside the boundary.
    OutsideBoundary,
    /// Reached by known free cells, but not with the footprint.
    Footprint {
        /// The radius, metres.
        radius: f64,
    },
    /// Not reached by known free cells at all: only through unknown cells.
    BehindUnknown,
    /// No robot can reach it even through unknown cells: walled off from every robot.
    Enclosed,
    /// Its centroid is on the blacklist.
    Blacklisted,
}

/// One robot's view of a region.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reach {
    /// The robot.
    pub robot: String,
    /// Metres along known free cells to the region, if it can be reached so.
    pub distance: Option<f64>,
    /// Whether the robot's footprint can reach it.
    pub with_footprint: bool,
}

/// A frontier region: unknown cells with a known free 4-neighbour, 8-connected.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Region {
    /// Its number, from 0 (largest first).
    pub id: usize,
    /// Cells in it.
    pub cells: usize,
    /// Its size in metres (cells x resolution).
    pub size: f64,
    /// Its centroid, metres.
    pub centroid: [f64; 2],
    /// Each robot's reach.
    pub reach: Vec<Reach>,
    /// Why it is no robot's target (empty: it can be one).
    pub why_not: Vec<WhyNot>,
}

/// explore_lite's view of the same map for one robot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExploreLite {
    /// The robot.
    pub robot: String,
    /// Frontiers its search finds (before the size filter).
    pub found: usize,
    /// Of those, at least `min_frontier_size`.
    pub kept: usize,
    /// Its pick: the centroid of the cheapest frontier not blacklisted, and its cost.
    pub pick: Option<([f64; 2], f64)>,
    /// What it would log.
    pub says: String,
}

/// A diagnosis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Every region.
    pub regions: Vec<Region>,
    /// Why exploration would end here, or that it would go on.
    pub verdict: String,
    /// explore_lite, robot by robot.
    pub explore_lite: Vec<ExploreLite>,
    /// Cells of the map whose value is neither 0, 100 nor -1 (a probability map such as
    /// Cartographer's), which explore_lite reads as neither free nor unknown.
    pub graded_cells: usize,
}

/// Diagnoses `map` with the robots at `poses` (metres, the map's frame).
pub fn diagnose(map: &OccupancyMap, robots: &[(String, Pose2)], a: &Assumptions) -> Diagnosis {
    let res = map.placement.resolution;
    let read = PlanningMap::read(
        map,
        &Reading {
            thresholds: a.thresholds,
            downsample: 1,
            robot_radius: a.robot_radius,
        },
    );
    let known = &read.read;
    let centre = |c: usize| {
        let (x, y) = known.xy(c);
        read.placement.centre(x, y)
    };
    let cells: Vec<Option<usize>> = robots
        .iter()
        .map(|(_, p)| read.placement.cell_in(known, p.x, p.y))
        .collect();
    // Distances along known free cells, and along the footprint's free cells.
    let free: Grid<Terrain> = known.map(|k| match k {
        Knowledge::Free => Terrain::Free,
        _ => Terrain::Obstacle,
    });
    let mut dt = DistanceTransform::new();
    let field = |grid: &Grid<Terrain>, from: Option<usize>, dt: &mut DistanceTransform| {
        let mut out = Grid::new(grid.width(), grid.height(), Dist::UNREACHABLE);
        if let Some(c) = from {
            let mut g = grid.clone();
            g[c] = Terrain::Free;
            dt.compute(&g, &[c], &[], Corners::Round, &mut out);
        }
        out
    };
    let plain: Vec<Grid<Dist>> = cells.iter().map(|&c| field(&free, c, &mut dt)).collect();
    let footprint: Vec<Grid<Dist>> = cells
        .iter()
        .map(|&c| {
            let mut k = read.known.clone();
            if let Some(c) = c {
                read.clear_around(&mut k, c);
            }
            let g = k.map(|v| match v {
                Knowledge::Free => Terrain::Free,
                _ => Terrain::Obstacle,
            });
            field(&g, c, &mut dt)
        })
        .collect();
    // Unknown cells passable: what lies behind unknown cells.
    let open: Grid<Terrain> = known.map(|k| match k {
        Knowledge::Obstacle => Terrain::Obstacle,
        _ => Terrain::Free,
    });
    let through_unknown: Vec<Grid<Dist>> =
        cells.iter().map(|&c| field(&open, c, &mut dt)).collect();

    let mut regions = Vec::new();
    for members in frontier_regions(known, |k| k == Knowledge::Free) {
        let n = members.len();
        let (sx, sy) = members
            .iter()
            .map(|&c| centre(c))
            .fold((0.0, 0.0), |(ax, ay), (x, y)| (ax + x, ay + y));
        let centroid = [sx / n as f64, sy / n as f64];
        let nearest = |f: &Grid<Dist>, direct: bool| {
            members
                .iter()
                .flat_map(|&c| {
                    let own = direct.then_some(f[c]);
                    neighbours4(known, c)
                        .filter(|&m| known[m] == Knowledge::Free)
                        .map(|m| f[m])
                        .chain(own)
                })
                .filter(|d| d.is_reachable())
                .min()
                .and_then(|d| d.to_cells())
        };
        let reach: Vec<Reach> = robots
            .iter()
            .enumerate()
            .map(|(r, (ns, _))| Reach {
                robot: ns.clone(),
                distance: nearest(&plain[r], false).map(|d| d * res),
                with_footprint: nearest(&footprint[r], false).is_some(),
            })
            .collect();
        let mut why_not = Vec::new();
        let size = n as f64 * res;
        if size < a.min_frontier_size {
            why_not.push(WhyNot::TooSmall {
                size,
                min: a.min_frontier_size,
            });
        }
        if let Some(b) = &a.boundary {
            if !swarmex_ros::occupancy::inside_polygon(b, centroid[0], centroid[1]) {
                why_not.push(WhyNot::OutsideBoundary);
            }
        }
        if reach.iter().all(|r| r.distance.is_none()) {
            let behind = (0..robots.len()).any(|r| nearest(&through_unknown[r], true).is_some());
            why_not.push(if behind {
                WhyNot::BehindUnknown
            } else {
                WhyNot::Enclosed
            });
        } else if !reach.iter().any(|r| r.with_footprint) {
            why_not.push(WhyNot::Footprint {
                radius: a.robot_radius,
            });
        }
        if blacklisted(&a.blacklist, centroid, res) {
            why_not.push(WhyNot::Blacklisted);
        }
        regions.push(Region {
            id: 0,
            cells: n,
            size,
            centroid,
            reach,
            why_not,
        });
    }
    regions.sort_by(|a, b| {
        b.cells
            .cmp(&a.cells)
            .then(a.centroid[0].total_cmp(&b.centroid[0]))
            .then(a.centroid[1].total_cmp(&b.centroid[1]))
    });
    for (i, r) in regions.iter_mut().enumerate() {
        r.id = i;
    }
    let open_regions = regions.iter().filter(|r| r.why_not.is_empty()).count();
    let verdict = if regions.is_empty() {
        "exploration ends: no frontier left".to_string()
    } else if open_regions > 0 {
        format!(
            "exploration goes on: {open_regions} of {} frontier regions can be targets",
            regions.len()
        )
    } else {
        let mut counts: Vec<(String, usize)> = Vec::new();
        for r in &regions {
            let first = match &r.why_not[0] {
                WhyNot::TooSmall { .. } => "smaller than min_frontier_size",
                WhyNot::OutsideBoundary => "outside the boundary",
                WhyNot::Footprint { .. } => "out of the footprint's reach",
                WhyNot::BehindUnknown => "behind unknown cells",
                WhyNot::Enclosed => "walled off from every robot",
                WhyNot::Blacklisted => "blacklisted",
            };
            match counts.iter_mut().find(|(w, _)| w == first) {
                Some((_, n)) => *n += 1,
                None => counts.push((first.to_string(), 1)),
            }
        }
        let parts: Vec<String> = counts.iter().map(|(w, n)| format!("{n} {w}")).collect();
        format!(
            "exploration ends: {} frontier regions, none a target ({})",
            regions.len(),
            parts.join(", ")
        )
    };
    let graded_cells = map
        .data
        .iter()
        .filter(|&&v| v != 0 && v != 100 && v != -1)
        .count();
    let explore_lite = robots
        .iter()
        .map(|(ns, pose)| explore_lite(map, ns, *pose, a))
        .collect();
    Diagnosis {
        regions,
        verdict,
        explore_lite,
        graded_cells,
    }
}

/// The frontier regions of `known`: unknown cells with a 4-neighbour `free` says is free, grouped by
/// 8-connectivity, each region's cells in the order found.
fn frontier_regions(known: &Grid<Knowledge>, free: impl Fn(Knowledge) -> bool) -> Vec<Vec<usize>> {
    let is_frontier =
        |c: usize| known[c] == Knowledge::Unknown && neighbours4(known, c).any(|n| free(known[n]));
    let mut seen = vec![false; known.len()];
    let mut out = Vec::new();
    for c in 0..known.len() {
        if seen[c] || !is_frontier(c) {
            continue;
        }
        seen[c] = true;
        let mut members = vec![c];
        let mut i = 0;
        while i < members.len() {
            let m = members[i];
            i += 1;
            for n in neighbours8(known, m) {
                if !seen[n] && is_frontier(n) {
                    seen[n] = true;
                    members.push(n);
                }
            }
        }
        out.push(members);
    }
    out
}

fn blacklisted(list: &[(f64, f64)], at: [f64; 2], res: f64) -> bool {
    list.iter()
        .any(|&(x, y)| (at[0] - x).abs() < 5.0 * res && (at[1] - y).abs() < 5.0 * res)
}

/// explore_lite's frontier search and choice for one robot, as m-explore-ros2 does it: the map read
/// through its cost table (0 free, -1 unknown, every other value a cost, so only cells of exactly 0 are
/// free); a breadth-first search from the robot's cell (or the nearest free one) over 4-neighbours of
/// no higher cost; each frontier grown over 8-neighbours, its size counted from 1 and its distance the
/// straight line from the robot to its cells; frontiers under `min_frontier_size` dropped; cost
/// `potential_scale x distance x resolution - gain_scale x size x resolution`; the cheapest whose
/// centroid is not blacklisted.
pub fn explore_lite(map: &OccupancyMap, robot: &str, pose: Pose2, a: &Assumptions) -> ExploreLite {
    let res = map.placement.resolution;
    let cost = |v: i8| -> u8 {
        match v {
            0 => 0,
            -1 => 255,
            99 => 253,
            100 => 254,
            v => {
                let i = v as u8 as i64;
                (1 + (251 * (i - 1)) / 97) as u8
            }
        }
    };
    let grid: Grid<u8> = Grid::from_vec(
        map.width,
        map.height,
        map.data.iter().map(|&v| cost(v)).collect(),
    )
    .expect("a map's data is width x height");
    let (w, h) = (map.width as i64, map.height as i64);
    let (rx, ry) = map.placement.cell_of(pose.x, pose.y);
    let mut out = ExploreLite {
        robot: robot.to_string(),
        found: 0,
        kept: 0,
        pick: None,
        says: String::new(),
    };
    if rx < 0 || ry < 0 || rx >= w || ry >= h {
        out.says = "Robot out of costmap bounds, cannot search for frontiers".into();
        return out;
    }
    let pos = (ry * w + rx) as usize;
    // The nearest free cell to start from (breadth first), else the robot's own.
    let start = nearest_free(&grid, pos).unwrap_or(pos);
    let world = |c: usize| map.placement.centre(c % map.width, c / map.width);
    let (refx, refy) = world(pos);
    let is_new = |c: usize, flag: &[bool]| {
        grid[c] == 255 && !flag[c] && neighbours4(&grid, c).any(|n| grid[n] == 0)
    };
    let mut frontier_flag = vec![false; grid.len()];
    let mut visited = vec![false; grid.len()];
    visited[start] = true;
    let mut bfs = std::collections::VecDeque::from([start]);
    let mut frontiers: Vec<(f64, usize, (f64, f64))> = Vec::new();
    while let Some(idx) = bfs.pop_front() {
        for nbr in neighbours4(&grid, idx).collect::<Vec<_>>() {
            if grid[nbr] <= grid[idx] && !visited[nbr] {
                visited[nbr] = true;
                bfs.push_back(nbr);
            } else if is_new(nbr, &frontier_flag) {
                frontier_flag[nbr] = true;
                // buildNewFrontier: size from 1, centroid and distance over the cells added after it.
                let mut size = 1usize;
                let (mut cx, mut cy) = (0.0, 0.0);
                let mut min_distance = f64::INFINITY;
                let mut grow = std::collections::VecDeque::from([nbr]);
                while let Some(f) = grow.pop_front() {
                    for n in neighbours8(&grid, f).collect::<Vec<_>>() {
                        if is_new(n, &frontier_flag) {
                            frontier_flag[n] = true;
                            let (wx, wy) = world(n);
                            size += 1;
                            cx += wx;
                            cy += wy;
                            min_distance = min_distance.min((refx - wx).hypot(refy - wy));
                            grow.push_back(n);
                        }
                    }
                }
                out.found += 1;
                if size as f64 * res >= a.min_frontier_size {
                    let c = (cx / size as f64, cy / size as f64);
                    let cost =
                        a.potential_scale * min_distance * res - a.gain_scale * size as f64 * res;
                    frontiers.push((cost, size, c));
                }
            }
        }
    }
    out.kept = frontiers.len();
    frontiers.sort_by(|x, y| x.0.total_cmp(&y.0));
    if frontiers.is_empty() {
        out.says = "No frontiers found, stopping.".into();
        return out;
    }
    match frontiers
        .iter()
        .find(|(_, _, c)| !blacklisted(&a.blacklist, [c.0, c.1], res))
    {
        Some(&(cost, _, c)) => {
            out.pick = Some(([c.0, c.1], cost));
            out.says = format!("goal ({:.2}, {:.2}), cost {cost:.3}", c.0, c.1);
        }
        None => out.says = "All frontiers traversed/tried out, stopping.".into(),
    }
    out
}

fn nearest_free(grid: &Grid<u8>, from: usize) -> Option<usize> {
    let mut seen = vec![false; grid.len()];
    let mut q = std::collections::VecDeque::from([from]);
    seen[from] = true;
    while let Some(c) = q.pop_front() {
        if grid[c] == 0 {
            return Some(c);
        }
        for n in neighbours4(grid, c) {
            if !seen[n] {
                seen[n] = true;
                q.push_back(n);
            }
        }
    }
    None
}
