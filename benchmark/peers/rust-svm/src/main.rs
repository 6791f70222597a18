//! linfa-svm, smartcore and footmark's own SMO (RBF C-SVC, binary walk/run) on exactly
//! the windows that `footmark train --export` wrote and scikit-learn's `svc.py` reads.
//!
//! Usage: `footmark-peer-rust-svm WINDOWS.mat --impl footmark|linfa|smartcore
//!         [--train-stride M] [--test-stride M] [--single N] [--threads T]`
//!
//! - `--train-stride M`: train on every M-th training window (default 1: all of them),
//!   for implementations too slow for the whole set. Rows are in trial order, so every
//!   trial keeps 1/M of its windows.
//! - `--test-stride M`: predict every M-th test window (default 1).
//! - `--single N`: one-window predictions timed for the median (default 200).
//! - `--no-shrinking`: linfa's shrinking off (default on, as libsvm).
//! - `--threads T`: rayon threads (default 1; linfa and smartcore are single-threaded,
//!   as scikit-learn's libsvm is, so one thread compares like with like).
//!
//! Prints one JSON object on stdout: fit time \[s\], support vectors, per-window batch and
//! single prediction times \[s\], test accuracy, and the agreement with footmark's exported
//! test predictions (only when trained on the whole training set).

use anyhow::{bail, Context, Result};
use footmark_classify::{FeatureMatrix, Svm, SvmParams};
use std::path::PathBuf;
use std::time::Instant;

/// The windows of one export, row-major.
struct Windows {
    dim: usize,
    train_x: Vec<f64>,
    train_y: Vec<usize>,
    test_x: Vec<f64>,
    test_y: Vec<usize>,
    footmark_pred: Vec<usize>,
    c: f64,
    gamma: f64,
}

fn read_windows(path: &PathBuf) -> Result<Windows> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let mat = matfile::MatFile::parse(&bytes[..])
        .map_err(|e| anyhow::anyhow!("{}: not a MATLAB level-5 file: {e}", path.display()))?;
    // (rows, cols, row-major values)
    let get = |name: &str| -> Result<(usize, usize, Vec<f64>)> {
        let a = mat
            .find_by_name(name)
            .with_context(|| format!("{}: no array '{name}'", path.display()))?;
        let size = a.size();
        if size.len() != 2 {
            bail!("{}: '{name}' is not a 2-D matrix", path.display());
        }
        let (r, c) = (size[0], size[1]);
        let col_major: Vec<f64> = match a.data() {
            matfile::NumericData::Double { real, .. } => real.clone(),
            matfile::NumericData::Int64 { real, .. } => real.iter().map(|&v| v as f64).collect(),
            _ => bail!("{}: '{name}' is neither double nor int64", path.display()),
        };
        if col_major.len() != r * c {
            bail!(
                "{}: '{name}' has {} values for {r} x {c}",
                path.display(),
                col_major.len()
            );
        }
        let mut row_major = vec![0.0; r * c];
        for j in 0..c {
            for i in 0..r {
                row_major[i * c + j] = col_major[j * r + i];
            }
        }
        Ok((r, c, row_major))
    };
    let labels = |name: &str| -> Result<Vec<usize>> {
        let (_, _, v) = get(name)?;
        v.iter()
            .map(|&x| {
                if x >= 0.0 && x.fract() == 0.0 {
                    Ok(x as usize)
                } else {
                    bail!("{}: '{name}' holds a non-label value {x}", path.display())
                }
            })
            .collect()
    };
    let (ntr, dim, train_x) = get("train_x")?;
    let (nte, dte, test_x) = get("test_x")?;
    if dte != dim {
        bail!(
            "{}: train_x has {dim} columns, test_x {dte}",
            path.display()
        );
    }
    let w = Windows {
        dim,
        train_x,
        train_y: labels("train_y")?,
        test_x,
        test_y: labels("test_y")?,
        footmark_pred: labels("footmark_pred")?,
        c: get("C")?.2[0],
        gamma: get("gamma")?.2[0],
    };
    if w.train_y.len() != ntr || w.test_y.len() != nte || w.footmark_pred.len() != nte {
        bail!("{}: label counts do not match the rows", path.display());
    }
    if w.train_y.iter().chain(&w.test_y).any(|&l| l > 1) {
        bail!(
            "{}: this benchmark is binary (labels 0 and 1)",
            path.display()
        );
    }
    Ok(w)
}

