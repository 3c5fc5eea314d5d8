//! What each robot knows of the others: the last cell it heard of each, when, and whether it heard that
//! the robot failed (SPEC 11 and 12).

/// What a robot has heard of another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Heard {
    /// Nothing yet.
    Never,
    /// Working, at the record's cell.
    Working,
    /// Failed, at the record's cell.
    Failed,
}

/// One robot's record of another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Record {
    /// The last cell it heard of (meaningless while `heard` is [`Heard::Never`]).
    pub cell: usize,
    /// The step it heard it at.
    pub step: u64,
    /// What it heard.
    pub heard: Heard,
}

impl Record {
    const NEVER: Record = Record {
        cell: 0,
        step: 0,
        heard: Heard::Never,
    };

    /// Returns the record that knows what either does: the fresher cell, and a failure if either heard
    /// of one (failures are for good).
    fn merge(self, other: Record) -> Record {
        let (fresh, stale) = match (self.heard, other.heard) {
            (Heard::Never, _) => return other,
            (_, Heard::Never) => return self,
            _ if other.step > self.step => (other, self),
            _ => (self, other),
        };
        let failed = fresh.heard == Heard::Failed || stale.heard == Heard::Failed;
        Record {
            heard: if failed {
                Heard::Failed
            } else {
                Heard::Working
            },
            ..fresh
        }
    }
}

/// Every robot's record of every robot (itself included), observer-major.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Records {
    robots: usize,
    entries: Vec<Record>,
    before: Vec<Record>,
}

impl Records {
    /// Returns the records of a team of `robots` that has heard nothing.
    pub fn new(robots: usize) -> Self {
        Records {
            robots,
            entries: vec![Record::NEVER; robots * robots],
            before: Vec::new(),
        }
    }

    /// Returns what `observer` knows of `robot`.
    pub fn get(&self, observer: usize, robot: usize) -> Record {
        self.entries[observer * self.robots + robot]
    }

    /// Sets what `observer` knows of `robot`.
    pub fn set(&mut self, observer: usize, robot: usize, record: Record) {
        self.entries[observer * self.robots + robot] = record;
    }

    /// Notes that `observer` heard, at `step`, that `robot` is working at `cell`, keeping a failure it
    /// knows of.
    pub fn hear(&mut self, observer: usize, robot: usize, cell: usize, step: u64) {
        let e = &mut self.entries[observer * self.robots + robot];
        let heard = if e.heard == Heard::Failed {
            Heard::Failed
        } else {
            Heard::Working
        };
        *e = Record { cell, step, heard };
    }

    /// Gives every robot of `members` what any of them knows of each robot.
    pub fn share(&mut self, members: &[usize]) {
        let n = self.robots;
        for robot in 0..n {
            let best = members
                .iter()
                .map(|&m| self.entries[m * n + robot])
                .fold(Record::NEVER, Record::merge);
            for &m in members {
                self.entries[m * n + robot] = best;
            }
        }
    }

    /// Gives each robot what it and its direct neighbours knew before this exchange (one hop).
    pub fn share_with_neighbours(&mut self, neighbours: &[Vec<usize>]) {
        let n = self.robots;
        self.before.clone_from(&self.entries);
        for (i, near) in neighbours.iter().enumerate() {
            if near.is_empty() {
                continue;
            }
            for robot in 0..n {
                let best = near
                    .iter()
                    .map(|&m| self.before[m * n + robot])
                    .fold(self.before[i * n + robot], Record::merge);
                self.entries[i * n + robot] = best;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharing_keeps_the_freshest_cell_and_any_failure() {
        let mut r = Records::new(3);
        r.hear(0, 2, 10, 1);
        r.hear(1, 2, 11, 4);
        r.share(&[0, 1]);
        assert_eq!(r.get(0, 2).cell, 11);
        assert_eq!(r.get(0, 2).heard, Heard::Working);
        assert_eq!(r.get(2, 0).heard, Heard::Never, "robot 2 took no part");
        r.set(
            0,
            2,
            Record {
                cell: 11,
                step: 2,
                heard: Heard::Failed,
            },
        );
        r.share(&[0, 1]);
        assert_eq!(r.get(1, 2).heard, Heard::Failed);
        assert_eq!(r.get(1, 2).step, 4);
        // A record not heard from again keeps its last cell.
        r.share(&[1]);
        assert_eq!(r.get(1, 2).cell, 11);
    }

    #[test]
    fn one_hop_sharing_does_not_relay() {
        let mut r = Records::new(3);
        for i in 0..3 {
            r.hear(i, i, 100 + i, 1);
        }
        // A chain 0 - 1 - 2: robot 0 hears 1, not 2.
        r.share_with_neighbours(&[vec![1], vec![0, 2], vec![1]]);
        assert_eq!(r.get(0, 1).cell, 101);
        assert_eq!(r.get(0, 2).heard, Heard::Never);
        assert_eq!(r.get(1, 2).cell, 102);
    }
}
