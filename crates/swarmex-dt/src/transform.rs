//! The single-label distance transform: a bucket queue over a [`Mask`].

use crate::{Dist, Mask, BLOCKED, DIAG, OPEN, UNIT, WALL};
use swarmex_grid::{Grid, Passable};

/// Computes distance transforms, keeping its queue and scratch buffers between calls.
///
/// One `DistanceTransform` can serve grids of any size; buffers grow to the largest grid seen.
#[derive(Default)]
pub struct DistanceTransform {
    buckets: [Vec<u32>; 4],
    current: Vec<u32>,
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
        for b in &mut self.buckets {
            b.clear();
        }
        let cells = mask.bytes();
        let stride = mask.stride();
        let mut pending = 0usize;
        for &s in sources {
            if dist[s as usize] != Dist::ZERO {
                dist[s as usize] = Dist::ZERO;
                self.buckets[0].push(s);
                pending += 1;
            }
        }
        let mut k = 0u64;
        let mut current = std::mem::take(&mut self.current);
        while pending > 0 {
            let slot = (k & 3) as usize;
            std::mem::swap(&mut current, &mut self.buckets[slot]);
            pending -= current.len();
            let mut hit = false;
            for &c in &current {
                let c = c as usize;
                let d = dist[c];
                if d.floor_cells() != k {
                    continue; // a stale entry: the cell improved into an earlier bucket
                }
                if let Some((stop, found)) = &mut until {
                    if stop(c) {
                        found.push(c as u32);
                        hit = true;
                    }
                }
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                let orth = [north, west, east, south];
                let open = orth.map(|n| cells[n]);
                for (&n, &m) in orth.iter().zip(&open) {
                    if m == OPEN {
                        relax(dist, &mut self.buckets, &mut pending, n, Dist(d.0 + UNIT));
                    }
                }
                // Diagonals in NEIGHBOURS order: NW, NE, SW, SE, with their two side cells.
                let diagonals = [
                    (north - 1, open[0], open[1]),
                    (north + 1, open[0], open[2]),
                    (south - 1, open[3], open[1]),
                    (south + 1, open[3], open[2]),
                ];
                for (n, a, b) in diagonals {
                    if cells[n] == OPEN && (corner_cutting || (a != WALL && b != WALL)) {
                        relax(dist, &mut self.buckets, &mut pending, n, Dist(d.0 + DIAG));
                    }
                }
            }
            current.clear();
            std::mem::swap(&mut current, &mut self.buckets[slot]);
            k += 1;
            if hit {
                break;
            }
        }
        self.current = current;
    }
}

/// Lowers `dist[n]` to `nd` if that is an improvement, queueing `n` in `nd`'s bucket. A cell already
/// queued in the same bucket keeps its one entry.
#[inline(always)]
fn relax(dist: &mut [Dist], buckets: &mut [Vec<u32>; 4], pending: &mut usize, n: usize, nd: Dist) {
    let old = dist[n];
    if nd < old {
        dist[n] = nd;
        if !old.is_reachable() || old.floor_cells() != nd.floor_cells() {
            buckets[(nd.floor_cells() & 3) as usize].push(n as u32);
            *pending += 1;
        }
    }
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
