//! A new user's runs on vendor IMU exports: `footmark info FILE` and `footmark ins FILE`
//! with no flags on an Xsens MT Manager export, a MicroStrain SensorConnect CSV and a
//! gaitmap CSV made from a real trial (their time counters wrapping mid-file), each
//! scored against the same samples as a plain CSV; and the unit plausibility check
//! (specific force at rest, angular rates) as a warning on stderr and in the JSON, an
//! error under `--strict-units`.

mod common;

use common::{footmark, run_err, run_json, run_ok, trial};
use footmark_core::ImuLog;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn real_log() -> ImuLog {
    footmark_io::read_pyshoe_mat(&trial()).unwrap().log
}

/// A vendor file and the plain CSV of the same samples.
struct Pair {
    vendor: PathBuf,
    plain: PathBuf,
}

fn write(path: &Path, text: &str) -> PathBuf {
    std::fs::write(path, text).unwrap();
    path.to_path_buf()
}

/// An Xsens MT Manager export at 200 Hz: SampleTimeFine (10 kHz ticks) wrapping at 2^32
/// and PacketCounter wrapping at 2^16 half-way through.
fn xsens(dir: &Path, log: &ImuLog) -> Pair {
    let n = log.len();
    let ticks: Vec<u64> = log
        .t()
        .iter()
        .map(|t| ((t - log.t()[0]) * 1e4).round() as u64)
        .collect();
    let base = (1u64 << 32) - ticks[n / 2];
    let mut v = String::from(
        "// Start Time: 2024-03-12 10:41:07.250 UTC\n// Update Rate: 200.0Hz\n\
         // Filter Profile: human (46.1)\n// Option Flags: AHS Disabled ICC Disabled\n\
         // Firmware Version: 1.12.0\n\
         PacketCounter\tSampleTimeFine\tAcc_X\tAcc_Y\tAcc_Z\tFreeAcc_X\tFreeAcc_Y\tFreeAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\n",
    );
    let mut p = String::from("t,ax,ay,az,gx,gy,gz\n");
    for (i, tick) in ticks.iter().enumerate() {
        let (a, g) = (log.accel()[i], log.gyro()[i]);
        let total = base + tick;
        let counter = (65536 - n as u64 / 2 + i as u64) % 65536;
        writeln!(
            v,
            "{counter}\t{}\t{}\t{}\t{}\t0.01\t-0.02\t0.03\t{}\t{}\t{}",
            total % (1 << 32),
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        )
        .unwrap();
        writeln!(
            p,
            "{},{},{},{},{},{},{}",
            total as f64 / 1e4,
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        )
        .unwrap();
    }
    Pair {
        vendor: write(&dir.join("MT_00B4A1C2-000.txt"), &v),
        plain: write(&dir.join("xsens-plain.csv"), &p),
    }
}

/// A MicroStrain SensorConnect CSV: scaledAccel in g, scaledGyro in rad/s, the GPS time
/// of week rolling over into the next week half-way through.
fn microstrain(dir: &Path, log: &ImuLog) -> Pair {
    let n = log.len();
    let mid = log.t()[n / 2] - log.t()[0];
    let mut v = String::from(
        "DATA_START\ngpsCorrelTimestampTow,gpsCorrelTimestampWeekNum,gpsCorrelTimestampFlags,\
         scaledAccelX,scaledAccelY,scaledAccelZ,scaledGyroX,scaledGyroY,scaledGyroZ\n",
    );
    let mut p = String::from("t,ax [g],ay [g],az [g],gx,gy,gz\n");
    for i in 0..n {
        let (a, g) = (log.accel()[i] / 9.80665, log.gyro()[i]);
        let rel = ((log.t()[i] - log.t()[0]) * 1e4).round() / 1e4;
        let abs = 604_800.0 - mid + rel;
        let (week, tow) = if abs >= 604_800.0 {
            (2305, format!("{:.4}", abs - 604_800.0))
        } else {
            (2304, format!("{abs:.4}"))
        };
        writeln!(
            v,
            "{tow},{week},7,{},{},{},{},{},{}",
            a.x, a.y, a.z, g.x, g.y, g.z
        )
        .unwrap();
        let t = (week - 2304) as f64 * 604_800.0 + tow.parse::<f64>().unwrap();
        writeln!(p, "{t},{},{},{},{},{},{}", a.x, a.y, a.z, g.x, g.y, g.z).unwrap();
    }
    Pair {
        vendor: write(&dir.join("sensorconnect.csv"), &v),
        plain: write(&dir.join("microstrain-plain.csv"), &p),
    }
}

