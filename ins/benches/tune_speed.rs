//! Speed of the exact F-beta sweep over all 44 pyshoe-vicon trials pooled (~300 thousand
//! samples), against a brute-force threshold loop on the paper's log grid.
//!
//! `cargo bench -p footmark-ins --bench tune_speed` (needs ../shared; fails without it).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use footmark_ins::detect::Detector;
use footmark_ins::tune::{Confusion, LogGrid, MocapDetector, Sweep};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::pyshoe_vicon_trials;

fn load() -> (Vec<f64>, Vec<Option<bool>>) {
    let files = pyshoe_vicon_trials().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(files.len(), 44, "expected the 44 pyshoe-vicon trials");
    let (mut stat, mut truth) = (Vec::new(), Vec::new());
    for f in files {
        let trial = read_pyshoe_mat(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        stat.extend(Detector::paper().statistic(&trial.log));
        truth.extend(MocapDetector::walk().truth(&trial.log).unwrap().zv);
    }
    (stat, truth)
}

fn bench(c: &mut Criterion) {
    let (stat, truth) = load();
    eprintln!("{} samples pooled", stat.len());
    let mut g = c.benchmark_group("tune_44_trials");
    g.sample_size(20);
    g.bench_function("exact_sweep_optimum", |b| {
        b.iter(|| {
            Sweep::new(black_box(&stat), black_box(&truth), 0.16)
                .unwrap()
                .optimum()
        })
    });
    g.bench_function("exact_sweep_full_curve", |b| {
        b.iter(|| {
            Sweep::new(black_box(&stat), black_box(&truth), 0.16)
                .unwrap()
                .exact()
                .len()
        })
    });
    g.bench_function("sorted_grid_601", |b| {
        b.iter(|| {
            Sweep::new(black_box(&stat), black_box(&truth), 0.16)
                .unwrap()
                .grid_optimum(&LogGrid::paper())
                .unwrap()
        })
    });
    g.sample_size(10);
    g.bench_function("brute_force_grid_601", |b| {
        let gammas = LogGrid::paper().gammas().unwrap();
        b.iter(|| {
            let mut best = 0.0f64;
            let mut d = vec![false; stat.len()];
            for &gamma in &gammas {
                for (x, &s) in d.iter_mut().zip(black_box(&stat)) {
                    *x = s < gamma;
                }
                let f = Confusion::count(&d, &truth).unwrap().f_beta(0.16).unwrap();
                best = best.max(f);
            }
            best
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
