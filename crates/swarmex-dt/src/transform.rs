//! The single-label distance transform: a bucket queue over a [`Mask`].

use crate::{Dist, Mask, BLOCKED, DIAG, OPEN, UNIT, WALL};
use swarmex_grid::{Grid, Passable};

/// Computes distance transforms, keeping its queue and scratch buffers between calls.
///
/// One `DistanceTransform` can serve grids of any size; buffers grow to the largest grid seen.
#[derive(Default)]
pub struct DistanceTransform {
    buckets: [Vec<u32>; 4],
    mask: Mask,
    padded: Vec<Dist>,
    sources: Vec<u32>,
}

impl DistanceTransform {
    /// Returns a transform with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fills `out` with each cell's distance from the nearest cell of `sources`.
    ///
    /// A cell is passable when `grid` says so ([`Passable`]) and it is not listed in `blocked`; sources are
    /// always passable, even if blocked or impassable. Without `corner_cutting`, a diagonal step needs both
    /// cells it passes to be passable in `grid`; `blocked` cells never count for that rule (they model
    /// robots, which the corner rule ignores). `out` is resized to the grid. Out-of-range source or blocked
    /// indices are a caller bug and panic.
    pub fn compute<T: Passable>(
        &mut self,
        grid: &Grid<T>,
        sources: &[usize],
        blocked: &[usize],
        corner_cutting: bool,
        out: &mut Grid<Dist>,
    ) {
        let mut mask = std::mem::take(&mut self.mask);
        let mut padded = std::mem::take(&mut self.padded);
        mask.build(grid);
        for &b in blocked {
            let p = mask.padded(b);
            if mask.get(p) == OPEN {
                mask.set(p, BLOCKED);
            }
        }
        self.sources.clear();
        self.sources
            .extend(sources.iter().map(|&s| mask.padded(s) as u32));
        let sources = std::mem::take(&mut self.sources);
        self.run(&mask, &sources, corner_cutting, &mut padded);
        out.reset(grid.width(), grid.height(), Dist::UNREACHABLE);
        let stride = mask.stride();
        for y in 0..grid.height() {
            let row = &padded[(y + 1) * stride + 1..(y + 1) * stride + 1 + grid.width()];
            let base = y * grid.width();
            out.cells_mut()[base..base + grid.width()].copy_from_slice(row);
        }
        self.sources = sources;
        self.mask = mask;
        self.padded = padded;
    }

    /// Fills `dist` (padded layout, resized to the mask) with each cell's distance from the nearest of
    /// `sources` (padded indices). The wave enters [`OPEN`] cells only; without `corner_cutting` a diagonal
    /// step also needs neither side cell to be a [`WALL`]. Sources spread whatever their byte.
    pub fn run(
        &mut self,
        mask: &Mask,
        sources: &[u32],
        corner_cutting: bool,
        dist: &mut Vec<Dist>,
    ) {
        self.sweep::<fn(usize) -> bool>(mask, sources, corner_cutting, dist, None);
    }

    /// Like [`DistanceTransform::run`], but stops as soon as the wave settles cells satisfying `stop`:
    /// returns every such cell at the smallest distance at which any exists (in no particular order), or
    /// nothing when none is reachable. `dist` is then exact for every cell nearer than those, and for
    /// them; other cells hold upper bounds or `UNREACHABLE`.
    pub fn run_until(
        &mut self,
        mask: &Mask,
        sources: &[u32],
        corner_cutting: bool,
        dist: &mut Vec<Dist>,
        stop: impl Fn(usize) -> bool,
        found: &mut Vec<u32>,
    ) {
        found.clear();
        self.sweep(
            mask,
            sources,
            corner_cutting,
            dist,
            Some((&stop, &mut *found)),
        );
        if let Some(best) = found.iter().map(|&c| dist[c as usize]).min() {
            found.retain(|&c| dist[c as usize] == best);
        }
    }

