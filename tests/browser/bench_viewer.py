"""How smoothly the viewer plays large runs, in headless Chromium: frames drawn a second, the longest
pause between two frames, steps a second, and what a step costs on the wire.

    cargo build --release
    python tests/browser/bench_viewer.py [--seconds 20] [--repeat 3]

Each case starts a run from the page and plays it at one step a frame for the given time."""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from cdp import Browser  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CASES = [("random?width=256&height=256", 64), ("random?width=1024&height=1024", 256)]


def play(b, env, robots, seconds, speed):
    b.js(f"document.getElementById('env').value = {env!r}; document.getElementById('env').onchange()")
    b.wait(f"window.swarmex.map && window.swarmex.map.width === {env.split('width=')[1].split('&')[0]}", timeout=120)
    b.js(f"document.getElementById('robots').value = {robots}; document.getElementById('start').value = 'uniform';"
         f" document.getElementById('speed').value = {speed}")
    started = time.monotonic()
    b.js("document.getElementById('go').click()")
    b.wait("window.swarmex.run !== null", timeout=300)
    start_s = time.monotonic() - started
    b.js("Object.assign(window.swarmex.stats, {requests: 0, bytes: 0, latency: 0})")
    steps0 = b.js("window.swarmex.steps.length")
    b.js("document.getElementById('play').click()")
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds and b.js("window.swarmex.playing"):
        time.sleep(0.2)
    stats = b.js("window.swarmex.stats")
    steps = b.js("window.swarmex.steps.length") - steps0
    seconds = time.monotonic() - t0
    b.js("window.swarmex.playing = false")
    cells = b.js("window.swarmex.map.width * window.swarmex.map.height")
    elapsed = (stats["last"] - stats["since"]) / 1000 if stats["last"] else seconds
    done = b.js("window.swarmex.frames.at(-1).done")
    return {
        "start_s": start_s,
        "fps": stats["frames"] / max(elapsed, 1e-9),
        "longest_pause_ms": stats["longestGap"],
        "steps_per_s": steps / seconds,
        "kib_per_step": stats["bytes"] / 1024 / max(steps, 1),
        "full_map_kib": cells / 1024,
        "request_ms": stats["latency"] / max(stats["requests"], 1),
        "steps": steps,
        "done": done,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--speed", type=int, default=1, help="steps a frame")
    parser.add_argument("--binary", default=os.environ.get("SWARMEX_BIN", str(ROOT / "target/release/swarmex")))
    args = parser.parse_args()
    server = subprocess.Popen([args.binary, "serve", "--port", "0"], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    url = server.stdout.readline().split(": ", 1)[1].strip()
    try:
        print(f"{'map':32} {'robots':>6} {'start s':>8} {'frames/s':>9} {'longest pause ms':>17} {'steps/s':>8}"
              f" {'request ms':>10} {'KiB/step':>9} {'map KiB':>8} {'steps':>6}")
        for env, robots in CASES:
            for _ in range(args.repeat):
                with Browser(width=1600, height=1200) as b:
                    b.open(url)
                    b.wait("window.swarmex.map !== null")
                    r = play(b, env, robots, args.seconds, args.speed)
                    assert b.errors == [], b.errors
                print(f"{env:32} {robots:>6} {r['start_s']:>8.2f} {r['fps']:>9.1f} {r['longest_pause_ms']:>17.0f}"
                      f" {r['steps_per_s']:>8.1f} {r['request_ms']:>10.1f} {r['kib_per_step']:>9.1f}"
                      f" {r['full_map_kib']:>8.0f} {r['steps']:>5}{'*' if r['done'] else ''}", flush=True)
        print("frames/s and the longest pause: while playing, as the page's own counter measures them\n"
              "(requestAnimationFrame); * the run ended before the time was up")
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
