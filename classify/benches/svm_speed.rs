//! SVM speed on pyshoe's walk/run protocol (the 9 labelled trials of
//! ../shared/data/pyshoe-vicon/labels.csv, 200-sample windows):
//! - `predict_one/<features>`: one window (features + normalisation + SVM) on one core,
//!   with a model trained on 1000 windows per trial (9000 windows).
//! - `train/<features>/<n>`: training on n windows per trial.
//!
//! Run: `cargo bench -p footmark-ins --bench svm_speed` (FOOTMARK_SHARED overrides the
//! data folder).

use criterion::{criterion_group, criterion_main, Criterion};
use footmark_classify::{
    FeatureKind, FeatureMatrix, FeatureSpec, Model, PaperProtocol, SvmParams, WindowConfig,
};
use footmark_core::ImuLog;
use std::hint::black_box;

fn labelled() -> Vec<(ImuLog, usize)> {
    let dir = footmark_testdata::pyshoe_vicon_dir().expect("shared data");
    let text = std::fs::read_to_string(dir.join("labels.csv")).expect("labels.csv");
    text.lines()
        .skip(1)
        .filter_map(|l| l.split_once(','))
        .map(|(trial, motion)| {
            let t = footmark_io::read_pyshoe_mat(&dir.join(format!("{trial}.mat"))).expect("trial");
            (t.log, usize::from(motion.trim() == "run"))
        })
        .collect()
}

fn windows(
    trials: &[(ImuLog, usize)],
    kind: FeatureKind,
    per_half: usize,
) -> (FeatureSpec, FeatureMatrix, Vec<usize>) {
    let spec = FeatureSpec {
        kind,
        window: WindowConfig::paper(trials[0].0.rate_hz()).expect("rate"),
    };
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: per_half,
    };
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (log, c) in trials {
        let (tr, _) = p.split(log.len(), spec.window.k, "trial").expect("split");
        x.append(&spec.extract(log, &tr));
        y.extend(std::iter::repeat_n(*c, tr.len()));
    }
    (spec, x, y)
}

fn params(kind: FeatureKind, dim: usize) -> SvmParams {
    SvmParams {
        gamma: if kind == FeatureKind::UnitVectors {
            1e-3
        } else {
            1.0 / dim as f64
        },
        ..SvmParams::default()
    }
}

fn bench(c: &mut Criterion) {
    let trials = labelled();
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let classes = vec!["walk".to_string(), "run".to_string()];
    for kind in [
        FeatureKind::UnitVectors,
        FeatureKind::Paper,
        FeatureKind::Stats,
    ] {
        let (spec, x, y) = windows(&trials, kind, 1000);
        let model =
            Model::train(classes.clone(), spec, &x, &y, &params(kind, spec.dim())).expect("train");
        let (log, _) = &trials[7];
        let k = spec.window.k;
        let s = log.len() / 2;
        let (a, w) = (&log.accel()[s..s + k], &log.gyro()[s..s + k]);
        c.bench_function(&format!("predict_one/{}", kind.name()), |b| {
            b.iter(|| one_core.install(|| model.predict_window(black_box(a), black_box(w))))
        });
    }
    let mut g = c.benchmark_group("train");
    g.sample_size(10);
    for kind in [FeatureKind::UnitVectors, FeatureKind::Stats] {
        let (spec, x, y) = windows(&trials, kind, 300);
        let p = params(kind, spec.dim());
        g.bench_function(format!("{}/300", kind.name()), |b| {
            b.iter(|| Model::train(classes.clone(), spec, black_box(&x), &y, &p))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
