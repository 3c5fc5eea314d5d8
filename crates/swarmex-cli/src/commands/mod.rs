//! One module per subcommand; `study` holds what the experiment commands share.

pub mod bag;
pub mod bench;
pub mod compare;
pub mod figures;
pub mod generate;
pub mod maps;
pub mod merge;
pub mod plan;
pub mod recorded;
pub mod reproduce;
pub mod ros;
pub mod run;
pub mod serve;
pub mod slurm;
pub mod status;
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
        &marks(sim),
    );
}

/// What the pictures of a moment mark: the links of the last exchange, the failed robots, each
/// robot's sensor where it has a field of view or beams, and the kinds of a team of kinds.
pub fn marks(sim: &swarmex_sim::Simulation) -> swarmex_render::Marks {
    let world = sim.world();
    let views = sim.sensor_views().into_iter().map(|v| {
        v.map(|v| swarmex_render::ViewMark {
            heading: v.heading as f32,
            fov: v.fov as f32,
            range: v.range as f32,
            rays: v.rays.iter().map(|&(a, l)| (a as f32, l as f32)).collect(),
        })
    });
    let (kinds, kind_names) = sim.config().named_kinds().unwrap_or_default();
    swarmex_render::Marks {
        views: views.collect(),
        kinds,
        kind_names,
        links: world
            .comm
            .as_ref()
            .map(|net| net.links.pairs.clone())
            .unwrap_or_default(),
        failed: (0..world.robots.len())
            .filter(|&r| world.robots[r].failed.is_some())
            .collect(),
        base: world
            .comm
            .as_ref()
            .and_then(|net| net.base())
            .map(|(_, cell)| cell),
    }
}

/// What a trajectories picture's legend and labels show: the cells' colours, each robot's colour and
/// letter at its start, the end marks (links, failed robots) when the picture has them. `trails` are in
/// the cells of a picture `width` cells wide drawn at `px` pixels a cell.
pub fn trajectory_legend(
    trails: &[Vec<usize>],
    width: usize,
    px: u32,
    marks: &swarmex_render::Marks,
) -> (
    swarmex_render::figures::Legend,
    Vec<swarmex_render::figures::Label>,
) {
    use swarmex_render::figures::{robot_label, Label, Legend};
    let labels = trails
        .iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let &start = t.first()?;
            let (x, y) = (start % width, start / width);
            Some(Label {
                text: robot_label(i),
                at: ((x as f32 + 0.5) * px as f32, (y as f32 + 0.5) * px as f32),
            })
        })
        .collect();
    let mut keys = vec![
        (Some(swarmex_render::FREE), "free".to_string()),
        (Some(swarmex_render::OBSTACLE), "obstacle".to_string()),
        (
            Some(swarmex_render::UNKNOWN_FREE),
            "never sensed".to_string(),
        ),
    ];
    keys.extend((0..trails.len()).map(|i| {
        let colour = swarmex_render::robot_colour(i);
        (Some(colour), format!("robot {}", robot_label(i)))
    }));
    if !marks.links.is_empty() {
        keys.push((
            Some(swarmex_render::LINK),
            "straight lines: the last links".to_string(),
        ));
    }
    if !marks.failed.is_empty() {
        keys.push((Some(swarmex_render::FAILED), "crossed: failed".to_string()));
    }
    if !marks.kind_names.is_empty() {
        keys.push((None, format!("at the end: {}", marks.kinds_legend())));
    }
    if marks.views.iter().any(Option::is_some) {
        keys.push((
            None,
            "wedges and rays: the field of view and beams at the end".to_string(),
        ));
    }
    keys.push((
        None,
        "discs: large at the start, small at the end".to_string(),
    ));
    (Legend::Keys(keys), labels)
}

/// How a run ended, as picture titles and summaries say it: `complete after N steps`, or `incomplete
/// after N steps (REASON)`.
pub fn outcome(report: &swarmex_sim::Report) -> String {
    match report.reason {
        None => format!("complete after {} steps", report.steps),
        Some(reason) => format!("incomplete after {} steps ({reason})", report.steps),
    }
}

/// A run's trajectories picture as `run --png` and `figures` draw it: `raster` (the map `width` cells
/// wide, drawn at `px` pixels a cell, with `trails` in its cells) with the end's marks, under a title
/// naming the team, strategy, map and outcome, above the legend.
pub fn framed_trajectories(
    mut raster: swarmex_render::image::RgbImage,
    width: usize,
    trails: &[Vec<usize>],
    px: u32,
    marks: &swarmex_render::Marks,
    config: &swarmex_sim::RunConfig,
    outcome: &str,
) -> swarmex_render::image::RgbImage {
    swarmex_render::mark_trajectories(&mut raster, width, trails, px, marks);
    let (legend, labels) = trajectory_legend(trails, width, px, marks);
    let title = format!(
        "Trajectories: {} robots ({}) on {}, {outcome}",
        trails.len(),
        config.strategy,
        config.map
    );
    swarmex_render::figures::frame(&raster, &title, &legend, &labels)
}
