#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! RTS smoother and ZARU facts: on a simulated walk with perfect zero-velocity flags the
//! smoothed velocity, tilt and height drift between stances are closer to the truth than
//! the forward ones at every seed, the unobserved yaw and plain position error about the
//! same; the last smoothed state is the forward last state (the RTS boundary
//! condition); a run without any update is left unchanged; the streaming forward filter
//! stays bit-identical to the batch run; block and dense covariance smooth alike; the
//! smoothed covariance is no larger than the forward one; ZARU observes the yaw gyro
//! bias that ZUPTs cannot.

use footmark_ins::ekf::smoother::{memory_bytes, run_chunked_with, run_with};
use footmark_ins::ekf::{
    run, smooth, BiasConfig, CovarianceMath, Ekf, EkfConfig, InsError, LevelConfig, Smoother,
    SmootherOptions, ZaruConfig,
};
use footmark_ins::{ImuLog, NavState};
use footmark_io::read_pyshoe_mat;
use footmark_sim::*;
use footmark_testdata::shared_dir;
use nalgebra::Vector3;

fn trial() -> footmark_io::PyshoeTrial {
    let p = shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    read_pyshoe_mat(&p).unwrap_or_else(|e| panic!("{}: {e} (set FOOTMARK_SHARED)", p.display()))
}

fn biased(cfg: EkfConfig) -> EkfConfig {
    EkfConfig {
        biases: Some(BiasConfig {
            accel_walk: 1e-4,
            gyro_walk: 1e-5,
            accel_init_std: 0.01,
            gyro_init_std: 1e-3,
        }),
        ..cfg
    }
}

/// A simulated 20 x 10 m rectangle walked with the realistic 200 Hz sensor of the vicon
/// data (noise, biases), its true stance flags and true positions.
fn simulated_walk(seed: u64) -> (ImuLog, Vec<bool>, Vec<Vector3<f64>>, f64, Vec<NavState>) {
    let w = MotionType::Walking;
    let plan = PathPlan::new(Vector3::zeros())
        .pause(3.0)
        .to(Vector3::new(20.0, 0.0, 0.0), w)
        .to(Vector3::new(20.0, 10.0, 0.0), w)
        .to(Vector3::new(0.0, 10.0, 0.0), w)
        .to(Vector3::new(0.0, 0.0, 0.0), w)
        .pause(2.0);
    let opts = SimOptions {
        mocap: None,
        ..vicon_options()
    };
    let tr = simulate(&plan, &Subject::seeded(1, 1), &opts, seed).unwrap();
    let truth = tr.truth.states.iter().map(|s| s.p).collect();
    (
        tr.log,
        tr.stance,
        truth,
        opts.sensor.gravity_mps2,
        tr.truth.states,
    )
}

/// Mean 3D position error \[m\] and mean absolute height error \[m\] against the truth, both
/// tracks taken relative to their first sample.
fn errors(est: &[NavState], truth: &[Vector3<f64>]) -> (f64, f64) {
    let (p0, t0) = (est[0].p, truth[0]);
    let n = est.len() as f64;
    let e: Vec<Vector3<f64>> = est
        .iter()
        .zip(truth)
        .map(|(e, t)| (e.p - p0) - (t - t0))
        .collect();
    (
        e.iter().map(|d| d.norm()).sum::<f64>() / n,
        e.iter().map(|d| d.z.abs()).sum::<f64>() / n,
    )
}

/// Mean 3D and height error \[m\] of each sample relative to the error at the last
/// zero-velocity sample before it (the drift between stances).
fn swing_drift(est: &[NavState], truth: &[Vector3<f64>], zv: &[bool]) -> (f64, f64) {
    let mut anchor = est[0].p - truth[0];
    let (mut s3, mut sz) = (0.0, 0.0);
    for k in 0..est.len() {
        let e = est[k].p - truth[k];
        if zv[k] {
            anchor = e;
        }
        let d = e - anchor;
        s3 += d.norm();
        sz += d.z.abs();
    }
    let n = est.len() as f64;
    (s3 / n, sz / n)
}

