#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Facts about the tuning module: hand-computed scores, exact sweep vs brute force,
//! pooling, mocap truth on a closed-form trajectory with known stance, Table I writers.

use footmark_ins::tune::{
    f_beta, write_curve_csv, Confusion, GammaTable, LogGrid, MocapDetector, Smoothing, Sweep,
    TuneError,
};
use nalgebra::Vector3;

/// SplitMix64: a tiny deterministic generator, enough for test data.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn precision_recall_f_of_a_hand_computed_case() {
    // decisions: T T F F F T ; truth: T T T T F (none)
    let d = [true, true, false, false, false, true];
    let t = [
        Some(true),
        Some(true),
        Some(true),
        Some(true),
        Some(false),
        None,
    ];
    let c = Confusion::count(&d, &t).unwrap();
    assert_eq!(
        c,
        Confusion {
            tp: 2,
            fp: 0,
            fn_: 2,
            tn: 1
        }
    );
    assert_eq!(c.precision(), 1.0);
    assert_eq!(c.recall(), 0.5);
    // (1.16 * 1 * 0.5) / (0.16 * 1 + 0.5) = 0.58 / 0.66 = 29/33
    assert!((c.f_beta(0.16).unwrap() - 29.0 / 33.0).abs() < 1e-15);
    // beta = 1: harmonic mean 2 * 0.5 / 1.5 = 2/3
    assert!((f_beta(1.0, 0.5, 1.0) - 2.0 / 3.0).abs() < 1e-15);
    assert_eq!(f_beta(0.0, 0.0, 0.4), 0.0);
    assert_eq!(c.f_beta(0.0), Err(TuneError::BadBeta2(0.0)));
    assert_eq!(
        Confusion::count(&d[..2], &t).unwrap_err().to_string(),
        "2 decisions or statistic samples but 6 truth samples"
    );
}

#[test]
fn exact_sweep_of_a_hand_computed_case() {
    let stat = [1.0, 2.0, 2.0, 3.0, 5.0, 0.5];
    let truth = [
        Some(true),
        Some(false),
        Some(true),
        Some(true),
        Some(false),
        None,
    ];
    let s = Sweep::new(&stat, &truth, 1.0).unwrap();
    assert_eq!(s.scored(), 5);
    assert_eq!(s.stationary(), 3);
    let pts = s.exact();
    let got: Vec<(f64, f64, f64)> = pts
        .iter()
        .map(|p| (p.precision, p.recall, p.f_beta))
        .collect();
    // gamma = 1: nothing below; 2: {1}; 3: {1,2,2}; 5: {1,2,2,3}; just above 5: all.
    let want = [
        (0.0, 0.0, 0.0),
        (1.0, 1.0 / 3.0, 0.5),
        (2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0),
        (0.75, 1.0, 6.0 / 7.0),
        (0.6, 1.0, 0.75),
    ];
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-15 && (g.1 - w.1).abs() < 1e-15 && (g.2 - w.2).abs() < 1e-15,
            "{g:?} vs {w:?}"
        );
    }
    assert_eq!(
        pts[..4].iter().map(|p| p.gamma).collect::<Vec<_>>(),
        [1.0, 2.0, 3.0, 5.0]
    );
    assert!(pts[4].gamma > 5.0 && pts[4].gamma < 5.0 + 1e-12);
    let best = s.optimum();
    assert_eq!(best.gamma, 5.0);
    assert!((best.f_beta - 6.0 / 7.0).abs() < 1e-15);
}

