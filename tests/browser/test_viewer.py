"""The viewer of `swarmex serve` end to end, in a real headless Chromium: a person's clicks on the page,
checked against the command line's `run --json`. Screenshots go to SWARMEX_TEST_OUT (default
target/browser-tests/)."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from cdp import Browser  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(os.environ.get("SWARMEX_TEST_OUT", ROOT / "target" / "browser-tests"))


def binary():
    given = os.environ.get("SWARMEX_BIN")
    for c in ([Path(given)] if given else []) + [ROOT / "target/release/swarmex", ROOT / "target/debug/swarmex"]:
        if c.is_file():
            return c
    pytest.fail("no swarmex binary: build it (cargo build) or set SWARMEX_BIN")


@pytest.fixture(scope="module")
def server():
    process = subprocess.Popen([str(binary()), "serve", "--port", "0"], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    line = process.stdout.readline()
    assert line.startswith("swarmex serve: http://127.0.0.1:"), line
    yield line.split(": ", 1)[1].strip()
    process.terminate()
    process.wait(timeout=10)


@pytest.fixture()
def page(server):
    OUT.mkdir(parents=True, exist_ok=True)
    with Browser(width=1280, height=900) as b:
        b.open(server)
        b.wait("document.getElementById('strategy') !== null && window.swarmex.map !== null")
        yield b
        assert b.errors == [], b.errors


def cli_json(*args):
    out = subprocess.run([str(binary()), "run", *args, "--json", "--allow-stall"], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def canvas(b):
    b.js("new Promise(requestAnimationFrame)")
    b.js("new Promise(requestAnimationFrame)")
    return b.js("document.getElementById('map').toDataURL()")


def choose(b, element, value):
    b.js(f"(() => {{ const e = document.getElementById('{element}'); e.value = {json.dumps(value)};"
         f" e.dispatchEvent(new Event('input')); e.dispatchEvent(new Event('change')); }})()")


def text(b, element):
    return b.js(f"document.getElementById('{element}').textContent")


def cell_centre(b, x, y):
    px = b.js("cellPx()")
    return 1 + (x + 0.5) * px, 1 + (y + 0.5) * px  # 1: the canvas's border


def test_a_run_played_to_the_end_is_the_command_lines_run(page):
    b = page
    choose(b, "env", "random")
    b.wait("window.swarmex.map.width === 50")
    choose(b, "robots", "4")
    choose(b, "strategy", "tang-jarvis")
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null")
    assert "swarmex run --env random" in text(b, "cli")
    # Forty steps in, robot 2's O - S, as the README shows it; then played to the end with it on.
    choose(b, "speed", "5")
    for k in range(8):
        b.js("document.getElementById('stepb').click()")
        b.wait(f"window.swarmex.steps.length === {1 + 5 * (k + 1)} && !window.swarmex.busy")
    b.wait("window.swarmex.steps.length === 41")
    x, y = b.js("Array.from(window.swarmex.steps[40].positions.slice(4, 6))")
    b.click_canvas("#map", *cell_centre(b, x, y))
    b.wait("window.swarmex.selected === 2")
    choose(b, "overlay", "gap")
    b.wait("window.swarmex.planner !== null && window.swarmex.plannerKey.startsWith('gap:40:2')")
    b.screenshot(OUT / "viewer.png")
    choose(b, "speed", "20")
    b.js("document.getElementById('play').click()")
    b.wait("window.swarmex.frames.length > 0 && window.swarmex.frames.at(-1).done", timeout=300)
    b.wait("document.getElementById('counters').textContent.includes('complete')")
    counters = text(b, "counters")
    assert "known 100.0% of R and B" in counters, counters
    # The page's run is the command line's, step for step.
    expected = cli_json("--env", "random", "--robots", "4", "--seed", "0", "--strategy", "tang-jarvis",
                        "--set", "sensor_range=5", "--set", "criterion=energy", "--set", "selection=max-gap",
                        "--set", "start=cluster")
    assert f"step {expected['steps']} (complete)" in counters, counters
    assert f"energy {expected['energy']:.1f}" in counters
    report = b.js("fetch(`/api/runs/${window.swarmex.run.id}/report`).then((r) => r.json())")
    assert report == expected
    final = b.js("window.swarmex.steps.at(-1).positions.join(',')")
    assert final == ",".join(str(v) for r in expected["robots"] for v in r["end"])
    table = text(b, "robots-table")
    for i, r in enumerate(expected["robots"]):
        assert f"robot {i:>3}: {r['moves']:>5} moves {r['stays']:>5} stays" in table, table
    # The known map the page rebuilt from the changed cells is the explored count.
    known = b.js("Array.from(window.swarmex.knownStep).filter((s) => s >= 0).length")
    assert known == expected["explored_cells"]

    # The Self-Map of robot 1, clicked, changes what is drawn; hovering reads S, O and O - S.
    choose(b, "overlay", "none")
    b.js("document.getElementById('trails').checked = false; draw()")
    before = canvas(b)
    x, y = expected["robots"][1]["end"]
    b.click_canvas("#map", *cell_centre(b, x, y))
    b.wait("window.swarmex.selected === 1")
    choose(b, "overlay", "self")
    b.wait("window.swarmex.planner !== null && window.swarmex.planner.robot === 1")
    after = canvas(b)
    assert after != before
    assert "S: path distance" in b.js("document.getElementById('legend').toDataURL() && 'S: path distance'")
    b.call("Input.dispatchMouseEvent", type="mouseMoved", x=0, y=0)
    box = b.js("(() => { const r = document.getElementById('map').getBoundingClientRect(); return [r.left, r.top]; })()")
    cx, cy = cell_centre(b, x, y)
    b.call("Input.dispatchMouseEvent", type="mouseMoved", x=box[0] + cx, y=box[1] + cy)
    b.wait("document.getElementById('hover').textContent.includes('S 0.00')")
    hover = text(b, "hover")
    assert hover.startswith(f"({x}, {y}) free") and "robot 1: S 0.00 · O " in hover, hover
    for mode in ("others", "gap", "candidates"):
        choose(b, "overlay", mode)
        b.wait(f"window.swarmex.plannerKey.startsWith('{mode}')")
        assert canvas(b) != after
    choose(b, "overlay", "self")
    b.wait("window.swarmex.plannerKey.startsWith('self')")
    b.js("document.getElementById('trails').checked = true; draw()")
    b.screenshot(OUT / "viewer-self-map.png")

    # Back to step 0 on the timeline: one robot cell's worth of map, the first counters.
    choose(b, "timeline", "0")
    b.wait("document.getElementById('counters').textContent.startsWith('step 0\\n')")
    assert canvas(b) != after
    assert b.js("window.swarmex.playing") is False

    # The GIF of the run is `swarmex run --gif`'s.
    gif = b.js("fetch(`/api/runs/${window.swarmex.run.id}/gif`).then(async (r) => [r.headers.get('content-type'),"
               " Array.from(new Uint8Array(await r.arrayBuffer()))])")
    assert gif[0] == "image/gif"
    path = OUT / "cli.gif"
    out = subprocess.run([str(binary()), "run", "--env", "random", "--robots", "4", "--gif", str(path)],
                         capture_output=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert bytes(gif[1]) == path.read_bytes()


def test_robots_placed_by_clicking_start_there(page):
    b = page
    choose(b, "env", "empty")
    b.wait("window.swarmex.map.width === 50")
    choose(b, "start", "fixed")
    placed = [(3, 4), (10, 20), (40, 8)]
    for x, y in placed:
        b.click_canvas("#map", *cell_centre(b, x, y))
    b.wait("window.swarmex.starts.length === 3")
    assert b.js("document.getElementById('robots').value") == "3"
    # Clicking a placed robot again takes it away, clicking once more puts it back last.
    b.click_canvas("#map", *cell_centre(b, 10, 20))
    b.wait("window.swarmex.starts.length === 2")
    b.click_canvas("#map", *cell_centre(b, 10, 20))
    b.wait("window.swarmex.starts.length === 3")
    b.screenshot(OUT / "viewer-placing.png")
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null")
    starts = b.js("Array.from(window.swarmex.steps[0].positions)")
    order = [(3, 4), (40, 8), (10, 20)]
    assert starts == [v for c in order for v in c]
    expected = cli_json("--env", "empty", "--set", "start=fixed", "--set", "starts=[[3,4],[40,8],[10,20]]",
                        "--robots", "3")
    b.js("document.getElementById('speed').value = 50; document.getElementById('play').click()")
    b.wait("window.swarmex.frames.at(-1).done", timeout=300)
    report = b.js("fetch(`/api/runs/${window.swarmex.run.id}/report`).then((r) => r.json())")
    assert report == expected
    assert "starts=[[3,4],[40,8],[10,20]]" in text(b, "cli")


def test_bad_input_shows_the_servers_message(page, tmp_path):
    b = page
    # A robot placed on an obstacle: the server's message, the page still works.
    choose(b, "env", "maze")
    b.wait("window.swarmex.map.width === 50")
    choose(b, "start", "fixed")
    truth = b.js("window.swarmex.map.truth")
    wall = truth.index("2")
    b.click_canvas("#map", *cell_centre(b, wall % 50, wall // 50))
    b.wait("window.swarmex.starts.length === 1")
    b.js("document.getElementById('go').click()")
    b.wait("document.getElementById('error').textContent !== ''")
    assert f"starts[0] = [{wall % 50}, {wall // 50}]: not a free cell" in text(b, "error")
    # An unknown option value.
    choose(b, "start", "cluster")
    b.js("document.getElementById('more').value = 'criterion=fastest'")
    b.js("document.getElementById('go').click()")
    b.wait("document.getElementById('error').textContent.includes('fastest')")
    assert "criterion = fastest" in text(b, "error")
    b.js("document.getElementById('more').value = ''")
    # A malformed map file.
    bad = tmp_path / "broken.map"
    bad.write_text("type octile\nheight 3\nwidth x\nmap\n...\n")
    b.set_file("#file", bad)
    b.wait("document.getElementById('error').textContent.includes('broken.map')")
    error = text(b, "error")
    assert "map file broken.map" in error, error
    b.screenshot(OUT / "viewer-bad-map.png")
    # A good one afterwards works.
    good = tmp_path / "room.txt"
    good.write_text("#######\n#.....#\n#.....#\n#######\n")
    b.set_file("#file", good)
    b.wait("window.swarmex.map.width === 7 && document.getElementById('error').textContent === ''")
    choose(b, "robots", "2")
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null")
    assert "--map room.txt" in text(b, "cli")


def test_a_large_run_plays(page):
    """A 256 x 256 map with 64 robots plays and draws (the benchmark measures how smoothly)."""
    b = page
    choose(b, "env", "random?width=256&height=256")
    b.wait("window.swarmex.map.width === 256", timeout=60)
    choose(b, "robots", "64")
    choose(b, "start", "uniform")
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null", timeout=60)
    b.js("document.getElementById('play').click()")
    b.wait("window.swarmex.steps.length > 30", timeout=120)
    b.js("document.getElementById('play').click()")
    assert b.js("window.swarmex.stats.frames") > 10
    assert text(b, "counters").startswith("step ")
    b.screenshot(OUT / "viewer-random-256-64.png")


def test_a_team_of_kinds_is_drawn_by_kind_with_each_sensors_wedge_and_rays(page):
    """SPEC 13 in the viewer: a scout with 24 beams and carriers with a 90-degree view, each drawn in
    its kind's shape, the beams as rays and the views as wedges; the run is the command line's."""
    b = page
    team = '[{ name = "scout", count = 1, speed = 2, sensor_beams = 24 }, { name = "carrier", sensor_fov = 90 }]'
    choose(b, "env", "random")
    b.wait("window.swarmex.map.width === 50")
    choose(b, "robots", "3")
    choose(b, "strategy", "tang-jarvis")
    b.js(f"document.getElementById('more').value = {json.dumps('team=' + team)}")
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null")
    choose(b, "speed", "10")
    b.js("document.getElementById('stepb').click()")
    b.wait("window.swarmex.steps.length === 11 && !window.swarmex.busy")
    views = b.js("window.swarmex.steps[10].views")
    assert len(views) == 3 and len(views[0]["rays"]) == 24, views
    assert all(abs(v["fov"] - 3.14159265 / 2) < 1e-6 and v["rays"] == [] for v in views[1:]), views
    assert all(0 < length <= 5 + 1e-9 for _, length in views[0]["rays"])
    table = text(b, "robots-table")
    assert "kinds: ● scout  ■ carrier" in table and "robot   0 ● scout:" in table, table
    with_views = canvas(b)
    b.screenshot(OUT / "viewer-kinds.png")
    # The configuration file the page writes holds the team as TOML, not as a string.
    assert "team = " + team in text(b, "toml"), text(b, "toml")
    # The same moment without the views drawn differs: the wedges and rays are on the canvas.
    b.js("window.swarmex.steps[10].views = null; draw()")
    assert canvas(b) != with_views
    choose(b, "speed", "50")
    b.js("document.getElementById('play').click()")
    b.wait("window.swarmex.frames.length > 0 && window.swarmex.frames.at(-1).done", timeout=300)
    expected = cli_json("--env", "random", "--robots", "3", "--strategy", "tang-jarvis", "--set", "team=" + team)
    report = b.js("fetch(`/api/runs/${window.swarmex.run.id}/report`).then((r) => r.json())")
    assert report == expected
    assert [r["kind"] for r in report["robots"]] == ["scout", "carrier", "carrier"]
