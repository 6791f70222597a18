//! `footmark train`: train a motion classifier (RBF SVM) on labelled recordings with the
//! paper's protocol, report held-out and cross-validated accuracy, save the model.

use super::common::NameFile;
use super::common::{print_json, ImuInput};
use anyhow::{bail, Context};
use footmark_classify::{
    spaced_starts, ConfusionMatrix, FeatureKind, FeatureMatrix, FeatureSpec, GridSearch, Model,
    PaperProtocol, SvmParams, WindowConfig,
};
use footmark_core::ImuLog;
use footmark_io::MatValue;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  D=../shared/data/pyshoe-vicon\n  footmark train --class walk=$D/2017-11-22-11-22-03.mat,$D/2017-11-22-11-22-46.mat \\\n    --class run=$D/2017-11-22-11-44-47.mat,$D/2017-11-27-11-11-24.mat --out model.json --json"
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
    /// Features: paper (flattened [a, omega], z-scored), unit_vectors (pyshoe), stats
    #[arg(long, default_value = "paper", value_parser = parse_kind)]
    pub features: FeatureKind,
    /// Window length [s] (K = rate x this; paper: 1 s)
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
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn parse_kind(s: &str) -> Result<FeatureKind, String> {
    FeatureKind::from_name(s).ok_or_else(|| format!("'{s}': expected paper, unit_vectors or stats"))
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

struct Trial {
    path: PathBuf,
    class: usize,
    log: ImuLog,
}

fn check_rate(log: &ImuLog, path: &Path, rate: f64) -> anyhow::Result<()> {
    let r = log.rate_hz();
    if (r - rate).abs() > 0.02 * rate {
        bail!(
            "{}: sampled at {r:.3} Hz, but the first recording is at {rate:.3} Hz (all must share one rate)",
            path.display()
        );
    }
    Ok(())
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mut classes: Vec<String> = Vec::new();
    let mut trials: Vec<Trial> = Vec::new();
    for arg in &a.class {
        let (name, files) = parse_class_arg(arg)?;
        if classes.contains(&name) {
            bail!("--class '{name}' is given twice");
        }
        classes.push(name);
        for f in files {
            let log = a.input.read(&f)?;
            trials.push(Trial {
                path: f,
                class: classes.len() - 1,
                log,
            });
        }
    }
    if classes.len() < 2 {
        bail!("at least two --class options are needed");
    }
    let mut test_trials: Vec<Trial> = Vec::new();
    for arg in &a.test_class {
        let (name, files) = parse_class_arg(arg)?;
        let class = classes
            .iter()
            .position(|c| *c == name)
            .with_context(|| format!("--test-class '{name}' is not one of the --class names"))?;
        for f in files {
            let log = a.input.read(&f)?;
            test_trials.push(Trial {
                path: f,
                class,
                log,
            });
        }
    }
    let rate = trials[0].log.rate_hz();
    for t in trials.iter().chain(&test_trials) {
        check_rate(&t.log, &t.path, rate)?;
    }
    let window = WindowConfig::from_rate(rate, a.window_s)?;
    let spec = FeatureSpec {
        kind: a.features,
        window,
    };
    let protocol = PaperProtocol {
        crop: a.crop,
        windows_per_half: a.windows,
    };
    let dim = spec.dim();
    let (mut xtr, mut xte) = (FeatureMatrix::new(dim), FeatureMatrix::new(dim));
    let (mut ytr, mut yte, mut gtr) = (Vec::new(), Vec::new(), Vec::new());
    for (ti, t) in trials.iter().enumerate() {
        let what = t.path.display().to_string();
        let (s_train, s_test) = protocol.split(t.log.len(), window.k, &what)?;
        xtr.append(&spec.extract(&t.log, &s_train));
        xte.append(&spec.extract(&t.log, &s_test));
        ytr.extend(std::iter::repeat_n(t.class, s_train.len()));
        gtr.extend(std::iter::repeat_n(ti, s_train.len()));
        yte.extend(std::iter::repeat_n(t.class, s_test.len()));
    }
    let (mut xex, mut yex) = (FeatureMatrix::new(dim), Vec::new());
    for t in &test_trials {
        let begin = a.crop.min(t.log.len());
        let end = t.log.len().saturating_sub(a.crop).max(begin);
        let s = spaced_starts(
            begin,
            end,
            window.k,
            2 * a.windows,
            &t.path.display().to_string(),
        )?;
        xex.append(&spec.extract(&t.log, &s));
        yex.extend(std::iter::repeat_n(t.class, s.len()));
    }
    let gamma = a.gamma.unwrap_or(1.0 / dim as f64);
    let mut params = SvmParams {
        c: a.c,
        gamma,
        cache_mib: a.cache_mib,
        ..SvmParams::default()
    };
    // Cross-validation (and the grid search) on normalised training windows.
    let norm = footmark_classify::Normaliser::fit(spec.kind, window.k, &xtr);
    let mut xtr_n = xtr.clone();
    norm.apply(&mut xtr_n);
    let mut grid_json = serde_json::Value::Null;
    let mut cv_accuracy = None;
    if a.folds >= 2 {
        let grid = GridSearch {
            c: if a.grid_c.is_empty() {
                vec![params.c]
            } else {
                a.grid_c.clone()
            },
            gamma: if a.grid_gamma.is_empty() {
                vec![params.gamma]
            } else {
                a.grid_gamma.clone()
            },
            folds: a.folds,
            seed: a.seed,
        };
        eprintln!(
            "cross-validating {} x {} grid cells with {} folds on {} windows",
            grid.c.len(),
            grid.gamma.len(),
            grid.folds,
            xtr_n.rows()
        );
        let r = grid.run(&xtr_n, &ytr, classes.len(), Some(&gtr), &params)?;
        params.c = r.best.c;
        params.gamma = r.best.gamma;
        cv_accuracy = r.best.accuracy;
        grid_json = serde_json::to_value(&r)?;
    }
    eprintln!(
        "training on {} windows of {} features (C = {}, gamma = {})",
        xtr.rows(),
        dim,
        params.c,
        params.gamma
    );
    let t0 = Instant::now();
    let model = Model::train(classes.clone(), spec, &xtr, &ytr, &params)?;
    let train_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let pred = model.predict(&xte)?;
    let predict_s = t1.elapsed().as_secs_f64();
    let cm = ConfusionMatrix::new(classes.clone(), &yte, &pred);
    let mut other_json = serde_json::Value::Null;
    if !test_trials.is_empty() {
        let p = model.predict(&xex)?;
        let cm2 = ConfusionMatrix::new(classes.clone(), &yex, &p);
        other_json = confusion_json(&cm2);
    }
    model.save(&a.out)?;
    if let Some(path) = &a.export {
        let mut xte_n = xte.clone();
        model.normaliser.apply(&mut xte_n);
        export_mat(
            path,
            &xtr_n_from(&model, &xtr),
            &ytr,
            &xte_n,
            &yte,
            &pred,
            &params,
        )
        .name_file(path)?;
    }
    let count = |y: &[usize]| -> serde_json::Map<String, serde_json::Value> {
        classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c.clone(), json!(y.iter().filter(|&&l| l == i).count())))
            .collect()
    };
    let v = json!({
        "model": a.out.display().to_string(),
        "classes": classes,
        "features": spec.kind.name(),
        "k": window.k,
        "rate_hz": rate,
        "dim": dim,
        "c": params.c,
        "gamma": params.gamma,
        "windows": { "train": count(&ytr), "test": count(&yte) },
        "cv_accuracy": cv_accuracy,
        "folds": a.folds,
        "grid": grid_json,
        "test": confusion_json(&cm),
        "other_trials": other_json,
        "n_support": model.svm.n_support(),
        "train_s": train_s,
        "predict_s_per_window": predict_s / xte.rows().max(1) as f64,
    });
    if a.json {
        print_json(&v)
    } else {
        println!(
            "model {} ({} classes, {} support vectors)",
            a.out.display(),
            classes.len(),
            model.svm.n_support()
        );
        println!("  training windows   {:?}", count(&ytr));
        if let Some(cv) = cv_accuracy {
            println!("  cross-validated    {:.2} %", 100.0 * cv);
        }
        println!(
            "  test accuracy      {:.2} % (mean per class {:.2} %)",
            100.0 * cm.accuracy(),
            100.0 * cm.mean_accuracy()
        );
        println!("  training time      {train_s:.2} s");
        Ok(())
    }
}