/// A gaitmap CSV of two sensors (pandas' two-row header, a time index in s), angular
/// rates in deg/s; the left sensor is the trial.
fn gaitmap(dir: &Path, log: &ImuLog) -> Pair {
    let n = log.len();
    let mut v = String::from("sensor");
    for s in ["left_sensor", "right_sensor"] {
        for _ in 0..6 {
            write!(v, ",{s}").unwrap();
        }
    }
    v.push_str("\naxis");
    for _ in 0..2 {
        v.push_str(",acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z");
    }
    v.push_str("\ntime,,,,,,,,,,,,\n");
    let mut p = String::from("t,ax,ay,az,gx [deg/s],gy [deg/s],gz [deg/s]\n");
    for i in 0..n {
        let a = log.accel()[i];
        let g = log.gyro()[i] * (180.0 / std::f64::consts::PI);
        let t = log.t()[i] - log.t()[0];
        writeln!(
            v,
            "{t},{},{},{},{},{},{},{},{},{},{},{},{}",
            a.x, a.y, a.z, g.x, g.y, g.z, a.x, -a.y, a.z, -g.x, g.y, -g.z
        )
        .unwrap();
        writeln!(p, "{t},{},{},{},{},{},{}", a.x, a.y, a.z, g.x, g.y, g.z).unwrap();
    }
    Pair {
        vendor: write(&dir.join("gaitmap.csv"), &v),
        plain: write(&dir.join("gaitmap-plain.csv"), &p),
    }
}

fn info_json(file: &Path, extra: &[&str]) -> Value {
    run_json(footmark().arg("info").arg(file).args(extra).arg("--json"))
}

/// `footmark ins FILE` writing the trajectory to `out`: its JSON and the bytes written.
fn ins(file: &Path, out: &Path, extra: &[&str]) -> (Value, Vec<u8>) {
    let v = run_json(
        footmark()
            .arg("ins")
            .arg(file)
            .args(extra)
            .arg("--out")
            .arg(out)
            .arg("--json"),
    );
    (v, std::fs::read(out).unwrap())
}

/// `info` and `ins` on the vendor file (with `extra` flags) give what they give on the
/// plain CSV: the same samples, rate and trajectory, bit for bit, and no unit warning.
fn check_pair(pair: &Pair, layout: &str, extra: &[&str]) {
    let dir = pair.vendor.parent().unwrap();
    let v = info_json(&pair.vendor, extra);
    let p = info_json(&pair.plain, &[]);
    assert_eq!(v["layout"], layout, "{v}");
    assert_eq!(p["layout"], "plain CSV");
    for k in ["samples", "duration_s", "rate_hz", "gaps"] {
        assert_eq!(v[k], p[k], "{k}: {v} {p}");
    }
    assert!(v.get("warnings").is_none(), "{v}");
    // the human summary too
    let out = run_ok(footmark().arg("info").arg(&pair.vendor).args(extra));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains(&format!("layout           {layout}")),
        "{text}"
    );
    let (vj, vt) = ins(&pair.vendor, &dir.join("vendor-traj.csv"), extra);
    let (pj, pt) = ins(&pair.plain, &dir.join("plain-traj.csv"), &[]);
    assert!(vj.get("warnings").is_none(), "{vj}");
    assert_eq!(vj["samples"], pj["samples"]);
    assert_eq!(vj["final_position_m"], pj["final_position_m"], "{vj}\n{pj}");
    assert!(vt == pt, "{layout}: the trajectories differ");
}

#[test]
fn a_new_user_runs_info_and_ins_on_an_xsens_export_as_it_comes() {
    let dir = tempfile::tempdir().unwrap();
    let log = real_log();
    let pair = xsens(dir.path(), &log);
    check_pair(&pair, "Xsens MT Manager export", &[]);
    let v = info_json(&pair.vendor, &[]);
    assert_eq!(v["samples"], log.len());
    // --stream reads line by line: a vendor export says it is read whole instead
    let err = run_err(footmark().arg("ins").arg(&pair.vendor).arg("--stream"));
    assert_eq!(
        err.trim_end(),
        format!(
            "footmark: error: {}: Xsens MT Manager export: not streamable, it is read whole \
             (drop --stream)",
            pair.vendor.display()
        )
    );
    assert!((v["rate_hz"].as_f64().unwrap() - 200.0).abs() < 0.5, "{v}");
}

#[test]
fn a_new_user_runs_info_and_ins_on_a_sensorconnect_csv_as_it_comes() {
    let dir = tempfile::tempdir().unwrap();
    let pair = microstrain(dir.path(), &real_log());
    check_pair(&pair, "MicroStrain SensorConnect CSV", &[]);
    // read with the wrong unit on purpose: the check at rest says g
    let err = run_err(footmark().arg("info").arg(&pair.vendor).args([
        "--accel-unit",
        "mps2",
        "--strict-units",
    ]));
    assert!(
        err.contains("specific force at rest") && err.contains("looks like g"),
        "{err}"
    );
}

