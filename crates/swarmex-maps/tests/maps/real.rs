//! The real maps shipped in `maps/real/`: each loads with its published size, and survives a round trip
//! through every format.

use std::path::{Path, PathBuf};
use swarmex_maps::{encode, read, Format, Map, MapCell, ReadOptions};

fn real(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../maps/real")
        .join(name)
}

fn load(name: &str) -> Map {
    read(&real(name), &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// (file, width, height, has a resolution)
const SHIPPED: &[(&str, usize, usize, bool)] = &[
    ("maze-32-32-2.map", 32, 32, false),
    ("maze-128-128-1.map", 128, 128, false),
    ("random-32-32-20.map", 32, 32, false),
    ("room-32-32-4.map", 32, 32, false),
    ("room-64-64-8.map", 64, 64, false),
    ("Berlin_1_256.map", 256, 256, false),
    ("den520d.map", 256, 257, false),
    ("arena.map", 49, 49, false),
    ("warehouse-10-20-10-2-1.map", 161, 63, false),
    ("tb3_sandbox.yaml", 384, 384, true),
    ("depot.yaml", 604, 307, true),
    ("lse_arena.yaml", 80, 60, true),
    ("willow-full.pgm", 540, 587, false),
];

#[test]
fn every_shipped_map_loads_with_its_size() {
    for &(name, w, h, scaled) in SHIPPED {
        let map = load(name);
        assert_eq!((map.cells.width(), map.cells.height()), (w, h), "{name}");
        assert_eq!(map.resolution.is_some(), scaled, "{name}");
        let counts = map.counts();
        assert!(counts.free > w * h / 50, "{name}: {counts:?}");
        assert!(!map.components().is_empty(), "{name}");
    }
}

#[test]
fn ros_maps_follow_their_yaml() {
    let sandbox = load("tb3_sandbox.yaml");
    assert_eq!(sandbox.resolution, Some(0.05));
    assert_eq!(sandbox.origin, Some([-10.0, -10.0, 0.0]));
    assert!(
        sandbox.counts().unknown > 0,
        "the area outside the scan is unknown"
    );
    // depot's free_thresh 0.25 makes its 205-grey pixels (p = 0.196) free: nothing is unknown.
    let depot = load("depot.yaml");
    assert_eq!(depot.counts().unknown, 0);
    // With map_server's default 0.196 the same pixels are unknown.
    let strict = ReadOptions {
        free_thresh: Some(0.196),
        ..ReadOptions::default()
    };
    let depot_strict = read(&real("depot.yaml"), &strict).unwrap();
    assert!(depot_strict.counts().unknown > 0);
}

#[test]
fn round_trips_through_every_format_keep_every_cell() {
    let dir = tempdir();
    for &(name, ..) in SHIPPED {
        let map = load(name);
        for (format, ext) in [
            (Format::MovingAi, "map"),
            (Format::RosYaml, "yaml"),
            (Format::Pgm, "pgm"),
            (Format::Png, "png"),
            (Format::Ascii, "txt"),
        ] {
            let path = dir.join(format!("out.{ext}"));
            let encoded = encode(&map, format, &path);
            std::fs::write(&path, &encoded.main).unwrap();
            if let Some((image, bytes)) = &encoded.image {
                std::fs::write(dir.join(image), bytes).unwrap();
            }
            let back = read(&path, &ReadOptions::default()).unwrap();
            if format == Format::MovingAi {
                // MovingAI has no unknown cells: they come back as obstacles.
                assert_eq!(back.truth(), map.truth(), "{name} via {ext}");
                assert!(!back.cells.cells().contains(&MapCell::Unknown));
            } else {
                assert_eq!(back.cells, map.cells, "{name} via {ext}");
            }
            if format == Format::RosYaml {
                assert_eq!(back.resolution, Some(map.resolution.unwrap_or(1.0)));
            }
        }
    }
}

#[test]
fn downsampling_keeps_obstacles_and_scales_the_resolution() {
    let sandbox = load("tb3_sandbox.yaml");
    let coarse = sandbox.downsample(4);
    assert_eq!((coarse.cells.width(), coarse.cells.height()), (96, 96));
    assert_eq!(coarse.resolution, Some(0.2));
    // Every block holding an obstacle pixel is an obstacle.
    for y in 0..384 {
        for x in 0..384 {
            if sandbox.cells[y * 384 + x] == MapCell::Obstacle {
                assert_eq!(coarse.cells[(y / 4) * 96 + x / 4], MapCell::Obstacle);
            }
        }
    }
    // A partial last block: 257 rows by 2 is 129, and the origin moves down by the missing row.
    let den = load("den520d.map").downsample(2);
    assert_eq!((den.cells.width(), den.cells.height()), (128, 129));
    let scaled = Map {
        resolution: Some(0.1),
        origin: Some([0.0, 0.0, 0.0]),
        ..load("den520d.map")
    };
    let [_, y, _] = scaled.downsample(2).origin.unwrap();
    assert!((y + 0.1).abs() < 1e-12, "{y}");
}

fn tempdir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swarmex-maps-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
