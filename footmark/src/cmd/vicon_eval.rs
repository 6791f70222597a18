//! `footmark vicon-eval`: the INS on every pyshoe-vicon trial of a folder, scored the way
//! pyshoe scores it (heading alignment, ARMSE) and with the usual RMSE.

use super::common::print_json;
use super::detect::DetectorArgs;
use super::ins::EkfArgs;
use anyhow::{bail, Context};
use footmark_ins::detect::{Detector, Threshold};
use footmark_ins::eval::{evaluate_trial_with, stored_gamma, TrialErrors, ZvSource};
use footmark_ins::io::{read_pyshoe_mat, PyshoeTrial};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a trial's detector threshold is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GammaChoice {
    /// The trial's stored `G_<detector>_opt` (pyshoe's per-trial grid search).
    Stored,
    /// F-beta-optimal gamma against the trials' own Vicon zero-velocity truth (`footmark tune`):
    /// per trial (`fscore`), one pooled gamma (`fscore-global`) or leave-one-out (`fscore-loo`).
    Fscore(super::tune::FscoreMode),
}

impl GammaChoice {
    /// The threshold for one trial.
    pub fn threshold(&self, trial: &PyshoeTrial, det: &Detector) -> anyhow::Result<Threshold> {
        match self {
            GammaChoice::Stored => Ok(Threshold::Fixed(stored_gamma(trial, det)?)),
            GammaChoice::Fscore(m) => bail!("--gamma {} is tuned over all trials first", m.name()),
        }
    }
}

fn parse_gamma(s: &str) -> Result<GammaChoice, String> {
    match s {
        "stored" => Ok(GammaChoice::Stored),
        "fscore" => Ok(GammaChoice::Fscore(super::tune::FscoreMode::PerTrial)),
        "fscore-global" => Ok(GammaChoice::Fscore(super::tune::FscoreMode::Global)),
        "fscore-loo" => Ok(GammaChoice::Fscore(super::tune::FscoreMode::LeaveOneOut)),
        _ => Err(format!(
            "'{s}': expected stored, fscore, fscore-global or fscore-loo"
        )),
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --detector shoe --gamma stored --ekf pyshoe --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma fscore --json"
)]
pub struct Args {
    /// Folder of pyshoe-vicon .mat trials
    pub dir: PathBuf,
    /// Use each trial's stored flags: `stored` = zv_shoe_opt, or a field name (zv_ared_opt, ...)
    #[arg(long, conflicts_with = "gamma")]
    pub zv: Option<String>,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Threshold choice when recomputing the detector: stored (G_<detector>_opt), fscore
    /// (each trial's F-beta optimum vs its Vicon truth), fscore-global (one pooled gamma) or
    /// fscore-loo (tuned on the other trials); motions from DIR/labels.csv, else walking
    #[arg(long, value_parser = parse_gamma)]
    pub gamma: Option<GammaChoice>,
    #[command(flatten)]
    pub ekf: EkfArgs,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// pyshoe's own 2D ARMSE per trial from `reference-pyshoe.csv` in `dir`, when present.
fn reference(dir: &Path) -> BTreeMap<String, f64> {
    let mut m = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(dir.join("reference-pyshoe.csv")) else {
        return m;
    };
    let mut lines = text.lines();
    let Some(header) = lines.next() else {
        return m;
    };
    let Some(col) = header
        .split(',')
        .position(|h| h == "pyshoe_armse2d_zv_shoe_opt")
    else {
        return m;
    };
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if let (Some(name), Some(v)) = (f.first(), f.get(col).and_then(|v| v.parse().ok())) {
            m.insert(name.to_string(), v);
        }
    }
    m
}

