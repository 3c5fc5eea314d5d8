//! The sensors held to their definitions, written out again cell by cell.

use super::*;
use swarmex_grid::ascii;

#[test]
fn footprint_of_range_5_is_81_cells() {
    // Cells with dx^2 + dy^2 <= 25.
    assert_eq!(Sensor::new(5.0, true).footprint(), 81);
    assert_eq!(Sensor::new(1.0, true).footprint(), 5);
    assert_eq!(Sensor::new(1.5, true).footprint(), 9);
    assert_eq!(Sensor::new(0.0, true).footprint(), 1);
}

#[test]
fn a_robot_sees_another_where_it_would_sense_its_cell() {
    let truth =
        ascii::parse("..........\n...#......\n..........\n.....##...\n..........\n..........\n")
            .unwrap();
    for shape in [SensorShape::Disc, SensorShape::Square] {
        for los in [true, false] {
            let mut sensor = Sensor::shaped(3.5, los, shape);
            for from in 0..truth.len() {
                let mut known = Grid::new(truth.width(), truth.height(), Knowledge::Unknown);
                let mut sensed = vec![false; truth.len()];
                sensor.sense(&truth, &mut known, from, Heading::East, |c, _| {
                    sensed[c] = true
                });
                for (to, &seen) in sensed.iter().enumerate() {
                    assert_eq!(
                        sensor.sees(&truth, from, Heading::East, to),
                        seen,
                        "{shape:?} {los} {from} {to}"
                    );
                }
            }
        }
    }
}

#[test]
fn bresenham_lines() {
    assert_eq!(bresenham_between(3, 0), vec![(1, 0), (2, 0)]);
    assert_eq!(bresenham_between(-2, -2), vec![(-1, -1)]);
    assert_eq!(bresenham_between(1, 1), vec![]);
    assert_eq!(bresenham_between(4, 2), vec![(1, 0), (2, 1), (3, 1)]);
}

#[test]
fn walls_hide_what_is_behind_them_but_are_seen() {
    let truth = ascii::parse(".......\n...#...\n.......\n").unwrap();
    let mut known = truth.same_size(Knowledge::Unknown);
    let at = truth.index(1, 1);
    let mut fresh = Vec::new();
    let mut in_view = 0;
    Sensor::new(5.0, true).sense(&truth, &mut known, at, Heading::East, |c, new| {
        in_view += 1;
        if new {
            fresh.push(c);
        }
    });
    assert_eq!(known[truth.index(3, 1)], Knowledge::Obstacle);
    assert_eq!(known[truth.index(4, 1)], Knowledge::Unknown);
    assert_eq!(known[truth.index(6, 1)], Knowledge::Unknown);
    assert_eq!(known[truth.index(3, 0)], Knowledge::Free);
    assert_eq!(known[truth.index(6, 0)], Knowledge::Unknown, "out of range");
    assert_eq!(
        fresh.len(),
        known.cells().iter().filter(|k| !k.is_unknown()).count()
    );
    // Without line of sight everything in range is seen.
    let mut all = truth.same_size(Knowledge::Unknown);
    Sensor::new(5.0, false).sense(&truth, &mut all, at, Heading::East, |_, _| {});
    assert_eq!(all[truth.index(4, 1)], Knowledge::Free);
    for c in 0..truth.len() {
        let (x, y) = truth.xy(c);
        let in_range = (x as i64 - 1).pow(2) + (y as i64 - 1).pow(2) <= 25;
        assert_eq!(!all[c].is_unknown(), in_range, "({x},{y})");
    }
}

/// The Bresenham line swarmex senses along (SPEC 3), written out again per target, step by step:
/// the cells strictly between `(x0, y0)` and `(x1, y1)`.
fn line_between(x0: i64, y0: i64, x1: i64, y1: i64) -> Vec<(i64, i64)> {
    let (ax, ay) = ((x1 - x0).abs(), (y1 - y0).abs());
    let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
    let (mut x, mut y, mut err) = (x0, y0, ax - ay);
    let mut out = Vec::new();
    loop {
        let e2 = 2 * err;
        if e2 > -ay {
            err -= ay;
            x += sx;
        }
        if e2 < ax {
            err += ax;
            y += sy;
        }
        if (x, y) == (x1, y1) {
            return out;
        }
        out.push((x, y));
    }
}

