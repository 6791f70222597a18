//! `footmark vicon-eval`: the INS on every pyshoe-vicon trial of a folder, scored the way
//! pyshoe scores it (heading alignment, ARMSE) and with the usual RMSE.

use super::common::print_json;
use super::common::read_trial;
use super::detect::DetectorArgs;
use super::ins::EkfArgs;
use anyhow::{bail, Context};
use footmark_ins::adaptive::{auto_rate_hz, AutoThreshold, MeanFilter};
use footmark_ins::detect::{Detector, Threshold};
use footmark_ins::eval::{evaluate_trial_with, stored_gamma, TrialErrors, ZvSource};
use footmark_ins::tune::{read_labels, ClassGammaRule, FittedAdaptive, LabelledSet, LooOptions};
use footmark_io::PyshoeTrial;
use rayon::prelude::*;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a trial's detector threshold is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GammaChoice {
    /// The trial's stored `G_<detector>_opt` (pyshoe's per-trial grid search; uses the
    /// trial's own truth: an oracle).
    Stored,
    /// One fixed gamma for every trial (units of the statistic).
    Value(f64),
    /// The automatic threshold from the recording itself
    /// (`footmark_ins::adaptive::AutoThreshold::default()`, no truth, no training).
    Auto,
    /// F-beta-optimal gamma against the trials' own Vicon zero-velocity truth (`footmark tune`):
    /// per trial (`fscore`), one pooled gamma (`fscore-global`) or leave-one-out (`fscore-loo`).
    Fscore(super::tune::FscoreMode),
}

impl GammaChoice {
    /// The name recorded in the JSON output.
    pub fn name(&self) -> serde_json::Value {
        match self {
            GammaChoice::Stored => json!("stored"),
            GammaChoice::Value(g) => json!(g),
            GammaChoice::Auto => json!({ "auto": AutoThreshold::default() }),
            GammaChoice::Fscore(m) => json!(m.name()),
        }
    }

