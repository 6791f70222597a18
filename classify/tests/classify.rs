#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Facts about the classifier: SVM vs closed forms and brute force, normaliser, windows,
//! model files, mean filter, streaming vs batch, and the paper's protocol on the real
//! labelled trials.

use footmark_classify::{
    fold_assignment, leave_one_trial_out, sliding_starts, spaced_starts, ConfusionMatrix,
    FeatureKind, FeatureMatrix, FeatureSpec, Model, ModelError, Normaliser, PaperProtocol,
    StandRule, Svm, SvmParams, TrialWindows, WindowConfig, STAND_CLASS,
};
use footmark_core::ImuLog;
use footmark_ins::adaptive::{
    gamma_schedule, window_of_sample, AdaptiveSchedule, AdaptiveThreshold, MeanFilter,
    StreamingClassifier,
};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

fn rng(seed: u64) -> rand_chacha::ChaCha8Rng {
    rand_chacha::ChaCha8Rng::seed_from_u64(seed)
}

#[test]
fn window_length_follows_the_rate() {
    assert_eq!(WindowConfig::paper(125.0).unwrap().k, 125);
    assert_eq!(WindowConfig::paper(200.0).unwrap().k, 200);
    assert_eq!(WindowConfig::from_rate(200.0, 0.5).unwrap().k, 100);
    assert!(WindowConfig::from_rate(200.0, 0.001).is_err());
    assert_eq!(sliding_starts(10, 4, 3), vec![0, 3, 6]);
    assert!(sliding_starts(3, 4, 1).is_empty());
    // pyshoe's split_data offsets: floor(i (len - k) / n)
    assert_eq!(
        spaced_starts(10, 30, 5, 4, "x").unwrap(),
        vec![10, 13, 17, 21]
    );
    let e = spaced_starts(0, 3, 5, 4, "trial A").unwrap_err();
    assert_eq!(
        e.to_string(),
        "trial A: 3 samples is shorter than one window of 5 samples"
    );
}

#[test]
fn paper_protocol_halves_do_not_overlap() {
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 1000,
    };
    let (tr, te) = p.split(6000, 200, "t").unwrap();
    assert_eq!((tr.len(), te.len()), (1000, 1000));
    assert_eq!(tr[0], 1000);
    assert!(tr.iter().all(|&s| s >= 1000 && s + 200 <= 3000));
    assert!(te.iter().all(|&s| s >= 3000 && s + 200 <= 5000));
}

#[test]
fn two_point_svm_matches_the_closed_form() {
    // Two points with opposite labels: alpha = 2 / |phi1 - phi2|^2 = 1 / (1 - k12) (when
    // below C), rho = 0 by symmetry, f(x1) = +1 and f(x2) = -1 exactly.
    let x = FeatureMatrix::from_data(2, vec![0.0, 0.0, 1.0, 0.5]).unwrap();
    let gamma = 0.7;
    let k12: f64 = (-gamma * 1.25f64).exp();
    let p = SvmParams {
        c: 100.0,
        gamma,
        tol: 1e-9,
        ..SvmParams::default()
    };
    let svm = Svm::train(&x, &[0, 1], 2, &p).unwrap();
    let m = &svm.pairs[0];
    let alpha = 1.0 / (1.0 - k12);
    assert!((m.coef[0] - alpha).abs() < 1e-5, "{} vs {alpha}", m.coef[0]);
    assert!((m.coef[1] + alpha).abs() < 1e-5);
    assert!(m.rho.abs() < 1e-6);
    let d = svm.decision(&[0.0, 0.0]).unwrap()[0];
    assert!((d - 1.0).abs() < 1e-5, "{d}");
    // With C below the closed-form alpha, both alphas sit at C.
    let svm = Svm::train(&x, &[0, 1], 2, &SvmParams { c: 0.5, ..p }).unwrap();
    assert!((svm.pairs[0].coef[0] - 0.5).abs() < 1e-12);
}

