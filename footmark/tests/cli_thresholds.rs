//! `footmark vicon-eval` on every threshold source, checked on a few real trials against
//! `footmark ins` runs scored by hand; `footmark ins`'s automatic default threshold and
//! its zero-velocity share warning. Needs the shared data (FOOTMARK_SHARED).

mod common;
use common::{footmark, run_err, run_json};
use footmark_ins::eval::score;
use footmark_io::read_pyshoe_mat;
use footmark_testdata::pyshoe_vicon_dir;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

const WALK: [&str; 2] = ["2017-11-22-11-22-03", "2017-11-22-11-22-46"];
const RUN: [&str; 2] = ["2017-11-22-11-44-47", "2017-11-27-11-11-24"];
/// pyshoe's block SHOE, as vicon-eval's detector.
const PYSHOE_SHOE: [&str; 8] = [
    "--detector",
    "shoe",
    "--mode",
    "block",
    "--sigma-a",
    "0.00098",
    "--sigma-w",
    "8.7266463e-5",
];

fn trial_path(name: &str) -> PathBuf {
    pyshoe_vicon_dir()
        .expect("shared data")
        .join(format!("{name}.mat"))
}

/// A folder with the four trials (links) and their labels.
fn folder() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    let mut labels = String::from("trial,motion\n");
    for (n, m) in WALK
        .iter()
        .map(|n| (n, "walk"))
        .chain(RUN.iter().map(|n| (n, "run")))
    {
        std::os::unix::fs::symlink(trial_path(n), d.path().join(format!("{n}.mat"))).unwrap();
        labels.push_str(&format!("{n},{m}\n"));
    }
    std::fs::write(d.path().join("labels.csv"), labels).unwrap();
    let reference = pyshoe_vicon_dir().unwrap().join("reference-pyshoe.csv");
    std::os::unix::fs::symlink(reference, d.path().join("reference-pyshoe.csv")).unwrap();
    d
}

/// 2D ARMSE of `footmark ins FILE ARGS --causal`'s trajectory against the trial's truth
/// (the forward filter, as `vicon-eval` runs by default; `ins` smooths a .mat by default).
fn ins_armse(name: &str, args: &[&str], tmp: &Path) -> f64 {
    let out = tmp.join(format!("{name}.csv"));
    run_json(
        footmark()
            .arg("ins")
            .arg(trial_path(name))
            .args(args)
            .arg("--causal")
            .arg("--out")
            .arg(&out)
            .arg("--json"),
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let est: Vec<Vector3<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            Vector3::new(f[1], f[2], f[3])
        })
        .collect();
    let t = read_pyshoe_mat(&trial_path(name)).unwrap();
    score(&est, t.log.truth().unwrap()).unwrap().armse_2d
}

