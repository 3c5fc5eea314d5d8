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
    /// Only two buckets are ever being filled while bucket `k` is swept: an orthogonal step from a cell
    /// of `[k, k + 1)` lands in `k + 1`, and the four diagonal steps of one cell all land in `k + 1` or all
    /// in `k + 2`. The inner loop has no data-dependent branch: a closed neighbour gets the candidate
    /// distance `u64::MAX`, which never improves anything, and every candidate is written to its bucket's
    /// next free slot, which only counts when the distance improved into a new bucket. Branch
    /// mispredictions and dependency chains, not arithmetic, bound a DT on a grid that fits in cache.
    fn sweep<F: Fn(usize) -> bool>(
        &mut self,
        mask: &Mask,
        sources: &[u32],
        corner_cutting: bool,
        dist: &mut Vec<Dist>,
        mut until: Option<(&F, &mut Vec<u32>)>,
    ) {
        let stride = mask.stride();
        for &s in sources {
            let (x, y) = (s as usize % stride, s as usize / stride);
            assert!(
                (1..=mask.width()).contains(&x) && (1..=mask.height()).contains(&y),
                "source {s} is not an interior cell of the padded mask"
            );
        }
        dist.clear();
        dist.resize(mask.len(), Dist::UNREACHABLE);
        let d = Dist::as_raw_mut(dist);
        let cells = mask.bytes();
        let [current, next, later, _] = &mut self.buckets;
        let (mut n_current, mut n_next, mut n_later) = (0usize, 0usize, 0usize);
        for b in [&mut *current, &mut *next, &mut *later] {
            if b.len() < 64 {
                b.resize(64, 0);
            }
        }
        for &s in sources {
            if d[s as usize] != 0 {
                d[s as usize] = 0;
                if n_current == current.len() {
                    current.resize(2 * n_current, 0);
                }
                current[n_current] = s;
                n_current += 1;
            }
        }
        // Ones when corner cutting is allowed, so that the side test always passes.
        let cut = corner_cutting as u64;
        let mut k = 0u64;
        while n_current + n_next + n_later > 0 {
            let mut hit = false;
            for &c in &current[..n_current] {
                let c = c as usize;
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
                if next.len() < n_next + 8 {
                    next.resize(2 * next.len() + 8, 0);
                }
                if later.len() < n_later + 4 {
                    later.resize(2 * later.len() + 4, 0);
                }
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                // All ones for a closed target, zero for an open one: OR-ed into the candidate distance.
                // SAFETY (here and below): every cell the sweep reaches is an interior cell of the
                // padded mask (the border is WALL and never entered, sources are interior), so its
                // eight neighbours are in range; the buckets have room for this cell's pushes.
                let closed =
                    |n: usize| ((unsafe { *cells.get_unchecked(n) } != OPEN) as u64).wrapping_neg();
                let side = |n: usize| (unsafe { *cells.get_unchecked(n) } != WALL) as u64 | cut;
                let (sn, sw, se, ss) = (side(north), side(west), side(east), side(south));
                let orth = dc + UNIT;
                let mut relax = |n: usize, cand: u64, bucket: &mut Vec<u32>, len: &mut usize| unsafe {
                    let slot = d.get_unchecked_mut(n);
                    let old = *slot;
                    let better = cand < old;
                    *slot = if better { cand } else { old };
                    *bucket.get_unchecked_mut(*len) = n as u32;
                    *len += (better & (cand >> 32 != old >> 32)) as usize;
                };
                for n in [north, west, east, south] {
                    relax(n, orth | closed(n), next, &mut n_next);
                }
                let diag = dc + DIAG;
                let diagonals = [
                    (north - 1, sn & sw),
                    (north + 1, sn & se),
                    (south - 1, ss & sw),
                    (south + 1, ss & se),
                ];
                if diag >> 32 == k + 1 {
                    for (n, ok) in diagonals {
                        relax(
                            n,
                            diag | closed(n) | (ok ^ 1).wrapping_neg(),
                            next,
                            &mut n_next,
                        );
                    }
                } else {
                    for (n, ok) in diagonals {
                        relax(
                            n,
                            diag | closed(n) | (ok ^ 1).wrapping_neg(),
                            later,
                            &mut n_later,
                        );
                    }
                }
            }
            // Bucket k is done: k + 1 becomes current, k + 2 becomes next.
            std::mem::swap(current, next);
            std::mem::swap(next, later);
            n_current = n_next;
            n_next = n_later;
            n_later = 0;
            k += 1;
            if hit {
                break;
            }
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
