//! How close can F-score tuning get to the stored error-optimal thresholds?
//!
//! For each of the 44 pyshoe-vicon trials: the F-beta optimum (exact sweep, pyshoe's block
//! SHOE) against the trial's own Vicon truth for every speed threshold in
//! {0.05, 0.1, 0.15, 0.25, 0.4} m/s and beta^2 in {0.05, 0.16, 0.4, 1, 2}, the INS
//! (`EkfConfig::footmark()`) at that gamma, and pyshoe's 2D ARMSE. Prints the mean ARMSE of
//! every fixed setting, of the stored `G_shoe_opt`, and of a post-hoc oracle that picks the
//! best of the 25 settings per trial with the position error (not available in practice:
//! an upper bound on any per-trial choice of the F-score settings).
//!
//! `cargo run --release -p footmark-ins --example fscore_oracle` (FOOTMARK_SHARED overrides
//! the data folder).

use footmark_ins::detect::{Detector, Threshold};
use footmark_ins::ekf::EkfConfig;
use footmark_ins::eval::{evaluate_trial, stored_gamma, ZvSource};
use footmark_ins::tune::{per_trial, MocapDetector, Search, TrialScores};
use footmark_io::read_pyshoe_mat;

const SPEEDS: [f64; 5] = [0.05, 0.1, 0.15, 0.25, 0.4];
const BETA2: [f64; 5] = [0.05, 0.16, 0.4, 1.0, 2.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = footmark_testdata::pyshoe_vicon_dir()?;
    let mut files: Vec<_> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("no .mat files in {}", dir.display()).into());
    }
    let det = Detector::pyshoe();
    let cfg = EkfConfig::footmark();
    let settings: Vec<(f64, f64)> = SPEEDS
        .iter()
        .flat_map(|&s| BETA2.iter().map(move |&b| (s, b)))
        .collect();
    let mut sum = vec![0.0; settings.len()];
    let (mut sum_stored, mut sum_oracle) = (0.0, 0.0);
    for f in &files {
        let trial = read_pyshoe_mat(f).map_err(|e| format!("{}: {e}", f.display()))?;
        let stat = det.try_statistic(&trial.log)?;
        let g0 = stored_gamma(&trial, &det)?;
        let e0 = evaluate_trial(&trial, &ZvSource::Detector(det, Threshold::Fixed(g0)), &cfg)?;
        sum_stored += e0.armse_2d;
        let mut best = f64::INFINITY;
        for (i, &(speed, beta2)) in settings.iter().enumerate() {
            let truth = MocapDetector::new(speed)?.truth(&trial.log)?;
            let scores = TrialScores {
                name: String::new(),
                statistic: stat.clone(),
                truth: truth.zv,
            };
            let op = per_trial(std::slice::from_ref(&scores), beta2, Search::Exact)?[0];
            let zv = ZvSource::Detector(det, Threshold::Fixed(op.gamma));
            let e = evaluate_trial(&trial, &zv, &cfg)?.armse_2d;
            sum[i] += e;
            best = best.min(e);
        }
        sum_oracle += best;
        eprint!(".");
    }
    eprintln!();
    let n = files.len() as f64;
    println!("| speed threshold [m/s] | beta^2 | mean 2D ARMSE [m] |");
    println!("|---:|---:|---:|");
    for (i, (s, b)) in settings.iter().enumerate() {
        println!("| {s} | {b} | {:.4} |", sum[i] / n);
    }
    let best_fixed = sum.iter().copied().fold(f64::INFINITY, f64::min) / n;
    println!();
    println!("trials: {}", files.len());
    println!("stored G_shoe_opt: {:.4} m", sum_stored / n);
    println!("best fixed setting: {best_fixed:.4} m");
    println!(
        "post-hoc oracle (best of the 25 settings per trial): {:.4} m",
        sum_oracle / n
    );
    Ok(())
}
