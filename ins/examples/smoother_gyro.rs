//! Levers for the RTS smoother's 2D error on the pyshoe-vicon trials, scored per half
//! (docs/results/smoother.md, "Levers tried"): a gyroscope scale factor applied to every
//! rate; a gyroscope bias removed before the filter, estimated without truth from the
//! trial's own zero-velocity samples (their median or mean rate, or the mean over the
//! leading stance); the initial attitude standard deviation; the gyroscope lag; the
//! alignment window; a ZUPT noise below the earlier grid; the stored flags' stances
//! shortened or lengthened by a few samples at each end. Forward, RTS, RTS + level floor.
//! An argument keeps only the candidates whose name contains it. Stored `zv_shoe_opt` flags,
//! `EkfConfig::footmark()`, pyshoe's alignment and ARMSE; half A = odd positions of the
//! trials sorted by name (1-based), B = even.
//!
//! `cargo run --release -p footmark-ins --example smoother_gyro`

use footmark_ins::ekf::{smoother::run_with, EkfConfig, LevelConfig, Smoother};
use footmark_ins::eval::score;
use footmark_ins::ImuLog;
use footmark_io::{read_pyshoe_mat, PyshoeTrial};
use footmark_testdata::shared_dir;
use nalgebra::Vector3;

#[derive(Clone, Copy, Debug)]
enum Bias {
    Off,
    StanceMedian,
    StanceMean,
    /// Mean rate over the leading run of zero-velocity samples (the initial stand-still).
    LeadingStance,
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
        Bias::LeadingStance => {
            let n = zv.iter().take_while(|&&z| z).count().max(1);
            log.gyro()[..n].iter().fold(Vector3::zeros(), |s, x| s + x) / n as f64
        }
        Bias::StanceMean => w.iter().fold(Vector3::zeros(), |s, x| s + x) / w.len().max(1) as f64,
        Bias::StanceMedian => Vector3::from_fn(|i, _| median(w.iter().map(|x| x[i]).collect())),
    }
}

/// The flags with every stance run shortened by `n` samples at each end (`n < 0`:
/// lengthened by `-n`).
fn erode(zv: &[bool], n: i64) -> Vec<bool> {
    let len = zv.len() as i64;
    (0..len)
        .map(|k| {
            let (lo, hi) = ((k - n.abs()).max(0), (k + n.abs()).min(len - 1));
            let w = &zv[lo as usize..=hi as usize];
            if n >= 0 {
                w.iter().all(|&z| z)
            } else {
                w.iter().any(|&z| z)
            }
        })
        .collect()
}

/// Samples by which every stance of the flags is shortened at each end (see [`erode`]).
static ERODE: std::sync::atomic::AtomicI64 = std::sync::atomic::AtomicI64::new(0);

fn armse(t: &PyshoeTrial, scale: f64, bias: Bias, cfg: &EkfConfig, sm: Smoother) -> (f64, f64) {
    let zv = &erode(
        &t.zv["zv_shoe_opt"],
        ERODE.load(std::sync::atomic::Ordering::Relaxed),
    );
    let b = stance_bias(&t.log, zv, bias);
    let gyro = t.log.gyro().iter().map(|w| (w - b) * scale).collect();
    let log = ImuLog::new(
        t.log.t().to_vec(),
        t.log.accel().to_vec(),
        gyro,
        t.log.truth().map(|x| x.to_vec()),
    )
    .expect("log");
    let traj = run_with(&log, zv, cfg, sm).expect("smoother");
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
    let base = EkfConfig::footmark();
    let deg = 1f64.to_radians();
    let mut cands: Vec<(String, f64, Bias, EkfConfig)> = vec![];
    for s in [0.996, 0.998, 0.999, 1.0, 1.001, 1.002] {
        cands.push((format!("gyro scale {s}"), s, Bias::Off, base));
    }
    for b in [Bias::StanceMedian, Bias::StanceMean, Bias::LeadingStance] {
        cands.push((format!("gyro bias {b:?}"), 1.0, b, base));
    }
    for a in [1.0, 5.0] {
        cands.push((
            format!("init_std_att {a} deg"),
            1.0,
            Bias::Off,
            EkfConfig {
                init_std_att: a * deg,
                ..base
            },
        ));
    }
    for l in [0.3, 0.4] {
        cands.push((
            format!("gyro_lag {l}"),
            1.0,
            Bias::Off,
            EkfConfig {
                gyro_lag: l,
                ..base
            },
        ));
    }
    for (n, lead) in [(20, false), (100, true), (200, true)] {
        cands.push((
            format!("alignment {} {n}", if lead { "leading" } else { "first" }),
            1.0,
            Bias::Off,
            EkfConfig {
                alignment: if lead {
                    footmark_ins::ekf::Alignment::LeadingStance(n)
                } else {
                    footmark_ins::ekf::Alignment::FirstSamples(n)
                },
                ..base
            },
        ));
    }
    for z in [0.002, 0.003] {
        cands.push((
            format!("sigma_zupt {z}"),
            1.0,
            Bias::Off,
            EkfConfig {
                sigma_zupt: z,
                ..base
            },
        ));
    }
    let only: Option<String> = std::env::args().nth(1);
    for n in [-2i64, -1, 1, 2, 3] {
        cands.push((format!("erode flags {n}"), 1.0, Bias::Off, base));
    }
    for (name, scale, bias, cfg) in &cands {
        let n = name
            .strip_prefix("erode flags ")
            .and_then(|x| x.parse().ok())
            .unwrap_or(0);
        ERODE.store(n, std::sync::atomic::Ordering::Relaxed);
        if only.as_ref().is_some_and(|o| !name.contains(o.as_str())) {
            continue;
        }
        for (sm, level) in [
            (Smoother::None, None),
            (Smoother::Rts, None),
            (Smoother::Rts, Some(LevelConfig { sigma: 0.01 })),
        ] {
            let cfg = EkfConfig { level, ..*cfg };
            let e: Vec<(f64, f64)> = trials
                .iter()
                .map(|t| armse(t, *scale, *bias, &cfg, sm))
                .collect();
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
            let n = e.len() as f64;
            println!(
                "{name:<28} {sm:?} level {:<5}: A {:.4} {:.4} | B {:.4} {:.4} | all {:.4} {:.4}",
                level.is_some(),
                a.0,
                a.1,
                b.0,
                b.1,
                e.iter().map(|x| x.0).sum::<f64>() / n,
                e.iter().map(|x| x.1).sum::<f64>() / n,
            );
        }
    }
}
