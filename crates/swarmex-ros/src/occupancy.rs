//! Occupancy grids as ROS publishes them, and the map the planners see.
//!
//! An [`OccupancyMap`] is a grid as received (`nav_msgs/OccupancyGrid`, patched by
//! `map_msgs/OccupancyGridUpdate`): values 0-100 in percent, -1 unknown, row 0 at the origin. Per-robot
//! maps are merged into one by the robots' start poses ([`merge`]). A [`PlanningMap`] is what the
//! strategies plan on: each cell read as map_server reads a pixel (an occupancy above `occupied_thresh`
//! an obstacle, below `free_thresh` free, else unknown), optionally downsampled, with obstacles grown
//! by the robot's radius.

use crate::frames::Pose2;
use crate::msgs::{OccupancyGrid, OccupancyGridUpdate};
use swarmex_grid::{Grid, Knowledge};
use thiserror::Error;

/// How occupancy values are read: map_server's thresholds (as fractions of 100).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// An occupancy below this is free.
    pub free: f64,
    /// An occupancy above this is an obstacle.
    pub occupied: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            free: 0.196,
            occupied: 0.65,
        }
    }
}

impl Thresholds {
    /// What a cell of value `v` is: -1 (and any value outside 0-100) unknown; else its occupancy
    /// `v / 100` against the thresholds, so Cartographer's probabilities are read, not refused.
    pub fn read(&self, v: i8) -> Knowledge {
        if !(0..=100).contains(&v) {
            return Knowledge::Unknown;
        }
        let p = f64::from(v) / 100.0;
        if p > self.occupied {
            Knowledge::Obstacle
        } else if p < self.free {
            Knowledge::Free
        } else {
            Knowledge::Unknown
        }
    }
}

/// Why a map message was not taken.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MapRejected {
    /// Resolution 0, negative or not a number.
    #[error("resolution {0}: expected metres a cell, more than 0")]
    Resolution(f32),
    /// The origin is not finite.
    #[error("origin ({x}, {y}) is not finite")]
    Origin {
        /// x.
        x: f64,
        /// y.
        y: f64,
    },
    /// No cells.
    #[error("{width} x {height} cells: expected at least one")]
    Empty {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
    },
    /// More cells than the configured limit.
    #[error("{width} x {height} cells is more than max_cells = {limit}")]
    TooLarge {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// The limit.
        limit: u64,
    },
    /// `data` is not `width x height` long.
    #[error("{width} x {height} cells but {found} values in data: expected {}", u64::from(*width) * u64::from(*height))]
    Size {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
        /// Values received.
        found: usize,
    },
    /// An update before any map, or one outside the map it patches.
    #[error("update {width} x {height} at ({x}, {y}): {why}")]
    Update {
        /// Its first column.
        x: i32,
        /// Its first row.
        y: i32,
        /// Its columns.
        width: u32,
        /// Its rows.
        height: u32,
        /// What is wrong.
        why: String,
    },
}

/// Where a grid lies: its cell size and the pose of its cell (0, 0)'s outer corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Metres a cell.
    pub resolution: f64,
    /// The grid's origin in its frame.
    pub origin: Pose2,
}

impl Placement {
    /// The centre of column `x`, row `y` in the map frame.
    pub fn centre(&self, x: usize, y: usize) -> (f64, f64) {
        let local = Pose2 {
            x: (x as f64 + 0.5) * self.resolution,
            y: (y as f64 + 0.5) * self.resolution,
            yaw: 0.0,
        };
        let p = self.origin.compose(&local);
        (p.x, p.y)
    }

    /// The cell of `grid` (laid out as this placement says) under a point of the map frame, if any.
    pub fn cell_in<T>(&self, grid: &Grid<T>, x: f64, y: f64) -> Option<usize> {
        let (cx, cy) = self.cell_of(x, y);
        grid.checked_index(cx as isize, cy as isize)
    }

