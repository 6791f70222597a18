#![allow(clippy::needless_range_loop)] // the outer trial index is what is held out
//! The walk/run/stand classifier across trials (issue #28): leave-one-trial-out accuracy
//! on the 9 labelled pyshoe-vicon trials (labels.csv), every window of every trial
//! (sliding every 0.2 s, nothing cropped, standing included: a window is `stand` where the
//! capture's foot moves at under 0.2 m/s on average, [`StandRule`], else its trial's
//! motion), each trial classified by a model trained on the other 8 only.
//!
//! Prints, for the chosen design (gait features, 2 s windows, C = 1, gamma = 1 / 3) and for
//! the ablations (feature subsets, window lengths, the paper's features, no standing
//! class), the pooled accuracy and the accuracy of the moving windows; then two nested
//! choices, each outer trial's setting picked by leave-one-trial-out over the other 8
//! only: (a) the feature subset and window length, (b) C and gamma. (The design itself
//! was found by looking at these 9 trials' held-out scores; the nested rows show what
//! choosing among the candidates without the scored trial gives.)
//!
//! `cargo run --release -p footmark-classify --example gait_loto`

use footmark_classify::{
    leave_one_trial_out, sliding_starts, FeatureKind, FeatureMatrix, FeatureSpec, StandRule,
    SvmParams, TrialWindows, WindowConfig,
};
use footmark_core::ImuLog;

struct Trial {
    name: String,
    log: ImuLog,
    class: usize,
}

/// Windows of every trial for `kind` and `window_s`, with or without the standing class
/// (label 2).
fn windows(
    trials: &[Trial],
    kind: FeatureKind,
    window_s: f64,
    stand: bool,
) -> (FeatureSpec, Vec<TrialWindows>) {
    let rate = trials[0].log.rate_hz();
    let window = WindowConfig::from_rate(rate, window_s).unwrap();
    let spec = FeatureSpec { kind, window };
    let sets = trials
        .iter()
        .map(|t| {
            let starts = sliding_starts(t.log.len(), window.k, window.default_hop());
            let y = match stand {
                true => StandRule::default().labels(&t.log, &starts, window.k, t.class, 2),
                false => vec![t.class; starts.len()],
            };
            TrialWindows {
                name: t.name.clone(),
                x: spec.extract(&t.log, &starts),
                y,
            }
        })
        .collect();
    (spec, sets)
}

/// (right, total, right among moving, moving) of a leave-one-trial-out run over `sets`
/// (classes 0 walk, 1 run, 2 stand when present; `dim` features count for the kernel
/// width gamma = g / dim).
fn loto(
    sets: &[TrialWindows],
    spec: FeatureSpec,
    dim: usize,
    c: f64,
    g: f64,
) -> (usize, usize, usize, usize) {
    let n_classes = if sets.iter().any(|s| s.y.contains(&2)) {
        3
    } else {
        2
    };
    let classes: Vec<String> = ["walk", "run", "stand"][..n_classes]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let params = SvmParams {
        c,
        gamma: g / dim as f64,
        ..SvmParams::default()
    };
    let r = leave_one_trial_out(&classes, spec, sets, &params).unwrap();
    let cm = &r.pooled.counts;
    let total: usize = cm.iter().flatten().sum();
    let right: usize = (0..cm.len()).map(|i| cm[i][i]).sum();
    let moving: usize = cm.iter().take(2).flatten().sum();
    let right_moving = cm[0][0] + cm[1][1];
    (right, total, right_moving, moving)
}

fn pct(a: usize, b: usize) -> f64 {
    100.0 * a as f64 / b.max(1) as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = footmark_testdata::pyshoe_vicon_dir()?;
    let labels = std::fs::read_to_string(dir.join("labels.csv"))?;
    let trials: Vec<Trial> = labels
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (name, motion) = l.split_once(',').unwrap();
            let t = footmark_io::read_pyshoe_mat(&dir.join(format!("{name}.mat"))).unwrap();
            Trial {
                name: name.to_string(),
                log: t.log,
                class: usize::from(motion.trim() == "run"),
            }
        })
        .collect();
    println!("| features | window [s] | standing class | all windows | moving windows |");
    println!("|---|---:|---|---:|---:|");
    let row = |label: &str, kind: FeatureKind, w: f64, stand: bool| {
        let (spec, sets) = windows(&trials, kind, w, stand);
        let r = loto(&sets, spec, spec.dim(), 1.0, 1.0);
        println!(
            "| {label} | {w} | {} | {:.2} % ({} / {}) | {:.2} % ({} / {}) |",
            if stand { "yes" } else { "no" },
            pct(r.0, r.1),
            r.0,
            r.1,
            pct(r.2, r.3),
            r.2,
            r.3
        );
    };
    row("gait (the design)", FeatureKind::Gait, 2.0, true);
    for w in [1.0, 3.0, 4.0] {
        row("gait", FeatureKind::Gait, w, true);
    }
    row("gait", FeatureKind::Gait, 2.0, false);
    row("stats", FeatureKind::Stats, 2.0, true);
    row("paper", FeatureKind::Paper, 1.0, true);
    row("paper", FeatureKind::Paper, 1.0, false);
    nested(&trials);
    Ok(())
}

