//! Shortest paths down a distance field.

use crate::{Dist, Mask, Node, DIAG, UNIT, WALL};
use swarmex_grid::{Corners, NEIGHBOURS};

/// Writes into `path` the cells of a shortest path from `from` to `goal` on the distance field `dist`
/// (a DT from `from`, or any field exact along the path), excluding `from` and ending at `goal`.
///
/// Walking down from the goal, each cell's predecessor is the neighbour `q` with
/// `dist(q) + step = dist(cell)` that the mask's corner rule allows, the smallest among equals; so the
/// path is the same whichever kernel computed the field.
///
/// # Panics
/// When `goal` is unreachable on `dist`, or a reachable cell has no such predecessor (a field that is
/// not a distance transform over `mask`).
///
/// ```
/// use swarmex_dt::{path_down, DistanceTransform, Field, Mask};
/// use swarmex_grid::{ascii, Corners};
/// let grid = ascii::parse("...\n##.\n...\n").unwrap();
/// let mut mask = Mask::new();
/// mask.build(&grid, Corners::Round);
/// let (from, goal) = (mask.node(0), mask.node(grid.index(0, 2)));
/// let mut field = Field::new();
/// DistanceTransform::new().run(&mask, &[from], &mut field);
/// let mut path = Vec::new();
/// path_down(&mask, |n| field[n], from, goal, &mut path);
/// let cells: Vec<(usize, usize)> = path.iter().map(|&c| grid.xy(c)).collect();
/// assert_eq!(cells, [(1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2)]);
/// ```
pub fn path_down(
    mask: &Mask,
    dist: impl Fn(Node) -> Dist,
    from: Node,
    goal: Node,
    path: &mut Vec<usize>,
) {
    path.clear();
    let stride = mask.stride() as isize;
    let (round, diagonals) = (
        mask.corners() == Corners::Round,
        mask.corners().has_diagonals(),
    );
    let mut cur = goal.index();
    let from = from.index();
    let at_node = |p: usize| dist(Node(p as u32));
    while cur != from {
        path.push(mask.unpadded(cur));
        let here = at_node(cur);
        assert!(here.is_reachable(), "no path to an unreachable cell");
        let mut pred = None;
        for &(dx, dy) in &NEIGHBOURS {
            let diagonal = dx != 0 && dy != 0;
            let at = |ox: isize, oy: isize| (cur as isize + oy * stride + ox) as usize;
            if diagonal && !diagonals {
                continue;
            }
            if diagonal && round && (mask.get(at(dx, 0)) == WALL || mask.get(at(0, dy)) == WALL) {
                continue;
            }
            let q = at(dx, dy);
            let dq = at_node(q);
            let cost = if diagonal { DIAG } else { UNIT };
            if dq.is_reachable() && dq.0 + cost == here.0 && pred.is_none_or(|p| q < p) {
                pred = Some(q);
            }
        }
        cur = pred.expect("a reachable cell has a predecessor on its distance field");
    }
    path.reverse();
}
