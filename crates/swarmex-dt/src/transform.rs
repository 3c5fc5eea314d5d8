//! The single-label distance transform: a bucket queue over a [`Mask`].

use crate::wave::{
    check_interior, get, lower, marked, prefetch, requeue, Ring, Visit, Wave, CLOSED_MARK,
};
use crate::{Dist, Field, Mask, Node};
use swarmex_grid::{Corners, Grid, Passable};

/// Computes distance transforms, keeping its queue and scratch buffers between calls.
///
/// One `DistanceTransform` can serve grids of any size; buffers grow to the largest grid seen.
#[derive(Default)]
pub struct DistanceTransform {
    ring: Ring,
    levels: Vec<Vec<u32>>,
    mask: Mask,
    field: Field,
    sources: Vec<Node>,
    /// The shape of the mask of the wave [`DistanceTransform::start`] began, while it may go on.
    started: Option<(usize, usize)>,
}

impl DistanceTransform {
    /// Returns a transform with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fills `out` with each cell's distance from the nearest cell of `sources`.
    ///
    /// A cell is passable when `grid` says so ([`Passable`]) and it is not listed in `blocked`; sources are
    /// always passable, even if blocked or impassable. Under [`Corners::Round`], a diagonal step needs both
    /// cells it passes to be passable in `grid`; `blocked` cells never count for that rule (they model
    /// robots, which the corner rule ignores). `out` is resized to the grid. Out-of-range source or blocked
    /// indices are a caller bug and panic.
    pub fn compute<T: Passable>(
        &mut self,
        grid: &Grid<T>,
        sources: &[usize],
        blocked: &[usize],
        corners: Corners,
        out: &mut Grid<Dist>,
    ) {
        let mut mask = std::mem::take(&mut self.mask);
        let mut field = std::mem::take(&mut self.field);
        mask.build(grid, corners);
        for &b in blocked {
            mask.block(b);
        }
        self.sources.clear();
        self.sources.extend(sources.iter().map(|&s| mask.node(s)));
        let sources = std::mem::take(&mut self.sources);
        self.run(&mask, &sources, &mut field);
        out.reset(grid.width(), grid.height(), Dist::UNREACHABLE);
        let stride = mask.stride();
        for y in 0..grid.height() {
            let row = &field.dist[(y + 1) * stride + 1..(y + 1) * stride + 1 + grid.width()];
            let base = y * grid.width();
            out.cells_mut()[base..base + grid.width()].copy_from_slice(row);
        }
        self.sources = sources;
        self.mask = mask;
        self.field = field;
    }

    /// Fills `field` with each cell's distance from the nearest of `sources`. The wave enters the mask's
    /// open cells only ([`Mask::is_open`]), by its corner rule; sources spread whether open or not.
    pub fn run(&mut self, mask: &Mask, sources: &[Node], field: &mut Field) {
        // A full wave: marking the closed cells (two passes over the grid) pays for itself.
        self.spread::<true>(mask, sources, &mut field.dist, |_| Visit::Spread);
    }

    /// Like [`DistanceTransform::run`], but stops as soon as the wave settles cells satisfying `stop`:
    /// returns every such cell at the smallest distance at which any exists (in no particular order), or
    /// nothing when none is reachable. `dist` is then exact for every cell nearer than those, and for
    /// them; other cells hold upper bounds or `UNREACHABLE`.
    pub fn run_until(
        &mut self,
        mask: &Mask,
        sources: &[Node],
        field: &mut Field,
        stop: impl Fn(Node) -> bool,
        found: &mut Vec<Node>,
    ) {
        found.clear();
        // Perhaps a short wave: no pass over the whole grid beyond clearing it.
        self.spread::<false>(mask, sources, &mut field.dist, |c| {
            let node = Node(c as u32);
            let hit = stop(node);
            if hit {
                found.push(node);
            }
            finish_if(hit)
        });
        if let Some(best) = found.iter().map(|&c| field[c]).min() {
            found.retain(|&c| field[c] == best);
        }
    }

    /// Like [`DistanceTransform::run`], but stops once `count` settled cells satisfy `target`: every
    /// such cell then holds its exact distance, as does every cell nearer than the farthest of them;
    /// farther cells hold upper bounds or `UNREACHABLE`. Returns how many target cells it settled (fewer
    /// than `count` when the rest are unreachable; the wave then covered everything reachable).
    pub fn run_covering(
        &mut self,
        mask: &Mask,
        sources: &[Node],
        field: &mut Field,
        target: impl Fn(Node) -> bool,
        count: usize,
    ) -> usize {
        let mut settled = 0;
        if count == 0 {
            self.spread::<false>(mask, sources, &mut field.dist, |_| Visit::Finish);
            return 0;
        }
        self.spread::<false>(mask, sources, &mut field.dist, |c| {
            settled += target(Node(c as u32)) as usize;
            finish_if(settled >= count)
        });
        settled
    }

