//! The two-label transform: every cell's nearest source and second-nearest source in one sweep.

use crate::{Dist, Mask, DIAG, OPEN, UNIT, WALL};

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

impl Label {
    const NONE: Label = Label {
        dist: Dist::UNREACHABLE,
        source: NO_SOURCE,
    };
}

/// A label tied with the nearest distance beyond the two slots of its cell.
#[derive(Clone, Copy, Debug)]
struct Extra {
    cell: u32,
    label: Label,
    settled: bool,
}

/// For every cell, the distances of its nearest and second-nearest sources, each source's wave kept from
/// passing through any other source's cell.
///
/// This is what n separate distance transforms `S_j` (one per source, every other source blocked) would
/// give through `min_j S_j` and the second smallest `S_j`, computed in one sweep: a bucket queue over
/// (cell, source) labels in which a cell keeps at most two labels from distinct sources, plus every
/// further label tied with its nearest distance. A label beaten twice at a cell cannot be the nearest or
/// second nearest anywhere beyond it, so it is never propagated.
///
/// After [`NearestTwo::run`]:
/// - [`NearestTwo::first`] is the nearest source and `min_j S_j`;
/// - [`NearestTwo::second`] is a nearest *other* source and the second smallest `S_j` (equal to the first
///   where two sources tie);
/// - [`NearestTwo::dist_from`] gives `S_j` exactly wherever `j` is a nearest source (ties included), and
///   so along every shortest path from `j` to such a cell.
#[derive(Default)]
pub struct NearestTwo {
    first: Vec<Label>,
    second: Vec<Label>,
    /// Bit 0: the first slot is settled; bit 1: the second; bit 2: the cell has extra tied labels.
    flags: Vec<u8>,
    extras: Vec<Extra>,
    buckets: [Vec<(u32, u32)>; 4],
    current: Vec<(u32, u32)>,
}

const FIRST_SETTLED: u8 = 1;
const SECOND_SETTLED: u8 = 2;
const HAS_EXTRAS: u8 = 4;

impl NearestTwo {
    /// Returns a kernel with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Computes the labels of every cell of `mask` from `sources` (padded indices, distinct). Waves enter
    /// [`OPEN`] cells only; without `corner_cutting` a diagonal step needs neither side to be a [`WALL`].
    /// Sources spread whatever their own byte: mark them `BLOCKED` to keep every other wave out.
    pub fn run(&mut self, mask: &Mask, sources: &[u32], corner_cutting: bool) {
        let len = mask.len();
        self.first.clear();
        self.first.resize(len, Label::NONE);
        self.second.clear();
        self.second.resize(len, Label::NONE);
        self.flags.clear();
        self.flags.resize(len, 0);
        self.extras.clear();
        for b in &mut self.buckets {
            b.clear();
        }
        let mut pending = 0usize;
        for (j, &s) in sources.iter().enumerate() {
            self.first[s as usize] = Label {
                dist: Dist::ZERO,
                source: j as u32,
            };
            self.buckets[0].push((s, j as u32));
            pending += 1;
        }
        let cells = mask.bytes();
        let stride = mask.stride();
        let mut current = std::mem::take(&mut self.current);
        let mut k = 0u64;
        while pending > 0 {
            let slot = (k & 3) as usize;
            std::mem::swap(&mut current, &mut self.buckets[slot]);
            pending -= current.len();
            for &(c, j) in &current {
                let Some(d) = self.settle(c as usize, j, k) else {
                    continue;
                };
                let c = c as usize;
                let (north, west, east, south) = (c - stride, c - 1, c + 1, c + stride);
                let orth = [north, west, east, south];
                let open = orth.map(|n| cells[n]);
                for (&n, &m) in orth.iter().zip(&open) {
                    if m == OPEN {
                        pending += self.offer(n, j, Dist(d.0 + UNIT));
                    }
                }
                let diagonals = [
                    (north - 1, open[0], open[1]),
                    (north + 1, open[0], open[2]),
                    (south - 1, open[3], open[1]),
                    (south + 1, open[3], open[2]),
                ];
                for (n, a, b) in diagonals {
                    if cells[n] == OPEN && (corner_cutting || (a != WALL && b != WALL)) {
                        pending += self.offer(n, j, Dist(d.0 + DIAG));
                    }
                }
            }
            current.clear();
            std::mem::swap(&mut current, &mut self.buckets[slot]);
            k += 1;
        }
        self.current = current;
    }

