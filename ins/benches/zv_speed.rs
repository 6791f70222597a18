//! Inference speed of the learned zero-velocity detector against the SHOE statistic it
//! builds on, over one real trial (2017-11-22-11-22-03, 6,490 samples at 200 Hz,
//! FOOTMARK_SHARED): the shipped model's inputs alone (SHOE and its 1 s neighbourhood),
//! the whole batch detector, the stream sample by sample, and the paper's SHOE statistic.
//! Throughput in samples/s; the figures are in BENCHMARKS.md.
//!
//! `cargo bench -p footmark-ins --bench zv_speed`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use footmark_ins::detect::Detector;
use footmark_ins::learned::ZvModel;
use footmark_io::read_pyshoe_mat;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let dir = footmark_testdata::pyshoe_vicon_dir().expect("FOOTMARK_SHARED data");
    let log = read_pyshoe_mat(&dir.join("2017-11-22-11-22-03.mat"))
        .expect("trial reads")
        .log;
    let model = ZvModel::embedded();
    let raw = model.inputs.of_log(&log, model.rate_hz).unwrap();
    let mut g = c.benchmark_group("zv_detector");
    g.throughput(Throughput::Elements(log.len() as u64));
    g.bench_function("shoe_statistic", |b| {
        b.iter(|| black_box(Detector::paper().statistic(&log).unwrap()))
    });
    g.bench_function("learned_inputs", |b| {
        b.iter(|| black_box(model.inputs.of_log(&log, model.rate_hz).unwrap()))
    });
    g.bench_function("learned_net_only", |b| {
        b.iter(|| black_box(model.probabilities_of_inputs(&raw)))
    });
    g.bench_function("learned_batch", |b| {
        b.iter(|| black_box(model.detect(&log).unwrap()))
    });
    g.bench_function("learned_stream", |b| {
        b.iter(|| {
            let mut s = model.stream(log.rate_hz()).unwrap();
            let mut out = Vec::with_capacity(log.len());
            for (a, w) in log.accel().iter().zip(log.gyro()) {
                s.push(*a, *w, &mut out);
            }
            s.finish(&mut out).unwrap();
            black_box(out)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