    /// Like [`DistanceTransform::run`], but settles only the cells within `limit` of the sources (and
    /// those up to a cell farther that share its whole distance), calling `visit` with each cell it
    /// settles and its distance, in order of whole distance; the wave spreads from the cells for which
    /// `visit` returns true. When it spreads from every cell, every cell within `limit` holds its exact
    /// distance; farther cells hold upper bounds or `UNREACHABLE`. Returns true when the wave paused at
    /// the limit with cells still queued (perhaps only stale ones), false when it settled every cell
    /// it reaches.
    pub fn run_within(
        &mut self,
        mask: &Mask,
        sources: &[Node],
        field: &mut Field,
        limit: Dist,
        visit: impl FnMut(Node, Dist) -> bool,
    ) -> bool {
        self.start(mask, sources, field);
        self.sweep_to(mask, field, limit, visit)
    }

    /// Starts a wave from `sources` over `mask` into `field`, which [`DistanceTransform::sweep_to`]
    /// then sweeps out limit by limit: a search that widens its radius pays for each cell once.
    pub fn start(&mut self, mask: &Mask, sources: &[Node], field: &mut Field) {
        self.begin::<false>(mask, sources, &mut field.dist);
    }

    /// Sweeps the wave that [`DistanceTransform::start`] began over `mask` and `field` on, from where
    /// the last sweep left it out to `limit`, as [`DistanceTransform::run_within`] does. Returns true
    /// when it paused at the limit with cells still queued (perhaps only stale ones: the next sweep
    /// then settles nothing), false when it has settled every cell it reaches.
    ///
    /// # Panics
    /// When the wave was started over a mask of another shape, or another transform ran since.
    pub fn sweep_to(
        &mut self,
        mask: &Mask,
        field: &mut Field,
        limit: Dist,
        mut visit: impl FnMut(Node, Dist) -> bool,
    ) -> bool {
        assert_eq!(
            self.started,
            Some((mask.width(), mask.height())),
            "the wave was started over this mask"
        );
        let last = usize::try_from(limit.0 >> 32).unwrap_or(usize::MAX);
        let d = Dist::as_raw_mut(&mut field.dist);
        let mut wave = Distances::<false> { d };
        self.ring
            .sweep_to(mask, &self.levels, &mut wave, last, |c, d| {
                match visit(Node(c as u32), Dist(d)) {
                    true => Visit::Spread,
                    false => Visit::Hold,
                }
            })
    }

    /// Runs a whole wave, calling `visit` with every settled cell, which says what the wave does
    /// with it ([`Visit`]). `MARKED`: closed cells are marked in `dist` during the wave (see
    /// [`Distances`]) rather than read from the mask.
    fn spread<const MARKED: bool>(
        &mut self,
        mask: &Mask,
        sources: &[Node],
        dist: &mut Vec<Dist>,
        mut visit: impl FnMut(usize) -> Visit,
    ) {
        self.begin::<MARKED>(mask, sources, dist);
        self.started = None;
        let d = Dist::as_raw_mut(dist);
        let mut wave = Distances::<MARKED> { d };
        self.ring
            .sweep_to(mask, &self.levels, &mut wave, usize::MAX, |c, _| visit(c));
        if MARKED {
            for x in d.iter_mut() {
                *x = if *x == CLOSED_MARK { u64::MAX } else { *x };
            }
        }
    }

    /// Sets a wave from `sources` going over `mask` in `dist`: nothing settled, the sources queued.
    fn begin<const MARKED: bool>(&mut self, mask: &Mask, sources: &[Node], dist: &mut Vec<Dist>) {
        let sources = Node::indices(sources);
        check_interior(mask, sources);
        dist.clear();
        if MARKED {
            dist.extend(mask.bytes().iter().map(|&b| Dist(marked(b))));
        } else {
            dist.resize(mask.len(), Dist::UNREACHABLE);
        }
        let d = Dist::as_raw_mut(dist);
        self.levels.resize_with(1, Vec::new);
        self.levels[0].clear();
        for &s in sources {
            if d[s as usize] != 0 {
                d[s as usize] = 0;
                self.levels[0].push(s);
            }
        }
        self.ring.restart();
        self.started = Some((mask.width(), mask.height()));
    }
}

