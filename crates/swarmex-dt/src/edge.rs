//! The unknown edge of a shared map: where exploration's targets lie.

use crate::{for_each_flagged, Mask, Node};
use swarmex_grid::{with_wide_vectors, Grid, Knowledge};

/// Finds the unknown cells of a shared map that have a known free 8-neighbour, keeping its scratch
/// planes between calls.
///
/// ```
/// use swarmex_dt::{Mask, UnknownEdge};
/// use swarmex_grid::{ascii, Corners, Knowledge};
/// let mut known = ascii::parse("....\n").unwrap().map(|_| Knowledge::Unknown);
/// known[1] = Knowledge::Free;
/// let mut mask = Mask::new();
/// mask.build(&known, Corners::Round);
/// let mut edge = UnknownEdge::new();
/// let cells: Vec<usize> = edge.find(&known, &mask).iter().map(|&n| mask.cell(n)).collect();
/// assert_eq!(cells, [0, 2]);
/// ```
#[derive(Clone, Debug, Default)]
pub struct UnknownEdge {
    planes: Vec<u8>,
    nodes: Vec<Node>,
}

impl UnknownEdge {
    /// Returns a finder with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Returns the nodes (of `mask`, built from a grid the size of `known`), in cell order, of the
    /// unknown cells of `known` with a known free 8-neighbour.
    pub fn find(&mut self, known: &Grid<Knowledge>, mask: &Mask) -> &[Node] {
        let (w, stride, len) = (known.width(), mask.stride(), mask.len());
        assert_eq!(
            (w, known.height()),
            (mask.width(), mask.height()),
            "the mask's grid has another size"
        );
        self.nodes.clear();
        if len < 2 * stride + 2 {
            return &self.nodes;
        }
        // Four planes in the padded layout: the known free cells, each cell's "a known free cell lies
        // in my row of three" (so that a 3 x 3 neighbourhood is three bytes), the unknown cells, and the
        // flags. Each is one pass over parallel slices, which the compiler vectorises; the few flagged
        // cells are then found eight at a time.
        self.planes.clear();
        self.planes.resize(4 * len, 0);
        let (free, rest) = self.planes.split_at_mut(len);
        let (near, rest) = rest.split_at_mut(len);
        let (unknown, flags) = rest.split_at_mut(len);
        for (y, row) in known.cells().chunks(w.max(1)).enumerate() {
            let start = (y + 1) * stride + 1;
            let cells = free[start..start + w]
                .iter_mut()
                .zip(&mut unknown[start..start + w]);
            for ((f, u), k) in cells.zip(row) {
                *f = (*k == Knowledge::Free) as u8;
                *u = (*k == Knowledge::Unknown) as u8;
            }
        }
        let count = len - 2 * stride;
        with_wide_vectors(|| {
            for (i, n) in near[1..len - 1].iter_mut().enumerate() {
                *n = free[i] | free[i + 1] | free[i + 2];
            }
            let rows = (near[..count].iter().zip(&near[stride..stride + count]))
                .zip(&near[2 * stride..])
                .zip(&unknown[stride..stride + count]);
            for (flag, (((&above, &here), &below), &u)) in flags.iter_mut().zip(rows) {
                *flag = u & (above | here | below);
            }
        });
        let nodes = &mut self.nodes;
        for_each_flagged(&flags[..count], |i| nodes.push(Node((stride + i) as u32)));
        &self.nodes
    }
}
