//! Families of generated maps: the spread of the efficiencies over the instances of one generator, and
//! how they move with one of its parameters.
//!
//! A family is every map of an experiment named by a recipe that is the same but for its seed
//! (`maze?seed=1&corridor=2`, `maze?seed=2&corridor=2`, ...). Each instance's efficiency is its own mean
//! over its trials; a family's row gives the mean of those instance means and their 5th and 95th
//! percentiles (linear interpolation between order statistics), so that a reader sees how much one
//! instance can differ from another of the same shape.

use crate::summary::{Estimate, SummaryRow};
use swarmex_sim::envs::{NamedMap, PaperEnv, Recipe};

/// The maps of one family, in the experiment's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// The recipe without its seed, e.g. `maze?corridor=2` (just `maze` for the generator's defaults).
    pub name: String,
    /// The environment.
    pub env: PaperEnv,
    /// Every parameter's value, defaults included, in the generator's key order (no seed).
    pub params: Vec<(&'static str, String)>,
    /// The instances' map names.
    pub maps: Vec<String>,
}

/// Groups the experiment's generated maps (those named by a recipe; shipped maps and files belong to
/// none) into families, in order of first appearance.
pub fn families(maps: &[String]) -> Vec<Family> {
    let mut out: Vec<Family> = Vec::new();
    for map in maps {
        let Ok(Some(NamedMap::Generated(recipe))) = NamedMap::parse(map) else {
            continue;
        };
        let name = recipe.family();
        match out.iter_mut().find(|f| f.name == name) {
            Some(f) => f.maps.push(map.clone()),
            None => out.push(Family {
                params: params(&recipe),
                env: recipe.env(),
                name,
                maps: vec![map.clone()],
            }),
        }
    }
    out
}

/// Every key's value but the seed's.
fn params(recipe: &Recipe) -> Vec<(&'static str, String)> {
    recipe
        .env()
        .keys()
        .filter(|k| k.key != "seed")
        .filter_map(|k| recipe.value(k.key).map(|v| (k.key, v)))
        .collect()
}

/// The distribution of one measure over a family's instances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The mean of the instance means.
    pub mean: f64,
    /// Their 5th percentile.
    pub p5: f64,
    /// Their 95th percentile.
    pub p95: f64,
    /// How many instances had a value.
    pub instances: usize,
}

