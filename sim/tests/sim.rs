#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Simulator facts: exact kinematics, still stance, determinism, hallway geometry and
//! triggers, file round trips, sensor and capture error statistics, error messages.

use footmark_core::hallway::{MARKERS as HALLWAY_MARKERS, VISITS as HALLWAY_VISITS};
use footmark_io::{read_csv, read_pyshoe_mat, CsvOptions};
use footmark_sim::stats::GaitStats;
use footmark_sim::*;
use nalgebra::{UnitQuaternion, Vector3};

fn ideal(rate: f64) -> SimOptions {
    SimOptions {
        sensor: SensorModel::ideal(rate),
        mocap: None,
    }
}

fn l_path(motion: MotionType) -> PathPlan {
    l_path_pause(motion, 1.0)
}

fn l_path_pause(motion: MotionType, pause: f64) -> PathPlan {
    PathPlan::new(Vector3::zeros())
        .pause(pause)
        .to(Vector3::new(6.0, 0.0, 0.0), motion)
        .to(Vector3::new(6.0, 4.0, 0.0), motion)
        .pause(pause)
}

/// Specific force, angular rate and velocity agree with central differences of the
/// true pose (an independent check of a_b = R^T (p'' - g) and omega_b from R').
#[test]
fn kinematics_match_central_differences() {
    for motion in [
        MotionType::Walking,
        MotionType::Sprinting,
        MotionType::LadderClimbing,
    ] {
        let plan = if motion == MotionType::LadderClimbing {
            PathPlan::ladder(Vector3::zeros(), 1.0, 1, 0.0)
        } else {
            l_path_pause(motion, 0.0)
        };
        // The pose is C2 (jerk may jump at phase boundaries), so central differences
        // converge linearly there: a high rate keeps them close.
        let rate = 20000.0;
        let tr = simulate(&plan, &Subject::seeded(1, 3), &ideal(rate), 9).unwrap();
        let dt = 1.0 / rate;
        let g = SensorModel::default().gravity_mps2;
        let s = &tr.truth.states;
        let (mut ev, mut ea, mut ew, mut amax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for i in 1..s.len() - 1 {
            let v_fd = (s[i + 1].p - s[i - 1].p) / (2.0 * dt);
            let a_fd = (s[i + 1].v - s[i - 1].v) / (2.0 * dt);
            let w_fd = (s[i - 1].q.inverse() * s[i + 1].q).scaled_axis() / (2.0 * dt);
            let f_nav = s[i].q * tr.log.accel()[i] - Vector3::new(0.0, 0.0, g);
            ev = ev.max((v_fd - s[i].v).norm());
            ea = ea.max((a_fd - f_nav).norm());
            ew = ew.max((w_fd - tr.log.gyro()[i]).norm());
            amax = amax.max(f_nav.norm());
        }
        assert!(amax > 5.0, "{motion}: the foot must accelerate ({amax})");
        assert!(ev < 1e-4, "{motion}: velocity vs d/dt position: {ev} m/s");
        assert!(
            ea < 2e-3 * amax,
            "{motion}: specific force vs d/dt velocity: {ea} m/s^2 (peak {amax})"
        );
        assert!(ew < 2e-3, "{motion}: angular rate vs attitude: {ew} rad/s");
    }
}

#[test]
fn stance_is_truly_still_and_reads_gravity() {
    let tr = simulate(
        &l_path(MotionType::Running),
        &Subject::seeded(2, 3),
        &ideal(125.0),
        1,
    )
    .unwrap();
    let g = SensorModel::default().gravity_mps2;
    let n_still = tr.stance.iter().filter(|s| **s).count();
    assert!(n_still > 250, "stance samples: {n_still}");
    assert!(tr.stance.iter().any(|s| !s));
    // The sensor's position is still in stance; its attitude wobbles (the residual
    // rotation of a real foot), so the specific force still reads exactly gravity.
    let mut w2 = 0.0;
    for i in (0..tr.log.len()).filter(|&i| tr.stance[i]) {
        assert!(tr.truth.states[i].v.norm() < 1e-12);
        w2 += tr.log.gyro()[i].norm_squared();
        let f = tr.truth.states[i].q * tr.log.accel()[i];
        assert!((f - Vector3::new(0.0, 0.0, g)).norm() < 1e-9);
    }
    let w_rms = (w2 / n_still as f64).sqrt();
    assert!(w_rms > 0.05 && w_rms < 3.0, "stance wobble {w_rms} rad/s");
    // Without the wobble the stance is truly still: no rotation at all.
    let smooth = simulate(
        &l_path(MotionType::Running),
        &Subject::seeded(2, 3).smooth(),
        &ideal(125.0),
        1,
    )
    .unwrap();
    for i in (0..smooth.log.len()).filter(|&i| smooth.stance[i]) {
        assert!(smooth.truth.states[i].v.norm() < 1e-12);
        assert!(smooth.log.gyro()[i].norm() < 1e-12);
    }
    // Moving samples never read exactly still.
    let moving_max = (0..tr.log.len())
        .filter(|&i| !tr.stance[i])
        .map(|i| tr.truth.states[i].v.norm())
        .fold(0.0, f64::max);
    assert!(moving_max > 2.0);
}

#[test]
fn same_seed_same_bytes_other_seed_differs() {
    let d = tempfile::tempdir().unwrap();
    let spec = &hallway_campaign(1, 42).trials[6]; // run_walk
    let a = spec.simulate(&SimOptions::default()).unwrap();
    let b = spec.simulate(&SimOptions::default()).unwrap();
    let (pa, pb) = (d.path().join("a.csv"), d.path().join("b.csv"));
    footmark_io::write_imu_csv(&pa, &a.log).unwrap();
    footmark_io::write_imu_csv(&pb, &b.log).unwrap();
    assert_eq!(std::fs::read(&pa).unwrap(), std::fs::read(&pb).unwrap());
    let (ma, mb) = (d.path().join("a.mat"), d.path().join("b.mat"));
    write_pyshoe_mat(&ma, &a).unwrap();
    write_pyshoe_mat(&mb, &b).unwrap();
    assert_eq!(std::fs::read(&ma).unwrap(), std::fs::read(&mb).unwrap());
    let other = hallway_campaign(1, 43).trials[6]
        .simulate(&SimOptions::default())
        .unwrap();
    assert_ne!(a.log.accel()[100], other.log.accel()[100]);
}

#[test]
fn hallway_geometry_triggers_and_motion_labels() {
    let camp = hallway_campaign(2, 5);
    assert_eq!(camp.trials.len(), 2 * 3 * HALLWAY_TRIALS_PER_KIND);
    assert_eq!(camp.training.len(), 4);
    let spec = camp
        .trials
        .iter()
        .find(|t| t.kind == HallwayKind::RunWalk)
        .unwrap();
    assert!((spec.plan.length_m() - 140.0).abs() < 1e-9);
    let tr = spec.simulate(&SimOptions::default()).unwrap();
    assert_eq!(tr.marker_visits, HALLWAY_VISITS.to_vec());
    assert_eq!(tr.triggers.len(), 11);
    let t_true = &tr.truth.t;
    for (k, (&pass, &id)) in tr.marker_pass_s.iter().zip(&tr.marker_visits).enumerate() {
        // The foot stands on the marker at the pass time.
        let i = t_true.partition_point(|&t| t < pass).min(t_true.len() - 1);
        let p = tr.truth.states[i].p;
        let m = HALLWAY_MARKERS[id as usize - 1];
        assert!((p.xy() - m.xy()).norm() < 1e-9, "visit {k}: {p:?} vs {m:?}");
        assert!((p.z - SENSOR_HEIGHT_M).abs() < 1e-9);
        assert!(tr.stance[i]);
        // Human delay and jitter.
        let lag = tr.triggers[k] - pass;
        let d = spec.subject.trigger_delay_s;
        assert!(
            (lag - d).abs() <= 3.0 * TRIGGER_JITTER_S + 1e-9,
            "visit {k}: lag {lag} s"
        );
        if k > 0 {
            assert!(tr.triggers[k] > tr.triggers[k - 1]);
        }
    }
    // Motion labels follow the segments: walking before the 2nd visit, running before
    // the 3rd, ..., running at the end.
    let seg = HallwayKind::RunWalk.segments();
    for k in 0..10 {
        let mid = 0.5 * (tr.marker_pass_s[k] + tr.marker_pass_s[k + 1]);
        let i = t_true.partition_point(|&t| t < mid);
        assert_eq!(tr.motion[i], seg[k], "segment {k}");
    }
    assert_eq!(seg[0], MotionType::Walking);
    assert_eq!(seg[9], MotionType::Running);
    // Truth ends where it started (loop), 5 cm above M1.
    let end = tr.truth.states.last().unwrap().p;
    assert!((end - Vector3::new(0.0, 0.0, SENSOR_HEIGHT_M)).norm() < 1e-9);
}

#[test]
fn csv_and_mat_round_trip() {
    let s = Subject::seeded(1, 1);
    let tr = mocap_session(&s, MotionType::Jogging, 2)
        .simulate(&SimOptions {
            mocap: Some(MocapModel {
                dropout_prob: 0.01,
                ..MocapModel::default()
            }),
            ..SimOptions::default()
        })
        .unwrap();
    let truth = tr.log.truth().unwrap();
    assert!(truth.iter().any(|p| p.x.is_nan()), "dropouts expected");
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("x.csv");
    footmark_io::write_imu_csv(&csv, &tr.log).unwrap();
    let back = read_csv(&csv, &CsvOptions::default()).unwrap();
    assert_eq!(back.t(), tr.log.t());
    assert_eq!(back.accel(), tr.log.accel());
    assert_eq!(back.gyro(), tr.log.gyro());
    let bt = back.truth().unwrap();
    for (a, b) in bt.iter().zip(truth) {
        assert!(a == b || (a.x.is_nan() && b.x.is_nan()));
    }
    let mat = d.path().join("x.mat");
    write_pyshoe_mat(&mat, &tr).unwrap();
    let m = read_pyshoe_mat(&mat).unwrap();
    assert_eq!(m.log.accel(), tr.log.accel());
    assert_eq!(m.log.gyro(), tr.log.gyro());
    assert_eq!(m.log.t(), tr.log.t());
    assert_eq!(m.zv["zv_truth"], tr.stance);
    let trig = d.path().join("t.csv");
    write_triggers_csv(&trig, &tr).unwrap();
    assert_eq!(std::fs::read_to_string(&trig).unwrap(), "t,marker\n");
    let mo = d.path().join("m.csv");
    write_motion_csv(&mo, &tr).unwrap();
    let text = std::fs::read_to_string(&mo).unwrap();
    assert_eq!(text.lines().count(), tr.log.len() + 1);
    assert!(text.lines().nth(1).unwrap().ends_with(",jogging,1,1"));
}

/// White noise and capture noise have the configured standard deviations.
#[test]
fn sensor_and_capture_noise_statistics() {
    let opts = SimOptions {
        sensor: SensorModel {
            accel_bias_walk: 0.0,
            gyro_bias_walk: 0.0,
            ..SensorModel::default()
        },
        mocap: Some(MocapModel::default()),
    };
    let plan = PathPlan::new(Vector3::zeros())
        .pause(40.0)
        .to(Vector3::new(1.2, 0.0, 0.0), MotionType::Walking);
    let tr = simulate(&plan, &Subject::average(1), &opts, 11).unwrap();
    // Consecutive still samples: the difference has std sqrt(2) sigma.
    let (mut da, mut dw, mut n) = (0.0, 0.0, 0usize);
    for i in 1..tr.log.len() {
        if tr.stance[i] && tr.stance[i - 1] {
            da += (tr.log.accel()[i] - tr.log.accel()[i - 1]).norm_squared();
            dw += (tr.log.gyro()[i] - tr.log.gyro()[i - 1]).norm_squared();
            n += 1;
        }
    }
    let sa = (da / (6.0 * n as f64)).sqrt();
    let sw = (dw / (6.0 * n as f64)).sqrt();
    let m = SensorModel::default();
    assert!((sa / m.sigma_a - 1.0).abs() < 0.05, "sigma_a {sa}");
    assert!((sw / m.sigma_w - 1.0).abs() < 0.05, "sigma_w {sw}");
    // Capture noise (interpolation between two frames shrinks it by 0.5..1).
    let e: Vec<f64> = tr
        .log
        .truth()
        .unwrap()
        .iter()
        .zip(&tr.truth.states)
        .zip(&tr.stance)
        .filter(|(_, s)| **s)
        .map(|((p, s), _)| (p - s.p).x)
        .collect();
    let std = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    let c = MocapModel::default().noise_std_m;
    assert!(std > 0.5 * c && std < 1.05 * c, "capture noise {std}");
}

#[test]
fn saturation_mounting_and_rate() {
    let plan = l_path(MotionType::Sprinting);
    let s = Subject::seeded(3, 3);
    let base = simulate(&plan, &s, &ideal(125.0), 4).unwrap();
    let sat = SimOptions {
        sensor: SensorModel {
            accel_range: 20.0,
            gyro_range: 3.0,
            ..SensorModel::ideal(125.0)
        },
        mocap: None,
    };
    let clipped = simulate(&plan, &s, &sat, 4).unwrap();
    let amax = clipped
        .log
        .accel()
        .iter()
        .map(|a| a.amax())
        .fold(0.0, f64::max);
    let wmax = clipped
        .log
        .gyro()
        .iter()
        .map(|a| a.amax())
        .fold(0.0, f64::max);
    assert_eq!(amax, 20.0);
    assert_eq!(wmax, 3.0);
    // Mounting: readings rotate by the inverse mounting; truth attitude includes it.
    let m = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.2, -0.7);
    let mounted = SimOptions {
        sensor: SensorModel {
            mounting: m,
            ..SensorModel::ideal(125.0)
        },
        mocap: None,
    };
    let rot = simulate(&plan, &s, &mounted, 4).unwrap();
    for i in (0..base.log.len()).step_by(37) {
        let a = m.inverse_transform_vector(&base.log.accel()[i]);
        let w = m.inverse_transform_vector(&base.log.gyro()[i]);
        assert!((rot.log.accel()[i] - a).norm() < 1e-9);
        assert!((rot.log.gyro()[i] - w).norm() < 1e-9);
        assert!(
            rot.truth.states[i]
                .q
                .angle_to(&(base.truth.states[i].q * m))
                < 1e-9
        );
    }
    assert!((base.log.rate_hz() - 125.0).abs() < 1e-6);
    let jittered = simulate(&plan, &s, &SimOptions::default(), 4).unwrap();
    let dts: Vec<f64> = jittered.log.t().windows(2).map(|w| w[1] - w[0]).collect();
    assert!(dts.iter().any(|d| (d - 0.008).abs() > 1e-6));
    assert!(dts.iter().all(|d| (d - 0.008).abs() < 0.8 * 0.008));
}

