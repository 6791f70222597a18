//! One INS specification for `footmark ins` and a campaign's variants (issue #25): the
//! same specification gives the same trajectory, bit for bit, on a shared real trial
//! (FOOTMARK_SHARED; fails when the data are missing). `footmark ins FILE` with no flag
//! smooths a recording it reads whole (issue #28): it is the variant with
//! `smoother = "rts"`; `--causal` is the variant without a smoother.

mod common;
use common::{footmark, run_err, run_json, run_ok, shared};
use footmark_benchmark::campaign::Campaign;
use std::path::Path;

/// The states of a trajectory CSV written by `footmark ins` (t, p, v, q), as bits.
fn csv_states(path: &Path) -> Vec<[u64; 11]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,px,py,pz,vx,vy,vz,qw,qx,qy,qz"));
    lines
        .map(|l| {
            let v: Vec<u64> = l
                .split(',')
                .map(|x| x.parse::<f64>().unwrap().to_bits())
                .collect();
            v.try_into().unwrap()
        })
        .collect()
}

fn traj_states(t: &footmark_core::Trajectory) -> Vec<[u64; 11]> {
    t.t.iter()
        .zip(&t.states)
        .map(|(t, s)| {
            let q = s.q.quaternion();
            [
                t, &s.p.x, &s.p.y, &s.p.z, &s.v.x, &s.v.y, &s.v.z, &q.w, &q.i, &q.j, &q.k,
            ]
            .map(|x| x.to_bits())
        })
        .collect()
}

