//! `footmark report`: figures, tables, report PDF and index.html from a results folder.

use super::common::print_json;
use anyhow::{bail, Context};
use footmark_reports::report::{write_report, ReportInput, ReportOutput};
use footmark_reports::tables::{SubjectGamma, Table2Row, ViconEvalRow};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Reads every *.json in RESULTS_DIR and recognises by content:\n  \
                  report-input.json (the full report input, as `footmark demo` writes it),\n  \
                  `footmark vicon-eval --json` output (per-trial errors table),\n  \
                  tune output with `subjects` (Table I) and/or `sweeps` (Fig. 5c, 5d),\n  \
                  benchmark output with `table2` (Table II).\n\n\
                  Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json > out/real/vicon-eval.json\n  \
                  footmark report out/real --out out/real/report\n  footmark report out/demo/results --out out/demo/report --json"
)]
pub struct Args {
    /// Folder of result JSON files
    pub results_dir: PathBuf,
    /// Output folder (figures/, tables/, report.pdf, index.html)
    #[arg(long)]
    pub out: PathBuf,
    /// PNG resolution [pixels per pt]
    #[arg(long, default_value_t = 2.0)]
    pub png_scale: f32,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// Builds the report input from the JSON files of `dir` (sorted by name, so the result
/// does not depend on directory order).
pub fn collect(dir: &Path) -> anyhow::Result<ReportInput> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading results folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no *.json result files", dir.display());
    }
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
    for f in files.iter().filter(|f| **f != base) {
        let text =
            std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let v: Value =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", f.display()))?;
        let used = absorb(&mut input, &v)
            .with_context(|| format!("reading results of {}", f.display()))?;
        if used.is_empty() {
            eprintln!(
                "footmark report: {}: no known result in it, ignored",
                f.display()
            );
        } else {
            input
                .inputs
                .push(format!("{} ({})", f.display(), used.join(", ")));
        }
    }
    Ok(input)
}

/// Takes what it recognises from one result object; returns what it took.
fn absorb(input: &mut ReportInput, v: &Value) -> anyhow::Result<Vec<&'static str>> {
    let mut used = Vec::new();
    let is_vicon = v
        .get("trials")
        .and_then(Value::as_array)
        .and_then(|a| a.first())
        .is_some_and(|t| t.get("armse_2d").is_some());
    if is_vicon {
        let rows: Vec<ViconEvalRow> =
            serde_json::from_value(v["trials"].clone()).context("field `trials`")?;
        if let Some(d) = v.get("dir").and_then(Value::as_str) {
            input.inputs.push(format!("motion-capture trials: {d}"));
        }
        input.vicon_eval.extend(rows);
        used.push("vicon-eval");
    }
    let table1 = v
        .get("subjects")
        .or_else(|| v.get("table").and_then(|t| t.get("subjects")));
    if let Some(s) = table1.filter(|s| s.is_array()) {
        let rows: Vec<SubjectGamma> =
            serde_json::from_value(s.clone()).context("field `subjects`")?;
        input.table1.extend(rows);
        used.push("Table I");
    }
    if let Some(s) = v.get("sweeps").filter(|s| s.is_array()) {
        let rows =
            serde_json::from_value::<Vec<footmark_reports::fscore::ThresholdSweep>>(s.clone())
                .context("field `sweeps`")?;
        input.sweeps.extend(rows);
        used.push("threshold sweeps");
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
    let input = collect(&a.results_dir)?;
    let out = write_report(&input, &a.out, a.png_scale)
        .with_context(|| format!("writing the report into {}", a.out.display()))?;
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
