//! `footmark report` on a folder of real-data `footmark vicon-eval --json` results states
//! what the real trials show: the `real_thresholds` table (one row per threshold source,
//! means over all trials, the labelled ones, the others and each recording day, ratios to
//! the oracle and to pyshoe) equals the means of the vicon-eval JSON, and its caption
//! states the best source without the trials' own truth against the oracle.

use serde_json::Value;
mod common;
use common::{footmark, run_json, run_ok, shared};

/// The fields of one CSV line (fields with a comma are in double quotes, as the tables
/// write them; no quote inside a field here).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn report_states_the_real_threshold_findings_from_vicon_eval_runs() {
    let dir = shared().join("data/pyshoe-vicon");
    assert!(dir.is_dir(), "{} missing", dir.display());
    let d = tempfile::tempdir().unwrap();
    let res = d.path().join("real");
    std::fs::create_dir(&res).unwrap();
    let mut runs = Vec::new();
    for (file, args) in [
        ("vicon-eval-stored.json", vec!["--zv", "stored"]),
        ("vicon-eval-auto.json", vec!["--gamma", "auto"]),
        ("vicon-eval-1e8.json", vec!["--gamma", "1e8"]),
    ] {
        let out = run_ok(
            footmark()
                .arg("vicon-eval")
                .arg(&dir)
                .args(args)
                .arg("--json"),
        );
        std::fs::write(res.join(file), &out.stdout).unwrap();
        runs.push(serde_json::from_slice::<Value>(&out.stdout).unwrap());
    }
    let (stored, auto, fixed) = (&runs[0], &runs[1], &runs[2]);
    assert_eq!(stored["zero_velocity"]["oracle"], true);
    assert_eq!(auto["zero_velocity"]["oracle"], false);
    assert_eq!(auto["zero_velocity"]["threshold_source"], "auto");
    // labels.csv: 9 labelled trials, recorded per trial
    let labelled = auto["trials"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| t["motion"].is_string())
        .count();
    assert_eq!(labelled, 9);

    let report = d.path().join("report");
    let v = run_json(
        footmark()
            .arg("report")
            .arg(&res)
            .arg("--out")
            .arg(&report)
            .arg("--json"),
    );
    let tables: Vec<&str> = v["tables"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert!(tables.contains(&"real_thresholds"), "{tables:?}");

    let text = std::fs::read_to_string(report.join("tables/real_thresholds.csv")).unwrap();
    let mut lines = text.lines();
    let header = fields(lines.next().unwrap());
    assert_eq!(
        header,
        [
            "Thresholds",
            "Source",
            "Oracle",
            "Trials",
            "All [m]",
            "Labelled [m]",
            "Unlabelled [m]",
            "2017-11-22 [m]",
            "2017-11-27 [m]",
            "2018-02-09 [m]",
            "× oracle",
            "× pyshoe"
        ]
    );
    let rows: Vec<Vec<String>> = lines.map(fields).collect();
    assert_eq!(rows.len(), 3);
    // oracle first, then by mean
    assert_eq!(rows[0][2], "yes");
    let oracle_mean = stored["mean_armse_2d"].as_f64().unwrap();
    let by_source = |src: &str| rows.iter().find(|r| r[1] == src).unwrap();
    for (run, src) in [
        (stored, "stored flags (oracle)"),
        (auto, "auto"),
        (fixed, "fixed"),
    ] {
        let row = by_source(src);
        let trials = run["trials"].as_array().unwrap();
        let e = |keep: &dyn Fn(&Value) -> bool| {
            let v: Vec<f64> = trials
                .iter()
                .filter(|t| keep(t))
                .map(|t| t["armse_2d"].as_f64().unwrap())
                .collect();
            mean(&v)
        };
        let num = |s: &str| s.parse::<f64>().unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert_eq!(row[3], "44");
        assert!(
            close(num(&row[4]), run["mean_armse_2d"].as_f64().unwrap()),
            "{row:?}"
        );
        assert!(
            close(num(&row[5]), e(&|t| t["motion"].is_string())),
            "{row:?}"
        );
        assert!(
            close(num(&row[6]), e(&|t| t["motion"].is_null())),
            "{row:?}"
        );
        for (i, day) in ["2017-11-22", "2017-11-27", "2018-02-09"]
            .iter()
            .enumerate()
        {
            let want = e(&|t| t["name"].as_str().unwrap().starts_with(day));
            assert!(close(num(&row[7 + i]), want), "{day}: {row:?}");
        }
        assert!(close(
            num(&row[10]),
            run["mean_armse_2d"].as_f64().unwrap() / oracle_mean
        ));
        let pyshoe = run["pyshoe_mean_armse_2d"].as_f64().unwrap();
        assert!(close(
            num(&row[11]),
            run["mean_armse_2d"].as_f64().unwrap() / pyshoe
        ));
    }

    // the caption states the best source without own truth against the oracle
    let md = std::fs::read_to_string(report.join("tables/real_thresholds.md")).unwrap();
    let caption = md.lines().next().unwrap();
    assert!(auto["mean_armse_2d"].as_f64().unwrap() < fixed["mean_armse_2d"].as_f64().unwrap());
    let m = auto["mean_armse_2d"].as_f64().unwrap();
    let ratio = m / oracle_mean;
    let want = format!(
        "Best without the trials' own truth: shoe, γ auto (auto), {m:.4} m, {ratio:.2} × the oracle stored zv_shoe_opt ({oracle_mean:.4} m): the 1.5 × target is {}.",
        if ratio <= 1.5 { "met" } else { "not met" }
    );
    assert!(caption.contains(&want), "{caption}\nwant: {want}");
    assert!(
        caption.contains("Its worst recording day against the oracle: "),
        "{caption}"
    );
    assert!(
        caption.contains("The best single fixed threshold, shoe, γ 1e8, scores"),
        "{caption}"
    );
    // the PDF has the table's page
    assert!(v["pages"].as_u64().unwrap() >= 4, "{v}");
}
