//! `footmark demo` and `footmark report` end to end, through the built binary: the demo's
//! JSON, every figure of issue #10 as SVG and PDF with its title and axis labels in the
//! text, Table II CSV = benchmark JSON, the real-data report, and bad results folders.

use serde_json::Value;
use std::path::{Path, PathBuf};
mod common;
use common::{footmark, run_json, run_ok};

/// Text without whitespace, typographic ligatures (which the PDF font may use) spelled
/// out, and the XML escapes of SVG text resolved.
fn squash(s: &str) -> String {
    s.replace('\u{fb01}', "fi")
        .replace('\u{fb02}', "fl")
        .replace("&amp;", "&")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&apos;", "'")
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect()
}

/// The text content of every `<text>` element of an SVG, concatenated.
fn svg_text(svg: &str) -> String {
    let mut out = String::new();
    for part in svg.split("<text").skip(1) {
        if let Some(start) = part.find('>') {
            if let Some(end) = part[start..].find("</text>") {
                out.push_str(&part[start + 1..start + end]);
                out.push('\n');
            }
        }
    }
    out
}

/// Checks that the report's figures `names` exist as non-empty SVG and PDF files whose
/// text holds the figure's title and axis labels (as listed in report.json).
fn check_figures(report_dir: &Path, names: &[&str]) {
    let manifest: Value =
        serde_json::from_slice(&std::fs::read(report_dir.join("report.json")).unwrap()).unwrap();
    let figs = manifest["figures"].as_array().unwrap();
    for name in names {
        let f = figs
            .iter()
            .find(|f| f["name"] == *name)
            .unwrap_or_else(|| panic!("figure {name} not in report.json"));
        let mut needles = vec![f["title"].as_str().unwrap().to_string()];
        let labels = f["axis_labels"].as_array().unwrap();
        assert_eq!(labels.len(), 2, "{name}");
        needles.extend(labels.iter().map(|l| l.as_str().unwrap().to_string()));
        let svg_path = report_dir.join("figures").join(format!("{name}.svg"));
        let pdf_path = report_dir.join("figures").join(format!("{name}.pdf"));
        let svg = std::fs::read_to_string(&svg_path).unwrap();
        let pdf = std::fs::read(&pdf_path).unwrap();
        assert!(
            svg.len() > 1000,
            "{}: {} bytes",
            svg_path.display(),
            svg.len()
        );
        assert!(
            pdf.starts_with(b"%PDF-") && pdf.len() > 1000,
            "{}",
            pdf_path.display()
        );
        let svg_t = squash(&svg_text(&svg));
        let pdf_t = squash(&common::pdf_text(name, &pdf));
        for n in &needles {
            assert!(
                svg_t.contains(&squash(n)),
                "{name}: {n:?} not in the SVG text"
            );
            assert!(
                pdf_t.contains(&squash(n)),
                "{name}: {n:?} not in the PDF text"
            );
        }
    }
}

/// The rows of a CSV without quoted fields (as the tables write numbers and names).
fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = split(lines.next().unwrap());
    (header, lines.map(split).collect())
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("{s:?} is not a number"))
}

const DEMO_FIGURES: [&str; 8] = [
    "fig3_classification",
    "fig4_hallway_trajectories",
    "fig5a_mocap_trajectory",
    "fig5b_foot_speed",
    "fig5c_fbeta_vs_gamma",
    "fig5d_precision_recall",
    "fig6_confusion_matrix",
    "survey_map",
];

