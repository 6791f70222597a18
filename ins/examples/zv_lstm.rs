//! The learned zero-velocity detector on the 44 pyshoe-vicon trials, trained
//! leave-one-recording-day-out: for each of the three days (2017-11-22, 2017-11-27,
//! 2018-02-09) a model is trained on the other two days' trials (targets: the stored
//! `zv_shoe_opt` flags) and scored on the held-out day only (pyshoe's alignment and
//! ARMSE, footmark's EKF, with and without the RTS smoother). Options from the
//! environment: `ZV_HIDDEN`, `ZV_LAYERS`, `ZV_EPOCHS`, `ZV_LAG`, `ZV_INPUTS`
//! (invariant|axes), `ZV_SEED`.
//!
//! `cargo run --release -p footmark-ins --example zv_lstm`

use footmark_ins::adaptive::{auto_rate_hz, AutoThreshold};
use footmark_ins::detect::Detector;
use footmark_ins::ekf::{EkfConfig, Smoother};
use footmark_ins::eval::score;
use footmark_ins::learned::{train, InputSet, TrainOptions, TrainingTrial, ZvModel};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::pyshoe_vicon_trials;
use rayon::prelude::*;

/// Day index, trial name, (2D, 3D) ARMSE per rule.
type Row = (usize, String, Vec<(f64, f64)>);

const DAYS: [&str; 3] = ["2017-11-22", "2017-11-27", "2018-02-09"];

struct T {
    name: String,
    log: footmark_ins::ImuLog,
    inputs: Vec<f32>,
    target: Vec<bool>,
}

fn env<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut o = TrainOptions::default();
    o.hidden = env("ZV_HIDDEN", o.hidden);
    o.layers = env("ZV_LAYERS", o.layers);
    o.epochs = env("ZV_EPOCHS", o.epochs);
    o.lag_samples = env("ZV_LAG", o.lag_samples);
    o.seed = env("ZV_SEED", o.seed);
    match std::env::var("ZV_INPUTS").as_deref() {
        Ok("axes") => o.inputs = InputSet::Axes,
        Ok("context") => o.inputs = InputSet::Context,
        Ok("relative") => o.inputs = InputSet::Relative,
        _ => {}
    }
    eprintln!("{o:?}");
    let trials: Vec<T> = pyshoe_vicon_trials()?
        .par_iter()
        .map(|p| {
            let tr = read_pyshoe_mat(p).unwrap();
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            T {
                inputs: o.inputs.of_log(&tr.log, 200.0).unwrap(),
                target: tr.zv["zv_shoe_opt"].clone(),
                name,
                log: tr.log,
            }
        })
        .collect();
    if let Ok(path) = std::env::var("ZV_FINAL") {
        let tt: Vec<TrainingTrial> = (trials.iter())
            .map(|t| TrainingTrial {
                name: t.name.clone(),
                inputs: t.inputs.clone(),
                target: t.target.clone(),
            })
            .collect();
        let m = train(
            &tt,
            200.0,
            &o,
            serde_json::json!({ "command": "zv_lstm example" }),
            &mut |_, _| {},
        )?;
        m.save(std::path::Path::new(&path))?;
        return Ok(());
    }
    let t0 = std::time::Instant::now();
    let models: Vec<ZvModel> = DAYS
        .par_iter()
        .map(|day| {
            let tt: Vec<TrainingTrial> = (trials.iter())
                .filter(|t| !t.name.starts_with(day))
                .map(|t| TrainingTrial {
                    name: t.name.clone(),
                    inputs: t.inputs.clone(),
                    target: t.target.clone(),
                })
                .collect();
            let rec = serde_json::json!({ "held_out_day": day });
            let mut last = 0.0;
            let m = train(&tt, 200.0, &o, rec, &mut |_, l| last = l).unwrap();
            eprintln!(
                "{day}: trained, final loss {last:.4}, {:.0} s",
                t0.elapsed().as_secs_f64()
            );
            m
        })
        .collect();
    let cfg = EkfConfig::footmark();
    const LABELS: [&str; 8] = [
        "auto causal",
        "auto rts",
        "net causal",
        "net rts",
        "net|auto causal",
        "net|auto rts",
        "net&auto rts",
        "confident net else auto rts",
    ];
    let rows: Vec<Row> = trials
        .par_iter()
        .map(|t| {
            let d = DAYS.iter().position(|d| t.name.starts_with(d)).unwrap();
            let m = &models[d];
            let p = m.probabilities(&t.log).unwrap();
            let stat = Detector::paper().statistic(&t.log).unwrap();
            let g = AutoThreshold::default()
                .thresholds(&stat, auto_rate_hz(t.log.t()))
                .unwrap();
            let auto: Vec<bool> = stat.iter().zip(&g).map(|(s, g)| s < g).collect();
            let net: Vec<bool> = p.iter().map(|v| *v > 0.5).collect();
            let or: Vec<bool> = net.iter().zip(&auto).map(|(a, b)| *a || *b).collect();
            let and: Vec<bool> = net.iter().zip(&auto).map(|(a, b)| *a && *b).collect();
            let conf: Vec<bool> = (p.iter().zip(&auto))
                .map(|(p, a)| {
                    if *p > 0.8 {
                        true
                    } else if *p < 0.2 {
                        false
                    } else {
                        *a
                    }
                })
                .collect();
            let runs = [
                (&auto, Smoother::None),
                (&auto, Smoother::Rts),
                (&net, Smoother::None),
                (&net, Smoother::Rts),
                (&or, Smoother::None),
                (&or, Smoother::Rts),
                (&and, Smoother::Rts),
                (&conf, Smoother::Rts),
            ];
            let r = runs
                .iter()
                .map(|(zv, sm)| {
                    let traj =
                        footmark_ins::ekf::smoother::run_with(&t.log, zv, &cfg, *sm).unwrap();
                    let e = score(&traj.positions(), t.log.truth().unwrap()).unwrap();
                    (e.armse_2d, e.armse_3d)
                })
                .collect();
            (d, t.name.clone(), r)
        })
        .collect();
    for (_, n, r) in &rows {
        let cells: Vec<String> = r.iter().map(|(a, b)| format!("{a:.3}/{b:.3}")).collect();
        println!("{n} {}", cells.join(" "));
    }
    for (i, l) in LABELS.iter().enumerate() {
        let mut line = format!("{l:<28}");
        for f in [None, Some(0), Some(1), Some(2)] {
            let v: Vec<(f64, f64)> = (rows.iter())
                .filter(|r| f.is_none_or(|d| d == r.0))
                .map(|r| r.2[i])
                .collect();
            let n = v.len() as f64;
            let (a, b) = v.iter().fold((0.0, 0.0), |s, x| (s.0 + x.0, s.1 + x.1));
            line += &format!(
                " | {} {:.4} {:.4}",
                f.map_or("all", |d| DAYS[d]),
                a / n,
                b / n
            );
        }
        println!("{line}");
    }
    Ok(())
}
