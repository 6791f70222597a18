//! Throughput of the SHOE detector, the EKF and the file I/O of `footmark ins` on a real
//! trial (samples per second, one core): `cargo bench -p footmark-ins --bench ins_speed`.
//!
//! The I/O benches use the trial repeated to 100,000 samples: `csv_read` parses an IMU CSV
//! written with 6 decimals (as a logger writes it), `traj_write_csv` writes the EKF's
//! trajectory (11 numbers per row, shortest round-trip form) to a temporary folder.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use footmark_ins::detect::{Detector, WindowMode};
use footmark_ins::ekf::{run, EkfConfig};
use footmark_ins::ImuLog;
use footmark_io::{read_csv, read_pyshoe_mat, write_trajectory_csv, CsvOptions};
use footmark_testdata::shared_dir;
use std::io::Write;
use std::path::Path;

/// Writes `n` rows of `log` repeated, time continuing at the log's rate, 6 decimals.
fn write_big_csv(log: &ImuLog, n: usize, path: &Path) {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(w, "t,ax,ay,az,gx,gy,gz").unwrap();
    let dt = 1.0 / log.rate_hz();
    for k in 0..n {
        let j = k % log.len();
        let (a, g) = (log.accel()[j], log.gyro()[j]);
        writeln!(
            w,
            "{:.5},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            k as f64 * dt,
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        )
        .unwrap();
    }
    w.flush().unwrap();
}

fn bench(c: &mut Criterion) {
    let path = shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let trial = read_pyshoe_mat(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let log = &trial.log;
    let zv = &trial.zv["zv_shoe_opt"];
    let mut g = c.benchmark_group("ins");
    g.throughput(Throughput::Elements(log.len() as u64));
    for (name, mode) in [
        ("shoe_sliding", WindowMode::Sliding),
        ("shoe_block", WindowMode::Block),
    ] {
        let d = Detector {
            mode,
            ..Detector::paper()
        };
        g.bench_function(name, |b| b.iter(|| black_box(d.statistic(black_box(log)))));
    }
    for (name, cfg) in [
        ("ekf_pyshoe", EkfConfig::pyshoe()),
        ("ekf_footmark", EkfConfig::footmark()),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| black_box(run(black_box(log), zv, &cfg).unwrap()))
        });
    }
    g.finish();

    let n = 100_000;
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("imu.csv");
    write_big_csv(log, n, &csv);
    let opts = CsvOptions::default();
    let big = read_csv(&csv, &opts).unwrap();
    let zv_big: Vec<bool> = (0..n).map(|k| zv[k % zv.len()]).collect();
    let traj = run(&big, &zv_big, &EkfConfig::footmark()).unwrap();
    let out = dir.path().join("traj.csv");
    let mut g = c.benchmark_group("io");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    g.bench_function("csv_read", |b| {
        b.iter(|| black_box(read_csv(black_box(&csv), &opts).unwrap()))
    });
    g.bench_function("traj_write_csv", |b| {
        b.iter(|| write_trajectory_csv(black_box(&out), black_box(&traj)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