/// Dual objective 0.5 a'Qa - e'a of a binary problem.
fn dual_objective(x: &FeatureMatrix, y: &[f64], a: &[f64], gamma: f64) -> f64 {
    let n = y.len();
    let mut q = 0.0;
    for i in 0..n {
        for j in 0..n {
            let d2: f64 = x
                .row(i)
                .iter()
                .zip(x.row(j))
                .map(|(p, r)| (p - r).powi(2))
                .sum();
            q += a[i] * a[j] * y[i] * y[j] * (-gamma * d2).exp();
        }
    }
    0.5 * q - a.iter().sum::<f64>()
}

#[test]
fn smo_satisfies_kkt_and_beats_random_feasible_points() {
    let mut r = rng(7);
    let n = 60;
    let mut data = Vec::new();
    let mut y = Vec::new();
    for i in 0..n {
        let c = i % 2;
        let off = if c == 0 { -0.6 } else { 0.6 };
        data.push(off + r.gen_range(-1.0..1.0));
        data.push(r.gen_range(-1.0..1.0));
        y.push(c);
    }
    let x = FeatureMatrix::from_data(2, data).unwrap();
    let p = SvmParams {
        c: 2.0,
        gamma: 1.5,
        tol: 1e-6,
        ..SvmParams::default()
    };
    let svm = Svm::train(&x, &y, 2, &p).unwrap();
    let m = &svm.pairs[0];
    // Rows are ordered class 0 first, then class 1; rebuild alpha per training row.
    let mut alpha = vec![0.0; n];
    let yy: Vec<f64> = y.iter().map(|&c| if c == 0 { 1.0 } else { -1.0 }).collect();
    let as32 = |r: usize| -> Vec<f32> { x.row(r).iter().map(|&v| v as f32).collect() };
    for (&si, &c) in m.sv.iter().zip(&m.coef) {
        let v = &svm.support[si * 2..si * 2 + 2];
        let row = (0..n).find(|&r| as32(r) == v).unwrap();
        alpha[row] = c * yy[row];
    }
    // Equality constraint and box.
    let s: f64 = alpha.iter().zip(&yy).map(|(a, y)| a * y).sum();
    assert!(s.abs() < 1e-9, "sum alpha y = {s}");
    assert!(alpha.iter().all(|&a| (0.0..=p.c + 1e-12).contains(&a)));
    // KKT: y f(x) >= 1 for alpha = 0, = 1 for free, <= 1 at C (within 1e-2).
    for i in 0..n {
        let f = svm.decision(x.row(i)).unwrap()[0];
        let yf = yy[i] * f;
        if alpha[i] <= 0.0 {
            assert!(yf >= 1.0 - 1e-2, "row {i}: y f = {yf}");
        } else if alpha[i] >= p.c {
            assert!(yf <= 1.0 + 1e-2, "row {i}: y f = {yf}");
        } else {
            assert!((yf - 1.0).abs() < 1e-2, "row {i}: y f = {yf}");
        }
    }
    // The dual optimum is no worse than 200 random feasible points (brute force).
    let best = dual_objective(&x, &yy, &alpha, p.gamma);
    for _ in 0..200 {
        let mut a: Vec<f64> = (0..n).map(|_| r.gen_range(0.0..p.c)).collect();
        // project onto sum a y = 0 by scaling the larger side down
        let pos: f64 = (0..n).filter(|&i| yy[i] > 0.0).map(|i| a[i]).sum();
        let neg: f64 = (0..n).filter(|&i| yy[i] < 0.0).map(|i| a[i]).sum();
        for (ai, &yi) in a.iter_mut().zip(&yy) {
            if yi > 0.0 && pos > neg {
                *ai *= neg / pos;
            } else if yi < 0.0 && neg > pos {
                *ai *= pos / neg;
            }
        }
        assert!(dual_objective(&x, &yy, &a, p.gamma) >= best - 1e-9);
    }
}