fn progress(n: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let cfg = a.ekf.config()?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&a.dir)
        .with_context(|| format!("reading folder {}", a.dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no .mat trials", a.dir.display());
    }
    let zv_field = match (&a.zv, a.gamma) {
        (Some(z), _) if z == "stored" => Some("zv_shoe_opt".to_string()),
        (Some(z), _) => Some(z.clone()),
        (None, Some(_)) => None,
        (None, None) => bail!("give --zv stored, or --detector ... --gamma stored"),
    };
    let tuned = match (&zv_field, a.gamma) {
        (None, Some(GammaChoice::Fscore(m))) => Some(super::tune::fscore_gammas(
            &a.dir,
            &files,
            &a.det,
            Detector::pyshoe(),
            m,
        )?),
        _ => None,
    };
    let refs = reference(&a.dir);
    let bar = progress(files.len());
    let mut rows = Vec::new();
    let mut detector_used = None;
    for f in &files {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let trial = read_pyshoe_mat(f).with_context(|| format!("reading {}", f.display()))?;
        let source = match (&zv_field, a.gamma) {
            (Some(field), _) => ZvSource::Stored(field.clone()),
            (None, Some(choice)) => {
                let det = a.det.build(Detector::pyshoe(), trial.log.len())?;
                detector_used = Some(det);
                let gamma = match &tuned {
                    Some(t) => Threshold::Fixed(
                        *t.gammas
                            .get(&name)
                            .with_context(|| format!("no tuned gamma for {name}"))?,
                    ),
                    None => choice.threshold(&trial, &det)?,
                };
                ZvSource::Detector(det, gamma)
            }
            (None, None) => anyhow::bail!("give --zv FIELD or --gamma CHOICE"),
        };
        let e: TrialErrors = evaluate_trial_with(&trial, &source, &cfg, a.ekf.smoother())
            .with_context(|| format!("evaluating {}", f.display()))?;
        rows.push((name, e));
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = rows.len() as f64;
    let mean = |g: fn(&TrialErrors) -> f64| rows.iter().map(|(_, e)| g(e)).sum::<f64>() / n;
    let trials: Vec<_> = rows
        .iter()
        .map(|(name, e)| {
            json!({
                "name": name,
                "armse_2d": e.armse_2d,
                "armse_3d": e.armse_3d,
                "rmse_2d": e.rmse_2d,
                "rmse_3d": e.rmse_3d,
                "rmse_2d_umeyama": e.rmse_2d_umeyama,
                "pyshoe_armse_2d": refs.get(name),
            })
        })
        .collect();
    let ref_mean = (refs.len() == rows.len() && !refs.is_empty())
        .then(|| rows.iter().filter_map(|(nm, _)| refs.get(nm)).sum::<f64>() / n);
    let v = json!({
        "dir": a.dir.display().to_string(),
        "zero_velocity": match &zv_field {
            Some(f) => json!({ "stored": f }),
            None => match (&tuned, a.gamma) {
                (Some(t), Some(GammaChoice::Fscore(m))) => json!({
                    "detector": detector_used, "gamma": m.name(), "tuning": t.summary,
                }),
                _ => json!({ "detector": detector_used, "gamma": "stored" }),
            },
        },
        "ekf": cfg,
        "smoother": a.ekf.smoother(),
        "trials": trials,
        "mean_armse_2d": mean(|e| e.armse_2d),
        "mean_armse_3d": mean(|e| e.armse_3d),
        "mean_rmse_2d": mean(|e| e.rmse_2d),
        "mean_rmse_3d": mean(|e| e.rmse_3d),
        "mean_rmse_2d_umeyama": mean(|e| e.rmse_2d_umeyama),
        "pyshoe_mean_armse_2d": ref_mean,
    });
    if a.json {
        print_json(&v)
    } else {
        println!(
            "{:<24} {:>9} {:>9} {:>9} {:>9}",
            "trial", "armse2d", "armse3d", "rmse2d", "pyshoe2d"
        );
        for (name, e) in &rows {
            let r = refs
                .get(name)
                .map(|x| format!("{x:.3}"))
                .unwrap_or_default();
            println!(
                "{name:<24} {:>9.4} {:>9.4} {:>9.4} {r:>9}",
                e.armse_2d, e.armse_3d, e.rmse_2d
            );
        }
        println!(
            "{:<24} {:>9.4} {:>9.4} {:>9.4} {:>9}",
            "mean",
            mean(|e| e.armse_2d),
            mean(|e| e.armse_3d),
            mean(|e| e.rmse_2d),
            ref_mean.map(|x| format!("{x:.4}")).unwrap_or_default()
        );
        Ok(())
    }
}
