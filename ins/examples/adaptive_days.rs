//! The adaptive INS held out (issue #28, lever 3), on the 44 pyshoe-vicon trials, scored
//! as `footmark vicon-eval` scores (pyshoe's block SHOE, footmark's EKF, pyshoe's
//! alignment, mean 2D and 3D ARMSE), with and without the RTS smoother, per recording day
//! and overall, against the automatic threshold (`--gamma auto`).
//!
//! Every choice is made without the scored trial's truth:
//! - the classifier ([`LabelledSet`], the 9 labelled trials) is trained without the scored
//!   trial ("trial": a labelled trial is left out of its own classifier; an unlabelled one
//!   is classified by the model of all 9), or without the scored day's labelled trials
//!   ("day": 2017-11-27's four runs are left out of their day's classifier; 2017-11-22
//!   cannot be left out, it holds all four walking trials, so its trials fall back to
//!   "trial"; 2018-02-09 has no labelled trial);
//! - the two gammas of the paper's adaptive INS (`gamma_walk`, `gamma_run`; 13 x 13 log
//!   grid 1e6 .. 1e9), and the two fractions of the variant in which the class picks the
//!   automatic threshold's fraction (5 x 5 grid 0.1 .. 0.3, with the gentle-motion cap),
//!   are chosen leave-one-recording-day-out: the pair with the least mean 2D ARMSE over the
//!   trials of the other two days, then scored on the held-out day.
//!
//! Classifiers: `gait` (this issue: gait features, 2 s, standing class, [`LooOptions`]'s
//! default) and `paper` (before: the paper's features, 1 s, paper protocol, no standing
//! class). The best pair chosen on all 44 trials (in-sample, the ceiling of a fixed
//! choice) is printed too.
//!
//! `cargo run --release -p footmark-ins --example adaptive_days`

use footmark_classify::{FeatureKind, PaperProtocol};
use footmark_ins::adaptive::{AutoThreshold, MeanFilter};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{smoother::run_with, EkfConfig, Smoother};
use footmark_ins::eval::score;
use footmark_ins::tune::{FittedAdaptive, LabelledSet, LooOptions, Motion};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_dir, pyshoe_vicon_trials};
use rayon::prelude::*;

const DAYS: [&str; 3] = ["2017-11-22", "2017-11-27", "2018-02-09"];

struct T {
    name: String,
    day: usize,
    motion: Option<Motion>,
    log: footmark_ins::ImuLog,
    stat: Vec<f64>,
}

/// (2D, 3D) ARMSE of trial `t` with thresholds `g`.
fn armse(t: &T, g: &Threshold, cfg: &EkfConfig, sm: Smoother) -> (f64, f64) {
    let zv = decide(&t.stat, g).unwrap();
    let traj = run_with(&t.log, &zv, cfg, sm).unwrap();
    let e = score(&traj.positions(), t.log.truth().unwrap()).unwrap();
    (e.armse_2d, e.armse_3d)
}

