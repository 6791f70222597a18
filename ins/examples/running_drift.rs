//! How fast does the INS drift when zero-velocity updates stop, on the real trials and on
//! the simulator's? A realism probe for the sensor and gait models (docs/realism.md).
//!
//! For the 9 labelled pyshoe-vicon trials (4 walk, 5 run; their stored `zv_shoe_opt`) and
//! the simulator's vicon sessions of subjects 1..5 (seed 2017, `vicon_options()`, true
//! stance flags): gaps of T = 2, 4 and 6 s without updates start every 3 s from 4 s in to
//! 3 s before the end; the drift of a gap is the horizontal distance, at the gap's end,
//! between the filter with the gap and the same filter with all its updates (the paper's
//! EKF). Prints the median drift per motion and T, real against simulated.
//!
//! `cargo run --release -p footmark-ins --example running_drift` (FOOTMARK_SHARED overrides
//! the data folder).

use footmark_ins::ekf::EkfConfig;
use footmark_ins::ImuLog;
use footmark_io::read_pyshoe_mat;
use footmark_sim::stats::update_gap_drift;
use footmark_sim::{vicon_options, vicon_session, MotionType, Subject};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    let labels_path = dir.join("labels.csv");
    let labels = std::fs::read_to_string(&labels_path)
        .map_err(|e| format!("{}: {e}", labels_path.display()))?;
    println!("| gap [s] | motion | real median drift [m] (gaps) | simulated median drift [m] (gaps) | sim / real |");
    println!("|---|---|---|---|---|");
    for (label, motion) in [("walk", MotionType::Walking), ("run", MotionType::Running)] {
        let mut real = Vec::new();
        for (name, _) in labels
            .lines()
            .skip(1)
            .filter_map(|l| l.split_once(','))
            .filter(|(_, m)| m.trim() == label)
        {
            let tr = read_pyshoe_mat(&dir.join(format!("{name}.mat")))?;
            let zv = tr
                .zv
                .get("zv_shoe_opt")
                .ok_or_else(|| format!("{name}: no zv_shoe_opt"))?
                .clone();
            real.push((tr.log, zv));
        }
        let mut sim = Vec::new();
        for id in 1..=5 {
            let st = vicon_session(&Subject::seeded(id, 2017), motion, 2017)
                .simulate(&vicon_options())?;
            sim.push((st.log, st.stance));
        }
        for t_len in [2.0, 4.0, 6.0] {
            let drifts =
                |set: &[(ImuLog, Vec<bool>)]| -> Result<Vec<f64>, Box<dyn std::error::Error>> {
                    let mut all = Vec::new();
                    for (log, zv) in set {
                        all.extend(update_gap_drift(log, zv, t_len, &EkfConfig::paper())?);
                    }
                    Ok(all)
                };
            let (r, s) = (drifts(&real)?, drifts(&sim)?);
            let (nr, ns) = (r.len(), s.len());
            let (mr, ms) = (median(r), median(s));
            println!(
                "| {t_len} | {} | {mr:.3} ({nr}) | {ms:.3} ({ns}) | {:.2} |",
                motion.name(),
                ms / mr
            );
        }
    }
    Ok(())
}
