//! Shards of an experiment's run set (`--shard K/N`): which runs each one takes, the marker a shard's
//! results folder keeps (so that it resumes only its own shard and `swarmex status` can tell how far it
//! is from the folder alone), and whether folders together hold the whole run set.

use crate::record::{RunKey, Schema};
use crate::store::{self, StoreError, IDENTITY_FILE, RUNS_FILE};
use crate::{Experiment, RunSpec};
use std::collections::HashSet;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// The file in a shard's results folder that names its shard and the trials of its run set
/// (`shard = "K/N"`, `trials = T`: the identity file leaves trials out, and a shard's runs depend on
/// them).
pub const SHARD_FILE: &str = "shard.toml";

/// What a shard's folder holds: which shard, of a run set of how many trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Marker {
    /// The shard.
    pub shard: Shard,
    /// The trials of the run set it is a shard of.
    pub trials: usize,
}

impl fmt::Display for Marker {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "shard {} of {} trials", self.shard, self.trials)
    }
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MarkerFile {
    shard: String,
    trials: usize,
}

/// Shard `index` of `count` (from 1): the runs whose place `i` in the run set has
/// `i % count == index - 1`. The shards of one count are disjoint and together cover the run set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Returns shard `index` of `count`, or why there is none.
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if index == 0 || count == 0 || index > count {
            return Err(format!(
                "expected K/N with 1 <= K <= N, e.g. 2/8; got {index}/{count}"
            ));
        }
        Ok(Shard { index, count })
    }

    /// Reads `K/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let err = || format!("expected K/N with 1 <= K <= N, e.g. 2/8; got {text:?}");
        let (k, n) = text.trim().split_once('/').ok_or_else(err)?;
        let k = k.trim().parse().map_err(|_| err())?;
        let n = n.trim().parse().map_err(|_| err())?;
        Shard::new(k, n).map_err(|_| err())
    }

    /// The shard's number, from 1.
    pub fn index(self) -> usize {
        self.index
    }

    /// How many shards the run set is cut into.
    pub fn count(self) -> usize {
        self.count
    }

    /// Returns the shard's runs of `runs`, in their order.
    pub fn runs(self, runs: Vec<RunSpec>) -> Vec<RunSpec> {
        runs.into_iter()
            .enumerate()
            .filter(|(i, _)| i % self.count == self.index - 1)
            .map(|(_, r)| r)
            .collect()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Returns what the results folder `dir` holds (`None`: no marker, a whole run set).
pub fn read_marker(dir: &Path) -> Result<Option<Marker>, StoreError> {
    let path = dir.join(SHARD_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(error) => return Err(StoreError::Io { path, error }),
    };
    let bad = |reason: String| StoreError::BadShard {
        path: path.clone(),
        reason,
    };
    let file: MarkerFile = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let shard = Shard::parse(&file.shard).map_err(bad)?;
    Ok(Some(Marker {
        shard,
        trials: file.trials,
    }))
}

/// Makes the folder `dir` (held by this process) say it holds `marker`: refuses a folder that holds
/// another shard (or one of another number of trials), or rows of other runs, and writes the marker of
/// a new one (or of a shard's folder from before the markers, all of whose rows are the shard's:
/// `rows_fit`). Without a marker, refuses a shard's folder.
pub(crate) fn mark(dir: &Path, marker: Option<Marker>, rows_fit: bool) -> Result<(), StoreError> {
    let held = read_marker(dir)?;
    match (held, marker) {
        (Some(h), Some(m)) if h == m => Ok(()),
        (None, Some(m)) if rows_fit => {
            let path = dir.join(SHARD_FILE);
            let file = MarkerFile {
                shard: m.shard.to_string(),
                trials: m.trials,
            };
            let text = toml::to_string(&file).expect("a marker always serialises");
            store::write_atomic(&path, text.as_bytes())
                .map_err(|error| StoreError::Io { path, error })
        }
        (None, None) => Ok(()),
        (held, asked) => Err(StoreError::OtherShard {
            dir: dir.into(),
            held: held.map_or("the whole run set".into(), |h| h.to_string()),
            asked: asked.map_or("the whole run set".into(), |m| m.to_string()),
        }),
    }
}

/// Removes the shard marker of the folder `dir` (held by this process), which now holds more than one
/// shard (`swarmex merge`).
pub fn unmark(dir: &Path) -> Result<(), StoreError> {
    let path = dir.join(SHARD_FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != io::ErrorKind::NotFound => Err(StoreError::Io { path, error: e }),
        _ => Ok(()),
    }
}

/// How far one results folder is: the experiment's name, its shard, and how many of the shard's runs
/// (of the whole run set, without a shard) it holds.
#[derive(Clone, Debug)]
pub struct Progress {
    /// The folder.
    pub dir: PathBuf,
    /// The experiment's name.
    pub experiment: String,
    /// The shard it holds (`None`: the whole run set).
    pub shard: Option<Shard>,
    /// The rows it holds of its runs.
    pub done: usize,
    /// Its runs (`None` for a folder without a marker, whose trials its files do not say).
    pub total: Option<usize>,
}

/// Reads how far the results folder `dir` is, from its files alone (a folder being written reads as
/// far as its last whole row); returns it with the folder's experiment (with a shard's marker, of
/// the marker's trials).
pub fn progress(dir: &Path) -> Result<(Progress, Experiment), StoreError> {
    let id_path = dir.join(IDENTITY_FILE);
    let identity = match std::fs::read_to_string(&id_path) {
        Ok(text) => text,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(StoreError::NotResults { dir: dir.into() })
        }
        Err(error) => {
            return Err(StoreError::Io {
                path: id_path,
                error,
            })
        }
    };
    let mut experiment = Experiment::from_toml(&identity).map_err(|e| StoreError::BadShard {
        path: id_path.clone(),
        reason: e.to_string(),
    })?;
    let marker = read_marker(dir)?;
    let runs_path = dir.join(RUNS_FILE);
    let rows = match runs_path.exists() {
        true => store::read_runs_so_far(&runs_path, &Schema::of(&experiment))?,
        false => Vec::new(),
    };
    let (done, total) = match marker {
        Some(m) => {
            experiment.trials = m.trials;
            let runs = m.shard.runs(experiment.runs());
            let wanted: HashSet<RunKey> = runs.iter().map(|r| RunKey::of(&experiment, r)).collect();
            let done = rows.iter().filter(|r| wanted.contains(&r.key())).count();
            (done, Some(wanted.len()))
        }
        None => (rows.len(), None),
    };
    let progress = Progress {
        dir: dir.into(),
        experiment: experiment.name.clone(),
        shard: marker.map(|m| m.shard),
        done,
        total,
    };
    Ok((progress, experiment))
}