#[test]
fn exact_sweep_equals_brute_force_threshold_loop_on_random_data() {
    let mut rng = Rng(42);
    for trial in 0..20 {
        let n = 50 + (rng.next() % 400) as usize;
        // Rounded log-uniform values: many ties, like a real statistic on a coarse scale.
        let stat: Vec<f64> = (0..n)
            .map(|_| (10f64.powf(2.0 + 6.0 * rng.uniform()) / 1e3).round() * 1e3)
            .collect();
        let truth: Vec<Option<bool>> = stat
            .iter()
            .map(|&s| {
                let u = rng.uniform();
                if u < 0.1 {
                    None
                } else {
                    // Low statistic -> more likely stationary, with label noise.
                    Some(rng.uniform() < 1.0 / (1.0 + (s / 1e5).powf(1.5)))
                }
            })
            .collect();
        let beta2 = [0.16, 0.4, 1.0][trial % 3];
        let s = Sweep::new(&stat, &truth, beta2).unwrap();
        let brute = |gamma: f64| {
            let d: Vec<bool> = stat.iter().map(|&x| x < gamma).collect();
            Confusion::count(&d, &truth).unwrap()
        };
        let mut distinct: Vec<f64> = stat
            .iter()
            .zip(&truth)
            .filter(|(_, t)| t.is_some())
            .map(|(s, _)| *s)
            .collect();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        let pts = s.exact();
        assert_eq!(pts.len(), distinct.len() + 1);
        let mut best_brute = (f64::NEG_INFINITY, 0.0);
        for (i, p) in pts.iter().enumerate() {
            if i < distinct.len() {
                assert_eq!(p.gamma, distinct[i]);
            }
            let c = brute(p.gamma);
            assert_eq!(p.counts, c, "trial {trial} gamma {}", p.gamma);
            let f = c.f_beta(beta2).unwrap();
            assert_eq!(p.f_beta, f);
            if f > best_brute.0 {
                best_brute = (f, p.gamma);
            }
        }
        // A brute-force loop over a fine grid of thresholds never beats the exact optimum.
        let opt = s.optimum();
        assert_eq!((opt.f_beta, opt.gamma), best_brute);
        for k in 0..=2000 {
            let g = 10f64.powf(1.0 + 8.0 * k as f64 / 2000.0);
            assert!(brute(g).f_beta(beta2).unwrap() <= opt.f_beta);
        }
        // Log grid = brute force at the grid's thresholds.
        let grid = LogGrid {
            lo: 1e2,
            hi: 1e8,
            points: 61,
        };
        for p in s.grid(&grid).unwrap() {
            assert_eq!(p.counts, brute(p.gamma));
        }
        assert!(s.grid_optimum(&grid).unwrap().f_beta <= opt.f_beta);
    }
}

#[test]
fn pooling_is_sample_wise_concatenation() {
    let mut rng = Rng(7);
    let a: Vec<f64> = (0..300).map(|_| rng.uniform() * 10.0).collect();
    let b: Vec<f64> = (0..200).map(|_| rng.uniform() * 20.0).collect();
    let ta: Vec<Option<bool>> = a.iter().map(|&x| Some(x < 4.0)).collect();
    let tb: Vec<Option<bool>> = b.iter().map(|&x| (x > 1.0).then_some(x < 9.0)).collect();
    let pooled = Sweep::pooled([(&a[..], &ta[..]), (&b[..], &tb[..])], 0.4).unwrap();
    let cat: Vec<f64> = a.iter().chain(&b).copied().collect();
    let tcat: Vec<Option<bool>> = ta.iter().chain(&tb).copied().collect();
    let single = Sweep::new(&cat, &tcat, 0.4).unwrap();
    assert_eq!(pooled.exact(), single.exact());
    // Counts at any threshold add up over the trials.
    for g in [0.5, 3.0, 7.5, 15.0] {
        let mut c = Sweep::new(&a, &ta, 0.4).unwrap().at(g).counts;
        c.add(&Sweep::new(&b, &tb, 0.4).unwrap().at(g).counts);
        assert_eq!(pooled.at(g).counts, c);
    }
}

