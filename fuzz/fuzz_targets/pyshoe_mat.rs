//! pyshoe .mat reader: no panic; an accepted trial is finite with thresholds > 0.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("fuzz.mat");
    if let Ok(trial) = footmark_io::parse_pyshoe_mat(path, data) {
        let log = &trial.log;
        assert!(log
            .accel()
            .iter()
            .chain(log.gyro())
            .all(|v| v.iter().all(|x| x.is_finite())));
        assert!(trial.gammas.values().all(|g| g.is_finite() && *g > 0.0));
    }
});