    /// The column and row (maybe outside the grid) of a point of the map frame.
    pub fn cell_of(&self, x: f64, y: f64) -> (i64, i64) {
        let local = self.origin.inverse().compose(&Pose2 { x, y, yaw: 0.0 });
        (
            (local.x / self.resolution).floor() as i64,
            (local.y / self.resolution).floor() as i64,
        )
    }
}

/// A grid as received: its values and where it lies.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyMap {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The values, row-major, row 0 at the origin.
    pub data: Vec<i8>,
    /// Where it lies.
    pub placement: Placement,
}

impl OccupancyMap {
    /// Takes a message, checked: a resolution above 0, a finite origin, `data` of `width x height`
    /// values, at most `max_cells` cells.
    pub fn from_message(msg: &OccupancyGrid, max_cells: u64) -> Result<OccupancyMap, MapRejected> {
        let info = &msg.info;
        if !(info.resolution > 0.0 && info.resolution.is_finite()) {
            return Err(MapRejected::Resolution(info.resolution));
        }
        let (w, h) = (info.width, info.height);
        let cells = u64::from(w) * u64::from(h);
        if cells == 0 {
            return Err(MapRejected::Empty {
                width: w,
                height: h,
            });
        }
        if cells > max_cells {
            return Err(MapRejected::TooLarge {
                width: w,
                height: h,
                limit: max_cells,
            });
        }
        if msg.data.len() as u64 != cells {
            return Err(MapRejected::Size {
                width: w,
                height: h,
                found: msg.data.len(),
            });
        }
        let o = &info.origin;
        let origin = Pose2 {
            x: o.position.x,
            y: o.position.y,
            yaw: o.orientation.yaw(),
        };
        if !origin.is_finite() {
            return Err(MapRejected::Origin {
                x: origin.x,
                y: origin.y,
            });
        }
        Ok(OccupancyMap {
            width: w as usize,
            height: h as usize,
            data: msg.data.clone(),
            placement: Placement {
                resolution: f64::from(info.resolution),
                origin,
            },
        })
    }

    /// Writes an update's rectangle into the map; one that does not fit inside is refused whole.
    pub fn apply(&mut self, update: &OccupancyGridUpdate) -> Result<(), MapRejected> {
        let refuse = |why: String| MapRejected::Update {
            x: update.x,
            y: update.y,
            width: update.width,
            height: update.height,
            why,
        };
        let (uw, uh) = (update.width as usize, update.height as usize);
        if update.data.len() != uw * uh {
            return Err(refuse(format!(
                "{} values in data, expected {}",
                update.data.len(),
                uw * uh
            )));
        }
        let fits = update.x >= 0
            && update.y >= 0
            && update.x as usize + uw <= self.width
            && update.y as usize + uh <= self.height;
        if !fits {
            return Err(refuse(format!(
                "outside the {} x {} map it updates",
                self.width, self.height
            )));
        }
        for row in 0..uh {
            let to = (update.y as usize + row) * self.width + update.x as usize;
            self.data[to..to + uw].copy_from_slice(&update.data[row * uw..(row + 1) * uw]);
        }
        Ok(())
    }
}