#[test]
fn the_square_sensor_sees_what_a_brute_force_ray_check_sees() {
    let mut roll = roller(11);
    for trial in 0..40 {
        let truth = random_grid(&mut roll, 4);
        let at = roll() % truth.len();
        let range = (roll() % 8) as f64 + 0.5 * (roll() % 2) as f64;
        let mut known = truth.same_size(Knowledge::Unknown);
        Sensor::shaped(range, true, SensorShape::Square).sense(
            &truth,
            &mut known,
            at,
            Heading::East,
            |_, _| {},
        );
        let (x0, y0) = truth.xy(at);
        let reach = range.floor() as i64;
        for c in 0..truth.len() {
            let (x, y) = truth.xy(c);
            let (dx, dy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
            let in_window = dx.abs() <= reach && dy.abs() <= reach;
            let clear = c == at
                || line_between(x0 as i64, y0 as i64, x as i64, y as i64)
                    .iter()
                    .all(|&(bx, by)| truth[truth.index(bx as usize, by as usize)] == Terrain::Free);
            assert_eq!(
                !known[c].is_unknown(),
                in_window && clear,
                "trial {trial}: ({x}, {y}) from ({x0}, {y0}), range {range}"
            );
        }
    }
    // The square holds the disc and its corners: (2r + 1)^2 cells.
    assert_eq!(
        Sensor::shaped(5.0, true, SensorShape::Square).footprint(),
        121
    );
}

/// The wall-surface rule, checked against its definition written out cell by cell: a free cell
/// needs a clear line; an obstacle needs every cell of its line from the first obstacle on to be an
/// obstacle. It sees all the first rule sees, and more only of obstacles.
#[test]
fn the_surface_rule_sees_what_its_definition_says() {
    let mut roll = roller(29);
    let mut more = 0;
    for trial in 0..40 {
        let truth = random_grid(&mut roll, 3);
        let at = roll() % truth.len();
        let range = 2.0 + (roll() % 7) as f64;
        let shape = [SensorShape::Disc, SensorShape::Square][roll() % 2];
        let mut surface = Sensor::shaped(range, true, shape).with_walls(WallRule::Surface);
        let mut first = Sensor::shaped(range, true, shape);
        let (mut by_surface, mut by_first) = (
            truth.same_size(Knowledge::Unknown),
            truth.same_size(Knowledge::Unknown),
        );
        surface.sense(&truth, &mut by_surface, at, Heading::East, |_, _| {});
        first.sense(&truth, &mut by_first, at, Heading::East, |_, _| {});
        let (x0, y0) = truth.xy(at);
        for c in 0..truth.len() {
            let (x, y) = truth.xy(c);
            let (dx, dy) = (x as isize - x0 as isize, y as isize - y0 as isize);
            let line: Vec<Terrain> = line_between(x0 as i64, y0 as i64, x as i64, y as i64)
                .iter()
                .map(|&(bx, by)| truth[truth.index(bx as usize, by as usize)])
                .collect();
            let first_obstacle = line.iter().position(|&t| t == Terrain::Obstacle);
            let seen = c == at
                || match first_obstacle {
                    None => true,
                    Some(k) => {
                        truth[c] == Terrain::Obstacle
                            && line[k..].iter().all(|&t| t == Terrain::Obstacle)
                    }
                };
            let want = in_range(shape, range, dx, dy) && seen;
            assert_eq!(
                !by_surface[c].is_unknown(),
                want,
                "trial {trial}: ({x}, {y})"
            );
            assert_eq!(surface.sees(&truth, at, Heading::East, c), want);
            if !by_first[c].is_unknown() {
                assert!(!by_surface[c].is_unknown());
            } else if want {
                assert_eq!(truth[c], Terrain::Obstacle);
                more += 1;
            }
        }
    }
    assert!(more > 0, "the rule never saw more than the first rule");
}

/// The sensor of a run's first kind.
fn for_run(config: &RunConfig, width: usize, height: usize) -> Sensor {
    Sensor::for_kind(config, &config.kinds()[0], 0, width, height)
}

/// A seeded roll for the random cases of these tests.
fn roller(mut seed: u64) -> impl FnMut() -> usize {
    move || {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        (seed >> 33) as usize
    }
}

/// A random grid of 5 to 24 cells a side, each cell an obstacle when its roll is a multiple of
/// `one_in`.
fn random_grid(roll: &mut impl FnMut() -> usize, one_in: usize) -> Grid<Terrain> {
    let (w, h) = (5 + roll() % 20, 5 + roll() % 20);
    let cells = (0..w * h)
        .map(|_| match roll() % one_in {
            0 => Terrain::Obstacle,
            _ => Terrain::Free,
        })
        .collect();
    Grid::from_vec(w, h, cells).unwrap()
}

/// A random free cell of `truth` (or cell 0 on a grid without one).
fn free_cell(roll: &mut impl FnMut() -> usize, truth: &Grid<Terrain>) -> usize {
    let free: Vec<usize> = (0..truth.len())
        .filter(|&c| truth[c] == Terrain::Free)
        .collect();
    free.get(roll() % free.len().max(1)).copied().unwrap_or(0)
}

/// The angle in degrees between the heading's direction and the offset `(dx, dy)`, from their dot
/// product (the sensor turns bearings instead).
fn degrees_off(heading: Heading, dx: f64, dy: f64) -> f64 {
    let (hx, hy) = (heading.angle().cos(), heading.angle().sin());
    let cos = (hx * dx + hy * dy) / dx.hypot(dy);
    cos.clamp(-1.0, 1.0).acos().to_degrees()
}

/// SPEC 13's field of view on SPEC 3's disc and square: a cell is sensed when SPEC 3 senses it and
/// its bearing lies within half the field of view of the heading (the robot's own cell always).
#[test]
fn the_field_of_view_sees_what_a_brute_force_bearing_check_sees() {
    let mut roll = roller(41);
    let mut narrowed = 0;
    for trial in 0..200 {
        let truth = random_grid(&mut roll, 4);
        let at = free_cell(&mut roll, &truth);
        let range = (roll() % 8) as f64 + 0.5 * (roll() % 2) as f64;
        let shape = [SensorShape::Disc, SensorShape::Square][roll() % 2];
        let fov = [30.0, 45.0, 90.0, 120.0, 180.0, 270.0, 359.0, 360.0][roll() % 8];
        let heading = Heading::ALL[roll() % 8];
        let mut sensor =
            Sensor::shaped(range, true, shape).with_field_of_view(FieldOfView::degrees(fov));
        let mut known = truth.same_size(Knowledge::Unknown);
        let mut calls = 0;
        sensor.sense(&truth, &mut known, at, heading, |_, _| calls += 1);
        let (x0, y0) = truth.xy(at);
        let mut sensed = 0;
        for c in 0..truth.len() {
            let (x, y) = truth.xy(c);
            let (dx, dy) = (x as i64 - x0 as i64, y as i64 - y0 as i64);
            let in_range = match shape {
                SensorShape::Disc => ((dx * dx + dy * dy) as f64) <= range * range + 1e-9,
                _ => dx.abs() as f64 <= range.floor() && dy.abs() as f64 <= range.floor(),
            };
            let clear = line_between(x0 as i64, y0 as i64, x as i64, y as i64)
                .iter()
                .all(|&(bx, by)| truth[truth.index(bx as usize, by as usize)] == Terrain::Free);
            let facing = c == at || degrees_off(heading, dx as f64, dy as f64) <= fov / 2.0 + 1e-7;
            let want = in_range && clear && facing;
            assert_eq!(
                !known[c].is_unknown(),
                want,
                "trial {trial}: ({x}, {y}) from ({x0}, {y0}) facing {heading:?}, fov {fov}, range {range}"
            );
            assert_eq!(sensor.sees(&truth, at, heading, c), want, "trial {trial}");
            sensed += want as usize;
            if in_range && clear && !facing {
                narrowed += 1;
            }
        }
        assert_eq!(calls, sensed, "each cell in view once");
        // All around, the sensor is SPEC 3's.
        let mut around = truth.same_size(Knowledge::Unknown);
        sensor.sense_around(&truth, &mut around, at, |_, _| {});
        let mut plain = truth.same_size(Knowledge::Unknown);
        Sensor::shaped(range, true, shape).sense(&truth, &mut plain, at, heading, |_, _| {});
        assert_eq!(around, plain, "trial {trial}");
    }
    assert!(
        narrowed > 1000,
        "the field of view hid too little: {narrowed}"
    );
}

/// The entry and exit of the segment from `o` along `u` into the slab `[lo, lo + 1]` of one axis.
fn slab(o: f64, u: f64, lo: f64) -> (f64, f64) {
    if u == 0.0 {
        match lo <= o && o <= lo + 1.0 {
            true => (f64::NEG_INFINITY, f64::INFINITY),
            false => (f64::INFINITY, f64::NEG_INFINITY),
        }
    } else {
        let (a, b) = ((lo - o) / u, (lo + 1.0 - o) / u);
        (a.min(b), a.max(b))
    }
}

/// What one beam senses, by its definition: every cell whose closed square the segment from the
/// robot's centre along `angle`, of length `range`, meets, up to the nearest meeting of an obstacle
/// (included) when obstacles block.
fn beam_by_definition(
    truth: &Grid<Terrain>,
    at: usize,
    angle: f64,
    range: f64,
    blocked: bool,
) -> Vec<usize> {
    let (x0, y0) = truth.xy(at);
    let (ox, oy) = (x0 as f64 + 0.5, y0 as f64 + 0.5);
    let (ux, uy) = (angle.cos(), angle.sin());
    let met: Vec<(usize, f64)> = (0..truth.len())
        .filter_map(|c| {
            let (x, y) = truth.xy(c);
            let (ex, xx) = slab(ox, ux, x as f64);
            let (ey, xy) = slab(oy, uy, y as f64);
            let (enter, exit) = (ex.max(ey).max(0.0), xx.min(xy));
            (enter <= exit + 1e-9 && enter <= range + 1e-9).then_some((c, enter))
        })
        .collect();
    let stop = met
        .iter()
        .filter(|&&(c, _)| blocked && c != at && truth[c] == Terrain::Obstacle)
        .map(|&(_, t)| t)
        .fold(f64::INFINITY, f64::min);
    met.into_iter()
        .filter(|&(_, t)| t <= stop + 1e-9)
        .map(|(c, _)| c)
        .collect()
}

/// SPEC 13's beams: N beams spread evenly over the field of view (all around: from the heading on),
/// each sensing the cells its centre line meets up to the first obstacle or the range; checked against
/// the segment met cell by cell, not walked.
#[test]
fn beams_see_what_a_brute_force_segment_check_sees() {
    let mut roll = roller(7);
    let (mut unseen_between, mut corners) = (0, 0);
    for trial in 0..300 {
        let one_in = 3 + roll() % 4;
        let truth = random_grid(&mut roll, one_in);
        let at = free_cell(&mut roll, &truth);
        let range = 1.0 + (roll() % 9) as f64 + 0.25 * (roll() % 4) as f64;
        let fov = [
            360.0,
            360.0,
            270.0,
            180.0,
            90.0,
            45.0,
            1.0 + (roll() % 359) as f64,
        ][roll() % 7];
        let beams = [1, 2, 3, 4, 8, 16, 24, 90, 360][roll() % 9] as u32;
        let blocked = !roll().is_multiple_of(5);
        let heading = Heading::ALL[roll() % 8];
        let settings = {
            let mut c = crate::Config::default();
            c.sensor.range = crate::config::Length::Cells(range);
            c.sensor.line_of_sight = blocked;
            c.sensor.sensor_fov = fov;
            c.sensor.sensor_beams = Some(beams);
            c.resolve(truth.len(), None).unwrap()
        };
        let mut sensor = for_run(&settings, truth.width(), truth.height());
        let mut known = truth.same_size(Knowledge::Unknown);
        let mut given = Vec::new();
        sensor.sense(&truth, &mut known, at, heading, |c, _| given.push(c));
        // The beams' angles, from the definition.
        let w = fov.to_radians();
        let angles: Vec<f64> = (0..beams)
            .map(|i| {
                let turn = match (fov == 360.0, beams) {
                    (true, _) => i as f64 * std::f64::consts::TAU / beams as f64,
                    (false, 1) => 0.0,
                    (false, n) => -w / 2.0 + i as f64 * w / (n - 1) as f64,
                };
                heading.angle() + turn
            })
            .collect();
        let mut want = vec![false; truth.len()];
        want[at] = true;
        for &a in &angles {
            for c in beam_by_definition(&truth, at, a, range, blocked) {
                want[c] = true;
            }
            let (ux, uy) = (a.cos(), a.sin());
            corners += ((ux.abs() - uy.abs()).abs() < 1e-12 && ux != 0.0) as usize;
        }
        for c in 0..truth.len() {
            let (x, y) = truth.xy(c);
            assert_eq!(
                !known[c].is_unknown(),
                want[c],
                "trial {trial}: ({x}, {y}) from {:?} facing {heading:?}, {beams} beams over {fov}, range {range}, blocked {blocked}",
                truth.xy(at)
            );
            assert_eq!(
                sensor.sees(&truth, at, heading, c),
                want[c],
                "trial {trial}: ({x}, {y})"
            );
            // A cell SPEC 3's disc senses, in the field of view, that no beam meets.
            let (dx, dy) = (
                x as f64 - truth.xy(at).0 as f64,
                y as f64 - truth.xy(at).1 as f64,
            );
            if !want[c]
                && dx.hypot(dy) <= range - 1.0
                && truth[c] == Terrain::Free
                && (fov == 360.0 || degrees_off(heading, dx, dy) < fov / 2.0)
            {
                unseen_between += 1;
            }
        }
        let mut sorted = given.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), given.len(), "trial {trial}: each cell once");
    }
    assert!(
        unseen_between > 100,
        "cells between beams went unsensed too rarely: {unseen_between}"
    );
    assert!(
        corners > 20,
        "too few beams through cell corners: {corners}"
    );
}

