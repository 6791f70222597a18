//! The INS with perfect zero-velocity updates on noise-free simulated data on a 100 m
//! loop: the closure error is pure discretisation error of the filter, so it must shrink
//! with the sample rate, and with the second-order [`Integration::Midpoint`] rule as the
//! square of the sample period.
//!
//! Two sample models of the same motion:
//! - the simulator's ideal sensor (instantaneous samples at `t_k`), integrated with the
//!   footmark preset at `gyro_lag = 0`;
//! - a gyroscope that reports the mean rate over each sample period (built here from a
//!   simulation at twice the rate with Simpson's rule), integrated with the footmark preset
//!   as it is (`gyro_lag = 1/2`, the lag the real vicon data fit best).
//!
//! Measured (seed 1, this simulator): ideal sensor, midpoint 8.2 mm at 250 Hz and 0.41 mm
//! at 1 kHz (ratio 20); the rectangle rules (paper, pyshoe) 32-40 mm and 8.5-8.7 mm
//! (first order, ratio about 4). Without the ZUPT position corrections through `P_pv` the
//! midpoint rule gives 0.53 mm at 1 kHz: they do not set the order.

use footmark_core::ImuLog;
use footmark_ins::ekf::{self, EkfConfig, Integration};
use footmark_sim::*;
use nalgebra::Vector3;

/// A noise-free simulated 30 x 20 m rectangle walked at `rate` Hz.
fn simulate_loop(rate: f64) -> (SimTrial, f64) {
    let w = MotionType::Walking;
    let plan = PathPlan::new(Vector3::zeros())
        .pause(3.0)
        .to(Vector3::new(30.0, 0.0, 0.0), w)
        .to(Vector3::new(30.0, 20.0, 0.0), w)
        .to(Vector3::new(0.0, 20.0, 0.0), w)
        .to(Vector3::new(0.0, 0.0, 0.0), w)
        .pause(3.0);
    assert!((plan.length_m() - 100.0).abs() < 1e-12);
    let opts = SimOptions {
        sensor: SensorModel::ideal(rate),
        mocap: None,
    };
    let tr = simulate(&plan, &Subject::seeded(1, 1).smooth(), &opts, 1).unwrap();
    (tr, opts.sensor.gravity_mps2)
}

/// Loop-closure error \[m\] and the largest position error along the way \[m\] of the EKF on
/// `log` with the stance flags `stance`, against the true positions `truth`.
fn errors(log: &ImuLog, stance: &[bool], truth: &[Vector3<f64>], cfg: &EkfConfig) -> (f64, f64) {
    let est = ekf::run(log, stance, cfg).unwrap();
    let p0 = est.states[0].p;
    let closure = (est.states.last().unwrap().p - p0).norm();
    let worst = est
        .states
        .iter()
        .zip(truth)
        .map(|(e, t)| ((e.p - p0) - (t - truth[0])).norm())
        .fold(0.0, f64::max);
    (closure, worst)
}

/// The ideal (instantaneous) sensor at `rate` Hz.
fn instantaneous(rate: f64, integration: Integration, gyro_lag: f64) -> (f64, f64) {
    let (tr, g) = simulate_loop(rate);
    let cfg = EkfConfig {
        gravity: g,
        integration,
        gyro_lag,
        ..EkfConfig::footmark()
    };
    let truth: Vec<_> = tr.truth.states.iter().map(|s| s.p).collect();
    errors(&tr.log, &tr.stance, &truth, &cfg)
}

/// A sensor at `rate` Hz whose accelerometer samples the specific force at `t_k` and whose
/// gyroscope reports the mean rate over `(t_{k-1}, t_k]`: every second sample of a
/// simulation at `2 rate`, the mean by Simpson's rule over the three samples of the period.
fn mean_rate_gyro(rate: f64) -> (ImuLog, Vec<bool>, Vec<Vector3<f64>>, f64) {
    let (tr, g) = simulate_loop(2.0 * rate);
    let (t, a, w) = (tr.log.t(), tr.log.accel(), tr.log.gyro());
    let idx: Vec<usize> = (0..t.len()).step_by(2).collect();
    let gyro = idx
        .iter()
        .map(|&i| match i {
            0 => w[0],
            _ => (w[i - 2] + w[i - 1] * 4.0 + w[i]) / 6.0,
        })
        .collect();
    let log = ImuLog::new(
        idx.iter().map(|&i| t[i]).collect(),
        idx.iter().map(|&i| a[i]).collect(),
        gyro,
        None,
    )
    .unwrap();
    let stance = idx.iter().map(|&i| tr.stance[i]).collect();
    let truth = idx.iter().map(|&i| tr.truth.states[i].p).collect();
    (log, stance, truth, g)
}

#[test]
fn midpoint_rule_closes_the_loop_to_a_millimetre_with_second_order_convergence() {
    let (c1000, worst1000) = instantaneous(1000.0, Integration::Midpoint, 0.0);
    let (c250, _) = instantaneous(250.0, Integration::Midpoint, 0.0);
    eprintln!("midpoint, lag 0: 250 Hz {c250} m, 1000 Hz {c1000} m (worst {worst1000} m)");
    assert!(c1000 < 1e-3, "loop closure error {c1000} m at 1 kHz");
    assert!(
        worst1000 < 2e-3,
        "largest error along the loop {worst1000} m"
    );
    // second order: 4x the rate, 16x smaller in theory; at least 10x
    assert!(c250 / c1000 > 10.0, "250 Hz {c250} m vs 1 kHz {c1000} m");
}

#[test]
fn rectangle_rules_converge_only_to_first_order() {
    // guards the test above against a motion too gentle to tell the orders apart; the
    // largest error along the loop, since the closure of a rectangle partly cancels
    for integration in [Integration::Paper, Integration::Pyshoe] {
        let (c1000, w1000) = instantaneous(1000.0, integration, 0.0);
        let (c250, w250) = instantaneous(250.0, integration, 0.0);
        eprintln!(
            "{integration:?}: closure 250 Hz {c250} m, 1000 Hz {c1000} m; largest error {w250} m, {w1000} m"
        );
        assert!(w1000 > 3e-3, "{integration:?}: {w1000} m at 1 kHz");
        assert!(w250 / w1000 < 6.0, "{integration:?}: {w250} m vs {w1000} m");
    }
}

#[test]
fn footmark_preset_is_second_order_for_a_mean_rate_gyroscope() {
    let run = |rate: f64, lag: f64| {
        let (log, stance, truth, g) = mean_rate_gyro(rate);
        let cfg = EkfConfig {
            gravity: g,
            gyro_lag: lag,
            ..EkfConfig::footmark()
        };
        errors(&log, &stance, &truth, &cfg)
    };
    assert_eq!(EkfConfig::footmark().gyro_lag, 0.5);
    let (c1000, _) = run(1000.0, 0.5);
    let (c250, _) = run(250.0, 0.5);
    // the same samples read as instantaneous: first order again
    let (w1000, _) = run(1000.0, 0.0);
    let (w250, _) = run(250.0, 0.0);
    eprintln!("mean-rate gyro: lag 1/2 {c250} m, {c1000} m; lag 0 {w250} m, {w1000} m");
    assert!(c1000 < 1e-3, "loop closure error {c1000} m at 1 kHz");
    assert!(c250 / c1000 > 10.0, "250 Hz {c250} m vs 1 kHz {c1000} m");
    assert!(
        w1000 > 3.0 * c1000,
        "lag 0: {w1000} m vs lag 1/2: {c1000} m"
    );
}
