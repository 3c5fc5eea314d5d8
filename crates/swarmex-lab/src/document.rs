//! The JSON document of one run, as `swarmex run --json` prints it and the Python package returns it.

use serde::Serialize;
use swarmex_sim::Report;

/// One run's document: the report's fields, the map's size, and the known share of R and B after the
/// first sensing and after each step (`steps + 1` numbers).
#[derive(Debug, Serialize)]
pub struct RunDocument<'a> {
    /// The run's report, its fields at the top level.
    #[serde(flatten)]
    pub report: &'a Report,
    /// The map's size in cells.
    pub map: MapSize,
    /// The known share of R and B after the first sensing, then after each step.
    pub coverage: &'a [f64],
}

/// A map's size in cells.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MapSize {
    /// Cells a row.
    pub width: usize,
    /// Rows.
    pub height: usize,
}
