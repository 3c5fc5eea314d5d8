//! The two-label transform: every cell's nearest source and second-nearest source, for a whole team, in
//! two single-label waves whatever its size.
//!
//! For sources `0..n`, write `S_j` for the DT from source `j` with every other source's cell blocked.
//! After a run, every cell has:
//! - its nearest distance `d1 = min_j S_j` and the set `T` of the sources at that distance;
//! - its second distance `d2`: `d1` again where several sources tie, else the second smallest `S_j`.
//!
//! The two phases:
//!
//! 1. A multi-source wave gives every cell `d1` and one source of `T` (`phase1.rs`). `T(c)` is the union
//!    of `T(p)` over the predecessors `p` of `c` on shortest paths (a source nearest at `c` is nearest at
//!    every cell of its shortest path to `c`), so the few cells where sources tie then get their whole
//!    set from the borders between kept sources (`ties.rs`, `borders.rs`).
//! 2. For a cell with one nearest source `a`, `d2` is the shortest path that reaches it either in one step
//!    from a cell whose nearest sources are not just `{a}`, or through cells whose only nearest source is
//!    `a`: a second wave, seeded at the borders between regions and spreading within them (`phase2.rs`).
//!
//! How a cell's tie set is kept is the kernel's type parameter ([`TieSets`]): [`BitSets`] for teams of at
//! most 64 ([`NearestBits`]), [`TieLists`] for any size ([`NearestSets`]). Each source's wave is kept out
//! of other sources' cells: block them in the mask ([`Mask::block`]).
//!
//! ```
//! use swarmex_dt::{Dist, Mask, NearestBits, NearestLabels};
//! use swarmex_grid::{ascii, Corners};
//! let grid = ascii::parse("#######\n#.....#\n#######\n").unwrap();
//! let mut mask = Mask::new();
//! mask.build(&grid, Corners::Round);
//! // Sources at x = 1 and x = 5 on the middle row, each kept out of the other's cell.
//! let (a, b) = (mask.block(grid.index(1, 1)), mask.block(grid.index(5, 1)));
//! let mut kernel = NearestBits::new();
//! kernel.run(&mask, &[a, b]);
//! let middle = mask.node(grid.index(3, 1));
//! // Both sources are two cells from the middle: a tie.
//! assert_eq!(kernel.first(middle).dist, Dist::cells(2, 0));
//! assert_eq!((kernel.first(middle).source, kernel.second(middle).source), (0, 1));
//! let near_a = mask.node(grid.index(2, 1));
//! assert_eq!(kernel.first(near_a).source, 0);
//! assert_eq!(kernel.second(near_a).dist, Dist::cells(3, 0));
//! ```

mod borders;
mod kept;
pub(crate) mod phase1;
pub(crate) mod phase2;
mod tie_sets;
mod ties;

pub use tie_sets::{BitSets, TieLists, TieSets};

use crate::wave::{check_interior, Ring};
use crate::{Dist, Mask, Node};
use phase1::Run;
use phase2::{SecondDistances, TargetCounts};
use tie_sets::sealed::Layout;

/// "No source".
pub const NO_SOURCE: u32 = u32::MAX;

/// A distance from one particular source.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Label {
    /// The distance.
    pub dist: Dist,
    /// The source it is from, by position in the `sources` slice; [`NO_SOURCE`] for none.
    pub source: u32,
}

/// What a two-label kernel gives per node after a run.
pub trait NearestLabels {
    /// The nearest source (the lowest-numbered where several tie) and its distance.
    fn first(&self, node: Node) -> Label;
    /// The second-nearest distance: the nearest again where sources tie, with the second-lowest tied
    /// source; elsewhere the nearest other source's distance, whose source is not kept ([`NO_SOURCE`]).
    fn second(&self, node: Node) -> Label;
    /// Calls `f` with every source tied with the nearest distance beyond the first two.
    fn for_each_extra_tie(&self, node: Node, f: &mut dyn FnMut(u32));
    /// Source `j`'s distance wherever `j` is a nearest source (exact along its shortest paths to such
    /// cells); elsewhere `UNREACHABLE`.
    fn dist_from(&self, node: Node, j: u32) -> Dist;
}

/// The two-label transform for teams of at most [`MAX_SOURCES`], tie sets as bit sets.
pub type NearestBits = TwoLabel<BitSets>;

