#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The INS with perfect zero-velocity updates on noise-free simulated data on a 100 m
//! loop: the closure error is pure discretisation error of the filter, so it must shrink
//! as the sample rate grows. Measured (seed 1): 3.3 cm at 250 Hz, 8.3 mm at 1 kHz. The
//! target of the simulator issue, under 1 mm, is NOT reached yet (the shrink is first
//! order, pointing at a first-order step somewhere in the filter/simulator pair).

use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::sim::*;
use nalgebra::Vector3;

/// Loop-closure error [m] and the error at the far corner [m] of the EKF fed with the
/// true stance flags, on a 30 x 20 m rectangle walked on a noise-free sensor at `rate` Hz.
fn closure(rate: f64) -> (f64, f64) {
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
    let tr = simulate(&plan, &Subject::seeded(1, 1), &opts, 1).unwrap();
    let cfg = EkfConfig {
        gravity: opts.sensor.gravity_mps2,
        ..EkfConfig::footmark()
    };
    let est = ekf::run(&tr.log, &tr.stance, &cfg).unwrap();
    let p0 = est.states[0].p;
    let pe = est.states.last().unwrap().p;
    let t0 = tr.truth.states[0].p;
    let far = tr
        .truth
        .states
        .iter()
        .enumerate()
        .max_by(|a, b| (a.1.p - t0).norm().total_cmp(&(b.1.p - t0).norm()))
        .map(|(i, _)| i)
        .unwrap();
    let e = (est.states[far].p - p0) - (tr.truth.states[far].p - t0);
    ((pe - p0).norm(), e.norm())
}

#[test]
fn perfect_zupt_loop_closure_converges_with_rate() {
    let (c1000, far1000) = closure(1000.0);
    let (c250, _) = closure(250.0);
    eprintln!("closure: 250 Hz {c250} m, 1000 Hz {c1000} m");
    assert!(c1000 < 1e-2, "loop closure error {c1000} m at 1 kHz");
    assert!(far1000 < 5e-2, "error at the far corner {far1000} m");
    // Convergence of the discretisation error: 4x the rate, at least 3x smaller.
    assert!(c250 / c1000 > 3.0, "250 Hz {c250} m vs 1 kHz {c1000} m");
}