fn xtr_n_from(model: &Model, raw: &FeatureMatrix) -> FeatureMatrix {
    let mut x = raw.clone();
    model.normaliser.apply(&mut x);
    x
}

fn confusion_json(cm: &ConfusionMatrix) -> serde_json::Value {
    json!({
        "accuracy": cm.accuracy(),
        "mean_accuracy": cm.mean_accuracy(),
        "per_class_accuracy": cm.per_class_accuracy(),
        "confusion": cm.counts,
    })
}

fn mat_matrix(x: &FeatureMatrix) -> MatValue {
    // MATLAB is column-major: element (r, c) at c * rows + r.
    let (rows, cols) = (x.rows(), x.dim());
    let mut data = vec![0.0; rows * cols];
    for r in 0..rows {
        for (c, &v) in x.row(r).iter().enumerate() {
            data[c * rows + r] = v;
        }
    }
    MatValue::Double { rows, cols, data }
}

fn mat_labels(y: &[usize]) -> MatValue {
    MatValue::Int64 {
        rows: y.len(),
        cols: 1,
        data: y.iter().map(|&v| v as i64).collect(),
    }
}

fn export_mat(
    path: &Path,
    xtr: &FeatureMatrix,
    ytr: &[usize],
    xte: &FeatureMatrix,
    yte: &[usize],
    pred: &[usize],
    p: &SvmParams,
) -> std::io::Result<()> {
    let scalar = |v: f64| MatValue::Double {
        rows: 1,
        cols: 1,
        data: vec![v],
    };
    footmark_io::write_mat(
        path,
        &[
            ("train_x", mat_matrix(xtr)),
            ("train_y", mat_labels(ytr)),
            ("test_x", mat_matrix(xte)),
            ("test_y", mat_labels(yte)),
            ("footmark_pred", mat_labels(pred)),
            ("C", scalar(p.c)),
            ("gamma", scalar(p.gamma)),
        ],
    )
}