/// Rows `0, m, 2m, ...` of a row-major matrix and their labels.
fn strided(x: &[f64], y: &[usize], dim: usize, m: usize) -> (Vec<f64>, Vec<usize>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for (r, &l) in y.iter().enumerate().step_by(m.max(1)) {
        xs.extend_from_slice(&x[r * dim..(r + 1) * dim]);
        ys.push(l);
    }
    (xs, ys)
}

/// CPU time of this process (all threads) \[s\]: less sensitive than wall time to other
/// work on a shared machine.
fn cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

/// Wall and CPU time of `f` \[s\].
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c0, t0) = (cpu_s(), Instant::now());
    let v = f();
    (v, t0.elapsed().as_secs_f64(), cpu_s() - c0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else {
        v[v.len() / 2]
    }
}

/// What one implementation measured.
struct Measured {
    version: &'static str,
    fit_s: f64,
    fit_cpu_s: f64,
    n_support: Option<usize>,
    pred: Vec<usize>,
    batch_s: f64,
    batch_cpu_s: f64,
    single_s: Vec<f64>,
    notes: String,
}

/// Inputs of one run (already strided).
struct Problem<'a> {
    dim: usize,
    xtr: &'a [f64],
    ytr: &'a [usize],
    xte: &'a [f64],
    nte: usize,
    c: f64,
    gamma: f64,
    tol: f64,
    n_single: usize,
    /// linfa only: its `shrinking` option (libsvm's default is on).
    shrinking: bool,
}

fn run_footmark(p: &Problem) -> Result<Measured> {
    let x = FeatureMatrix::from_data(p.dim, p.xtr.to_vec()).context("train matrix")?;
    let xte = FeatureMatrix::from_data(p.dim, p.xte.to_vec()).context("test matrix")?;
    let params = SvmParams {
        c: p.c,
        gamma: p.gamma,
        tol: p.tol,
        ..SvmParams::default()
    };
    let (svm, fit_s, fit_cpu_s) = timed(|| Svm::train(&x, p.ytr, 2, &params));
    let svm = svm?;
    let (pred, batch_s, batch_cpu_s) = timed(|| svm.predict(&xte));
    let pred = pred?;
    let mut single_s = Vec::new();
    for r in 0..p.n_single.min(p.nte) {
        let t0 = Instant::now();
        std::hint::black_box(svm.predict_one(std::hint::black_box(xte.row(r)))?);
        single_s.push(t0.elapsed().as_secs_f64());
    }
    Ok(Measured {
        version: "footmark-ins (workspace)",
        fit_s,
        fit_cpu_s,
        n_support: Some(svm.n_support()),
        pred,
        batch_s,
        batch_cpu_s,
        single_s,
        notes: "own SMO, WSS3, f32 kernel; cache 1024 MiB".into(),
    })
}

fn run_linfa(p: &Problem) -> Result<Measured> {
    use linfa::prelude::*;
    use linfa_svm::Svm as LSvm;
    use ndarray::{Array1, Array2};
    let n = p.ytr.len();
    let records = Array2::from_shape_vec((n, p.dim), p.xtr.to_vec())?;
    // run (label 1) is the positive class.
    let targets: Array1<bool> = p.ytr.iter().map(|&l| l == 1).collect();
    let data = Dataset::new(records, targets);
    let test = Array2::from_shape_vec((p.nte, p.dim), p.xte.to_vec())?;
    // linfa's Gaussian kernel is exp(-|x - z|^2 / eps): eps = 1 / gamma. libsvm and
    // scikit-learn shrink by default; so do we here unless --no-shrinking.
    let (model, fit_s, fit_cpu_s) = timed(|| {
        LSvm::<f64, bool>::params()
            .pos_neg_weights(p.c, p.c)
            .gaussian_kernel(1.0 / p.gamma)
            .eps(p.tol)
            .shrinking(p.shrinking)
            .fit(&data)
    });
    let model = model?;
    let (pred_b, batch_s, batch_cpu_s) = timed(|| model.predict(&test));
    let pred = pred_b.iter().map(|&b| usize::from(b)).collect();
    let mut single_s = Vec::new();
    for r in 0..p.n_single.min(p.nte) {
        let row = test.row(r);
        let t0 = Instant::now();
        std::hint::black_box(model.predict(std::hint::black_box(row)));
        single_s.push(t0.elapsed().as_secs_f64());
    }
    Ok(Measured {
        version: "linfa-svm 0.7.2",
        fit_s,
        fit_cpu_s,
        n_support: Some(model.nsupport()),
        pred,
        batch_s,
        batch_cpu_s,
        single_s,
        notes: format!(
            "dense f64 kernel matrix (n x n), shrinking {}; solver: {model}",
            if p.shrinking { "on" } else { "off" }
        ),
    })
}