/// Merges per-robot maps into one in the global frame, each placed by its robot's start pose (the pose
/// of its map frame in the global one, as multirobot_map_merge takes `init_pose`), at the first map's
/// resolution. A cell takes the values of every map under its centre: the highest known occupancy, or
/// unknown where no map knows it.
pub fn merge(maps: &[(&OccupancyMap, Pose2)], max_cells: u64) -> Result<OccupancyMap, MapRejected> {
    let resolution = maps[0].0.placement.resolution;
    let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
    for (map, start) in maps {
        let placement = placed(map, start);
        for (cx, cy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let corner = placement.origin.compose(&Pose2 {
                x: cx * map.width as f64 * placement.resolution,
                y: cy * map.height as f64 * placement.resolution,
                yaw: 0.0,
            });
            lo = (lo.0.min(corner.x), lo.1.min(corner.y));
            hi = (hi.0.max(corner.x), hi.1.max(corner.y));
        }
    }
    let width = (((hi.0 - lo.0) / resolution).ceil() as usize).max(1);
    let height = (((hi.1 - lo.1) / resolution).ceil() as usize).max(1);
    if (width * height) as u64 > max_cells {
        return Err(MapRejected::TooLarge {
            width: width as u32,
            height: height as u32,
            limit: max_cells,
        });
    }
    let placement = Placement {
        resolution,
        origin: Pose2 {
            x: lo.0,
            y: lo.1,
            yaw: 0.0,
        },
    };
    let mut data = vec![-1i8; width * height];
    for (map, start) in maps {
        let own = placed(map, start);
        for y in 0..height {
            for x in 0..width {
                let (wx, wy) = placement.centre(x, y);
                let (mx, my) = own.cell_of(wx, wy);
                if mx < 0 || my < 0 || mx as usize >= map.width || my as usize >= map.height {
                    continue;
                }
                let v = map.data[my as usize * map.width + mx as usize];
                let cell = &mut data[y * width + x];
                if (0..=100).contains(&v) && (*cell < 0 || v > *cell) {
                    *cell = v;
                }
            }
        }
    }
    Ok(OccupancyMap {
        width,
        height,
        data,
        placement,
    })
}

/// A robot's map placed in the global frame by its start pose.
fn placed(map: &OccupancyMap, start: &Pose2) -> Placement {
    Placement {
        resolution: map.placement.resolution,
        origin: start.compose(&map.placement.origin),
    }
}

/// Cell `c` of a `width` x `height` grid as the grid with its rows in the other order numbers it
/// (map files put row 0 at the top, ROS grids at the origin, the bottom): the same column, the
/// mirrored row. Flipping twice gives the cell back.
pub fn flipped_cell(width: usize, height: usize, c: usize) -> usize {
    (height - 1 - c / width) * width + c % width
}

/// The grid with its rows in the other order (see [`flipped_cell`]).
pub fn flipped_rows<T: Clone>(g: &Grid<T>) -> Grid<T> {
    let cells = g
        .cells()
        .chunks(g.width().max(1))
        .rev()
        .flatten()
        .cloned()
        .collect();
    Grid::from_vec(g.width(), g.height(), cells).expect("the same size")
}

/// A known cell's value in an occupancy grid: 0 free, 100 an obstacle, -1 unknown.
pub fn occupancy_of(k: Knowledge) -> i8 {
    match k {
        Knowledge::Free => 0,
        Knowledge::Obstacle => 100,
        Knowledge::Unknown => -1,
    }
}

/// The 4-neighbours of cell `c` inside the grid, in the order +x, -x, +y, -y.
pub fn neighbours4<T>(g: &Grid<T>, c: usize) -> impl Iterator<Item = usize> + '_ {
    STEPS8[..4]
        .iter()
        .filter_map(move |&(dx, dy)| g.offset(c, dx, dy))
}

/// The steps to the eight neighbours in the order the ROS side walks them (explore_lite's
/// `nhood8`): +x, -x, +y, -y, then the diagonals.
pub const STEPS8: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// The 8-neighbours of cell `c` inside the grid, in the order of [`STEPS8`].
pub fn neighbours8<T>(g: &Grid<T>, c: usize) -> impl Iterator<Item = usize> + '_ {
    STEPS8
        .iter()
        .filter_map(move |&(dx, dy)| g.offset(c, dx, dy))
}

