//! The automatic threshold ([`footmark_ins::adaptive::AutoThreshold::default`]) on simulated
//! sensors of known truth: a walk and a run (`sim::vicon_session`, 1.2 m loop, standing 3 s
//! at both ends) at 100, 125, 200 and 400 Hz, with white noise from a tactical-grade IMU to
//! a noisy consumer MEMS part. The detector is `footmark ins`'s default (the paper's
//! sliding SHOE with its fixed noise figures, whatever the sensor), the EKF its default
//! preset. Compared with the oracle: the best fixed gamma of a 1e2 .. 1e10 log grid (4
//! points per decade) chosen with the trial's own truth. Error: pyshoe's 2D ARMSE after
//! pyshoe's alignment, against the exact simulated positions.
//!
//! `cargo run --release -p footmark-ins --example sim_thresholds`

use footmark_ins::adaptive::AutoThreshold;
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::eval::{armse, pyshoe_align, Dims};
use footmark_sim::{vicon_session, MotionType, SensorModel, SimOptions, Subject};
use rayon::prelude::*;

/// (name, sigma_a \[m/s^2\], sigma_w \[rad/s\], accel bias \[m/s^2\], gyro bias \[rad/s\]).
const GRADES: [(&str, f64, f64, f64, f64); 4] = [
    ("tactical", 0.001, 0.0001, 0.002, 0.0002),
    ("industrial", 0.005, 0.0005, 0.01, 0.001),
    ("consumer", 0.01, 0.00174, 0.05, 0.0035),
    ("consumer-noisy", 0.03, 0.0085, 0.05, 0.0035),
];

fn err(log: &footmark_ins::ImuLog, truth: &[nalgebra::Vector3<f64>], zv: &[bool]) -> f64 {
    // SIM_SMOOTHER=rts: the RTS smoother over the filter (`footmark ins`'s offline default)
    let smoother = if std::env::var("SIM_SMOOTHER").is_ok_and(|v| v == "rts") {
        ekf::Smoother::Rts
    } else {
        ekf::Smoother::None
    };
    let traj = ekf::smoother::run_with(log, zv, &EkfConfig::footmark(), smoother).unwrap();
    let a = pyshoe_align(&traj.positions(), truth).unwrap();
    armse(&a.estimate, &a.truth, Dims::Two).unwrap()
}

fn main() {
    let det = Detector::paper();
    let mut auto = AutoThreshold::default();
    if let Some(f) = std::env::var("AUTO_F").ok().and_then(|s| s.parse().ok()) {
        auto.fraction = f;
    }
    if let Some(w) = std::env::var("AUTO_W").ok().and_then(|s| s.parse().ok()) {
        auto.window_s = w;
    }
    // AUTO_GENTLE=off: the plain floor-to-ceiling rule (no gentle-motion cap)
    if std::env::var("AUTO_GENTLE").is_ok_and(|v| v == "off") {
        auto.gentle = None;
    }
    let mut cases = Vec::new();
    for rate in [100.0, 125.0, 200.0, 400.0] {
        for g in GRADES {
            for m in [MotionType::Walking, MotionType::Running] {
                cases.push((rate, g, m));
            }
        }
    }
    let rows: Vec<String> = cases
        .par_iter()
        .map(|&(rate, (name, sa, sw, ba, bw), m)| {
            let opts = SimOptions {
                sensor: SensorModel {
                    sample_rate_hz: rate,
                    sigma_a: sa,
                    sigma_w: sw,
                    accel_bias: ba,
                    gyro_bias: bw,
                    ..SensorModel::default()
                },
                mocap: None,
            };
            let trial = vicon_session(&Subject::average(1), m, 7)
                .simulate(&opts)
                .unwrap();
            let truth = trial.truth.positions();
            let stat = det.statistic(&trial.log).unwrap();
            let g = auto.thresholds(&stat, trial.log.rate_hz()).unwrap();
            let zv = decide(&stat, &Threshold::PerSample(g)).unwrap();
            let share = zv.iter().filter(|&&z| z).count() as f64 / zv.len() as f64;
            let e_auto = err(&trial.log, &truth, &zv);
            let (mut best, mut best_g) = (f64::INFINITY, 0.0);
            for i in 0..=32 {
                let gamma = 10f64.powf(2.0 + i as f64 / 4.0);
                let zv = decide(&stat, &Threshold::Fixed(gamma)).unwrap();
                let e = err(&trial.log, &truth, &zv);
                if e < best {
                    best = e;
                    best_g = gamma;
                }
            }
            let e_truth = err(&trial.log, &truth, &trial.stance);
            let true_share =
                trial.stance.iter().filter(|&&z| z).count() as f64 / trial.stance.len() as f64;
            format!(
                "| {rate} | {name} | {} | {e_auto:.4} | {best:.4} (1e{:.2}) | {:.2} | {e_truth:.4} | {:.0} % | {:.0} % |",
                m.name(),
                best_g.log10(),
                e_auto / best,
                100.0 * share,
                100.0 * true_share
            )
        })
        .collect();
    println!("| rate [Hz] | noise | motion | auto ARMSE 2D [m] | oracle fixed gamma [m] | auto / oracle | true-stance flags [m] | auto ZV share | true stance share |");
    println!("|---:|---|---|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        println!("{r}");
    }
}