/// The gait seen in the simulated truth matches the parameters that made it.
#[test]
fn gait_statistics_follow_parameters() {
    for motion in [
        MotionType::Walking,
        MotionType::Running,
        MotionType::CrouchWalking,
    ] {
        let s = Subject::seeded(4, 8);
        let g = s.gait(motion).unwrap();
        let tr = mocap_session(&s, motion, 1)
            .simulate(&ideal(200.0))
            .unwrap();
        let st = GaitStats::of(&tr.log).unwrap();
        assert!(
            (st.cadence_spm / g.cadence_spm - 1.0).abs() < 0.05,
            "{motion}: cadence {} vs {}",
            st.cadence_spm,
            g.cadence_spm
        );
        // Mean speed along the circle: 10 laps over the moving time.
        let moving = tr.log.duration_s() - 2.0 * 3.0;
        let speed = 10.0 * std::f64::consts::TAU * CIRCLE_RADIUS_M / moving;
        assert!(
            (speed / g.speed_mps() - 1.0).abs() < 0.06,
            "{motion}: speed {speed} vs {}",
            g.speed_mps()
        );
    }
    // Ladder: the foot climbs the ladder's height.
    let tr = mocap_session(&Subject::average(1), MotionType::LadderClimbing, 1)
        .simulate(&ideal(125.0))
        .unwrap();
    let top = tr.truth.states.iter().map(|s| s.p.z).fold(0.0, f64::max);
    assert!(
        top > LADDER_HEIGHT_M && top < LADDER_HEIGHT_M + 0.3,
        "top {top}"
    );
    assert!(tr.motion.iter().all(|m| *m == MotionType::LadderClimbing));
}

