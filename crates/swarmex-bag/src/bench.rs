//! A long recording to time replaying with (`swarmex bench --replay`): a large map published whole
//! every `map_every` seconds as slam_toolbox does (its default `map_update_interval` is 5 s), its known
//! part growing from the left tenth to the whole map over the recording, and three robots' TF at 10 Hz,
//! each robot on a free cell of the known part.

use crate::{BagError, BagWriter};
use std::path::Path;
use swarmex_grid::{Grid, Terrain};
use swarmex_ros::frames::Pose2;
use swarmex_ros::msgs::*;

/// What was written.
#[derive(Clone, Copy, Debug)]
pub struct LongRecording {
    /// Map messages.
    pub maps: u64,
    /// TF messages.
    pub tf: u64,
    /// Bytes on disk.
    pub bytes: u64,
}

/// Writes `seconds` of recording of `truth` (row 0 at the origin) at `resolution`.
pub fn write_long_recording(
    path: &Path,
    truth: &Grid<Terrain>,
    resolution: f64,
    seconds: u64,
    map_every: u64,
) -> Result<LongRecording, BagError> {
    let mut out = BagWriter::create(path)?;
    let (w, h) = (truth.width(), truth.height());
    let mut written = LongRecording {
        maps: 0,
        tf: 0,
        bytes: 0,
    };
    let free_in = |cols: usize| -> Vec<usize> {
        (0..truth.len())
            .filter(|&c| c % w < cols && truth[c] == Terrain::Free)
            .step_by(9973)
            .collect()
    };
    let mut robots: Vec<usize> = Vec::new();
    for tenth in 0..seconds * 10 {
        let t_ns = tenth * 100_000_000;
        let stamp = crate::record::Stamp::from_nanos(t_ns as i64);
        if tenth % (map_every * 10) == 0 {
            // From a tenth of the map known to all of it.
            let share = 0.1 + 0.9 * ((tenth / 10) as f64 + map_every as f64) / seconds as f64;
            let cols = ((w as f64 * share.min(1.0)) as usize).max(2);
            let data = (0..truth.len())
                .map(|c| match (c % w < cols, truth[c]) {
                    (false, _) => -1,
                    (true, Terrain::Free) => 0,
                    (true, Terrain::Obstacle) => 100,
                })
                .collect();
            let cands = free_in(cols);
            if !cands.is_empty() {
                robots = (0..3).map(|i| cands[(i * cands.len()) / 3]).collect();
            }
            out.write(
                "/map",
                t_ns,
                &OccupancyGrid::at_origin("map", stamp, resolution, w, h, data),
            )?;
            written.maps += 1;
        }
        let transforms = robots
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let at = Pose2 {
                    x: ((c % w) as f64 + 0.5) * resolution,
                    y: ((c / w) as f64 + 0.5) * resolution,
                    yaw: 0.0,
                };
                TransformStamped::planar("map", &format!("robot{}/base_link", i + 1), stamp, at)
            })
            .collect();
        out.write("/tf", t_ns, &TfMessage { transforms })?;
        written.tf += 1;
    }
    out.finish()?;
    written.bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    Ok(written)
}
