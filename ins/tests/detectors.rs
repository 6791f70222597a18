#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Detector statistics vs brute-force formulas, window end behaviour, thresholds.

use footmark_ins::detect::{
    decide, truth_speed, DetectError, Detector, DetectorKind, Threshold, WindowMode,
};
use footmark_ins::ImuLog;
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_trials, shared_dir};
use nalgebra::Vector3;

fn trial() -> footmark_io::PyshoeTrial {
    read_pyshoe_mat(&shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat"))
        .expect("shared trial")
}

/// The paper's equation 1 (and pyshoe's ARED/AMVD) evaluated directly on one window.
fn brute(d: &Detector, a: &[Vector3<f64>], w: &[Vector3<f64>]) -> f64 {
    let n = a.len() as f64;
    let mean = a.iter().sum::<Vector3<f64>>() / n;
    let s: f64 = match d.kind {
        DetectorKind::Shoe => a
            .iter()
            .zip(w)
            .map(|(a, w)| {
                (a - d.gravity * mean / mean.norm()).norm_squared() / d.sigma_a.powi(2)
                    + w.norm_squared() / d.sigma_w.powi(2)
            })
            .sum(),
        DetectorKind::Ared => w.iter().map(|w| w.norm_squared()).sum(),
        DetectorKind::Amvd => a.iter().map(|a| (a - mean).norm_squared()).sum(),
        DetectorKind::Mbgtd => unreachable!(),
    };
    s / n
}

#[test]
fn sliding_statistics_equal_brute_force_windows() {
    let t = trial();
    let (a, w) = (t.log.accel(), t.log.gyro());
    let n = a.len();
    for kind in [DetectorKind::Shoe, DetectorKind::Ared, DetectorKind::Amvd] {
        for win in [1, 5, 12] {
            let d = Detector {
                kind,
                window: win,
                ..Detector::paper()
            };
            let s = d.try_statistic(&t.log).unwrap();
            assert_eq!(s.len(), n);
            for k in 0..n {
                let start = k.min(n - win);
                let b = brute(&d, &a[start..start + win], &w[start..start + win]);
                let tol = 1e-7 * b.abs() + 1e-6;
                assert!(
                    (s[k] - b).abs() <= tol,
                    "{kind:?} W={win} k={k}: {} vs {b}",
                    s[k]
                );
            }
        }
    }
}

#[test]
fn block_statistic_is_constant_per_block_and_zero_on_the_tail() {
    let t = trial();
    let log = t.log.slice(0..1003).unwrap();
    let d = Detector::pyshoe();
    let s = d.try_statistic(&log).unwrap();
    let (a, w) = (log.accel(), log.gyro());
    for b in 0..200 {
        let v = brute(&d, &a[5 * b..5 * b + 5], &w[5 * b..5 * b + 5]);
        for (k, x) in s.iter().enumerate().skip(5 * b).take(5) {
            assert!((x - v).abs() <= 1e-9 * v, "k={k}");
        }
    }
    assert_eq!(&s[1000..], &[0.0, 0.0, 0.0]);
    let zv = decide(&s, &Threshold::Fixed(1.0)).unwrap();
    assert_eq!(&zv[1000..], &[true, true, true]);
}

#[test]
fn sliding_mbgtd_equals_stored_zv_mbgtd_opt_on_full_windows_of_all_trials() {
    let trials = pyshoe_vicon_trials().expect("shared data");
    assert_eq!(trials.len(), 44);
    let d = Detector::paper().with_kind(DetectorKind::Mbgtd);
    for p in &trials {
        let t = read_pyshoe_mat(p).unwrap();
        let s = d.try_statistic(&t.log).unwrap();
        let zv = decide(&s, &Threshold::Fixed(t.gammas["G_mbgtd_opt"])).unwrap();
        let full = t.log.len() - d.window + 1; // pyshoe leaves the last W-1 samples at 1
        assert_eq!(zv[..full], t.zv["zv_mbgtd_opt"][..full], "{}", p.display());
    }
}

#[test]
fn mbgtd_closed_forms() {
    let t: Vec<f64> = (0..4).map(|i| i as f64 * 0.01).collect();
    let a = vec![
        Vector3::new(0.0, 0.0, 9.8),
        Vector3::new(3.0, 4.0, 9.8),
        Vector3::new(3.0, 4.0, 9.8),
        Vector3::new(3.0, 4.0, 9.8),
    ];
    let log = ImuLog::new(t, a, vec![Vector3::zeros(); 4], None).unwrap();
    let d = Detector {
        kind: DetectorKind::Mbgtd,
        window: 2,
        ..Detector::paper()
    };
    // W = 2: one split, |a0 - a1| / ((1 - 0) (2 - 1 + 1)) = 5 / 2; constant windows give 0
    assert_eq!(d.try_statistic(&log).unwrap(), vec![2.5, 0.0, 0.0, 0.0]);
}

#[test]
fn decide_uses_strict_less_than_and_per_sample_thresholds() {
    let s = [1.0, 2.0, 3.0];
    assert_eq!(
        decide(&s, &Threshold::Fixed(2.0)).unwrap(),
        vec![true, false, false]
    );
    assert_eq!(
        decide(&s, &Threshold::PerSample(vec![0.5, 2.5, 3.5])).unwrap(),
        vec![false, true, true]
    );
    let e = decide(&s, &Threshold::PerSample(vec![1.0])).unwrap_err();
    assert_eq!(e.to_string(), "threshold has 1 values for 3 samples");
    let e = decide(&s, &Threshold::PerSample(vec![1.0, f64::NAN, 1.0])).unwrap_err();
    assert_eq!(e.to_string(), "threshold gamma at sample 1 is not a number");
}

#[test]
fn invalid_parameters_are_rejected_with_their_names() {
    let t = trial();
    let d = Detector {
        window: 0,
        ..Detector::paper()
    };
    assert_eq!(
        d.try_statistic(&t.log).unwrap_err(),
        DetectError::BadWindow {
            window: 0,
            samples: 6490
        }
    );
    let d = Detector {
        sigma_a: -1.0,
        ..Detector::paper()
    };
    assert_eq!(
        d.try_statistic(&t.log).unwrap_err().to_string(),
        "parameter sigma_a = -1 must be finite and positive"
    );
    assert_eq!(
        "foo".parse::<DetectorKind>().unwrap_err().to_string(),
        "unknown detector 'foo' (expected shoe, ared, amvd or mbgtd)"
    );
    assert_eq!("block".parse::<WindowMode>().unwrap(), WindowMode::Block);
}

#[test]
fn truth_speed_of_a_constant_velocity_track() {
    let n = 50;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.005).collect();
    let truth: Vec<_> = t
        .iter()
        .map(|&t| Vector3::new(0.6 * t, -0.8 * t, 0.0))
        .collect();
    let mut truth_gap = truth.clone();
    truth_gap[20] = Vector3::repeat(f64::NAN);
    let z = vec![Vector3::zeros(); n];
    let log = ImuLog::new(t.clone(), z.clone(), z.clone(), Some(truth)).unwrap();
    let v = truth_speed(&log, 5).unwrap();
    for (k, s) in v.iter().enumerate() {
        assert!((s - 1.0).abs() < 1e-9, "k={k}: {s}");
    }
    let log = ImuLog::new(t, z.clone(), z, Some(truth_gap)).unwrap();
    let v = truth_speed(&log, 1).unwrap();
    assert_eq!((v[19], v[20]), (f64::INFINITY, f64::INFINITY));
    assert!((v[21] - 1.0).abs() < 1e-9);
}