#[test]
fn demo_json_figures_and_table2_equal_the_bench_json() {
    let d = tempfile::tempdir().unwrap();
    let v = run_json(
        footmark()
            .args(["demo", "--subjects", "1", "--json", "--out"])
            .arg(d.path()),
    );
    assert_eq!(v["format"], "footmark-demo");
    assert_eq!(v["version"], 1);
    assert_eq!(
        v["table2"]["variants"],
        serde_json::json!(["gamma_walk", "gamma_run", "gamma_adapt"])
    );
    for block in ["walking", "running", "run_walk"] {
        let b = &v["table2"][block];
        assert!(
            b.get("svm_accuracy").is_some(),
            "table2.{block}.svm_accuracy missing"
        );
        assert_eq!(
            b["errors_m"].as_array().map(Vec::len),
            Some(3),
            "table2.{block}.errors_m"
        );
        let per = b["per_subject"].as_array().unwrap();
        assert_eq!(per.len(), 1, "table2.{block}.per_subject");
        assert!(per[0]["errors_m"][2].as_f64().unwrap() > 0.0);
    }
    let report = d.path().join("report");
    assert_eq!(
        PathBuf::from(v["report_pdf"].as_str().unwrap()),
        report.join("report.pdf")
    );
    assert!(std::fs::metadata(report.join("report.pdf")).unwrap().len() > 10_000);
    assert!(report.join("index.html").is_file());
    check_figures(&report, &DEMO_FIGURES);

    // Table II CSV numbers = the benchmark's own JSON, per subject and for the means.
    let bench: Value =
        serde_json::from_slice(&std::fs::read(d.path().join("results/bench.json")).unwrap())
            .unwrap();
    assert_eq!(bench["table2"], v["table2"]);
    let (header, rows) = csv_rows(&report.join("tables/table2_furthest_point_error.csv"));
    assert_eq!(header[0], "Trial");
    assert_eq!(rows.len(), 3 * 2);
    // CSV column c holds the JSON's svm_accuracy (c = 2) or errors_m[c - 3] of a row or block
    let key = |x: &Value, c: usize| match c {
        2 => x["svm_accuracy"].as_f64().unwrap(),
        _ => x["errors_m"][c - 3].as_f64().unwrap(),
    };
    let cols = [2, 3, 4, 5];
    for (trial, block) in [
        ("walking", "walking"),
        ("running", "running"),
        ("run/walk", "run_walk"),
    ] {
        let b = &bench["table2"][block];
        for s in b["per_subject"].as_array().unwrap() {
            let subject = s["subject"].as_str().unwrap();
            let row = rows
                .iter()
                .find(|r| r[0] == trial && r[1] == subject)
                .unwrap_or_else(|| panic!("no CSV row {trial} {subject}"));
            for c in cols {
                assert_eq!(num(&row[c]), key(s, c), "{trial} {subject} column {c}");
            }
        }
        let mean = rows
            .iter()
            .find(|r| r[0] == trial && r[1] == "Mean")
            .unwrap();
        for c in cols {
            let want = key(b, c);
            assert!(
                (num(&mean[c]) - want).abs() <= 1e-12 * want.abs(),
                "{trial} mean column {c}: {} vs {want}",
                mean[c]
            );
        }
    }

    // The campaign result alone, read back by its format: the same Table II.
    let alone = d.path().join("bench-only");
    std::fs::create_dir(&alone).unwrap();
    std::fs::copy(
        d.path().join("results/bench.json"),
        alone.join("results.json"),
    )
    .unwrap();
    assert_eq!(bench["format"], "footmark-bench-results");
    let again = d.path().join("report-again");
    let r = run_json(
        footmark()
            .arg("report")
            .arg(&alone)
            .arg("--out")
            .arg(&again)
            .arg("--json"),
    );
    assert_eq!(r["format"], "footmark-report");
    assert_eq!(r["version"], 1);
    assert_eq!(
        PathBuf::from(r["report_pdf"].as_str().unwrap()),
        again.join("report.pdf")
    );
    let table = "tables/table2_furthest_point_error.csv";
    assert_eq!(
        std::fs::read_to_string(again.join(table)).unwrap(),
        std::fs::read_to_string(report.join(table)).unwrap()
    );
}