fn per_trial(v: &serde_json::Value) -> Vec<(String, f64)> {
    v["trials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            (
                t["name"].as_str().unwrap().to_string(),
                t["armse_2d"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
fn fixed_and_automatic_gammas_match_footmark_ins_runs() {
    let d = folder();
    let tmp = tempfile::tempdir().unwrap();
    for (gamma, ins_gamma) in [("1e8", Some("1e8")), ("auto", None)] {
        let v = run_json(
            footmark()
                .arg("vicon-eval")
                .arg(d.path())
                .args(["--gamma", gamma, "--json"]),
        );
        let source = v["zero_velocity"]["threshold_source"].as_str().unwrap();
        assert_eq!(source, if gamma == "auto" { "auto" } else { "fixed" });
        // pyshoe's own figure: column pyshoe_process_armse2d (0.030 m on this trial; the
        // old untranslated-truth column said 0.046)
        assert_eq!(v["trials"][0]["name"], WALK[0]);
        assert_eq!(v["trials"][0]["pyshoe_armse_2d"].as_f64(), Some(0.030));
        let rows = per_trial(&v);
        assert_eq!(rows.len(), 4);
        for (name, e) in rows {
            let mut args: Vec<&str> = PYSHOE_SHOE.to_vec();
            if let Some(g) = ins_gamma {
                args.extend(["--gamma", g]);
            }
            let by_hand = ins_armse(&name, &args, tmp.path());
            assert!(
                (e - by_hand).abs() < 1e-9,
                "{gamma} {name}: {e} vs {by_hand}"
            );
        }
    }
}

#[test]
fn adaptive_model_matches_footmark_ins_adaptive() {
    let d = folder();
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("model.json");
    let files = |names: &[&str]| {
        names
            .iter()
            .map(|n| trial_path(n).display().to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    run_json(
        footmark()
            .arg("train")
            .arg(format!("--class=walk={}", files(&WALK)))
            .arg(format!("--class=run={}", files(&RUN)))
            .args(["--windows", "40", "--folds", "0", "--json", "--out"])
            .arg(&model),
    );
    let v = run_json(
        footmark()
            .arg("vicon-eval")
            .arg(d.path())
            .arg("--adaptive")
            .arg(&model)
            .args(["--gamma-walk", "2e7", "--gamma-run", "2e8", "--json"]),
    );
    assert_eq!(v["zero_velocity"]["threshold_source"], "adaptive");
    for (name, e) in per_trial(&v) {
        let mut args: Vec<&str> = PYSHOE_SHOE.to_vec();
        let m = model.display().to_string();
        args.extend([
            "--adaptive",
            &m,
            "--gamma-walk",
            "2e7",
            "--gamma-run",
            "2e8",
        ]);
        let by_hand = ins_armse(&name, &args, tmp.path());
        assert!((e - by_hand).abs() < 1e-9, "{name}: {e} vs {by_hand}");
    }
}

#[test]
fn leave_one_out_leaves_the_scored_trial_out() {
    let d = folder();
    for rule in ["fscore", "error-optimal"] {
        let v = run_json(footmark().arg("vicon-eval").arg(d.path()).args([
            "--adaptive",
            "loo",
            "--class-gamma",
            rule,
            "--json",
        ]));
        let z = &v["zero_velocity"];
        assert_eq!(z["threshold_source"], "adaptive-loo");
        let rows = z["adaptive"]["per_trial"].as_array().unwrap();
        assert_eq!(rows.len(), 4);
        for r in rows {
            // every scored trial is labelled here: 3 of the 4 trained the classifier
            assert_eq!(r["trained_on"], 3, "{rule} {r}");
        }
        if rule == "fscore" {
            // one walk trial left: the walking gamma of each walk trial is the other's
            // F-beta optimum, so the two differ; the running gamma is the mean of both runs'
            let g = |i: usize, k: &str| rows[i][k].as_f64().unwrap();
            assert!(g(0, "gamma_walk") != g(1, "gamma_walk"));
            assert_eq!(g(0, "gamma_run"), g(1, "gamma_run"));
        }
        let mean = v["mean_armse_2d"].as_f64().unwrap();
        assert!(
            mean.is_finite() && mean > 0.0 && mean < 1.0,
            "{rule}: {mean}"
        );
    }
    let e = run_err(footmark().arg("vicon-eval").arg(d.path()).args([
        "--adaptive",
        "loo",
        "--class-gamma",
        "best",
    ]));
    assert!(e.contains("best"), "{e}");
    let e = run_err(
        footmark()
            .arg("vicon-eval")
            .arg(d.path())
            .args(["--gamma", "lots"]),
    );
    assert!(e.contains("lots") && e.contains("positive number"), "{e}");
}

#[test]
fn ins_defaults_to_the_automatic_threshold_and_warns_on_implausible_shares() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("t.csv");
    let run = |extra: &[&str]| {
        let o = footmark()
            .arg("ins")
            .arg(trial_path(WALK[0]))
            .args(extra)
            .arg("--out")
            .arg(&out)
            .arg("--json")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (v, String::from_utf8_lossy(&o.stderr).into_owned())
    };
    let (v, err) = run(&[]);
    assert!(v["zero_velocity"]["gamma"]["auto"].is_object(), "{v}");
    assert!(v.get("warnings").is_none(), "{v}");
    assert!(!err.contains("warning"), "{err}");
    let f = v["zero_velocity_fraction"].as_f64().unwrap();
    assert!((0.1..0.6).contains(&f), "{f}");
    for (gamma, word) in [("1e15", "too high"), ("1e-9", "too low")] {
        let (v, err) = run(&["--gamma", gamma]);
        let w = v["warnings"][0].as_str().unwrap();
        assert!(w.contains(word), "{gamma}: {w}");
        assert!(err.contains("warning") && err.contains(word), "{err}");
    }
}
