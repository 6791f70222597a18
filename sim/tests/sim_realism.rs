#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Realism of the simulator against the real pyshoe-vicon trials of labels.csv (4 walk,
//! 5 run): cadence, stance fraction (truth speed below 0.1 m/s), percentiles of |a| and
//! |omega|, and the SHOE statistic (the paper's settings) in stance and in swing.
//! The mean over five simulated subjects must fall inside the range of the real trials
//! for every statistic, for seed 2017 and for two other seeds. With FOOTMARK_REALISM_OUT=path the side-by-side table is written
//! there (docs/realism.md is made this way).

use footmark_core::ImuLog;
use footmark_ins::detect::Detector;
use footmark_io::{read_pyshoe_mat, PyshoeTrial};
use footmark_sim::stats::{update_gap_drift, GaitStats};
use footmark_sim::*;
use std::fmt::Write;

const NAMES: [&str; 12] = [
    "cadence [steps/min]",
    "stance fraction",
    "|a| p50 [m/s^2]",
    "|a| p75 [m/s^2]",
    "|a| p95 [m/s^2]",
    "|w| p50 [rad/s]",
    "|w| p75 [rad/s]",
    "|w| p95 [rad/s]",
    "log10 SHOE stance p50",
    "log10 SHOE stance p95",
    "log10 SHOE swing p25",
    "log10 SHOE swing p50",
];

fn row(log: &ImuLog) -> [f64; 12] {
    let s = GaitStats::of(log).expect("truth positions");
    let shoe: Vec<f64> = Detector::paper()
        .statistic(log)
        .unwrap()
        .iter()
        .map(|x| x.max(1e-12).log10())
        .collect();
    let (st, sw) = s.split_percentiles(&shoe);
    [
        s.cadence_spm,
        s.stance_fraction,
        s.accel_norm[2],
        s.accel_norm[3],
        s.accel_norm[4],
        s.gyro_norm[2],
        s.gyro_norm[3],
        s.gyro_norm[4],
        st[2],
        st[4],
        sw[1],
        sw[2],
    ]
}

