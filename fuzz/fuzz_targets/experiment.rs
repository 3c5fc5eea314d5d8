//! Experiment TOML files: refused with a message, or an experiment whose runs are what it counts and
//! whose identity file reads back as the same experiment.
#![no_main]
use libfuzzer_sys::fuzz_target;
use swarmex_fuzz::check_message;
use swarmex_lab::experiment::Experiment;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let experiment = match Experiment::from_toml(text) {
        Ok(e) => e,
        Err(e) => return check_message(&e.to_string()),
    };
    let count = experiment.run_count();
    if count <= 2000 {
        assert_eq!(experiment.runs().len(), count);
    }
    let identity = experiment.identity_file();
    let again = Experiment::from_toml(&identity)
        .unwrap_or_else(|e| panic!("the identity file does not read: {e}\n{identity}"));
    assert_eq!(
        again.identity(),
        experiment.identity(),
        "identity changed in a round trip"
    );
});
