#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! F-score-tuned thresholds on the 44 real pyshoe-vicon trials: the INS error with each
//! trial's F-beta-optimal gamma (against its own Vicon zero-velocity truth), one pooled
//! global gamma, and leave-one-out gammas, against pyshoe's stored error-optimal gammas.
//! Prints the comparison table (`-- --nocapture`). Fails when ../shared is missing.

use footmark_ins::detect::{Detector, Threshold};
use footmark_ins::ekf::EkfConfig;
use footmark_ins::eval::{evaluate_trial, ZvSource};
use footmark_ins::tune::{
    leave_one_out, per_trial, pooled, read_labels, MocapDetector, Motion, Search, TrialScores,
};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_dir, pyshoe_vicon_trials};

fn tuned(stat: &[f64], log: &footmark_ins::ImuLog, m: Motion) -> (f64, Vec<Option<bool>>) {
    let d = footmark_ins::tune::defaults(m).unwrap();
    let truth = MocapDetector::new(d.speed_threshold_mps)
        .unwrap()
        .truth(log)
        .unwrap()
        .zv;
    let t = TrialScores {
        name: String::new(),
        statistic: stat.to_vec(),
        truth,
    };
    let g = per_trial(std::slice::from_ref(&t), d.beta2, Search::Exact).unwrap()[0].gamma;
    (g, t.truth)
}

#[test]
fn fscore_gammas_against_the_stored_error_optimal_gammas() {
    let dir = pyshoe_vicon_dir().unwrap_or_else(|e| panic!("{e}"));
    let files = pyshoe_vicon_trials().unwrap();
    assert_eq!(files.len(), 44);
    let labels = read_labels(&dir.join("labels.csv")).unwrap();
    let det = Detector::pyshoe();
    let cfg = EkfConfig::footmark();
    let mut rows = Vec::new();
    let mut data = Vec::new();
    for f in &files {
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        let trial = read_pyshoe_mat(f).unwrap();
        let label = labels.get(&name).copied();
        let stat = det.statistic(&trial.log).unwrap();
        let (g_walk, t_walk) = tuned(&stat, &trial.log, label.unwrap_or(Motion::Walking));
        let (g_run, _) = tuned(&stat, &trial.log, label.unwrap_or(Motion::Running));
        data.push(TrialScores {
            name: name.clone(),
            statistic: stat,
            truth: t_walk,
        });
        rows.push((name, trial, label, g_walk, g_run));
    }
    let global = pooled(&data, 0.16, Search::Exact).unwrap().gamma;
    let loo: Vec<f64> = leave_one_out(&data, 0.16, Search::Exact)
        .unwrap()
        .iter()
        .map(|p| p.gamma)
        .collect();
    // Columns: stored, fscore (unlabelled -> walk), fscore (unlabelled -> run), global, loo.
    let mut all = [0.0f64; 5];
    let mut lab = [0.0f64; 5];
    let mut nlab = 0.0;
    println!("| trial | motion | G_shoe_opt | gamma fscore | stored | fscore | fscore, unlabelled as run | global | leave-one-out |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for (i, (name, trial, label, g_walk, g_run)) in rows.iter().enumerate() {
        let stored_g = trial.gammas["G_shoe_opt"];
        let run = |g: f64| {
            evaluate_trial(trial, &ZvSource::Detector(det, Threshold::Fixed(g)), &cfg)
                .unwrap()
                .armse_2d
        };
        let e = [
            run(stored_g),
            run(*g_walk),
            if label.is_some() {
                run(*g_walk)
            } else {
                run(*g_run)
            },
            run(global),
            run(loo[i]),
        ];
        for k in 0..5 {
            all[k] += e[k];
            if label.is_some() {
                lab[k] += e[k];
            }
        }
        nlab += f64::from(u8::from(label.is_some()));
        let m = label
            .map(|m| m.to_string())
            .unwrap_or_else(|| "(walk)".into());
        println!(
            "| {name} | {m} | {stored_g:.3e} | {g_walk:.3e} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
            e[0], e[1], e[2], e[3], e[4]
        );
    }
    let n = rows.len() as f64;
    println!(
        "| mean, 44 trials | | | | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
        all[0] / n,
        all[1] / n,
        all[2] / n,
        all[3] / n,
        all[4] / n
    );
    println!(
        "| mean, 9 labelled | | | | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
        lab[0] / nlab,
        lab[1] / nlab,
        lab[2] / nlab,
        lab[3] / nlab,
        lab[4] / nlab
    );
    println!("global gamma {global:.4e}");
    // Facts that hold on this data: the stored thresholds were chosen to minimise this very
    // error family (pyshoe's grid search), so no single F-tuned gamma beats them on average.
    assert!(all[0] <= all[1] && all[0] <= all[3]);
}
