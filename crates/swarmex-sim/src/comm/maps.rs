//! Own maps: which cells each robot knows, one bit a cell (SPEC 11). What a known cell holds is the
//! ground truth's (sensing never errs), so a bit is all a robot's map needs beyond the shared one.

use swarmex_grid::{Grid, Knowledge, Terrain};

/// Each robot's known cells as a bit set, robot 0 first, with the smallest rectangle holding them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OwnMaps {
    width: usize,
    words: usize,
    bits: Vec<u64>,
    bounds: Vec<Bounds>,
}

/// A rectangle of cells `x0..=x1` by `y0..=y1`, or empty.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bounds {
    /// The leftmost column.
    pub x0: usize,
    /// The top row.
    pub y0: usize,
    /// The rightmost column.
    pub x1: usize,
    /// The bottom row.
    pub y1: usize,
}

impl Bounds {
    /// The rectangle of no cell.
    pub const EMPTY: Bounds = Bounds {
        x0: usize::MAX,
        y0: usize::MAX,
        x1: 0,
        y1: 0,
    };

    /// Returns true when it holds no cell.
    pub fn is_empty(&self) -> bool {
        self.x0 > self.x1 || self.y0 > self.y1
    }

    /// Returns it grown by `margin` cells on every side, within `within` (which it must overlap).
    pub fn grown(&self, margin: usize, within: Bounds) -> Bounds {
        Bounds {
            x0: self.x0.saturating_sub(margin).max(within.x0),
            y0: self.y0.saturating_sub(margin).max(within.y0),
            x1: self.x1.saturating_add(margin).min(within.x1),
            y1: self.y1.saturating_add(margin).min(within.y1),
        }
    }

    /// Grows it to hold cell `(x, y)`.
    pub fn include(&mut self, x: usize, y: usize) {
        self.x0 = self.x0.min(x);
        self.y0 = self.y0.min(y);
        self.x1 = self.x1.max(x);
        self.y1 = self.y1.max(y);
    }

    /// Grows it to hold `other`.
    pub fn union(&mut self, other: Bounds) {
        if !other.is_empty() {
            self.include(other.x0, other.y0);
            self.include(other.x1, other.y1);
        }
    }
}

impl OwnMaps {
    /// Returns `robots` empty maps of a grid `width` cells wide with `cells` cells.
    pub fn new(robots: usize, width: usize, cells: usize) -> Self {
        let words = cells.div_ceil(64);
        OwnMaps {
            width,
            words,
            bits: vec![0; robots * words],
            bounds: vec![Bounds::EMPTY; robots],
        }
    }

