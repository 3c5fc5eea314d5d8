//! What the paper says of its environments (SPEC 10), and whether a study's figures agree.
//!
//! The paper gives its efficiencies in words (section 6). SPEC 10 turns them into statements about the
//! energy efficiency of each environment's shipped instance, judged on the study's means and their 95%
//! intervals:
//!
//! - a value "within 3 points" holds when the mean lies within 3 points of the paper's;
//! - a bound ("over 90%", "at least 77%") holds when the whole 95% interval lies beyond it, at every
//!   team size it names;
//! - a range ("77-90%") holds when the mean lies in it;
//! - "falling further after" holds when the mean at every larger team is below the mean at the last
//!   team size named.
//!
//! Time efficiency is reported beside them; only Random's 4-robot figure is a statement of its own.

use crate::summary::{Estimate, SummaryRow};
use swarmex_sim::envs::PaperEnv;

/// Which efficiency a statement is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// T_1 / (n T_n).
    Time,
    /// E_1 / E_n.
    Energy,
}

impl Measure {
    fn of(self, row: &SummaryRow) -> Option<Estimate> {
        match self {
            Measure::Time => row.time_efficiency,
            Measure::Energy => row.energy_efficiency,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Measure::Time => "time",
            Measure::Energy => "energy",
        }
    }
}

/// The kind of claim, with its numbers (efficiencies as fractions, 0.95 for 95%).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Claim {
    /// The mean at one team size lies within `within` of `value`.
    Near {
        /// The paper's value.
        value: f64,
        /// How far the mean may lie from it.
        within: f64,
    },
    /// The whole 95% interval lies above `bound` at every team size.
    Above {
        /// The bound.
        bound: f64,
    },
    /// The mean at one team size lies in `lo..=hi`.
    Between {
        /// The lowest value.
        lo: f64,
        /// The highest value.
        hi: f64,
    },
    /// The mean at every team size is below the mean at team size `after`.
    FallsAfter {
        /// The team size the others are compared with.
        after: usize,
    },
}

/// One statement of SPEC 10.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statement {
    /// The environment.
    pub env: PaperEnv,
    /// Time or energy efficiency.
    pub measure: Measure,
    /// The team sizes it is about.
    pub robots: (usize, usize),
    /// What it claims.
    pub claim: Claim,
    /// The paper's words or figure, for the table.
    pub paper: &'static str,
}

/// SPEC 10's statements, in its order.
pub const STATEMENTS: [Statement; 8] = [
    Statement {
        env: PaperEnv::Random,
        measure: Measure::Time,
        robots: (4, 4),
        claim: Claim::Near {
            value: 0.95,
            within: 0.03,
        },
        paper: "95% (within 3 points)",
    },
    Statement {
        env: PaperEnv::Random,
        measure: Measure::Energy,
        robots: (4, 4),
        claim: Claim::Near {
            value: 1.03,
            within: 0.03,
        },
        paper: "103% (within 3 points)",
    },
    Statement {
        env: PaperEnv::Random,
        measure: Measure::Energy,
        robots: (2, 7),
        claim: Claim::Above { bound: 0.90 },
        paper: "over 90%",
    },
    Statement {
        env: PaperEnv::Empty,
        measure: Measure::Energy,
        robots: (2, 7),
        claim: Claim::Above { bound: 0.90 },
        paper: "over 90%",
    },
    Statement {
        env: PaperEnv::Chamber,
        measure: Measure::Energy,
        robots: (2, 7),
        claim: Claim::Above { bound: 0.90 },
        paper: "over 90%",
    },
    Statement {
        env: PaperEnv::Maze,
        measure: Measure::Energy,
        robots: (2, 4),
        claim: Claim::Above { bound: 0.77 },
        paper: "about 80% (at least 77%)",
    },
    Statement {
        env: PaperEnv::Maze,
        measure: Measure::Energy,
        robots: (4, 4),
        claim: Claim::Between { lo: 0.77, hi: 0.90 },
        paper: "about 80% (77-90%)",
    },
    Statement {
        env: PaperEnv::Maze,
        measure: Measure::Energy,
        robots: (5, 10),
        claim: Claim::FallsAfter { after: 4 },
        paper: "falls further (below n = 4)",
    },
];

impl Statement {
    /// The statement's subject in words, e.g. "Random, 4 robots, time efficiency".
    pub fn subject(&self) -> String {
        let env = self.env.name();
        let mut name = env[..1].to_uppercase() + &env[1..];
        let (a, b) = self.robots;
        if a == b {
            name.push_str(&format!(", {a} robots"));
        } else {
            name.push_str(&format!(", {a}-{b} robots"));
        }
        format!("{name}, {} efficiency", self.measure.name())
    }

