//! The runs and uploaded maps a server holds, and the limits on what one page may ask for.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use swarmex_grid::{Grid, Terrain};
use swarmex_lab::document::{MapSize, RunDocument};
use swarmex_lab::runner::RunMap;
use swarmex_maps::{Format, ReadOptions};
use swarmex_sim::envs::NamedMap;
use swarmex_sim::Config;

use super::session::{self, Frame, Session};

/// What one server accepts: refused beyond, with a message saying so.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Limits {
    /// Cells of a map.
    pub cells: usize,
    /// Robots of a run.
    pub robots: usize,
    /// Runs held at once (the oldest is not dropped: delete one first).
    pub runs: usize,
    /// Steps one request may ask for.
    pub steps_per_request: u64,
    /// Bytes of an uploaded map.
    pub upload_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            cells: 4 << 20,
            robots: 1024,
            runs: 16,
            steps_per_request: 100_000,
            upload_bytes: 32 << 20,
        }
    }
}

/// A refused request: its HTTP status and the message the page shows.
#[derive(Debug)]
pub struct Refusal {
    pub status: u16,
    pub message: String,
}

fn refuse(status: u16, message: impl std::fmt::Display) -> Refusal {
    Refusal {
        status,
        message: message.to_string(),
    }
}

/// What a page asks to start: a shipped map or recipe (`env`), a map file under the server's folder
/// (`map`), or an uploaded map (`upload`), with any configuration keys.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRequest {
    pub env: Option<String>,
    pub map: Option<String>,
    pub upload: Option<u64>,
    #[serde(default)]
    pub options: serde_json::Map<String, Value>,
}

/// An uploaded map: its name and ground truth.
struct Upload {
    map: RunMap,
}

/// The runs and uploads of one server.
pub struct Registry {
    pub limits: Limits,
    /// Each run behind its own lock, so that a long request on one does not hold up the others.
    runs: Mutex<HashMap<u64, Arc<Mutex<Session>>>>,
    uploads: Mutex<HashMap<u64, Upload>>,
    next: Mutex<u64>,
}

