//! `downsample` and `cell_size` applied to a map just read: the input is `--set` lines (the reading
//! keys), a NUL byte, then a ROS YAML's fields and image as in the ros_yaml target.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use swarmex_fuzz::{check_message, options, split};
use swarmex_maps::ros;
use swarmex_sim::Config;

fuzz_target!(|data: &[u8]| {
    let (sets, rest) = split(data);
    let (yaml, image) = split(rest);
    let Ok(sets) = std::str::from_utf8(sets) else {
        return;
    };
    let mut config = Config::default();
    for pair in sets.lines() {
        if config.set_pair(pair).is_err() {
            return;
        }
    }
    let Ok(parsed) = ros::parse_yaml(yaml, &options()) else {
        return;
    };
    let Ok(map) = ros::yaml_map(&parsed, Path::new(&parsed.image), image, &options()) else {
        return;
    };
    let (w, h) = (map.cells.width(), map.cells.height());
    let counts = map.counts();
    match swarmex_lab::load::convert(map, &config) {
        Ok((small, k)) => {
            assert!(k >= 1);
            assert_eq!(
                (small.cells.width(), small.cells.height()),
                (w.div_ceil(k), h.div_ceil(k))
            );
            let c = small.counts();
            // A block is an obstacle if any of its cells is, else unknown if any is: never more free
            // cells, and a free block only where all its cells are free.
            assert!(c.free <= counts.free);
            assert_eq!(c.free + c.obstacle + c.unknown, small.cells.len());
            let r = small.resolution.expect("a YAML map keeps its resolution");
            assert!(r.is_finite() && r > 0.0, "resolution {r}");
            assert!(small.origin.unwrap().iter().all(|v| v.is_finite()));
        }
        Err(e) => check_message(&e.to_string()),
    }
});
