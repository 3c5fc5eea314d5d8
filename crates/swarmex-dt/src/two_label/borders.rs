//! One look at the borders between the sources phase 1 kept, which does two jobs: it finds the cells
//! whose tie set must grow (and the tie completion then grows them, see `ties.rs`), and it seeds phase 2
//! (see `phase2.rs`).

use super::kept::KeptSource;
use super::phase1::Run;
use super::phase2::SecondDistances;
use super::ties::{TieSpread, TieStore};
use crate::mask::diagonal_rule;
use crate::wave::{choose, join, with_wide_vectors, Visit, CLOSED_MARK};
use crate::{DIAG, NE, NW, OPEN, SE, SW, UNIT, WALL};

impl SecondDistances {
    /// The second half of phase 1 and phase 2's seeds, from one look at the borders between the
    /// sources phase 1 kept (`kept`, with distances and tie sets in `store`): at each such pair of
    /// neighbours the sources differ, so each cell is offered the other's distance plus the step as a
    /// seed; and where one cell is the other's predecessor, the other gets the predecessor's source and
    /// is queued to spread its set (see [`TieSpread`]). The few cells where sources tie then leave phase
    /// 2 (they need no second distance), and seed their neighbours, whose sets differ from theirs. Leaves
    /// in `kept` phase 2's regions: the kept source of cells with a single nearest source that are not
    /// sources themselves, else the default.
    pub(crate) fn complete<S: TieStore, T: KeptSource<S::Set>>(
        &mut self,
        run: &mut Run<'_>,
        store: &mut S,
        kept: &mut [T],
    ) {
        let (mask, levels) = (run.mask, &mut *run.levels);
        let rule = diagonal_rule(mask.corners());
        let (cells, stride, len) = (mask.bytes(), mask.stride(), mask.len());
        // Phase 2's starting distances: unreached (`u64::MAX`) in a region, as if every reached open
        // cell had a single nearest source (the cells where several tie are closed below), else
        // `CLOSED_MARK`. Phase 2 is then a plain marked wave (`Distances`): it never enters a cell
        // outside the regions, and it steps across region borders as freely as within a region,
        // which changes nothing. A cell `c` next to a cell `n` of another region is seeded from `n`
        // with `d1(n)` plus the step (below, at every such pair), and the wave can only offer it
        // `d2(n)` plus the step, which is no smaller, since every distance the wave holds is the
        // length of some path from a source and so is at least `d1`. So no step across a border
        // improves anything, and a step reads no region.
        // (Every item is overwritten: a resize to the same length writes nothing.)
        self.d2.resize(len, 0);
        with_wide_vectors(|| {
            for (d, (&b, &t)) in self.d2.iter_mut().zip(cells.iter().zip(kept.iter())) {
                *d = choose((b == OPEN) & (t != T::default()), u64::MAX, CLOSED_MARK);
            }
        });
        // All clear between runs: the tie wave below clears what it set.
        if self.queued.len() != len {
            self.queued.clear();
            self.queued.resize(len, 0);
        }
        for level in levels.iter_mut() {
            level.clear();
        }
        let queued = &mut self.queued;
        let mut seeds = SeedList::new(&mut self.d2, &mut self.seeded);
        let forward = forward(stride);
        let differs = |a: T, b: T| (a != b) & (b != T::default());
        scan_boundary(kept, stride, differs, &mut self.flags, |c| {
            for &(off, cost, a, b) in &forward {
                let n = c + off;
                if !passes(cells, c, (cost, a, b), rule) || !differs(kept[c], kept[n]) {
                    continue;
                }
                let (dc, dn) = (store.dist(c), store.dist(n));
                seeds.offer(c, dn + cost);
                seeds.offer(n, dc + cost);
                for (to, d_to, from, d_from) in [(c, dc, n, dn), (n, dn, c, dc)] {
                    if d_from + cost == d_to {
                        store.add_where(to, kept[from].as_set(), true);
                        if queued[to] == 0 {
                            queued[to] = 1;
                            join(levels, to, d_to);
                        }
                    }
                }
            }
        });
        self.tied.clear();
        if levels.iter().any(|level| !level.is_empty()) {
            let mut ties = TieSpread {
                store: &mut *store,
                queued,
                from: S::Set::default(),
            };
            let tied = &mut self.tied;
            run.ring.spread(mask, levels, &mut ties, |c| {
                tied.push(c as u32);
                Visit::Spread
            });
        }
        for &x in &self.tied {
            kept[x as usize] = T::default();
            self.queued[x as usize] = 0;
            seeds.close(x as usize);
        }
        // Every neighbour still open has a single nearest source, so not the tied cell's set: a seed.
        let corners = mask.diagonals();
        let (cut, keep) = rule;
        for &x in &self.tied {
            let x = x as usize;
            let (dx, allowed) = (store.dist(x), (corners[x] | cut) & keep);
            for (y, cost, legal) in neighbours(x, stride, allowed) {
                seeds.offer(y, (dx + cost) | (!legal as u64).wrapping_neg());
            }
        }
        self.seeds = seeds.finish();
        for &s in run.sources {
            kept[s as usize] = T::default();
        }
    }
}

/// A forward neighbour of a cell, for the border scan: (offset, step cost, offsets of the two side cells
/// from the cell, for the corner rule).
type Forward = (usize, u64, usize, usize);

