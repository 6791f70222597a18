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
    let t = table2_errors(&input.table2).unwrap();
    let rows = csv_rows(&t);
    let subject_rows: Vec<&Vec<String>> = rows.iter().filter(|r| r[1] != "Mean").collect();
    let src = raw["table2"].as_array().unwrap();
    assert_eq!(subject_rows.len(), src.len());
    for (row, j) in subject_rows.iter().zip(src) {
        assert_eq!(row[0], j["trial"].as_str().unwrap());
        assert_eq!(row[1], j["subject"].as_str().unwrap());
        for (col, key) in [
            (2, "svm_accuracy_pct"),
            (3, "error_walk_m"),
            (4, "error_run_m"),
            (5, "error_adaptive_m"),
        ] {
            let v: f64 = row[col].parse().unwrap();
            assert_eq!(v, j[key].as_f64().unwrap(), "{key}");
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
