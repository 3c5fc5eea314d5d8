//! The failures a run is given: `failures = "ROBOT@STEP,..."` (SPEC 12).

use serde::{Deserialize, Serialize};

/// One robot's failure: `robot` stops for good at the start of step `step` (from 1), doing nothing in it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Failure {
    /// The robot, from 0.
    pub robot: usize,
    /// The step it fails in, from 1.
    pub step: u64,
}

/// The failures given in a run's configuration, in the order written; written and read as
/// `"ROBOT@STEP,ROBOT@STEP"` (empty: none).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FailureList(pub Vec<Failure>);

impl FailureList {
    /// Returns true when no failure is given.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl std::fmt::Display for FailureList {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, x) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}@{}", x.robot, x.step)?;
        }
        Ok(())
    }
}

impl std::str::FromStr for FailureList {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let expected = |item: &str| {
            format!(
                "{item:?}: expected ROBOT@STEP (a robot number from 0 and a whole step from 1), \
                 comma-separated, like \"0@10,3@25\""
            )
        };
        let mut list = Vec::new();
        for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
            let (robot, step) = item.split_once('@').ok_or_else(|| expected(item))?;
            let robot: usize = robot.trim().parse().map_err(|_| expected(item))?;
            let step: u64 = step.trim().parse().map_err(|_| expected(item))?;
            if step == 0 {
                return Err(expected(item));
            }
            list.push(Failure { robot, step });
        }
        Ok(FailureList(list))
    }
}

impl Serialize for FailureList {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for FailureList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}
