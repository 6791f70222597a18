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
            let stat = det.try_statistic(&t.log).unwrap();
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
    let stat = Detector::paper().try_statistic(&t.log).unwrap();
    let all = decide(&stat, &Threshold::Fixed(1e15)).unwrap();
    let w = ZvShare::measure(&stat, &all, 100.0).warning().unwrap();
    assert!(w.contains("too high"), "{w}");
    let none = decide(&stat, &Threshold::Fixed(1e-6)).unwrap();
    let w = ZvShare::measure(&stat, &none, 100.0).warning().unwrap();
    assert!(w.contains("too low"), "{w}");
}