/// A JSON value as `--set KEY=VALUE` reads its value.
fn set_text(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

impl Registry {
    pub fn new(limits: Limits) -> Self {
        Registry {
            limits,
            runs: Mutex::new(HashMap::new()),
            uploads: Mutex::new(HashMap::new()),
            next: Mutex::new(1),
        }
    }

    fn id(&self) -> u64 {
        let mut next = self.next.lock().expect("no panics");
        *next += 1;
        *next - 1
    }

    /// Reads an uploaded map file named `name` (its extension, else its first bytes, tell the format).
    pub fn upload(&self, name: &str, bytes: &[u8]) -> Result<(u64, usize, usize), Refusal> {
        if bytes.len() > self.limits.upload_bytes {
            return Err(refuse(
                413,
                format!(
                    "{name}: {} bytes, more than the {} a map may have here",
                    bytes.len(),
                    self.limits.upload_bytes
                ),
            ));
        }
        let format =
            Format::from_extension(Path::new(name)).unwrap_or_else(|| Format::sniff(bytes));
        if format == Format::RosYaml {
            return Err(refuse(
                400,
                format!("{name}: a ROS YAML map names its image file; upload the image (.pgm or .png) itself"),
            ));
        }
        let options = ReadOptions {
            max_cells: self.limits.cells as u64,
            ..ReadOptions::default()
        };
        let map = swarmex_maps::parse(bytes, format, &options)
            .map_err(|p| refuse(400, format!("map file {name}{}: {}", p.place, p.message)))?;
        let (w, h) = (map.cells.width(), map.cells.height());
        let unknown = map.counts().unknown;
        let map = RunMap {
            truth: map.truth(),
            resolution: map.resolution,
            unmapped: (unknown > 0).then(|| map.unknown_cells()),
        };
        let id = self.id();
        self.uploads
            .lock()
            .expect("no panics")
            .insert(id, Upload { map });
        Ok((id, w, h))
    }

    /// The configuration a request asks for, checked against the limits.
    fn config(&self, request: &RunRequest) -> Result<Config, Refusal> {
        let mut config = Config::default();
        for (key, value) in &request.options {
            config
                .set(key, &set_text(value))
                .map_err(|e| refuse(400, e))?;
        }
        if config.robots > self.limits.robots {
            return Err(refuse(
                422,
                format!(
                    "robots = {}: this server runs at most {} robots",
                    config.robots, self.limits.robots
                ),
            ));
        }
        Ok(config)
    }

    /// The ground truth a request names, with its resolution (metres a cell) when known; read under
    /// the server's cell limit, checked before allocating. Sets `config.map` to what it read.
    fn truth(&self, request: &RunRequest, config: &mut Config) -> Result<RunMap, Refusal> {
        let map = match (&request.env, &request.map, request.upload) {
            (Some(env), None, None) => {
                match NamedMap::parse(env) {
                    Ok(Some(named)) => {
                        // A recipe's size is known before it is generated.
                        let (w, h) = named.recipe().size();
                        if w.saturating_mul(h) > self.limits.cells {
                            return Err(self.too_large(w.saturating_mul(h)));
                        }
                        config.map = named.name()
                    }
                    Ok(None) => {
                        return Err(refuse(
                            400,
                            format!(
                                "env {env:?}: expected a shipped map ({}) or a recipe",
                                swarmex_lab::load::shipped_names()
                            ),
                        ))
                    }
                    Err(e) => return Err(refuse(400, format!("env {env:?}: {e}"))),
                }
                self.read(config)?
            }
            (None, Some(map), None) => {
                // Files under the folder the server was started in, nowhere else.
                let path = Path::new(map);
                if path.is_absolute()
                    || path
                        .components()
                        .any(|c| matches!(c, std::path::Component::ParentDir))
                {
                    return Err(refuse(
                        403,
                        format!("map {map:?}: only map files under the server's folder are served (a relative path without ..)"),
                    ));
                }
                config.map = map.clone();
                self.read(config)?
            }
            (None, None, Some(id)) => {
                let uploads = self.uploads.lock().expect("no panics");
                let up = uploads.get(&id).ok_or_else(|| {
                    refuse(404, format!("upload {id}: no such map (upload it first)"))
                })?;
                up.map.clone()
            }
            (None, None, None) => self.read(config)?,
            _ => return Err(refuse(400, "give one of env, map and upload")),
        };
        if map.truth.len() > self.limits.cells {
            return Err(self.too_large(map.truth.len()));
        }
        Ok(map)
    }

    fn too_large(&self, cells: usize) -> Refusal {
        refuse(
            413,
            format!(
                "a map of {cells} cells: this server takes at most {}",
                self.limits.cells
            ),
        )
    }

    /// Reads `config.map` under the server's cell limit, the run's own configuration left as given.
    fn read(&self, config: &Config) -> Result<RunMap, Refusal> {
        let mut reading = config.clone();
        reading.reading.max_cells = reading.reading.max_cells.min(self.limits.cells as u64);
        let capped = reading.reading.max_cells < config.reading.max_cells;
        let loaded = swarmex_lab::load_map(&reading, Path::new("")).map_err(|e| {
            let message = e.to_string();
            // Where the server's own cap refused it, max_cells cannot raise it.
            match capped && message.contains("max_cells") {
                true => refuse(
                    413,
                    message
                        .replace("(raise it with max_cells)", "(this server's limit)")
                        .replace(
                            &format!("max_cells = {}", self.limits.cells),
                            &format!("this server's limit of {} cells", self.limits.cells),
                        )
                        .replace(
                            "; raise max_cells for a larger map",
                            &format!(
                                "; this server takes maps of at most {} cells",
                                self.limits.cells
                            ),
                        ),
                ),
                false => refuse(400, message),
            }
        })?;
        Ok(loaded.run_map())
    }

    /// The map a request names, before any run: its size and ground truth (a code a cell, row by
    /// row), for the page to place robots on.
    pub fn preview(&self, request: RunRequest) -> Result<(MapSize, String), Refusal> {
        let mut config = self.config(&request)?;
        let map = self.truth(&request, &mut config)?;
        Ok(truth_rows(&map.truth))
    }

    /// Starts a run; returns its id, the map's size and truth (a code a cell, row by row), and the
    /// first frame.
    pub fn start(&self, request: RunRequest) -> Result<(u64, MapSize, String, Frame), Refusal> {
        if self.runs.lock().expect("no panics").len() >= self.limits.runs {
            return Err(refuse(
                429,
                format!(
                    "this server holds {} runs, its most: delete one (DELETE /api/runs/ID) first",
                    self.limits.runs
                ),
            ));
        }
        let mut config = self.config(&request)?;
        let map = self.truth(&request, &mut config)?;
        let (size, rows) = truth_rows(&map.truth);
        let sim = swarmex_lab::prepare::simulation(&config, &map).map_err(|e| refuse(400, e))?;
        let mut session = Session::new(sim);
        let frame = session.frame();
        let id = self.id();
        self.runs
            .lock()
            .expect("no panics")
            .insert(id, Arc::new(Mutex::new(session)));
        Ok((id, size, rows, frame))
    }

    /// Runs `f` on run `id` under its own lock (the registry's is not held meanwhile).
    fn with<T>(
        &self,
        id: u64,
        f: impl FnOnce(&mut Session) -> Result<T, Refusal>,
    ) -> Result<T, Refusal> {
        let session = self
            .runs
            .lock()
            .expect("no panics")
            .get(&id)
            .cloned()
            .ok_or_else(|| refuse(404, format!("run {id}: no such run")))?;
        let mut session = session.lock().expect("no panics");
        f(&mut session)
    }

    /// Steps run `id` up to `n` steps (fewer when it ends) and returns the frame.
    pub fn step(&self, id: u64, n: u64, gone: &AtomicBool) -> Result<Frame, Refusal> {
        if n > self.limits.steps_per_request {
            return Err(refuse(
                422,
                format!(
                    "n = {n}: at most {} steps a request",
                    self.limits.steps_per_request
                ),
            ));
        }
        self.with(id, |s| {
            s.advance(n, gone);
            Ok(s.frame())
        })
    }

    /// The run's document, as `swarmex run --json` prints it (for the run so far).
    pub fn report(&self, id: u64) -> Result<Value, Refusal> {
        self.with(id, |s| {
            let report = s.sim.report();
            let truth = &s.sim.world().truth;
            let doc = RunDocument {
                report: &report,
                map: MapSize {
                    width: truth.width(),
                    height: truth.height(),
                },
                coverage: s.trace.coverage(),
            };
            serde_json::to_value(doc).map_err(|e| refuse(500, e))
        })
    }

    /// The run so far as a GIF, drawn as `swarmex run --gif` draws it: replayed from its start (runs
    /// are deterministic), outside the run's lock.
    pub fn gif(&self, id: u64, gone: &AtomicBool) -> Result<Vec<u8>, Refusal> {
        let (sim, until) = self.with(id, |s| {
            let sim = s.restart().map_err(|e| refuse(500, e))?;
            Ok((sim, s.sim.world().steps))
        })?;
        session::animate(sim, until, gone)
            .map_err(|e| refuse(500, format!("cannot encode the GIF: {e}")))
    }

    /// Robot `robot`'s Self-Map and Others-Map (cells to 0.01; null where unreachable), its candidate
    /// cells and its target.
    pub fn explain(&self, id: u64, robot: usize) -> Result<Value, Refusal> {
        self.with(id, |s| {
            let w = s.sim.world();
            let e = s.sim.explain(robot).ok_or_else(|| {
                refuse(
                    404,
                    format!(
                        "robot {robot}: the team has robots 0 to {}",
                        w.positions.len() - 1
                    ),
                )
            })?;
            let cells = |g: &Grid<swarmex_dt::Dist>| -> Vec<Option<f64>> {
                g.cells()
                    .iter()
                    .map(|d| d.to_cells().map(|v| (v * 100.0).round() / 100.0))
                    .collect()
            };
            let xy = |c: usize| session::xy(w, c);
            let candidates: Vec<[usize; 2]> = e.candidates.iter().map(|&c| xy(c)).collect();
            let target = s.sim.plans().get(robot).and_then(|p| p.target).map(xy);
            Ok(serde_json::json!({
                "robot": robot,
                "step": w.steps,
                "self_map": cells(&e.self_map),
                "others_map": cells(&e.others_map),
                "candidates": candidates,
                "target": target,
            }))
        })
    }

    /// Drops run `id`.
    pub fn delete(&self, id: u64) -> Result<(), Refusal> {
        self.runs
            .lock()
            .expect("no panics")
            .remove(&id)
            .map(|_| ())
            .ok_or_else(|| refuse(404, format!("run {id}: no such run")))
    }
}

/// A map's size and its ground truth as the page reads it: `1` free, `2` obstacle, row by row.
fn truth_rows(truth: &Grid<Terrain>) -> (MapSize, String) {
    let size = MapSize {
        width: truth.width(),
        height: truth.height(),
    };
    let rows = truth
        .cells()
        .iter()
        .map(|t| if *t == Terrain::Free { '1' } else { '2' })
        .collect();
    (size, rows)
}
