//! `swarmex serve` over HTTP: a server on a free port, driven as the page drives it, its answers checked
//! against `swarmex run --json`, every refusal a 4xx with a JSON error.

use crate::common::{stdout, swarmex};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A server on a free port of 127.0.0.1, stopped when dropped.
struct Server {
    child: Child,
    port: u16,
}

impl Server {
    fn start() -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_swarmex"))
            .args(["serve", "--port", "0"])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary runs");
        let mut line = String::new();
        BufReader::new(child.stdout.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        let port = line
            .trim()
            .trim_end_matches('/')
            .rsplit(':')
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("the first line names the address: {line:?}"));
        Server { child, port }
    }

    /// Sends one request and returns the status and the body.
    fn call(&self, method: &str, path: &str, body: &[u8]) -> (u16, Vec<u8>) {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        let head = format!(
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
            body.len()
        );
        stream.write_all(head.as_bytes()).unwrap();
        stream.write_all(body).unwrap();
        let mut answer = Vec::new();
        stream.read_to_end(&mut answer).unwrap();
        let split = answer.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
        let head = String::from_utf8_lossy(&answer[..split]).to_string();
        let status = head.split(' ').nth(1).unwrap().parse().unwrap();
        let mut body = answer[split + 4..].to_vec();
        if head
            .to_ascii_lowercase()
            .contains("transfer-encoding: chunked")
        {
            body = unchunk(&body);
        }
        (status, body)
    }

    fn json(&self, method: &str, path: &str, body: &str) -> (u16, serde_json::Value) {
        let (status, bytes) = self.call(method, path, body.as_bytes());
        let value = serde_json::from_slice(&bytes).unwrap_or_else(|e| {
            panic!(
                "{method} {path}: not JSON ({e}): {}",
                String::from_utf8_lossy(&bytes)
            )
        });
        (status, value)
    }
}

fn unchunk(mut body: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line_end = body.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&body[..line_end]).unwrap().trim(), 16)
                .unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&body[line_end + 2..line_end + 2 + size]);
        body = &body[line_end + 4 + size..];
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn a_run_driven_over_http_is_the_command_lines_run() {
    let server = Server::start();
    let (status, page) = server.call("GET", "/", b"");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<canvas id=\"map\""));
    for (request, args) in [
        (
            r#"{"env": "maze", "options": {"robots": 3}}"#,
            vec!["--env", "maze", "--robots", "3"],
        ),
        (
            r#"{"env": "random", "options": {"robots": 5, "strategy": "minpos", "sensor_range": 4, "criterion": "time"}}"#,
            vec![
                "--env",
                "random",
                "--robots",
                "5",
                "--strategy",
                "minpos",
                "--set",
                "sensor_range=4",
                "--set",
                "criterion=time",
            ],
        ),
    ] {
        let (status, started) = server.json("POST", "/api/runs", request);
        assert_eq!(status, 200, "{started}");
        let id = started["id"].as_u64().unwrap();
        let (w, h) = (
            started["width"].as_u64().unwrap() as usize,
            started["height"].as_u64().unwrap() as usize,
        );
        assert_eq!(started["truth"].as_str().unwrap().len(), w * h);
        // Step in small requests, as the page plays, rebuilding the map from the changed cells.
        let mut known = vec![0u64; w * h];
        let mut frame = started["frame"].clone();
        let mut steps: Vec<serde_json::Value> = Vec::new();
        loop {
            // Each step once, in order, ending with the frame's own; each cell at the step it became
            // known, never before a step already sent.
            let sent = frame["steps"].as_array().unwrap();
            assert_eq!(sent.last().unwrap()["step"], frame["step"]);
            for s in sent {
                assert_eq!(s["step"].as_u64(), Some(steps.len() as u64));
                steps.push(s.clone());
            }
            let first = sent[0]["step"].as_u64().unwrap();
            for c in frame["changed"].as_array().unwrap() {
                let (x, y, code, at) = (
                    c[0].as_u64().unwrap(),
                    c[1].as_u64().unwrap(),
                    c[2].as_u64().unwrap(),
                    c[3].as_u64().unwrap(),
                );
                assert!(first <= at && at <= frame["step"].as_u64().unwrap());
                assert_eq!(known[y as usize * w + x as usize], 0, "a cell known twice");
                known[y as usize * w + x as usize] = code;
            }
            if frame["done"] == true {
                break;
            }
            let (status, next) = server.json("POST", &format!("/api/runs/{id}/step?n=7"), "");
            assert_eq!(status, 200);
            frame = next;
        }
        let (status, report) = server.json("GET", &format!("/api/runs/{id}/report"), "");
        assert_eq!(status, 200);
        let mut cli = args.clone();
        cli.push("--json");
        cli.insert(0, "run");
        let expected: serde_json::Value = serde_json::from_str(&stdout(&swarmex(&cli))).unwrap();
        assert_eq!(report, expected, "{request}");
        let rebuilt = known.iter().filter(|&&c| c != 0).count() as u64;
        assert_eq!(rebuilt, report["explored_cells"].as_u64().unwrap());
        assert_eq!(frame["step"], report["steps"]);
        // Every step's known share is the report's coverage curve; the last cells are its ends.
        let shares: Vec<_> = steps.iter().map(|s| s["known_fraction"].clone()).collect();
        assert_eq!(&serde_json::Value::from(shares), &report["coverage"]);
        let ends: Vec<_> = report["robots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["end"].clone())
            .collect();
        assert_eq!(
            steps.last().unwrap()["positions"],
            serde_json::Value::from(ends)
        );
        assert_eq!(
            steps.last().unwrap()["energy"].as_f64(),
            report["energy"].as_f64()
        );
        // The planner's maps of a robot.
        let (status, e) = server.json("GET", &format!("/api/runs/{id}/explain/1"), "");
        assert_eq!(status, 200);
        assert_eq!(e["self_map"].as_array().unwrap().len(), w * h);
        assert_eq!(e["step"], report["steps"]);
        let end = &report["robots"][1]["end"];
        let at = |v: &serde_json::Value| v.as_u64().unwrap() as usize;
        assert_eq!(e["self_map"][at(&end[1]) * w + at(&end[0])], 0.0);
        // The GIF of the run is the one `swarmex run --gif` draws.
        let (status, gif) = server.call("GET", &format!("/api/runs/{id}/gif"), b"");
        assert_eq!(status, 200);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.gif");
        let mut cli = args.clone();
        cli.insert(0, "run");
        cli.extend(["--gif", path.to_str().unwrap()]);
        stdout(&swarmex(&cli));
        assert!(gif == std::fs::read(&path).unwrap(), "the GIFs differ");
        let (status, gone) = server.json("DELETE", &format!("/api/runs/{id}"), "");
        assert_eq!((status, gone["deleted"].as_u64()), (200, Some(id)));
    }
}