/// Mean velocity error \[m/s\], tilt (roll/pitch) error \[rad\] and yaw error \[rad\] against
/// the true states.
fn state_errors(est: &[NavState], truth: &[NavState]) -> (f64, f64, f64) {
    let n = est.len() as f64;
    let (mut v, mut tilt, mut yaw) = (0.0, 0.0, 0.0);
    for (e, t) in est.iter().zip(truth) {
        v += (e.v - t.v).norm();
        let d = (e.q * t.q.inverse()).scaled_axis();
        tilt += d.xy().norm();
        yaw += d.z.abs();
    }
    (v / n, tilt / n, yaw / n)
}

/// On the simulated walk with true stance flags, what the zero-velocity updates observe
/// is better smoothed than forward at every seed: the velocity and the tilt (roll,
/// pitch) by at least 10 % (velocity 16-62 %, tilt 13-61 %), and the height drift between
/// stances; the 3D drift between stances on the sum over the seeds (not at every seed:
/// seed 6 is 0.022 m smoothed against 0.018 m forward). What nothing observes is left
/// about as it was: the yaw error is the forward one within 10 % (either sign,
/// 0.8-7.5 %), and the plain position error (both tracks from their first sample) within
/// 5 % (0.6-3.3 %), which the stance-to-stance random walk of position and heading
/// dominates; it is not smaller at every seed, and it is not expected to be: the
/// smoother lowers the expected squared error by the squared size of its own correction,
/// which is small against that unobservable walk. A second, deterministic part of that error comes from integrating
/// the simulated gait at 200 Hz (a perfect sensor leaves 5 mm RMS over 15 m, 0.1 mm at
/// 800 Hz): the filter models it as white acceleration noise, which it is not
/// (docs/results/smoother.md, "Simulated walk").
#[test]
fn smoothed_walk_is_closer_to_the_truth_than_the_forward_walk() {
    let (mut drift_f, mut drift_s) = (0.0, 0.0);
    for seed in 1..=6 {
        let (log, stance, truth, g, states) = simulated_walk(seed);
        // the simulator samples instantaneously: no gyroscope lag
        let cfg = EkfConfig {
            gravity: g,
            gyro_lag: 0.0,
            ..EkfConfig::footmark()
        };
        let fwd = run(&log, &stance, &cfg).unwrap();
        let sm = smooth(&log, &stance, &cfg, &SmootherOptions::default()).unwrap();
        let (f3, fz) = errors(&fwd.states, &truth);
        let (s3, sz) = errors(&sm.trajectory.states, &truth);
        let (fd3, fdz) = swing_drift(&fwd.states, &truth, &stance);
        let (sd3, sdz) = swing_drift(&sm.trajectory.states, &truth, &stance);
        let (fv, ft, fy) = state_errors(&fwd.states, &states);
        let (sv, st, sy) = state_errors(&sm.trajectory.states, &states);
        eprintln!(
            "seed {seed}: velocity {fv:.4} -> {sv:.4} m/s, tilt {ft:.5} -> {st:.5} rad, yaw {fy:.5} -> {sy:.5} rad; drift between stances {fd3:.4} -> {sd3:.4} m (height {fdz:.4} -> {sdz:.4}); plain error {f3:.4} -> {s3:.4} m (height {fz:.4} -> {sz:.4})"
        );
        assert!(sv < 0.9 * fv, "seed {seed}: velocity {sv} vs {fv} m/s");
        assert!(st < 0.9 * ft, "seed {seed}: tilt {st} vs {ft} rad");
        assert!(sdz < fdz, "seed {seed}: height drift {sdz} vs {fdz} m");
        assert!(
            (sy - fy).abs() < 0.1 * fy,
            "seed {seed}: yaw {sy} vs {fy} rad"
        );
        assert!(
            (s3 - f3).abs() < 0.05 * f3,
            "seed {seed}: plain {s3} vs {f3} m"
        );
        drift_f += fd3;
        drift_s += sd3;
    }
    assert!(
        drift_s < 0.95 * drift_f,
        "drift {drift_s} m vs forward {drift_f} m (sums)"
    );
}

