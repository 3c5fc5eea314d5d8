//! Phase 2: the second distance `d2` of every cell with a single nearest source `a`: the nearest other
//! source's. It is the shortest path that reaches the cell either in one step from a cell whose nearest
//! sources are not just `{a}` (at that cell's `d1` plus the step), or through cells whose only nearest
//! source is `a` (at their `d2` plus the step): a second wave, seeded with the first kind at the borders
//! between regions (`borders.rs`) and spreading over the second. With targets, each region is swept only
//! until its last target has its distance.

use super::kept::Region;
use super::phase1::Run;
use crate::transform::Distances;
use crate::wave::{join, unmarked, Visit};
use crate::Dist;

/// Phase 2's distances, with the seeds the border scan left them and the tie completion's buffers.
#[derive(Default)]
pub struct SecondDistances {
    pub(crate) d2: Vec<u64>,
    /// The cells phase 2's seeds reached, each once: the first `seeds` of `seeded`.
    pub(crate) seeded: Vec<u32>,
    pub(crate) seeds: usize,
    /// The border scan's flags (see `scan_boundary`).
    pub(crate) flags: Vec<u8>,
    /// By cell: whether the tie completion queued it (all clear between runs); and the cells it
    /// queued, where sources tie.
    pub(crate) queued: Vec<u8>,
    pub(crate) tied: Vec<u32>,
}

impl SecondDistances {
    /// The second distance of padded cell `p`, where it has a single nearest source and phase 2 reached
    /// it; else `UNREACHABLE` (a closed cell's mark, below one step, is no distance).
    #[inline]
    pub(crate) fn at(&self, p: usize) -> Dist {
        unmarked(self.d2[p])
    }

    /// Runs phase 2 over `region` (each cell's [`Region`]) from the seeds the border scan left, with
    /// `counts`' stops when there are `targets` (see [`TargetCounts::wave`]).
    pub(crate) fn spread<R: Region>(
        &mut self,
        run: Run<'_>,
        counts: &mut TargetCounts,
        region: &[R],
        targets: Option<&[u32]>,
    ) {
        counts.spread(
            run,
            &self.seeded[..self.seeds],
            &mut self.d2,
            region,
            targets,
        );
    }
}

/// What phase 2 keeps between runs besides its distances: the targets a run may stop at, and how many
/// of them each region still waits for.
#[derive(Default)]
pub struct TargetCounts {
    /// By cell: whether it is a target that waits for its second distance.
    target: Vec<bool>,
    /// By region number: how many targets are still without their second distance (empty for a run
    /// without targets, which waves everything).
    remaining: Vec<u32>,
    /// By region number: whether phase 2 queued a seed there.
    has_seed: Vec<bool>,
}

impl TargetCounts {
    /// Runs phase 2 over `region` from the seeds listed in `seeded` (already holding their distances in
    /// `d2`).
    ///
    /// With targets, only the targets' second distances are wanted. Targets with several nearest
    /// sources need none, and phase 2 spreads within a region only, so a region is swept only until
    /// its last target has its distance: seeds of a region without targets are not queued, a region's
    /// cells stop spreading once its targets are done, and the run stops when every region is done.
    fn spread<R: Region>(
        &mut self,
        run: Run<'_>,
        seeded: &[u32],
        d2: &mut [u64],
        region: &[R],
        targets: Option<&[u32]>,
    ) {
        let Run {
            ring, mask, levels, ..
        } = run;
        for level in levels.iter_mut() {
            level.clear();
        }
        let (flags, remaining, has_seed) =
            (&mut self.target, &mut self.remaining, &mut self.has_seed);
        flags.clear();
        remaining.clear();
        has_seed.clear();
        let mut wanted = 0usize;
        match targets {
            Some(targets) => {
                flags.resize(region.len(), false);
                for &t in targets {
                    let r = region[t as usize].number();
                    if r != 0 && !flags[t as usize] {
                        flags[t as usize] = true;
                        if remaining.len() <= r {
                            remaining.resize(r + 1, 0);
                        }
                        remaining[r] += 1;
                        wanted += 1;
                    }
                }
            }
            None => wanted = usize::MAX,
        }
        let waits = |remaining: &[u32], r: usize| {
            wanted == usize::MAX || remaining.get(r).is_some_and(|&k| k > 0)
        };
        for &c in seeded {
            let r = region[c as usize].number();
            if waits(remaining, r) {
                if has_seed.len() <= r {
                    has_seed.resize(r + 1, false);
                }
                has_seed[r] = true;
                join(levels, c as usize, d2[c as usize]);
            }
        }
        let mut second = Distances::<true> { d: d2 };
        if wanted == usize::MAX {
            ring.spread(mask, levels, &mut second, |_| Visit::Spread);
            return;
        }
        // A target whose region has no seed never gets a second distance: not waited for.
        let mut left = (remaining.iter().zip(has_seed.iter()))
            .filter(|(_, &seed)| seed)
            .map(|(&k, _)| k as usize)
            .sum::<usize>();
        if left == 0 {
            return;
        }
        ring.spread(mask, levels, &mut second, |c| {
            let r = region[c].number();
            let k = &mut remaining[r];
            if *k == 0 {
                return Visit::Hold;
            }
            if flags[c] {
                *k -= 1;
                left -= 1;
                if left == 0 {
                    return Visit::Finish;
                }
            }
            Visit::Spread
        });
    }
}
