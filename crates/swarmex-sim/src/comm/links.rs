//! Who hears whom: the links between working robots and their connected components (SPEC 11).

use crate::sensor::clear_between;
use swarmex_grid::{Grid, Terrain};

/// The links of one moment: which working robots are in range of each other, and the components they
/// form. Robots are named by their number in the team.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Links {
    /// Each linked pair `(a, b)` with `a < b`, in ascending order.
    pub pairs: Vec<(usize, usize)>,
    /// Each robot's component, named by its smallest member; `None` for a failed robot.
    pub component: Vec<Option<usize>>,
    /// Each robot's directly linked robots, ascending.
    pub neighbours: Vec<Vec<usize>>,
}

/// The rule that links two robots: a range, and whether walls cut the line between them.
#[derive(Clone, Copy, Debug)]
pub struct LinkRule {
    /// The largest Euclidean distance between cell centres, in cells (may be infinite).
    pub range: f64,
    /// Whether a ground-truth obstacle strictly between the two centres cuts the link.
    pub line_of_sight: bool,
}

impl LinkRule {
    /// Returns true when robots on cells `a` and `b` of `truth` are linked.
    pub fn links(&self, truth: &Grid<Terrain>, a: usize, b: usize) -> bool {
        let (ax, ay) = truth.xy(a);
        let (bx, by) = truth.xy(b);
        let (dx, dy) = (ax.abs_diff(bx) as f64, ay.abs_diff(by) as f64);
        // The same tolerance as the sensor's range, so that a range of 5 reaches (3, 4) exactly.
        (dx * dx + dy * dy <= self.range * self.range + 1e-9)
            && (!self.line_of_sight || clear_between(truth, a, b))
    }
}

impl Links {
    /// Computes the links among the working nodes (`working[i]`) standing on `positions`; `holds` is
    /// asked, pair by pair in ascending order, whether a link the rule makes survives this step (a
    /// lossy link's draw).
    pub fn compute(
        &mut self,
        truth: &Grid<Terrain>,
        positions: &[usize],
        working: &[bool],
        rule: LinkRule,
        mut holds: impl FnMut() -> bool,
    ) {
        let n = positions.len();
        self.pairs.clear();
        for a in (0..n).filter(|&a| working[a]) {
            for b in (a + 1..n).filter(|&b| working[b]) {
                if rule.links(truth, positions[a], positions[b]) && holds() {
                    self.pairs.push((a, b));
                }
            }
        }
        self.connect(working);
    }

    /// Drops the links of the nodes that no longer work (after failures): the links of the moment are
    /// those of the last exchange among the nodes still working.
    pub fn retain_working(&mut self, working: &[bool]) {
        self.pairs.retain(|&(a, b)| working[a] && working[b]);
        self.connect(working);
    }

    /// Derives the neighbours and components from the pairs.
    fn connect(&mut self, working: &[bool]) {
        let n = working.len();
        self.neighbours.resize_with(n, Vec::new);
        self.neighbours.iter_mut().for_each(Vec::clear);
        for &(a, b) in &self.pairs {
            self.neighbours[a].push(b);
            self.neighbours[b].push(a);
        }
        // Components by union-find, each named by its smallest member.
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for &(a, b) in &self.pairs {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            parent[hi] = lo;
        }
        self.component.clear();
        for (i, &works) in working.iter().enumerate().take(n) {
            let r = root(&mut parent, i);
            self.component.push(works.then_some(r));
        }
    }

    /// Returns the components of the working robots (a robot with no link is one alone), each as its
    /// members in ascending order, ordered by their smallest member.
    pub fn groups(&self) -> Vec<Vec<usize>> {
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut slot = vec![usize::MAX; self.component.len()];
        for (i, c) in self.component.iter().enumerate() {
            let Some(c) = *c else { continue };
            if slot[c] == usize::MAX {
                slot[c] = groups.len();
                groups.push(Vec::new());
            }
            groups[slot[c]].push(i);
        }
        groups
    }

    /// Returns true when robot `i` is linked to at least one other robot.
    pub fn in_contact(&self, i: usize) -> bool {
        !self.neighbours[i].is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::ascii;

    fn rule(range: f64, line_of_sight: bool) -> LinkRule {
        LinkRule {
            range,
            line_of_sight,
        }
    }

    #[test]
    fn the_range_is_inclusive() {
        let truth =
            ascii::parse("..........\n..........\n..........\n..........\n..........\n").unwrap();
        let (a, b) = (truth.index(0, 0), truth.index(3, 4));
        assert!(rule(5.0, false).links(&truth, a, b));
        assert!(!rule(4.999, false).links(&truth, a, b));
        assert!(rule(f64::INFINITY, false).links(&truth, a, b));
        assert!(rule(0.0, false).links(&truth, a, a));
        assert!(!rule(0.0, false).links(&truth, a, truth.index(1, 0)));
    }

    #[test]
    fn a_wall_between_cuts_the_link_only_with_line_of_sight() {
        let truth = ascii::parse(".....\n..#..\n.....\n").unwrap();
        let (a, b) = (truth.index(0, 1), truth.index(4, 1));
        assert!(rule(10.0, false).links(&truth, a, b));
        assert!(!rule(10.0, true).links(&truth, a, b));
        assert!(!rule(10.0, true).links(&truth, b, a), "symmetric");
        assert!(rule(10.0, true).links(&truth, truth.index(0, 0), truth.index(4, 0)));
    }

    #[test]
    fn relay_chains_are_one_component() {
        let truth = ascii::parse(&".".repeat(20)).unwrap();
        let positions: Vec<usize> = [0, 2, 4, 9, 11].to_vec();
        let mut links = Links::default();
        links.compute(&truth, &positions, &[true; 5], rule(2.0, false), || true);
        assert_eq!(links.pairs, vec![(0, 1), (1, 2), (3, 4)]);
        assert_eq!(links.groups(), vec![vec![0, 1, 2], vec![3, 4]]);
        assert_eq!(links.neighbours[0], vec![1]);
        // A failed relay splits the chain.
        let working = [true, false, true, true, true];
        let mut fresh = Links::default();
        fresh.compute(&truth, &positions, &working, rule(2.0, false), || true);
        assert_eq!(fresh.groups(), vec![vec![0], vec![2], vec![3, 4]]);
        assert_eq!(fresh.component[1], None);
        assert!(!fresh.in_contact(0));
        // Dropping the failed relay's links gives the links computed afresh.
        links.retain_working(&working);
        assert_eq!(links, fresh);
        // A lossy step: every second link in range fails.
        let mut flip = false;
        links.compute(&truth, &positions, &[true; 5], rule(2.0, false), || {
            flip = !flip;
            flip
        });
        assert_eq!(links.pairs, vec![(0, 1), (3, 4)]);
    }
}