#[test]
fn three_class_vote_separates_blobs() {
    let mut r = rng(3);
    let centres = [(0.0, 0.0), (4.0, 0.0), (0.0, 4.0)];
    let mut x = FeatureMatrix::new(2);
    let mut y = Vec::new();
    for i in 0..150 {
        let c = i % 3;
        let (cx, cy) = centres[c];
        x.push(&[cx + r.gen_range(-1.0..1.0), cy + r.gen_range(-1.0..1.0)]);
        y.push(c);
    }
    let svm = Svm::train(
        &x,
        &y,
        3,
        &SvmParams {
            gamma: 0.5,
            ..SvmParams::default()
        },
    )
    .unwrap();
    assert_eq!(svm.pairs.len(), 3);
    for (c, &(cx, cy)) in centres.iter().enumerate() {
        assert_eq!(svm.predict_one(&[cx, cy]).unwrap(), c);
    }
    assert_eq!(svm.predict(&x).unwrap(), y);
    let e = svm.predict_one(&[1.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "feature vector has 1 values, the model expects 2"
    );
}

#[test]
fn bad_parameters_and_labels_are_errors() {
    let x = FeatureMatrix::from_data(1, vec![0.0, 1.0]).unwrap();
    let e = Svm::train(
        &x,
        &[0, 1],
        2,
        &SvmParams {
            c: -1.0,
            ..SvmParams::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "SVM parameter C = -1 must be finite and > 0");
    let e = Svm::train(&x, &[0, 0], 2, &SvmParams::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "training needs samples of at least 2 classes, found 1"
    );
    let e = Svm::train(&x, &[0, 5], 2, &SvmParams::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "label 5 at row 1 is not below the number of classes 2"
    );
}

#[test]
fn normaliser_matches_brute_force_per_channel() {
    let mut r = rng(11);
    let k = 4;
    let mut x = FeatureMatrix::new(6 * k);
    for _ in 0..5 {
        let row: Vec<f64> = (0..6 * k)
            .map(|j| j as f64 % 6.0 * 3.0 + r.gen_range(-1.0..1.0))
            .collect();
        x.push(&row);
    }
    let n = Normaliser::fit(FeatureKind::Paper, k, &x);
    assert_eq!(n.mean.len(), 6);
    for c in 0..6 {
        let vals: Vec<f64> = (0..x.rows())
            .flat_map(|row| (0..k).map(move |t| (row, t)))
            .map(|(row, t)| x.row(row)[6 * t + c])
            .collect();
        let m = vals.iter().sum::<f64>() / vals.len() as f64;
        let sd = (vals.iter().map(|v| (v - m).powi(2)).sum::<f64>() / vals.len() as f64).sqrt();
        assert!((n.mean[c] - m).abs() < 1e-12);
        assert!((n.scale[c] - sd).abs() < 1e-12);
    }
    let mut y = x.clone();
    n.apply(&mut y);
    assert!((y.row(2)[7] - (x.row(2)[7] - n.mean[1]) / n.scale[1]).abs() < 1e-15);
}

#[test]
fn stats_features_are_rotation_invariant_and_find_the_step_frequency() {
    let rate = 200.0;
    let k = 200;
    let f0 = 3.0; // Hz
    let accel: Vec<Vector3<f64>> = (0..k)
        .map(|i| {
            let t = i as f64 / rate;
            Vector3::new(
                0.0,
                0.0,
                9.81 + 3.0 * (2.0 * std::f64::consts::PI * f0 * t).sin(),
            )
        })
        .collect();
    let gyro: Vec<Vector3<f64>> = (0..k)
        .map(|i| Vector3::new(0.3 * (i as f64 * 0.1).cos(), 0.2, 0.0))
        .collect();
    let q = nalgebra::UnitQuaternion::from_euler_angles(0.4, -1.1, 2.0);
    let ra: Vec<_> = accel.iter().map(|v| q * v).collect();
    let rg: Vec<_> = gyro.iter().map(|v| q * v).collect();
    let a = FeatureKind::Stats.extract(&accel, &gyro, rate, k, &[0]);
    let b = FeatureKind::Stats.extract(&ra, &rg, rate, k, &[0]);
    assert_eq!(a.dim(), FeatureKind::Stats.dim(k));
    for (u, v) in a.row(0).iter().zip(b.row(0)) {
        assert!((u - v).abs() < 1e-7 * (1.0 + u.abs()), "{u} vs {v}");
    }
    // |a| = 9.81 + 3 sin(2 pi 3 t): dominant frequency 3 Hz (feature 9), mean 9.81.
    assert!((a.row(0)[9] - 3.0).abs() < 1e-9);
    assert!((a.row(0)[0] - 9.81).abs() < 1e-9);
    // All energy in the 2.5-4 Hz band (feature 12).
    assert!(a.row(0)[12] > 0.999);
}

fn synthetic_log(rate: f64, segments: &[(usize, f64)], seed: u64) -> ImuLog {
    // Gait-like signals: step frequency f [Hz] with amplitude growing with f.
    let mut r = rng(seed);
    let (mut t, mut a, mut w) = (Vec::new(), Vec::new(), Vec::new());
    let mut i = 0usize;
    for &(n, f) in segments {
        for _ in 0..n {
            let s = i as f64 / rate;
            let ph = 2.0 * std::f64::consts::PI * f * s;
            let amp = 2.0 * f;
            t.push(s);
            a.push(Vector3::new(
                amp * ph.sin() + r.gen_range(-0.3..0.3),
                0.5 * amp * (2.0 * ph).cos(),
                9.81 + amp * ph.cos(),
            ));
            w.push(Vector3::new(
                0.2 * r.gen_range(-1.0..1.0),
                amp * 0.8 * ph.sin(),
                0.1 * ph.cos(),
            ));
            i += 1;
        }
    }
    ImuLog::new(t, a, w, None).unwrap()
}

fn small_model(kind: FeatureKind) -> (Model, ImuLog, ImuLog) {
    let rate = 100.0;
    let walk = synthetic_log(rate, &[(3000, 1.0)], 1);
    let run = synthetic_log(rate, &[(3000, 2.8)], 2);
    let spec = FeatureSpec {
        kind,
        window: WindowConfig::paper(rate).unwrap(),
    };
    let p = PaperProtocol {
        crop: 200,
        windows_per_half: 60,
    };
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (c, log) in [&walk, &run].into_iter().enumerate() {
        let (tr, _) = p.split(log.len(), spec.window.k, "synthetic").unwrap();
        x.append(&spec.extract(log, &tr));
        y.extend(std::iter::repeat_n(c, tr.len()));
    }
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    let model = Model::train(vec!["walk".into(), "run".into()], spec, &x, &y, &params).unwrap();
    (model, walk, run)
}

#[test]
fn model_file_round_trip_and_clear_errors() {
    let (model, walk, _) = small_model(FeatureKind::Paper);
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("m.json");
    model.save(&path).unwrap();
    let back = Model::load(&path).unwrap();
    assert!(back == model, "model changed in the round trip");
    let a = model.classify_log(&walk, 50, "walk").unwrap();
    let b = back.classify_log(&walk, 50, "walk").unwrap();
    assert_eq!(a, b);
    // Same model -> byte-identical file.
    let path2 = d.path().join("m2.json");
    back.save(&path2).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        std::fs::read(&path2).unwrap()
    );

    let text = std::fs::read_to_string(&path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["version"] = serde_json::json!(7);
    let bad = d.path().join("v7.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let e = Model::load(&bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: model version 7 is not supported (this build reads versions 1 to 2)",
            bad.display()
        )
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["features"]["kind"] = serde_json::json!("stats");
    std::fs::write(&bad, v.to_string()).unwrap();
    let e = Model::load(&bad).unwrap_err();
    assert!(matches!(e, ModelError::FeatureMismatch(_)));
    assert_eq!(
        e.to_string(),
        format!(
            "feature mismatch: {}: stats features of 100 samples have 34 values but the SVM was trained on 600",
            bad.display()
        )
    );
    // A log at another rate is refused.
    let fast = synthetic_log(200.0, &[(1000, 1.0)], 5);
    let e = model.classify_log(&fast, 10, "fast.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "feature mismatch: fast.csv is sampled at 200.000 Hz but the model's windows of 100 samples were made for 100.000 Hz"
    );
    std::fs::write(&bad, "{\"format\": \"other\"}").unwrap();
    let e = Model::load(&bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: not a footmark classifier model: format is 'other', expected 'footmark-classifier'",
            bad.display()
        )
    );
}

/// `log` with truth positions: still for `still` samples at each end, moving at `v` m/s
/// along x in between.
fn with_walk_truth(log: ImuLog, still: usize, v: f64) -> ImuLog {
    let n = log.len();
    let t = log.t().to_vec();
    let mut x = 0.0;
    let p: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            if i > 0 && i >= still && i < n - still {
                x += v * (t[i] - t[i - 1]);
            }
            Vector3::new(x, 0.0, 0.0)
        })
        .collect();
    log.with_truth(Some(p)).unwrap()
}