#[test]
fn sweep_errors_name_the_trial_and_sample() {
    let stat = [1.0, f64::NAN, 3.0];
    let ok = [Some(true), Some(false), Some(true)];
    let t2 = [Some(true), None, Some(true)];
    // NaN at an unscored sample is fine.
    assert!(Sweep::new(&stat, &t2, 0.16).is_ok());
    let e = Sweep::pooled([(&stat[..], &t2[..]), (&stat[..], &ok[..])], 0.16).unwrap_err();
    assert_eq!(
        e.to_string(),
        "detector statistic is NaN at sample 1 of trial 1"
    );
    assert_eq!(
        Sweep::new(&stat, &[None, None, None], 0.16).unwrap_err(),
        TuneError::NothingToScore
    );
    assert_eq!(
        Sweep::new(&stat[..2], &ok, 0.16).unwrap_err().to_string(),
        "2 decisions or statistic samples but 3 truth samples"
    );
}

/// Closed-form C2 gait along x: stance for `ts` seconds, then a swing of `tw` seconds
/// with velocity `V (1 - cos(2 pi u)) / 2`, u = time into the swing / tw. Returns the
/// position and the exact speed at time t.
fn gait(t: f64) -> (Vector3<f64>, f64) {
    let (ts, tw, v) = (0.4, 0.6, 2.5);
    let period = ts + tw;
    let k = (t / period).floor();
    let tau = t - k * period;
    let stride = v * tw / 2.0; // integral of the swing velocity
    let (x, s) = if tau < ts {
        (0.0, 0.0)
    } else {
        let u = (tau - ts) / tw;
        let x = v / 2.0
            * (tau
                - ts
                - tw * (2.0 * std::f64::consts::PI * u).sin() / (2.0 * std::f64::consts::PI));
        (x, v * (1.0 - (2.0 * std::f64::consts::PI * u).cos()) / 2.0)
    };
    (
        Vector3::new(k * stride + x, 0.3 * (k * stride + x), 0.05),
        s * (1.09f64).sqrt(),
    )
}

#[test]
fn speed_threshold_truth_on_a_closed_form_trajectory_with_known_stance() {
    let rate = 200.0;
    let n = 2000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    let mut p: Vec<Vector3<f64>> = t.iter().map(|&x| gait(x).0).collect();
    // A capture dropout of 30 samples inside a swing.
    for x in p.iter_mut().take(1230).skip(1200) {
        *x = Vector3::repeat(f64::NAN);
    }
    for (det, smoothing) in [
        (MocapDetector::walk(), Smoothing::None),
        (MocapDetector::run(), Smoothing::MovingAverage { window: 5 }),
    ] {
        let det = det.with_smoothing(smoothing);
        let tr = det.truth_from_positions(&t, &p, &[]).unwrap();
        let mut stance = 0;
        for (i, &ti) in t.iter().enumerate() {
            if (1200..1230).contains(&i) {
                assert_eq!(tr.zv[i], None, "dropout sample {i}");
                continue;
            }
            let exact = gait(ti).1;
            let z = tr.zv[i].unwrap();
            // Central differences of a C2 curve: O(h^2) error, tiny next to the thresholds.
            let tol = 0.02;
            assert!(
                (tr.speed_mps[i] - exact).abs() < tol,
                "sample {i}: {} vs {exact}",
                tr.speed_mps[i]
            );
            if exact + tol < det.speed_threshold_mps {
                assert!(z, "sample {i} should be stationary");
            } else if exact - tol > det.speed_threshold_mps {
                assert!(!z, "sample {i} should be moving");
            }
            let tau = ti % 1.0;
            if tau < 0.4 && !(1195..1235).contains(&i) {
                // Known stance, away from stance edges by one sample: always stationary.
                if tau > 0.006 && tau < 0.394 {
                    assert!(z);
                    stance += 1;
                }
            }
        }
        assert!(stance > 700);
    }
}

