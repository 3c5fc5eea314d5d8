//! The HTTP API and the page. Every answer is JSON but the page; a refused request gets a 4xx status
//! and `{"error": MESSAGE}`, the message the command line would give.
//!
//! - `GET /` the page; `GET /api/options` the strategies, shipped maps, limits, the table of options
//!   (key, group, kind, choices, range, default, doc), the keys of the page's form and the robot colours;
//! - `POST /api/maps?name=FILE` (the file's bytes) uploads a map: `{"upload": ID, "width", "height"}`;
//! - `POST /api/preview` (a run request) the map it names, before any run: `{"width", "height", "truth"}`;
//! - `POST /api/runs` (`{"env" | "map" | "upload", "options": {KEY: VALUE}}`) starts a run:
//!   `{"id", "width", "height", "truth", "frame"}`;
//! - `POST /api/runs/ID/step?n=K` steps it (at most K steps) and returns the frame: counters, robots,
//!   targets, paths, and the cells whose knowledge changed since the last frame;
//! - `GET /api/runs/ID/report` its `swarmex run --json` document; `GET /api/runs/ID/gif` the run so far
//!   as `swarmex run --gif` draws it; `GET /api/runs/ID/explain/ROBOT` a
//!   robot's Self-Map, Others-Map and candidates; `DELETE /api/runs/ID`.

use super::runs::{Refusal, Registry, RunRequest};
use axum::body::Bytes;
use axum::extract::{Path, Query, State};
use axum::http::{header, StatusCode};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde_json::json;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use swarmex_sim::config::{OptionSpec, Written, OPTIONS};
use swarmex_sim::StrategyKind;

type Shared = Arc<Registry>;

const PAGE: &str = include_str!("page.html");

impl IntoResponse for Refusal {
    fn into_response(self) -> Response {
        let status = StatusCode::from_u16(self.status).unwrap_or(StatusCode::BAD_REQUEST);
        (status, Json(json!({ "error": self.message }))).into_response()
    }
}

/// The router of a server holding `state`.
pub fn router(state: Shared) -> Router {
    Router::new()
        .route("/", get(|| async { Html(PAGE) }))
        .route("/api/options", get(options))
        .route("/api/maps", post(upload))
        .route("/api/preview", post(preview))
        .route("/api/runs", post(start))
        .route("/api/runs/{id}", axum::routing::delete(delete))
        .route("/api/runs/{id}/step", post(step))
        .route("/api/runs/{id}/report", get(report))
        .route("/api/runs/{id}/gif", get(gif))
        .route("/api/runs/{id}/explain/{robot}", get(explain))
        .method_not_allowed_fallback(
            |method: axum::http::Method, uri: axum::http::Uri| async move {
                Refusal {
                    status: 405,
                    message: format!(
                        "{method} {}: this route takes other methods (the Allow header names them)",
                        uri.path()
                    ),
                }
            },
        )
        .fallback(|| async {
            Refusal {
                status: 404,
                message: "no such page or API".into(),
            }
        })
        .with_state(state)
}

/// The keys the page's form shows, in its order; every other key goes in its "more options" lines.
const FORM: &[&str] = &[
    "strategy",
    "robots",
    "seed",
    "sensor_range",
    "criterion",
    "selection",
    "start",
    "comm_range",
    "failure_rate",
];

/// One option of the table as the page reads it: what it is, what it takes and its default.
fn option_json(spec: &OptionSpec) -> serde_json::Value {
    let (min, max) = spec.bounds();
    let default = match spec.default_toml() {
        Some(toml::Value::Float(f)) if !f.is_finite() => json!(spec.default_text()),
        Some(value) => serde_json::to_value(value).unwrap_or(serde_json::Value::Null),
        None => serde_json::Value::Null,
    };
    json!({
        "key": spec.key,
        "group": spec.group,
        "kind": spec.kind.name(),
        "choices": spec.kind.choices(),
        "min": min,
        "max": max,
        "expected": spec.expected(),
        "default": default,
        "default_text": spec.default_text(),
        "written": match spec.written { Written::Always => "always", Written::WhenSet => "when-set" },
        "doc": spec.doc,
    })
}

async fn options(State(state): State<Shared>) -> impl IntoResponse {
    let colours: Vec<String> = (0..swarmex_render::ROBOT_COLOURS)
        .map(|i| {
            let swarmex_render::image::Rgb([r, g, b]) = swarmex_render::robot_colour(i);
            format!("#{r:02x}{g:02x}{b:02x}")
        })
        .collect();
    Json(json!({
        "strategies": StrategyKind::all().map(|k| k.name()).collect::<Vec<_>>(),
        "maps": swarmex_sim::envs::BUILTIN_MAPS.iter().map(|m| m.name).collect::<Vec<_>>(),
        "limits": state.limits,
        "options": OPTIONS.iter().map(option_json).collect::<Vec<_>>(),
        "form": FORM,
        "robot_colours": colours,
    }))
}

