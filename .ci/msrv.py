"""Reads `cargo metadata` on standard input and fails when a locked dependency declares a newer
minimum Rust version than the workspace's `rust-version`."""
import json
import sys


def version(text):
    parts = [int(x) for x in text.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


meta = json.load(sys.stdin)
ours = max(version(p["rust_version"]) for p in meta["packages"] if p["source"] is None)
newer = [
    "{} {} needs Rust {}".format(p["name"], p["version"], p["rust_version"])
    for p in meta["packages"]
    if p.get("rust_version") and version(p["rust_version"]) > ours
]
shown = ".".join(map(str, ours[:2]))
if newer:
    sys.exit("rust-version {} is too low: {}".format(shown, "; ".join(newer)))
print("rust-version {} covers every locked dependency".format(shown))