/// Per-day and overall means of per-trial (2D, 3D) errors.
fn line(label: &str, trials: &[T], e: &[(f64, f64)]) {
    let mean = |f: &dyn Fn(&T) -> bool, d3: bool| {
        let v: Vec<f64> = (trials.iter().zip(e))
            .filter(|(t, _)| f(t))
            .map(|(_, e)| if d3 { e.1 } else { e.0 })
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let mut s = format!("{label:<58}");
    for d3 in [false, true] {
        s += &format!(
            " | {} all {:.4} labelled {:.4} other {:.4}",
            if d3 { "3D" } else { "2D" },
            mean(&|_| true, d3),
            mean(&|t| t.motion.is_some(), d3),
            mean(&|t| t.motion.is_none(), d3)
        );
        for (i, d) in DAYS.iter().enumerate() {
            s += &format!(" {d} {:.4}", mean(&|t| t.day == i, d3));
        }
    }
    println!("{s}");
}

/// Leave-one-day-out choice among the columns of `table` (`table[trial][pair]`): for each
/// day, the pair of least mean 2D error over the other days' trials. Returns the
/// per-trial errors and each day's chosen pair.
fn day_out(trials: &[T], table: &[Vec<(f64, f64)>]) -> (Vec<(f64, f64)>, [usize; 3]) {
    let n_pairs = table[0].len();
    let mut chosen = [0; 3];
    for (d, c) in chosen.iter_mut().enumerate() {
        let cost = |p: usize| -> f64 {
            (trials.iter().zip(table))
                .filter(|(t, _)| t.day != d)
                .map(|(_, row)| row[p].0)
                .sum()
        };
        *c = (0..n_pairs)
            .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
            .unwrap();
    }
    let e = (trials.iter().zip(table))
        .map(|(t, row)| row[chosen[t.day]])
        .collect();
    (e, chosen)
}

/// The in-sample best column (all trials).
fn best_all(table: &[Vec<(f64, f64)>]) -> usize {
    let cost = |p: usize| -> f64 { table.iter().map(|row| row[p].0).sum() };
    (0..table[0].len())
        .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
        .unwrap()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = pyshoe_vicon_dir()?;
    let labels = footmark_ins::tune::read_labels(&dir.join("labels.csv"))?;
    let det = Detector::pyshoe();
    let cfg = EkfConfig::footmark();
    let trials: Vec<T> = pyshoe_vicon_trials()?
        .par_iter()
        .map(|p| {
            let tr = read_pyshoe_mat(p).unwrap();
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            T {
                day: DAYS.iter().position(|d| name.starts_with(d)).unwrap(),
                motion: labels.get(&name).copied(),
                stat: det.statistic(&tr.log).unwrap(),
                name,
                log: tr.log,
            }
        })
        .collect();
    let labelled: Vec<(String, Motion, footmark_ins::ImuLog)> = (trials.iter())
        .filter_map(|t| t.motion.map(|m| (t.name.clone(), m, t.log.clone())))
        .collect();
    let smoothers = [Smoother::None, Smoother::Rts];
    for sm in smoothers {
        let e: Vec<(f64, f64)> = trials
            .par_iter()
            .map(|t| {
                let g = AutoThreshold::default()
                    .thresholds(&t.stat, t.log.rate_hz())
                    .unwrap();
                armse(t, &Threshold::PerSample(g), &cfg, sm)
            })
            .collect();
        line(
            &format!("automatic threshold (--gamma auto), {sm:?}"),
            &trials,
            &e,
        );
    }
    let grid: Vec<f64> = (0..=12).map(|i| 10f64.powf(6.0 + i as f64 / 4.0)).collect();
    let fractions = [0.1, 0.15, 0.2, 0.25, 0.3];
    let paper = LooOptions {
        features: FeatureKind::Paper,
        window_s: 1.0,
        protocol: Some(PaperProtocol {
            crop: 1000,
            windows_per_half: 100,
        }),
        stand: None,
        ..LooOptions::default()
    };
    let variants = [
        ("gait", LooOptions::default(), false),
        ("gait", LooOptions::default(), true),
        ("paper", paper, false),
    ];
    for (cname, opts, by_day) in variants {
        let set = LabelledSet::prepare(labelled.clone(), opts)?;
        let fits: Vec<(FittedAdaptive, &str)> = trials
            .par_iter()
            .map(|t| {
                let own: Vec<&str> = match t.motion {
                    Some(_) => vec![t.name.as_str()],
                    None => vec![],
                };
                if by_day {
                    let day: Vec<&str> = (trials.iter())
                        .filter(|u| u.day == t.day && u.motion.is_some())
                        .map(|u| u.name.as_str())
                        .collect();
                    if let Ok(f) = set.fit_without(&day) {
                        return (f, "day");
                    }
                }
                (set.fit_without(&own).unwrap(), "trial")
            })
            .collect();
        let mode = if by_day { "day" } else { "trial" };
        let fell_back = (fits.iter().zip(&trials))
            .filter(|((_, m), _)| by_day && *m == "trial")
            .count();
        println!(
            "classifier {cname}, held out by {mode}{}",
            if by_day {
                format!(" ({fell_back} trials fall back to the trial's own leave-out)")
            } else {
                String::new()
            }
        );
        let run: Vec<Vec<bool>> = (trials.par_iter().zip(&fits))
            .map(|(t, (f, _))| {
                f.schedule(&t.log, MeanFilter::default(), &t.name)
                    .unwrap()
                    .sample_run
            })
            .collect();
        let share: f64 = run.iter().flatten().filter(|&&r| r).count() as f64
            / run.iter().map(Vec::len).sum::<usize>() as f64;
        println!("  share of samples given the run threshold: {:.3}", share);
        for sm in smoothers {
            // the paper's adaptive INS: gamma_walk x gamma_run
            let pairs: Vec<(f64, f64)> = (grid.iter())
                .flat_map(|&w| grid.iter().map(move |&r| (w, r)))
                .collect();
            let table: Vec<Vec<(f64, f64)>> = (trials.par_iter().zip(&run))
                .map(|(t, r)| {
                    (pairs.iter())
                        .map(|&(gw, gr)| {
                            let g = r.iter().map(|&r| if r { gr } else { gw }).collect();
                            armse(t, &Threshold::PerSample(g), &cfg, sm)
                        })
                        .collect()
                })
                .collect();
            let (e, chosen) = day_out(&trials, &table);
            let names: Vec<String> = (chosen.iter())
                .map(|&p| format!("{:.2e}/{:.2e}", pairs[p].0, pairs[p].1))
                .collect();
            line(
                &format!("  {cname}/{mode} adaptive gammas, day-out, {sm:?}"),
                &trials,
                &e,
            );
            println!("    chosen walk/run gammas per held-out day: {names:?}");
            let b = best_all(&table);
            let e: Vec<(f64, f64)> = table.iter().map(|row| row[b]).collect();
            line(
                &format!(
                    "  {cname}/{mode} adaptive gammas {:.2e}/{:.2e}, in-sample, {sm:?}",
                    pairs[b].0, pairs[b].1
                ),
                &trials,
                &e,
            );
            // the class picks the automatic threshold's fraction
            let fpairs: Vec<(f64, f64)> = (fractions.iter())
                .flat_map(|&w| fractions.iter().map(move |&r| (w, r)))
                .collect();
            let table: Vec<Vec<(f64, f64)>> = (trials.par_iter().zip(&run))
                .map(|(t, r)| {
                    let rate = t.log.rate_hz();
                    let by_fraction: Vec<Vec<f64>> = (fractions.iter())
                        .map(|&f| {
                            AutoThreshold {
                                fraction: f,
                                ..AutoThreshold::default()
                            }
                            .thresholds(&t.stat, rate)
                            .unwrap()
                        })
                        .collect();
                    (fpairs.iter())
                        .map(|&(fw, fr)| {
                            let iw = fractions.iter().position(|&f| f == fw).unwrap();
                            let ir = fractions.iter().position(|&f| f == fr).unwrap();
                            let g = (0..r.len())
                                .map(|k| {
                                    if r[k] {
                                        by_fraction[ir][k]
                                    } else {
                                        by_fraction[iw][k]
                                    }
                                })
                                .collect();
                            armse(t, &Threshold::PerSample(g), &cfg, sm)
                        })
                        .collect()
                })
                .collect();
            let (e, chosen) = day_out(&trials, &table);
            let names: Vec<String> = (chosen.iter())
                .map(|&p| format!("{}/{}", fpairs[p].0, fpairs[p].1))
                .collect();
            line(
                &format!("  {cname}/{mode} class picks auto fraction, day-out, {sm:?}"),
                &trials,
                &e,
            );
            println!("    chosen walk/run fractions per held-out day: {names:?}");
        }
    }
    Ok(())
}