#[test]
fn standing_windows_are_labelled_from_the_truth() {
    let log = with_walk_truth(synthetic_log(100.0, &[(1000, 1.0)], 3), 300, 1.0);
    let rule = StandRule::default();
    assert_eq!(rule.max_mean_speed_mps, 0.2);
    // Windows of 100 samples (1 s): wholly in the first 300 samples are standing; one
    // with 30 moving samples has a mean speed of 0.3 m/s (moving); 10 samples, 0.1 m/s.
    assert_eq!(rule.is_standing(&log, 0, 100), Some(true));
    assert_eq!(rule.is_standing(&log, 210, 100), Some(true));
    assert_eq!(rule.is_standing(&log, 230, 100), Some(false));
    assert_eq!(rule.is_standing(&log, 500, 100), Some(false));
    assert_eq!(rule.is_standing(&log, 900, 100), Some(true));
    assert_eq!(rule.labels(&log, &[0, 500, 900], 100, 1, 2), vec![2, 1, 2]);
    // No truth: no standing label.
    let bare = log.clone().with_truth(None).unwrap();
    assert_eq!(rule.is_standing(&bare, 0, 100), None);
    assert_eq!(rule.labels(&bare, &[0, 500], 100, 1, 2), vec![1, 1]);
}

#[test]
fn leave_one_trial_out_never_trains_on_the_scored_trial() {
    // Two walks and two runs, each with a twin of its class: every trial held out is
    // classified right. A fifth trial labelled "walk" that moves like the runs is called
    // run when held out: its own label never reaches its model.
    let rate = 100.0;
    let spec = FeatureSpec {
        kind: FeatureKind::Paper,
        window: WindowConfig::paper(rate).unwrap(),
    };
    let trial = |f: f64, seed: u64, class: usize, name: &str| {
        let log = synthetic_log(rate, &[(1500, f)], seed);
        let starts = sliding_starts(log.len(), spec.window.k, 50);
        TrialWindows {
            name: name.into(),
            x: spec.extract(&log, &starts),
            y: vec![class; starts.len()],
        }
    };
    let sets = vec![
        trial(1.0, 1, 0, "w1"),
        trial(1.0, 2, 0, "w2"),
        trial(2.8, 3, 1, "r1"),
        trial(2.8, 4, 1, "r2"),
        trial(2.8, 5, 0, "odd walk"),
    ];
    let classes = vec!["walk".to_string(), "run".to_string()];
    let p = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    let four = leave_one_trial_out(&classes, spec, &sets[..4], &p).unwrap();
    for t in &four.trials {
        assert!(
            t.confusion.accuracy() > 0.9,
            "{}: {:?}",
            t.name,
            t.confusion
        );
    }
    let r = leave_one_trial_out(&classes, spec, &sets, &p).unwrap();
    assert_eq!(r.trials.len(), 5);
    assert_eq!(r.trials[4].name, "odd walk");
    assert!(r.trials[4].confusion.accuracy() < 0.1, "{:?}", r.trials[4]);
    let pooled: usize = r.pooled.counts.iter().flatten().sum();
    assert_eq!(pooled, sets.iter().map(|s| s.y.len()).sum::<usize>());
    let mean = r.trials.iter().map(|t| t.confusion.accuracy()).sum::<f64>() / 5.0;
    assert!((r.mean_trial_accuracy() - mean).abs() < 1e-15);
    // A training set without one of the classes is an error, not a silent model.
    let e = leave_one_trial_out(&classes, spec, &sets[2..4], &p).unwrap_err();
    assert!(matches!(e, ModelError::Svm(_)), "{e}");
}

