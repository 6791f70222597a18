//! Table II by variant, end to end: a simulated campaign with an external variant named
//! `theirs` (footmark's own gamma_walk trajectory, written out) has a `theirs` column in
//! the benchmark's Table II files, in the report's Table II and a `theirs` panel in the
//! hallway figure, with the numbers and track of the built-in column it copies; a
//! results.json of version 1 is still read.

use footmark_benchmark::run::run_loaded;
use footmark_benchmark::{write_results, Campaign, RunOptions};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{run as ekf_run, EkfConfig};
use footmark_io::{read_imu_checked, write_trajectory_csv, CsvOptions};
use footmark_reports::hallway::TrackVariant;
use footmark_reports::report::render_all;
use footmark_study::results::{read_result, ResultFile};
use footmark_study::simulated_campaign::SimulatedCampaign;
use serde_json::{json, Value};
use std::path::Path;

/// The simulated campaign (one subject, one trial per motion) copied into `dir` with the
/// paper's three variants and `theirs`: footmark's gamma_walk trajectory as a CSV file.
fn campaign_with_theirs(dir: &Path) -> Campaign {
    let sim = SimulatedCampaign {
        subjects: 1,
        seed: 2017,
        trials_per_kind: 1,
    };
    let src = dir.join("sim");
    let manifest = sim.write(&src).unwrap();
    let c = Campaign::load(&manifest).unwrap();
    let est = dir.join("estimates");
    std::fs::create_dir_all(&est).unwrap();
    for t in &c.trials {
        let (log, _) = read_imu_checked(&t.imu, &CsvOptions::default(), false).unwrap();
        let stat = Detector::paper().statistic(&log).unwrap();
        let zv = decide(&stat, &Threshold::Fixed(c.subjects["1"].gamma_walk)).unwrap();
        let traj = ekf_run(&log, &zv, &EkfConfig::paper()).unwrap();
        write_trajectory_csv(&est.join(format!("{}.csv", t.id)), &traj).unwrap();
    }
    let text = std::fs::read_to_string(&manifest).unwrap();
    let text = text
        .replace("imu = \"", &format!("imu = \"{}/", src.display()))
        .replace("triggers = \"", &format!("triggers = \"{}/", src.display()))
        .replace("model = \"", &format!("model = \"{}/", src.display()));
    let extra = "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\nekf = \"paper\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\nekf = \"paper\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\nekf = \"paper\"\n\n[[variants]]\nname = \"theirs\"\ntrajectory = \"estimates/{trial}.csv\"\n";
    let p = dir.join("campaign.toml");
    std::fs::write(&p, format!("{text}{extra}")).unwrap();
    Campaign::load(&p).unwrap()
}

/// Version 1's Table II: the three fixed fields instead of `variants` and `errors_m`.
fn table2_v1(t: &Value) -> Value {
    let fields = |x: &Value, keep: &[&str]| {
        let mut o = serde_json::Map::new();
        for k in keep {
            o.insert(k.to_string(), x[*k].clone());
        }
        for (i, k) in ["gamma_walk", "gamma_run", "gamma_adapt"]
            .iter()
            .enumerate()
        {
            o.insert(k.to_string(), x["errors_m"][i].clone());
        }
        o
    };
    let mut out = json!({ "alignment": t["alignment"] });
    for b in ["walking", "running", "run_walk"] {
        let mut block = fields(&t[b], &["svm_accuracy"]);
        let rows: Vec<Value> = (t[b]["per_subject"].as_array().unwrap().iter())
            .map(|r| Value::Object(fields(r, &["subject", "trials", "svm_accuracy"])))
            .collect();
        block.insert("per_subject".into(), Value::Array(rows));
        out[b] = Value::Object(block);
    }
    out
}