fn run_smartcore(p: &Problem) -> Result<Measured> {
    use smartcore::linalg::basic::matrix::DenseMatrix;
    use smartcore::svm::svc::{SVCParameters, SVC};
    use smartcore::svm::Kernels;
    let n = p.ytr.len();
    if n < p.dim {
        // Its optimizer copies `take(n_samples)` values of each row (0.4.10, svc.rs
        // `optimize`), which silently truncates rows longer than the sample count.
        bail!(
            "smartcore 0.4.10 truncates feature rows to the number of training samples: \
             {n} samples < {} features; use a smaller --train-stride",
            p.dim
        );
    }
    let x = DenseMatrix::new(n, p.dim, p.xtr.to_vec(), false)
        .map_err(|e| anyhow::anyhow!("train matrix: {e}"))?;
    let y: Vec<i32> = p.ytr.iter().map(|&l| l as i32).collect();
    let test = DenseMatrix::new(p.nte, p.dim, p.xte.to_vec(), false)
        .map_err(|e| anyhow::anyhow!("test matrix: {e}"))?;
    let singles: Vec<DenseMatrix<f64>> = (0..p.n_single.min(p.nte))
        .map(|r| {
            DenseMatrix::new(1, p.dim, p.xte[r * p.dim..(r + 1) * p.dim].to_vec(), false)
                .map_err(|e| anyhow::anyhow!("test row {r}: {e}"))
        })
        .collect::<Result<_>>()?;
    let params = SVCParameters::default()
        .with_c(p.c)
        .with_tol(p.tol)
        .with_kernel(Kernels::rbf().with_gamma(p.gamma))
        .with_seed(Some(0));
    let (model, fit_s, fit_cpu_s) = timed(|| SVC::fit(&x, &y, &params));
    let model = model.map_err(|e| anyhow::anyhow!("smartcore fit: {e}"))?;
    let (pred_f, batch_s, batch_cpu_s) = timed(|| model.predict(&test));
    let pred_f = pred_f.map_err(|e| anyhow::anyhow!("smartcore predict: {e}"))?;
    let pred = pred_f.iter().map(|&v| usize::from(v > 0.5)).collect();
    let mut single_s = Vec::new();
    for s in &singles {
        let t0 = Instant::now();
        std::hint::black_box(
            model
                .predict(std::hint::black_box(s))
                .map_err(|e| anyhow::anyhow!("smartcore predict: {e}"))?,
        );
        single_s.push(t0.elapsed().as_secs_f64());
    }
    Ok(Measured {
        version: "smartcore 0.4.10",
        fit_s,
        fit_cpu_s,
        n_support: None,
        pred,
        batch_s,
        batch_cpu_s,
        single_s,
        notes: "LASVM-style online solver, 2 epochs (default), seed 0; \
                support vector count not exposed by its API"
            .into(),
    })
}

/// Command-line options (see the crate docs).
struct Args {
    path: PathBuf,
    which: String,
    train_stride: usize,
    test_stride: usize,
    n_single: usize,
    threads: usize,
    shrinking: bool,
}

