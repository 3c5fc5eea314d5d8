//! Links of a finite bandwidth (`comm_bandwidth`, SPEC 11): each link carries, each step and in each
//! direction, at most so many of the cells its sender knows and its receiver does not, newest first (by
//! the step the sender learnt them), then nearest to the receiver, then by cell index. Every link reads
//! the maps as they were before the step's exchange, so knowledge travels one hop a step.

use super::maps::OwnMaps;

/// The step each node learnt each cell, and the link's capacity.
#[derive(Clone, Debug)]
pub struct Bandwidth {
    /// Cells a link carries a step in each direction.
    cells_per_step: usize,
    /// Node-major: the step node `i` learnt cell `c` at `i * cells + c` (meaningless where it does not
    /// know it).
    learnt: Vec<u32>,
    cells: usize,
    width: usize,
    candidates: Vec<(u32, u64, usize)>,
    carried: Vec<(usize, usize)>,
}

impl Bandwidth {
    /// Returns the bookkeeping of `nodes` nodes on a grid `width` wide of `cells` cells, links carrying
    /// `cells_per_step` cells.
    pub fn new(cells_per_step: u64, nodes: usize, width: usize, cells: usize) -> Self {
        Bandwidth {
            cells_per_step: usize::try_from(cells_per_step).unwrap_or(usize::MAX),
            learnt: vec![0; nodes * cells],
            cells,
            width,
            candidates: Vec::new(),
            carried: Vec::new(),
        }
    }

    /// Notes that node `i` learnt cell `c` at `step`.
    #[inline]
    pub fn learnt(&mut self, i: usize, c: usize, step: u64) {
        self.learnt[i * self.cells + c] = step.min(u64::from(u32::MAX)) as u32;
    }

    /// Carries cells over every link of `pairs` in both directions, reading `before` (the maps before
    /// this exchange) and `at` (each node's cell), into `maps`; calls `gained(node, word, bits)` for each
    /// cell a node gains, as [`OwnMaps::share`] does.
    pub fn carry(
        &mut self,
        pairs: &[(usize, usize)],
        before: &OwnMaps,
        at: &[usize],
        maps: &mut OwnMaps,
        step: u64,
        mut gained: impl FnMut(usize, usize, u64),
    ) {
        let mut carried = std::mem::take(&mut self.carried);
        carried.clear();
        for &(a, b) in pairs {
            for (from, to) in [(a, b), (b, a)] {
                self.choose(before, from, to, at[to]);
                carried.extend(self.candidates.iter().map(|&(_, _, c)| (to, c)));
            }
        }
        for &(to, c) in &carried {
            if maps.learn(to, c) {
                gained(to, c / 64, 1 << (c % 64));
                self.learnt(to, c, step);
            }
        }
        self.carried = carried;
    }

    /// Leaves in `candidates` the cells `from` sends `to` (standing on `at`) this step, in order.
    fn choose(&mut self, before: &OwnMaps, from: usize, to: usize, at: usize) {
        let (sender, receiver) = (before.words(from), before.words(to));
        let (ax, ay) = ((at % self.width) as i64, (at / self.width) as i64);
        let learnt = &self.learnt[from * self.cells..(from + 1) * self.cells];
        self.candidates.clear();
        for (k, (&s, &r)) in sender.iter().zip(receiver).enumerate() {
            let mut news = s & !r;
            while news != 0 {
                let c = k * 64 + news.trailing_zeros() as usize;
                news &= news - 1;
                let (x, y) = ((c % self.width) as i64, (c / self.width) as i64);
                let d2 = ((x - ax) * (x - ax) + (y - ay) * (y - ay)) as u64;
                // Newest first: the largest step sorts first as the smallest complement.
                self.candidates.push((u32::MAX - learnt[c], d2, c));
            }
        }
        let keep = self.cells_per_step.min(self.candidates.len());
        if keep < self.candidates.len() {
            self.candidates.select_nth_unstable(keep);
            self.candidates.truncate(keep);
        }
        self.candidates.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_carries_the_newest_then_the_nearest_cells() {
        // A row of 10 cells; node 0 knows cells 0..6, learnt at steps 0, 0, 0, 0, 5, 5; node 1 stands
        // on cell 9 and knows nothing.
        let mut maps = OwnMaps::new(2, 10, 10);
        let mut bw = Bandwidth::new(3, 2, 10, 10);
        for c in 0..6 {
            maps.learn(0, c);
            bw.learnt(0, c, if c >= 4 { 5 } else { 0 });
        }
        let before = maps.clone();
        let mut gains = Vec::new();
        bw.carry(&[(0, 1)], &before, &[0, 9], &mut maps, 6, |n, k, bits| {
            gains.push((n, k * 64 + bits.trailing_zeros() as usize))
        });
        // The two newest (5, then 4: nearer to cell 9), then the nearest of the rest (3).
        assert_eq!(gains, vec![(1, 5), (1, 4), (1, 3)]);
        assert!(maps.knows(1, 3) && !maps.knows(1, 2));
        // Next step the rest follows, three at a time at most; nothing goes back to node 0.
        let before = maps.clone();
        gains.clear();
        bw.carry(&[(0, 1)], &before, &[0, 9], &mut maps, 7, |n, k, bits| {
            gains.push((n, k * 64 + bits.trailing_zeros() as usize))
        });
        assert_eq!(gains, vec![(1, 2), (1, 1), (1, 0)]);
    }

    #[test]
    fn knowledge_travels_one_hop_a_step() {
        let mut maps = OwnMaps::new(3, 10, 10);
        let mut bw = Bandwidth::new(100, 3, 10, 10);
        maps.learn(0, 0);
        bw.learnt(0, 0, 0);
        let pairs = [(0, 1), (1, 2)];
        let before = maps.clone();
        bw.carry(&pairs, &before, &[0, 4, 8], &mut maps, 1, |_, _, _| {});
        assert!(maps.knows(1, 0) && !maps.knows(2, 0));
        let before = maps.clone();
        bw.carry(&pairs, &before, &[0, 4, 8], &mut maps, 2, |_, _, _| {});
        assert!(maps.knows(2, 0));
    }
}