#[test]
fn gait_models_are_version_2_and_older_files_still_read() {
    let (paper, walk, _) = small_model(FeatureKind::Paper);
    let (gait, _, _) = small_model(FeatureKind::Gait);
    assert_eq!(gait.version, 2);
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("g.json");
    gait.save(&path).unwrap();
    assert!(Model::load(&path).unwrap() == gait);
    // A version-1 file (the paper's features) reads, and classifies as before.
    let mut v = serde_json::to_value(&paper).unwrap();
    v["version"] = serde_json::json!(1);
    let old = d.path().join("v1.json");
    std::fs::write(&old, v.to_string()).unwrap();
    let back = Model::load(&old).unwrap();
    assert_eq!(back.version, 1);
    assert_eq!(
        back.classify_log(&walk, 50, "walk").unwrap(),
        paper.classify_log(&walk, 50, "walk").unwrap()
    );
    // ... but gait features in a version-1 file cannot be: refused by name.
    let mut v = serde_json::to_value(&gait).unwrap();
    v["version"] = serde_json::json!(1);
    std::fs::write(&old, v.to_string()).unwrap();
    let e = Model::load(&old).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}: features.kind: gait features need model version 2 (the file says 1)",
            old.display()
        )
    );
    // The standing class counts as such from version 2 on only: it takes the walking
    // threshold in the adaptive INS; in a version-1 file it would be one more "run".
    let mut m = paper.clone();
    m.classes = vec!["walk".into(), STAND_CLASS.into()];
    assert!(m.is_stand_class(1) && !m.is_stand_class(0));
    assert_eq!(
        footmark_ins::adaptive::run_classes(&m, "walk").unwrap(),
        [false, false]
    );
    m.version = 1;
    assert!(!m.is_stand_class(1));
    assert_eq!(
        footmark_ins::adaptive::run_classes(&m, "walk").unwrap(),
        [false, true]
    );
}