/// The two-label transform for teams of any size, tie sets as numbers and lists.
pub type NearestSets = TwoLabel<TieLists>;

/// The largest team [`NearestBits`] handles: one bit per source.
pub const MAX_SOURCES: usize = <BitSets as Layout>::MAX_SOURCES;

/// The two-label kernel over a layout of tie sets `S`, with its buffers kept between runs.
pub struct TwoLabel<S: TieSets> {
    /// Phase 1's distances and tie sets, in the layout's arrays.
    sets: S,
    /// Phase 2's distances, with the tie completion's buffers.
    second: SecondDistances,
    /// `run_for`'s targets that need a second distance, and the regions that have seeds.
    counts: TargetCounts,
    ring: Ring,
    /// The cells that join each wave, by whole distance: the sources, then phase 2's seeds.
    levels: Vec<Vec<u32>>,
    /// Whether phase 1 may pack a cell's distance and source in one word (see [`TwoLabel::packing`]).
    packing: bool,
}

impl<S: TieSets> Default for TwoLabel<S> {
    /// A kernel with empty buffers, packing allowed.
    fn default() -> Self {
        TwoLabel {
            sets: S::default(),
            second: SecondDistances::default(),
            counts: TargetCounts::default(),
            ring: Ring::default(),
            levels: Vec::new(),
            packing: true,
        }
    }
}

impl<S: TieSets> TwoLabel<S> {
    /// The largest team this kernel takes.
    pub const MAX_SOURCES: usize = <S as Layout>::MAX_SOURCES;

    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Returns the kernel with phase 1's packed words allowed (the default) or not. The labels are the
    /// same either way: without packing, phase 1 keeps each cell's distance and source in two arrays,
    /// as it must on grids too large for one word, which tests and comparisons can then reach on small
    /// grids.
    pub fn packing(mut self, allowed: bool) -> Self {
        self.packing = allowed;
        self
    }

    /// Computes every cell's labels from `sources` (distinct nodes, at most the layout's team), moving
    /// as [`crate::DistanceTransform::run`] does.
    pub fn run(&mut self, mask: &Mask, sources: &[Node]) {
        self.spread(mask, sources, None);
    }

    /// Like [`TwoLabel::run`], but phase 2 (the second distances) stops once every cell of `targets`
    /// that needs one has it. The targets then hold exact labels, as every cell does after `run`; other
    /// cells may lack their second distance. Phase 1 covers everything reachable either way.
    pub fn run_for(&mut self, mask: &Mask, sources: &[Node], targets: &[Node]) {
        let targets = Node::indices(targets);
        check_interior(mask, targets);
        self.spread(mask, sources, Some(targets));
    }

    fn spread(&mut self, mask: &Mask, sources: &[Node], targets: Option<&[u32]>) {
        let sources = Node::indices(sources);
        assert!(
            sources.len() <= S::MAX_SOURCES,
            "at most {} sources",
            S::MAX_SOURCES
        );
        check_interior(mask, sources);
        let mut run = Run::new(&mut self.ring, &mut self.levels, mask, sources);
        self.sets.nearest(&mut run, &mut self.second, self.packing);
        self.sets
            .spread_second(run, &mut self.second, &mut self.counts, targets);
    }
}

impl<S: TieSets> NearestLabels for TwoLabel<S> {
    #[inline]
    fn first(&self, node: Node) -> Label {
        let p = node.index();
        match self.sets.lowest(p) {
            Some(source) => Label {
                dist: self.sets.d1(p),
                source,
            },
            None => Label {
                dist: Dist::UNREACHABLE,
                source: NO_SOURCE,
            },
        }
    }

    #[inline]
    fn second(&self, node: Node) -> Label {
        let p = node.index();
        match self.sets.second_tied(p) {
            Some(source) => Label {
                dist: self.sets.d1(p),
                source,
            },
            None => Label {
                dist: self.second.at(p),
                source: NO_SOURCE,
            },
        }
    }

    fn for_each_extra_tie(&self, node: Node, f: &mut dyn FnMut(u32)) {
        self.sets.for_each_extra(node.index(), f);
    }

    #[inline]
    fn dist_from(&self, node: Node, j: u32) -> Dist {
        let p = node.index();
        if self.sets.holds(p, j) {
            self.sets.d1(p)
        } else {
            Dist::UNREACHABLE
        }
    }
}
