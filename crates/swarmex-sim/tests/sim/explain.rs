//! `explain` (each robot's Self-Map, Others-Map and candidates, the direct way) agrees with the planner
//! that the simulator runs, moment by moment.

use swarmex_sim::envs::PaperEnv;
use swarmex_sim::strategy::{self, explain};
use swarmex_sim::{rng_for, Config, Plan, Simulation, Stream, TeamView};

#[test]
fn the_planner_takes_the_largest_gap_that_explain_finds() {
    let mut checked = 0;
    for env in PaperEnv::ALL {
        for robots in [1, 2, 5] {
            let config = Config {
                robots,
                seed: 3,
                ..Config::default()
            };
            let mut sim = Simulation::new(env.shipped(), &config).unwrap();
            let mut planner = strategy::from_config(sim.config());
            for _ in 0..40 {
                let w = sim.world();
                let view = TeamView {
                    known: &w.known,
                    positions: &w.positions,
                    ids: &TeamView::identity(w.positions.len()),
                    corners: config.motion.corners(),
                    robots_share_cells: config.motion.robots_share_cells,
                    window: swarmex_sim::window::Window::whole(w.known.width(), w.known.height()),
                    closed: None,
                    own_sensing: None,
                };
                let mut plans = vec![Plan::default(); robots];
                planner.plan(&view, &mut rng_for(0, Stream::Strategy), &mut plans);
                for (i, plan) in plans.iter().enumerate() {
                    let e = explain(&view, i);
                    let best = e
                        .candidates
                        .iter()
                        .filter_map(|&c| e.gap(c))
                        .fold(f64::NEG_INFINITY, f64::max);
                    match plan.target {
                        None => assert!(
                            e.candidates.is_empty(),
                            "{env:?}: robot {i} stays with candidates"
                        ),
                        Some(t) => {
                            let gap = e
                                .gap(t)
                                .unwrap_or_else(|| panic!("{env:?}: target {t} is no candidate"));
                            assert!(
                                gap == best || (best - gap).abs() <= 1e-9,
                                "{env:?}: gap {gap} < {best}"
                            );
                            // Among equal gaps, the nearest.
                            let nearest = e
                                .candidates
                                .iter()
                                .filter(|&&c| {
                                    e.gap(c)
                                        .is_some_and(|g| g == best || (best - g).abs() <= 1e-9)
                                })
                                .map(|&c| e.self_map[c])
                                .min()
                                .unwrap();
                            assert_eq!(e.self_map[t], nearest);
                            assert!(!plan.fallback);
                            checked += 1;
                        }
                    }
                }
                if sim.step().is_some() {
                    break;
                }
            }
        }
    }
    assert!(checked > 500, "{checked} plans checked");
}