impl Spread {
    /// The spread of `values`, or `None` for none.
    pub fn of(values: &[f64]) -> Option<Spread> {
        if values.is_empty() {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        Some(Spread {
            mean: sorted.iter().sum::<f64>() / sorted.len() as f64,
            p5: percentile(&sorted, 0.05),
            p95: percentile(&sorted, 0.95),
            instances: sorted.len(),
        })
    }
}

impl Spread {
    /// The spread of an efficiency in percent, `mean (p5-p95)`, or nothing for none.
    pub fn percent(spread: Option<Spread>) -> String {
        spread.map_or(String::new(), |s| {
            format!(
                "{:.1} ({:.1}-{:.1})",
                100.0 * s.mean,
                100.0 * s.p5,
                100.0 * s.p95
            )
        })
    }
}

/// The `q` quantile of sorted values, interpolating linearly between order statistics (R's type 7).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// One family's efficiencies at one team size (and strategy and swept values).
#[derive(Clone, Debug, PartialEq)]
pub struct SpreadRow {
    /// The family's name.
    pub family: String,
    /// The strategy.
    pub strategy: String,
    /// The swept values, in sweep order.
    pub values: Vec<String>,
    /// Team size.
    pub robots: usize,
    /// Time efficiency over the instances.
    pub time: Option<Spread>,
    /// Energy efficiency over the instances.
    pub energy: Option<Spread>,
}

/// The spread of each family's efficiencies, per strategy, swept values and team size, from the summary
/// rows of its instances.
pub fn spread(families: &[Family], rows: &[SummaryRow]) -> Vec<SpreadRow> {
    let mut out: Vec<SpreadRow> = Vec::new();
    for family in families {
        for row in rows.iter().filter(|r| family.maps.contains(&r.environment)) {
            let same = |s: &SpreadRow| {
                s.family == family.name
                    && s.strategy == row.strategy
                    && s.values == row.values
                    && s.robots == row.robots
            };
            if out.iter().any(same) {
                continue;
            }
            let of = |f: fn(&SummaryRow) -> Option<Estimate>| {
                let means: Vec<f64> = rows
                    .iter()
                    .filter(|r| {
                        family.maps.contains(&r.environment)
                            && r.strategy == row.strategy
                            && r.values == row.values
                            && r.robots == row.robots
                    })
                    .filter_map(|r| f(r).map(|e| e.mean))
                    .collect();
                Spread::of(&means)
            };
            out.push(SpreadRow {
                family: family.name.clone(),
                strategy: row.strategy.clone(),
                values: row.values.clone(),
                robots: row.robots,
                time: of(|r| r.time_efficiency),
                energy: of(|r| r.energy_efficiency),
            });
        }
    }
    out
}

/// The spread table as Markdown: per family, a line per team size with the mean and the 5th-95th
/// percentile range of the instance means, time then energy efficiency, in percent.
pub fn spread_markdown(rows: &[SpreadRow]) -> String {
    let mut out = String::new();
    let mut last: Option<(&str, &str, &[String])> = None;
    let show = Spread::percent;
    for r in rows {
        let key = (r.family.as_str(), r.strategy.as_str(), r.values.as_slice());
        if last != Some(key) {
            let instances = r.time.or(r.energy).map_or(0, |s| s.instances);
            let mut title = format!("\n### {} · {}", r.family, r.strategy);
            if !r.values.is_empty() {
                title.push_str(&format!(" · {}", r.values.join(" ")));
            }
            out.push_str(&format!(
                "{title}\n\n{instances} instances; mean of the instance means, (5th-95th percentile).\n\n\
                 | robots | time eff. % | energy eff. % |\n|---:|---:|---:|\n"
            ));
            last = Some(key);
        }
        out.push_str(&format!(
            "| {} | {} | {} |\n",
            r.robots,
            show(r.time),
            show(r.energy)
        ));
    }
    out
}

/// The spread table as CSV.
pub fn spread_csv(rows: &[SpreadRow]) -> String {
    let mut out = String::from(
        "family,strategy,values,robots,instances,time_mean,time_p5,time_p95,energy_mean,energy_p5,energy_p95\n",
    );
    let cells = |s: Option<Spread>| match s {
        Some(s) => format!("{:.4},{:.4},{:.4}", s.mean, s.p5, s.p95),
        None => ",,".into(),
    };
    for r in rows {
        let instances = r.time.or(r.energy).map_or(0, |s| s.instances);
        out.push_str(&format!(
            "\"{}\",{},\"{}\",{},{},{},{}\n",
            r.family,
            r.strategy,
            r.values.join(" "),
            r.robots,
            instances,
            cells(r.time),
            cells(r.energy)
        ));
    }
    out
}

/// How a family's efficiency moves with one parameter, the others held: one line per team size.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapePanel {
    /// The environment.
    pub env: PaperEnv,
    /// The parameter on the x axis.
    pub param: &'static str,
    /// The other parameters that differ between this parameter's panels, as `key=value` text (empty when
    /// only one panel).
    pub held: String,
    /// The strategy.
    pub strategy: String,
    /// One line per team size.
    pub lines: Vec<ShapeLine>,
}

/// One team size's line of a shape panel.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeLine {
    /// Team size.
    pub robots: usize,
    /// The points, in increasing value of the parameter.
    pub points: Vec<ShapePoint>,
}

/// One family on a shape panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapePoint {
    /// The parameter's value.
    pub value: f64,
    /// Time efficiency over the family's instances.
    pub time: Option<Spread>,
    /// Energy efficiency over the family's instances.
    pub energy: Option<Spread>,
}