async fn upload(
    State(state): State<Shared>,
    Query(q): Query<HashMap<String, String>>,
    body: Bytes,
) -> Result<impl IntoResponse, Refusal> {
    let name = q.get("name").cloned().unwrap_or_else(|| "upload".into());
    let (id, width, height) = state.upload(&name, &body)?;
    Ok(Json(
        json!({ "upload": id, "width": width, "height": height }),
    ))
}

fn run_request(body: &[u8]) -> Result<RunRequest, Refusal> {
    serde_json::from_slice(body).map_err(|e| Refusal {
        status: 400,
        message: format!("the run request: {e}"),
    })
}

async fn preview(State(state): State<Shared>, body: Bytes) -> Result<impl IntoResponse, Refusal> {
    let request = run_request(&body)?;
    let (size, truth) = tokio::task::block_in_place(|| state.preview(request))?;
    Ok(Json(json!({
        "width": size.width,
        "height": size.height,
        "truth": truth,
    })))
}

async fn start(State(state): State<Shared>, body: Bytes) -> Result<impl IntoResponse, Refusal> {
    let request = run_request(&body)?;
    let (id, size, truth, frame) = tokio::task::block_in_place(|| state.start(request))?;
    Ok(Json(json!({
        "id": id,
        "width": size.width,
        "height": size.height,
        "truth": truth,
        "frame": frame,
    })))
}

/// Runs `work` on a blocking thread and answers with what it returns. When the client goes away first,
/// the server drops this future: the flag `work` is handed is set, and the work stops at its next check
/// instead of running on for nobody.
async fn until_the_client_goes<T: Send + 'static>(
    work: impl FnOnce(&AtomicBool) -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Refusal> {
    struct SetOnDrop(Arc<AtomicBool>);
    impl Drop for SetOnDrop {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Relaxed);
        }
    }
    let gone = Arc::new(AtomicBool::new(false));
    let _guard = SetOnDrop(Arc::clone(&gone));
    tokio::task::spawn_blocking(move || work(&gone))
        .await
        .unwrap_or_else(|e| {
            Err(Refusal {
                status: 500,
                message: format!("the request failed: {e}"),
            })
        })
}

/// A number from a path or query, or a 4xx naming it.
fn number<T: std::str::FromStr>(what: &str, text: &str, status: u16) -> Result<T, Refusal> {
    text.parse().map_err(|_| Refusal {
        status,
        message: format!("{what} {text:?}: expected a whole number"),
    })
}

async fn step(
    State(state): State<Shared>,
    Path(id): Path<String>,
    Query(q): Query<HashMap<String, String>>,
) -> Result<impl IntoResponse, Refusal> {
    let id = number("run", &id, 404)?;
    let n = match q.get("n") {
        Some(n) => number("n", n, 400)?,
        None => 1,
    };
    let frame = until_the_client_goes(move |gone| state.step(id, n, gone)).await?;
    Ok(Json(frame))
}

async fn report(State(state): State<Shared>, Path(id): Path<String>) -> Result<Response, Refusal> {
    let doc = state.report(number("run", &id, 404)?)?;
    Ok((
        [(header::CONTENT_TYPE, "application/json")],
        serde_json::to_string(&doc).expect("a JSON value"),
    )
        .into_response())
}

async fn gif(State(state): State<Shared>, Path(id): Path<String>) -> Result<Response, Refusal> {
    let id = number("run", &id, 404)?;
    let bytes = until_the_client_goes(move |gone| state.gif(id, gone)).await?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/gif".to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("attachment; filename=\"swarmex-run-{id}.gif\""),
            ),
        ],
        bytes,
    )
        .into_response())
}

async fn explain(
    State(state): State<Shared>,
    Path((id, robot)): Path<(String, String)>,
) -> Result<impl IntoResponse, Refusal> {
    let (id, robot) = (number("run", &id, 404)?, number("robot", &robot, 404)?);
    Ok(Json(tokio::task::block_in_place(|| {
        state.explain(id, robot)
    })?))
}

async fn delete(
    State(state): State<Shared>,
    Path(id): Path<String>,
) -> Result<impl IntoResponse, Refusal> {
    let id = number("run", &id, 404)?;
    state.delete(id)?;
    Ok(Json(json!({ "deleted": id })))
}