#[test]
fn mocap_detector_on_an_imu_log_uses_its_gaps() {
    let mut t: Vec<f64> = (0..100).map(|i| i as f64 * 0.005).collect();
    for x in t.iter_mut().skip(60) {
        *x += 1.0; // a 1 s gap before sample 60
    }
    let p: Vec<Vector3<f64>> = t.iter().map(|&x| gait(x).0).collect();
    let z = vec![Vector3::zeros(); t.len()];
    let log = footmark_ins::ImuLog::new(t.clone(), z.clone(), z.clone(), Some(p.clone())).unwrap();
    let tr = MocapDetector::walk().truth(&log).unwrap();
    // Sample 59 and 60 are run ends: one-sided differences that never cross the gap.
    let (p59, p58) = (p[59], p[58]);
    assert!((tr.speed_mps[59] - (p59 - p58).norm() / 0.005).abs() < 1e-9);
    assert!((tr.speed_mps[60] - (p[61] - p[60]).norm() / 0.005).abs() < 1e-9);
    assert_eq!(tr.scored(), 100);
    let no_truth = footmark_ins::ImuLog::new(t, z.clone(), z, None).unwrap();
    assert_eq!(
        MocapDetector::walk()
            .truth(&no_truth)
            .unwrap_err()
            .to_string(),
        "the log has no motion-capture ground truth (positions)"
    );
}

#[test]
fn table_one_of_the_paper_and_its_writers() {
    let t = GammaTable::paper();
    // The paper's bold means: 0.96 and 13.11 (x 1e5).
    assert!((t.mean_walk().unwrap() - 0.96e5).abs() < 1e-6);
    assert!((t.mean_run().unwrap() - 13.114e5).abs() < 1e-6);
    let md = t.to_markdown();
    assert!(
        md.contains("| Walk | 0.90 | 1.20 | 1.19 | 0.36 | 1.15 | **0.96** |"),
        "{md}"
    );
    assert!(
        md.contains("| Run | 5.96 | 6.55 | 10.02 | 32.55 | 10.49 | **13.11** |"),
        "{md}"
    );
    let dir = tempfile::tempdir().unwrap();
    // CSV round trip.
    let csv_path = dir.path().join("table.csv");
    t.write(&csv_path).unwrap();
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("subject,walk,run"));
    for (s, row) in t.subjects.iter().zip(lines.by_ref()) {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f[0], s.subject);
        assert_eq!(f[1].parse::<f64>().unwrap(), s.walk.unwrap());
        assert_eq!(f[2].parse::<f64>().unwrap(), s.run.unwrap());
    }
    let last: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(last[0], "mean");
    assert_eq!(last[1].parse::<f64>().unwrap(), t.mean_walk().unwrap());
    // JSON round trip.
    let json_path = dir.path().join("table.json");
    t.write(&json_path).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(v["subjects"][3]["run"].as_f64(), t.subjects[3].run);
    assert!((t.subjects[3].run.unwrap() - 32.55e5).abs() < 1e-6);
    assert_eq!(v["mean"]["walk"].as_f64(), t.mean_walk());
    assert_eq!(v["format"], "footmark-table1");
    assert_eq!(v["version"], 1);
    // A subject without a running gamma: '-' and an empty CSV cell, excluded from the mean.
    let mut t2 = t.clone();
    t2.subjects[0].run = None;
    assert!(t2.to_markdown().contains("| Run | - |"));
    assert!(t2.to_csv().contains("\n1,90000,\n"));
    assert!((t2.mean_run().unwrap() - (65.57e5 - 5.96e5) / 4.0).abs() < 1e-6);
}

#[test]
fn curve_csv_holds_every_point() {
    let stat = [1.0, 2.0, 3.0];
    let truth = [Some(true), Some(false), Some(true)];
    let pts = Sweep::new(&stat, &truth, 0.16).unwrap().exact();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("curves.csv");
    write_curve_csv(&path, &pts).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "gamma,precision,recall,f_beta");
    assert_eq!(rows.len(), pts.len() + 1);
    for (r, p) in rows[1..].iter().zip(&pts) {
        let f: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f, vec![p.gamma, p.precision, p.recall, p.f_beta]);
    }
}