    /// Settles the label of source `j` at cell `c` if it is still current and in bucket `k`; returns its
    /// distance then.
    #[inline]
    fn settle(&mut self, c: usize, j: u32, k: u64) -> Option<Dist> {
        let flags = self.flags[c];
        if self.first[c].source == j {
            let d = self.first[c].dist;
            if d.floor_cells() == k && flags & FIRST_SETTLED == 0 {
                self.flags[c] |= FIRST_SETTLED;
                return Some(d);
            }
            return None;
        }
        if self.second[c].source == j {
            let d = self.second[c].dist;
            if d.floor_cells() == k && flags & SECOND_SETTLED == 0 {
                self.flags[c] |= SECOND_SETTLED;
                return Some(d);
            }
            return None;
        }
        if flags & HAS_EXTRAS != 0 {
            let min = self.first[c].dist;
            if let Some(e) = self
                .extras
                .iter_mut()
                .find(|e| e.cell as usize == c && e.label.source == j)
            {
                if !e.settled && e.label.dist == min && min.floor_cells() == k {
                    e.settled = true;
                    return Some(min);
                }
            }
        }
        None
    }

    /// Offers cell `n` the label `(j, nd)`; queues it and returns 1 when the cell keeps it.
    #[inline]
    fn offer(&mut self, n: usize, j: u32, nd: Dist) -> usize {
        let (f, s) = (self.first[n], self.second[n]);
        let bucket = (nd.floor_cells() & 3) as usize;
        if f.source == j {
            if nd < f.dist {
                self.first[n].dist = nd;
                self.buckets[bucket].push((n as u32, j));
                return 1;
            }
            return 0;
        }
        if s.source == j {
            if nd < s.dist {
                if nd < f.dist {
                    self.second[n] = f;
                    self.first[n] = Label {
                        dist: nd,
                        source: j,
                    };
                } else {
                    self.second[n].dist = nd;
                }
                self.buckets[bucket].push((n as u32, j));
                return 1;
            }
            return 0;
        }
        if nd < f.dist {
            self.second[n] = f;
            self.first[n] = Label {
                dist: nd,
                source: j,
            };
        } else if nd == f.dist && s.dist == nd {
            // A third source tied with the nearest two: keep it as an extra, once.
            if self.flags[n] & HAS_EXTRAS != 0
                && self
                    .extras
                    .iter()
                    .any(|e| e.cell as usize == n && e.label.source == j)
            {
                return 0;
            }
            self.flags[n] |= HAS_EXTRAS;
            self.extras.push(Extra {
                cell: n as u32,
                label: Label {
                    dist: nd,
                    source: j,
                },
                settled: false,
            });
        } else if nd < s.dist {
            self.second[n] = Label {
                dist: nd,
                source: j,
            };
        } else {
            return 0;
        }
        self.buckets[bucket].push((n as u32, j));
        1
    }

    /// Returns the nearest source of padded cell `p` and its distance; `dist` is `UNREACHABLE` (and the
    /// source [`NO_SOURCE`]) when no source reaches it.
    #[inline]
    pub fn first(&self, p: usize) -> Label {
        self.first[p]
    }

    /// Returns a nearest source of padded cell `p` other than [`NearestTwo::first`]'s, and its distance.
    #[inline]
    pub fn second(&self, p: usize) -> Label {
        self.second[p]
    }

    /// Calls `f` with every source tied with the nearest distance at padded cell `p` beyond the first two.
    pub fn for_each_extra_tie(&self, p: usize, mut f: impl FnMut(u32)) {
        if self.flags[p] & HAS_EXTRAS == 0 {
            return;
        }
        let min = self.first[p].dist;
        for e in self.extras.iter().filter(|e| e.cell as usize == p) {
            if e.label.dist == min {
                f(e.label.source);
            }
        }
    }

    /// Returns source `j`'s distance at padded cell `p` if the cell kept it, else `UNREACHABLE`. Exact
    /// wherever `j` is a nearest source (see the type's documentation).
    #[inline]
    pub fn dist_from(&self, p: usize, j: u32) -> Dist {
        if self.first[p].source == j {
            return self.first[p].dist;
        }
        if self.second[p].source == j {
            return self.second[p].dist;
        }
        let mut d = Dist::UNREACHABLE;
        self.for_each_extra_tie(p, |s| {
            if s == j {
                d = self.first[p].dist;
            }
        });
        d
    }
}
