//! The automatic threshold (`AutoThreshold::default()`, `footmark ins`'s default) on
//! simulated walks and runs of known truth at 100, 125, 200 and 400 Hz: within 1.5 times
//! the error of the best fixed gamma chosen with the trial's own truth, and the
//! zero-velocity share check quiet on it but loud on absurd thresholds.

use footmark_ins::adaptive::{AutoThreshold, ZvShare};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::eval::{armse, pyshoe_align, Dims};
use footmark_sim::{vicon_session, MotionType, SensorModel, SimOptions, SimTrial, Subject};

fn error(t: &SimTrial, zv: &[bool]) -> f64 {
    let traj = ekf::run(&t.log, zv, &EkfConfig::footmark()).unwrap();
    let a = pyshoe_align(&traj.positions(), &t.truth.positions()).unwrap();
    armse(&a.estimate, &a.truth, Dims::Two).unwrap()
}

fn trial(rate: f64, motion: MotionType) -> SimTrial {
    let opts = SimOptions {
        sensor: SensorModel {
            sample_rate_hz: rate,
            ..SensorModel::default()
        },
        mocap: None,
    };
    vicon_session(&Subject::average(1), motion, 7)
        .simulate(&opts)
        .unwrap()
}

#[test]
fn auto_threshold_is_near_the_oracle_at_every_rate() {
    let det = Detector::paper();
    for rate in [100.0, 125.0, 200.0, 400.0] {
        for motion in [MotionType::Walking, MotionType::Running] {
            let t = trial(rate, motion);
            let stat = det.statistic(&t.log).unwrap();
            let g = AutoThreshold::default()
                .thresholds(&stat, t.log.rate_hz())
                .unwrap();
            let zv = decide(&stat, &Threshold::PerSample(g)).unwrap();
            let auto = error(&t, &zv);
            // oracle: the best of a log grid, 1e3 .. 1e8, 4 points per decade
            let oracle = (0..=20)
                .map(|i| {
                    let gamma = 10f64.powf(3.0 + i as f64 / 4.0);
                    error(&t, &decide(&stat, &Threshold::Fixed(gamma)).unwrap())
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                auto <= 1.5 * oracle,
                "{rate} Hz {motion:?}: auto {auto} m, oracle {oracle} m"
            );
            assert!(auto < 0.1, "{rate} Hz {motion:?}: auto {auto} m");
            let share = ZvShare::measure(&stat, &zv, t.log.rate_hz());
            assert_eq!(share.warning(), None, "{rate} Hz {motion:?}: {share:?}");
        }
    }
}

#[test]
fn implausible_zero_velocity_shares_are_warned_about() {
    let t = trial(100.0, MotionType::Walking);
    let stat = Detector::paper().statistic(&t.log).unwrap();
    let all = decide(&stat, &Threshold::Fixed(1e15)).unwrap();
    let w = ZvShare::measure(&stat, &all, 100.0).warning().unwrap();
    assert!(w.contains("too high"), "{w}");
    let none = decide(&stat, &Threshold::Fixed(1e-6)).unwrap();
    let w = ZvShare::measure(&stat, &none, 100.0).warning().unwrap();
    assert!(w.contains("too low"), "{w}");
}

/// The automatic threshold on the 44 real pyshoe-vicon trials (pyshoe's block SHOE,
/// footmark's EKF, as `footmark vicon-eval --gamma auto`): its mean 2D ARMSE is within
/// 1.5 times that of the stored per-trial optimum (an oracle using each trial's own
/// truth), and the gentle-motion cap is what brings it there: without it the mean is
/// over 1.6 times the oracle, most of it on the 2018-02-09 trials.
#[test]
fn auto_threshold_on_the_real_trials_is_within_one_and_a_half_times_the_oracle() {
    use footmark_ins::eval::{evaluate_trial, ZvSource};
    use footmark_io::read_pyshoe_mat;
    let paths = footmark_testdata::pyshoe_vicon_trials().unwrap();
    assert_eq!(paths.len(), 44);
    let det = Detector::pyshoe();
    let cfg = EkfConfig::footmark();
    let plain = AutoThreshold {
        gentle: None,
        ..AutoThreshold::default()
    };
    let (mut oracle, mut auto, mut uncapped) = (Vec::new(), Vec::new(), Vec::new());
    let mut day = Vec::new();
    for p in &paths {
        let t = read_pyshoe_mat(p).unwrap();
        let stat = det.statistic(&t.log).unwrap();
        let rate = footmark_ins::adaptive::auto_rate_hz(t.log.t());
        let score = |a: &AutoThreshold| {
            let g = a.thresholds(&stat, rate).unwrap();
            let src = ZvSource::Detector(det, Threshold::PerSample(g));
            evaluate_trial(&t, &src, &cfg).unwrap().armse_2d
        };
        auto.push(score(&AutoThreshold::default()));
        uncapped.push(score(&plain));
        let stored = ZvSource::Stored("zv_shoe_opt".into());
        oracle.push(evaluate_trial(&t, &stored, &cfg).unwrap().armse_2d);
        day.push(
            p.file_stem()
                .unwrap()
                .to_string_lossy()
                .starts_with("2018-02-09"),
        );
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (o, a, u) = (mean(&oracle), mean(&auto), mean(&uncapped));
    assert!(a <= 1.5 * o, "auto {a} m, oracle {o} m");
    assert!(u > 1.6 * o, "without the cap {u} m, oracle {o} m");
    let on_day = |v: &[f64]| {
        let x: Vec<f64> = v
            .iter()
            .zip(&day)
            .filter(|(_, d)| **d)
            .map(|(e, _)| *e)
            .collect();
        mean(&x)
    };
    assert!(
        on_day(&auto) < 0.5 * on_day(&uncapped),
        "2018-02-09: {} vs {}",
        on_day(&auto),
        on_day(&uncapped)
    );
}