#[test]
fn smoothed_final_state_is_the_forward_final_state() {
    let t = trial();
    let zv = &t.zv["zv_shoe_opt"];
    for cfg in [
        EkfConfig::footmark(),
        EkfConfig::pyshoe(),
        biased(EkfConfig::footmark()),
        EkfConfig {
            zaru: Some(ZaruConfig { sigma: 0.05 }),
            ..biased(EkfConfig::footmark())
        },
        EkfConfig {
            level: Some(LevelConfig { sigma: 0.01 }),
            ..EkfConfig::footmark()
        },
        EkfConfig {
            level: Some(LevelConfig { sigma: 0.01 }),
            zaru: Some(ZaruConfig { sigma: 0.05 }),
            ..biased(EkfConfig::footmark())
        },
    ] {
        let fwd = run(&t.log, zv, &cfg).unwrap();
        let sm = smooth(&t.log, zv, &cfg, &SmootherOptions { covariance: true }).unwrap();
        assert_eq!(sm.trajectory.states.last(), fwd.states.last());
        assert_eq!(sm.trajectory.t, fwd.t);
        // the smoother did change the states before the end
        let moved = sm
            .trajectory
            .states
            .iter()
            .zip(&fwd.states)
            .filter(|(a, b)| a.p != b.p)
            .count();
        assert!(moved > t.log.len() / 2, "{moved} states moved");
        // last covariance = forward last covariance; smoothed variances never larger
        let covs = sm.covariance.unwrap();
        assert_eq!(covs.len(), t.log.len());
        let mut ekf = Ekf::new(cfg, fwd.states[0]);
        ekf.set_initial_sample(t.log.accel()[0], t.log.gyro()[0]);
        let dt = cfg.dt.periods(&t.log);
        let mut worst_ratio = 0.0f64;
        for k in 1..t.log.len() {
            ekf.push(dt(k), t.log.accel()[k], t.log.gyro()[k], zv[k])
                .unwrap();
            let (pf, ps) = (ekf.covariance(), &covs[k]);
            for i in 0..pf.nrows() {
                worst_ratio = worst_ratio.max(ps[(i, i)] / pf[(i, i)]);
            }
        }
        assert_eq!(covs.last().unwrap(), &ekf.covariance());
        assert!(
            worst_ratio <= 1.0 + 1e-9,
            "smoothed/forward variance {worst_ratio}"
        );
    }
}

#[test]
fn smoothing_without_updates_leaves_the_forward_estimate_unchanged() {
    let t = trial();
    let none = vec![false; t.log.len()];
    for cfg in [EkfConfig::footmark(), biased(EkfConfig::footmark())] {
        let fwd = run(&t.log, &none, &cfg).unwrap();
        let sm = smooth(&t.log, &none, &cfg, &SmootherOptions::default()).unwrap();
        assert_eq!(sm.trajectory, fwd);
    }
}

#[test]
fn streaming_forward_output_is_bit_identical_to_batch() {
    let t = trial();
    let zv = &t.zv["zv_shoe_opt"];
    for cfg in [
        EkfConfig::footmark(),
        EkfConfig {
            zaru: Some(ZaruConfig { sigma: 0.05 }),
            ..biased(EkfConfig::footmark())
        },
        EkfConfig {
            level: Some(LevelConfig { sigma: 0.01 }),
            ..EkfConfig::footmark()
        },
    ] {
        let batch = run(&t.log, zv, &cfg).unwrap();
        let mut ekf = Ekf::new(cfg, batch.states[0]);
        ekf.set_initial_sample(t.log.accel()[0], t.log.gyro()[0]);
        let mut streamed = vec![ekf.state()];
        for k in 1..t.log.len() {
            let dt = t.log.t()[k] - t.log.t()[k - 1];
            ekf.push(dt, t.log.accel()[k], t.log.gyro()[k], zv[k])
                .unwrap();
            streamed.push(ekf.state());
        }
        assert_eq!(streamed, batch.states);
        assert_eq!(run_with(&t.log, zv, &cfg, Smoother::None).unwrap(), batch);
        let mut chunks = vec![];
        run_chunked_with(&t.log, zv, &cfg, Smoother::None, 999, |c| {
            chunks.extend(c);
            Ok::<(), InsError>(())
        })
        .unwrap();
        assert_eq!(chunks, batch.states);
        // the smoother's chunks are its batch states
        let sm = smooth(&t.log, zv, &cfg, &SmootherOptions::default()).unwrap();
        let mut chunks = vec![];
        run_chunked_with(&t.log, zv, &cfg, Smoother::Rts, 999, |c| {
            chunks.extend(c);
            Ok::<(), InsError>(())
        })
        .unwrap();
        assert_eq!(chunks, sm.trajectory.states);
    }
}