/// Between plans a robot walks its path, and the frame draws what is still ahead of it: a path that
/// starts next to the robot and ends at its target.
#[test]
fn the_paths_drawn_are_what_is_still_ahead() {
    let server = Server::start();
    let (status, started) = server.json(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"robots": 3, "replan_every": 5}}"#,
    );
    assert_eq!(status, 200, "{started}");
    let id = started["id"].as_u64().unwrap();
    let mut walked = 0;
    for _ in 0..12 {
        let (status, frame) = server.json("POST", &format!("/api/runs/{id}/step?n=1"), "");
        assert_eq!(status, 200, "{frame}");
        let cell = |v: &serde_json::Value| [v[0].as_i64().unwrap(), v[1].as_i64().unwrap()];
        for (r, path) in frame["paths"].as_array().unwrap().iter().enumerate() {
            let path = path.as_array().unwrap();
            let Some(first) = path.first() else { continue };
            let (at, next) = (cell(&frame["positions"][r]), cell(first));
            assert_eq!(
                (at[0] - next[0]).abs().max((at[1] - next[1]).abs()),
                1,
                "step {}: robot {r} at {at:?}, its path starts at {next:?}",
                frame["step"]
            );
            assert_eq!(cell(path.last().unwrap()), cell(&frame["targets"][r]));
            walked += 1;
        }
    }
    assert!(walked > 0, "no robot had a path");
}