    /// The threshold for one trial.
    pub fn threshold(&self, trial: &PyshoeTrial, det: &Detector) -> anyhow::Result<Threshold> {
        match self {
            GammaChoice::Stored => Ok(Threshold::Fixed(stored_gamma(trial, det)?)),
            GammaChoice::Value(g) => Ok(Threshold::Fixed(*g)),
            GammaChoice::Auto => {
                let stat = det.statistic(&trial.log)?;
                Ok(Threshold::PerSample(
                    AutoThreshold::default().thresholds(&stat, auto_rate_hz(trial.log.t()))?,
                ))
            }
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
        "auto" => Ok(GammaChoice::Auto),
        _ => match s.parse::<f64>() {
            Ok(g) if g.is_finite() && g > 0.0 => Ok(GammaChoice::Value(g)),
            _ => Err(format!(
                "'{s}': expected a positive number, stored, auto, fscore, fscore-global or fscore-loo"
            )),
        },
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --detector shoe --gamma stored --ekf pyshoe --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma fscore --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma auto --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma 1e8 --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --adaptive model.json --gamma-walk 2e7 --gamma-run 2e8 --json"
)]
pub struct Args {
    /// Folder of pyshoe-vicon .mat trials
    pub dir: PathBuf,
    /// Use each trial's stored flags: `stored` = zv_shoe_opt, or a field name (zv_ared_opt, ...)
    #[arg(long, conflicts_with = "gamma")]
    pub zv: Option<String>,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Threshold choice when recomputing the detector: a number (one gamma for every
    /// trial), auto (chosen from each recording, no truth: footmark ins's default), stored
    /// (G_<detector>_opt, an oracle), fscore (each trial's F-beta optimum vs its Vicon
    /// truth), fscore-global (one pooled gamma) or fscore-loo (tuned on the other trials);
    /// motions from DIR/labels.csv, else walking
    #[arg(long, value_parser = parse_gamma, conflicts_with = "adaptive")]
    pub gamma: Option<GammaChoice>,
    /// Adaptive threshold: a motion classifier (`footmark train`) picks gamma per sample
    /// (with --gamma-walk and --gamma-run, as `footmark ins --adaptive`); or `loo`: a
    /// walk/run classifier trained on DIR/labels.csv's trials and each class's gamma from
    /// that class's labelled trials (--class-gamma), leaving the scored trial out
    #[arg(long, value_name = "MODEL|loo", conflicts_with = "zv")]
    pub adaptive: Option<PathBuf>,
    /// With --adaptive loo: each class's gamma from its labelled trials, fscore (mean of
    /// their F-beta optima, the paper's Table I) or error-optimal (least mean 2D ARMSE)
    #[arg(long, value_enum, default_value = "fscore")]
    pub class_gamma: ClassGammaArg,
    /// Threshold while walking (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = super::common::parse_positive)]
    pub gamma_walk: Option<f64>,
    /// Threshold while running or any non-walk class (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = super::common::parse_positive)]
    pub gamma_run: Option<f64>,
    #[command(flatten)]
    pub ekf: EkfArgs,
    /// Treat plausibility warnings about the IMU data (specific force near 1 = g, rates
    /// above 35 rad/s = deg/s, gaps over 1 s) as errors
    #[arg(long)]
    pub strict: bool,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// pyshoe's own 2D ARMSE per trial (`pyshoe_process_armse2d`: pyshoe's pipeline as it is,
/// scored against the translated truth) from `reference-pyshoe.csv` in `dir`, when present.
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
        .position(|h| h == "pyshoe_process_armse2d")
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

/// `--class-gamma`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ClassGammaArg {
    /// Mean of the class's F-beta optima (paper Table I)
    Fscore,
    /// The gamma of least mean 2D ARMSE over the class's trials
    ErrorOptimal,
}

impl From<ClassGammaArg> for ClassGammaRule {
    fn from(a: ClassGammaArg) -> Self {
        match a {
            ClassGammaArg::Fscore => ClassGammaRule::Fscore,
            ClassGammaArg::ErrorOptimal => ClassGammaRule::ErrorOptimal,
        }
    }
}

/// Where the thresholds of a run come from.
enum Source {
    Gamma(GammaChoice),
    /// Classifier model, gamma walk, gamma run.
    Adaptive(PathBuf, f64, f64),
    /// Leave-one-out over the labelled trials.
    Loo(ClassGammaRule),
}

/// The labelled trials of `dir/labels.csv`, prepared for `--adaptive loo`.
fn labelled_set(
    dir: &Path,
    det: Detector,
    cfg: footmark_ins::ekf::EkfConfig,
    rule: ClassGammaRule,
    strict: bool,
) -> anyhow::Result<LabelledSet> {
    let labels_path = dir.join("labels.csv");
    let labels = read_labels(&labels_path)?;
    let mut trials = Vec::new();
    for (name, motion) in &labels {
        let p = dir.join(format!("{name}.mat"));
        let t = read_trial(&p, strict)?; // the error names the file
        trials.push((name.clone(), *motion, t.log));
    }
    let o = LooOptions {
        detector: det,
        ekf: cfg,
        rule,
        ..LooOptions::default()
    };
    LabelledSet::prepare(trials, o).with_context(|| format!("preparing {}", labels_path.display()))
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let cfg = a.ekf.config()?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(&a.dir)
        .with_context(|| a.dir.display().to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no .mat trials", a.dir.display());
    }
    let gamma = match (&a.adaptive, a.gamma_walk, a.gamma_run) {
        (Some(m), None, None) if m.as_os_str() == "loo" => Some(Source::Loo(a.class_gamma.into())),
        (Some(m), _, _) if m.as_os_str() == "loo" => {
            bail!("--adaptive loo takes its gammas from the labelled trials: drop --gamma-walk and --gamma-run")
        }
        (Some(m), Some(gw), Some(gr)) => Some(Source::Adaptive(m.clone(), gw, gr)),
        (Some(_), _, _) => bail!("--adaptive MODEL needs --gamma-walk and --gamma-run"),
        _ => a.gamma.map(Source::Gamma),
    };
    let loo = match &gamma {
        Some(Source::Loo(rule)) => {
            let det = a.det.build(Detector::pyshoe(), usize::MAX)?;
            let set = labelled_set(&a.dir, det, cfg, *rule, a.strict)?;
            // one fit without each labelled trial, and one on all of them
            let mut excl: Vec<Option<String>> =
                set.trials.iter().map(|t| Some(t.name.clone())).collect();
            excl.push(None);
            let fits: Vec<(Option<String>, FittedAdaptive)> = excl
                .into_par_iter()
                .map(|e| set.fit(e.as_deref()).map(|f| (e, f)))
                .collect::<Result<_, _>>()?;
            Some((fits, serde_json::to_value(set.options())?))
        }
        _ => None,
    };
    let zv_field = match (&a.zv, &gamma) {
        (Some(z), _) if z == "stored" => Some("zv_shoe_opt".to_string()),
        (Some(z), _) => Some(z.clone()),
        (None, Some(_)) => None,
        (None, None) => bail!("give --zv stored, --gamma CHOICE or --adaptive MODEL"),
    };
    let tuned = match (&zv_field, &gamma) {
        (None, Some(Source::Gamma(GammaChoice::Fscore(m)))) => Some(super::tune::fscore_gammas(
            &a.dir,
            &files,
            &a.det,
            Detector::pyshoe(),
            *m,
            a.strict,
        )?),
        _ => None,
    };
    let refs = reference(&a.dir);
    // the labelled motions, when the folder has labels.csv (recorded per trial)
    let labels_path = a.dir.join("labels.csv");
    let motions = if labels_path.is_file() {
        read_labels(&labels_path)?
    } else {
        BTreeMap::new()
    };
    let bar = footmark_core::progress::bar(Some(files.len()));
    let mut rows = Vec::new();
    let mut detector_used = None;
    let mut loo_rows = Vec::new();
    for f in &files {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let trial = read_trial(f, a.strict)?; // the error names the file
        let source = match (&zv_field, &gamma) {
            (Some(field), _) => ZvSource::Stored(field.clone()),
            (None, Some(Source::Adaptive(m, gw, gr))) => {
                let det = a.det.build(Detector::pyshoe(), trial.log.len())?;
                detector_used = Some(det);
                let what = f.display().to_string();
                let g = super::classify::adaptive_threshold(m, &trial.log, *gw, *gr, &what)?;
                ZvSource::Detector(det, g)
            }
            (None, Some(Source::Loo(_))) => {
                let det = a.det.build(Detector::pyshoe(), trial.log.len())?;
                detector_used = Some(det);
                let fits = &loo.as_ref().context("leave-one-out fits")?.0;
                let fit = fits
                    .iter()
                    .find(|(e, _)| e.as_deref() == Some(name.as_str()))
                    .or_else(|| fits.iter().find(|(e, _)| e.is_none()))
                    .map(|(_, f)| f)
                    .context("no leave-one-out fit")?;
                let what = f.display().to_string();
                let g = fit.thresholds(&trial.log, MeanFilter::default(), &what)?;
                loo_rows.push(json!({
                    "name": name, "gamma_walk": fit.gamma_walk, "gamma_run": fit.gamma_run,
                    "trained_on": fit.trained_on.len(),
                }));
                ZvSource::Detector(det, g)
            }
            (None, Some(Source::Gamma(choice))) => {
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
    let loo_options = loo.as_ref().map(|l| l.1.clone());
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
                "motion": motions.get(name).map(|m| m.name()),
            })
        })
        .collect();
    let ref_mean = (refs.len() == rows.len() && !refs.is_empty())
        .then(|| rows.iter().filter_map(|(nm, _)| refs.get(nm)).sum::<f64>() / n);
    let v = json!({
        "dir": a.dir.display().to_string(),
        "zero_velocity": match &zv_field {
            Some(f) => json!({
                "stored": f, "threshold_source": "stored flags (oracle)", "oracle": true,
            }),
            None => match (&tuned, &gamma) {
                (Some(t), Some(Source::Gamma(c))) => json!({
                    "detector": detector_used, "gamma": c.name(), "tuning": t.summary,
                    "threshold_source": "fscore",
                    // per trial and pooled over all trials, each trial's own truth is used
                    "oracle": !matches!(c, GammaChoice::Fscore(super::tune::FscoreMode::LeaveOneOut)),
                }),
                (_, Some(Source::Adaptive(m, gw, gr))) => json!({
                    "detector": detector_used, "gamma": "adaptive",
                    "threshold_source": "adaptive", "oracle": false,
                    "adaptive": { "model": m.display().to_string(), "gamma_walk": gw, "gamma_run": gr },
                }),
                (_, Some(Source::Loo(rule))) => json!({
                    "detector": detector_used, "gamma": "adaptive",
                    "threshold_source": "adaptive-loo", "oracle": false,
                    "adaptive": {
                        "class_gamma": rule,
                        "options": loo_options,
                        "per_trial": loo_rows,
                    },
                }),
                (_, Some(Source::Gamma(c))) => json!({
                    "detector": detector_used, "gamma": c.name(),
                    "threshold_source": match c {
                        GammaChoice::Stored => "stored gamma (oracle)",
                        GammaChoice::Value(_) => "fixed",
                        GammaChoice::Auto => "auto",
                        GammaChoice::Fscore(_) => "fscore",
                    },
                    "oracle": matches!(c, GammaChoice::Stored),
                }),
                _ => serde_json::Value::Null,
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
