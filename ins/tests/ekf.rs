#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! EKF facts: closed-form motion, alignment for any mounting, streaming = batch,
//! block = dense covariance, errors naming the sample, and ten hours in constant memory
//! with a symmetric positive definite covariance and a unit quaternion.

use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{
    initial_attitude, run, BiasConfig, CovarianceMath, Ekf, EkfConfig, InsError, Integration,
};
use footmark_ins::{ImuLog, NavState};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::shared_dir;
use nalgebra::{UnitQuaternion, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the bytes allocated by the current thread (tests run on several threads).
struct Counting;
thread_local! {
    static ALLOCATED: Cell<usize> = const { Cell::new(0) };
}
fn allocated() -> usize {
    ALLOCATED.with(|c| c.get())
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCATED.try_with(|c| c.set(c.get() + l.size()));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;

const G: f64 = 9.8029;

fn trial() -> footmark_io::PyshoeTrial {
    read_pyshoe_mat(&shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat"))
        .expect("shared trial")
}

#[test]
fn initial_attitude_levels_gravity_for_any_mounting_with_yaw_zero() {
    let mountings = [
        UnitQuaternion::identity(),
        UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0), // upside down
        UnitQuaternion::from_euler_angles(0.3, -1.2, 0.0),
        UnitQuaternion::from_euler_angles(-2.5, 0.7, 0.0),
        UnitQuaternion::from_euler_angles(1.0, 0.2, 2.0),
    ];
    for q_true in mountings {
        // specific force at rest: R^T (0, 0, g)
        let f = q_true.inverse() * Vector3::new(0.0, 0.0, G);
        let q = initial_attitude(f);
        let up = q * f;
        assert!(
            (up - Vector3::new(0.0, 0.0, G)).norm() < 1e-12,
            "{q_true:?}: {up}"
        );
        assert_eq!(q.euler_angles().2, 0.0);
    }
}

fn synthetic(n: usize, dt: f64, f: Vector3<f64>, w: Vector3<f64>) -> ImuLog {
    ImuLog::new(
        (0..n).map(|i| i as f64 * dt).collect(),
        vec![f; n],
        vec![w; n],
        None,
    )
    .unwrap()
}

#[test]
fn constant_acceleration_and_rotation_match_closed_forms() {
    // level sensor accelerating at 0.5 m/s^2 along x: p = a t^2 / 2, v = a t (midpoint exact)
    let (n, dt, acc) = (1001, 0.005, 0.5);
    let log = synthetic(n, dt, Vector3::new(acc, 0.0, G), Vector3::zeros());
    let mut cfg = EkfConfig::footmark();
    cfg.integration = Integration::Midpoint;
    cfg.alignment = footmark_ins::ekf::Alignment::FirstSamples(1);
    let mut q0 = log.clone();
    // align on a level sample: the first sample is at rest
    let mut a = log.accel().to_vec();
    a[0] = Vector3::new(0.0, 0.0, G);
    q0 = ImuLog::new(q0.t().to_vec(), a, q0.gyro().to_vec(), None).unwrap();
    let traj = run(&q0, &vec![false; n], &cfg).unwrap();
    let t_end = (n - 1) as f64 * dt;
    let end = traj.states[n - 1];
    // first step averages the rest sample and the accelerating one
    let expect_v = acc * (t_end - dt / 2.0);
    assert!((end.v.x - expect_v).abs() < 1e-9, "{}", end.v.x);
    let expect_p = acc * t_end * t_end / 2.0 - acc * dt * t_end / 2.0 + acc * dt * dt / 4.0;
    assert!(
        (end.p.x - expect_p).abs() < 1e-9,
        "{} vs {expect_p}",
        end.p.x
    );
    assert!(end.p.z.abs() < 1e-9 && end.v.y.abs() < 1e-12);

    // constant yaw rate at rest: yaw = w t, no translation
    let wz = 0.3;
    let log = synthetic(n, dt, Vector3::new(0.0, 0.0, G), Vector3::new(0.0, 0.0, wz));
    let traj = run(&log, &vec![false; n], &EkfConfig::paper()).unwrap();
    let yaw = traj.states[n - 1].q.euler_angles().2;
    assert!((yaw - wz * t_end).abs() < 1e-12, "{yaw}");
    assert!(traj.states[n - 1].p.norm() < 1e-9);
}

#[test]
fn streaming_equals_batch_bit_for_bit() {
    let t = trial();
    let zv = t.zv["zv_shoe_opt"].clone();
    for cfg in [
        EkfConfig::footmark(),
        EkfConfig::pyshoe(),
        EkfConfig::paper(),
    ] {
        let batch = run(&t.log, &zv, &cfg).unwrap();
        let init = footmark_ins::ekf::initial_state(&t.log, &zv, &cfg);
        let mut ekf = Ekf::new(cfg, init);
        let (ts, a, w) = (t.log.t(), t.log.accel(), t.log.gyro());
        ekf.set_initial_sample(a[0], w[0]);
        assert_eq!(ekf.state(), batch.states[0]);
        for k in 1..ts.len() {
            let dt = match cfg.dt {
                footmark_ins::ekf::DtSource::Fixed(d) => d,
                footmark_ins::ekf::DtSource::Timestamps => ts[k] - ts[k - 1],
                footmark_ins::ekf::DtSource::NominalRate => {
                    footmark_ins::ekf::nominal_period_s(&t.log)
                }
            };
            ekf.push(dt, a[k], w[k], zv[k]).unwrap();
            assert_eq!(
                ekf.state(),
                batch.states[k],
                "{:?} sample {k}",
                cfg.integration
            );
        }
    }
}

#[test]
fn block_covariance_equals_dense_covariance() {
    let t = trial();
    let zv = t.zv["zv_shoe_opt"].clone();
    let block = EkfConfig::footmark();
    let dense = EkfConfig {
        covariance: CovarianceMath::Dense,
        ..block
    };
    let a = run(&t.log, &zv, &block).unwrap();
    let b = run(&t.log, &zv, &dense).unwrap();
    let worst = a
        .states
        .iter()
        .zip(&b.states)
        .map(|(x, y)| (x.p - y.p).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst} m");
    // and the covariances themselves, after a mixed stretch of the trial
    let init = footmark_ins::ekf::initial_state(&t.log, &zv, &block);
    let (mut e1, mut e2) = (Ekf::new(block, init), Ekf::new(dense, init));
    for (k, &z) in zv.iter().enumerate().take(2000).skip(1) {
        let dt = t.log.t()[k] - t.log.t()[k - 1];
        e1.push(dt, t.log.accel()[k], t.log.gyro()[k], z).unwrap();
        e2.push(dt, t.log.accel()[k], t.log.gyro()[k], z).unwrap();
    }
    let (p1, p2) = (e1.covariance(), e2.covariance());
    assert!(
        (&p1 - &p2).amax() <= 1e-12 * p2.amax(),
        "{}",
        (&p1 - &p2).amax()
    );
}

#[test]
fn non_finite_samples_and_bad_inputs_name_the_sample() {
    let mut ekf = Ekf::new(EkfConfig::paper(), NavState::default());
    let f = Vector3::new(0.0, 0.0, G);
    ekf.push(0.005, f, Vector3::zeros(), true).unwrap();
    let e = ekf
        .push(
            0.005,
            Vector3::new(0.0, f64::NAN, G),
            Vector3::zeros(),
            true,
        )
        .unwrap_err();
    assert_eq!(e.to_string(), "sample 2: accel is not finite (NaN)");
    let e = ekf.push(0.0, f, Vector3::zeros(), false).unwrap_err();
    assert_eq!(
        e.to_string(),
        "sample 2: time step 0 s is not positive and finite"
    );
    assert_eq!(ekf.next_index(), 2);
    let log = synthetic(10, 0.005, f, Vector3::zeros());
    assert_eq!(
        run(&log, &[true; 9], &EkfConfig::paper()).unwrap_err(),
        InsError::ZvLength {
            expected: 10,
            found: 9
        }
    );
    let bad = EkfConfig {
        sigma_zupt: 0.0,
        ..EkfConfig::paper()
    };
    assert_eq!(
        run(&log, &[true; 10], &bad).unwrap_err().to_string(),
        "EKF parameter sigma_zupt = 0 must be finite and positive"
    );
}

#[test]
fn pyshoe_order_differs_from_the_paper_order_by_more_than_a_millimetre() {
    // guards the 1 mm golden test against being insensitive to the integration order
    let t = trial();
    let zv = &t.zv["zv_shoe_opt"];
    let a = run(&t.log, zv, &EkfConfig::pyshoe()).unwrap();
    let b = run(
        &t.log,
        zv,
        &EkfConfig {
            integration: Integration::Paper,
            ..EkfConfig::pyshoe()
        },
    )
    .unwrap();
    let d = a
        .states
        .iter()
        .zip(&b.states)
        .map(|(x, y)| (x.p - y.p).norm())
        .fold(0.0, f64::max);
    assert!(d > 1e-2, "{d}");
}

#[test]
fn gyro_bias_states_estimate_a_roll_pitch_gyro_bias_at_rest() {
    let bias = Vector3::new(0.01, -0.02, 0.0);
    let n = 200 * 60;
    let log = synthetic(n, 0.005, Vector3::new(0.0, 0.0, G), bias);
    let cfg = EkfConfig {
        biases: Some(BiasConfig {
            accel_walk: 1e-4,
            gyro_walk: 1e-5,
            accel_init_std: 0.01,
            gyro_init_std: 0.05,
        }),
        ..EkfConfig::footmark()
    };
    let init = footmark_ins::ekf::initial_state(&log, &vec![true; n], &cfg);
    let mut ekf = Ekf::new(cfg, init);
    for k in 1..n {
        ekf.push(0.005, log.accel()[k], log.gyro()[k], true)
            .unwrap();
    }
    let b = ekf.gyro_bias();
    assert!(
        (b.x - bias.x).abs() < 1e-3 && (b.y - bias.y).abs() < 1e-3,
        "{b}"
    );
    assert_eq!(ekf.covariance().nrows(), 15);
}

#[test]
fn ten_hours_in_constant_memory_with_spd_covariance_and_unit_quaternion() {
    // a synthetic gait: 0.5 s stance, 0.5 s swing with rotation and acceleration
    let rate = 200.0;
    let dt = 1.0 / rate;
    let n = (10.0 * 3600.0 * rate) as usize;
    let t_ = trial();
    let det_zv = decide(
        &Detector::pyshoe().try_statistic(&t_.log).unwrap(),
        &Threshold::Fixed(t_.gammas["G_shoe_opt"]),
    )
    .unwrap();
    let (ra, rw) = (t_.log.accel(), t_.log.gyro());
    let m = ra.len();
    let cfg = EkfConfig::footmark();
    let mut ekf = Ekf::new(cfg, NavState::default());
    let mut pushed_bytes = 0;
    let chunk = 100_003; // not a multiple of the stance period: checks land anywhere
    let mut k = 1;
    while k < n {
        let before = allocated();
        let end = (k + chunk).min(n);
        let mut worst_q = 0.0f64;
        for i in k..end {
            // replay the real trial over and over (real gait, real stance flags)
            let j = i % m;
            ekf.push(dt, ra[j], rw[j], det_zv[j]).unwrap();
            worst_q = worst_q.max((ekf.state().q.into_inner().norm() - 1.0).abs());
        }
        pushed_bytes += allocated() - before;
        k = end;
        let p = ekf.covariance();
        assert!(
            (&p - p.transpose()).amax() == 0.0,
            "asymmetric at sample {k}"
        );
        assert!(
            p.cholesky().is_some(),
            "not positive definite at sample {k}"
        );
        assert!(worst_q < 1e-12, "|q| - 1 = {worst_q} before sample {k}");
        assert!(ekf.state().p.iter().all(|x| x.is_finite()));
    }
    assert_eq!(pushed_bytes, 0, "push allocated {pushed_bytes} bytes");
}

#[test]
fn a_diverging_state_stops_the_run_at_its_sample() {
    // finite but absurd specific force (the reader would refuse it; the filter API takes
    // raw samples): the velocity overflows to infinity and the run stops there
    let cfg = EkfConfig::footmark();
    let mut ekf = Ekf::new(cfg, NavState::default());
    let g = Vector3::new(0.0, 0.0, 9.81);
    ekf.push(0.005, g, Vector3::zeros(), false).unwrap();
    let huge = Vector3::new(1e308, 0.0, 9.81);
    let mut err = None;
    for k in 0..10 {
        if let Err(e) = ekf.push(0.005, huge, Vector3::zeros(), false) {
            err = Some((k, e));
            break;
        }
    }
    let (k, e) = err.expect("the filter ran on in NaN");
    assert!(k < 3, "stopped only after {k} samples");
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("sample {}: the ", k + 2)) && msg.contains("diverged"),
        "{msg}"
    );
}
