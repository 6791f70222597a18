//! Table numbers equal the result JSON they came from; closed-form optima; formats.

mod common;

use footmark_reports::report::ReportInput;
use footmark_reports::tables::{survey_summary, table1_optimal_gamma, table2_errors, Table};
use footmark_reports::Motion;

fn csv_rows(t: &Table) -> Vec<Vec<String>> {
    let text = t.to_csv();
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, t.header);
    r.records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect()
}

#[test]
fn table2_csv_numbers_equal_the_json_they_came_from() {
    // Round trip through JSON, as the CLI reads it from a results directory.
    let json = serde_json::to_string(&common::input()).unwrap();
    let input: ReportInput = serde_json::from_str(&json).unwrap();
    let raw: serde_json::Value = serde_json::from_str(&json).unwrap();
    let t = table2_errors(&input.table2[0]).unwrap();
    assert_eq!(
        t.header,
        [
            "Trial",
            "Subject",
            "SVM accuracy [%]",
            "error γ_walk [m]",
            "error γ_run [m]",
            "error γ_adapt [m]"
        ]
    );
    assert!(t
        .caption
        .ends_with("for the INS with fixed γ_walk, fixed γ_run and adaptive γ."));
    let rows = csv_rows(&t);
    let subject_rows: Vec<&Vec<String>> = rows.iter().filter(|r| r[1] != "Mean").collect();
    let src = &raw["table2"][0];
    let mut want = Vec::new();
    for (block, trial) in [("walking", "walking"), ("running", "running")] {
        for r in src[block]["per_subject"].as_array().unwrap() {
            want.push((trial, r));
        }
    }
    assert_eq!(subject_rows.len(), want.len());
    assert_eq!(src["run_walk"]["per_subject"].as_array().unwrap().len(), 0);
    for (row, (trial, j)) in subject_rows.iter().zip(want) {
        assert_eq!(row[0], trial);
        assert_eq!(row[1], j["subject"].as_str().unwrap());
        let v: f64 = row[2].parse().unwrap();
        assert_eq!(v, j["svm_accuracy"].as_f64().unwrap());
        for k in 0..3 {
            let v: f64 = row[3 + k].parse().unwrap();
            assert_eq!(v, j["errors_m"][k].as_f64().unwrap(), "{trial} column {k}");
        }
    }
    // Mean rows: the walking mean of the adaptive errors is (2.24 + 1.26) / 2.
    let mean_walk = rows
        .iter()
        .find(|r| r[0] == "walking" && r[1] == "Mean")
        .unwrap();
    assert!((mean_walk[5].parse::<f64>().unwrap() - 1.75).abs() < 1e-12);
    // Markdown rounds to two decimals.
    assert!(t
        .to_markdown()
        .contains("| running | 1 | 95.56 | 18.37 | 3.93 | 3.54 |"));
}

/// Any number of variants: each is a column labelled by its name, in every format.
#[test]
fn table2_shows_every_variant() {
    let mut t = common::table2();
    t.variants.push("my_filter".into());
    for b in [&mut t.walking, &mut t.running] {
        for r in &mut b.per_subject {
            let e = r.errors_m[0];
            r.errors_m.push(e);
        }
        let e = b.errors_m[0];
        b.errors_m.push(e);
    }
    t.run_walk.errors_m.push(None);
    let tab = table2_errors(&t).unwrap();
    assert_eq!(tab.header[6], "error my_filter [m]");
    assert!(tab
        .caption
        .contains("fixed γ_walk, fixed γ_run, adaptive γ and my_filter."));
    for r in csv_rows(&tab) {
        assert_eq!(r[6], r[3]);
    }
    assert!(tab
        .to_markdown()
        .contains("| walking | 1 | 99.01 | 2.17 | 3.68 | 2.24 | 2.17 |"));
    let tex = tab.to_latex();
    assert!(tex.contains("\\begin{tabular}{lrrrrrr}\n"), "{tex}");
    assert!(
        tex.contains(" & error my\\_filter [m] \\\\ \\midrule\n"),
        "{tex}"
    );
    assert!(
        tex.contains("running & Mean & 95.56 & 18.37 & 3.93 & 3.54 & 18.37 \\\\ \\bottomrule\n"),
        "{tex}"
    );
    // a row short of a column is an error naming it
    t.walking.per_subject[1].errors_m.pop();
    let e = table2_errors(&t).unwrap_err().to_string();
    assert!(
        e.contains("walking subject '2': errors_m has 3 values for 4 variants"),
        "{e}"
    );
}

/// report-input.json with Table II rows of the former layout: an error saying what to do.
#[test]
fn table2_rows_of_the_former_layout_are_an_error_saying_how_to_regenerate() {
    let old = r#"{"table2": [{"trial": "walking", "subject": "1", "svm_accuracy_pct": 95.0,
        "error_walk_m": 1.0, "error_run_m": 2.0, "error_adaptive_m": 1.5}]}"#;
    let e = serde_json::from_str::<ReportInput>(old)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("table2[0]: a Table II row of the layout before"),
        "{e}"
    );
    assert!(
        e.contains("regenerate this file with `footmark demo`"),
        "{e}"
    );
}

#[test]
fn table1_finds_the_peak_of_each_sweep() {
    let sweeps = common::input().sweeps;
    let t = table1_optimal_gamma(&sweeps).unwrap();
    let rows = csv_rows(&t);
    assert_eq!(rows.len(), 3);
    for (row, (w, r)) in rows.iter().zip([(0.9e5, 5.96e5), (1.2e5, 6.55e5)]) {
        let gw: f64 = row[1].parse().unwrap();
        let gr: f64 = row[2].parse().unwrap();
        assert!((gw - w * 1e-5).abs() < 1e-12, "{gw} vs {w}");
        assert!((gr - r * 1e-5).abs() < 1e-12, "{gr} vs {r}");
    }
    let mean: f64 = rows[2][1].parse().unwrap();
    assert!((mean - 1.05).abs() < 1e-12);
    assert_eq!(sweeps[0].motion, Motion::Walking);
}

#[test]
fn survey_summary_sigmas_are_square_roots_of_the_covariance() {
    let s = common::survey();
    let t = survey_summary(&s).unwrap();
    let rows = csv_rows(&t);
    for (row, m) in rows.iter().zip(&s.markers) {
        assert_eq!(row[0], m.id.to_string());
        assert_eq!(row[1].parse::<f64>().unwrap(), m.p_nav.x);
        assert_eq!(row[4].parse::<f64>().unwrap(), m.cov_xy[(0, 0)].sqrt());
        assert_eq!(row[5].parse::<f64>().unwrap(), 0.02);
    }
    let last = rows.last().unwrap();
    assert_eq!(last[0], "loop closure");
    assert_eq!(last[1].parse::<f64>().unwrap(), 0.31);
}

#[test]
fn latex_escapes_and_uses_math_for_greek() {
    let t = table1_optimal_gamma(&common::input().sweeps).unwrap();
    let tex = t.to_latex();
    assert!(
        tex.contains("$\\gamma$\\_walk ($\\times$10\\textasciicircum{}5)"),
        "{tex}"
    );
    assert!(tex.contains("\\label{tab:table1_optimal_gamma}"));
    assert!(tex.contains("\\begin{tabular}{lrr}"));
    assert!(tex.contains("Mean & 1.05 & "), "{tex}");
}
