//! The kernels' names for cells ([`Node`]) and the distances they give by node ([`Field`]).

use crate::{Dist, Mask};
use std::ops::Index;

/// A cell of a [`Mask`], as the kernels address it: [`Mask::node`] gives a cell's node and
/// [`Mask::cell`] a node's cell. Nodes order as their cells do (by row, then column), so "the smallest
/// index among equals" means the same in either.
///
/// A node is meaningful only for the mask that gave it, or one built from a grid of the same size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(transparent)]
pub struct Node(pub(crate) u32);

impl Node {
    /// The node's padded index into the mask's arrays.
    #[inline]
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }

    /// The padded indices of `nodes`, for the waves (which index their arrays by them).
    #[inline]
    pub(crate) fn indices(nodes: &[Node]) -> &[u32] {
        // SAFETY: `Node` is a `repr(transparent)` wrapper of `u32`, so the two slices have the same
        // layout, length and lifetime.
        unsafe { std::slice::from_raw_parts(nodes.as_ptr().cast::<u32>(), nodes.len()) }
    }
}

/// A distance for every node of a mask: what [`DistanceTransform::run`](crate::DistanceTransform::run)
/// and its relatives fill in. Index it by [`Node`], or read a cell with [`Field::at`].
#[derive(Clone, Debug, Default)]
pub struct Field {
    pub(crate) dist: Vec<Dist>,
}

impl Field {
    /// Returns an empty field; a transform sizes it to its mask.
    pub fn new() -> Self {
        Self::default()
    }

    /// Returns the distance of cell `cell` of `mask` (the mask the field was computed over).
    #[inline]
    pub fn at(&self, mask: &Mask, cell: usize) -> Dist {
        self[mask.node(cell)]
    }
}

impl Index<Node> for Field {
    type Output = Dist;

    #[inline]
    fn index(&self, node: Node) -> &Dist {
        &self.dist[node.index()]
    }
}
