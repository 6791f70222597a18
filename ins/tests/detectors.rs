#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Detector statistics vs brute-force formulas, window end behaviour, thresholds.

use footmark_ins::detect::{
    decide, truth_speed, DetectError, Detector, DetectorKind, ShoeNoise, Statistic, Threshold,
    Window, WindowMode,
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
    let s: f64 = match d.statistic {
        Statistic::Shoe(n) => a
            .iter()
            .zip(w)
            .map(|(a, w)| {
                (a - n.gravity * mean / mean.norm()).norm_squared() / n.sigma_a.powi(2)
                    + w.norm_squared() / n.sigma_w.powi(2)
            })
            .sum(),
        Statistic::Ared => w.iter().map(|w| w.norm_squared()).sum(),
        Statistic::Amvd => a.iter().map(|a| (a - mean).norm_squared()).sum(),
        Statistic::Mbgtd => unreachable!(),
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
            let d = Detector::paper().with_kind(kind).with_window(win);
            let s = d.statistic(&t.log).unwrap();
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
    let s = d.statistic(&log).unwrap();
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
        let s = d.statistic(&t.log).unwrap();
        let zv = decide(&s, &Threshold::Fixed(t.gammas["G_mbgtd_opt"])).unwrap();
        let full = t.log.len() - 5 + 1; // pyshoe leaves the last W-1 samples at 1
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
    let d = Detector::paper()
        .with_kind(DetectorKind::Mbgtd)
        .with_window(2);
    // W = 2: one split, |a0 - a1| / ((1 - 0) (2 - 1 + 1)) = 5 / 2; constant windows give 0
    assert_eq!(d.statistic(&log).unwrap(), vec![2.5, 0.0, 0.0, 0.0]);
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
    let d = Detector::paper().with_window(0);
    assert_eq!(
        d.statistic(&t.log).unwrap_err(),
        DetectError::BadWindow {
            window: 0,
            samples: 6490
        }
    );
    let d = Detector {
        statistic: Statistic::Shoe(ShoeNoise {
            sigma_a: -1.0,
            ..ShoeNoise::PAPER
        }),
        ..Detector::paper()
    };
    assert_eq!(
        d.statistic(&t.log).unwrap_err().to_string(),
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
    // the dropout is unknown (NaN); its neighbours take the difference on their side
    assert!(v[20].is_nan());
    assert!((v[19] - 1.0).abs() < 1e-9 && (v[21] - 1.0).abs() < 1e-9);
}

#[test]
fn a_window_in_seconds_is_the_window_in_samples_at_the_logs_rate() {
    let t = trial(); // 200 Hz (median period of the stamps)
    let rate = t.log.rate_hz();
    assert!((rate - 200.0).abs() < 1.0, "{rate}");
    for (seconds, samples) in [(0.025, 5), (0.06, 12)] {
        let by_s = Detector {
            window: Window::Seconds { seconds },
            ..Detector::paper()
        };
        let by_n = Detector::paper().with_window(samples);
        let gamma = Threshold::Fixed(1e7);
        let (a, b) = (
            by_s.detect(&t.log, &gamma).unwrap(),
            by_n.detect(&t.log, &gamma).unwrap(),
        );
        assert_eq!(a, b, "{seconds} s");
        assert_eq!(a.window_samples, samples);
        assert_eq!(by_s.at_rate(rate).unwrap(), by_n);
    }
    let tiny = Detector {
        window: Window::Seconds { seconds: 1e-4 },
        ..Detector::paper()
    };
    assert!(matches!(
        tiny.statistic(&t.log).unwrap_err(),
        DetectError::BadWindowSeconds { .. }
    ));
    let streaming = footmark_ins::detect::StreamingDetector::new(Detector {
        window: Window::Seconds { seconds: 0.025 },
        ..Detector::paper()
    });
    assert_eq!(
        streaming.err().unwrap().to_string(),
        "window 0.025 s needs the sample rate (give the window in samples, or the rate)"
    );
}

#[test]
fn detect_is_the_statistic_then_decide() {
    let t = trial();
    for d in [
        Detector::paper(),
        Detector::pyshoe(),
        Detector::paper().with_kind(DetectorKind::Ared),
    ] {
        let gamma = Threshold::Fixed(if d.kind() == DetectorKind::Ared {
            0.1
        } else {
            1e7
        });
        let found = d.detect(&t.log, &gamma).unwrap();
        let stat = d.statistic(&t.log).unwrap();
        assert_eq!(found.zv, decide(&stat, &gamma).unwrap());
        assert_eq!(found.statistic, stat);
        assert_eq!(found.window_samples, 5);
        let share = found.zv_share();
        assert!(share > 0.0 && share < 1.0, "{share}");
    }
}

#[test]
fn detectors_serialise_flat_with_their_own_parameters_only() {
    let shoe = serde_json::to_string(&Detector::paper()).unwrap();
    assert_eq!(
        shoe,
        r#"{"kind":"shoe","window":5,"sigma_a":0.01,"sigma_w":0.00174,"gravity":9.8029,"mode":"sliding"}"#
    );
    let ared = Detector::paper().with_kind(DetectorKind::Ared);
    let text = serde_json::to_string(&ared).unwrap();
    assert_eq!(text, r#"{"kind":"ared","window":5,"mode":"sliding"}"#);
    for d in [Detector::paper(), Detector::pyshoe(), ared] {
        let back: Detector = serde_json::from_str(&serde_json::to_string(&d).unwrap()).unwrap();
        assert_eq!(back, d);
    }
    // older files wrote SHOE's figures for every kind: read, the figures ignored
    let old = r#"{"kind":"ared","window":5,"sigma_a":0.01,"sigma_w":0.00174,"gravity":9.8029,"mode":"sliding"}"#;
    assert_eq!(serde_json::from_str::<Detector>(old).unwrap(), ared);
    let seconds = Detector {
        window: Window::Seconds { seconds: 0.05 },
        ..ared
    };
    let text = serde_json::to_string(&seconds).unwrap();
    assert_eq!(
        text,
        r#"{"kind":"ared","window":{"seconds":0.05},"mode":"sliding"}"#
    );
    assert_eq!(serde_json::from_str::<Detector>(&text).unwrap(), seconds);
    let e = serde_json::from_str::<Detector>(r#"{"kind":"shoe","window":5,"mode":"block"}"#)
        .unwrap_err();
    assert!(
        e.to_string().contains("the shoe detector needs sigma_a"),
        "{e}"
    );
    let e = serde_json::from_str::<Detector>(r#"{"kind":"foo","window":5,"mode":"block"}"#)
        .unwrap_err();
    assert!(e.to_string().contains("unknown variant `foo`"), "{e}");
}

#[test]
fn overrides_change_only_what_is_given_and_refuse_shoe_figures_elsewhere() {
    use footmark_ins::detect::DetectorOverrides;
    let none = DetectorOverrides::default();
    assert_eq!(
        none.build(Detector::pyshoe(), 100).unwrap(),
        Detector::pyshoe()
    );
    let ared = DetectorOverrides {
        kind: Some(DetectorKind::Ared),
        window_s: Some(0.05),
        ..none
    };
    let d = ared.build(Detector::pyshoe(), 100).unwrap();
    assert_eq!(d.statistic, Statistic::Ared);
    assert_eq!(d.window, Window::Seconds { seconds: 0.05 });
    assert_eq!(d.mode, WindowMode::Block);
    // back to SHOE from a non-SHOE base: the paper's figures, one of them overridden
    let shoe = DetectorOverrides {
        kind: Some(DetectorKind::Shoe),
        sigma_w: Some(0.002),
        window: Some(7),
        window_s: Some(1.0), // samples win
        ..none
    };
    let d = shoe.build(d, 100).unwrap();
    assert_eq!(
        d.statistic,
        Statistic::Shoe(ShoeNoise {
            sigma_w: 0.002,
            ..ShoeNoise::PAPER
        })
    );
    assert_eq!(d.window, Window::Samples(7));
    let bad = DetectorOverrides {
        gravity: Some(9.81),
        ..ared
    };
    assert_eq!(
        bad.build(Detector::paper(), 100).unwrap_err().to_string(),
        "gravity is a parameter of the shoe detector, not of ared"
    );
    let long = DetectorOverrides {
        window: Some(101),
        ..none
    };
    assert_eq!(
        long.build(Detector::paper(), 100).unwrap_err(),
        DetectError::BadWindow {
            window: 101,
            samples: 100
        }
    );
}