/// Whether a point lies inside a polygon (even-odd rule), corners in order.
pub fn inside_polygon(polygon: &[(f64, f64)], x: f64, y: f64) -> bool {
    let mut inside = false;
    let mut j = polygon.len() - 1;
    for i in 0..polygon.len() {
        let ((xi, yi), (xj, yj)) = (polygon[i], polygon[j]);
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// How an [`OccupancyMap`] becomes a [`PlanningMap`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// map_server's thresholds.
    pub thresholds: Thresholds,
    /// Every `downsample` x `downsample` block of cells planned as one: an obstacle if any of its cells
    /// is, else unknown if any is, else free.
    pub downsample: usize,
    /// The robot's radius, metres: known obstacles grow by it.
    pub robot_radius: f64,
}

/// The map the strategies plan on, and where it lies.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanningMap {
    /// The cells, row 0 at the origin, obstacles grown by the robot's radius.
    pub known: Grid<Knowledge>,
    /// The cells before the obstacles grew.
    pub read: Grid<Knowledge>,
    /// Where they lie (resolution times `downsample`).
    pub placement: Placement,
    /// The robot's radius in cells.
    pub radius: f64,
}

impl PlanningMap {
    /// Reads `map` as `reading` says.
    pub fn read(map: &OccupancyMap, reading: &Reading) -> PlanningMap {
        let k = reading.downsample.max(1);
        let (w, h) = (map.width.div_ceil(k), map.height.div_ceil(k));
        let mut known = Grid::new(w, h, Knowledge::Free);
        for y in 0..map.height {
            for x in 0..map.width {
                let here = reading.thresholds.read(map.data[y * map.width + x]);
                let block = &mut known[(y / k) * w + x / k];
                *block = match (*block, here) {
                    (Knowledge::Obstacle, _) | (_, Knowledge::Obstacle) => Knowledge::Obstacle,
                    (Knowledge::Unknown, _) | (_, Knowledge::Unknown) => Knowledge::Unknown,
                    _ => Knowledge::Free,
                };
            }
        }
        let placement = Placement {
            resolution: map.placement.resolution * k as f64,
            origin: map.placement.origin,
        };
        let read = known.clone();
        // Resolutions arrive as f32 (0.05 is 0.0500000007): a radius of a whole number of cells must
        // not fall just short of it.
        let radius = reading.robot_radius / placement.resolution * (1.0 + 1e-6);
        inflate(&mut known, radius);
        PlanningMap {
            known,
            read,
            placement,
            radius,
        }
    }

    /// Opens the cells around a robot at `cell` that are obstacles only for the robot's radius, in
    /// `known` (a copy of this map's): a robot that stands closer to a wall than its radius can still
    /// plan its way out.
    pub fn clear_around(&self, known: &mut Grid<Knowledge>, cell: usize) {
        for c in disc(&self.read, cell, self.radius) {
            if self.read[c] != Knowledge::Obstacle {
                known[c] = self.read[c];
            }
        }
    }

    /// The cell under a point of the map frame, if the map has one there.
    pub fn cell_at(&self, x: f64, y: f64) -> Option<usize> {
        self.placement.cell_in(&self.known, x, y)
    }

    /// A cell's centre in the map frame.
    pub fn centre(&self, cell: usize) -> (f64, f64) {
        let (x, y) = self.known.xy(cell);
        self.placement.centre(x, y)
    }
}

/// The offsets of the cells other than the centre within `radius` cells of it (centre to centre).
fn offsets(radius: f64) -> Vec<(isize, isize)> {
    // Below one cell (or NaN) there are none.
    if radius.is_nan() || radius < 1.0 {
        return Vec::new();
    }
    let r = radius.floor() as isize;
    (-r..=r)
        .flat_map(|dy| (-r..=r).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| ((dx * dx + dy * dy) as f64) <= radius * radius)
        .filter(|&d| d != (0, 0))
        .collect()
}

/// The cells of `grid` within `radius` cells of `cell`, itself included.
fn disc<T>(grid: &Grid<T>, cell: usize, radius: f64) -> impl Iterator<Item = usize> + '_ {
    std::iter::once(cell).chain(
        offsets(radius)
            .into_iter()
            .filter_map(move |(dx, dy)| grid.offset(cell, dx, dy)),
    )
}

