//! One module per subcommand; `study` holds what the experiment commands share.

pub mod bench;
pub mod compare;
pub mod figures;
pub mod generate;
pub mod maps;
pub mod merge;
pub mod plan;
pub mod reproduce;
pub mod run;
pub mod serve;
mod study;
pub mod sweep;

/// Notes the simulation's moment in `animation`: the shared map, each robot with its target, and the
/// marks (`targets` is scratch space kept between calls).
pub fn observe(
    animation: &mut swarmex_render::animation::Animation,
    sim: &swarmex_sim::Simulation,
    targets: &mut Vec<Option<usize>>,
) {
    let w = sim.world();
    let courses = sim.courses();
    targets.clear();
    targets.extend((0..courses.len()).map(|r| courses.target(r)));
    animation.observe(
        w.steps,
        &w.known,
        &w.positions,
        targets,
        w.goal.known_fraction(),
        &marks(w),
    );
}

/// What the pictures of a moment mark: the links of the last exchange and the failed robots.
pub fn marks(world: &swarmex_sim::World) -> swarmex_render::Marks {
    swarmex_render::Marks {
        links: world
            .comm
            .as_ref()
            .map(|net| net.links.pairs.clone())
            .unwrap_or_default(),
        failed: (0..world.robots.len())
            .filter(|&r| world.robots[r].failed.is_some())
            .collect(),
    }
}