#[test]
fn an_external_variant_is_a_column_of_every_table_ii_and_a_panel_of_the_figure() {
    let d = tempfile::tempdir().unwrap();
    let c = campaign_with_theirs(d.path());
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = run_loaded(&c, &opts).unwrap();
    let t2 = &r.table2;
    assert_eq!(
        t2.variants,
        ["gamma_walk", "gamma_run", "gamma_adapt", "theirs"]
    );
    for (_, b) in t2.blocks() {
        assert_eq!(b.errors_m[3], b.errors_m[0]);
        assert!(b.per_subject.iter().all(|r| r.errors_m[3] == r.errors_m[0]));
    }

    // the benchmark's files
    let out = d.path().join("bench");
    write_results(&r, &out).unwrap();
    let csv = std::fs::read_to_string(out.join("table2.csv")).unwrap();
    assert!(csv.starts_with(
        "motion,subject,trials,svm_accuracy_pct,gamma_walk_m,gamma_run_m,gamma_adapt_m,theirs_m\n"
    ));
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[7], f[4], "{line}");
    }
    let md = std::fs::read_to_string(out.join("table2.md")).unwrap();
    assert!(
        md.contains("| gamma_walk | gamma_run | gamma_adapt | theirs |\n"),
        "{md}"
    );
    let tex = std::fs::read_to_string(out.join("table2.tex")).unwrap();
    assert!(
        tex.contains("$\\gamma_{adapt}$ & theirs \\\\ \\midrule\n"),
        "{tex}"
    );

    // the report read from the results folder: Table II with the `theirs` column
    let mut input = footmark_study::collect::collect(&out).unwrap().input;
    assert_eq!(input.table2, std::slice::from_ref(&r.table2));
    input.hallway = footmark_study::demo::hallway_figure(&r, &c);
    let rendered = render_all(&input).unwrap();
    let tab = (rendered.tables.iter())
        .find(|t| t.name == "table2_furthest_point_error")
        .unwrap();
    assert_eq!(tab.header[6], "error theirs [m]");
    assert_eq!(tab.rows.len(), 3 * 2);
    for row in &tab.rows {
        assert_eq!(row[6].exact(), row[3].exact());
    }
    assert!(tab
        .to_latex()
        .contains(" & error theirs [m] \\\\ \\midrule\n"));

    // the hallway figure: a `theirs` panel with gamma_walk's track
    let h = input.hallway.as_ref().unwrap();
    assert_eq!(h.tracks.len(), 4);
    assert_eq!(
        h.tracks[3].variant,
        TrackVariant::Named {
            name: "theirs".into()
        }
    );
    assert!(!h.tracks[0].positions.is_empty());
    assert_eq!(h.tracks[3].positions, h.tracks[0].positions);
    let fig = (rendered.figures.iter())
        .find(|f| f.name == "fig4_hallway_trajectories")
        .unwrap();
    // the panel's title and its legend entry
    assert_eq!(
        fig.svg.matches(">\ntheirs\n</text>").count(),
        2,
        "{}",
        fig.svg
    );
    assert!(fig.svg.contains("INS, fixed γ_walk"));

    // results.json of version 1 (three fixed columns) is read as those three columns
    let mut v: Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(v["version"], 4);
    // version 3: variants without their `spec`, read from the short fields
    let mut v3 = v.clone();
    v3["version"] = 3.into();
    for var in v3["variants"].as_array_mut().unwrap() {
        // every INS variant records its spec, no external one has one
        assert_eq!(var["spec"].is_object(), var.get("gamma").is_some(), "{var}");
        var.as_object_mut().unwrap().remove("spec");
    }
    let p3 = d.path().join("v3.json");
    std::fs::write(&p3, serde_json::to_vec_pretty(&v3).unwrap()).unwrap();
    let Some(ResultFile::Bench(back3)) = read_result(&p3).unwrap() else {
        panic!("version 3 not read as a campaign result");
    };
    assert_eq!(back3.variants, r.variants);
    v["version"] = 1.into();
    v["table2"] = table2_v1(&v["table2"]);
    let by: Vec<Value> = (v["table2_by_alignment"].as_array().unwrap().iter())
        .map(table2_v1)
        .collect();
    v["table2_by_alignment"] = Value::Array(by);
    let old = d.path().join("v1.json");
    std::fs::write(&old, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    let Some(ResultFile::Bench(back)) = read_result(&old).unwrap() else {
        panic!("version 1 not read as a campaign result");
    };
    assert_eq!(back.version, 4);
    let t = &back.table2;
    assert_eq!(t.variants, ["gamma_walk", "gamma_run", "gamma_adapt"]);
    for ((_, a), (_, b)) in t.blocks().into_iter().zip(r.table2.blocks()) {
        assert_eq!(a.errors_m[..], b.errors_m[..3]);
        for (x, y) in a.per_subject.iter().zip(&b.per_subject) {
            assert_eq!((x.trials, &x.errors_m[..]), (y.trials, &y.errors_m[..3]));
        }
    }
    assert_eq!(back.table2_by_alignment.len(), r.table2_by_alignment.len());
    // a version the reader does not know is an error naming both versions
    v["version"] = 7.into();
    std::fs::write(&old, serde_json::to_vec(&v).unwrap()).unwrap();
    let e = format!("{:#}", read_result(&old).unwrap_err());
    assert!(
        e.contains("version 7 is not supported (this footmark reads versions 1 to 4)"),
        "{e}"
    );
}
