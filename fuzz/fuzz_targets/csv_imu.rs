//! IMU CSV reader: no panic; an accepted log is finite and plausible.
#![no_main]
use footmark_core::imu::Severity;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("fuzz.csv");
    let opts = footmark_io::CsvOptions::default();
    if let Ok(log) = footmark_io::parse_csv_bytes(path, data.to_vec(), &opts) {
        assert!(log.t().iter().all(|t| t.is_finite()));
        assert!(log
            .accel()
            .iter()
            .chain(log.gyro())
            .all(|v| v.iter().all(|x| x.is_finite())));
        assert!(log
            .plausibility()
            .iter()
            .all(|f| f.severity != Severity::Error));
    }
});
