//! `footmark train`: train a motion classifier (RBF SVM) on labelled recordings with the
//! paper's protocol, report held-out and cross-validated accuracy, save the model. The
//! pipeline is `footmark_study::train::train`; this file turns the flags into its
//! configuration.

use super::common::{print_json, ImuInput};
use anyhow::{bail, Context};
use footmark_classify::{FeatureKind, PaperProtocol, StandRule};
use footmark_study::train::{train, ClassFiles, TrainConfig};
use footmark_study::StudyError;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  D=../shared/data/pyshoe-vicon\n  footmark train --class walk=$D/2017-11-22-11-22-03.mat,$D/2017-11-22-11-22-46.mat \\\n    --class run=$D/2017-11-22-11-44-47.mat,$D/2017-11-27-11-11-24.mat --out model.json --json\n  footmark train --class walk=... --class run=... --features gait --window-s 2 --stand-speed 0.2 \\\n    --crop 0 --leave-one-trial-out --out model.json"
)]
pub struct Args {
    /// A class and its recordings: NAME=FILE[,FILE...] (repeat for each class)
    #[arg(long = "class", value_name = "NAME=FILES", required = true)]
    pub class: Vec<String>,
    /// Extra recordings used only for testing (whole trials): NAME=FILE[,FILE...]
    #[arg(long = "test-class", value_name = "NAME=FILES")]
    pub test_class: Vec<String>,
    /// Where to write the model (JSON)
    #[arg(long)]
    pub out: PathBuf,
    /// Features: paper (flattened [a, omega], z-scored), unit_vectors (pyshoe), stats,
    /// gait (peak |a|, swing time, |omega| rate of change; use with --window-s 2)
    #[arg(long, default_value = "paper", value_parser = parse_kind)]
    pub features: FeatureKind,
    /// Window length \[s\] (K = rate x this; paper: 1 s)
    #[arg(long, default_value_t = 1.0)]
    pub window_s: f64,
    /// SVM box constraint C
    #[arg(long, default_value_t = 1.0)]
    pub c: f64,
    /// RBF kernel width gamma (default: 1 / number of features, scikit-learn's 'auto')
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Grid search over these C values (comma-separated) by cross-validation
    #[arg(long, value_delimiter = ',')]
    pub grid_c: Vec<f64>,
    /// Grid search over these gamma values (comma-separated)
    #[arg(long, value_delimiter = ',')]
    pub grid_gamma: Vec<f64>,
    /// Cross-validation folds (trials are kept whole within a fold); 0 skips it
    #[arg(long, default_value_t = 3)]
    pub folds: usize,
    /// Seed of the fold shuffle
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Samples dropped at each end of a trial
    #[arg(long, default_value_t = 1000)]
    pub crop: usize,
    /// Windows per half trial (training half, test half)
    #[arg(long, default_value_t = 1000)]
    pub windows: usize,
    /// Kernel storage per binary problem [MiB] (the whole kernel matrix when it fits)
    #[arg(long, default_value_t = 1024)]
    pub cache_mib: usize,
    /// Also write the normalised training and test windows (and footmark's test
    /// predictions) to this MATLAB file, for the scikit-learn side-by-side
    #[arg(long, value_name = "FILE.mat")]
    pub export: Option<PathBuf>,
    /// Add a class `stand`: windows in which the recording's motion-capture foot moves at
    /// less than this mean speed [m/s] (0.2 is the documented choice; needs truth)
    #[arg(long, value_name = "MPS")]
    pub stand_speed: Option<f64>,
    /// Also score the classifier leave-one-trial-out: each recording's sliding windows
    /// (every 0.2 s, nothing cropped) by a model trained on the other recordings
    #[arg(long)]
    pub leave_one_trial_out: bool,
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn parse_kind(s: &str) -> Result<FeatureKind, String> {
    FeatureKind::from_name(s)
        .ok_or_else(|| format!("'{s}': expected paper, unit_vectors, stats or gait"))
}

/// Parses `NAME=FILE[,FILE...]`.
pub fn parse_class_arg(s: &str) -> anyhow::Result<(String, Vec<PathBuf>)> {
    let (name, files) = s
        .split_once('=')
        .with_context(|| format!("--class '{s}': expected NAME=FILE[,FILE...]"))?;
    let name = name.trim();
    if name.is_empty() {
        bail!("--class '{s}': empty class name");
    }
    let files: Vec<PathBuf> = files
        .split(',')
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .map(PathBuf::from)
        .collect();
    if files.is_empty() {
        bail!("--class '{s}': no files");
    }
    Ok((name.to_string(), files))
}

/// The `--class` and `--test-class` options as class file lists, checked.
fn class_files(a: &Args) -> anyhow::Result<(Vec<ClassFiles>, Vec<ClassFiles>)> {
    let mut classes: Vec<ClassFiles> = Vec::new();
    for arg in &a.class {
        let (name, files) = parse_class_arg(arg)?;
        if classes.iter().any(|c| c.name == name) {
            bail!("--class '{name}' is given twice");
        }
        classes.push(ClassFiles { name, files });
    }
    let mut tests = Vec::new();
    for arg in &a.test_class {
        let (name, files) = parse_class_arg(arg)?;
        if !classes.iter().any(|c| c.name == name) {
            bail!("--test-class '{name}' is not one of the --class names");
        }
        tests.push(ClassFiles { name, files });
    }
    Ok((classes, tests))
}

/// The flags as the library configuration, in one place.
pub fn config(a: &Args) -> anyhow::Result<TrainConfig> {
    let (classes, test_classes) = class_files(a)?;
    Ok(TrainConfig {
        classes,
        test_classes,
        out: a.out.clone(),
        features: a.features,
        window_s: a.window_s,
        c: a.c,
        gamma: a.gamma,
        grid_c: a.grid_c.clone(),
        grid_gamma: a.grid_gamma.clone(),
        folds: a.folds,
        seed: a.seed,
        protocol: PaperProtocol {
            crop: a.crop,
            windows_per_half: a.windows,
        },
        cache_mib: a.cache_mib,
        export: a.export.clone(),
        stand: match a.stand_speed {
            Some(v) if v.is_finite() && v > 0.0 => Some(StandRule {
                max_mean_speed_mps: v,
            }),
            Some(v) => bail!("--stand-speed {v}: expected a speed > 0 [m/s]"),
            None => None,
        },
        leave_one_trial_out: a.leave_one_trial_out,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let config = config(&a)?;
    let r = train(&config, &a.input).map_err(|e| match e {
        StudyError::TooFewClasses => anyhow::anyhow!("at least two --class options are needed"),
        e => e.into(),
    })?;
    if a.json {
        print_json(&serde_json::to_value(&r)?)
    } else {
        outln!("{}", r.text())
    }
}
