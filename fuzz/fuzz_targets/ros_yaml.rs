//! A ROS map_server YAML with its image: the input is the YAML, a NUL byte, then the image's bytes
//! (named by the YAML's `image:` field, whose extension picks PGM or PNG).
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;
use swarmex_fuzz::{check_map, check_message, options, split};
use swarmex_maps::{ros, Format};

fuzz_target!(|data: &[u8]| {
    let (yaml, image) = split(data);
    let parsed = match ros::parse_yaml(yaml, &options()) {
        Ok(parsed) => parsed,
        Err(problem) => return check_message(&problem.message),
    };
    assert!(
        (ros::MIN_RESOLUTION..=ros::MAX_RESOLUTION).contains(&parsed.resolution),
        "resolution {}",
        parsed.resolution
    );
    assert!(
        parsed.origin.iter().all(|v| v.is_finite()),
        "origin {:?}",
        parsed.origin
    );
    match ros::yaml_map(&parsed, Path::new(&parsed.image), image, &options()) {
        Ok(map) => check_map(&map, Format::RosYaml),
        Err(e) => check_message(&swarmex_fuzz::yaml_message(&e)),
    }
});
