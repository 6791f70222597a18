//! Every error message (text and place), every parsed sample and every plausibility
//! finding of the readers on a corpus of small inputs, one per branch of the vendor,
//! CSV, trajectory and .mat readers and of `ImuLog::plausibility`, compared with the
//! record in tests/data/error_corpus.txt. The record was written by the readers of main
//! before their long functions were split into steps (issue #15), so this test says the
//! split changed nothing a user sees.
//!
//! `FOOTMARK_BLESS=1 cargo test -p footmark-io --test error_corpus` rewrites the record
//! (only when a message is meant to change).

use footmark_io::{
    parse_csv_bytes, parse_pyshoe_mat, parse_trajectory, write_mat, Convention, CsvOptions,
    MatValue, TimeUnit, TrajInFormat, TrajReadOptions,
};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// FNV-1a over the bits of `values`.
fn digest(values: impl Iterator<Item = f64>) -> u64 {
    values.fold(0xcbf2_9ce4_8422_2325, |h, v| {
        (h ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// A CSV-like text of `n` rows made by `row(i)` after `head`.
fn rows(head: &str, n: usize, row: impl Fn(usize) -> String) -> String {
    let mut s = head.to_string();
    for i in 0..n {
        s.push_str(&row(i));
        s.push('\n');
    }
    s
}

/// An IMU row at rest: `sep`-separated specific force (0, 0, 9.81 scaled by `a`) and
/// angular rate (small, scaled by `w`), with a little variation by `i`.
fn sensor(i: usize, sep: &str, a: f64, w: f64) -> String {
    let x = (i as f64 * 0.7).sin() * 0.01;
    [x * a, -x * a, 9.81 * a, x * w, 0.002 * w, -x * w]
        .iter()
        .map(|v| format!("{v:.6}"))
        .collect::<Vec<_>>()
        .join(sep)
}

struct Corpus {
    out: String,
}

impl Corpus {
    fn imu(&mut self, name: &str, text: &str, opts: &CsvOptions) {
        let r = parse_csv_bytes(Path::new("x.csv"), text.as_bytes().to_vec(), opts);
        let line = match r {
            Ok(log) => {
                let mut s = format!(
                    "ok {} samples t {} digest {:016x}",
                    log.len(),
                    digest(log.t().iter().copied()),
                    digest(
                        log.accel()
                            .iter()
                            .chain(log.gyro())
                            .chain(log.truth().unwrap_or(&[]))
                            .flat_map(|v| [v.x, v.y, v.z])
                    )
                );
                for f in log.plausibility() {
                    write!(
                        s,
                        "\n    {:?} {:?} {:?}: {}",
                        f.severity, f.kind, f.sample, f.message
                    )
                    .unwrap();
                }
                s
            }
            Err(e) => format!("err {e}"),
        };
        writeln!(self.out, "{name}: {line}").unwrap();
    }

    fn mat(&mut self, name: &str, bytes: &[u8]) {
        let line = match parse_pyshoe_mat(Path::new("x.mat"), bytes) {
            Ok(t) => format!(
                "ok {} samples digest {:016x} truth {} sparse {:?} zv {:?} gammas {:?} trial_error {:?}",
                t.log.len(),
                digest(t.log.t().iter().chain(t.log.accel().iter().flat_map(|v| v.as_slice())).copied()),
                t.log.truth().is_some(),
                t.sparse_truth.as_ref().map(|(i, p)| (i.clone(), p.len())),
                t.zv,
                t.gammas,
                t.trial_error
            ),
            Err(e) => format!("err {e}"),
        };
        writeln!(self.out, "{name}: {line}").unwrap();
    }

    fn traj(&mut self, name: &str, file: &str, text: &str, rate_hz: Option<f64>) {
        let opts = TrajReadOptions {
            rate_hz,
            ..TrajReadOptions::default()
        };
        let line = match parse_trajectory(Path::new(file), text, &opts) {
            Ok(r) => format!(
                "ok {:?} {} states digest {:016x} attitude {} velocity {} time '{}'",
                r.format,
                r.traj.states.len(),
                digest(
                    r.traj
                        .t
                        .iter()
                        .copied()
                        .chain(r.traj.states.iter().flat_map(|s| {
                            [
                                s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, s.q.w, s.q.i, s.q.j,
                                s.q.k,
                            ]
                        }))
                ),
                r.has_attitude,
                r.has_velocity,
                r.time_source
            ),
            Err(e) => format!("err {e}"),
        };
        writeln!(self.out, "{name}: {line}").unwrap();
    }
}

const XS_HEAD: &str = "// General information:\n//  MT Manager version: 2022.0.0\n// Update Rate: 100.0Hz\nPacketCounter\tSampleTimeFine\tAcc_X\tAcc_Y\tAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\n";

fn xsens(c: &mut Corpus) {
    let d = CsvOptions::default();
    let fine = |start: u64, step: u64| {
        move |i: usize| {
            format!(
                "{i}\t{}\t{}",
                start + step * i as u64,
                sensor(i, "\t", 1.0, 1.0)
            )
        }
    };
    c.imu("xsens_ok", &rows(XS_HEAD, 300, fine(1000, 100)), &d);
    let dot = "PacketCounter\tSampleTimeFine\tAcc_X\tAcc_Y\tAcc_Z\tGyr_X\tGyr_Y\tGyr_Z\n";
    c.imu("xsens_dot_1mhz", &rows(dot, 300, fine(5, 16_667)), &d);
    c.imu(
        "xsens_wrap_2_32",
        &rows(XS_HEAD, 300, fine(4_294_967_296 - 15_000, 100)),
        &d,
    );
    let us = CsvOptions {
        time_unit: Some(TimeUnit::Microseconds),
        ..CsvOptions::default()
    };
    c.imu(
        "xsens_time_unit_us",
        &rows(XS_HEAD, 300, fine(0, 10_000)),
        &us,
    );
    let mut t = rows(XS_HEAD, 5, fine(1000, 100));
    t.push_str(&format!("5\t1400\t{}\n", sensor(5, "\t", 1.0, 1.0)));
    c.imu("xsens_repeat", &t, &d);
    let mut t = rows(XS_HEAD, 5, fine(1000, 100));
    t.push_str(&format!("5\t900\t{}\n", sensor(5, "\t", 1.0, 1.0)));
    c.imu("xsens_jump_back", &t, &d);
    let mut t = rows(XS_HEAD, 5, fine(1000, 100));
    t.push_str(&format!("5\t1500.5\t{}\n", sensor(5, "\t", 1.0, 1.0)));
    c.imu("xsens_not_whole", &t, &d);
    let pc = "// Update Rate: 100.0Hz\nPacketCounter;Acc_X;Acc_Y;Acc_Z;Gyr_X;Gyr_Y;Gyr_Z\n";
    let counter = |i: usize| format!("{};{}", (65_400 + i) % 65_536, sensor(i, ";", 1.0, 1.0));
    c.imu("xsens_packet_wrap_2_16", &rows(pc, 300, counter), &d);
    let pc_no_rate = "PacketCounter;Acc_X;Acc_Y;Acc_Z;Gyr_X;Gyr_Y;Gyr_Z\n";
    c.imu("xsens_packet_no_rate", &rows(pc_no_rate, 10, counter), &d);
    let rate_only = "// Update Rate: 100.0Hz\nAcc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n";
    let plain = |i: usize| sensor(i, ",", 1.0, 1.0);
    c.imu("xsens_rate_only", &rows(rate_only, 300, plain), &d);
    let no_time = "// General information\nAcc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n";
    c.imu("xsens_no_time", &rows(no_time, 10, plain), &d);
    let r = CsvOptions {
        rate_hz: Some(50.0),
        ..CsvOptions::default()
    };
    c.imu("xsens_no_time_rate_option", &rows(no_time, 300, plain), &r);
    let free =
        "// x\nPacketCounter,FreeAcc_X,FreeAcc_Y,FreeAcc_Z,Gyr_X,Gyr_Y,Gyr_Z\n1,0,0,0,0,0,0\n";
    c.imu("xsens_free_acc", free, &d);
    let inc = "// x\nPacketCounter,VelInc_X,VelInc_Y,VelInc_Z,OriInc_q0,OriInc_q1\n1,0,0,0,0,0\n";
    c.imu("xsens_increments", inc, &d);
    let no_gyr = "// x\nPacketCounter,Acc_X,Acc_Y,Acc_Z,Gyr_X\n1,0,0,0,0\n";
    c.imu("xsens_missing_gyr", no_gyr, &d);
    c.imu("xsens_only_preamble", "// x\n// y\n\n", &d);
    let head = "// Update Rate: 100.0Hz\nPacketCounter,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n";
    for (name, row) in [
        ("xsens_mixed_delims", "3;0;0;9.8;0;0;0"),
        ("xsens_extra_field", "3,0,0,9.8,0,0,0,7"),
        ("xsens_short_row", "3,0,0,9.8"),
        ("xsens_empty_cell", "3,0,,9.8,0,0,0"),
        ("xsens_inf", "3,0,inf,9.8,0,0,0"),
        ("xsens_nan_gyr", "3,0,0,9.8,0,NaN,0"),
        ("xsens_not_number", "3,0,0,9.8,0,0,x1"),
        ("xsens_beyond_accel", "3,0,0,20000,0,0,0"),
        ("xsens_beyond_gyro", "3,0,0,9.8,0,0,-12000"),
    ] {
        c.imu(
            name,
            &format!("{head}1,0,0,9.8,0,0,0\n2,0,0,9.8,0,0,0\n{row}\n"),
            &d,
        );
    }
    let comma = "// Update Rate: 100.0Hz\nPacketCounter;Acc_X;Acc_Y;Acc_Z;Gyr_X;Gyr_Y;Gyr_Z\n";
    let decimal = |i: usize| {
        format!("{i};0,01;0;9,81;0,001;0;-0,002").replace("0,0", &format!("0,0{}", i % 7))
    };
    c.imu("xsens_decimal_comma", &rows(comma, 300, decimal), &d);
}

fn microstrain(c: &mut Corpus) {
    let d = CsvOptions::default();
    let head = "DATA_START\nTime,scaledAccelX,scaledAccelY,scaledAccelZ,scaledGyroX,scaledGyroY,scaledGyroZ\n";
    let secs = |i: usize| {
        format!(
            "{:.3},{}",
            10.0 + i as f64 * 0.01,
            sensor(i, ",", 1.0 / 9.81, 1.0)
        )
    };
    c.imu("ms_seconds", &rows(head, 300, secs), &d);
    let date = |i: usize| {
        format!(
            "2024-02-29 23:59:{:06.3},{}",
            57.0 + i as f64 * 0.01,
            sensor(i, ",", 1.0 / 9.81, 1.0)
        )
    };
    c.imu("ms_datetime_past_minute", &rows(head, 300, date), &d);
    let mut t = rows(head, 3, date);
    t.push_str(&format!("2024-02-30x,{}\n", sensor(3, ",", 0.1, 1.0)));
    c.imu("ms_datetime_bad", &t, &d);
    let tow_head = "gpsCorrelTimestampTow,gpsCorrelTimestampWeekNum,node:scaledAccelX,node:scaledAccelY,node:scaledAccelZ,node:scaledGyroX,node:scaledGyroY,node:scaledGyroZ\n";
    let tow = |i: usize| {
        let s = 604_799.0 + i as f64 * 0.01;
        let (w, s) = if s >= 604_800.0 {
            (2301, s - 604_800.0)
        } else {
            (2300, s)
        };
        format!("{s:.3},{w},{}", sensor(i, ",", 1.0 / 9.81, 1.0))
    };
    c.imu("ms_time_of_week", &rows(tow_head, 300, tow), &d);
    let bare = "scaledAccelX,scaledAccelY,scaledAccelZ,scaledGyroX,scaledGyroY,scaledGyroZ\n";
    let plain = |i: usize| sensor(i, ",", 1.0 / 9.81, 1.0);
    c.imu("ms_no_time", &rows(bare, 10, plain), &d);
    let r = CsvOptions {
        rate_hz: Some(128.0),
        ..CsvOptions::default()
    };
    c.imu("ms_rate_option", &rows(bare, 300, plain), &r);
    let no_gyro = "Time,scaledAccelX,scaledAccelY,scaledAccelZ,scaledGyroX\n1,0,0,1,0\n";
    c.imu("ms_missing", no_gyro, &d);
}

fn gaitmap(c: &mut Corpus) {
    let d = CsvOptions::default();
    let gm = CsvOptions {
        convention: Convention::Gaitmap,
        rate_hz: Some(204.8),
        ..CsvOptions::default()
    };
    let head = "acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
    let row = |i: usize| sensor(i, ",", 1.0, 57.0);
    c.imu("gm_convention_rate", &rows(head, 300, row), &gm);
    let no_rate = CsvOptions {
        convention: Convention::Gaitmap,
        ..CsvOptions::default()
    };
    c.imu("gm_no_rate", &rows(head, 10, row), &no_rate);
    let timed = "# gaitmap export\nt [ms],acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
    let trow = |i: usize| format!("{},{}", i * 5, sensor(i, ",", 1.0, 57.0));
    c.imu("gm_time_ms", &rows(timed, 300, trow), &d);
    let bf = "# gaitmap\nacc_pa,acc_ml,acc_si,gyr_pa,gyr_ml,gyr_si\n0,0,9.8,0,0,0\n";
    c.imu("gm_body_frame", bf, &d);
    let two = "sensor,left,left,left,left,left,left,right,right,right,right,right,right\n,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\nsamples,,,,,,,,,,,,\n";
    let row2 = |i: usize| {
        format!(
            "{i},{},{}",
            sensor(i, ",", 1.0, 57.0),
            sensor(i + 1, ",", 1.0, 57.0)
        )
    };
    c.imu("gm_two_sensors", &rows(two, 300, row2), &d);
    for (name, want) in [
        ("gm_sensor_right", "right"),
        ("gm_sensor_unknown", "middle"),
    ] {
        let o = CsvOptions {
            sensor: Some(want.into()),
            rate_hz: Some(100.0),
            ..CsvOptions::default()
        };
        c.imu(name, &rows(two, 300, row2), &o);
    }
    let miss = "sensor,left,left,left,left,left,left,right,right\n,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,acc_x,gyr_z\n0,0,0,9.8,0,0,0,0,0\n";
    let o = CsvOptions {
        sensor: Some("right".into()),
        rate_hz: Some(100.0),
        ..CsvOptions::default()
    };
    c.imu("gm_sensor_missing_columns", miss, &o);
    let idx = "# gaitmap\n,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\ntime,,,,,,\n";
    let irow = |i: usize| format!("{:.3},{}", i as f64 * 0.01, sensor(i, ",", 1.0, 57.0));
    c.imu("gm_index_name_row_time", &rows(idx, 300, irow), &d);
}

fn plain(c: &mut Corpus) {
    let d = CsvOptions::default();
    let row = |i: usize| format!("{:.3},{}", i as f64 * 0.01, sensor(i, ",", 1.0, 1.0));
    let head = "t,ax,ay,az,gx,gy,gz\n";
    c.imu("csv_ok", &rows(head, 300, row), &d);
    c.imu("csv_duplicate", "t,ax,acc_x,ay,az,gx,gy,gz\n", &d);
    c.imu(
        "csv_truth_partial",
        "t,ax,ay,az,gx,gy,gz,px\n0,0,0,9.8,0,0,0,1\n",
        &d,
    );
    c.imu("csv_missing", "t,ax,ay,gx,gy\n0,0,0,0,0\n", &d);
    c.imu("csv_no_time", "ax,ay,az,gx,gy,gz\n0,0,9.8,0,0,0\n", &d);
    c.imu(
        "csv_unknown_gyro_unit",
        "t,ax,ay,az,gx [rpm],gy,gz\n0,0,0,9.8,0,0,0\n",
        &d,
    );
    c.imu(
        "csv_unknown_time_unit",
        "t [h],ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n",
        &d,
    );
    c.imu(
        "csv_unknown_accel_unit",
        "t,ax [ft/s^2],ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n",
        &d,
    );
    let units =
        "time [ms];acc_x [g];acc_y [g];acc_z [g];gyr_x (deg/s);gyr_y (deg/s);gyr_z (deg/s)\n";
    let urow = |i: usize| format!("{};{}", i * 10, sensor(i, ";", 1.0 / 9.81, 57.0));
    c.imu("csv_units", &rows(units, 300, urow), &d);
    let truth = "t,ax,ay,az,gx,gy,gz,px,py,pz\n";
    let trow = |i: usize| {
        let p = if i == 7 {
            "NaN,NaN,NaN".to_string()
        } else {
            format!("{i},0,1")
        };
        format!("{:.3},{},{p}", i as f64 * 0.01, sensor(i, ",", 1.0, 1.0))
    };
    c.imu("csv_truth_nan", &rows(truth, 300, trow), &d);
    c.imu(
        "csv_fast_gyro",
        &format!("{head}0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,99\n"),
        &d,
    );
    c.imu(
        "csv_beyond",
        &format!("{head}0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,1e5\n"),
        &d,
    );
    let g = CsvOptions {
        accel_unit: Some(footmark_io::AccelUnit::G),
        ..CsvOptions::default()
    };
    c.imu(
        "csv_beyond_scaled",
        &format!("{head}0,0,0,1,0,0,0\n0.01,0,0,2000,0,0,0\n"),
        &g,
    );
    c.imu(
        "csv_nan",
        &format!("{head}0,0,0,9.8,0,0,0\n0.01,0,0,NaN,0,0,0\n"),
        &d,
    );
    let r = CsvOptions {
        rate_hz: Some(100.0),
        ..CsvOptions::default()
    };
    c.imu(
        "csv_rate_without_time",
        &rows("ax,ay,az,gx,gy,gz\n", 300, |i| sensor(i, ",", 1.0, 1.0)),
        &r,
    );
    c.imu("csv_rate_with_time", &rows(head, 300, row), &r);
}

fn plausibility(c: &mut Corpus) {
    let d = CsvOptions::default();
    let head = "t,ax,ay,az,gx,gy,gz\n";
    for (name, dt) in [
        ("pl_ms_as_s", 5.0),
        ("pl_us_as_s", 5000.0),
        ("pl_ns_as_s", 5e6),
        ("pl_too_fast", 1e-6),
        ("pl_too_slow", 1e3 * 5e6),
    ] {
        c.imu(
            name,
            &rows(head, 300, |i| {
                format!("{},{}", i as f64 * dt, sensor(i, ",", 1.0, 1.0))
            }),
            &d,
        );
    }
    let gap = |len: f64| {
        move |i: usize| {
            let t = i as f64 * 0.01 + if i >= 150 { len } else { 0.0 };
            format!("{t:.3},{}", sensor(i, ",", 1.0, 1.0))
        }
    };
    c.imu("pl_gap_warning", &rows(head, 300, gap(1.5)), &d);
    c.imu("pl_gap_long", &rows(head, 300, gap(100.0)), &d);
    c.imu("pl_gap_error", &rows(head, 300, gap(4000.0)), &d);
    c.imu(
        "pl_zero_accel",
        &rows(head, 300, |i| format!("{:.2},0,0,0,0,0,0", i as f64 * 0.01)),
        &d,
    );
    for (name, a) in [
        ("pl_accel_g", 1.0 / 9.81),
        ("pl_accel_mg", 1000.0 / 9.81),
        ("pl_accel_far", 3.0),
    ] {
        c.imu(
            name,
            &rows(head, 300, |i| {
                format!("{:.2},{}", i as f64 * 0.01, sensor(i, ",", a, 1.0))
            }),
            &d,
        );
    }
    let moving = |i: usize| {
        let x = (i as f64 * 1.3).sin();
        format!(
            "{:.2},{:.4},{:.4},{:.4},0,0,0",
            i as f64 * 0.01,
            3.0 * x,
            2.0 - x,
            9.0 + 4.0 * x
        )
    };
    c.imu("pl_no_still_period", &rows(head, 300, moving), &d);
    c.imu(
        "pl_gyro_deg",
        &rows(head, 300, |i| {
            format!("{:.2},{}", i as f64 * 0.01, sensor(i, ",", 1.0, 9000.0))
        }),
        &d,
    );
}

fn mat_bytes(arrays: &[(&str, MatValue)]) -> Vec<u8> {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("x.mat");
    write_mat(&p, arrays).unwrap();
    std::fs::read(&p).unwrap()
}

fn double(rows: usize, cols: usize, data: Vec<f64>) -> MatValue {
    MatValue::Double { rows, cols, data }
}

fn mat(c: &mut Corpus) {
    let n = 300;
    let mut imu = vec![0.0; 6 * n];
    for i in 0..n {
        imu[2 * n + i] = 9.81 + (i as f64 * 0.3).sin() * 0.01;
        imu[3 * n + i] = 0.01 * (i as f64).cos();
    }
    let ts: Vec<f64> = (0..n).map(|i| i as f64 * 0.005).collect();
    let base = || {
        vec![
            ("imu", double(n, 6, imu.clone())),
            ("ts", double(1, n, ts.clone())),
        ]
    };
    let with = |extra: Vec<(&'static str, MatValue)>| {
        let mut v = base();
        v.extend(extra);
        mat_bytes(&v)
    };
    let gt: Vec<f64> = (0..3 * n).map(|k| k as f64 * 0.01).collect();
    let flags: Vec<f64> = (0..n).map(|i| (i % 3 == 0) as u8 as f64).collect();
    c.mat(
        "mat_full",
        &with(vec![
            ("gt", double(n, 3, gt.clone())),
            ("zv_shoe_opt", double(1, n, flags.clone())),
            ("G_shoe_opt", double(1, 1, vec![2.5e6])),
            ("trial_error", double(1, 2, vec![0.5, 0.25])),
        ]),
    );
    c.mat(
        "mat_sparse",
        &with(vec![
            ("gt", double(2, 3, vec![0.0, 1.0, 0.0, 2.0, 0.0, 0.0])),
            ("gt_idx", double(2, 1, vec![0.0, 299.0])),
        ]),
    );
    let sparse = |idx: Vec<f64>| {
        with(vec![
            ("gt", double(2, 3, vec![0.0; 6])),
            ("gt_idx", double(idx.len(), 1, idx)),
        ])
    };
    c.mat("mat_gt_idx_count", &sparse(vec![1.0]));
    c.mat("mat_gt_idx_range", &sparse(vec![1.0, 300.0]));
    c.mat("mat_gt_idx_fraction", &sparse(vec![1.0, 2.5]));
    c.mat(
        "mat_gt_rows",
        &with(vec![("gt", double(5, 3, vec![0.0; 15]))]),
    );
    c.mat(
        "mat_gt_cols",
        &with(vec![("gt", double(n, 2, vec![0.0; 2 * n]))]),
    );
    c.mat(
        "mat_zv_count",
        &with(vec![("zv_x", double(1, 3, vec![0.0; 3]))]),
    );
    c.mat(
        "mat_zv_values",
        &with(vec![("zv_x", double(1, n, vec![0.5; n]))]),
    );
    c.mat(
        "mat_g_two",
        &with(vec![("G_x", double(1, 2, vec![1.0, 2.0]))]),
    );
    c.mat(
        "mat_g_nan",
        &with(vec![("G_x", double(1, 1, vec![f64::NAN]))]),
    );
    c.mat(
        "mat_g_negative",
        &with(vec![("G_x", double(1, 1, vec![-1.0]))]),
    );
    c.mat(
        "mat_imu_cols",
        &mat_bytes(&[
            ("imu", double(n, 5, vec![0.0; 5 * n])),
            ("ts", double(1, n, ts.clone())),
        ]),
    );
    c.mat(
        "mat_ts_len",
        &mat_bytes(&[
            ("imu", double(n, 6, imu.clone())),
            ("ts", double(1, 3, vec![0.0; 3])),
        ]),
    );
    c.mat(
        "mat_ts_matrix",
        &mat_bytes(&[
            ("imu", double(2, 6, vec![0.0; 12])),
            ("ts", double(2, 2, vec![0.0; 4])),
        ]),
    );
    c.mat(
        "mat_no_ts",
        &mat_bytes(&[("imu", double(n, 6, imu.clone()))]),
    );
    let good = with(vec![]);
    c.mat("mat_empty", &[]);
    let mut v73 = good.clone();
    v73[..10].copy_from_slice(b"MATLAB 7.3");
    c.mat("mat_v73", &v73);
    c.mat(
        "mat_no_header",
        b"hello world, this is not a MATLAB file at all",
    );
    let mut endian = good.clone();
    endian[126..128].copy_from_slice(b"XX");
    c.mat("mat_endianness", &endian);
    c.mat("mat_partial_tag", &good[..132]);
    c.mat("mat_cut", &good[..good.len() - 9]);
    let mut dtype = good.clone();
    dtype[128] = 9;
    c.mat("mat_dtype", &dtype);
    let mut zlib = good.clone();
    zlib[128] = 15;
    c.mat("mat_corrupt_zlib", &zlib);
    let mut hdr = good.clone();
    hdr[128 + 8 + 20..128 + 8 + 24].copy_from_slice(&200u32.to_le_bytes());
    c.mat("mat_malformed_header", &hdr);
    // the class byte and complex flag of the first array (`imu`): flags at byte 16 of
    // the element (8 of its body)
    for (name, class, flag) in [
        ("mat_cell", 1u8, 0u8),
        ("mat_struct", 2, 0),
        ("mat_text", 4, 0),
        ("mat_int32", 12, 0),
        ("mat_unknown_class", 40, 0),
        ("mat_complex", 6, 0x08),
    ] {
        let mut b = good.clone();
        b[128 + 16] = class;
        b[128 + 17] |= flag;
        c.mat(name, &b);
    }
    let mut single = good.clone();
    single[128 + 16] = 7; // single class for double data: matfile's conversion error
    c.mat("mat_class_mismatch", &single);
}

fn trajectories(c: &mut Corpus) {
    let tum: String = (0..5)
        .map(|i| format!("{}.5 {i} 0 1 0 0 0.6 0.8\n", 100 + i))
        .collect();
    c.traj("tum_ok", "a.txt", &format!("# tum\n{tum}"), None);
    c.traj("tum_commas", "a.txt", "1,2,3\n", None);
    c.traj("tum_rate", "a.txt", &tum, Some(10.0));
    c.traj(
        "tum_back",
        "a.txt",
        "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n",
        None,
    );
    c.traj("tum_zero_q", "a.txt", "2 0 0 0 0 0 0 0\n", None);
    c.traj("tum_inf", "a.txt", "2 0 inf 0 0 0 0 1\n", None);
    let csv = "\u{feff}t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n0,1,2,3,0.1,0.2,0.3,1,0,0,0\n0.1,1,2,3,0,0,0,2,0,0,0\n";
    c.traj("csv_full", "a.csv", csv, None);
    c.traj(
        "csv_bom_comment",
        "a.csv",
        "\u{feff}# traj\nt,x,y,z\n1,2,3,4\n",
        None,
    );
    c.traj("csv_rate", "a.csv", "x,y,z\n1,2,3\n4,5,6\n", Some(4.0));
    c.traj(
        "csv_rate_with_time",
        "a.csv",
        "time,x,y,z\n1,2,3,4\n",
        Some(4.0),
    );
    c.traj("csv_no_time", "a.csv", "x,y,z\n1,2,3\n", None);
    c.traj("csv_data_header", "a.csv", "1,2,3\n", None);
    c.traj("csv_no_pos", "a.csv", "t,a,b\n1,2,3\n", None);
    c.traj("csv_fields", "a.csv", "t,x,y,z\n1,2,3\n", None);
    c.traj("csv_no_rows", "a.csv", "t,x,y,z\n# only a comment\n", None);
    c.traj(
        "csv_zero_q",
        "a.csv",
        "t,x,y,z,q_w,q_x,q_y,q_z\n1,2,3,4,0,0,0,0\n",
        None,
    );
    c.traj("csv_nan", "a.csv", "t,x,y,z\n1,2,nan,4\n", None);
    c.traj("csv_back", "a.csv", "t,x,y,z\n1,2,3,4\n1,2,3,4\n", None);
    c.traj("csv_only_comments", "a.csv", "# a\n\n# b\n", None);
    c.traj("mat_text", "a.csv", "t,x,y,z\n", None);
    let o = TrajReadOptions {
        format: Some(TrajInFormat::PyshoeMat),
        ..TrajReadOptions::default()
    };
    let e = parse_trajectory(Path::new("a.mat"), "x", &o).unwrap_err();
    writeln!(c.out, "traj_mat_text: err {e}").unwrap();
}

#[test]
fn messages_samples_and_findings_are_as_recorded() {
    let mut c = Corpus { out: String::new() };
    xsens(&mut c);
    microstrain(&mut c);
    gaitmap(&mut c);
    plain(&mut c);
    plausibility(&mut c);
    mat(&mut c);
    trajectories(&mut c);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/error_corpus.txt");
    if std::env::var_os("FOOTMARK_BLESS").is_some() {
        std::fs::write(&path, &c.out).unwrap();
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (FOOTMARK_BLESS=1 writes it)", path.display()));
    for (got, want) in c.out.lines().zip(want.lines()) {
        assert_eq!(got, want);
    }
    assert_eq!(c.out.lines().count(), want.lines().count());
    // the corpus reaches both outcomes of most readers
    assert!(c.out.matches(": ok ").count() > 25, "{}", c.out);
    assert!(c.out.matches(": err ").count() > 60, "{}", c.out);
}
