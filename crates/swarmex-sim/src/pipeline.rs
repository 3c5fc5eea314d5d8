//! The step pipeline (SPEC 7): its stages as [`Simulation::step`] runs them, with the scratch
//! buffers they reuse across steps. The run's state is the world's and the courses'.

use crate::config::RunConfig;
use crate::course::Courses;
use crate::footprint::Footprints;
use crate::motion::{MotionRules, Resolver};
use crate::paths::Walk;
use crate::planning::GroupPlanner;
use crate::sensor::{Heading, TeamSensors};
use crate::strategy::{OwnSensing, Strategy, TeamView};
use crate::window::Window;
use crate::world::World;
use rand_chacha::ChaCha8Rng;
use swarmex_grid::{Knowledge, Terrain};

/// The step pipeline's scratch: buffers reused across steps. The run's state is the world's and the
/// courses'.
pub(crate) struct Pipeline {
    /// Each robot's sensor (one a kind).
    pub(crate) sensors: TeamSensors,
    /// Each robot's speed (moves a step), and the fastest: the sub-steps of a step.
    pub(crate) speeds: Vec<u32>,
    pub(crate) max_speed: u32,
    /// The moves each robot made in this step.
    pub(crate) moves_made: Vec<u32>,
    /// The team's configuration space, when its robots have a footprint (SPEC 13).
    pub(crate) footprints: Option<Footprints>,
    /// Whether the robots sense all around at time 0 (`scan_on_start`).
    pub(crate) scan_on_start: bool,
    /// How the robots walk to their targets (`paths`).
    pub(crate) walk: Walk,
    pub(crate) resolver: Resolver,
    pub(crate) rules: MotionRules,
    pub(crate) wanted: Vec<usize>,
    pub(crate) next: Vec<usize>,
    pub(crate) moved: Vec<bool>,
    /// Each robot's number, for the view of the whole team in order.
    pub(crate) ids: Vec<usize>,
    /// Planning by groups, with own maps or failures.
    pub(crate) groups: GroupPlanner,
}

impl Pipeline {
    /// Stage 1: every robot plans (re-planning every `replan_every` steps), and says which cell it wants
    /// next. Under the shared map with every robot working, the whole team plans from one snapshot;
    /// otherwise by groups ([`GroupPlanner`]).
    pub(crate) fn plan(
        &mut self,
        world: &World,
        courses: &mut Courses,
        strategy: &mut dyn Strategy,
        rng: &mut ChaCha8Rng,
        config: &RunConfig,
    ) {
        if courses.due(config.schedule.replan_every) {
            let plans = courses.replan();
            if world.comm.is_none() && world.failures.is_empty() {
                let view = TeamView {
                    known: &world.known,
                    positions: &world.positions,
                    ids: &self.ids,
                    corners: self.rules.corners,
                    robots_share_cells: self.rules.share_cells,
                    window: Window::whole(world.known.width(), world.known.height()),
                    closed: None,
                    own_sensing: world.coverage.own.as_ref().map(|maps| OwnSensing {
                        maps,
                        window: Window::whole(world.truth.width(), world.truth.height()),
                    }),
                };
                // A team with footprints plans each robot on its own configuration space.
                let closed = self.footprints.as_ref().map(|f| f.closed());
                strategy.plan(&TeamView { closed, ..view }, rng, plans);
            } else {
                self.groups.plan(
                    world,
                    config.failure.failure_detection,
                    self.rules,
                    strategy,
                    rng,
                    plans,
                );
            }
            self.walk
                .apply(&world.truth, &world.positions, self.rules.corners, plans);
        }
        courses.step();
        self.moves_made.fill(0);
        self.want(world, courses, 0);
    }

    /// A robot with a footprint that wants a cell its radius does not fit on the ground truth stays,
    /// and learns the obstacles that close the cell, as a robot that pushed against them (SPEC 2's
    /// touch, for its footprint).
    pub(crate) fn hold_wide_robots(&mut self, world: &mut World) {
        let Some(f) = &mut self.footprints else {
            return;
        };
        for r in 0..world.positions.len() {
            let (at, wanted) = (world.positions[r], self.wanted[r]);
            let Some(space) = f.of(r) else { continue };
            if wanted == at || world.truth[wanted] != Terrain::Free || space.fits(wanted) {
                continue;
            }
            self.wanted[r] = at;
            for o in space.obstacles_closing(&world.truth, wanted) {
                let World {
                    truth,
                    known,
                    goal,
                    coverage,
                    ..
                } = &mut *world;
                if known[o].is_unknown() {
                    known[o] = Knowledge::sensed(truth[o]);
                    goal.record(o);
                    f.learn_obstacle(o);
                }
                coverage.record(r, o);
            }
        }
    }

    /// Says which cell each robot wants in sub-step `sub` of the step (SPEC 13's speed): the next
    /// cell of its path if its speed allows a move more, else its own.
    pub(crate) fn want(&mut self, world: &World, courses: &Courses, sub: u32) {
        self.wanted.clear();
        let speeds = &self.speeds;
        self.wanted
            .extend(
                world
                    .positions
                    .iter()
                    .enumerate()
                    .map(|(i, &pos)| match speeds[i] > sub {
                        true => courses.wanted(i, pos),
                        false => pos,
                    }),
            );
    }

