//! Every EKF preset takes its step from the file (time stamps or median step), so a 100 Hz
//! recording integrates with 1/100 s whatever the preset (pyshoe's code fixes 1/200 s).

use footmark_ins::ekf::{self, DtSource, EkfConfig};
use footmark_ins::eval::{armse, pyshoe_align, Dims};
use footmark_sim::{vicon_session, MotionType, SensorModel, SimOptions, Subject};
use nalgebra::Vector3;

/// Length \[m\] of the polyline through every 10th position (0.1 s at 100 Hz), so the small
/// jumps of the zero-velocity updates do not count.
fn path_length(p: &[Vector3<f64>]) -> f64 {
    let d: Vec<_> = p.iter().step_by(10).collect();
    d.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

#[test]
fn a_100_hz_walk_gives_the_same_path_with_every_preset() {
    let opts = SimOptions {
        sensor: SensorModel::ideal(100.0),
        mocap: None,
    };
    let trial = vicon_session(&Subject::average(1), MotionType::Walking, 3)
        .simulate(&opts)
        .unwrap();
    let truth = trial.truth.positions();
    let true_len = path_length(&truth);
    assert!(true_len > 20.0, "{true_len}");
    let mut finals = Vec::new();
    for (name, mut cfg) in [
        ("footmark", EkfConfig::footmark()),
        ("paper", EkfConfig::paper()),
        ("pyshoe", EkfConfig::pyshoe()),
    ] {
        // the ideal simulated sensor samples instantaneously
        cfg.gyro_lag = 0.0;
        assert_ne!(cfg.dt, DtSource::Fixed(1.0 / 200.0), "{name}");
        let traj = ekf::run(&trial.log, &trial.stance, &cfg).unwrap();
        let p = traj.positions();
        let len = path_length(&p);
        // a step of 1/200 s would halve it; the rest is integration error and the
        // updates' small jumps in the 0.1 s polyline
        assert!(
            (len / true_len - 1.0).abs() < 0.06,
            "{name}: path {len} m, truth {true_len} m"
        );
        let a = pyshoe_align(&p, &truth).unwrap();
        let e = armse(&a.estimate, &a.truth, Dims::Two).unwrap();
        // within the preset's integration error (4 to 16 mm measured)
        assert!(e < 0.03, "{name}: 2D ARMSE {e} m");
        finals.push((name, *p.last().unwrap()));
    }
    for w in finals.windows(2) {
        let d = (w[0].1 - w[1].1).norm();
        assert!(d < 0.1, "{} and {} end {d} m apart", w[0].0, w[1].0);
    }
}

#[test]
fn the_pyshoe_preset_keeps_pyshoes_step_on_200_hz_data() {
    let opts = SimOptions {
        sensor: SensorModel::ideal(200.0),
        mocap: None,
    };
    let trial = vicon_session(&Subject::average(1), MotionType::Walking, 3)
        .simulate(&opts)
        .unwrap();
    let fixed = EkfConfig {
        dt: DtSource::Fixed(1.0 / 200.0),
        ..EkfConfig::pyshoe()
    };
    let a = ekf::run(&trial.log, &trial.stance, &EkfConfig::pyshoe()).unwrap();
    let b = ekf::run(&trial.log, &trial.stance, &fixed).unwrap();
    let d = (a.positions().last().unwrap() - b.positions().last().unwrap()).norm();
    assert!(d < 1e-9, "{d}");
}
