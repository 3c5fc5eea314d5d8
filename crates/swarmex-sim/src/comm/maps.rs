//! Own maps: which cells each robot knows, one bit a cell (SPEC 11). What a known cell holds is the
//! ground truth's (sensing never errs), so a bit is all a robot's map needs beyond the shared one.

use swarmex_grid::{Grid, Knowledge, Terrain};

/// Each robot's known cells as a bit set, robot 0 first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OwnMaps {
    words: usize,
    bits: Vec<u64>,
}

impl OwnMaps {
    /// Returns `robots` empty maps of `cells` cells.
    pub fn new(robots: usize, cells: usize) -> Self {
        let words = cells.div_ceil(64);
        OwnMaps {
            words,
            bits: vec![0; robots * words],
        }
    }

    /// Returns true when robot `r` knows cell `c`.
    pub fn knows(&self, r: usize, c: usize) -> bool {
        self.bits[r * self.words + c / 64] >> (c % 64) & 1 == 1
    }

    /// Records that robot `r` knows cell `c`; returns true when it did not before.
    pub fn learn(&mut self, r: usize, c: usize) -> bool {
        let w = &mut self.bits[r * self.words + c / 64];
        let bit = 1u64 << (c % 64);
        let new = *w & bit == 0;
        *w |= bit;
        new
    }

    /// Returns robot `r`'s map as words of 64 cells.
    pub fn words(&self, r: usize) -> &[u64] {
        &self.bits[r * self.words..(r + 1) * self.words]
    }

    /// Returns how many cells of `set` (a bit set of the same cells) robot `r` knows.
    pub fn count_in(&self, r: usize, set: &[u64]) -> usize {
        self.words(r)
            .iter()
            .zip(set)
            .map(|(a, b)| (a & b).count_ones() as usize)
            .sum()
    }

    /// Gives every robot of `members` the union of their maps, writing it into `union` as well; calls
    /// `gained(r, words)` with each member and, word by word, the cells it gained (as `(index, bits)`).
    pub fn share(
        &mut self,
        members: &[usize],
        union: &mut Vec<u64>,
        mut gained: impl FnMut(usize, usize, u64),
    ) {
        let words = self.words;
        union.clear();
        union.resize(words, 0);
        for &m in members {
            for (u, w) in union.iter_mut().zip(&self.bits[m * words..(m + 1) * words]) {
                *u |= w;
            }
        }
        for &m in members {
            let own = &mut self.bits[m * words..(m + 1) * words];
            for (k, (o, u)) in own.iter_mut().zip(union.iter()).enumerate() {
                let new = u & !*o;
                if new != 0 {
                    gained(m, k, new);
                    *o = *u;
                }
            }
        }
    }

    /// Gives robot `r` the cells of `extra` (words of 64 cells) it did not know, calling `gained` as
    /// [`OwnMaps::share`] does.
    pub fn add(&mut self, r: usize, extra: &[u64], mut gained: impl FnMut(usize, usize, u64)) {
        let own = &mut self.bits[r * self.words..(r + 1) * self.words];
        for (k, (o, e)) in own.iter_mut().zip(extra).enumerate() {
            let new = e & !*o;
            if new != 0 {
                gained(r, k, new);
                *o |= new;
            }
        }
    }

    /// Writes robot `r`'s map into `known` (which must have the cells of `truth`): what it knows as the
    /// ground truth has it, the rest unknown.
    pub fn expand(&self, r: usize, truth: &Grid<Terrain>, known: &mut Grid<Knowledge>) {
        let (out, t) = (known.cells_mut(), truth.cells());
        for (k, &w) in self.words(r).iter().enumerate() {
            let base = k * 64;
            let end = (base + 64).min(out.len());
            if w == 0 {
                out[base..end].fill(Knowledge::Unknown);
            } else {
                for c in base..end {
                    out[c] = if w >> (c - base) & 1 == 1 {
                        Knowledge::sensed(t[c])
                    } else {
                        Knowledge::Unknown
                    };
                }
            }
        }
    }

    /// Writes into `union` (words of 64 cells) the cells any robot of `robots` knows.
    pub fn union_of(&self, robots: impl Iterator<Item = usize>, union: &mut Vec<u64>) {
        union.clear();
        union.resize(self.words, 0);
        for r in robots {
            for (u, w) in union.iter_mut().zip(self.words(r)) {
                *u |= w;
            }
        }
    }
}

/// Returns the cells `member` accepts as a bit set of words of 64 cells.
pub fn bit_set(cells: usize, member: impl Fn(usize) -> bool) -> Vec<u64> {
    let mut set = vec![0u64; cells.div_ceil(64)];
    for c in (0..cells).filter(|&c| member(c)) {
        set[c / 64] |= 1 << (c % 64);
    }
    set
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharing_is_a_union_among_the_members_only() {
        let mut maps = OwnMaps::new(3, 130);
        assert!(maps.learn(0, 3));
        assert!(!maps.learn(0, 3));
        maps.learn(1, 129);
        maps.learn(2, 70);
        let mut union = Vec::new();
        let mut gains = Vec::new();
        maps.share(&[0, 1], &mut union, |r, k, bits| {
            gains.push((r, k, bits.count_ones()))
        });
        assert!(maps.knows(0, 129) && maps.knows(1, 3));
        assert!(
            !maps.knows(0, 70) && !maps.knows(1, 70),
            "robot 2 shared nothing"
        );
        assert!(!maps.knows(2, 3));
        assert_eq!(gains, vec![(0, 2, 1), (1, 0, 1)]);
        assert_eq!(maps.count_in(0, &bit_set(130, |c| c > 100)), 1);
    }
}