#[test]
fn block_and_dense_covariance_smooth_alike() {
    let t = trial();
    let zv = &t.zv["zv_shoe_opt"];
    let block = EkfConfig {
        level: Some(LevelConfig { sigma: 0.01 }),
        ..EkfConfig::footmark()
    };
    let dense = EkfConfig {
        covariance: CovarianceMath::Dense,
        ..block
    };
    let a = smooth(&t.log, zv, &block, &SmootherOptions::default()).unwrap();
    let b = smooth(&t.log, zv, &dense, &SmootherOptions::default()).unwrap();
    let worst = a
        .trajectory
        .states
        .iter()
        .zip(&b.trajectory.states)
        .map(|(x, y)| (x.p - y.p).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst} m");
}

/// At rest with a constant gyroscope bias: ZUPTs observe the roll and pitch components
/// (through the attitude), never the yaw one; ZARU observes all three.
#[test]
fn zaru_observes_the_yaw_gyro_bias() {
    let n = 200 * 30;
    let bias = Vector3::new(0.002, -0.003, 0.004);
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.005).collect();
    let f = Vector3::new(0.0, 0.0, 9.8029);
    let log = ImuLog::new(t, vec![f; n], vec![bias; n], None).unwrap();
    let zv = vec![true; n];
    let cfg = biased(EkfConfig::footmark());
    let zaru = EkfConfig {
        zaru: Some(ZaruConfig { sigma: 0.01 }),
        ..cfg
    };
    let without = smooth(&log, &zv, &cfg, &SmootherOptions::default()).unwrap();
    let with = smooth(&log, &zv, &zaru, &SmootherOptions::default()).unwrap();
    let bw = without.biases.unwrap()[0].1;
    let bz = with.biases.unwrap()[0].1;
    assert!(bw.z.abs() < 1e-6, "yaw bias without ZARU {}", bw.z);
    assert!((bz - bias).norm() < 1e-4, "ZARU bias {bz} vs {bias}");
    // smoothed from the first sample on: the forward filter needs time to converge
    let fwd = run(&log, &zv, &zaru).unwrap();
    assert_eq!(fwd.states.last(), with.trajectory.states.last());
}

#[test]
fn zaru_needs_bias_states() {
    let t = trial();
    let cfg = EkfConfig {
        zaru: Some(ZaruConfig { sigma: 0.05 }),
        ..EkfConfig::footmark()
    };
    let zv = &t.zv["zv_shoe_opt"];
    assert_eq!(run(&t.log, zv, &cfg), Err(InsError::ZaruNeedsBiases));
    assert_eq!(
        smooth(&t.log, zv, &cfg, &SmootherOptions::default()).map(|_| ()),
        Err(InsError::ZaruNeedsBiases)
    );
    let bad = EkfConfig {
        zaru: Some(ZaruConfig { sigma: -1.0 }),
        ..biased(EkfConfig::footmark())
    };
    assert!(matches!(
        bad.validate(),
        Err(InsError::BadParameter {
            name: "zaru sigma",
            ..
        })
    ));
}

#[test]
fn smoother_names_parse_strictly() {
    let s: Smoother = serde_json::from_str("\"rts\"").unwrap();
    assert_eq!(s, Smoother::Rts);
    assert!(serde_json::from_str::<Smoother>("\"rtss\"").is_err());
    assert!(serde_json::from_str::<ZaruConfig>("{\"sigma\": 0.1, \"x\": 1}").is_err());
}

/// Ten hours at 200 Hz fit this machine's 24 GiB: the 9-state smoother needs about 5 GB,
/// the 15-state one with ZARU about 12 GB (half of the samples in stance).
#[test]
fn ten_hours_fit_in_24_gib() {
    let n = 10 * 3600 * 200;
    let gib = (1u64 << 30) as f64;
    let nine = memory_bytes(
        n,
        n / 2,
        &EkfConfig::footmark(),
        &SmootherOptions::default(),
    );
    let zaru = EkfConfig {
        zaru: Some(ZaruConfig { sigma: 0.05 }),
        ..biased(EkfConfig::footmark())
    };
    let fifteen = memory_bytes(n, n / 2, &zaru, &SmootherOptions::default());
    eprintln!(
        "10 h: {:.2} GiB (9 states), {:.2} GiB (15 states + ZARU)",
        nine as f64 / gib,
        fifteen as f64 / gib
    );
    assert!((nine as f64) < 6.0 * gib && (fifteen as f64) < 16.0 * gib);
    // linear in the samples
    let half = memory_bytes(
        n / 2,
        n / 4,
        &EkfConfig::footmark(),
        &SmootherOptions::default(),
    );
    assert_eq!(2 * half, nine);
}