/// Stops the wave after the current bucket when `done`.
fn finish_if(done: bool) -> Visit {
    match done {
        true => Visit::Finish,
        false => Visit::Spread,
    }
}

/// The plain wave: one distance per cell. `MARKED`: closed cells are marked in it ([`CLOSED_MARK`]), so
/// that a step reads no mask byte; else the mask closes them. Also phase 2's wave of the two-label
/// kernels (see `SecondDistances::complete` in `two_label/borders.rs`). (Unchecked indexing: see [`Wave`].)
pub(crate) struct Distances<'a, const MARKED: bool> {
    pub(crate) d: &'a mut [u64],
}

impl<const MARKED: bool> Wave for Distances<'_, MARKED> {
    const MARKED: bool = MARKED;
    // The unmarked form serves the waves that may stop after a few cells.
    const CORNER_BITS: bool = MARKED;

    fn len(&self) -> usize {
        self.d.len()
    }

    #[inline(always)]
    fn dist(&self, c: usize) -> u64 {
        get(self.d, c)
    }

    #[inline(always)]
    fn enter(&mut self, _c: usize) {}

    #[inline(always)]
    fn prefetch(&self, west: usize) {
        // Three cells of eight bytes may straddle two cache lines: fetch both ends.
        prefetch(self.d, west);
        prefetch(self.d, west + 2);
    }

    #[inline(always)]
    fn offer(&mut self, n: usize, cand: u64) -> bool {
        requeue(lower(self.d, n, cand), cand)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::{ascii, Knowledge, Terrain};

    #[test]
    fn run_until_stops_at_the_nearest_matches() {
        let g = ascii::parse("..........\n")
            .unwrap()
            .map(|_| Knowledge::Free);
        let mut k = g.clone();
        k[7] = Knowledge::Unknown;
        k[1] = Knowledge::Unknown;
        k[5] = Knowledge::Unknown;
        let mut mask = Mask::new();
        mask.build(&k, Corners::Round);
        let mut dt = DistanceTransform::new();
        let mut field = Field::new();
        let mut found = Vec::new();
        let src = mask.node(3);
        let unknown = |c| k[mask.cell(c)].is_unknown();
        dt.run_until(&mask, &[src], &mut field, unknown, &mut found);
        let mut cells: Vec<usize> = found.iter().map(|&c| mask.cell(c)).collect();
        cells.sort();
        assert_eq!(cells, vec![1, 5]);
        assert_eq!(field.at(&mask, 5), Dist::cells(2, 0));
        // Nothing to find: nothing found, everything settled.
        dt.run_until(&mask, &[src], &mut field, |_| false, &mut found);
        assert!(found.is_empty());
        assert_eq!(field.at(&mask, 9), Dist::cells(6, 0));
    }

    #[test]
    fn blocked_cells_are_walls_but_not_corners() {
        let g = ascii::parse("...\n...\n...\n").unwrap();
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        // Block the centre: (0,0) -> (2,2) must go round it, but (0,0) -> (1,0) -> (2,1) may pass diagonally
        // beside the blocked centre.
        dt.compute(&g, &[0], &[4], Corners::Round, &mut out);
        assert_eq!(out[4], Dist::UNREACHABLE);
        assert_eq!(out[g.index(2, 1)], Dist::cells(1, 1));
        assert_eq!(out[g.index(2, 2)], Dist::cells(2, 1));
        // The next call forgets the blocked cell.
        dt.compute(&g, &[0], &[], Corners::Round, &mut out);
        assert_eq!(out[g.index(2, 2)], Dist::cells(0, 2));
    }

    #[test]
    fn multi_source_takes_the_nearest() {
        let g = Grid::new(7, 1, Terrain::Free);
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        dt.compute(&g, &[0, 6], &[], Corners::Round, &mut out);
        let got: Vec<_> = out.cells().iter().map(|d| d.floor_cells()).collect();
        assert_eq!(got, vec![0, 1, 2, 3, 2, 1, 0]);
        assert_eq!(format!("{out:?}"), "Grid 7x1\n0123210\n");
    }

    #[test]
    fn a_source_on_a_wall_still_spreads() {
        let g = ascii::parse("#..\n").unwrap();
        let mut dt = DistanceTransform::new();
        let mut out = g.same_size(Dist::ZERO);
        dt.compute(&g, &[0], &[0], Corners::Round, &mut out);
        assert_eq!(out[2], Dist::cells(2, 0));
    }
}
