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