/// Returns the shards of the count of `given` that are not among them, when every one of `given` is
/// of one count (`None` when there are none, or counts differ).
pub fn absent(given: &[Shard]) -> Option<Vec<Shard>> {
    let n = given.first()?.count;
    if given.iter().any(|s| s.count != n) {
        return None;
    }
    let missing = (1..=n).filter(|&k| !given.iter().any(|s| s.index == k));
    Some(missing.map(|index| Shard { index, count: n }).collect())
}

/// Shards as `1/4, 3/4`.
pub fn listed(shards: &[Shard]) -> String {
    let names: Vec<String> = shards.iter().map(Shard::to_string).collect();
    names.join(", ")
}

/// Returns the runs of `experiment` that none of `held` is, in run-set order.
pub fn missing(experiment: &Experiment, held: &HashSet<RunKey>) -> Vec<RunKey> {
    experiment
        .runs()
        .iter()
        .map(|r| RunKey::of(experiment, r))
        .filter(|k| !held.contains(k))
        .collect()
}

/// Checks that `records`, merged from the folders `dirs`, hold every run of `experiment`; if not, says
/// which shards fall short (from the folders' markers) or which run is the first missing.
pub fn check_cover(
    dirs: &[PathBuf],
    experiment: &Experiment,
    records: &[crate::RunRecord],
) -> Result<(), StoreError> {
    let mut markers = Vec::new();
    for dir in dirs {
        if let Some(m) = read_marker(dir)? {
            markers.push((dir, m));
        }
    }
    // The trials of the run set: the shards' (which must agree), else as many as the rows number.
    let trials: HashSet<usize> = markers.iter().map(|(_, m)| m.trials).collect();
    if trials.len() > 1 {
        let said: Vec<String> = markers
            .iter()
            .map(|(d, m)| format!("{} holds {m}", d.display()))
            .collect();
        return Err(StoreError::MixedTrials {
            said: said.join(", "),
        });
    }
    let mut whole = experiment.clone();
    whole.trials = match trials.iter().next() {
        Some(&t) => t,
        None => records.iter().map(|r| r.trial + 1).max().unwrap_or(1),
    };
    let held: HashSet<RunKey> = records.iter().map(|r| r.key()).collect();
    let missing = missing(&whole, &held);
    let Some(first) = missing.first() else {
        return Ok(());
    };
    let mut short = Vec::new();
    for (dir, m) in &markers {
        let (p, _) = progress(dir)?;
        let total = p.total.unwrap_or(0);
        if p.done < total {
            short.push(format!(
                "shard {} in {} has {} of {}",
                m.shard,
                dir.display(),
                p.done,
                total
            ));
        }
    }
    let given: Vec<Shard> = markers.iter().map(|(_, m)| m.shard).collect();
    if let Some(absent) = absent(&given).filter(|a| !a.is_empty()) {
        short.push(format!("no folder holds shard {}", listed(&absent)));
    }
    if short.is_empty() {
        short.push(format!(
            "the first missing is {}, {}, {} robots, trial {}",
            first.environment, first.strategy, first.robots, first.trial
        ));
    }
    Err(StoreError::Incomplete {
        held: held.len(),
        total: held.len() + missing.len(),
        detail: short.join("; "),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_read_checked_and_cut_the_run_set_apart() {
        assert_eq!(Shard::parse(" 2/8\n").unwrap().to_string(), "2/8");
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(
                Shard::parse(bad).unwrap_err().contains("expected K/N"),
                "{bad}"
            );
        }
        let experiment = Experiment::from_toml(
            "maps = ['empty', 'maze']\nrobots = [1, 2]\ntrials = 3\nstrategies = ['tang-jarvis']\n",
        )
        .unwrap();
        let all: Vec<RunKey> = experiment
            .runs()
            .iter()
            .map(|r| RunKey::of(&experiment, r))
            .collect();
        for count in 1..=5 {
            let mut seen = Vec::new();
            for index in 1..=count {
                let shard = Shard::new(index, count).unwrap();
                let runs = shard.runs(experiment.runs());
                seen.extend(runs.iter().map(|r| RunKey::of(&experiment, r)));
            }
            seen.sort();
            let mut whole = all.clone();
            whole.sort();
            assert_eq!(seen, whole, "{count} shards cover the run set once");
        }
        let held: HashSet<RunKey> = all[1..].iter().cloned().collect();
        assert_eq!(missing(&experiment, &held), vec![all[0].clone()]);
    }
}
