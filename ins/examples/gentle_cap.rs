//! The gentle-motion cap of the automatic threshold ([`footmark_ins::adaptive::GentleCap`])
//! on the 44 real pyshoe-vicon trials: a grid of its two parameters (and the rule without
//! it), scored with pyshoe's alignment and 2D ARMSE (`EkfConfig::footmark()`, pyshoe's
//! block SHOE, as `footmark vicon-eval --gamma auto`). Prints per setting the mean over all
//! trials, the 9 labelled ones, the other 35, each recording day and the two folds of a
//! split fixed before any result was seen (trials sorted by name: fold A = even positions,
//! fold B = odd); then two held-out figures: 2-fold (each fold scored with the setting best
//! on the other) and leave-one-out (each trial with the setting best on the other 43).
//!
//! `cargo run --release -p footmark-ins --example gentle_cap`

use footmark_ins::adaptive::{AutoThreshold, GentleCap};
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

fn armse(t: &T, a: &AutoThreshold, cfg: &EkfConfig) -> f64 {
    let g = a.thresholds(&t.stat, t.log.rate_hz()).unwrap();
    let zv = decide(&t.stat, &Threshold::PerSample(g)).unwrap();
    let traj = ekf::run(&t.log, &zv, cfg).unwrap();
    score(&traj.positions(), t.log.truth().unwrap())
        .unwrap()
        .armse_2d
}

fn mean_of(e: &[f64], keep: impl Fn(usize) -> bool) -> f64 {
    let v: Vec<f64> = (0..e.len()).filter(|&i| keep(i)).map(|i| e[i]).collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn report(label: &str, t: &[T], e: &[f64]) {
    let day = |d: &str| mean_of(e, |i| t[i].name.starts_with(d));
    println!(
        "{label:<28} all {:.4} labelled {:.4} other {:.4} 2017-11-22 {:.4} 2017-11-27 {:.4} 2018-02-09 {:.4} fold-A {:.4} fold-B {:.4}",
        mean_of(e, |_| true),
        mean_of(e, |i| t[i].labelled),
        mean_of(e, |i| !t[i].labelled),
        day("2017-11-22"),
        day("2017-11-27"),
        day("2018-02-09"),
        mean_of(e, |i| i % 2 == 0),
        mean_of(e, |i| i % 2 == 1),
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = pyshoe_vicon_dir()?;
    let labels = footmark_ins::tune::read_labels(&dir.join("labels.csv"))?;
    let det = Detector::pyshoe();
    let cfg = EkfConfig::footmark();
    let mut trials: Vec<T> = pyshoe_vicon_trials()?
        .par_iter()
        .map(|p| {
            let tr = read_pyshoe_mat(p).unwrap();
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            T {
                labelled: labels.contains_key(&name),
                stat: det.statistic(&tr.log).unwrap(),
                name,
                log: tr.log,
            }
        })
        .collect();
    trials.sort_by(|a, b| a.name.cmp(&b.name));
    let mut grid: Vec<(String, Vec<f64>)> = Vec::new();
    let mut settings = vec![None];
    for range_dec in [3.5, 4.0, 4.5, 5.0, 5.5, 6.0] {
        for cap_dec in [1.0, 1.5, 2.0, 2.5, 3.0] {
            settings.push(Some(GentleCap { range_dec, cap_dec }));
        }
    }
    for gentle in settings {
        let a = AutoThreshold {
            gentle,
            ..AutoThreshold::default()
        };
        let e: Vec<f64> = trials.par_iter().map(|t| armse(t, &a, &cfg)).collect();
        let label = match gentle {
            None => "no cap".to_string(),
            Some(g) => format!("range {} cap {}", g.range_dec, g.cap_dec),
        };
        report(&label, &trials, &e);
        grid.push((label, e));
    }
    let best_on = |keep: &dyn Fn(usize) -> bool| {
        grid.iter()
            .min_by(|x, y| mean_of(&x.1, keep).total_cmp(&mean_of(&y.1, keep)))
            .unwrap()
    };
    let (on_a, on_b) = (best_on(&|i| i % 2 == 0), best_on(&|i| i % 2 == 1));
    println!("chosen on fold A: {}; on fold B: {}", on_a.0, on_b.0);
    let cv: Vec<f64> = (0..trials.len())
        .map(|i| if i % 2 == 0 { on_b.1[i] } else { on_a.1[i] })
        .collect();
    report("2-fold held-out", &trials, &cv);
    let loo: Vec<f64> = (0..trials.len())
        .map(|i| best_on(&|j| j != i).1[i])
        .collect();
    report("leave-one-out", &trials, &loo);
    Ok(())
}