    /// Returns the smallest rectangle holding every cell robot `r` knows.
    pub fn bounds(&self, r: usize) -> Bounds {
        self.bounds[r]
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
        if new {
            *w |= bit;
            self.bounds[r].include(c % self.width, c / self.width);
        }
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
        let mut bounds = Bounds::EMPTY;
        for &m in members {
            for (u, w) in union.iter_mut().zip(&self.bits[m * words..(m + 1) * words]) {
                *u |= w;
            }
            bounds.union(self.bounds[m]);
        }
        for &m in members {
            self.bounds[m] = bounds;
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

    /// Gives robot `r` the cells of `extra` (words of 64 cells, held by `bounds`) it did not know,
    /// calling `gained` as [`OwnMaps::share`] does.
    pub fn add(
        &mut self,
        r: usize,
        extra: &[u64],
        bounds: Bounds,
        mut gained: impl FnMut(usize, usize, u64),
    ) {
        self.bounds[r].union(bounds);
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
        expand_span(self.words(r), truth.cells(), 0, known.cells_mut());
    }

    /// Writes the part `window` of robot `r`'s map into `known` (of the window's size), as
    /// [`OwnMaps::expand`] does for the whole.
    pub fn expand_window(
        &self,
        r: usize,
        truth: &Grid<Terrain>,
        window: Bounds,
        known: &mut Grid<Knowledge>,
    ) {
        let (w, t) = (self.width, truth.cells());
        let words = self.words(r);
        let span = window.x1 - window.x0 + 1;
        let rows = known.cells_mut().chunks_mut(span);
        for (out, y) in rows.zip(window.y0..=window.y1) {
            expand_span(words, t, y * w + window.x0, out);
        }
    }

    /// Writes into `union` (words of 64 cells) the cells any robot of `robots` knows, and returns the
    /// rectangle holding them.
    pub fn union_of(&self, robots: impl Iterator<Item = usize>, union: &mut Vec<u64>) -> Bounds {
        union.clear();
        union.resize(self.words, 0);
        let mut bounds = Bounds::EMPTY;
        for r in robots {
            for (u, w) in union.iter_mut().zip(self.words(r)) {
                *u |= w;
            }
            bounds.union(self.bounds[r]);
        }
        bounds
    }
}

/// Writes into `out` what the bit set `words` knows of cells `from..from + out.len()` of `truth`: a
/// word at a time, so that the cells of a word known whole or not at all are one pass each.
fn expand_span(words: &[u64], truth: &[Terrain], from: usize, out: &mut [Knowledge]) {
    let mut done = 0;
    while done < out.len() {
        let c = from + done;
        let (word, bit) = (c / 64, c % 64);
        let n = (64 - bit).min(out.len() - done);
        let all = if n == 64 { u64::MAX } else { (1 << n) - 1 };
        let known = words[word] >> bit & all;
        let (out, truth) = (&mut out[done..done + n], &truth[c..c + n]);
        match known {
            0 => out.fill(Knowledge::Unknown),
            k if k == all => {
                for (o, &t) in out.iter_mut().zip(truth) {
                    *o = Knowledge::sensed(t);
                }
            }
            k => {
                for (i, (o, &t)) in out.iter_mut().zip(truth).enumerate() {
                    *o = match k >> i & 1 {
                        1 => Knowledge::sensed(t),
                        _ => Knowledge::Unknown,
                    };
                }
            }
        }
        done += n;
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
    fn windows_of_a_map_hold_what_the_robot_knows_cell_by_cell() {
        // A width that is no multiple of 64, known cells in runs and alone, windows of every kind.
        let (w, h) = (130, 9);
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let truth = Grid::from_vec(
            w,
            h,
            (0..w * h)
                .map(|_| match next() % 3 {
                    0 => Terrain::Obstacle,
                    _ => Terrain::Free,
                })
                .collect(),
        )
        .unwrap();
        let mut maps = OwnMaps::new(1, w, w * h);
        for c in 0..w * h {
            let (x, y) = truth.xy(c);
            let run = (x / 20 + y) % 3 == 0;
            if run || next() % 4 == 0 {
                maps.learn(0, c);
            }
        }
        for _ in 0..200 {
            let (xa, xb) = ((next() % w as u64) as usize, (next() % w as u64) as usize);
            let (ya, yb) = ((next() % h as u64) as usize, (next() % h as u64) as usize);
            let window = Bounds {
                x0: xa.min(xb),
                y0: ya.min(yb),
                x1: xa.max(xb),
                y1: ya.max(yb),
            };
            let (ww, wh) = (window.x1 - window.x0 + 1, window.y1 - window.y0 + 1);
            let mut known = Grid::new(ww, wh, Knowledge::Free);
            maps.expand_window(0, &truth, window, &mut known);
            for (i, &k) in known.cells().iter().enumerate() {
                let c = truth.index(window.x0 + i % ww, window.y0 + i / ww);
                let expected = match maps.knows(0, c) {
                    true => Knowledge::sensed(truth[c]),
                    false => Knowledge::Unknown,
                };
                assert_eq!(k, expected, "cell {c} of window {window:?}");
            }
        }
    }

    #[test]
    fn sharing_is_a_union_among_the_members_only() {
        let mut maps = OwnMaps::new(3, 10, 130);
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
        // Cells 3 and 129 of a grid 10 wide: (3, 0) and (9, 12).
        let b = maps.bounds(1);
        assert_eq!((b.x0, b.y0, b.x1, b.y1), (3, 0, 9, 12));
        assert!(
            maps.bounds(2)
                == Bounds {
                    x0: 0,
                    y0: 7,
                    x1: 0,
                    y1: 7
                }
        );
    }
}
