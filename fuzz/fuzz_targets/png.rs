//! The Png reader: a map within the limit that survives a round trip, or a problem with a message.
#![no_main]
use libfuzzer_sys::fuzz_target;
use swarmex_fuzz::{check_map, check_message, options};
use swarmex_maps::{parse, Format};

fuzz_target!(|data: &[u8]| {
    match parse(data, Format::Png, &options()) {
        Ok(map) => check_map(&map, Format::Png),
        Err(problem) => check_message(&problem.message),
    }
});