/// A foot at rest for 60 s, white sensor noise as the filter assumes it, zero-velocity
/// flags only 0.3 s of every 1.2 s: between the flags the forward filter drifts, the
/// smoother pulls the drift back from the next stance.
#[test]
fn smoothed_rest_with_flag_gaps_is_closer_to_the_truth() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};
    let n = 200 * 60;
    let (sa, sw) = (0.03, 0.0085);
    let cfg = EkfConfig {
        sigma_acc: sa,
        sigma_gyro: sw,
        gyro_lag: 0.0,
        ..EkfConfig::footmark()
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let (na, nw) = (Normal::new(0.0, sa).unwrap(), Normal::new(0.0, sw).unwrap());
    let mut v3 =
        |d: &Normal<f64>| Vector3::new(d.sample(&mut rng), d.sample(&mut rng), d.sample(&mut rng));
    let f = Vector3::new(0.0, 0.0, 9.8029);
    let accel: Vec<_> = (0..n).map(|_| f + v3(&na)).collect();
    let gyro: Vec<_> = (0..n).map(|_| v3(&nw)).collect();
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.005).collect();
    let log = ImuLog::new(t, accel, gyro, None).unwrap();
    let zv: Vec<bool> = (0..n).map(|k| k % 240 < 60).collect();
    let truth = vec![Vector3::zeros(); n];
    let fwd = run(&log, &zv, &cfg).unwrap();
    let sm = smooth(&log, &zv, &cfg, &SmootherOptions::default()).unwrap();
    let (f3, fz) = errors(&fwd.states, &truth);
    let (s3, sz) = errors(&sm.trajectory.states, &truth);
    eprintln!("rest: forward {f3:.5} m (height {fz:.5}), smoothed {s3:.5} m (height {sz:.5})");
    assert!(s3 < f3 && sz < fz);
}

/// A foot at rest whose accelerometer reads 0.05 m/s^2 too much upwards, flags only 0.3 s
/// of every 1.2 s: with ZUPTs alone the height drifts between the flags and steps up at
/// every stance; the level-floor update holds the stances at the initial height.
#[test]
fn level_floor_holds_the_stance_height() {
    let n = 200 * 30;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.005).collect();
    let f = Vector3::new(0.0, 0.0, 9.8029 + 0.05);
    let log = ImuLog::new(t, vec![f; n], vec![Vector3::zeros(); n], None).unwrap();
    let zv: Vec<bool> = (0..n).map(|k| k % 240 < 60).collect();
    let plain = EkfConfig {
        alignment: footmark_ins::ekf::Alignment::FirstSamples(20),
        ..EkfConfig::footmark()
    };
    let level = EkfConfig {
        level: Some(LevelConfig { sigma: 0.001 }),
        ..plain
    };
    let worst_stance = |s: &[NavState]| {
        s.iter()
            .zip(&zv)
            .filter(|(_, &z)| z)
            .map(|(s, _)| s.p.z.abs())
            .fold(0.0, f64::max)
    };
    let a = run(&log, &zv, &plain).unwrap();
    let b = run(&log, &zv, &level).unwrap();
    let c = smooth(&log, &zv, &level, &SmootherOptions::default()).unwrap();
    let (wa, wb, wc) = (
        worst_stance(&a.states),
        worst_stance(&b.states),
        worst_stance(&c.trajectory.states),
    );
    eprintln!("stance height: zupt only {wa:.4} m, level {wb:.4} m, level smoothed {wc:.4} m");
    assert!(wa > 0.004, "{wa}");
    assert!(wb < wa / 20.0 && wc < wa / 20.0, "{wb} {wc}");
    let bad = EkfConfig {
        level: Some(LevelConfig { sigma: 0.0 }),
        ..plain
    };
    assert!(matches!(
        bad.validate(),
        Err(InsError::BadParameter {
            name: "level sigma",
            ..
        })
    ));
}
