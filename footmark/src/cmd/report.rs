//! `footmark report`: figures, tables, report PDF and index.html from a results folder.

use super::common::print_json;
use super::common::NameFile;
use anyhow::{bail, Context};
use footmark_ins::tune::defaults;
use footmark_reports::fscore::{read_curves_csv, ThresholdSweep};
use footmark_reports::report::{write_report, ReportInput, ReportOutput};
use footmark_reports::tables::{SubjectGamma, Table2Row, ViconEvalRow, ViconEvalSet};
use footmark_reports::{InsVariant, Motion};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Reads every *.json and *.csv in RESULTS_DIR and recognises by content:\n  \
                  report-input.json (the full report input, as `footmark demo` writes it),\n  \
                  `footmark vicon-eval --json` output (per-trial error table and the ARMSE chart),\n  \
                  `footmark tune --json` output: `table.subjects` (Table I), `sweeps`, and the\n    \
                  `--curves` CSV it names (Fig. 5c, 5d; walk or run by its speed threshold),\n  \
                  curve CSVs (gamma,precision,recall,f_beta; `run` in the name = running),\n  \
                  benchmark output with `table2` (Table II).\n\
                  --trial FILE.mat adds Fig. 5a and 5b of a real trial: the INS with the detector\n\
                  and gamma of the walking tune result against its Vicon truth.\n\n\
                  Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json > out/real/vicon-eval.json\n  \
                  footmark report out/real --out out/real/report\n  footmark report out/demo/results --out out/demo/report --json"
)]
pub struct Args {
    /// Folder of result JSON (and curve CSV) files
    pub results_dir: PathBuf,
    /// Output folder (figures/, tables/, report.pdf, index.html)
    #[arg(long)]
    pub out: PathBuf,
    /// A pyshoe-vicon trial (.mat) to draw Fig. 5a (Vicon vs INS) and 5b (foot speed) of
    #[arg(long, value_name = "MAT")]
    pub trial: Option<PathBuf>,
    /// Threshold for --trial (default: the walking tune result's gamma)
    #[arg(long, value_name = "G")]
    pub trial_gamma: Option<f64>,
    /// PNG resolution [pixels per pt]
    #[arg(long, default_value_t = 2.0)]
    pub png_scale: f32,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// A tune result's detector, threshold and truth settings (for `--trial`).
#[derive(Debug, Clone, Copy)]
pub struct TuneResult {
    pub detector: footmark_ins::detect::Detector,
    pub gamma: f64,
    pub speed_threshold_mps: f64,
    pub motion: Motion,
}

/// The report input gathered from a results folder, and the walking tune result in it.
pub struct Collected {
    pub input: ReportInput,
    pub walk_tune: Option<TuneResult>,
}

/// The motion whose default speed threshold is nearest to `mps`.
fn motion_of_speed(mps: f64) -> anyhow::Result<Motion> {
    let walk = defaults(Motion::Walking)?.speed_threshold_mps;
    let run = defaults(Motion::Running)?.speed_threshold_mps;
    Ok(if (mps - run).abs() < (mps - walk).abs() {
        Motion::Running
    } else {
        Motion::Walking
    })
}

fn file_stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// True when `p` is a curve CSV (`footmark tune --curves` header; only the first line
/// is read).
fn is_curve_csv(p: &Path) -> bool {
    use std::io::BufRead;
    let mut first = String::new();
    std::fs::File::open(p)
        .map(|f| std::io::BufReader::new(f).read_line(&mut first).is_ok())
        .unwrap_or(false)
        && first.trim() == "gamma,precision,recall,f_beta"
}

/// Builds the report input from the files of `dir` (sorted by name, so the result does
/// not depend on directory order).
pub fn collect(dir: &Path) -> anyhow::Result<Collected> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| dir.display().to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "csv"))
        .collect();
    files.sort();
    let base = dir.join("report-input.json");
    let mut input = if base.is_file() {
        footmark_reports::report::read_input(&base)?
    } else {
        ReportInput {
            title: format!("footmark report: {}", dir.display()),
            ..ReportInput::default()
        }
    };
    if input.version.is_empty() {
        input.version = env!("CARGO_PKG_VERSION").to_string();
    }
    let mut known = usize::from(base.is_file());
    let mut used_csv: Vec<PathBuf> = Vec::new();
    let mut walk_tune = None;
    for f in files
        .iter()
        .filter(|f| **f != base && f.extension().is_some_and(|x| x == "json"))
    {
        let text = std::fs::read_to_string(f).with_context(|| f.display().to_string())?;
        let v: Value =
            serde_json::from_str(&text).with_context(|| format!("{}: not JSON", f.display()))?;
        let used = absorb(&mut input, &v, f, dir, &mut used_csv, &mut walk_tune)
            .with_context(|| f.display().to_string())?;
        if used.is_empty() {
            eprintln!(
                "footmark report: {}: no known result in it, ignored",
                f.display()
            );
        } else {
            known += 1;
            input
                .inputs
                .push(format!("{} ({})", f.display(), used.join(", ")));
        }
    }
    for f in files
        .iter()
        .filter(|f| f.extension().is_some_and(|x| x == "csv"))
    {
        if used_csv.iter().any(|u| same_file(u, f)) || !is_curve_csv(f) {
            continue;
        }
        let stem = file_stem(f);
        let motion = if stem.contains("run") {
            Motion::Running
        } else {
            Motion::Walking
        };
        let beta2 = defaults(motion)?.beta2;
        input.sweeps.push(read_curves_csv(f, &stem, motion, beta2)?);
        input.inputs.push(format!(
            "{} (threshold sweep, {})",
            f.display(),
            motion.short_name()
        ));
        known += 1;
    }
    if known == 0 {
        bail!(
            "{}: no known result files (report-input.json, vicon-eval, tune or benchmark JSON, curve CSV)",
            dir.display()
        );
    }
    Ok(Collected { input, walk_tune })
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// The label of a vicon-eval run from its `zero_velocity` field: `stored zv_shoe_opt`,
/// `shoe, γ fscore`, ...
fn vicon_label(v: &Value, file: &Path) -> String {
    let zv = &v["zero_velocity"];
    if let Some(f) = zv.get("stored").and_then(Value::as_str) {
        return format!("stored {f}");
    }
    match (
        zv.get("detector")
            .and_then(|d| d.get("kind"))
            .and_then(Value::as_str),
        zv.get("gamma").and_then(Value::as_str),
    ) {
        (Some(d), Some(g)) => format!("{d}, γ {g}"),
        (None, Some(g)) => format!("γ {g}"),
        _ => file_stem(file),
    }
}

