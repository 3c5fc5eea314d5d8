//! A recorded run against its ground truth: coverage over time, T25/50/75/90, the final map's quality
//! (free and occupied cells right and wrong, wall F1) and each robot's path length.
//!
//! The truth's cells are placed in the recording's map frame by their centres (both maps' origins and
//! resolutions are used), so maps of different resolutions compare; coverage is kept up to date cell by
//! cell as updates arrive, never recounted over the whole map for an update.

use serde::Serialize;
use swarmex_grid::{Grid, Terrain};
use swarmex_ros::frames::Pose2;
use swarmex_ros::occupancy::{OccupancyMap, Placement, Thresholds};

/// The truth as scored: its cells and where they lie.
pub struct Truth {
    /// The cells, row 0 at the origin.
    pub cells: Grid<Terrain>,
    /// Where they lie.
    pub placement: Placement,
}

/// What the truth's cells fall on in one recorded map geometry.
struct Overlay {
    width: usize,
    height: usize,
    placement: Placement,
    /// For each recorded cell: the truth's free and obstacle cells whose centres lie in it.
    free: Vec<u32>,
    obstacle: Vec<u32>,
    wall: Vec<u32>,
}

/// Coverage at one moment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Seconds from the start.
    pub t: f64,
    /// The share of the truth's free cells the map knows (free or occupied).
    pub coverage: f64,
}

/// The final map against the truth.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Quality {
    /// Truth free cells the map has free.
    pub free_right: u64,
    /// Truth free cells the map has occupied.
    pub free_wrong: u64,
    /// Truth free cells the map does not know.
    pub free_unknown: u64,
    /// Truth obstacle cells the map has occupied.
    pub occupied_right: u64,
    /// Truth obstacle cells the map has free.
    pub occupied_wrong: u64,
    /// Of the map's occupied cells, the share that are truth obstacles.
    pub wall_precision: f64,
    /// Of the truth's walls (obstacle cells beside a free one), the share the map has occupied.
    pub wall_recall: f64,
    /// Their harmonic mean.
    pub wall_f1: f64,
}

/// The score of a recording.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Score {
    /// Coverage at every map message.
    pub coverage: Vec<Sample>,
    /// Seconds until 25, 50, 75 and 90% coverage (none if never).
    pub t25: Option<f64>,
    /// 50%.
    pub t50: Option<f64>,
    /// 75%.
    pub t75: Option<f64>,
    /// 90%.
    pub t90: Option<f64>,
    /// The final map's quality.
    pub quality: Quality,
    /// Each robot's path length from its poses, metres.
    pub paths: Vec<(String, f64)>,
}

/// Scores a recording as it is read: feed it every map state and pose, then `finish`.
pub struct Scorer {
    truth: Truth,
    reading: Thresholds,
    overlay: Option<Overlay>,
    /// The map as last counted.
    last: Vec<i8>,
    known_free: u64,
    total_free: u64,
    score: Score,
    poses: Vec<(String, Option<Pose2>, f64)>,
}

impl Scorer {
    /// A scorer against `truth`, reading values as map_server does.
    pub fn new(truth: Truth, reading: Thresholds) -> Scorer {
        let total_free = truth
            .cells
            .cells()
            .iter()
            .filter(|&&t| t == Terrain::Free)
            .count() as u64;
        Scorer {
            truth,
            reading,
            overlay: None,
            last: Vec::new(),
            known_free: 0,
            total_free,
            score: Score::default(),
            poses: Vec::new(),
        }
    }

    fn overlay_for(&self, map: &OccupancyMap) -> Overlay {
        let n = map.width * map.height;
        let mut o = Overlay {
            width: map.width,
            height: map.height,
            placement: map.placement,
            free: vec![0; n],
            obstacle: vec![0; n],
            wall: vec![0; n],
        };
        let t = &self.truth.cells;
        for c in 0..t.len() {
            let (x, y) = t.xy(c);
            let (wx, wy) = self.truth.placement.centre(x, y);
            let (mx, my) = map.placement.cell_of(wx, wy);
            if mx < 0 || my < 0 || mx as usize >= map.width || my as usize >= map.height {
                continue;
            }
            let m = my as usize * map.width + mx as usize;
            match t[c] {
                Terrain::Free => o.free[m] += 1,
                Terrain::Obstacle => {
                    o.obstacle[m] += 1;
                    let beside_free = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                        .into_iter()
                        .filter_map(|(dx, dy)| t.offset(c, dx, dy))
                        .any(|n| t[n] == Terrain::Free);
                    if beside_free {
                        o.wall[m] += 1;
                    }
                }
            }
        }
        o
    }