/// Beam dropout: each beam returns nothing with its chance, from the run's own stream: the same seed
/// drops the same beams, a scan senses a part of what the beams all see, and at 0.5 about half the
/// beams' own cells go.
#[test]
fn dropped_beams_sense_nothing_and_the_seed_decides_which() {
    let truth = Grid::new(41, 41, Terrain::Free);
    let at = truth.index(20, 20);
    let sensor_with = |dropout: f64, seed: u64| {
        let mut c = crate::Config::default();
        c.sensor.range = crate::config::Length::Cells(15.0);
        c.sensor.sensor_beams = Some(64);
        c.sensor.beam_dropout = dropout;
        c.seed = seed;
        for_run(&c.resolve(truth.len(), None).unwrap(), 41, 41)
    };
    let scan = |sensor: &mut Sensor| {
        let mut known = truth.same_size(Knowledge::Unknown);
        sensor.sense(&truth, &mut known, at, Heading::East, |_, _| {});
        (0..truth.len())
            .filter(|&c| !known[c].is_unknown())
            .collect::<Vec<_>>()
    };
    let all = scan(&mut sensor_with(0.0, 1));
    let (mut a, mut b, mut other) = (
        sensor_with(0.5, 1),
        sensor_with(0.5, 1),
        sensor_with(0.5, 2),
    );
    for _ in 0..5 {
        let (sa, sb, so) = (scan(&mut a), scan(&mut b), scan(&mut other));
        assert_eq!(sa, sb, "the same seed drops the same beams");
        assert_ne!(sa, so, "another seed drops others");
        assert!(sa.iter().all(|c| all.contains(c)));
        let share = sa.len() as f64 / all.len() as f64;
        assert!((0.2..0.8).contains(&share), "{share}");
    }
    // The beam (cell) at the far end of the heading, 15 cells east: met by exactly one beam.
    let far = truth.index(35, 20);
    assert!(all.contains(&far));
}