#[test]
fn the_same_specification_gives_the_same_trajectory_in_ins_and_in_a_campaign() {
    let d = tempfile::tempdir().unwrap();
    let id = "2017-11-22-11-22-03";
    let mat = shared().join(format!("data/pyshoe-vicon/{id}.mat"));
    let fp = d.path().join("fp.csv");
    run_ok(footmark().arg("footprints").arg(&mat).arg("--out").arg(&fp));
    let manifest = d.path().join("campaign.toml");
    std::fs::write(
        &manifest,
        format!(
            "format = \"footmark-campaign\"\nversion = 1\nname = \"spec\"\n[defaults]\nground_truth = \"footprints\"\n\
             [[subjects]]\nid = \"s\"\ngamma_walk = 3e6\ngamma_run = 1e7\n\
             [[trials]]\nid = \"{id}\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"{}\"\nfootprints = \"fp.csv\"\n\
             [[variants]]\nname = \"auto\"\ngamma = \"auto\"\nekf = \"footmark\"\n\
             [[variants]]\nname = \"auto_rts\"\ngamma = \"auto\"\nsmoother = \"rts\"\n\
             [[variants]]\nname = \"walk_pyshoe\"\ngamma = \"walk\"\ndetector = \"pyshoe\"\nekf = {{ preset = \"paper\", sigma_zupt = 0.02 }}\n",
            mat.display()
        ),
    )
    .unwrap();
    let c = Campaign::load(&manifest).unwrap();
    let traj = |v: &str| footmark_benchmark::run::variant_trajectory(&c, id, v, false).unwrap();

    // `gamma = "auto"`, `smoother = "rts"` is `footmark ins FILE` with no flag (a .mat
    // file is read whole: the offline default smooths it)
    let out = d.path().join("auto.csv");
    let j = run_json(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--out")
            .arg(&out)
            .arg("--json"),
    );
    let rts = traj("auto_rts");
    assert!(rts.len() > 6000);
    assert_eq!(csv_states(&out), traj_states(&rts), "auto_rts");
    assert_eq!(
        j["spec"],
        serde_json::to_value(c.variants[1].spec().unwrap()).unwrap(),
        "the run records the campaign variant's specification"
    );
    assert_eq!(
        (&j["smoother"], &j["mode"]),
        (&"rts".into(), &"batch".into())
    );
    assert_eq!(j["smoother_reason"], "whole_recording");

    // `--causal` is the variant without a smoother (the forward filter); `--smoother rts`
    // the smoothed one, named by the flag
    let causal = d.path().join("causal.csv");
    let jc = run_json(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--causal")
            .arg("--out")
            .arg(&causal)
            .arg("--json"),
    );
    let auto = traj("auto");
    assert_eq!(csv_states(&causal), traj_states(&auto), "auto");
    assert_ne!(traj_states(&rts), traj_states(&auto));
    assert_eq!(jc["smoother"], "none");
    assert_eq!(jc["spec"]["smoother"], "none");
    assert_eq!(jc["smoother_reason"], "causal_requested");
    let flag = d.path().join("rts.csv");
    let jr = run_json(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--smoother")
            .arg("rts")
            .arg("--out")
            .arg(&flag)
            .arg("--json"),
    );
    assert_eq!(csv_states(&flag), traj_states(&rts), "--smoother rts");
    assert_eq!(jr["smoother_reason"], "specified");
    let e = run_err(
        footmark()
            .arg("ins")
            .arg(&mat)
            .args(["--causal", "--smoother", "rts", "--out"])
            .arg(&flag),
    );
    assert!(
        e.contains("'--causal' cannot be used with '--smoother"),
        "{e}"
    );

    // a subject's threshold, another detector and EKF overrides: the campaign's results.json
    // records the spec with the subject's gamma resolved by the campaign; `footmark ins
    // --spec` runs the same specification with that number (its `smoother = "none"`
    // followed: the offline default is for runs that name no smoother)
    let bench = d.path().join("bench");
    run_ok(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(&bench),
    );
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(bench.join("results.json")).unwrap())
            .unwrap();
    let recorded = &results["variants"][2]["spec"];
    assert_eq!(recorded["threshold"], "walk");
    assert_eq!(recorded["detector"]["mode"], "block");
    assert_eq!(recorded["ekf"]["sigma_zupt"], 0.02);
    assert_eq!(recorded["smoother"], "none");
    let mut spec = recorded.clone();
    spec["threshold"] = serde_json::json!(3e6);
    let spec_file = d.path().join("spec.json");
    std::fs::write(&spec_file, spec.to_string()).unwrap();
    let out = d.path().join("walk.csv");
    run_ok(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--spec")
            .arg(&spec_file)
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(
        csv_states(&out),
        traj_states(&traj("walk_pyshoe")),
        "walk_pyshoe"
    );

    // a result file with a recorded spec is itself a --spec input
    let out2 = d.path().join("again.csv");
    let rec = d.path().join("auto.json");
    std::fs::write(&rec, j.to_string()).unwrap();
    run_ok(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--spec")
            .arg(&rec)
            .arg("--out")
            .arg(&out2),
    );
    assert_eq!(
        std::fs::read(&out2).unwrap(),
        std::fs::read(d.path().join("auto.csv")).unwrap()
    );
}