/// Takes what it recognises from one result object of `file`; returns what it took.
fn absorb(
    input: &mut ReportInput,
    v: &Value,
    file: &Path,
    dir: &Path,
    used_csv: &mut Vec<PathBuf>,
    walk_tune: &mut Option<TuneResult>,
) -> anyhow::Result<Vec<&'static str>> {
    let mut used = Vec::new();
    let is_vicon = v
        .get("trials")
        .and_then(Value::as_array)
        .and_then(|a| a.first())
        .is_some_and(|t| t.get("armse_2d").is_some());
    if is_vicon {
        let trials: Vec<ViconEvalRow> =
            serde_json::from_value(v["trials"].clone()).context("field `trials`")?;
        if let Some(d) = v.get("dir").and_then(Value::as_str) {
            let line = format!("motion-capture trials: {d}");
            if !input.inputs.contains(&line) {
                input.inputs.push(line);
            }
        }
        let mut label = vicon_label(v, file);
        if input.vicon_eval.iter().any(|s| s.label == label) {
            label = format!("{label} ({})", file_stem(file));
        }
        input.vicon_eval.push(ViconEvalSet { label, trials });
        used.push("vicon-eval");
    }
    let table1 = v
        .get("subjects")
        .or_else(|| v.get("table").and_then(|t| t.get("subjects")));
    if let Some(s) = table1.filter(|s| s.is_array()) {
        let rows: Vec<SubjectGamma> =
            serde_json::from_value(s.clone()).context("field `subjects`")?;
        // `tune --table t1.json --json > tune.json` holds the same rows twice.
        for r in rows {
            if !input.table1.contains(&r) {
                input.table1.push(r);
            }
        }
        used.push("Table I");
    }
    if let Some(s) = v.get("sweeps").filter(|s| s.is_array()) {
        let rows =
            serde_json::from_value::<Vec<ThresholdSweep>>(s.clone()).context("field `sweeps`")?;
        input.sweeps.extend(rows);
        used.push("threshold sweeps");
    }
    if let Some(c) = v.get("curves").and_then(Value::as_str) {
        let num = |k: &str| {
            v.get(k)
                .and_then(Value::as_f64)
                .with_context(|| format!("field `{k}`: expected a number next to `curves`"))
        };
        let (speed, beta2) = (num("speed_threshold_mps")?, num("beta2")?);
        let motion = motion_of_speed(speed)?;
        let given = PathBuf::from(c);
        let path = if given.is_file() {
            given
        } else {
            let beside = dir.join(given.file_name().unwrap_or_default());
            if !beside.is_file() {
                bail!(
                    "field `curves`: {} not found (nor {})",
                    given.display(),
                    beside.display()
                );
            }
            beside
        };
        let n = v.get("files").and_then(Value::as_u64).unwrap_or(0);
        let subject = format!("{} ({n} trials)", file_stem(file));
        input
            .sweeps
            .push(read_curves_csv(&path, &subject, motion, beta2)?);
        used_csv.push(path);
        used.push("threshold sweep (curves)");
        let det = v
            .get("detector")
            .cloned()
            .map(serde_json::from_value::<footmark_ins::detect::Detector>)
            .transpose()
            .context("field `detector`")?;
        if let (Motion::Walking, Some(detector), Ok(gamma)) = (motion, det, num("gamma")) {
            walk_tune.get_or_insert(TuneResult {
                detector,
                gamma,
                speed_threshold_mps: speed,
                motion,
            });
        }
    }
    if let Some(s) = v.get("table2").filter(|s| s.is_array()) {
        let rows: Vec<Table2Row> = serde_json::from_value(s.clone()).context("field `table2`")?;
        input.table2.extend(rows);
        used.push("Table II");
    }
    if let Some(seed) = v.get("seed").and_then(Value::as_u64) {
        input.seeds.insert("seed".into(), seed);
    }
    Ok(used)
}