/// The four forward neighbours (east, south-west, south, south-east) of a mask with `stride`: each pair
/// of neighbours is looked at once, from its upper or left cell.
fn forward(stride: usize) -> [Forward; 4] {
    [
        (1, UNIT, 0, 0),
        (stride - 1, DIAG, stride, usize::MAX),
        (stride, UNIT, 0, 0),
        (stride + 1, DIAG, stride, 1),
    ]
}

/// Whether the corner rule lets cell `c` of the mask bytes `cells` step to a forward neighbour whose
/// step costs `cost` and whose side cells lie `a` and `b` away (see [`Forward`]), under the corner rule
/// `(cut, keep)` ([`diagonal_rule`]).
#[inline(always)]
fn passes(
    cells: &[u8],
    c: usize,
    (cost, a, b): (u64, usize, usize),
    (cut, keep): (u8, u8),
) -> bool {
    cost == UNIT
        || (keep != 0
            && (cut != 0
                || (cells[c.wrapping_add(a)] != WALL) & (cells[c.wrapping_add(b)] != WALL)))
}

/// The eight neighbours of interior cell `c` of a mask with `stride`, each with the step's cost and
/// whether the corner rule allows it, given the cell's corner bits `allowed` (`Mask::diagonals`).
fn neighbours(c: usize, stride: usize, allowed: u8) -> [(usize, u64, bool); 8] {
    [
        (c - stride, UNIT, true),
        (c - 1, UNIT, true),
        (c + 1, UNIT, true),
        (c + stride, UNIT, true),
        (c - stride - 1, DIAG, allowed & NW != 0),
        (c - stride + 1, DIAG, allowed & NE != 0),
        (c + stride - 1, DIAG, allowed & SW != 0),
        (c + stride + 1, DIAG, allowed & SE != 0),
    ]
}

/// Phase 2's seeds as the border scan finds them: each region cell's first `d2`, and the cells that got
/// one, each listed once.
struct SeedList<'a> {
    d2: &'a mut [u64],
    seeded: &'a mut Vec<u32>,
    count: usize,
}

impl<'a> SeedList<'a> {
    /// Starts seeding `d2` (unreached in the regions, marked elsewhere), listing the seeded cells at
    /// the start of `seeded`, which keeps its length (see [`SeedList::finish`]).
    fn new(d2: &'a mut [u64], seeded: &'a mut Vec<u32>) -> Self {
        // One slot per cell, and one more for the slot written by an offer that lists nothing; what
        // the slots held before is overwritten before it is read.
        if seeded.len() < d2.len() + 1 {
            seeded.resize(d2.len() + 1, 0);
        }
        SeedList {
            d2,
            seeded,
            count: 0,
        }
    }

    /// Lowers cell `c`'s seed to `cand` (`u64::MAX`: no seed), listing `c` the first time it gets
    /// one. Without a branch: a region cell starts unreached and any other cell marked, which no seed
    /// lowers, so "first seed" is "lowered from unreached".
    #[inline(always)]
    fn offer(&mut self, c: usize, cand: u64) {
        let old = self.d2[c];
        self.seeded[self.count] = c as u32;
        self.count += ((old == u64::MAX) & (cand != u64::MAX)) as usize;
        self.d2[c] = old.min(cand);
    }

    /// Closes cell `c` to phase 2 (marks it), whether or not it was seeded: no seed lowers it after.
    fn close(&mut self, c: usize) {
        self.d2[c] = CLOSED_MARK;
    }

    /// Ends the seeding and returns how many cells the list starts with: exactly the seeded cells that
    /// are still open. (The rest of the list is scratch, kept so that the next seeding need not clear
    /// it.)
    fn finish(self) -> usize {
        let mut open = 0;
        for i in 0..self.count {
            let c = self.seeded[i];
            self.seeded[open] = c;
            open += (self.d2[c as usize] != CLOSED_MARK) as usize;
        }
        open
    }
}

/// Calls `seed` with every cell `c` of `stride..len - stride - 1` (the cells with four forward
/// neighbours in a padded mask of `kept.len()` cells) whose kept source is not the default (unreached)
/// and `differs` from that of a forward neighbour: the cells the border scan must look at, in ascending
/// order. The tests run over the four forward neighbours as parallel slices into one flag per cell
/// (`flags` is scratch), which the compiler vectorises; the few flagged cells are then found eight
/// flags at a time.
fn scan_boundary<T: Copy + PartialEq + Default>(
    kept: &[T],
    stride: usize,
    differs: impl Fn(T, T) -> bool,
    flags: &mut Vec<u8>,
    mut seed: impl FnMut(usize),
) {
    let count = kept.len() - 2 * stride - 1;
    flags.clear();
    flags.resize(count.next_multiple_of(8), 0);
    let window = |from: usize| &kept[from..from + count];
    let rows = window(stride)
        .iter()
        .zip(window(stride + 1))
        .zip(window(2 * stride - 1))
        .zip(window(2 * stride))
        .zip(window(2 * stride + 1));
    with_wide_vectors(|| {
        for (f, ((((&tc, &te), &tsw), &ts), &tse)) in flags.iter_mut().zip(rows) {
            let any = differs(tc, te) | differs(tc, tsw) | differs(tc, ts) | differs(tc, tse);
            *f = (any & (tc != T::default())) as u8;
        }
    });
    crate::for_each_flagged(flags, |i| seed(stride + i));
}
