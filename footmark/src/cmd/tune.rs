//! `footmark tune`: the F-beta-optimal zero-velocity threshold `gamma` of a detector
//! against motion-capture zero-velocity truth (paper section IV-A).

use super::common::NameFile;
use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use anyhow::{bail, Context};
use footmark_ins::detect::Detector;
use footmark_ins::tune::{
    defaults, read_labels, write_curve_csv, GammaTable, LogGrid, MocapDetector, Motion,
    OperatingPoint, Smoothing, SubjectGammas, Sweep,
};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
  footmark tune ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --speed-threshold 0.1 --beta2 0.16 \\\n    \
    --curves curves.csv --json\n  \
  footmark tune ../shared/data/pyshoe-vicon/*.mat --labels ../shared/data/pyshoe-vicon/labels.csv \\\n    \
    --table table1.md --grid --json")]
pub struct Args {
    /// IMU files with motion-capture positions (pyshoe .mat, or CSV with px, py, pz); all
    /// are pooled sample-wise for the main result
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub input: ImuInput,
    /// Motion class whose defaults apply: walk (0.1 m/s, beta2 0.16) or run (0.25 m/s, 0.4)
    #[arg(long, default_value = "walk", value_parser = footmark_ins::tune::parse_motion)]
    pub motion: Motion,
    /// Foot speed [m/s] below which the motion capture says zero velocity (default: motion's)
    #[arg(long, value_name = "MPS")]
    pub speed_threshold: Option<f64>,
    /// beta^2 of the F-beta score, below 1 favours precision (default: motion's)
    #[arg(long)]
    pub beta2: Option<f64>,
    /// Centred moving average of the capture positions over N samples (odd) before
    /// differentiation (default: none)
    #[arg(long, value_name = "N")]
    pub smoothing: Option<usize>,
    /// Detector settings preset: paper (sliding SHOE, sigma_a 0.01, sigma_w 0.00174) or
    /// pyshoe (block SHOE, sigma_a 0.00098, sigma_w 8.7e-5; the scale of G_shoe_opt)
    #[arg(long, default_value = "paper", value_parser = ["paper", "pyshoe"])]
    pub preset: String,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Search a log grid (--grid-lo .. --grid-hi) instead of every distinct threshold
    #[arg(long)]
    pub grid: bool,
    /// Smallest threshold of the log grid
    #[arg(long, default_value_t = 1e2)]
    pub grid_lo: f64,
    /// Largest threshold of the log grid
    #[arg(long, default_value_t = 1e8)]
    pub grid_hi: f64,
    /// Thresholds in the log grid
    #[arg(long, default_value_t = 601)]
    pub grid_points: usize,
    /// Write the pooled curve as CSV: gamma,precision,recall,f_beta
    #[arg(long, value_name = "CSV")]
    pub curves: Option<PathBuf>,
    /// labels.csv (trial,motion): each labelled file is also tuned with its motion's defaults
    #[arg(long, value_name = "CSV")]
    pub labels: Option<PathBuf>,
    /// Write Table I (one column per labelled trial, walk/run, means): .json, .csv or .md
    #[arg(long, value_name = "PATH", requires = "labels")]
    pub table: Option<PathBuf>,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// One file's statistic and truth, for both motions' speed thresholds when needed.
struct FileScores {
    name: String,
    statistic: Vec<f64>,
    truth: Vec<Option<bool>>,
    motion: Option<Motion>,
    /// Truth at the labelled motion's default speed threshold (for Table I).
    label_truth: Option<Vec<Option<bool>>>,
}

fn point_json(p: &OperatingPoint) -> serde_json::Value {
    json!({
        "gamma": p.gamma,
        "f_beta": p.f_beta,
        "precision": p.precision,
        "recall": p.recall,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let d = defaults(a.motion)?;
    let speed = a.speed_threshold.unwrap_or(d.speed_threshold_mps);
    let beta2 = a.beta2.unwrap_or(d.beta2);
    let smoothing = match a.smoothing {
        None => Smoothing::None,
        Some(window) => Smoothing::MovingAverage { window },
    };
    let mocap = MocapDetector::new(speed)
        .context("--speed-threshold")?
        .with_smoothing(smoothing);
    let grid = LogGrid {
        lo: a.grid_lo,
        hi: a.grid_hi,
        points: a.grid_points,
    };
    if a.grid {
        grid.gammas().context("--grid-lo/--grid-hi/--grid-points")?;
    }
    let labels = match &a.labels {
        Some(p) => Some(read_labels(p)?), // the error names the file
        None => None,
    };
    let base = if a.preset == "pyshoe" {
        Detector::pyshoe()
    } else {
        Detector::paper()
    };
    let bar = footmark_core::progress::bar(Some(a.files.len()));
    let mut files = Vec::with_capacity(a.files.len());
    let mut detector_used = None;
    for f in &a.files {
        let log = a.input.read(f)?;
        let det = a
            .det
            .build(base, log.len())
            .with_context(|| format!("detector for {}", f.display()))?;
        detector_used = Some(det);
        let truth = mocap
            .truth(&log)
            .with_context(|| format!("motion-capture truth of {}", f.display()))?;
        let name = stem(f);
        let motion = labels.as_ref().and_then(|l| l.get(&name).copied());
        let label_truth = match motion {
            Some(m) => Some(
                MocapDetector::new(defaults(m)?.speed_threshold_mps)?
                    .with_smoothing(smoothing)
                    .truth(&log)?
                    .zv,
            ),
            None => None,
        };
        files.push(FileScores {
            name,
            statistic: det.statistic(&log),
            truth: truth.zv,
            motion,
            label_truth,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();

    let optimum = |s: &Sweep| -> anyhow::Result<OperatingPoint> {
        Ok(if a.grid {
            s.grid_optimum(&grid)?
        } else {
            s.optimum()
        })
    };
    let pooled = Sweep::pooled(
        files.iter().map(|f| (&f.statistic[..], &f.truth[..])),
        beta2,
    )
    .context("pooling the trials")?;
    let best = optimum(&pooled)?;
    if let Some(path) = &a.curves {
        let pts = if a.grid {
            pooled.grid(&grid)?
        } else {
            pooled.exact()
        };
        write_curve_csv(path, &pts).name_file(path)?;
    }
    let mut per_file = Vec::new();
    for f in &files {
        let s = Sweep::new(&f.statistic, &f.truth, beta2)
            .with_context(|| format!("scoring {}", f.name))?;
        let p = optimum(&s)?;
        let mut v = point_json(&p);
        v["name"] = json!(f.name);
        v["scored"] = json!(s.scored());
        v["stationary"] = json!(s.stationary());
        per_file.push(v);
    }
    let mut table_json = serde_json::Value::Null;
    if let Some(path) = &a.table {
        let mut t = GammaTable::default();
        for f in &files {
            let (Some(m), Some(lt)) = (f.motion, &f.label_truth) else {
                eprintln!(
                    "footmark tune: {} has no label; left out of the table",
                    f.name
                );
                continue;
            };
            let s = Sweep::new(&f.statistic, lt, defaults(m)?.beta2)
                .with_context(|| format!("scoring {}", f.name))?;
            let g = optimum(&s)?.gamma;
            t.subjects.push(SubjectGammas {
                subject: f.name.clone(),
                walk: (m == Motion::Walking).then_some(g),
                run: (m == Motion::Running).then_some(g),
            });
        }
        if t.subjects.is_empty() {
            bail!(
                "no file is labelled in {}",
                a.labels
                    .as_deref()
                    .map(Path::display)
                    .map(|d| d.to_string())
                    .unwrap_or_default()
            );
        }
        t.write(path).name_file(path)?;
        table_json = t.to_json();
    }

    let v = json!({
        "files": files.len(),
        "detector": detector_used,
        "speed_threshold_mps": speed,
        "smoothing": smoothing,
        "beta2": beta2,
        "search": if a.grid { json!({"grid": grid}) } else { json!("exact") },
        "scored": pooled.scored(),
        "stationary": pooled.stationary(),
        "gamma": best.gamma,
        "f_beta": best.f_beta,
        "precision": best.precision,
        "recall": best.recall,
        "per_file": per_file,
        "table": table_json,
        "curves": a.curves.as_ref().map(|p| p.display().to_string()),
    });
    if a.json {
        print_json(&v)
    } else {
        println!(
            "{} file(s), {} scored samples ({} stationary at < {speed} m/s), beta2 = {beta2}",
            files.len(),
            pooled.scored(),
            pooled.stationary()
        );
        println!(
            "optimal gamma {:.6e}: F_beta {:.4}, precision {:.4}, recall {:.4}",
            best.gamma, best.f_beta, best.precision, best.recall
        );
        Ok(())
    }
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// How `vicon-eval --gamma fscore*` picks each trial's threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FscoreMode {
    /// Each trial's own F-beta optimum against its own motion-capture truth.
    PerTrial,
    /// One gamma for all trials, pooled sample-wise.
    Global,
    /// Each trial gets the optimum of the other trials pooled (leave-one-out).
    LeaveOneOut,
}

impl FscoreMode {
    /// Name used in `--gamma` and the JSON: fscore, fscore-global, fscore-loo.
    pub fn name(self) -> &'static str {
        match self {
            FscoreMode::PerTrial => "fscore",
            FscoreMode::Global => "fscore-global",
            FscoreMode::LeaveOneOut => "fscore-loo",
        }
    }
}

/// F-beta-tuned thresholds for pyshoe-vicon trials: per trial name, the gamma to use, and a
/// JSON summary (motions used, which trials fell back to the walking defaults).
pub struct FscoreGammas {
    pub gammas: std::collections::BTreeMap<String, f64>,
    pub summary: serde_json::Value,
}

/// Tunes `det`'s threshold on `files` (pyshoe .mat with per-sample truth). The motion of a
/// trial comes from `labels.csv` in `dir` when it is listed there, otherwise the walking
/// defaults apply (reported in `summary.unlabelled`). Each trial's truth uses its motion's
/// speed threshold; per-trial tuning uses its motion's beta2, the pooled and leave-one-out
/// modes pool all trials with the walking beta2 = 0.16 (most trials are walking or mixed).
/// Each file is checked for plausibility (warnings; errors under `strict`).
pub fn fscore_gammas(
    dir: &Path,
    files: &[PathBuf],
    det_args: &DetectorArgs,
    base: Detector,
    mode: FscoreMode,
    strict: bool,
) -> anyhow::Result<FscoreGammas> {
    use footmark_ins::tune::{leave_one_out, per_trial, pooled, Search, TrialScores};
    let labels_path = dir.join("labels.csv");
    let labels = if labels_path.is_file() {
        read_labels(&labels_path)? // the error names the file
    } else {
        Default::default()
    };
    let bar = footmark_core::progress::bar(Some(files.len()));
    let mut trials = Vec::with_capacity(files.len());
    let mut motions = Vec::with_capacity(files.len());
    let mut unlabelled = Vec::new();
    for f in files {
        let name = stem(f);
        let trial = super::common::read_trial(f, strict)?; // the error names the file
        let motion = match labels.get(&name) {
            Some(m) => *m,
            None => {
                unlabelled.push(name.clone());
                Motion::Walking
            }
        };
        let det = det_args
            .build(base, trial.log.len())
            .with_context(|| format!("detector for {}", f.display()))?;
        let truth = MocapDetector::new(defaults(motion)?.speed_threshold_mps)?
            .truth(&trial.log)
            .with_context(|| format!("motion-capture truth of {}", f.display()))?;
        trials.push(TrialScores {
            name,
            statistic: det.statistic(&trial.log),
            truth: truth.zv,
        });
        motions.push(motion);
        bar.inc(1);
    }
    bar.finish_and_clear();
    if trials.is_empty() {
        bail!("no trials to tune");
    }
    let walk_beta2 = defaults(Motion::Walking)?.beta2;
    let points: Vec<OperatingPoint> = match mode {
        FscoreMode::PerTrial => trials
            .iter()
            .zip(&motions)
            .map(|(t, m)| {
                per_trial(std::slice::from_ref(t), defaults(*m)?.beta2, Search::Exact)
                    .map(|v| v[0])
                    .with_context(|| format!("tuning {}", t.name))
            })
            .collect::<anyhow::Result<_>>()?,
        FscoreMode::Global => {
            let p = pooled(&trials, walk_beta2, Search::Exact).context("pooled tuning")?;
            vec![p; trials.len()]
        }
        FscoreMode::LeaveOneOut => {
            if trials.len() < 2 {
                bail!("leave-one-out tuning needs at least 2 trials");
            }
            leave_one_out(&trials, walk_beta2, Search::Exact).context("leave-one-out tuning")?
        }
    };
    if !unlabelled.is_empty() {
        eprintln!(
            "footmark: {} of {} trials are not in {}: tuned with the walking defaults (0.1 m/s, beta2 0.16)",
            unlabelled.len(),
            trials.len(),
            labels_path.display()
        );
    }
    let gammas = trials
        .iter()
        .zip(&points)
        .map(|(t, p)| (t.name.clone(), p.gamma))
        .collect();
    let per: Vec<_> = trials
        .iter()
        .zip(&points)
        .zip(&motions)
        .map(|((t, p), m)| {
            let mut v = point_json(p);
            v["name"] = json!(t.name);
            v["motion"] = json!(m.short_name());
            v
        })
        .collect();
    let summary = json!({
        "mode": mode.name(),
        "labels": labels_path.display().to_string(),
        "labelled": trials.len() - unlabelled.len(),
        "unlabelled": unlabelled,
        "unlabelled_defaults": "walk: speed threshold 0.1 m/s, beta2 0.16",
        "pooled_beta2": (mode != FscoreMode::PerTrial).then_some(walk_beta2),
        "global_gamma": (mode == FscoreMode::Global).then(|| points[0].gamma),
        "per_trial": per,
    });
    Ok(FscoreGammas { gammas, summary })
}
