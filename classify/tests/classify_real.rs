#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The paper's protocol on the real labelled pyshoe trials (labels.csv: 4 walk, 5 run):
//! held-out accuracy against the labels, for the paper's features and the rotation-
//! invariant statistics, on the second halves of the trials and on whole unseen trials;
//! and the walk/run/stand classifier of issue #28 across trials (leave-one-trial-out,
//! every window of every trial, standing included). Fails (never skips) when the shared
//! data are missing.

use footmark_classify::{
    leave_one_trial_out, sliding_starts, ConfusionMatrix, FeatureKind, FeatureMatrix, FeatureSpec,
    Model, PaperProtocol, StandRule, SvmParams, TrialWindows, WindowConfig,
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

/// Leave-one-trial-out pooled accuracy and moving-window accuracy of `kind` with windows of
/// `window_s`, sliding every 0.2 s over the whole of each labelled trial, standing windows
/// labelled `stand` (class 2) from the motion capture.
fn across_trials(kind: FeatureKind, window_s: f64) -> (f64, f64, Vec<(String, f64)>) {
    let trials = labelled();
    let rate = trials[0].1.rate_hz();
    let spec = FeatureSpec {
        kind,
        window: WindowConfig::from_rate(rate, window_s).unwrap(),
    };
    let k = spec.window.k;
    let sets: Vec<TrialWindows> = trials
        .iter()
        .map(|(name, log, c)| {
            let starts = sliding_starts(log.len(), k, spec.window.default_hop());
            TrialWindows {
                name: name.clone(),
                x: spec.extract(log, &starts),
                y: StandRule::default().labels(log, &starts, k, *c, 2),
            }
        })
        .collect();
    let classes = vec!["walk".into(), "run".into(), "stand".into()];
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    let r = leave_one_trial_out(&classes, spec, &sets, &params).unwrap();
    let cm = &r.pooled.counts;
    let moving: usize = cm.iter().take(2).flatten().sum();
    let per = r
        .trials
        .iter()
        .map(|t| (t.name.clone(), t.confusion.accuracy()))
        .collect();
    (
        r.pooled.accuracy(),
        (cm[0][0] + cm[1][1]) as f64 / moving as f64,
        per,
    )
}

#[test]
fn gait_classifier_reaches_95_percent_across_trials() {
    // docs/results/real-thresholds.md, "The paper's classifier across trials": 95.02 %
    // of 1224 windows (1163), moving windows 94.68 %; the paper's features 87.2 %.
    let (all, moving, per) = across_trials(FeatureKind::Gait, 2.0);
    eprintln!("gait 2 s: all {all:.4} moving {moving:.4} {per:?}");
    assert!(
        all >= 0.95,
        "leave-one-trial-out accuracy {all} < 0.95 ({per:?})"
    );
    assert!(moving >= 0.94, "moving windows {moving}");
    // The slow jog 2017-11-22-11-44-47 (a fast walk's cadence) holds most of the errors.
    let worst = per.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert_eq!(worst.0, "2017-11-22-11-44-47");
    let (paper, _, _) = across_trials(FeatureKind::Paper, 1.0);
    assert!(paper < 0.9, "paper features {paper}");
}