/// Makes every cell within `radius` cells (centre to centre) of a known obstacle an obstacle.
fn inflate(known: &mut Grid<Knowledge>, radius: f64) {
    let offsets = offsets(radius);
    if offsets.is_empty() {
        return;
    }
    let obstacles: Vec<usize> = (0..known.len())
        .filter(|&c| known[c] == Knowledge::Obstacle)
        .collect();
    for c in obstacles {
        for &(dx, dy) in &offsets {
            if let Some(n) = known.offset(c, dx, dy) {
                known[n] = Knowledge::Obstacle;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::{Header, MapMetaData, Point, Pose, Quaternion};
    use ros2_client::builtin_interfaces::Time;

    fn grid(width: u32, height: u32, data: Vec<i8>, resolution: f32) -> OccupancyGrid {
        OccupancyGrid {
            header: Header::now("map"),
            info: MapMetaData {
                map_load_time: Time::now(),
                resolution,
                width,
                height,
                origin: Pose {
                    position: Point {
                        x: -1.0,
                        y: 2.0,
                        z: 0.0,
                    },
                    orientation: Quaternion::from_yaw(0.0),
                },
            },
            data,
        }
    }

    #[test]
    fn values_are_read_as_map_server_reads_them() {
        let t = Thresholds::default();
        assert_eq!(t.read(-1), Knowledge::Unknown);
        assert_eq!(t.read(0), Knowledge::Free);
        assert_eq!(t.read(19), Knowledge::Free);
        assert_eq!(t.read(20), Knowledge::Unknown);
        assert_eq!(t.read(65), Knowledge::Unknown);
        assert_eq!(t.read(66), Knowledge::Obstacle);
        assert_eq!(t.read(100), Knowledge::Obstacle);
        assert_eq!(t.read(101), Knowledge::Unknown);
        assert_eq!(t.read(-50), Knowledge::Unknown);
    }

    #[test]
    fn bad_maps_are_refused_with_what_was_expected() {
        assert_eq!(
            OccupancyMap::from_message(&grid(2, 2, vec![0; 4], 0.0), 100),
            Err(MapRejected::Resolution(0.0))
        );
        let e = OccupancyMap::from_message(&grid(3, 2, vec![0; 5], 0.05), 100).unwrap_err();
        assert_eq!(
            e.to_string(),
            "3 x 2 cells but 5 values in data: expected 6"
        );
        assert!(matches!(
            OccupancyMap::from_message(&grid(20, 20, vec![0; 400], 0.05), 100),
            Err(MapRejected::TooLarge { .. })
        ));
        assert!(OccupancyMap::from_message(&grid(0, 5, vec![], 0.05), 100).is_err());
    }

    #[test]
    fn updates_patch_a_rectangle_or_are_refused_whole() {
        let mut map = OccupancyMap::from_message(&grid(4, 3, vec![-1; 12], 0.5), 100).unwrap();
        let update = |x, y, width, height, data: Vec<i8>| OccupancyGridUpdate {
            header: Header::now("map"),
            x,
            y,
            width,
            height,
            data,
        };
        map.apply(&update(1, 1, 2, 2, vec![0, 100, 0, 0])).unwrap();
        assert_eq!(map.data, vec![-1, -1, -1, -1, -1, 0, 100, -1, -1, 0, 0, -1]);
        let before = map.clone();
        assert!(map.apply(&update(3, 0, 2, 1, vec![0, 0])).is_err());
        assert!(map.apply(&update(0, 0, 2, 1, vec![0])).is_err());
        assert!(map.apply(&update(-1, 0, 1, 1, vec![0])).is_err());
        assert_eq!(map, before);
    }

    #[test]
    fn cells_and_points_convert_both_ways() {
        let map = OccupancyMap::from_message(&grid(4, 3, vec![0; 12], 0.5), 100).unwrap();
        let planning = PlanningMap::read(
            &map,
            &Reading {
                thresholds: Thresholds::default(),
                downsample: 1,
                robot_radius: 0.0,
            },
        );
        for cell in 0..12 {
            let (x, y) = planning.centre(cell);
            assert_eq!(planning.cell_at(x, y), Some(cell));
        }
        assert_eq!(planning.centre(0), (-0.75, 2.25));
        assert_eq!(planning.cell_at(-1.01, 2.1), None);
    }

    #[test]
    fn downsampling_and_the_footprint_follow_their_rules() {
        // 4 x 4: one obstacle at (3, 0), unknown at (0, 3).
        let mut data = vec![0i8; 16];
        data[3] = 100;
        data[12] = -1;
        let map = OccupancyMap::from_message(&grid(4, 4, data, 0.5), 100).unwrap();
        let read = |downsample, robot_radius| {
            PlanningMap::read(
                &map,
                &Reading {
                    thresholds: Thresholds::default(),
                    downsample,
                    robot_radius,
                },
            )
        };
        let half = read(2, 0.0);
        assert_eq!(half.known.width(), 2);
        assert_eq!(half.placement.resolution, 1.0);
        use Knowledge::*;
        assert_eq!(half.known.cells(), &[Free, Obstacle, Unknown, Free]);
        // Radius 0.75 m = 1.5 cells: the cells within 1.5 cells of the obstacle, not (1, 0) two away.
        let grown = read(1, 0.75);
        let obstacles: Vec<(usize, usize)> = (0..16)
            .filter(|&c| grown.known[c] == Obstacle)
            .map(|c| grown.known.xy(c))
            .collect();
        assert_eq!(obstacles, vec![(2, 0), (3, 0), (2, 1), (3, 1)]);
    }

    #[test]
    fn merged_maps_take_each_robots_start_pose() {
        // Two 2 x 1 maps at origin (0, 0), 1 m cells: robot b's map starts 2 m to the right of a's.
        let mut a = OccupancyMap::from_message(&grid(2, 1, vec![0, 100], 1.0), 100).unwrap();
        a.placement.origin = Pose2::IDENTITY;
        let mut b = OccupancyMap::from_message(&grid(2, 1, vec![0, -1], 1.0), 100).unwrap();
        b.placement.origin = Pose2::IDENTITY;
        let merged = merge(
            &[
                (&a, Pose2::IDENTITY),
                (
                    &b,
                    Pose2 {
                        x: 1.0,
                        y: 0.0,
                        yaw: 0.0,
                    },
                ),
            ],
            100,
        )
        .unwrap();
        assert_eq!((merged.width, merged.height), (3, 1));
        // Cell 1 is a's obstacle and b's free cell: the higher occupancy wins; cell 2 is b's unknown.
        assert_eq!(merged.data, vec![0, 100, -1]);
    }

    #[test]
    fn points_in_and_out_of_a_polygon() {
        let square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)];
        assert!(inside_polygon(&square, 1.0, 1.0));
        assert!(!inside_polygon(&square, 3.0, 1.0));
        assert!(!inside_polygon(&square, -0.1, 1.0));
        let l = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ];
        assert!(inside_polygon(&l, 0.5, 1.5));
        assert!(!inside_polygon(&l, 1.5, 1.5));
    }

    #[test]
    fn flipping_rows_mirrors_rows_and_cells_alike() {
        let g = Grid::from_vec(3, 2, vec![0, 1, 2, 3, 4, 5]).unwrap();
        let f = flipped_rows(&g);
        assert_eq!(f.cells(), &[3, 4, 5, 0, 1, 2]);
        for c in 0..6 {
            assert_eq!(f[flipped_cell(3, 2, c)], g[c]);
            assert_eq!(flipped_cell(3, 2, flipped_cell(3, 2, c)), c);
        }
        assert_eq!(flipped_rows(&f).cells(), g.cells());
    }
}