#[test]
fn real_data_report_draws_curves_armse_and_a_trial() {
    let dir = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    assert!(dir.is_dir(), "{} missing", dir.display());
    let labels = std::fs::read_to_string(dir.join("labels.csv")).unwrap();
    let walks: Vec<PathBuf> = labels
        .lines()
        .skip(1)
        .filter_map(|l| l.strip_suffix(",walk"))
        .map(|t| dir.join(format!("{t}.mat")))
        .collect();
    assert_eq!(walks.len(), 4);
    let d = tempfile::tempdir().unwrap();
    let res = d.path().join("real");
    std::fs::create_dir(&res).unwrap();
    let out = run_ok(
        footmark()
            .args(["tune", "--motion", "walk", "--grid", "--json", "--curves"])
            .arg(res.join("curves-walk.csv"))
            .args(&walks),
    );
    std::fs::write(res.join("tune-walk.json"), &out.stdout).unwrap();
    let tune: Value = serde_json::from_slice(&out.stdout).unwrap();
    let out = run_ok(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--zv", "stored", "--json"]),
    );
    std::fs::write(res.join("vicon-eval-stored.json"), &out.stdout).unwrap();
    let ve: Value = serde_json::from_slice(&out.stdout).unwrap();

    let report = d.path().join("report");
    let v = run_json(
        footmark()
            .arg("report")
            .arg(&res)
            .arg("--out")
            .arg(&report)
            .arg("--trial")
            .arg(&walks[0])
            .arg("--json"),
    );
    let names: Vec<&str> = v["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    let want = [
        "fig5a_mocap_trajectory",
        "fig5b_foot_speed",
        "fig5c_fbeta_vs_gamma",
        "fig5d_precision_recall",
        "vicon_armse_per_trial",
    ];
    let (study, others): (Vec<&str>, Vec<&str>) =
        (names.iter()).partition(|n| n.starts_with("dense_vicon-eval_pyshoe-vicon_"));
    assert_eq!(others, want);
    check_figures(&report, &want);
    // the vicon-eval run's study figures: a top-down figure per trial, error against
    // distance along the truth, error CDF
    let n = ve["trials"].as_array().unwrap().len();
    assert_eq!(study.len(), n + 2, "{study:?}");
    for t in ve["trials"].as_array().unwrap() {
        let name = format!(
            "dense_vicon-eval_pyshoe-vicon_trial_{}",
            t["name"].as_str().unwrap()
        );
        assert!(study.contains(&name.as_str()), "{name}");
        // every trial has points (one at the start; trials in place travel < 1 m)
        assert_eq!(t["track"]["points"][0]["distance_m"], 0.0, "{name}");
    }
    check_figures(
        &report,
        &[
            "dense_vicon-eval_pyshoe-vicon_error_vs_distance",
            "dense_vicon-eval_pyshoe-vicon_error_cdf",
        ],
    );

    // The per-trial table = the vicon-eval JSON; Table I's gamma = the tune optimum.
    let (_, rows) = csv_rows(&report.join("tables/vicon_eval_errors_stored_zv_shoe_opt.csv"));
    let trials = ve["trials"].as_array().unwrap();
    assert_eq!(rows.len(), trials.len() + 1);
    for (row, t) in rows.iter().zip(trials) {
        assert_eq!(row[0], t["name"].as_str().unwrap());
        assert_eq!(num(&row[1]), t["armse_2d"].as_f64().unwrap());
        assert_eq!(num(&row[3]), t["rmse_2d"].as_f64().unwrap());
    }
    let (_, t1) = csv_rows(&report.join("tables/table1_optimal_gamma.csv"));
    assert_eq!(t1[0][0], "tune-walk (4 trials)");
    let g = tune["gamma"].as_f64().unwrap();
    assert!((num(&t1[0][1]) - g * 1e-5).abs() <= 1e-12 * g * 1e-5);
}