#[test]
fn mean_filter_matches_its_definition() {
    let mut r = rng(5);
    let f = MeanFilter::default();
    assert_eq!((f.w_s, f.threshold), (15, 0.2));
    for len in [1usize, 5, 16, 17, 80] {
        let y: Vec<bool> = (0..len).map(|_| r.gen_bool(0.15)).collect();
        let got = f.apply(&y);
        for i in 0..len {
            let end = (i + f.w_s).min(len - 1);
            let s = y[i..=end].iter().filter(|&&b| b).count() as f64;
            let want = s / (end - i + 1) as f64 >= 0.2;
            assert_eq!(got[i], want, "len {len} i {i}");
        }
    }
    // Threshold below 0.5 turns a walk->run transition to run early: 4 run windows at the
    // end of 20 are seen from window 0 + (20 - 4 - 15)... exactly where mean >= 0.2.
    let mut y = vec![false; 40];
    for v in y.iter_mut().skip(20) {
        *v = true;
    }
    let got = f.apply(&y);
    // window i sees y[i..=i+15]; runs = i + 16 - 20 >= 0.2 * 16 = 3.2 -> i >= 8
    assert_eq!(got.iter().position(|&b| b), Some(8));
    assert_eq!(gamma_schedule(&[false, true], 1e5, 4e6), vec![1e5, 4e6]);
}

