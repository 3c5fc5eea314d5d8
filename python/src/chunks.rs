//! A sweep through the caller's executor (`swarmex.sweep(..., executor=...)`): the folder held here
//! while rows arrive ([`ChunkedSweep`]), and the function each worker runs on its chunk
//! ([`run_chunk`]). See `swarmex_lab::chunks`.

use crate::{experiment_of, load_error, value_error};
use pyo3::prelude::*;
use std::path::Path;
use swarmex_lab::chunks::{self, ChunkRows};
use swarmex_lab::sweep::SweepError;

/// A chunk's rows as they travel: the experiment's identity and each run's two rows of fields.
type Rows = (String, Vec<(Vec<String>, Vec<String>)>);

fn sweep_error(e: SweepError) -> PyErr {
    match e {
        SweepError::Map(e) => load_error(e),
        other => value_error(other),
    }
}

/// Runs the runs `indices` of an experiment (TOML text, or JSON with `json`), map files relative to
/// `base`, on one thread; returns their rows.
#[pyfunction]
pub fn run_chunk(
    py: Python<'_>,
    text: &str,
    json: bool,
    named: &str,
    base: &str,
    indices: Vec<usize>,
) -> PyResult<Rows> {
    let experiment = experiment_of(text, json, named)?;
    let rows = py
        .detach(|| chunks::run_chunk(&experiment, Path::new(base), &indices))
        .map_err(sweep_error)?;
    Ok((rows.identity, rows.rows))
}

/// A results folder held while the rows of its runs come back from an executor.
#[pyclass(unsendable)]
pub struct ChunkedSweep {
    inner: Option<chunks::ChunkedSweep>,
    dir: String,
}

#[pymethods]
impl ChunkedSweep {
    /// Opens (creating) the results folder `out` of an experiment, taking its lock.
    #[new]
    fn new(text: &str, json: bool, named: &str, out: Option<&str>) -> PyResult<Self> {
        let experiment = experiment_of(text, json, named)?;
        let dir = match out {
            Some(out) => std::path::PathBuf::from(out),
            None => Path::new("results").join(&experiment.name),
        };
        let inner = chunks::ChunkedSweep::open(&experiment, &dir).map_err(sweep_error)?;
        Ok(ChunkedSweep {
            inner: Some(inner),
            dir: dir.display().to_string(),
        })
    }

    /// The places in the run set of the runs the folder lacks.
    fn pending(&self) -> PyResult<Vec<usize>> {
        Ok(self.held()?.pending())
    }

    /// How many runs the experiment has.
    fn total(&self) -> PyResult<usize> {
        Ok(self.held()?.total())
    }

    /// Appends a chunk's rows (those of runs the folder lacks); returns how many. Rows of another
    /// experiment are refused whole.
    fn accept(
        &mut self,
        identity: String,
        rows: Vec<(Vec<String>, Vec<String>)>,
    ) -> PyResult<usize> {
        let inner = self
            .inner
            .as_mut()
            .ok_or_else(|| value_error("the sweep is closed"))?;
        inner
            .accept(&ChunkRows { identity, rows })
            .map_err(value_error)
    }

    /// Writes `runs.csv` sorted and the summaries, releases the folder, and returns it.
    fn finish(&mut self) -> PyResult<String> {
        let inner = self
            .inner
            .take()
            .ok_or_else(|| value_error("the sweep is closed"))?;
        inner.finish().map_err(sweep_error)?;
        Ok(self.dir.clone())
    }

    /// Releases the folder without finishing: the rows appended so far stay, and a later sweep resumes.
    fn close(&mut self) {
        self.inner = None;
    }
}

impl ChunkedSweep {
    fn held(&self) -> PyResult<&chunks::ChunkedSweep> {
        self.inner
            .as_ref()
            .ok_or_else(|| value_error("the sweep is closed"))
    }
}