/// Runs `footmark report DIR --out OUT` expecting failure; returns stderr and checks
/// that nothing was written.
fn report_fails(dir: &Path) -> String {
    let out_dir = tempfile::tempdir().unwrap();
    let target = out_dir.path().join("report");
    let out = footmark()
        .arg("report")
        .arg(dir)
        .arg("--out")
        .arg(&target)
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "report on {} succeeded",
        dir.display()
    );
    assert!(out.stdout.is_empty());
    assert!(!target.exists(), "{} was written", target.display());
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn report_on_a_missing_or_garbled_results_dir_fails_naming_it_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let missing = d.path().join("no-such-results");
    let err = report_fails(&missing);
    assert!(
        err.starts_with(&format!("footmark: error: {}: ", missing.display())),
        "{err}"
    );

    let empty = d.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = report_fails(&empty);
    assert!(
        err.contains(&format!("{}: no known result files", empty.display())),
        "{err}"
    );

    let garbled = d.path().join("garbled");
    std::fs::create_dir(&garbled).unwrap();
    let bad = garbled.join("vicon-eval.json");
    std::fs::write(&bad, "{\"trials\": [{\"name\": \"a\", \"armse_2d\": ").unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.starts_with(&format!("footmark: error: {}: not JSON", bad.display())),
        "{err}"
    );

    // A file without `format` is not a result: ignored, so the folder has none.
    std::fs::write(
        &bad,
        "{\"trials\": [{\"name\": \"a\", \"armse_2d\": 1, \"armse_3d\": 1, \"rmse_2d\": 1, \"rmse_3d\": 1}]}",
    )
    .unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.contains(&format!(
            "{}: no known result in it, ignored",
            bad.display()
        )) && err.contains(&format!("{}: no known result files", garbled.display())),
        "{err}"
    );

    std::fs::write(
        &bad,
        "{\"format\": \"footmark-vicon-eval\", \"version\": 1,\n \"trials\": [{\"name\": \"a\", \"armse_2d\": \"x\", \"armse_3d\": 1, \"rmse_2d\": 1, \"rmse_3d\": 1}]}",
    )
    .unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.starts_with(&format!(
            "footmark: error: {}: not a valid footmark-vicon-eval file: invalid type: string \"x\", expected f64 at line 2 column",
            bad.display()
        )),
        "{err}"
    );

    std::fs::write(
        &bad,
        "{\"format\": \"footmark-vicon-eval\", \"version\": 7}",
    )
    .unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.starts_with(&format!(
            "footmark: error: {}: `version`: footmark-vicon-eval version 7 is not supported (this footmark reads version 3)",
            bad.display()
        )),
        "{err}"
    );

    // A curve CSV is read through the tune result that names it (walk or run from its
    // --motion); one that no tune result names is ignored, whatever its file name says.
    std::fs::remove_file(&bad).unwrap();
    std::fs::write(
        garbled.join("curves-run.csv"),
        "gamma,precision,recall,f_beta\n100,0.9,0.1,0.5\n",
    )
    .unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.contains("curves-run.csv: a curve CSV that no tune result in the folder names"),
        "{err}"
    );
    std::fs::write(
        garbled.join("curves-walk.csv"),
        "gamma,precision,recall,f_beta\n100,0.9,0.1,0.5\n200,0.8,nan?,0.6\n",
    )
    .unwrap();
    std::fs::write(
        garbled.join("tune.json"),
        r#"{"format": "footmark-tune", "version": 1, "motion": "walk", "files": 1,
            "detector": null, "speed_threshold_mps": 0.1, "smoothing": "none", "beta2": 0.16,
            "search": "exact", "scored": 2, "stationary": 1, "gamma": 100.0, "f_beta": 0.5,
            "precision": 0.9, "recall": 0.1, "per_file": [], "table": null,
            "curves": "curves-walk.csv"}"#,
    )
    .unwrap();
    let err = report_fails(&garbled);
    assert!(
        err.contains("curves-walk.csv: line 3: recall = 'nan?' is not a number"),
        "{err}"
    );
}