#[test]
fn window_to_sample_expansion_takes_the_nearest_centre() {
    let starts = [0usize, 10, 20];
    let k = 10;
    let w = window_of_sample(&starts, k, 40);
    for (n, &wi) in w.iter().enumerate() {
        // brute force: nearest centre 5, 15, 25; ties to the earlier
        let mut best = 0;
        for (j, s) in starts.iter().enumerate() {
            let c = 2 * s + k;
            if (2 * n).abs_diff(c) < (2 * n).abs_diff(2 * starts[best] + k) {
                best = j;
            }
        }
        assert_eq!(wi, best, "sample {n}");
    }
    assert_eq!(w[10], 0); // centre 5 and 15 tie -> earlier
    assert_eq!(w[11], 1);
}

#[test]
fn streaming_equals_batch_delayed_by_w_s_windows() {
    let (model, _, _) = small_model(FeatureKind::Stats);
    let log = synthetic_log(100.0, &[(800, 1.0), (900, 2.8), (700, 1.0)], 9);
    let p = AdaptiveThreshold {
        gamma_walk: 1.0e5,
        gamma_run: 4.0e6,
        filter: MeanFilter {
            w_s: 3,
            threshold: 0.2,
        },
        hop: 20,
        walk_class: "walk".into(),
    };
    let batch = AdaptiveSchedule::compute(&model, &log, &p, "mixed").unwrap();
    // The classifier sees the transitions.
    assert!(batch.windows.class.contains(&0) && batch.windows.class.contains(&1));
    let mut s = StreamingClassifier::new(&model, p.clone()).unwrap();
    assert_eq!(s.lag_samples(), 50.0 + 60.0);
    let mut raw = Vec::new();
    let mut filt = Vec::new();
    for (a, w) in log.accel().iter().zip(log.gyro()) {
        let st = s.push(*a, *w).unwrap();
        if let Some(c) = st.window_class {
            raw.push(c);
            filt.push(st.run);
            assert_eq!(st.gamma, if st.run { 4.0e6 } else { 1.0e5 });
        }
    }
    assert_eq!(raw, batch.windows.class);
    for m in p.filter.w_s..filt.len() {
        assert_eq!(filt[m], batch.window_run[m - p.filter.w_s], "window {m}");
    }
    assert_eq!(batch.gamma.len(), log.len());
}

#[test]
fn group_folds_keep_trials_whole_and_classes_in_training() {
    let y: Vec<usize> = (0..90).map(|i| usize::from(i >= 40)).collect();
    let g: Vec<usize> = (0..90).map(|i| i / 10).collect();
    let f = fold_assignment(&y, Some(&g), 3, 1);
    for grp in 0..9 {
        let fs: Vec<usize> = (0..90).filter(|&i| g[i] == grp).map(|i| f[i]).collect();
        assert!(fs.iter().all(|&x| x == fs[0]));
    }
    for fold in 0..3 {
        for c in 0..2 {
            assert!((0..90).any(|i| f[i] != fold && y[i] == c));
        }
    }
    assert_eq!(f, fold_assignment(&y, Some(&g), 3, 1));
}

#[test]
fn confusion_matrix_counts() {
    let cm = ConfusionMatrix::new(vec!["a".into(), "b".into()], &[0, 0, 0, 1], &[0, 1, 0, 1]);
    assert_eq!(cm.counts, vec![vec![2, 1], vec![0, 1]]);
    assert!((cm.accuracy() - 0.75).abs() < 1e-15);
    assert!((cm.mean_accuracy() - (2.0 / 3.0 + 1.0) / 2.0).abs() < 1e-15);
}