/// The page builds its form from what the server serves: every key of a configuration, with the default
/// a default run reports, the choices the command line accepts, and the colours the GIFs draw robots in.
#[test]
fn the_options_it_serves_are_the_runs_defaults_and_the_pictures_colours() {
    let server = Server::start();
    let (status, served) = server.json("GET", "/api/options", "");
    assert_eq!(status, 200);
    let report: serde_json::Value = serde_json::from_str(&stdout(&swarmex(&[
        "run",
        "--env",
        "maze",
        "--max-steps",
        "1",
        "--json",
    ])))
    .unwrap();
    let written = report["config"].as_object().unwrap();
    let options = served["options"].as_array().unwrap();
    let keys: Vec<&str> = options.iter().map(|o| o["key"].as_str().unwrap()).collect();
    for key in written.keys() {
        assert!(
            keys.contains(&key.as_str()),
            "{key} is written but not served"
        );
    }
    for option in options {
        let key = option["key"].as_str().unwrap();
        let default = &option["default"];
        if option["written"] == "always" && !default.is_null() && key != "max_steps" && key != "map"
        {
            assert_eq!(
                &written[key], default,
                "{key}: the served default is not a default run's"
            );
        }
        if option["written"] == "when-set" {
            assert!(
                !written.contains_key(key),
                "{key} is written though not set"
            );
        }
        for choice in option["choices"].as_array().unwrap() {
            let set = format!("{key}={}", choice.as_str().unwrap());
            // `start = fixed` needs its starts: a refusal that names them is an accepted choice.
            let out = swarmex(&["run", "--env", "maze", "--max-steps", "1", "--set", &set]);
            // So is `end = base-knows`, which needs a base.
            let text = crate::common::stderr(&out);
            let refused_for_starts = text.contains("starts") || text.contains("without a base");
            assert!(
                out.status.success() || refused_for_starts,
                "{set} is served but refused"
            );
        }
    }
    let form: Vec<&str> = served["form"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert!(form.iter().all(|k| keys.contains(k)), "{form:?}");
    let colours = served["robot_colours"].as_array().unwrap();
    assert_eq!(colours.len(), swarmex_render::ROBOT_COLOURS);
    for (i, colour) in colours.iter().enumerate() {
        let swarmex_render::image::Rgb([r, g, b]) = swarmex_render::robot_colour(i);
        assert_eq!(
            colour.as_str().unwrap(),
            format!("#{r:02x}{g:02x}{b:02x}"),
            "robot {i}"
        );
    }
    // Robot i is drawn as robot i % ROBOT_COLOURS by the pictures too.
    let n = swarmex_render::ROBOT_COLOURS;
    assert_eq!(
        swarmex_render::robot_colour(n + 7),
        swarmex_render::robot_colour(7)
    );
}

#[test]
fn bad_requests_get_a_4xx_with_the_message() {
    let server = Server::start();
    let refused = |method: &str, path: &str, body: &str, status: u16, needle: &str| {
        let (got, value) = server.json(method, path, body);
        assert_eq!(got, status, "{method} {path} {body}: {value}");
        let message = value["error"]
            .as_str()
            .unwrap_or_else(|| panic!("an error: {value}"));
        assert!(
            message.contains(needle),
            "{method} {path}: {message:?} lacks {needle:?}"
        );
    };
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"sensor_rnage": 3}}"#,
        400,
        "unknown key \"sensor_rnage\" (did you mean \"sensor_range\"?)",
    );
    // A route asked with a method it does not take answers JSON too.
    refused(
        "GET",
        "/api/runs",
        "",
        405,
        "GET /api/runs: this route takes other methods",
    );
    refused("PUT", "/api/options", "", 405, "PUT /api/options");
    // The server's own cap on cells is its limit, which max_cells cannot raise.
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "random?width=4000&height=4000", "options": {"max_cells": 100000000}}"#,
        413,
        "this server takes at most",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"criterion": "fast"}}"#,
        400,
        "criterion = fast",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "atlantis"}"#,
        400,
        "env \"atlantis\"",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "map": "x.map"}"#,
        400,
        "give one of env, map and upload",
    );
    refused("POST", "/api/runs", "{not json", 400, "the run request");
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"robots": 5000}}"#,
        422,
        "at most 1024 robots",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"map": "no/such.map"}"#,
        400,
        "no/such.map",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"map": "/etc/passwd"}"#,
        403,
        "under the server's folder",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"map": "maps/../../x.map"}"#,
        403,
        "without ..",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"start": "fixed", "starts": [[0, 0]], "robots": 1}}"#,
        400,
        "starts[0] = [0, 0]: not a free cell",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "maze", "options": {"start": "fixed", "starts": [[999, 4]], "robots": 1}}"#,
        400,
        "starts[0] = [999, 4]: outside the map",
    );
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "random?width=3000&height=3000"}"#,
        413,
        "a map of 9000000 cells: this server takes at most 4194304",
    );
    refused(
        "POST",
        "/api/preview",
        r#"{"env": "random?width=3000&height=3000"}"#,
        413,
        "at most 4194304",
    );
    refused("POST", "/api/runs/77/step", "", 404, "run 77: no such run");
    refused("POST", "/api/runs/abc/step", "", 404, "run \"abc\"");
    refused("GET", "/api/nothing", "", 404, "no such page");
    refused(
        "POST",
        "/api/maps?name=bad.map",
        "type octile\nheight 2\n",
        400,
        "bad.map",
    );
    let (status, preview) = server.json("POST", "/api/preview", r#"{"env": "maze"}"#);
    assert_eq!(status, 200, "{preview}");
    // The preview's truth is the map `maps convert` writes.
    let dir = tempfile::tempdir().unwrap();
    let ascii = dir.path().join("maze.txt");
    stdout(&swarmex(&[
        "maps",
        "convert",
        "maze",
        ascii.to_str().unwrap(),
    ]));
    let expected: String = std::fs::read_to_string(&ascii)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with(';'))
        .flat_map(|l| l.chars().map(|c| if c == '.' { '1' } else { '2' }))
        .collect();
    assert_eq!(preview["truth"].as_str().unwrap(), expected);
    refused(
        "POST",
        "/api/preview",
        r#"{"env": "maze", "options": {"sensor_range": "far"}}"#,
        400,
        "sensor_range",
    );
    refused(
        "POST",
        "/api/maps?name=m.yaml",
        "image: m.pgm\n",
        400,
        "upload the image",
    );
    // A good upload runs.
    let (status, up) = server.json(
        "POST",
        "/api/maps?name=box.txt",
        "#####\n#...#\n#...#\n#####\n",
    );
    assert_eq!(status, 200, "{up}");
    let id = up["upload"].as_u64().unwrap();
    let (status, run) = server.json(
        "POST",
        "/api/runs",
        &format!(r#"{{"upload": {id}, "options": {{"robots": 2}}}}"#),
    );
    assert_eq!(status, 200, "{run}");
    let run_id = run["id"].as_u64().unwrap();
    refused(
        "POST",
        &format!("/api/runs/{run_id}/step?n=many"),
        "",
        400,
        "n \"many\"",
    );
    refused(
        "POST",
        &format!("/api/runs/{run_id}/step?n=100000000"),
        "",
        422,
        "at most 100000 steps",
    );
    refused(
        "GET",
        &format!("/api/runs/{run_id}/explain/9"),
        "",
        404,
        "robot 9: the team has robots 0 to 1",
    );
    let (status, frame) = server.json("POST", &format!("/api/runs/{run_id}/step?n=1000"), "");
    assert_eq!((status, frame["done"].as_bool()), (200, Some(true)));
    // Sixteen runs at once, the seventeenth refused until one is deleted.
    for _ in 1..16 {
        let (status, _) = server.json("POST", "/api/runs", r#"{"env": "empty"}"#);
        assert_eq!(status, 200);
    }
    refused(
        "POST",
        "/api/runs",
        r#"{"env": "empty"}"#,
        429,
        "this server holds 16 runs, its most",
    );
    let (status, _) = server.json("DELETE", &format!("/api/runs/{run_id}"), "");
    assert_eq!(status, 200);
    let (status, _) = server.json("POST", "/api/runs", r#"{"env": "empty"}"#);
    assert_eq!(status, 200);
}

#[test]
fn a_port_in_use_is_a_clear_error() {
    let server = Server::start();
    let out = swarmex(&["serve", "--port", &server.port.to_string()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("cannot listen on 127.0.0.1:{}", server.port)),
        "{err}"
    );
}

/// A long request whose client goes away stops soon after: the run is left where it got to, and the
/// server answers the next request at once.
#[test]
fn a_long_request_stops_when_its_client_goes_away() {
    let server = Server::start();
    let (status, started) = server.json(
        "POST",
        "/api/runs",
        r#"{"env": "random?width=1024&height=1024", "options": {"robots": 4}}"#,
    );
    assert_eq!(status, 200, "{started}");
    let id = started["id"].as_u64().unwrap();
    {
        let mut stream = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
        let head = format!(
            "POST /api/runs/{id}/step?n=100000 HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n\r\n"
        );
        stream.write_all(head.as_bytes()).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1500));
    } // the client goes away
    std::thread::sleep(std::time::Duration::from_millis(500));
    let steps = || {
        let (status, report) = server.json("GET", &format!("/api/runs/{id}/report"), "");
        assert_eq!(status, 200, "{report}");
        report["steps"].as_u64().unwrap()
    };
    let first = steps();
    assert!(first < 100_000, "it ran every step for nobody");
    std::thread::sleep(std::time::Duration::from_millis(500));
    assert_eq!(steps(), first, "the run went on after its client left");
}
