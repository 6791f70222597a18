//! Thresholds on the 44 real pyshoe-vicon trials: fixed gammas and the automatic
//! threshold ([`footmark_ins::adaptive::AutoThreshold`]) over a grid of its parameters,
//! scored with pyshoe's alignment and 2D ARMSE (`EkfConfig::footmark()`, pyshoe's block
//! SHOE). Prints, per setting, the mean over all trials, the 9 labelled trials, the other
//! 35 and each recording day; then two honest choices of the setting: on the labelled
//! trials (reported on the other 35), and leave-one-out over the 44 trials (each trial
//! scored with the setting that is best on the other 43).
//!
//! `cargo run --release -p footmark-ins --example real_thresholds`

use footmark_ins::adaptive::{AutoThreshold, AutoWindow};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::eval::score;
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_dir, pyshoe_vicon_trials};
use rayon::prelude::*;

struct T {
    name: String,
    labelled: bool,
    log: footmark_ins::ImuLog,
    stat: Vec<f64>,
}

fn armse(t: &T, gamma: &Threshold, cfg: &EkfConfig) -> f64 {
    let zv = decide(&t.stat, gamma).unwrap();
    let traj = ekf::run(&t.log, &zv, cfg).unwrap();
    score(&traj.positions(), t.log.truth().unwrap())
        .unwrap()
        .armse_2d
}

fn mean_where(trials: &[T], e: &[f64], f: &dyn Fn(&T) -> bool) -> f64 {
    let v: Vec<f64> = trials
        .iter()
        .zip(e)
        .filter(|(t, _)| f(t))
        .map(|(_, e)| *e)
        .collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn report(label: &str, trials: &[T], e: &[f64]) {
    let m = |f: &dyn Fn(&T) -> bool| mean_where(trials, e, f);
    println!(
        "{label:<40} all {:.4} labelled {:.4} other {:.4} 2017-11-22 {:.4} 2017-11-27 {:.4} 2018-02-09 {:.4}",
        m(&|_| true),
        m(&|t| t.labelled),
        m(&|t| !t.labelled),
        m(&|t| t.name.starts_with("2017-11-22")),
        m(&|t| t.name.starts_with("2017-11-27")),
        m(&|t| t.name.starts_with("2018-02-09")),
    );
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
                labelled: labels.contains_key(&name),
                stat: det.try_statistic(&tr.log).unwrap(),
                name,
                log: tr.log,
            }
        })
        .collect();
    for g in [1e7, 3e7, 1e8] {
        let e: Vec<f64> = trials
            .par_iter()
            .map(|t| armse(t, &Threshold::Fixed(g), &cfg))
            .collect();
        report(&format!("fixed {g:e}"), &trials, &e);
    }
    let mut grid: Vec<(AutoThreshold, Vec<f64>)> = Vec::new();
    for window in [AutoWindow::Centred, AutoWindow::Trailing] {
        for window_s in [1.0, 1.5, 2.0, 3.0] {
            for fraction in [0.15, 0.2, 0.25, 0.3, 0.35, 0.4] {
                for min_range_dec in [1.0, 2.0, 3.0] {
                    let a = AutoThreshold {
                        window_s,
                        fraction,
                        min_range_dec,
                        window,
                    };
                    let e: Vec<f64> = trials
                        .par_iter()
                        .map(|t| {
                            let g = a.thresholds(&t.stat, t.log.rate_hz()).unwrap();
                            armse(t, &Threshold::PerSample(g), &cfg)
                        })
                        .collect();
                    report(
                        &format!("auto {window:?} w {window_s} f {fraction} r {min_range_dec}"),
                        &trials,
                        &e,
                    );
                    grid.push((a, e));
                }
            }
        }
    }
    // `footmark ins FILE` with no threshold flags: the paper's sliding SHOE, footmark's EKF
    for (label, auto) in [
        ("fixed 1e7 (old default)", false),
        ("auto (new default)", true),
    ] {
        let e: Vec<f64> = trials
            .par_iter()
            .map(|t| {
                let stat = Detector::paper().try_statistic(&t.log).unwrap();
                let g = if auto {
                    Threshold::PerSample(
                        AutoThreshold::default()
                            .thresholds(&stat, t.log.rate_hz())
                            .unwrap(),
                    )
                } else {
                    Threshold::Fixed(1e7)
                };
                let p = T {
                    name: t.name.clone(),
                    labelled: t.labelled,
                    log: t.log.clone(),
                    stat,
                };
                armse(&p, &g, &cfg)
            })
            .collect();
        report(&format!("footmark ins, paper SHOE, {label}"), &trials, &e);
    }
    hybrid(&trials, &dir, &labels, &cfg)?;
    for mode in [AutoWindow::Centred, AutoWindow::Trailing] {
        let g: Vec<&(AutoThreshold, Vec<f64>)> =
            grid.iter().filter(|(a, _)| a.window == mode).collect();
        let best_on = |f: &dyn Fn(usize) -> bool| {
            g.iter()
                .min_by(|x, y| {
                    let s =
                        |e: &Vec<f64>| (0..e.len()).filter(|&i| f(i)).map(|i| e[i]).sum::<f64>();
                    s(&x.1).total_cmp(&s(&y.1))
                })
                .unwrap()
        };
        let (a, e) = best_on(&|i| trials[i].labelled);
        println!("{mode:?}: chosen on the labelled trials: {a:?}");
        report("  that setting", &trials, e);
        let loo: Vec<f64> = (0..trials.len())
            .map(|i| best_on(&|j| j != i).1[i])
            .collect();
        report("  leave-one-out choice", &trials, &loo);
    }
    Ok(())
}