    /// The bucket-queue sweep. With `until`, it stops after the first bucket in which a settled cell
    /// satisfies the predicate, collecting those cells.
    ///
    /// The inner loop has no data-dependent branches: a closed neighbour gets the candidate distance
    /// `u64::MAX`, which never improves anything, and every candidate is written to its bucket's next
    /// free slot, which only counts when the distance improved into a new bucket. Branch mispredictions,
    /// not arithmetic, bound a DT on a grid that fits in cache.
    fn sweep<F: Fn(usize) -> bool>(
        &mut self,
        mask: &Mask,
        sources: &[u32],
        corner_cutting: bool,
        dist: &mut Vec<Dist>,
        mut until: Option<(&F, &mut Vec<u32>)>,
    ) {
        dist.clear();
        dist.resize(mask.len(), Dist::UNREACHABLE);
        let d = Dist::as_raw_mut(dist);
        let cells = mask.bytes();
        let stride = mask.stride();
        let buckets = &mut self.buckets;
        let mut fill = [0usize; 4];
        for b in buckets.iter_mut() {
            if b.len() < 64 {
                b.resize(64, 0);
            }
        }
        for &s in sources {
            if d[s as usize] != 0 {
                d[s as usize] = 0;
                buckets[0][fill[0]] = s;
                fill[0] += 1;
                if fill[0] + 8 > buckets[0].len() {
                    let grow = buckets[0].len() * 2;
                    buckets[0].resize(grow, 0);
                }
            }
        }
        // All-ones when corner cutting is allowed, so that the side test always passes.
        let cut = if corner_cutting { u64::MAX } else { 0 };
        let mut k = 0u64;
        while fill.iter().any(|&f| f > 0) {
            let slot = (k & 3) as usize;
            let len = fill[slot];
            let mut hit = false;
            for i in 0..len {
                let c = buckets[slot][i] as usize;
                let dc = d[c];
                if dc >> 32 != k {
                    continue; // a stale entry: the cell improved into an earlier bucket
                }
                if let Some((stop, found)) = &mut until {
                    if stop(c) {
                        found.push(c as u32);
                        hit = true;
                    }
                }
                for b in buckets.iter_mut() {
                    if b.len() < fill_max(&fill) + 9 {
                        let grow = b.len() * 2 + 16;
                        b.resize(grow, 0);
                    }
                }
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                // 1 for an open cell, 0 otherwise; "not a wall" the same way, for the corner rule.
                let open = |n: usize| (cells[n] == OPEN) as u64;
                let not_wall = |n: usize| (cells[n] != WALL) as u64 | cut & 1;
                let (nn, nw, ne, ns) = (
                    not_wall(north),
                    not_wall(west),
                    not_wall(east),
                    not_wall(south),
                );
                let moves = [
                    (north, open(north), UNIT),
                    (west, open(west), UNIT),
                    (east, open(east), UNIT),
                    (south, open(south), UNIT),
                    (north - 1, open(north - 1) & nn & nw, DIAG),
                    (north + 1, open(north + 1) & nn & ne, DIAG),
                    (south - 1, open(south - 1) & ns & nw, DIAG),
                    (south + 1, open(south + 1) & ns & ne, DIAG),
                ];
                for (n, ok, w) in moves {
                    // ok = 1: dc + w; ok = 0: all ones.
                    let cand = (dc + w) | ok.wrapping_sub(1);
                    let old = d[n];
                    let better = cand < old;
                    d[n] = if better { cand } else { old };
                    let b = ((cand >> 32) & 3) as usize;
                    buckets[b][fill[b]] = n as u32;
                    fill[b] += (better & (cand >> 32 != old >> 32)) as usize;
                }
            }
            fill[slot] = 0;
            k += 1;
            if hit {
                break;
            }
        }
    }
}

#[inline(always)]
fn fill_max(fill: &[usize; 4]) -> usize {
    fill[0].max(fill[1]).max(fill[2]).max(fill[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarmex_grid::{ascii, Knowledge};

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
        mask.build(&k);
        let mut dt = DistanceTransform::new();
        let mut dist = Vec::new();
        let mut found = Vec::new();
        let src = mask.padded(3) as u32;
        dt.run_until(
            &mask,
            &[src],
            false,
            &mut dist,
            |c| k[mask.unpadded(c)].is_unknown(),
            &mut found,
        );
        let mut cells: Vec<usize> = found.iter().map(|&c| mask.unpadded(c as usize)).collect();
        cells.sort();
        assert_eq!(cells, vec![1, 5]);
        assert_eq!(dist[mask.padded(5)], Dist::cells(2, 0));
        // Nothing to find: nothing found, everything settled.
        dt.run_until(&mask, &[src], false, &mut dist, |_| false, &mut found);
        assert!(found.is_empty());
        assert_eq!(dist[mask.padded(9)], Dist::cells(6, 0));
    }
}
