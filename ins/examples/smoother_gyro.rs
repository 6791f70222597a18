//! Heading levers for the RTS smoother on the pyshoe-vicon trials, scored per half
//! (docs/results/smoother.md): a gyroscope scale factor applied to every rate, and a
//! gyroscope bias removed before the filter, estimated without truth from the trial's
//! own zero-velocity samples (their median or mean rate). Stored `zv_shoe_opt` flags,
//! `EkfConfig::footmark()`, pyshoe's alignment and ARMSE; half A = odd positions of the
//! trials sorted by name (1-based), B = even.
//!
//! `cargo run --release -p footmark-ins --example smoother_gyro`

use footmark_ins::ekf::{smoother::run_with, EkfConfig, LevelConfig, Smoother};
use footmark_ins::eval::score;
use footmark_ins::io::{read_pyshoe_mat, PyshoeTrial};
use footmark_ins::shared::shared_dir;
use footmark_ins::ImuLog;
use nalgebra::Vector3;
use rayon::prelude::*;

#[derive(Clone, Copy, Debug)]
enum Bias {
    Off,
    StanceMedian,
    StanceMean,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn stance_bias(log: &ImuLog, zv: &[bool], how: Bias) -> Vector3<f64> {
    let w: Vec<Vector3<f64>> = log
        .gyro()
        .iter()
        .zip(zv)
        .filter(|(_, &z)| z)
        .map(|(w, _)| *w)
        .collect();
    match how {
        Bias::Off => Vector3::zeros(),
        Bias::StanceMean => w.iter().fold(Vector3::zeros(), |s, x| s + x) / w.len().max(1) as f64,
        Bias::StanceMedian => Vector3::from_fn(|i, _| median(w.iter().map(|x| x[i]).collect())),
    }
}

fn armse(t: &PyshoeTrial, scale: f64, bias: Bias, cfg: &EkfConfig) -> (f64, f64) {
    let zv = &t.zv["zv_shoe_opt"];
    let b = stance_bias(&t.log, zv, bias);
    let gyro = t.log.gyro().iter().map(|w| (w - b) * scale).collect();
    let log = ImuLog::new(
        t.log.t().to_vec(),
        t.log.accel().to_vec(),
        gyro,
        t.log.truth().map(|x| x.to_vec()),
    )
    .expect("log");
    let traj = run_with(&log, zv, cfg, Smoother::Rts).expect("smoother");
    let e = score(&traj.positions(), t.log.truth().expect("truth")).expect("score");
    (e.armse_2d, e.armse_3d)
}

fn main() {
    let dir = shared_dir().join("data/pyshoe-vicon");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    let trials: Vec<PyshoeTrial> = files
        .iter()
        .map(|f| read_pyshoe_mat(f).unwrap_or_else(|e| panic!("{}: {e}", f.display())))
        .collect();
    let scales: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let scales = if scales.is_empty() {
        vec![0.996, 0.998, 0.999, 1.0, 1.001, 1.002]
    } else {
        scales
    };
    for level in [None, Some(LevelConfig { sigma: 0.01 })] {
        let cfg = EkfConfig {
            level,
            ..EkfConfig::footmark()
        };
        for bias in [Bias::Off, Bias::StanceMedian, Bias::StanceMean] {
            for &s in &scales {
                let e: Vec<(f64, f64)> =
                    trials.par_iter().map(|t| armse(t, s, bias, &cfg)).collect();
                let half = |odd: bool| {
                    let v: Vec<_> = e
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| (i % 2 == 0) == odd)
                        .map(|(_, x)| *x)
                        .collect();
                    let n = v.len() as f64;
                    (
                        v.iter().map(|x| x.0).sum::<f64>() / n,
                        v.iter().map(|x| x.1).sum::<f64>() / n,
                    )
                };
                let (a, b) = (half(true), half(false));
                println!(
                    "level {:<5} bias {:<13} scale {s:.4}: A {:.4} {:.4} | B {:.4} {:.4} | all {:.4} {:.4}",
                    level.is_some(),
                    format!("{bias:?}"),
                    a.0,
                    a.1,
                    b.0,
                    b.1,
                    0.5 * (a.0 + b.0),
                    0.5 * (a.1 + b.1)
                );
            }
        }
    }
}