/// `scan_on_start`: a beam sensor turning in place casts as many beams to the full turn as its field
/// of view has to its width.
#[test]
fn a_narrow_beam_sensor_turning_in_place_covers_the_full_turn() {
    let truth = Grid::new(31, 31, Terrain::Free);
    let at = truth.index(15, 15);
    let make = |fov: f64, beams: u32| {
        let mut c = crate::Config::default();
        c.sensor.range = crate::config::Length::Cells(12.0);
        c.sensor.sensor_fov = fov;
        c.sensor.sensor_beams = Some(beams);
        for_run(&c.resolve(truth.len(), None).unwrap(), 31, 31)
    };
    let cells = |sensor: &mut Sensor, around: bool| {
        let mut known = truth.same_size(Knowledge::Unknown);
        match around {
            true => sensor.sense_around(&truth, &mut known, at, |_, _| {}),
            false => sensor.sense(&truth, &mut known, at, Heading::East, |_, _| {}),
        }
        known
    };
    // 90 degrees of 16 beams turning in place: 64 beams all around.
    assert_eq!(
        cells(&mut make(90.0, 16), true),
        cells(&mut make(360.0, 64), false)
    );
    let narrow = cells(&mut make(90.0, 16), false);
    let west = truth.index(5, 15);
    assert!(narrow[west].is_unknown() && !cells(&mut make(90.0, 16), true)[west].is_unknown());
}