    /// Stage 2, first half: congestion and conflicts decide which wanted moves happen.
    pub(crate) fn resolve(&mut self, world: &World, rng: &mut ChaCha8Rng) {
        self.resolver.resolve(
            &world.truth,
            &world.positions,
            &self.wanted,
            self.rules,
            rng,
            &mut self.next,
        );
    }

    /// Stage 2, second half: moves are applied; returns true when any robot moved.
    pub(crate) fn apply_moves(&mut self, world: &mut World, courses: &mut Courses) -> bool {
        self.moved.clear();
        let width = world.truth.width();
        let moves = world.positions.iter_mut().zip(&mut world.headings);
        for (i, ((pos, heading), &next)) in moves.zip(&self.next).enumerate() {
            let moved = *pos != next;
            if moved {
                *heading = Heading::of_move(width, *pos, next).unwrap_or(*heading);
                *pos = next;
                courses.advance(i);
                self.moves_made[i] += 1;
            }
            self.moved.push(moved);
        }
        self.moved.contains(&true)
    }

    /// Stage 3: every working robot pays for its step: each move it made, or the stay.
    pub(crate) fn charge(&self, world: &mut World) {
        for (r, &made) in world.robots.iter_mut().zip(&self.moves_made) {
            if r.failed.is_some() {
                continue;
            }
            if made > 0 {
                r.moves += u64::from(made);
            } else {
                r.stays += 1;
            }
        }
    }

    /// Stage 4: the robots that moved sense; the shared map is updated. (A robot that stayed would sense
    /// only what it already sensed from the same cell: the ground truth does not change.)
    pub(crate) fn sense_movers(&mut self, world: &mut World) {
        for r in 0..world.positions.len() {
            if self.moved[r] {
                self.sense(world, r, false);
            }
        }
    }

    /// Every robot senses (time 0), all around with `scan_on_start`.
    pub(crate) fn sense_all(&mut self, world: &mut World) {
        if let Some(net) = &mut world.comm {
            // Each robot knows its own cell, as the shared map knows every start.
            for (r, &p) in world.positions.iter().enumerate() {
                net.sensed(r, p);
            }
        }
        for r in 0..world.positions.len() {
            self.sense(world, r, self.scan_on_start);
        }
        if let Some(net) = &mut world.comm {
            let working = vec![true; world.positions.len()];
            net.set_goal(&world.goal, world.truth.len(), &working, 0);
        }
    }

    /// With own maps, the exchange of `step` (SPEC 11): links, then maps and positions shared.
    pub(crate) fn exchange(&self, world: &mut World, step: u64) {
        if world.comm.is_none() {
            return;
        }
        let working = world.working();
        if let Some(net) = &mut world.comm {
            let (positions, headings) = (&world.positions, &world.headings);
            net.exchange(
                &world.truth,
                &self.sensors,
                positions,
                headings,
                &working,
                step,
            );
        }
    }

    /// Robot `r` senses as it faces, or all around.
    fn sense(&mut self, world: &mut World, r: usize, around: bool) {
        let World {
            truth,
            known,
            positions,
            headings,
            goal,
            coverage,
            comm,
            ..
        } = world;
        let footprints = &mut self.footprints;
        let record = |c, new| {
            if new {
                goal.record(c);
                if let Some(f) = footprints
                    .as_mut()
                    .filter(|_| truth[c] == Terrain::Obstacle)
                {
                    f.learn_obstacle(c);
                }
            }
            coverage.record(r, c);
            if let Some(net) = comm {
                net.sensed(r, c);
            }
        };
        match around {
            true => self
                .sensors
                .robot_mut(r)
                .sense_around(truth, known, positions[r], record),
            false => {
                self.sensors
                    .robot_mut(r)
                    .sense(truth, known, positions[r], headings[r], record)
            }
        }
    }

    /// A robot that wanted to move into a cell it did not know, and stayed because the truth has an
    /// obstacle there, has touched it: it knows the obstacle as if it had sensed it (SPEC 2). Only a
    /// sensor that may leave a robot's neighbours unknown (Explore-Bench's scan, whose centre can be a
    /// cell off the robot's) lets a robot plan into one; the disc and the square of range 1.5 and more
    /// always know them.
    pub(crate) fn touch_obstacles(&mut self, world: &mut World) {
        for r in 0..world.positions.len() {
            let (at, wanted) = (world.positions[r], self.wanted[r]);
            if self.moved[r] || wanted == at || world.truth[wanted] != Terrain::Obstacle {
                continue;
            }
            let World {
                truth,
                known,
                goal,
                coverage,
                comm,
                ..
            } = world;
            if known[wanted].is_unknown() {
                known[wanted] = Knowledge::sensed(truth[wanted]);
                goal.record(wanted);
                if let Some(f) = &mut self.footprints {
                    f.learn_obstacle(wanted);
                }
            }
            coverage.record(r, wanted);
            if let Some(net) = comm {
                net.sensed(r, wanted);
            }
        }
    }
}
