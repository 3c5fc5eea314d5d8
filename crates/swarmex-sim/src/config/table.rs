//! The table itself: every option, in the order a configuration writes them, grouped as the README's
//! table shows them. [`super::options`] says what an entry holds.

use super::fields::field;
use super::kinds::{
    Choice, Connectivity, CoverageCells, Criterion, EndRule, Hops, Kernel, PathRule, Selection,
    SensorShape, SharePositions, StartMode, StrategyKind, WallRule, WaterRule,
};
use super::options::{spec, DefaultIs, Group, Kind, OptionSpec, Range, Section};

use Group as G;
use Section as S;

/// Every option, in the order a configuration writes them.
pub static OPTIONS: &[OptionSpec] = &[
    // What is run.
    spec(
        "map",
        S::Run,
        G::Run,
        Kind::Text,
        "a shipped map, a generated one (`\"maze?seed=3&corridor=2\"`), or a map file",
        field!(map),
    )
    .run_set("maps"),
    spec("robots", S::Run, G::Run, Kind::Whole, "number of robots", field!(robots))
        .range(Range::AtLeast(1.0))
        .run_set("robots"),
    spec(
        "team",
        S::Run,
        G::Model,
        Kind::Team,
        "the team as kinds, in robot order: a list of `{ count, name, speed, radius, sensor_range, sensor_fov, sensor_beams, move_cost, stay_cost }`, each value the top-level option's (speed 1, radius 0) where left out; one kind may leave its count out and take the rest",
        field!(team team),
    )
    .default(DefaultIs::Absent("every robot as the top-level options say"))
    .when_set(),
    spec("seed", S::Run, G::Run, Kind::Whole, "seed of every random choice", field!(seed seed))
        .run_set("seed"),
    spec(
        "start_seed",
        S::Run,
        G::Run,
        Kind::Whole,
        "seed of the start placement alone (experiments share it across team sizes)",
        field!(seed start_seed),
    )
    .default(DefaultIs::Resolved {
        doc: "seed",
        fill: |r, _| {
            r.start_seed.get_or_insert(r.seed);
        },
    })
    .run_set("seed"),
    spec(
        "strategy",
        S::Run,
        G::Run,
        Kind::Choice(StrategyKind::names),
        "the exploration strategy (see Strategies)",
        field!(strategy),
    )
    .run_set("strategies"),
    // The strategies' own parameters.
    spec(
        "min_frontier_size",
        S::Strategies,
        G::Strategy,
        Kind::Whole,
        "the smallest frontier cluster that counts",
        field!(strategies.min_frontier_size),
    ),
    spec(
        "burgard_beta",
        S::Strategies,
        G::Strategy,
        Kind::Number,
        "weight of path cost against utility",
        field!(strategies.burgard_beta),
    ),
    spec(
        "pf_range",
        S::Strategies,
        G::Strategy,
        Kind::Length { infinite: false },
        "repulsion range (Euclidean), cells or `\"…m\"`",
        field!(length strategies.potential_field.range),
    )
    .range(Range::Closed(0.0, 1000.0)),
    spec(
        "pf_obstacle_gain",
        S::Strategies,
        G::Strategy,
        Kind::Number,
        "push of a known obstacle cell, in units of the frontier's pull",
        field!(strategies.potential_field.obstacle_gain),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "pf_robot_gain",
        S::Strategies,
        G::Strategy,
        Kind::Number,
        "push of another robot, in units of the pull",
        field!(strategies.potential_field.robot_gain),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "pf_memory",
        S::Strategies,
        G::Strategy,
        Kind::Whole,
        "how many of its last cells a robot avoids stepping back onto",
        field!(strategies.potential_field.memory),
    ),
    spec(
        "mmpf_cluster_distance",
        S::Strategies,
        G::Strategy,
        Kind::Whole,
        "frontier cells closer than this (Manhattan) form one cluster",
        field!(strategies.mmpf.cluster_distance),
    )
    .range(Range::Between(1, 1000))
    .noun("whole number of cells")
    .when_set(),
    spec(
        "mmpf_attract",
        S::Strategies,
        G::Strategy,
        Kind::Number,
        "a cluster's pull on a cell is this × its size / its distance",
        field!(strategies.mmpf.attract),
    )
    .range(Range::Above(0.0))
    .when_set(),
    spec(
        "mmpf_revisit_penalty",
        S::Strategies,
        G::Strategy,
        Kind::Number,
        "the added potential of a cell the descent has passed, per pass",
        field!(strategies.mmpf.revisit_penalty),
    )
    .range(Range::AtLeast(0.0))
    .when_set(),
    spec(
        "mmpf_max_iterations",
        S::Strategies,
        G::Strategy,
        Kind::Whole,
        "the longest descent",
        field!(strategies.mmpf.max_iterations),
    )
    .range(Range::Between(1, 10_000_000))
    .when_set(),
    // The sensor (SPEC 3).
    spec(
        "sensor_range",
        S::Sensor,
        G::Model,
        Kind::Length { infinite: false },
        "sensor range between cell centres, in cells, or metres as `\"1.5m\"` on a map with a resolution",
        field!(length sensor.range),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "line_of_sight",
        S::Sensor,
        G::Model,
        Kind::Flag,
        "obstacles block the sensor (Bresenham line)",
        field!(sensor.line_of_sight),
    ),
    spec(
        "sensor_shape",
        S::Sensor,
        G::ExploreBench,
        Kind::Choice(SensorShape::names),
        "`disc`: cells within Euclidean range; `square`: within Chebyshev range, rays as for the disc; `explore-bench`: Explore-Bench's scan (its window, rays from the window's border that see a wall met at a grazing angle whole, the 3 x 3 around the robot; the map's unknown cells never known)",
        field!(sensor.sensor_shape),
    )
    .when_set(),
    spec(
        "sensor_walls",
        S::Sensor,
        G::Model,
        Kind::Choice(WallRule::names),
        "what an obstacle on a line of sight hides (`disc` and `square`): `first`, everything behind it (SPEC 3); `surface`, all but obstacles: an obstacle is sensed when its line runs only through obstacles from the first one on, so a wall seen at a grazing angle is seen whole",
        field!(sensor.sensor_walls),
    )
    .when_set(),
    // The sensor as robots have it (SPEC 13).
    spec(
        "sensor_fov",
        S::Sensor,
        G::Model,
        Kind::Number,
        "field of view in degrees around the robot's heading (the direction of its last move): a cell is sensed only when its bearing is within half of it",
        field!(sensor.sensor_fov),
    )
    .range(Range::LeftOpen(0.0, 360.0))
    .noun("number of degrees")
    .when_set(),
    spec(
        "sensor_beams",
        S::Sensor,
        G::Model,
        Kind::Whole,
        "a ray-cast sensor of this many beams spread evenly over the field of view, each sensing the cells it passes up to the first obstacle or the range",
        field!(sensor.sensor_beams),
    )
    .range(Range::Between(1, 1_000_000))
    .default(DefaultIs::Absent("none: every cell in range by the line rule"))
    .when_set(),
    spec(
        "beam_dropout",
        S::Sensor,
        G::Model,
        Kind::Number,
        "the chance that a beam returns nothing, from its own seeded stream (with `sensor_beams`)",
        field!(sensor.beam_dropout),
    )
    .range(Range::RightOpen(0.0, 1.0))
    .noun("probability")
    .when_set(),
    spec(
        "scan_on_start",
        S::Sensor,
        G::Model,
        Kind::Flag,
        "at time 0 every robot senses all around once, as a robot that turns in place before it sets off",
        field!(sensor.scan_on_start),
    )
    .when_set(),
    // Motion, costs and congestion (SPEC 2, 6).
    spec(
        "motion",
        S::Motion,
        G::ExploreBench,
        Kind::Choice(Connectivity::names),
        "`\"8\"`: moves, distance transforms and paths to the eight neighbours; `\"4\"`: to the four orthogonal ones",
        field!(motion.motion),
    )
    .when_set(),
    spec(
        "corner_cutting",
        S::Motion,
        G::Model,
        Kind::Flag,
        "diagonal moves may pass an obstacle's corner",
        field!(motion.corner_cutting),
    ),
    spec(
        "move_cost",
        S::Motion,
        G::Model,
        Kind::Number,
        "energy of a step with a move",
        field!(motion.move_cost),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "stay_cost",
        S::Motion,
        G::Model,
        Kind::Number,
        "energy of a step in place",
        field!(motion.stay_cost),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "congestion",
        S::Motion,
        G::Model,
        Kind::Flag,
        "robots too close disperse one at a time",
        field!(motion.congestion),
    ),
    spec(
        "congestion_distance",
        S::Motion,
        G::Model,
        Kind::Whole,
        "Chebyshev distance that counts as too close",
        field!(motion.congestion_distance),
    ),
    spec(
        "robots_share_cells",
        S::Motion,
        G::ExploreBench,
        Kind::Flag,
        "robots may stand in one cell and pass through each other (Explore-Bench's robots): no move conflicts, no robot's cell closed to the others' paths (Tang-Jarvis's maps still close them, as SPEC 5 defines; that changes no candidate)",
        field!(motion.robots_share_cells),
    )
    .when_set(),
    spec(
        "paths",
        S::Motion,
        G::ExploreBench,
        Kind::Choice(PathRule::names),
        "how a robot walks to its target: `known`, its strategy's path on the known map; `explore-bench`, Explore-Bench's A* on the ground truth at every planning moment (its ties; where the truth has no free cell at the target, a strategy's own path, or none for `mmpf`, which then stays as Explore-Bench's robots do)",
        field!(motion.paths),
    )
    .when_set(),
    // The Tang-Jarvis planner (SPEC 5).
    spec(
        "criterion",
        S::TangJarvis,
        G::Strategy,
        Kind::Choice(Criterion::names),
        "no candidate: `energy` stays, `time` goes to the nearest unknown cell",
        field!(tang_jarvis.criterion),
    ),
    spec(
        "selection",
        S::TangJarvis,
        G::Strategy,
        Kind::Choice(Selection::names),
        "candidate with the largest O − S, or `nearest-own`: the nearest candidate",
        field!(tang_jarvis.selection),
    ),
    spec(
        "tie_epsilon",
        S::TangJarvis,
        G::Strategy,
        Kind::Number,
        "gaps this close (in cells) are tied",
        field!(tang_jarvis.tie_epsilon),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "kernel",
        S::TangJarvis,
        G::Strategy,
        Kind::Choice(Kernel::names),
        "how the planner finds each cell's nearest robots: `two-label` (the whole team in O(N)) or `per-robot` (one DT per robot, the reference); same results",
        field!(tang_jarvis.kernel),
    ),
    // The schedule and the end (SPEC 7, 8).
    spec(
        "replan_every",
        S::Schedule,
        G::Model,
        Kind::Whole,
        "steps between plans; robots follow their last path in between",
        field!(schedule.replan_every),
    )
    .range(Range::AtLeast(1.0)),
    spec(
        "max_steps",
        S::Schedule,
        G::Model,
        Kind::Whole,
        "the run ends incomplete after this many steps",
        field!(schedule.max_steps),
    )
    .range(Range::AtLeast(1.0))
    .default(DefaultIs::Resolved {
        doc: "20 × W × H",
        fill: |r, cells| {
            r.schedule.max_steps.get_or_insert(20 * cells as u64);
        },
    }),
    spec(
        "stall_steps",
        S::Schedule,
        G::Model,
        Kind::Whole,
        "the run ends incomplete when no robot moved for this long",
        field!(schedule.stall_steps),
    )
    .range(Range::AtLeast(1.0))
    .default(DefaultIs::Resolved {
        doc: "2 × W × H",
        fill: |r, cells| {
            r.schedule.stall_steps.get_or_insert(2 * cells as u64);
        },
    }),
    spec(
        "stop_coverage",
        S::Schedule,
        G::ExploreBench,
        Kind::Number,
        "the run ends, complete, once this share of R ∪ B is known (Explore-Bench stops at 0.98)",
        field!(schedule.stop_coverage),
    )
    .range(Range::LeftOpen(0.0, 1.0))
    .noun("share of R and B")
    .when_set(),
    spec(
        "coverage_cells",
        S::Schedule,
        G::ExploreBench,
        Kind::Choice(CoverageCells::names),
        "the cells a run must know, for its coverage and end: `goal`, R ∪ B; `mapped`, Explore-Bench's: every cell the map does not mark unknown, a run ending once more than `stop_coverage` of them is known",
        field!(schedule.coverage_cells),
    )
    .when_set(),
    spec(
        "check",
        S::Schedule,
        G::Model,
        Kind::Flag,
        "verify after every step what SPEC promises; the first rule broken ends the run as `check-failed`",
        field!(schedule.check),
    )
    .when_set(),
    spec(
        "step_seconds",
        S::Schedule,
        G::Model,
        Kind::Number,
        "the seconds one step stands for, on a map with a cell size: reports and summaries give the exploration time and t90 in seconds beside steps",
        field!(schedule.step_seconds),
    )
    .range(Range::Above(0.0))
    .noun("number of seconds")
    .default(DefaultIs::Absent("none"))
    .when_set(),
    // Starts (SPEC 9).
    spec(
        "start",
        S::Start,
        G::Model,
        Kind::Choice(StartMode::names),
        "`cluster`, `uniform` (anywhere in the largest free region) or `fixed`",
        field!(start.mode),
    ),
    spec(
        "cluster_radius",
        S::Start,
        G::Model,
        Kind::Length { infinite: false },
        "radius of the start cluster (Euclidean; cells, or metres as `\"0.6m\"`)",
        field!(length start.cluster_radius),
    )
    .range(Range::AtLeast(0.0)),
    spec(
        "starts",
        S::Start,
        G::Model,
        Kind::CellList,
        "the cells `[x, y]` for `start = \"fixed\"`, one per robot",
        field!(start.starts),
    ),
    // Reading map files.
    spec(
        "downsample",
        S::Reading,
        G::MapReading,
        Kind::Whole,
        "make each K × K block of map pixels one cell",
        field!(reading.downsample),
    )
    .range(Range::AtLeast(1.0)),
    spec(
        "cell_size",
        S::Reading,
        G::MapReading,
        Kind::Number,
        "instead of `downsample`: cell size in metres, on maps with a resolution",
        field!(reading.cell_size),
    )
    .range(Range::Above(0.0))
    .noun("number of metres")
    .default(DefaultIs::Absent("none")),
    spec(
        "water",
        S::Reading,
        G::MapReading,
        Kind::Choice(WaterRule::names),
        "MovingAI water `W`: `obstacle` or `free`",
        field!(reading.water),
    ),
    spec(
        "occupied_thresh",
        S::Reading,
        G::MapReading,
        Kind::Number,
        "image pixels with occupancy above this are obstacles",
        field!(reading.occupied_thresh),
    )
    .range(Range::Closed(0.0, 1.0))
    .default(DefaultIs::Absent("the YAML's, else 0.65")),
    spec(
        "free_thresh",
        S::Reading,
        G::MapReading,
        Kind::Number,
        "image pixels with occupancy below this are free",
        field!(reading.free_thresh),
    )
    .range(Range::Closed(0.0, 1.0))
    .default(DefaultIs::Absent("the YAML's, else 0.196")),
    spec(
        "negate",
        S::Reading,
        G::MapReading,
        Kind::Flag,
        "dark pixels are free",
        field!(reading.negate),
    )
    .default(DefaultIs::Absent("the YAML's, else false")),
    spec(
        "max_cells",
        S::Reading,
        G::MapReading,
        Kind::Whole,
        "refuse larger maps before reading them",
        field!(reading.max_cells),
    )
    .range(Range::AtLeast(1.0)),
    // Own maps and links (SPEC 11).
    spec(
        "comm_range",
        S::Comm,
        G::Communication,
        Kind::Length { infinite: true },
        "robots within this distance (cells, or metres as `\"5m\"`) are linked; finite: every robot keeps its own map",
        field!(length comm.range),
    )
    .range(Range::AtLeast(0.0))
    .when_set(),
    spec(
        "comm_line_of_sight",
        S::Comm,
        G::Communication,
        Kind::Flag,
        "a ground-truth obstacle between two robots cuts their link (own maps even with an infinite range)",
        field!(comm.line_of_sight),
    )
    .when_set(),
    spec(
        "comm_hops",
        S::Comm,
        G::Communication,
        Kind::Choice(Hops::names),
        "`\"multi\"`: a component of the links shares, relaying; `1`: only directly linked robots share",
        field!(comm.hops),
    )
    .when_set(),
    spec(
        "share_positions",
        S::Comm,
        G::Communication,
        Kind::Choice(SharePositions::names),
        "`\"in-range\"`: positions travel with the maps; `\"global\"`: every robot knows every working robot's cell every step",
        field!(comm.share_positions),
    )
    .when_set(),
    spec(
        "record_ttl",
        S::Comm,
        G::Communication,
        Kind::Limit,
        "a record of another robot older than this many steps stands for no robot in planning, and a robot waiting this long on robots it cannot talk to heads for its nearest unknown cell (`\"inf\"`: nothing ages)",
        field!(comm.record_ttl),
    )
    .range(Range::AtLeast(1.0))
    .when_set(),
    spec(
        "comm_loss",
        S::Comm,
        G::Communication,
        Kind::Number,
        "the chance that a link fails in a step, from its own seeded stream",
        field!(comm.loss),
    )
    .range(Range::RightOpen(0.0, 1.0))
    .noun("probability")
    .when_set(),
    spec(
        "comm_bandwidth",
        S::Comm,
        G::Communication,
        Kind::Limit,
        "the cells a link carries a step in each direction, newest and nearest first (`\"inf\"`: a component merges its maps)",
        field!(comm.bandwidth),
    )
    .range(Range::AtLeast(1.0))
    .when_set(),
    spec(
        "base",
        S::Comm,
        G::Communication,
        Kind::Cell,
        "a base station's free cell `\"x,y\"`: it links as a robot does, relays and keeps a map",
        field!(comm.base),
    )
    .default(DefaultIs::Absent("none"))
    .when_set(),
    spec(
        "end",
        S::Comm,
        G::Communication,
        Kind::Choice(EndRule::names),
        "`\"team-knows\"`: complete when the robots' maps cover R and B; `\"base-knows\"`: when the base's does",
        field!(comm.end),
    )
    .when_set(),
    // Failures (SPEC 12).
    spec(
        "failures",
        S::Failure,
        G::Failures,
        Kind::FailureList,
        "robots that fail at given steps, `\"ROBOT@STEP,...\"` (robots from 0, steps from 1)",
        field!(failure.failures),
    )
    .when_set(),
    spec(
        "failure_rate",
        S::Failure,
        G::Failures,
        Kind::Number,
        "the chance that a working robot fails in a step, from its own seeded stream",
        field!(failure.failure_rate),
    )
    .range(Range::Closed(0.0, 1.0))
    .noun("probability")
    .when_set(),
    spec(
        "failure_detection",
        S::Failure,
        G::Failures,
        Kind::Flag,
        "the robots sharing with a failed robot learn it at once and plan without it",
        field!(failure.failure_detection),
    )
    .when_set(),
];
