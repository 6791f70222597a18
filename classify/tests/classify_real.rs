#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The paper's protocol on the real labelled pyshoe trials (labels.csv: 4 walk, 5 run):
//! held-out accuracy against the labels, for the paper's features and the rotation-
//! invariant statistics, on the second halves of the trials and on whole unseen trials.
//! Fails (never skips) when the shared data are missing.

use footmark_classify::{
    ConfusionMatrix, FeatureKind, FeatureMatrix, FeatureSpec, Model, PaperProtocol, SvmParams,
    WindowConfig,
};
use footmark_core::ImuLog;
use footmark_ins::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};

fn labelled() -> Vec<(String, ImuLog, usize)> {
    let dir = footmark_testdata::pyshoe_vicon_dir().unwrap();
    let text = std::fs::read_to_string(dir.join("labels.csv")).unwrap();
    let v: Vec<_> = text
        .lines()
        .skip(1)
        .map(|l| {
            let (trial, motion) = l.split_once(',').unwrap();
            let t = footmark_io::read_pyshoe_mat(&dir.join(format!("{trial}.mat"))).unwrap();
            let class = match motion.trim() {
                "walk" => 0,
                "run" => 1,
                other => panic!("unknown motion {other}"),
            };
            (trial.to_string(), t.log, class)
        })
        .collect();
    assert_eq!(v.len(), 9);
    v
}

fn collect(
    trials: &[&(String, ImuLog, usize)],
    spec: &FeatureSpec,
    p: &PaperProtocol,
    train: bool,
) -> (FeatureMatrix, Vec<usize>) {
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (name, log, c) in trials {
        let (tr, te) = p.split(log.len(), spec.window.k, name).unwrap();
        let s = if train { tr } else { te };
        x.append(&spec.extract(log, &s));
        y.extend(std::iter::repeat_n(*c, s.len()));
    }
    (x, y)
}

fn classes() -> Vec<String> {
    vec!["walk".into(), "run".into()]
}

#[test]
fn paper_protocol_walk_run_accuracy_on_real_trials() {
    let trials = labelled();
    let all: Vec<_> = trials.iter().collect();
    let rate = trials[0].1.rate_hz();
    assert!((rate - 200.0).abs() < 1.0);
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 150,
    };
    for (kind, min_mean) in [(FeatureKind::Paper, 0.9), (FeatureKind::Stats, 0.85)] {
        let spec = FeatureSpec {
            kind,
            window: WindowConfig::paper(rate).unwrap(),
        };
        assert_eq!(spec.window.k, 200);
        let (xtr, ytr) = collect(&all, &spec, &p, true);
        let (xte, yte) = collect(&all, &spec, &p, false);
        assert_eq!(xtr.rows(), 9 * 150);
        let params = SvmParams {
            gamma: 1.0 / spec.dim() as f64,
            ..SvmParams::default()
        };
        let model = Model::train(classes(), spec, &xtr, &ytr, &params).unwrap();
        let pred = model.predict(&xte).unwrap();
        let cm = ConfusionMatrix::new(classes(), &yte, &pred);
        assert!(
            cm.mean_accuracy() >= min_mean,
            "{}: mean accuracy {} ({:?})",
            kind.name(),
            cm.mean_accuracy(),
            cm.counts
        );
    }
}

#[test]
fn unseen_trials_are_classified_and_the_schedule_follows() {
    // Train on 3 walk + 4 run trials, test on the whole of the other two.
    let trials = labelled();
    let (train, test): (Vec<_>, Vec<_>) = trials
        .iter()
        .partition(|(n, _, _)| n != "2017-11-22-11-40-44" && n != "2017-11-27-11-13-10");
    assert_eq!((train.len(), test.len()), (7, 2));
    let rate = trials[0].1.rate_hz();
    // pyshoe's unit-vector features generalise best to unseen trials (BENCHMARKS.md, classifier section).
    let spec = FeatureSpec {
        kind: FeatureKind::UnitVectors,
        window: WindowConfig::paper(rate).unwrap(),
    };
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 150,
    };
    let (xtr, ytr) = collect(&train, &spec, &p, true);
    let params = SvmParams {
        gamma: 1e-3,
        ..SvmParams::default()
    };
    let model = Model::train(classes(), spec, &xtr, &ytr, &params).unwrap();
    let gw = 1e5;
    let gr = 4e6;
    for (name, log, c) in test {
        let ap = AdaptiveThreshold {
            gamma_walk: gw,
            gamma_run: gr,
            filter: MeanFilter::default(),
            hop: 40,
            walk_class: "walk".into(),
        };
        let s = AdaptiveSchedule::compute(&model, log, &ap, name).unwrap();
        let inner = &s.windows.class[25..s.windows.class.len() - 25];
        let right = inner.iter().filter(|&&k| k == *c).count() as f64 / inner.len() as f64;
        assert!(right >= 0.85, "{name}: {right}");
        // The schedule uses gamma_run exactly where the filtered class is run.
        assert_eq!(s.gamma.len(), log.len());
        for (g, &r) in s.gamma.iter().zip(&s.sample_run) {
            assert_eq!(*g, if r { gr } else { gw });
        }
    }
}