#[test]
fn a_new_user_is_told_to_choose_a_gaitmap_sensor_then_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    let pair = gaitmap(dir.path(), &real_log());
    let err = run_err(footmark().arg("info").arg(&pair.vendor));
    assert_eq!(
        err.trim_end(),
        format!(
            "footmark: error: {}: header: 2 sensors in the file (line 1: left_sensor, \
             right_sensor): choose one with --sensor NAME",
            pair.vendor.display()
        )
    );
    let err = run_err(
        footmark()
            .arg("ins")
            .arg(&pair.vendor)
            .arg("--out")
            .arg(dir.path().join("t.csv")),
    );
    assert!(err.contains("--sensor NAME"), "{err}");
    check_pair(&pair, "gaitmap-style CSV", &["--sensor", "left_sensor"]);
}

/// The trial as a plain CSV with the given accel and gyro scale (no unit in the header),
/// `gap_s` added to the time stamps from the middle on.
fn plain_csv(path: &Path, log: &ImuLog, accel: f64, gyro: f64, gap_s: f64) -> PathBuf {
    let mut s = String::from("t,ax,ay,az,gx,gy,gz\n");
    let n = log.len();
    for i in 0..n {
        let (a, g) = (log.accel()[i] * accel, log.gyro()[i] * gyro);
        let t = log.t()[i] + if i >= n / 2 { gap_s } else { 0.0 };
        writeln!(s, "{t},{},{},{},{},{},{}", a.x, a.y, a.z, g.x, g.y, g.z).unwrap();
    }
    write(path, &s)
}

#[test]
fn units_are_checked_at_rest_warned_in_stderr_and_json_and_errors_under_strict_units() {
    let dir = tempfile::tempdir().unwrap();
    let log = real_log();
    // specific force in g
    let g = plain_csv(&dir.path().join("g.csv"), &log, 1.0 / 9.80665, 1.0, 0.0);
    let traj = dir.path().join("traj.csv");
    let cmd_on = |cmd: &str, file: &Path| {
        let mut c = footmark();
        c.arg(cmd).arg(file);
        if cmd == "ins" {
            c.arg("--out").arg(&traj);
        }
        c
    };
    for cmd in ["info", "ins"] {
        let out = run_ok(cmd_on(cmd, &g).arg("--json"));
        let err = String::from_utf8_lossy(&out.stderr);
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let w = v["warnings"][0].as_str().unwrap_or_default().to_string();
        assert!(
            w.starts_with(&format!("{}: specific force at rest (", g.display()))
                && w.contains("has magnitude 1.0")
                && w.contains("the unit looks like g"),
            "{cmd}: {v}"
        );
        assert!(err.contains(&format!("footmark: warning: {w}")), "{err}");
        let e = run_err(cmd_on(cmd, &g).arg("--strict-units"));
        assert!(
            e.starts_with(&format!(
                "footmark: error: {}: specific force at rest",
                g.display()
            )) && e
                .trim_end()
                .ends_with("(a warning, an error under --strict-units)"),
            "{cmd}: {e}"
        );
    }
    // angular rates in deg/s
    let deg = plain_csv(
        &dir.path().join("deg.csv"),
        &log,
        1.0,
        180.0 / std::f64::consts::PI,
        0.0,
    );
    let v = info_json(&deg, &[]);
    let w = v["warnings"][0].as_str().unwrap();
    assert!(w.contains("the unit looks like deg/s"), "{v}");
    let e = run_err(cmd_on("ins", &deg).arg("--strict-units"));
    assert!(e.contains("deg/s") && e.contains("--strict-units"), "{e}");
    // a gap is not a unit: a warning under --strict-units, an error under --strict
    let gap = plain_csv(&dir.path().join("gap.csv"), &log, 1.0, 1.0, 2.0);
    let v = info_json(&gap, &["--strict-units"]);
    assert!(
        v["warnings"][0].as_str().unwrap().contains("a gap of 2"),
        "{v}"
    );
    let e = run_err(footmark().arg("info").arg(&gap).arg("--strict"));
    assert!(e.contains("a gap of 2") && e.contains("--strict)"), "{e}");
    // the right units: nothing to say
    let si = plain_csv(&dir.path().join("si.csv"), &log, 1.0, 1.0, 0.0);
    let v = info_json(&si, &["--strict-units"]);
    assert!(v.get("warnings").is_none(), "{v}");
}