/// The real trials of labels.csv labelled `label` ("walk" or "run"); at least 4.
fn real_trials(label: &str) -> Vec<PyshoeTrial> {
    let dir = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    let labels = std::fs::read_to_string(dir.join("labels.csv"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.join("labels.csv").display()));
    let trials: Vec<PyshoeTrial> = labels
        .lines()
        .skip(1)
        .filter_map(|l| l.split_once(','))
        .filter(|(_, m)| m.trim() == label)
        .map(|(name, _)| {
            read_pyshoe_mat(&dir.join(format!("{name}.mat"))).unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    assert!(trials.len() >= 4, "{label}: {} real trials", trials.len());
    trials
}

/// Seeds checked besides 2017 (whose table docs/realism.md shows).
const OTHER_SEEDS: [u64; 2] = [1, 42];

/// [`row`] of subjects 1..5 of `seed` in a [`vicon_session`] of `motion`.
fn sim_rows(motion: MotionType, seed: u64) -> Vec<[f64; 12]> {
    (1..=5)
        .map(|id| {
            let tr = vicon_session(&Subject::seeded(id, seed), motion, seed)
                .simulate(&vicon_options())
                .unwrap();
            row(&tr.log)
        })
        .collect()
}

#[test]
fn simulated_gait_falls_inside_the_real_range() {
    let mut md = String::new();
    let mut failures = Vec::new();
    writeln!(
        md,
        "| statistic | motion | real min | real max | sim mean | sim min | sim max | inside |"
    )
    .unwrap();
    writeln!(md, "|---|---|---|---|---|---|---|---|").unwrap();
    for (label, motion) in [("walk", MotionType::Walking), ("run", MotionType::Running)] {
        let real: Vec<[f64; 12]> = real_trials(label).iter().map(|t| row(&t.log)).collect();
        let sim = sim_rows(motion, 2017);
        // Other seeds (other subjects) must agree too: the mean of each seed's five.
        let others: Vec<(u64, Vec<[f64; 12]>)> = OTHER_SEEDS
            .iter()
            .map(|&seed| (seed, sim_rows(motion, seed)))
            .collect();
        for (k, name) in NAMES.iter().enumerate() {
            let col = |v: &[[f64; 12]]| v.iter().map(|r| r[k]).collect::<Vec<f64>>();
            let (r, s) = (col(&real), col(&sim));
            let rmin = r.iter().copied().fold(f64::INFINITY, f64::min);
            let rmax = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
            let smax = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let mean = s.iter().sum::<f64>() / s.len() as f64;
            let inside = (rmin..=rmax).contains(&mean);
            writeln!(
                md,
                "| {name} | {} | {rmin:.3} | {rmax:.3} | {mean:.3} | {smin:.3} | {smax:.3} | {} |",
                motion.name(),
                if inside { "yes" } else { "**no**" }
            )
            .unwrap();
            if !inside {
                failures.push(format!(
                    "{} {name}: sim {mean:.3} outside [{rmin:.3}, {rmax:.3}]",
                    motion.name()
                ));
            }
            for (seed, rows) in &others {
                let m = col(rows).iter().sum::<f64>() / rows.len() as f64;
                if !(rmin..=rmax).contains(&m) {
                    failures.push(format!(
                        "{} {name}, seed {seed}: sim {m:.3} outside [{rmin:.3}, {rmax:.3}]",
                        motion.name()
                    ));
                }
            }
        }
    }
    println!("{md}");
    if let Some(p) = std::env::var_os("FOOTMARK_REALISM_OUT") {
        std::fs::write(&p, &md).unwrap();
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Median of [`update_gap_drift`] (the paper's EKF) for gaps of `t_len` seconds: real
/// trials use their stored `zv_shoe_opt`, simulated ones their true stance (`cargo run
/// --release -p footmark-ins --example running_drift` prints the pooled table of
/// docs/realism.md).
fn median_gap_drift(log: &ImuLog, zv: &[bool], t_len: f64) -> f64 {
    let mut out = update_gap_drift(log, zv, t_len, &footmark_ins::ekf::EkfConfig::paper()).unwrap();
    out.sort_by(f64::total_cmp);
    out[out.len() / 2]
}

/// 6 s without zero-velocity updates: per motion, the mean over the simulated subjects of
/// the median drift lies inside the range of the real trials' medians (real running drifts
/// about ten times faster than real walking).
#[test]
fn drift_without_zero_velocity_updates_falls_inside_the_real_range() {
    let mut failures = Vec::new();
    for (label, motion) in [("walk", MotionType::Walking), ("run", MotionType::Running)] {
        let real: Vec<f64> = real_trials(label)
            .iter()
            .map(|t| median_gap_drift(&t.log, &t.zv["zv_shoe_opt"], 6.0))
            .collect();
        let sim: Vec<f64> = (1..=5)
            .map(|id| {
                let st = vicon_session(&Subject::seeded(id, 2017), motion, 2017)
                    .simulate(&vicon_options())
                    .unwrap();
                median_gap_drift(&st.log, &st.stance, 6.0)
            })
            .collect();
        let lo = real.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = real.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = sim.iter().sum::<f64>() / sim.len() as f64;
        println!(
            "{}: real per-trial medians {real:.3?}, simulated {sim:.3?} (mean {mean:.3})",
            motion.name()
        );
        if !(lo..=hi).contains(&mean) {
            failures.push(format!(
                "{}: simulated {mean:.3} m outside [{lo:.3}, {hi:.3}]",
                motion.name()
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Thresholds of the sweep in [`error_against_the_threshold_follows_the_real_trials`].
const SWEEP: [f64; 7] = [1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7];

/// 2D RMSE \[m\] after the best 2D rigid alignment of the paper's EKF with the paper's SHOE
/// at each threshold of [`SWEEP`]. Real trials are scored in pyshoe's output frame
/// ([`footmark_ins::eval::score`]), simulated ones in their own z-up frame.
fn sweep(log: &ImuLog, real: bool) -> Vec<f64> {
    use footmark_ins::detect::{decide, Threshold};
    use footmark_ins::eval::{rmse, score, umeyama_2d, Dims};
    let stat = Detector::paper().statistic(log).unwrap();
    let truth = log.truth().expect("truth positions");
    SWEEP
        .iter()
        .map(|&g| {
            let zv = decide(&stat, &Threshold::Fixed(g)).unwrap();
            let est = footmark_ins::ekf::run(log, &zv, &footmark_ins::ekf::EkfConfig::paper())
                .unwrap()
                .positions();
            if real {
                return score(&est, truth).unwrap().rmse_2d_umeyama;
            }
            let (e, t): (Vec<_>, Vec<_>) = est
                .iter()
                .zip(truth)
                .filter(|(_, t)| t.x.is_finite())
                .map(|(e, t)| (*e, *t))
                .unzip();
            let u = umeyama_2d(&e, &t).unwrap();
            rmse(&u.apply_all(&e), &t, Dims::Two).unwrap()
        })
        .collect()
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len()).fold(0, |b, i| if v[i] < v[b] { i } else { b })
}

/// The INS error against the detector threshold, real against simulated (the curve the
/// paper's thresholds are picked on): per motion, the threshold with the smallest mean
/// simulated error lies within the real trials' best thresholds. The whole table and the
/// smallest errors are printed (and the table written to FOOTMARK_SWEEP_OUT;
/// docs/realism.md).
#[test]
fn error_against_the_threshold_follows_the_real_trials() {
    let mut md = String::from("| motion | gamma |");
    for g in SWEEP {
        write!(md, " {g:.0e} |").unwrap();
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---:|".repeat(SWEEP.len()));
    md.push('\n');
    let mut failures = Vec::new();
    for (label, motion) in [("walk", MotionType::Walking), ("run", MotionType::Running)] {
        let real: Vec<Vec<f64>> = real_trials(label)
            .iter()
            .map(|t| sweep(&t.log, true))
            .collect();
        let sim: Vec<Vec<f64>> = (1..=5)
            .map(|id| {
                let tr = vicon_session(&Subject::seeded(id, 2017), motion, 2017)
                    .simulate(&vicon_options())
                    .unwrap();
                sweep(&tr.log, false)
            })
            .collect();
        let mean: Vec<f64> = (0..SWEEP.len())
            .map(|k| sim.iter().map(|r| r[k]).sum::<f64>() / sim.len() as f64)
            .collect();
        let col = |k: usize| real.iter().map(|r| r[k]).collect::<Vec<f64>>();
        let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut line = |name: &str, f: &dyn Fn(usize) -> String| {
            write!(md, "| {} | {name} |", motion.name()).unwrap();
            for k in 0..SWEEP.len() {
                write!(md, " {} |", f(k)).unwrap();
            }
            md.push('\n');
        };
        line("real range [m]", &|k| {
            format!("{:.3}-{:.3}", lo(&col(k)), hi(&col(k)))
        });
        line("sim mean [m]", &|k| {
            let inside = (lo(&col(k))..=hi(&col(k))).contains(&mean[k]);
            format!("{:.3}{}", mean[k], if inside { "" } else { " (out)" })
        });
        let best_real: Vec<f64> = real.iter().map(|r| SWEEP[argmin(r)]).collect();
        let min_real: Vec<f64> = real.iter().map(|r| lo(r)).collect();
        let best_sim = SWEEP[argmin(&mean)];
        let min_sim = lo(&mean);
        println!(
            "{}: best gamma real {best_real:?}, simulated {best_sim:.0e}; smallest error real {min_real:.3?} m, simulated {min_sim:.3} m",
            motion.name()
        );
        if !(lo(&best_real)..=hi(&best_real)).contains(&best_sim) {
            failures.push(format!(
                "{}: best gamma {best_sim:.0e} outside the real {best_real:?}",
                motion.name()
            ));
        }
    }
    println!("{md}");
    if let Some(p) = std::env::var_os("FOOTMARK_SWEEP_OUT") {
        std::fs::write(&p, &md).unwrap();
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