/// Fig. 5a and 5b of a real trial: the INS (footmark EKF preset) with `detector` and
/// `gamma` against the trial's Vicon positions after pyshoe's alignment, and the first
/// 10 s of the Vicon foot speed with the speed threshold.
fn real_trial(
    input: &mut ReportInput,
    path: &Path,
    tune: &TuneResult,
    gamma: f64,
) -> anyhow::Result<()> {
    use footmark_ins::detect::{decide, Threshold};
    use footmark_reports::mocap::MocapFigure;
    use footmark_reports::speed::SpeedFigure;
    let trial = footmark_io::read_pyshoe_mat(path)?; // the error names the file
    let log = &trial.log;
    let name = file_stem(path);
    let truth = footmark_ins::tune::MocapDetector::new(tune.speed_threshold_mps)?
        .truth(log)
        .with_context(|| format!("{}: Vicon foot speed", path.display()))?;
    let stat = tune
        .detector
        .try_statistic(log)
        .with_context(|| format!("{}: detector statistic", path.display()))?;
    let zv = decide(&stat, &Threshold::Fixed(gamma))?;
    let traj = footmark_ins::ekf::run(log, &zv, &footmark_ins::ekf::EkfConfig::footmark())
        .with_context(|| format!("{}: INS", path.display()))?;
    let est: Vec<_> = traj.states.iter().map(|s| s.p).collect();
    let truth_p = log
        .truth()
        .with_context(|| format!("{} has no Vicon positions", path.display()))?
        .to_vec();
    let al = footmark_ins::eval::pyshoe_align(&est, &truth_p)
        .with_context(|| format!("{}: aligning to the Vicon truth", path.display()))?;
    input.mocap = Some(MocapFigure {
        trial: name.clone(),
        truth: al.truth,
        estimate: al.estimate,
        variant: InsVariant::Walk,
    });
    let t = log.t();
    let t0 = t.first().copied().unwrap_or(0.0);
    let n = t.iter().take_while(|x| **x - t0 <= 10.0).count();
    input.speed = Some(SpeedFigure {
        trial: name,
        t: t[..n].to_vec(),
        speed_mps: truth.speed_mps[..n].to_vec(),
        speed_threshold_mps: tune.speed_threshold_mps,
    });
    input.inputs.push(format!(
        "{} (Fig. 5a, 5b: {} detector, fixed γ_walk = {gamma:.6e}, footmark EKF)",
        path.display(),
        tune.motion.short_name()
    ));
    Ok(())
}

/// The `--json` object describing a written report.
pub fn output_json(out: &ReportOutput) -> Value {
    json!({
        "report_pdf": out.pdf.display().to_string(),
        "index_html": out.index_html.display().to_string(),
        "pages": out.pages,
        "figures": out.figures.iter().map(|f| json!({
            "name": f.figure.name, "title": f.figure.title,
            "svg": f.svg.display().to_string(), "pdf": f.pdf.display().to_string(), "png": f.png.display().to_string(),
        })).collect::<Vec<_>>(),
        "tables": out.tables.iter().map(|t| json!({
            "name": t.name, "markdown": t.markdown.display().to_string(),
            "csv": t.csv.display().to_string(), "latex": t.latex.display().to_string(),
        })).collect::<Vec<_>>(),
        "missing": out.missing,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let Collected {
        mut input,
        walk_tune,
    } = collect(&a.results_dir)?;
    if let Some(path) = &a.trial {
        let tune = walk_tune.with_context(|| {
            format!(
                "--trial needs a walking `footmark tune --curves ... --json` result in {} \
                 (its detector and gamma)",
                a.results_dir.display()
            )
        })?;
        let gamma = a.trial_gamma.unwrap_or(tune.gamma);
        real_trial(&mut input, path, &tune, gamma)?;
    }
    let out = write_report(&input, &a.out, a.png_scale).name_file(&a.out)?;
    if a.json {
        print_json(&output_json(&out))
    } else {
        for f in &out.figures {
            eprintln!("figure  {}", f.svg.display());
        }
        for t in &out.tables {
            eprintln!("table   {}", t.markdown.display());
        }
        for m in &out.missing {
            eprintln!("absent  {m}");
        }
        println!("report: {} ({} pages)", out.pdf.display(), out.pages);
        println!("index:  {}", out.index_html.display());
        Ok(())
    }
}