impl Args {
    fn parse() -> Result<Self> {
        let mut args = std::env::args().skip(1);
        let mut path = None;
        let mut which = String::from("footmark");
        let (mut train_stride, mut test_stride, mut n_single, mut threads) = (1, 1, 200, 1);
        let mut shrinking = true;
        while let Some(a) = args.next() {
            let mut value = |name: &str| -> Result<String> {
                args.next().with_context(|| format!("{name} needs a value"))
            };
            let num = |name: &str, v: String| -> Result<usize> {
                v.parse()
                    .with_context(|| format!("{name}: '{v}' is not a whole number"))
            };
            match a.as_str() {
                "--impl" => which = value("--impl")?,
                "--train-stride" => train_stride = num("--train-stride", value("--train-stride")?)?,
                "--test-stride" => test_stride = num("--test-stride", value("--test-stride")?)?,
                "--single" => n_single = num("--single", value("--single")?)?,
                "--threads" => threads = num("--threads", value("--threads")?)?,
                "--no-shrinking" => shrinking = false,
                s if s.starts_with("--") => bail!("unknown option {s}"),
                _ => path = Some(PathBuf::from(a)),
            }
        }
        let path = path.context("usage: footmark-peer-rust-svm WINDOWS.mat --impl NAME")?;
        if train_stride == 0 || test_stride == 0 || threads == 0 {
            bail!("--train-stride, --test-stride and --threads must be >= 1");
        }
        Ok(Self {
            path,
            which,
            train_stride,
            test_stride,
            n_single,
            threads,
            shrinking,
        })
    }
}

fn main() -> Result<()> {
    let a = Args::parse()?;
    rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build_global()
        .context("rayon pool")?;
    let w = read_windows(&a.path)?;
    let (xtr, ytr) = strided(&w.train_x, &w.train_y, w.dim, a.train_stride);
    let (xte, yte) = strided(&w.test_x, &w.test_y, w.dim, a.test_stride);
    let fpred: Vec<usize> = w
        .footmark_pred
        .iter()
        .copied()
        .step_by(a.test_stride)
        .collect();
    let p = Problem {
        dim: w.dim,
        xtr: &xtr,
        ytr: &ytr,
        xte: &xte,
        nte: yte.len(),
        c: w.c,
        gamma: w.gamma,
        tol: 1e-3,
        n_single: a.n_single,
        shrinking: a.shrinking,
    };
    eprintln!(
        "{}: training on {} windows of {} features, testing on {} (C = {}, gamma = {})",
        a.which,
        ytr.len(),
        w.dim,
        yte.len(),
        w.c,
        w.gamma
    );
    let m = match a.which.as_str() {
        "footmark" => run_footmark(&p)?,
        "linfa" => run_linfa(&p)?,
        "smartcore" => run_smartcore(&p)?,
        other => bail!("--impl {other}: expected footmark, linfa or smartcore"),
    };
    let out = report(&a, &p, m, &yte, &fpred);
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}

/// The JSON report of measurement `m` of problem `p`: `yte` the test labels, `fpred`
/// footmark's exported predictions of the same windows.
fn report(a: &Args, p: &Problem, m: Measured, yte: &[usize], fpred: &[usize]) -> serde_json::Value {
    let correct = m.pred.iter().zip(yte).filter(|(a, b)| a == b).count();
    let agree = m.pred.iter().zip(fpred).filter(|(a, b)| a == b).count();
    let nte = yte.len().max(1) as f64;
    serde_json::json!({
        "impl": a.which,
        "version": m.version,
        "notes": m.notes,
        "threads": a.threads,
        "train_windows": p.ytr.len(),
        "train_stride": a.train_stride,
        "test_windows": yte.len(),
        "features": p.dim,
        "C": p.c,
        "gamma": p.gamma,
        "tol": p.tol,
        "fit_s": m.fit_s,
        "fit_cpu_s": m.fit_cpu_s,
        "n_support": m.n_support,
        "predict_batch_s_per_window": m.batch_s / nte,
        "predict_batch_cpu_s_per_window": m.batch_cpu_s / nte,
        "predict_single_median_s": median(m.single_s),
        "test_accuracy": correct as f64 / nte,
        "agreement_with_footmark_export": (a.train_stride == 1).then(|| agree as f64 / nte),
    })
}