    /// Counts the map as it is at `t` seconds: the cells of `changed` (x, y, width, height: what an
    /// update replaced), or every cell after a whole map or when the map's geometry changed.
    pub fn note_map(
        &mut self,
        map: &OccupancyMap,
        changed: Option<(usize, usize, usize, usize)>,
        t: f64,
    ) {
        let same = self.overlay.as_ref().is_some_and(|o| {
            o.width == map.width && o.height == map.height && o.placement == map.placement
        });
        if !same {
            self.overlay = Some(self.overlay_for(map));
            self.last = vec![-1; map.data.len()];
            self.known_free = 0;
        }
        let o = self.overlay.as_ref().expect("made above");
        let rows: Box<dyn Iterator<Item = std::ops::Range<usize>>> = match changed.filter(|_| same)
        {
            Some((x, y, w, h)) => {
                Box::new((y..y + h).map(move |row| row * map.width + x..row * map.width + x + w))
            }
            None => Box::new(std::iter::once(0..map.data.len())),
        };
        for c in rows.flatten() {
            let (now, before) = (map.data[c], &mut self.last[c]);
            if now == *before {
                continue;
            }
            let was = self.reading.read(*before) != swarmex_grid::Knowledge::Unknown;
            let is = self.reading.read(now) != swarmex_grid::Knowledge::Unknown;
            if was != is {
                if is {
                    self.known_free += u64::from(o.free[c]);
                } else {
                    self.known_free -= u64::from(o.free[c]);
                }
            }
            *before = now;
        }
        let coverage = if self.total_free == 0 {
            1.0
        } else {
            self.known_free as f64 / self.total_free as f64
        };
        self.score.coverage.push(Sample { t, coverage });
        for (share, slot) in [
            (0.25, &mut self.score.t25),
            (0.5, &mut self.score.t50),
            (0.75, &mut self.score.t75),
            (0.9, &mut self.score.t90),
        ] {
            if slot.is_none() && coverage >= share {
                *slot = Some(t);
            }
        }
    }

    /// Notes robot `ns` at `pose` (its path grows by the step from its last pose).
    pub fn note_pose(&mut self, ns: &str, pose: Pose2) {
        match self.poses.iter_mut().find(|(n, _, _)| n == ns) {
            Some((_, last, length)) => {
                if let Some(l) = last {
                    *length += (pose.x - l.x).hypot(pose.y - l.y);
                }
                *last = Some(pose);
            }
            None => self.poses.push((ns.to_string(), Some(pose), 0.0)),
        }
    }

    /// The score, with the quality of the map as last counted.
    pub fn finish(mut self) -> Score {
        let mut q = Quality::default();
        if let Some(o) = &self.overlay {
            let (mut map_occupied, mut map_occupied_true, mut walls, mut walls_found) =
                (0u64, 0u64, 0u64, 0u64);
            for (c, &v) in self.last.iter().enumerate() {
                let k = self.reading.read(v);
                let (free, obstacle, wall) = (
                    u64::from(o.free[c]),
                    u64::from(o.obstacle[c]),
                    u64::from(o.wall[c]),
                );
                walls += wall;
                match k {
                    swarmex_grid::Knowledge::Free => {
                        q.free_right += free;
                        q.occupied_wrong += obstacle;
                    }
                    swarmex_grid::Knowledge::Obstacle => {
                        q.free_wrong += free;
                        q.occupied_right += obstacle;
                        walls_found += wall;
                        map_occupied += 1;
                        if obstacle > 0 {
                            map_occupied_true += 1;
                        }
                    }
                    swarmex_grid::Knowledge::Unknown => q.free_unknown += free,
                }
            }
            let ratio = |a: u64, b: u64| if b == 0 { 0.0 } else { a as f64 / b as f64 };
            q.wall_precision = ratio(map_occupied_true, map_occupied);
            q.wall_recall = ratio(walls_found, walls);
            let (p, r) = (q.wall_precision, q.wall_recall);
            q.wall_f1 = if p + r == 0.0 {
                0.0
            } else {
                2.0 * p * r / (p + r)
            };
        }
        self.score.quality = q;
        self.score.paths = self.poses.into_iter().map(|(n, _, l)| (n, l)).collect();
        self.score
    }
}