/// A CSV read in blocks (streamed, constant memory) is not smoothed by default; read whole
/// (`--in-memory`) it is; live (`--stream`) it is not, and `--smoother rts` is refused
/// there. The JSON says which ran and why.
#[test]
fn the_offline_default_smooths_only_a_recording_read_whole() {
    let d = tempfile::tempdir().unwrap();
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let csv = d.path().join("walk.csv");
    let log = footmark_io::read_pyshoe_mat(&mat).unwrap().log;
    footmark_io::write_imu_csv(&csv, &log).unwrap();
    let out = d.path().join("x.csv");
    let run = |extra: &[&str]| {
        run_json(
            footmark()
                .arg("ins")
                .arg(&csv)
                .args(extra)
                .arg("--out")
                .arg(&out)
                .arg("--json"),
        )
    };
    let j = run(&[]);
    assert_eq!(
        (&j["mode"], &j["smoother"], &j["smoother_reason"]),
        (&"streamed".into(), &"none".into(), &"streamed_input".into())
    );
    let streamed = std::fs::read(&out).unwrap();
    let j = run(&["--in-memory"]);
    assert_eq!(
        (&j["mode"], &j["smoother"], &j["smoother_reason"]),
        (&"batch".into(), &"rts".into(), &"whole_recording".into())
    );
    assert_eq!(j["spec"]["smoother"], "rts");
    assert_ne!(std::fs::read(&out).unwrap(), streamed);
    let j = run(&["--in-memory", "--causal"]);
    assert_eq!(j["smoother_reason"], "causal_requested");
    assert_eq!(std::fs::read(&out).unwrap(), streamed, "causal = streamed");
    let j = run(&["--stream"]);
    assert_eq!(
        (&j["mode"], &j["smoother"], &j["smoother_reason"]),
        (&"live".into(), &"none".into(), &"streamed_input".into())
    );
    let e = run_err(
        footmark()
            .arg("ins")
            .arg(&csv)
            .args(["--stream", "--smoother", "rts", "--out"])
            .arg(&out),
    );
    assert!(e.contains("--stream cannot be used with --smoother"), "{e}");
    // a --spec file that names no smoother takes the offline default; one that names
    // `none` is followed
    let spec = d.path().join("spec.json");
    for (text, smoother, reason) in [
        (r#"{"detector": "pyshoe"}"#, "rts", "whole_recording"),
        (r#"{"smoother": "none"}"#, "none", "specified"),
    ] {
        std::fs::write(&spec, text).unwrap();
        let j = run_json(
            footmark()
                .arg("ins")
                .arg(&mat)
                .arg("--spec")
                .arg(&spec)
                .arg("--out")
                .arg(&out)
                .arg("--json"),
        );
        assert_eq!(
            (&j["smoother"], &j["smoother_reason"]),
            (&smoother.into(), &reason.into()),
            "{text}"
        );
    }
}

#[test]
fn a_bad_specification_is_named_with_its_file_and_cause() {
    let d = tempfile::tempdir().unwrap();
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let spec = d.path().join("spec.json");
    let out = d.path().join("x.csv");
    let err = |text: &str| {
        std::fs::write(&spec, text).unwrap();
        run_err(
            footmark()
                .arg("ins")
                .arg(&mat)
                .arg("--spec")
                .arg(&spec)
                .arg("--out")
                .arg(&out),
        )
    };
    let e = err(r#"{"gama": 3}"#);
    assert!(
        e.contains(&format!(
            "{}: INS specification: unknown field `gama`",
            spec.display()
        )),
        "{e}"
    );
    let e = err(r#"{"threshold": "walk"}"#);
    assert!(
        e.contains("INS specification: threshold \"walk\" needs a campaign"),
        "{e}"
    );
    let e = err(r#"{"ekf": "kalman"}"#);
    assert!(e.contains("unknown EKF preset 'kalman'"), "{e}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn detect_runs_the_specifications_detector_and_threshold() {
    let d = tempfile::tempdir().unwrap();
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let (zv, a, b) = (
        d.path().join("zv.csv"),
        d.path().join("a.csv"),
        d.path().join("b.csv"),
    );
    // no --gamma: the automatic threshold, as footmark ins; its flags fed back give the
    // default trajectory byte for byte
    let j = run_json(
        footmark()
            .arg("detect")
            .arg(&mat)
            .arg("--out")
            .arg(&zv)
            .arg("--json"),
    );
    assert!(j.get("gamma").is_none(), "{j}");
    assert!(j["spec"]["threshold"]["auto"].is_object(), "{j}");
    let share = j["zero_velocity_fraction"].as_f64().unwrap();
    assert!(share > 0.1 && share < 0.8, "{share}");
    run_ok(
        footmark()
            .arg("ins")
            .arg(&mat)
            .arg("--zv")
            .arg(&zv)
            .arg("--out")
            .arg(&a),
    );
    run_ok(footmark().arg("ins").arg(&mat).arg("--out").arg(&b));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // a fixed gamma is recorded as before, and in the spec
    let j = run_json(
        footmark()
            .arg("detect")
            .arg(&mat)
            .args(["--gamma", "3e6", "--out"])
            .arg(&zv)
            .arg("--json"),
    );
    assert_eq!(j["gamma"], 3e6);
    assert_eq!(j["spec"]["threshold"], 3e6);
}