/// `sets` with the gait columns not in `keep` set to 0: a constant feature is normalised
/// to 0 and adds nothing to the RBF distance, so this trains on the subset `keep`.
fn masked(sets: &[TrialWindows], keep: &[usize]) -> Vec<TrialWindows> {
    sets.iter()
        .map(|s| {
            let mut x = s.x.clone();
            for r in 0..x.rows() {
                for (c, v) in x.row_mut(r).iter_mut().enumerate() {
                    if !keep.contains(&c) {
                        *v = 0.0;
                    }
                }
            }
            TrialWindows { x, ..s.clone() }
        })
        .collect()
}

fn nested(trials: &[Trial]) {
    let subsets: [&[usize]; 5] = [&[0], &[0, 1], &[0, 1, 2], &[0, 2], &[1, 2]];
    let windows_s = [2.0, 3.0, 4.0];
    // candidates (subset, window): their window sets (all 3 gait columns, masked)
    let mut cands = Vec::new();
    for &w in &windows_s {
        let (spec, sets) = windows(trials, FeatureKind::Gait, w, true);
        for s in subsets {
            cands.push((s, w, spec, masked(&sets, s)));
        }
    }
    let cs = [0.3, 1.0, 3.0, 10.0];
    let gs = [0.3, 1.0, 3.0];
    let n = trials.len();
    let drop = |sets: &[TrialWindows], h: usize| -> Vec<TrialWindows> {
        (0..sets.len())
            .filter(|&j| j != h)
            .map(|j| sets[j].clone())
            .collect()
    };
    // (a) subset and window; (b) C and gamma for the design
    let mut tot_a = (0, 0, 0, 0);
    let mut tot_b = (0, 0, 0, 0);
    for h in 0..n {
        let pick = cands
            .iter()
            .max_by_key(|(s, _, spec, sets)| loto(&drop(sets, h), *spec, s.len(), 1.0, 1.0).0)
            .unwrap();
        let r = held_out(&pick.3, pick.2, h, pick.0.len(), 1.0, 1.0);
        println!(
            "nested (a) {}: features {:?}, window {} s",
            trials[h].name, pick.0, pick.1
        );
        tot_a = add(tot_a, r);
        let design = &cands[2]; // [0, 1, 2] at 2 s
        let mut best = (0, 1.0, 1.0);
        for &c in &cs {
            for &g in &gs {
                let ok = loto(&drop(&design.3, h), design.2, 3, c, g).0;
                if ok > best.0 {
                    best = (ok, c, g);
                }
            }
        }
        let r = held_out(&design.3, design.2, h, 3, best.1, best.2);
        println!(
            "nested (b) {}: C {}, gamma {} / 3",
            trials[h].name, best.1, best.2
        );
        tot_b = add(tot_b, r);
    }
    for (label, t) in [
        ("nested (a): feature subset and window", tot_a),
        ("nested (b): C and gamma", tot_b),
    ] {
        println!(
            "{label}: all windows {:.2} % ({} / {}), moving {:.2} % ({} / {})",
            pct(t.0, t.1),
            t.0,
            t.1,
            pct(t.2, t.3),
            t.2,
            t.3
        );
    }
}

fn add(
    a: (usize, usize, usize, usize),
    b: (usize, usize, usize, usize),
) -> (usize, usize, usize, usize) {
    (a.0 + b.0, a.1 + b.1, a.2 + b.2, a.3 + b.3)
}

/// Trial `h` classified by a model trained on the others (counts as [`loto`]).
fn held_out(
    sets: &[TrialWindows],
    spec: FeatureSpec,
    h: usize,
    dim: usize,
    c: f64,
    g: f64,
) -> (usize, usize, usize, usize) {
    let classes: Vec<String> = ["walk", "run", "stand"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (j, s) in sets.iter().enumerate() {
        if j != h {
            x.append(&s.x);
            y.extend_from_slice(&s.y);
        }
    }
    let params = SvmParams {
        c,
        gamma: g / dim as f64,
        ..SvmParams::default()
    };
    let m = footmark_classify::Model::train(classes, spec, &x, &y, &params).unwrap();
    let p = m.predict(&sets[h].x).unwrap();
    let y = &sets[h].y;
    let right = p.iter().zip(y).filter(|(a, b)| a == b).count();
    let moving = y.iter().filter(|&&v| v < 2).count();
    let right_moving = p.iter().zip(y).filter(|(a, b)| a == b && **b < 2).count();
    (right, y.len(), right_moving, moving)
}