/// The classifier (leave-one-out over the labelled trials) picks the automatic threshold's
/// fraction per sample (walk / run), or bounds it by the class gamma.
fn hybrid(
    trials: &[T],
    dir: &std::path::Path,
    labels: &std::collections::BTreeMap<String, footmark_ins::tune::Motion>,
    cfg: &EkfConfig,
) -> Result<(), Box<dyn std::error::Error>> {
    use footmark_ins::adaptive::MeanFilter;
    use footmark_ins::tune::{ClassGammaRule, LabelledSet, LooOptions};
    let lab: Vec<_> = labels
        .iter()
        .map(|(n, m)| {
            let t = read_pyshoe_mat(&dir.join(format!("{n}.mat"))).unwrap();
            (n.clone(), *m, t.log)
        })
        .collect();
    let set = LabelledSet::prepare(
        lab,
        LooOptions {
            rule: ClassGammaRule::ErrorOptimal,
            ..LooOptions::default()
        },
    )?;
    let fits: Vec<_> = trials
        .par_iter()
        .map(|t| set.fit(t.labelled.then_some(t.name.as_str())).unwrap())
        .collect();
    let run: Vec<Vec<bool>> = trials
        .par_iter()
        .zip(&fits)
        .map(|(t, f)| {
            match f
                .thresholds(&t.log, MeanFilter::default(), &t.name)
                .unwrap()
            {
                Threshold::PerSample(g) => g.iter().map(|&x| x == f.gamma_run).collect(),
                Threshold::Fixed(_) => vec![false; t.log.len()],
            }
        })
        .collect();
    let e: Vec<f64> = trials
        .par_iter()
        .zip(&fits)
        .zip(&run)
        .map(|((t, f), r)| {
            let g = r
                .iter()
                .map(|&r| if r { f.gamma_run } else { f.gamma_walk })
                .collect();
            armse(t, &Threshold::PerSample(g), cfg)
        })
        .collect();
    report("classifier loo, error-optimal gammas", trials, &e);
    for fw in [0.15, 0.2, 0.25] {
        for fr in [0.1, 0.15, 0.2, 0.25, 0.3] {
            let e: Vec<f64> = trials
                .par_iter()
                .zip(&run)
                .map(|(t, r)| {
                    let rate = t.log.rate_hz();
                    let aw = AutoThreshold {
                        fraction: fw,
                        ..AutoThreshold::default()
                    };
                    let ar = AutoThreshold {
                        fraction: fr,
                        ..AutoThreshold::default()
                    };
                    let gw = aw.thresholds(&t.stat, rate).unwrap();
                    let gr = ar.thresholds(&t.stat, rate).unwrap();
                    let g = (0..gw.len())
                        .map(|k| if r[k] { gr[k] } else { gw[k] })
                        .collect();
                    armse(t, &Threshold::PerSample(g), cfg)
                })
                .collect();
            report(
                &format!("classifier picks auto fraction {fw}/{fr}"),
                trials,
                &e,
            );
        }
    }
    for (label, op) in [("min", 0), ("max", 1), ("geo", 2)] {
        let e: Vec<f64> = trials
            .par_iter()
            .zip(&fits)
            .zip(&run)
            .map(|((t, f), r)| {
                let ga = AutoThreshold::default()
                    .thresholds(&t.stat, t.log.rate_hz())
                    .unwrap();
                let g = (0..ga.len())
                    .map(|k| {
                        let c = if r[k] { f.gamma_run } else { f.gamma_walk };
                        match op {
                            0 => ga[k].min(c),
                            1 => ga[k].max(c),
                            _ => (ga[k] * c).sqrt(),
                        }
                    })
                    .collect();
                armse(t, &Threshold::PerSample(g), cfg)
            })
            .collect();
        report(&format!("auto {label} class gamma"), trials, &e);
    }
    Ok(())
}
