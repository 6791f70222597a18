//! The RTS smoother against the forward filter on simulated walks, per sensor model
//! (docs/results/smoother.md, "Simulated walk"): an L-shaped 15 m walk, true stance
//! flags, 24 seeds; RMS over all samples and seeds of the position error (both tracks
//! from their first sample) in swing and in stance, of the velocity, tilt and yaw.
//! Sensor models: `ideal-preset` (perfect sensor at 200 Hz, the footmark preset's noise
//! figures), `ideal-800` (perfect sensor at 800 Hz), `white-matched` (white noise only,
//! the filter's noise set to it), `white-preset`, `realistic` (the vicon-like sensor).
//!
//! `cargo run --release -p footmark-ins --example smoother_sim`

use footmark_ins::ekf::{run, smooth, EkfConfig, SmootherOptions};
use footmark_sim::*;
use nalgebra::Vector3;

fn main() {
    for mode in [
        "ideal-preset",
        "ideal-800",
        "white-matched",
        "white-preset",
        "realistic",
    ] {
        let mut acc = [0.0f64; 10];
        let mut cnt = [0usize; 2];
        for seed in 1..=24u64 {
            let w = MotionType::Walking;
            let plan = PathPlan::new(Vector3::zeros())
                .pause(3.0)
                .to(Vector3::new(10.0, 0.0, 0.0), w)
                .to(Vector3::new(10.0, 5.0, 0.0), w)
                .pause(1.0);
            let mut opts = SimOptions {
                mocap: None,
                ..vicon_options()
            };
            if mode.starts_with("ideal") {
                let rate = match mode {
                    "ideal-400" => 400.0,
                    "ideal-800" => 800.0,
                    _ => 200.0,
                };
                opts.sensor = SensorModel {
                    gravity_mps2: opts.sensor.gravity_mps2,
                    ..SensorModel::ideal(rate)
                };
            }
            if mode.starts_with("white") {
                let s = opts.sensor;
                opts.sensor = SensorModel {
                    sigma_a: s.sigma_a,
                    sigma_w: s.sigma_w,
                    gravity_mps2: s.gravity_mps2,
                    ..SensorModel::ideal(200.0)
                };
            }
            let tr = simulate(&plan, &Subject::seeded(1, 1), &opts, seed).unwrap();
            let truth = &tr.truth.states;
            let mut cfg = EkfConfig {
                gravity: opts.sensor.gravity_mps2,
                gyro_lag: 0.0,
                ..EkfConfig::footmark()
            };
            if mode.ends_with("matched") {
                cfg.sigma_acc = opts.sensor.sigma_a;
                cfg.sigma_gyro = opts.sensor.sigma_w;
            }
            let fwd = run(&tr.log, &tr.stance, &cfg).unwrap();
            let sm = smooth(&tr.log, &tr.stance, &cfg, &SmootherOptions::default()).unwrap();
            for k in 0..truth.len() {
                let t = &truth[k];
                let ef = fwd.states[k];
                let es = sm.trajectory.states[k];
                let dp = |e: &footmark_ins::NavState| (e.p - t.p + truth[0].p).norm_squared();
                let dv = |e: &footmark_ins::NavState| (e.v - t.v).norm_squared();
                let da = |e: &footmark_ins::NavState| {
                    let d = (e.q * t.q.inverse()).scaled_axis();
                    (d.xy().norm_squared(), d.z * d.z)
                };
                let i = tr.stance[k] as usize;
                cnt[i] += 1;
                acc[i] += dp(&ef);
                acc[2 + i] += dp(&es);
                acc[4] += dv(&ef);
                acc[5] += dv(&es);
                acc[6] += da(&ef).0;
                acc[7] += da(&es).0;
                acc[8] += da(&ef).1;
                acc[9] += da(&es).1;
            }
        }
        let n = (cnt[0] + cnt[1]) as f64;
        eprintln!("{mode}: pos rms swing fwd {:.4} sm {:.4} | stance fwd {:.4} sm {:.4} | vel fwd {:.4} sm {:.4} | tilt fwd {:.5} sm {:.5} | yaw fwd {:.5} sm {:.5}",
            (acc[0] / cnt[0] as f64).sqrt(), (acc[2] / cnt[0] as f64).sqrt(), (acc[1] / cnt[1] as f64).sqrt(), (acc[3] / cnt[1] as f64).sqrt(),
            (acc[4] / n).sqrt(), (acc[5] / n).sqrt(), (acc[6] / n).sqrt(), (acc[7] / n).sqrt(), (acc[8] / n).sqrt(), (acc[9] / n).sqrt());
    }
}