#[test]
fn classifier_session_has_six_labelled_motions() {
    let s = classifier_session(&Subject::seeded(1, 1), 1);
    let names: Vec<&str> = s.iter().map(|t| t.motion.name()).collect();
    assert_eq!(
        names,
        [
            "walking",
            "jogging",
            "running",
            "sprinting",
            "crouch_walking",
            "ladder_climbing"
        ]
    );
    for (i, m) in MotionType::GAITS.iter().enumerate() {
        assert_eq!(m.label(), i);
        assert_eq!(m.name().parse::<MotionType>().unwrap(), *m);
    }
    assert_eq!("Run".parse::<MotionType>().unwrap(), MotionType::Running);
    assert_eq!(
        "hop".parse::<MotionType>().unwrap_err().to_string(),
        "unknown motion type 'hop': expected walking, jogging, running, sprinting, crouch_walking or ladder_climbing"
    );
}

#[test]
fn bad_inputs_give_named_errors() {
    let s = Subject::average(1);
    let e = simulate(
        &PathPlan::new(Vector3::zeros()),
        &s,
        &SimOptions::default(),
        1,
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "the path plan has no legs");
    let o = SimOptions {
        sensor: SensorModel {
            sample_rate_hz: 0.0,
            ..SensorModel::default()
        },
        mocap: None,
    };
    let e = simulate(&l_path(MotionType::Walking), &s, &o, 1).unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter sample_rate_hz = 0 is out of range"
    );
    let p = PathPlan::new(Vector3::zeros())
        .to(Vector3::new(1.0, 0.0, 0.0), MotionType::Walking)
        .to(Vector3::new(1.0, 0.0, 0.0), MotionType::Walking);
    let e = simulate(&p, &s, &SimOptions::default(), 1).unwrap_err();
    assert_eq!(e.to_string(), "path plan: leg 1 has zero length");
    let p = PathPlan::new(Vector3::new(f64::NAN, 0.0, 0.0))
        .to(Vector3::new(1.0, 0.0, 0.0), MotionType::Walking);
    let e = simulate(&p, &s, &SimOptions::default(), 1).unwrap_err();
    assert!(e
        .to_string()
        .starts_with("path plan: point 0 is not finite"));
    let mut bad = Subject::average(1);
    bad.stance_offset = 0.5;
    let e = simulate(
        &l_path(MotionType::Walking),
        &bad,
        &SimOptions::default(),
        1,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter stance_fraction = 1.04 is out of range"
    );
    let o = SimOptions {
        mocap: Some(MocapModel {
            dropout_prob: 1.0,
            ..MocapModel::default()
        }),
        ..SimOptions::default()
    };
    let e = simulate(&l_path(MotionType::Walking), &s, &o, 1).unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter mocap.dropout_prob = 1 is out of range"
    );
}

#[test]
fn run_walk_is_a_trial_kind_not_a_gait() {
    let s = Subject::average(1);
    let e = s.gait(MotionType::RunWalk).unwrap_err();
    assert_eq!(e, SimError::NotAGait(MotionType::RunWalk));
    assert_eq!(
        e.to_string(),
        "motion 'run_walk' is not a gait: a simulated leg needs walking, jogging, running, sprinting, crouch_walking or ladder_climbing"
    );
    assert!(default_gait(MotionType::RunWalk).is_none());
    let e = vicon_session(&s, MotionType::RunWalk, 1)
        .simulate(&ideal(200.0))
        .unwrap_err();
    assert_eq!(e, SimError::NotAGait(MotionType::RunWalk));
}
