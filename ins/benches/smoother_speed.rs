//! Throughput of the RTS smoother (forward pass with recording + backward pass) on the
//! real trial of `ins_speed` (6,490 samples, stored zv_shoe_opt flags), one core:
//! `cargo bench -p footmark-ins --bench smoother_speed`. The forward filter alone is
//! `ins_speed`'s `ekf_footmark`; gaitmap's RtsKalman on the same trial and flags is
//! benchmark/peers/gaitmap/run.sh (BENCHMARKS.md, smoother section).

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use footmark_ins::ekf::{
    run, smooth, BiasConfig, EkfConfig, LevelConfig, SmootherOptions, ZaruConfig,
};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::shared_dir;

fn bench(c: &mut Criterion) {
    let path = shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let trial = read_pyshoe_mat(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let log = &trial.log;
    let zv = &trial.zv["zv_shoe_opt"];
    let biased = EkfConfig {
        biases: Some(BiasConfig {
            accel_walk: 1e-4,
            gyro_walk: 1e-5,
            accel_init_std: 0.01,
            gyro_init_std: 1e-3,
        }),
        zaru: Some(ZaruConfig { sigma: 0.05 }),
        ..EkfConfig::footmark()
    };
    let mut g = c.benchmark_group("smoother");
    g.throughput(Throughput::Elements(log.len() as u64));
    let cfg = EkfConfig::footmark();
    g.bench_function("forward_footmark", |b| {
        b.iter(|| black_box(run(black_box(log), zv, &cfg).unwrap()))
    });
    g.bench_function("rts_footmark", |b| {
        b.iter(|| black_box(smooth(black_box(log), zv, &cfg, &SmootherOptions::default()).unwrap()))
    });
    let level = EkfConfig {
        level: Some(LevelConfig { sigma: 0.01 }),
        ..cfg
    };
    g.bench_function("rts_footmark_level", |b| {
        b.iter(|| {
            black_box(smooth(black_box(log), zv, &level, &SmootherOptions::default()).unwrap())
        })
    });
    g.sample_size(10);
    g.bench_function("rts_footmark_with_covariance", |b| {
        b.iter(|| {
            black_box(
                smooth(
                    black_box(log),
                    zv,
                    &cfg,
                    &SmootherOptions { covariance: true },
                )
                .unwrap(),
            )
        })
    });
    g.bench_function("rts_biases_zaru", |b| {
        b.iter(|| {
            black_box(smooth(black_box(log), zv, &biased, &SmootherOptions::default()).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