/// Families that share the values of every parameter but one, with that one's value.
struct Group<'a> {
    others: Vec<(&'static str, String)>,
    members: Vec<(&'a Family, f64)>,
}

/// Reads a parameter value as a number: a number, or the middle of a range `LO-HI`.
fn numeric(value: &str) -> Option<f64> {
    value.parse().ok().or_else(|| {
        let (a, b) = value.split_once('-')?;
        Some((a.parse::<f64>().ok()? + b.parse::<f64>().ok()?) / 2.0)
    })
}

/// Every parameter that two or more families of one environment differ in alone, with a panel for each
/// setting of the parameters held: the data of the shape charts. Only families with numeric values of
/// the parameter take part.
pub fn shape_panels(families: &[Family], spread: &[SpreadRow]) -> Vec<ShapePanel> {
    let mut out = Vec::new();
    for env in PaperEnv::ALL {
        let here: Vec<&Family> = families.iter().filter(|f| f.env == env).collect();
        for key in env.keys().map(|k| k.key).filter(|&k| k != "seed") {
            let groups = groups_along(&here, key);
            // The held parameters that differ between the groups name the panels.
            let varying: Vec<&str> = groups
                .first()
                .map(|first| {
                    first
                        .others
                        .iter()
                        .filter(|kv| groups.iter().any(|g| !g.others.contains(kv)))
                        .map(|(k, _)| *k)
                        .collect()
                })
                .unwrap_or_default();
            for group in groups {
                let held = group
                    .others
                    .iter()
                    .filter(|(k, _)| varying.contains(k))
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect::<Vec<_>>()
                    .join(" ");
                let of_group = |r: &&SpreadRow| group.members.iter().any(|m| m.0.name == r.family);
                let mut strategies: Vec<&str> = Vec::new();
                for r in spread.iter().filter(of_group) {
                    if !strategies.contains(&r.strategy.as_str()) {
                        strategies.push(&r.strategy);
                    }
                }
                for strategy in strategies {
                    let mut sizes: Vec<usize> = spread
                        .iter()
                        .filter(of_group)
                        .filter(|r| r.strategy == strategy)
                        .map(|r| r.robots)
                        .collect();
                    sizes.sort_unstable();
                    sizes.dedup();
                    let lines = sizes
                        .into_iter()
                        .map(|robots| ShapeLine {
                            robots,
                            points: group
                                .members
                                .iter()
                                .filter_map(|(f, value)| {
                                    let r = spread.iter().find(|r| {
                                        r.family == f.name
                                            && r.strategy == strategy
                                            && r.robots == robots
                                    })?;
                                    Some(ShapePoint {
                                        value: *value,
                                        time: r.time,
                                        energy: r.energy,
                                    })
                                })
                                .collect(),
                        })
                        .collect();
                    out.push(ShapePanel {
                        env,
                        param: key,
                        held: held.clone(),
                        strategy: strategy.into(),
                        lines,
                    });
                }
            }
        }
    }
    out
}

/// The families grouped by the values of every parameter but `key`, each group's members in increasing
/// value of `key`; only groups with two values or more.
fn groups_along<'a>(families: &[&'a Family], key: &str) -> Vec<Group<'a>> {
    let mut groups: Vec<Group> = Vec::new();
    for &f in families {
        let Some(x) = f
            .params
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, v)| numeric(v))
        else {
            continue;
        };
        let others: Vec<(&'static str, String)> = f
            .params
            .iter()
            .filter(|(k, _)| *k != key)
            .cloned()
            .collect();
        match groups.iter_mut().find(|g| g.others == others) {
            Some(g) => g.members.push((f, x)),
            None => groups.push(Group {
                others,
                members: vec![(f, x)],
            }),
        }
    }
    for g in &mut groups {
        g.members.sort_by(|a, b| a.1.total_cmp(&b.1));
    }
    groups.retain(|g| g.members.windows(2).any(|w| w[0].1 != w[1].1));
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(map: &str, robots: usize, time: f64, energy: f64) -> SummaryRow {
        let e = |mean| Some(Estimate { mean, ci95: 0.01 });
        SummaryRow {
            environment: map.into(),
            strategy: "tang-jarvis".into(),
            values: vec![],
            robots,
            runs: 10,
            incomplete: 0,
            steps: None,
            energy: None,
            time_efficiency: e(time),
            energy_efficiency: e(energy),
            t90: None,
            overlap: None,
            comm: None,
            balance: None,
        }
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let xs: Vec<f64> = (1..=20).map(f64::from).collect();
        // h = 19 q: the 5th percentile sits 0.95 of the way from the 1st value to the 2nd.
        assert!((percentile(&xs, 0.05) - 1.95).abs() < 1e-12);
        assert!((percentile(&xs, 0.95) - 19.05).abs() < 1e-12);
        assert_eq!(percentile(&[3.0], 0.95), 3.0);
        let s = Spread::of(&[0.9, 0.7, 0.8]).unwrap();
        assert!(
            (s.mean - 0.8).abs() < 1e-12
                && (s.p5 - 0.71).abs() < 1e-12
                && (s.p95 - 0.89).abs() < 1e-12
        );
        assert_eq!(Spread::of(&[]), None);
    }

    #[test]
    fn families_group_instances_and_panels_follow_one_parameter() {
        let maps: Vec<String> = [
            "maze?seed=1&corridor=2",
            "maze?seed=2&corridor=2",
            "maze?seed=1&corridor=3",
            "maze?seed=2&corridor=3",
            "maze?seed=1&corridor=3&loops=0.1",
            "maze",
            "maps/x.txt",
        ]
        .map(String::from)
        .to_vec();
        let fams = families(&maps);
        let names: Vec<&str> = fams.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "maze?corridor=2",
                "maze?corridor=3",
                "maze?corridor=3&loops=0.1"
            ]
        );
        assert_eq!(fams[0].maps.len(), 2);
        let rows = vec![
            row("maze?seed=1&corridor=2", 4, 0.40, 0.80),
            row("maze?seed=2&corridor=2", 4, 0.50, 0.90),
            row("maze?seed=1&corridor=3", 4, 0.60, 1.00),
            row("maze?seed=2&corridor=3", 4, 0.60, 1.00),
            row("maze?seed=1&corridor=3&loops=0.1", 4, 0.70, 1.10),
            row("maze", 4, 0.0, 0.0),
        ];
        let spread = spread(&fams, &rows);
        assert_eq!(spread.len(), 3);
        let first = spread[0].energy.unwrap();
        assert!((first.mean - 0.85).abs() < 1e-12 && first.instances == 2);
        assert!((first.p5 - 0.805).abs() < 1e-12 && (first.p95 - 0.895).abs() < 1e-12);
        let md = spread_markdown(&spread);
        assert!(
            md.contains("### maze?corridor=2 · tang-jarvis")
                && md.contains("| 4 | 45.0 (40.5-49.5) | 85.0 (80.5-89.5) |"),
            "{md}"
        );
        assert!(spread_csv(&spread)
            .contains("\"maze?corridor=2\",tang-jarvis,\"\",4,2,0.4500,0.4050,0.4950,0.8500"));
        let panels = shape_panels(&fams, &spread);
        // corridor varies at loops = 0 (2 and 3); loops varies at corridor = 3 (0 and 0.1).
        let keys: Vec<(&str, &str)> = panels.iter().map(|p| (p.param, p.held.as_str())).collect();
        assert_eq!(keys, [("corridor", ""), ("loops", "")]);
        assert_eq!(panels[0].lines[0].robots, 4);
        let xs: Vec<f64> = panels[0].lines[0].points.iter().map(|p| p.value).collect();
        assert_eq!(xs, [2.0, 3.0]);
        assert_eq!(numeric("2-3"), Some(2.5));
    }
}
