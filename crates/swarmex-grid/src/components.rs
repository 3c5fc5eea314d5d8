use crate::{moves, Corners, Grid, Passable};

/// The connected regions of passable cells under the 8-connected move rule.
///
/// Two passable cells are connected when a sequence of allowed moves ([`crate::step`]) leads from one to the other;
/// the relation is symmetric because a diagonal move checks the same two side cells in both directions.
#[derive(Clone, Debug)]
pub struct Components {
    /// For each cell, its component number, or `None` for an impassable cell.
    labels: Vec<Option<u32>>,
    /// The number of cells of each component, by component number.
    sizes: Vec<usize>,
}

impl Components {
    /// Labels the connected passable regions of `grid`. Components are numbered in the order of their
    /// smallest cell index.
    pub fn new<T: Passable>(grid: &Grid<T>, corners: Corners) -> Self {
        let mut labels = vec![None; grid.len()];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for seed in 0..grid.len() {
            if labels[seed].is_some() || !grid[seed].is_passable() {
                continue;
            }
            let label = sizes.len() as u32;
            let mut size = 0;
            labels[seed] = Some(label);
            stack.push(seed);
            while let Some(c) = stack.pop() {
                size += 1;
                for n in moves(grid, c, corners).into_iter().flatten() {
                    if labels[n].is_none() {
                        labels[n] = Some(label);
                        stack.push(n);
                    }
                }
            }
            sizes.push(size);
        }
        Components { labels, sizes }
    }

    /// Returns the component of cell `i`, or `None` when the cell is impassable.
    pub fn label(&self, i: usize) -> Option<u32> {
        self.labels[i]
    }

    /// Returns the number of components.
    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// Returns the number of cells in component `label`.
    pub fn size(&self, label: u32) -> usize {
        self.sizes[label as usize]
    }

    /// Returns the largest component (the first one on a tie), or `None` when no cell is passable.
    pub fn largest(&self) -> Option<u32> {
        let mut best: Option<u32> = None;
        for (label, &size) in self.sizes.iter().enumerate() {
            if best.is_none_or(|b| size > self.sizes[b as usize]) {
                best = Some(label as u32);
            }
        }
        best
    }

    /// Returns the cells of component `label` in increasing index order.
    pub fn cells_of(&self, label: u32) -> Vec<usize> {
        (0..self.labels.len())
            .filter(|&i| self.labels[i] == Some(label))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ascii;

    #[test]
    fn corner_rule_splits_diagonal_touches() {
        // The two free cells touch only at a corner between walls.
        let g = ascii::parse(".#\n#.\n").unwrap();
        let strict = Components::new(&g, Corners::Round);
        assert_eq!(strict.count(), 2);
        let loose = Components::new(&g, Corners::Cut);
        assert_eq!(loose.count(), 1);
        assert_eq!(loose.size(0), 2);
    }

    #[test]
    fn largest_prefers_size_then_first() {
        let g = ascii::parse("..#.\n..#.\n").unwrap();
        let c = Components::new(&g, Corners::Round);
        assert_eq!(c.count(), 2);
        assert_eq!(c.largest(), Some(0));
        assert_eq!(c.cells_of(1), vec![3, 7]);
        assert_eq!(c.label(2), None);
    }
}
