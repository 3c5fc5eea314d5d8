//! `check = true`: it changes no run, and it catches a planner that is not SPEC 5's (the rules on moves,
//! cells and counters are tested on hand-broken worlds in the crate's `audit` module).

use crate::config;
use rand::RngCore;
use swarmex_sim::envs::PaperEnv;
use swarmex_sim::{Config, End, Plan, Simulation, Strategy, TangJarvis, TeamView};

fn report_json(env: PaperEnv, config: &Config) -> serde_json::Value {
    let mut report = Simulation::new(env.shipped(), config).unwrap().run();
    report.config.schedule.check = false;
    serde_json::to_value(report).unwrap()
}

#[test]
fn checking_changes_no_run() {
    let variants = [
        config(&[]),
        config(&[("strategy", "minpos"), ("robots", "6")]),
        config(&[("strategy", "mmpf"), ("robots", "3")]),
        config(&[
            ("criterion", "time"),
            ("selection", "nearest-own"),
            ("robots", "7"),
        ]),
        config(&[("motion", "4"), ("replan_every", "3")]),
        config(&[("comm_range", "6"), ("robots", "5")]),
        config(&[("failure_rate", "0.01"), ("robots", "8")]),
        config(&[
            ("comm_range", "8"),
            ("failure_rate", "0.01"),
            ("robots", "16"),
        ]),
        config(&[("robots_share_cells", "true"), ("congestion", "false")]),
    ];
    for (k, base) in variants.iter().enumerate() {
        for env in PaperEnv::ALL {
            let plain = Config {
                seed: k as u64,
                ..base.clone()
            };
            let mut checked = plain.clone();
            checked.schedule.check = true;
            let (a, b) = (report_json(env, &plain), report_json(env, &checked));
            assert_ne!(b["reason"], "check-failed", "{env} {k}: {}", b["violation"]);
            assert_eq!(a, b, "{env}, variant {k}");
        }
    }
}

/// Tang-Jarvis with one change at its first planning moment.
struct Altered {
    inner: TangJarvis,
    planned: u32,
    change: fn(&TeamView<'_>, &mut [Plan]),
}

impl Strategy for Altered {
    fn plan(&mut self, view: &TeamView<'_>, rng: &mut dyn RngCore, plans: &mut [Plan]) {
        self.inner.plan(view, rng, plans);
        if self.planned == 0 {
            (self.change)(view, plans);
        }
        self.planned += 1;
    }
}

fn run_altered(change: fn(&TeamView<'_>, &mut [Plan])) -> (Option<End>, String) {
    let config = config(&[("check", "true"), ("robots", "3")]);
    let settings = config.resolve(2500, None).unwrap();
    let strategy = Altered {
        inner: TangJarvis::new(settings.tang_jarvis),
        planned: 0,
        change,
    };
    let mut sim =
        Simulation::with_strategy(PaperEnv::Empty.shipped(), &settings, Box::new(strategy))
            .unwrap();
    sim.run();
    let found = sim.violation().map(|v| v.to_string()).unwrap_or_default();
    (sim.end(), found)
}

#[test]
fn a_planner_that_is_not_spec_5_is_caught() {
    // Robot 0 stays although SPEC 5 gives it a target.
    let (end, found) = run_altered(|_, plans| plans[0].stay(false));
    assert_eq!(end, Some(End::CheckFailed));
    assert!(
        found.starts_with(
            "check failed at step 1: the planner differs from SPEC 5 read literally: robot 0"
        ),
        "{found}"
    );
}