    /// Judges the statement on the summary rows of one map (its team sizes): what was measured, in
    /// words, and whether it holds (`None` when a team size it needs has no efficiency).
    pub fn judge(&self, rows: &[&SummaryRow]) -> (String, Option<bool>) {
        let at = |n: usize| {
            rows.iter()
                .find(|r| r.robots == n)
                .and_then(|r| self.measure.of(r))
        };
        let (a, b) = self.robots;
        let range: Option<Vec<(usize, Estimate)>> =
            (a..=b).map(|n| at(n).map(|e| (n, e))).collect();
        let Some(range) = range else {
            return ("n/a".into(), None);
        };
        let pct = |x: f64| 100.0 * x;
        let show = |e: Estimate| {
            if e.ci95.is_finite() {
                format!("{:.1}% ± {:.1}", pct(e.mean), pct(e.ci95))
            } else {
                format!("{:.1}%", pct(e.mean))
            }
        };
        match self.claim {
            Claim::Near { value, within } => {
                let e = range[0].1;
                (show(e), Some((e.mean - value).abs() <= within + 1e-12))
            }
            Claim::Between { lo, hi } => {
                let e = range[0].1;
                (show(e), Some((lo..=hi).contains(&e.mean)))
            }
            Claim::Above { bound } => {
                let (n, lowest) = range
                    .iter()
                    .copied()
                    .min_by(|x, y| (x.1.mean - x.1.ci95).total_cmp(&(y.1.mean - y.1.ci95)))
                    .expect("a range of team sizes is never empty");
                let lo = lowest.mean - lowest.ci95.max(0.0);
                let (min, max) = range
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                        (l.min(p.1.mean), h.max(p.1.mean))
                    });
                // Where every mean clears the bound but an interval does not, the interval decides:
                // more trials would narrow it.
                let undecided = lo <= bound && range.iter().all(|p| p.1.mean > bound);
                let note = match undecided {
                    true => format!(
                        " (every mean is over {:.0}%; the interval decides: more trials narrow it)",
                        pct(bound)
                    ),
                    false => String::new(),
                };
                (
                    format!(
                        "{:.1}% to {:.1}%; lowest interval {} at n = {n}{note}",
                        pct(min),
                        pct(max),
                        show(lowest)
                    ),
                    Some(lo > bound),
                )
            }
            Claim::FallsAfter { after } => {
                let Some(base) = at(after) else {
                    return ("n/a".into(), None);
                };
                let highest = range
                    .iter()
                    .map(|p| p.1.mean)
                    .fold(f64::NEG_INFINITY, f64::max);
                (
                    format!(
                        "{:.1}% at n = {after}; at most {:.1}% after",
                        pct(base.mean),
                        pct(highest)
                    ),
                    Some(highest < base.mean),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(energy: &[(usize, f64, f64)]) -> Vec<SummaryRow> {
        energy
            .iter()
            .map(|&(robots, mean, ci95)| SummaryRow {
                environment: "maze".into(),
                strategy: "tang-jarvis".into(),
                values: vec![],
                robots,
                runs: 200,
                incomplete: 0,
                steps: None,
                energy: None,
                time_efficiency: Some(Estimate {
                    mean: mean - 0.1,
                    ci95,
                }),
                energy_efficiency: Some(Estimate { mean, ci95 }),
                t90: None,
                overlap: None,
                comm: None,
                balance: None,
            })
            .collect()
    }

    #[test]
    fn statements_hold_by_their_rules() {
        let maze = rows(&[
            (2, 0.97, 0.01),
            (3, 0.88, 0.01),
            (4, 0.80, 0.016),
            (5, 0.72, 0.01),
            (6, 0.65, 0.01),
        ]);
        let refs: Vec<&SummaryRow> = maze.iter().collect();
        let judge = |i: usize| STATEMENTS[i].judge(&refs);
        assert_eq!(judge(5).1, Some(true));
        assert_eq!(judge(6), ("80.0% ± 1.6".to_string(), Some(true)));
        // Only 5 and 6 robots were run: "after" covers the team sizes 5-10 there are; 7-10 are missing.
        assert_eq!(judge(7).1, None);
        let short: Vec<&SummaryRow> = refs[..5]
            .iter()
            .copied()
            .filter(|r| r.robots <= 6)
            .collect();
        let falls = Statement {
            robots: (5, 6),
            ..STATEMENTS[7]
        };
        assert_eq!(
            falls.judge(&short),
            ("80.0% at n = 4; at most 72.0% after".into(), Some(true))
        );
        // A bound must clear the whole interval: 0.78 - 0.016 < 0.77 fails.
        let low = rows(&[(2, 0.97, 0.01), (3, 0.78, 0.016), (4, 0.80, 0.01)]);
        let low: Vec<&SummaryRow> = low.iter().collect();
        let (text, holds) = STATEMENTS[5].judge(&low);
        assert_eq!(holds, Some(false));
        assert!(
            text.contains("lowest interval 78.0% ± 1.6 at n = 3"),
            "{text}"
        );
        // Every mean clears 77%, so the interval alone decided, and the table says so.
        assert!(text.contains("the interval decides"), "{text}");
        let clear = rows(&[(2, 0.97, 0.01), (3, 0.88, 0.01), (4, 0.80, 0.01)]);
        let clear: Vec<&SummaryRow> = clear.iter().collect();
        assert!(!STATEMENTS[5].judge(&clear).0.contains("decides"));
        // Random's 4-robot time efficiency is 0.95 +- 0.03; rows put time at energy - 0.1.
        let random = rows(&[(4, 1.0805, 0.01)]);
        let random: Vec<&SummaryRow> = random.iter().collect();
        assert_eq!(STATEMENTS[0].judge(&random).1, Some(false));
        let random = rows(&[(4, 1.078, 0.01)]);
        let random: Vec<&SummaryRow> = random.iter().collect();
        assert_eq!(STATEMENTS[0].judge(&random).1, Some(true));
        assert_eq!(STATEMENTS[0].subject(), "Random, 4 robots, time efficiency");
        assert_eq!(
            STATEMENTS[4].subject(),
            "Chamber, 2-7 robots, energy efficiency"
        );
    }
}
