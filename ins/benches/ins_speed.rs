//! Throughput of the SHOE detector and the EKF on a real trial (samples per second, one
//! core): `cargo bench -p footmark-ins --bench ins_speed`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use footmark_ins::detect::{Detector, WindowMode};
use footmark_ins::ekf::{run, EkfConfig};
use footmark_ins::io::read_pyshoe_mat;
use footmark_ins::shared::shared_dir;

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
}

criterion_group!(benches, bench);
criterion_main!(benches);
