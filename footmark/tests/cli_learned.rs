//! The learned zero-velocity detector from the command line (issue #28): `train-zv`
//! trains a model with its days held out and writes it; `ins --learned` and `detect` with
//! a learned specification give the library's flags; bad models are named. Real trials
//! from FOOTMARK_SHARED (fails when the data are missing).

mod common;
use common::{footmark, run_err, run_json, run_ok, shared};
use footmark_ins::learned::ZvModel;

const DAY1: &str = "2017-11-22-11-22-03";
const DAY2: &str = "2017-11-27-11-12-44";

fn mat(id: &str) -> std::path::PathBuf {
    shared().join(format!("data/pyshoe-vicon/{id}.mat"))
}

#[test]
fn train_zv_holds_out_each_day_and_writes_a_model_that_ins_runs() {
    let d = tempfile::tempdir().unwrap();
    let trials = d.path().join("trials");
    std::fs::create_dir(&trials).unwrap();
    for id in [DAY1, DAY2] {
        std::fs::copy(mat(id), trials.join(format!("{id}.mat"))).unwrap();
    }
    let model = d.path().join("zv.json");
    let r = run_json(
        footmark()
            .args([
                "train-zv", "--hidden", "4", "--layers", "1", "--epochs", "1", "--json", "--out",
            ])
            .arg(&model)
            .arg(&trials),
    );
    assert_eq!(r["format"], "footmark-train-zv");
    let days: Vec<&str> = r["days"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(days, ["2017-11-22", "2017-11-27"]);
    let sets: Vec<&str> = (r["held_out_means"].as_array().unwrap().iter())
        .map(|m| m["set"].as_str().unwrap())
        .collect();
    assert_eq!(sets, ["all", "2017-11-22", "2017-11-27"]);
    // each trial scored by the model of the other day: one held-out row per trial
    assert_eq!(r["held_out"].as_array().unwrap().len(), 2);
    let m = ZvModel::load(&model).unwrap();
    assert_eq!(m.net.layers.len(), 1);
    assert!(m.training["command"]
        .as_str()
        .unwrap()
        .starts_with("footmark train-zv"));
    assert_eq!(m.training["held_out_means"], r["held_out_means"]);

    // `ins --learned MODEL` runs it; its JSON names the model
    let out = d.path().join("traj.csv");
    let j = run_json(
        footmark()
            .arg("ins")
            .arg(mat(DAY1))
            .arg("--learned")
            .arg(&model)
            .arg("--json")
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(j["zero_velocity"]["model"], model.display().to_string());
    assert!(out.is_file());

    // a day cannot be held out when all trials are of one day
    std::fs::remove_file(trials.join(format!("{DAY2}.mat"))).unwrap();
    let e = run_err(
        footmark()
            .args(["train-zv", "--epochs", "1", "--out"])
            .arg(&model)
            .arg(&trials),
    );
    assert!(
        e.contains("all trials are of one recording day: nothing to hold out"),
        "{e}"
    );
}

#[test]
fn detect_with_a_learned_specification_gives_the_shipped_models_flags() {
    let d = tempfile::tempdir().unwrap();
    let spec = d.path().join("spec.json");
    std::fs::write(&spec, r#"{"threshold": "learned"}"#).unwrap();
    let out = d.path().join("zv.csv");
    run_ok(
        footmark()
            .arg("detect")
            .arg(mat(DAY1))
            .arg("--spec")
            .arg(&spec)
            .arg("--out")
            .arg(&out),
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let flags: Vec<bool> = text.lines().skip(1).map(|l| l.ends_with(",1")).collect();
    let log = footmark_io::read_pyshoe_mat(&mat(DAY1)).unwrap().log;
    let expected = ZvModel::embedded().detect(&log).unwrap();
    assert_eq!(flags, expected);
    // about a third of a walk's samples are stances
    let share = flags.iter().filter(|f| **f).count() as f64 / flags.len() as f64;
    assert!((0.2..0.6).contains(&share), "{share}");
}

#[test]
fn a_bad_model_is_named() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("bad.json");
    std::fs::write(&bad, r#"{"format": "footmark-zv-model", "version": 7}"#).unwrap();
    let e = run_err(
        footmark()
            .arg("ins")
            .arg(mat(DAY1))
            .arg("--learned")
            .arg(&bad)
            .arg("--out")
            .arg(d.path().join("t.csv")),
    );
    assert!(
        e.contains(&format!(
            "{}: format \"footmark-zv-model\" version 7 is not supported",
            bad.display()
        )),
        "{e}"
    );
    assert!(!d.path().join("t.csv").exists());
}

/// The trajectory CSV's positions, as bits.
fn csv_positions(path: &std::path::Path) -> Vec<[u64; 3]> {
    let text = std::fs::read_to_string(path).unwrap();
    (text.lines().skip(1))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[1], v[2], v[3]].map(f64::to_bits)
        })
        .collect()
}

/// A campaign variant `gamma = "learned"` runs the same INS as `footmark ins --learned
/// --causal` (the same specification, bit for bit).
#[test]
fn a_campaign_variant_runs_the_learned_detector() {
    let d = tempfile::tempdir().unwrap();
    let fp = d.path().join("fp.csv");
    run_ok(
        footmark()
            .arg("footprints")
            .arg(mat(DAY1))
            .arg("--out")
            .arg(&fp),
    );
    let manifest = d.path().join("campaign.toml");
    std::fs::write(
        &manifest,
        format!(
            "format = \"footmark-campaign\"\nversion = 1\nname = \"learned\"\n[defaults]\nground_truth = \"footprints\"\n\
             [[subjects]]\nid = \"s\"\ngamma_walk = 3e6\ngamma_run = 1e7\n\
             [[trials]]\nid = \"{DAY1}\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"{}\"\nfootprints = \"fp.csv\"\n\
             [[variants]]\nname = \"learned\"\ngamma = \"learned\"\n",
            mat(DAY1).display()
        ),
    )
    .unwrap();
    let c = footmark_benchmark::campaign::Campaign::load(&manifest).unwrap();
    let traj = footmark_benchmark::run::variant_trajectory(&c, DAY1, "learned", false).unwrap();
    let out = d.path().join("l.csv");
    run_ok(
        footmark()
            .arg("ins")
            .arg(mat(DAY1))
            .args(["--learned", "--causal", "--out"])
            .arg(&out),
    );
    let expected: Vec<[u64; 3]> = (traj.states.iter())
        .map(|s| [s.p.x, s.p.y, s.p.z].map(f64::to_bits))
        .collect();
    assert!(expected.len() > 6000);
    assert_eq!(csv_positions(&out), expected);
}
