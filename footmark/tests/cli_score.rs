//! `footmark score`: one trajectory against a dense truth or a marker map.

mod common;

use common::{footmark, run_err, run_json, run_ok, simulate_hallway, trial};
use nalgebra::{UnitQuaternion, Vector3};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A wandering foot-like track \[m\] at time `t` \[s\]: forward motion with a step rhythm.
fn truth_at(t: f64) -> Vector3<f64> {
    let step = 0.3 * (t * 2.0 * std::f64::consts::PI * 0.9).sin();
    Vector3::new(
        3.0 * (0.21 * t).sin() + 0.5 * t + 0.2 * step,
        2.0 * (0.13 * t).cos() + 0.1 * (1.7 * t).sin(),
        0.05 * step.abs() + 0.01 * t,
    )
}

fn attitude_at(t: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.1 * (0.7 * t).sin(), 0.05 * t.cos(), 0.3 * t)
}

/// TUM rows of `(t, p, q)`.
fn tum(rows: impl Iterator<Item = (f64, Vector3<f64>, UnitQuaternion<f64>)>) -> String {
    let mut s = String::from("# timestamp tx ty tz qx qy qz qw\n");
    for (t, p, q) in rows {
        let c = q.quaternion().coords;
        let _ = writeln!(
            s,
            "{t} {} {} {} {} {} {} {}",
            p.x, p.y, p.z, c.x, c.y, c.z, c.w
        );
    }
    s
}

const TRUTH_RATE: f64 = 200.0;
const EST_RATE: f64 = 100.0;
/// `t_truth = t_estimate + OFFSET`: 0.37 s, 74 truth samples.
const OFFSET: f64 = 0.37;

/// Writes the truth (200 Hz, 60 s, Unix-like clock start 1000 s) and an estimate (100 Hz,
/// 50 s, its clock OFFSET behind) in the estimate frame of `transform` (truth =
/// scale R est + t): the files.
fn simulated_pair(
    dir: &Path,
    name: &str,
    r: UnitQuaternion<f64>,
    t: Vector3<f64>,
    scale: f64,
) -> (PathBuf, PathBuf) {
    let t0 = 1000.0;
    let truth = tum((0..(60.0 * TRUTH_RATE) as usize).map(|i| {
        let ti = i as f64 / TRUTH_RATE;
        (t0 + ti, truth_at(ti), attitude_at(ti))
    }));
    let est = tum((0..(50.0 * EST_RATE) as usize).map(|i| {
        let ti = 2.0 + i as f64 / EST_RATE; // truth time since t0
        let p = r.inverse() * (truth_at(ti) - t) / scale;
        let q = r.inverse() * attitude_at(ti);
        (t0 + ti - OFFSET, p, q)
    }));
    let (tp, ep) = (dir.join("truth.tum"), dir.join(format!("{name}.tum")));
    std::fs::write(&tp, truth).unwrap();
    std::fs::write(&ep, est).unwrap();
    (ep, tp)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The time offset is recovered within one sample and the transform by each alignment;
/// the errors are then those of interpolation alone.
#[test]
fn simulated_offset_and_transform_recovered_by_each_alignment() {
    let d = tempfile::tempdir().unwrap();
    let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -2.4);
    let tilt = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let tr = Vector3::new(-7.0, 4.5, 1.2);
    let cases = [
        ("none", UnitQuaternion::identity(), Vector3::zeros(), 1.0),
        ("first-pose", tilt, tr, 1.0),
        ("se3", tilt, tr, 1.0),
        ("sim3", tilt, tr, 0.8),
        ("planar", yaw, tr, 1.0),
        ("pyshoe", yaw, tr, 1.0),
    ];
    for (align, r, t, scale) in cases {
        let (est, truth) = simulated_pair(d.path(), align, r, t, scale);
        let v = run_json(
            footmark()
                .arg("score")
                .arg(&est)
                .arg("--truth")
                .arg(&truth)
                .args(["--align", align, "--time-offset", "estimate", "--json"]),
        );
        assert_eq!(v["format"], "footmark-score");
        assert_eq!(v["version"], 2);
        let s = &v["dense"];
        assert_eq!(s["alignment"], align);
        let off = f(&s["time"]["offset_s"]);
        assert!(
            (off - OFFSET).abs() < 1.0 / EST_RATE,
            "{align}: offset {off}"
        );
        assert!((off - OFFSET).abs() < 1e-4, "{align}: offset {off}");
        let x = &s["transform"];
        let w: Vec<f64> = (0..4).map(|k| f(&x["rotation_wxyz"][k])).collect();
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w[0], w[1], w[2], w[3]));
        assert!(q.angle_to(&r) < 1e-5, "{align}: rotation {x}");
        let got = Vector3::new(
            f(&x["translation_m"][0]),
            f(&x["translation_m"][1]),
            f(&x["translation_m"][2]),
        );
        assert!((got - t).norm() < 1e-4, "{align}: translation {x}");
        assert!((f(&x["scale"]) - scale).abs() < 1e-6, "{align}");
        assert!(f(&s["ape_3d"]["max_m"]) < 1e-3, "{align}: {}", s["ape_3d"]);
        assert!(f(&s["rpe"]["stats"]["max_m"]) < 1e-3, "{align}");
    }
}

/// With the clocks related as they are (the given offset), the default alignment (planar)
/// scores a yaw-and-translation frame change as zero; assuming the same clock does not.
#[test]
fn new_user_defaults_give_a_sound_answer() {
    let d = tempfile::tempdir().unwrap();
    let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.9);
    let (est, truth) = simulated_pair(d.path(), "est", yaw, Vector3::new(1.0, 2.0, 0.0), 1.0);
    // no flags: text on stdout, the clocks assumed the same (0.37 s of motion apart)
    let out = run_ok(footmark().arg("score").arg(&est).arg("--truth").arg(&truth));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("APE [m]"), "{text}");
    assert!(text.contains("offset 0.0000 s (given)"), "{text}");
    assert!(text.contains("planar"), "{text}");
    let v = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&truth)
            .args(["--time-offset", "0.37", "--json"]),
    );
    assert_eq!(v["dense"]["alignment"], "planar");
    assert!(f(&v["dense"]["ape_3d"]["max_m"]) < 1e-6);
    // nothing to score against: a usage error naming the choices
    let err = run_err(footmark().arg("score").arg(&est));
    assert!(err.contains("--truth"), "{err}");
}

/// footmark's own INS trajectory of a pyshoe trial, scored against that trial's `gt`
/// with pyshoe's alignment, reproduces `footmark vicon-eval`'s ARMSE for the trial.
#[test]
fn round_trip_reproduces_vicon_eval_armse() {
    let d = tempfile::tempdir().unwrap();
    let vicon = d.path().join("vicon");
    std::fs::create_dir(&vicon).unwrap();
    let mat = vicon.join("2017-11-22-11-22-03.mat");
    std::fs::copy(trial(), &mat).unwrap();
    let est = d.path().join("est.csv");
    let flags = [
        "--detector",
        "shoe",
        "--mode",
        "block",
        "--window",
        "5",
        "--sigma-a",
        "0.00098",
        "--sigma-w",
        "8.7266463e-5",
        "--gravity",
        "9.8029",
        "--gamma",
        "2e7",
        "--ekf",
        "pyshoe",
    ];
    // the forward filter, as vicon-eval runs by default (`ins` smooths a .mat by default)
    run_ok(
        footmark()
            .arg("ins")
            .arg(&mat)
            .args(flags)
            .arg("--causal")
            .arg("--out")
            .arg(&est),
    );
    let ve = run_json(
        footmark()
            .arg("vicon-eval")
            .arg(&vicon)
            .args(flags)
            .arg("--json"),
    );
    let row = &ve["trials"][0];
    let v = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&mat)
            .args(["--align", "pyshoe", "--json"]),
    );
    let s = &v["dense"];
    assert_eq!(v["truth"]["format"], "pyshoe-mat");
    assert_eq!(v["truth"]["frame"], "pyshoe");
    assert_eq!(s["time"]["outside"], 0);
    for (mine, theirs) in [("armse_2d_m", "armse_2d"), ("armse_3d_m", "armse_3d")] {
        let (a, b) = (f(&s[mine]), f(&row[theirs]));
        assert!((a - b).abs() < 1e-12, "{mine}: score {a} vicon-eval {b}");
    }
    // its 2D RMSE is vicon-eval's too (the usual RMSE after the same alignment)
    assert!((f(&s["ape_2d"]["rmse_m"]) - f(&row["rmse_2d"])).abs() < 1e-12);
    // and the default (planar) alignment, optimistic, scores it no worse in 3D RMSE
    let p = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&mat)
            .arg("--json"),
    );
    assert!(f(&p["dense"]["ape_3d"]["rmse_m"]) <= f(&s["ape_3d"]["rmse_m"]) + 1e-12);
    assert!(f(&p["dense"]["ape_2d"]["rmse_m"]) < 0.5, "{}", p["dense"]);
}

/// Malformed TUM and CSV files: the error names the file once, first, then the line and
/// the column, then the cause.
#[test]
fn malformed_trajectories_name_file_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let good = d.path().join("good.tum");
    std::fs::write(&good, "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n").unwrap();
    let cases = [
        (
            "bad.tum",
            "# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n1 1 0 zz 0 0 0 1\n",
            "line 3, column 'tz': 'zz' is not a number",
        ),
        (
            "short.tum",
            "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 1\n",
            "line 2: expected 8 fields (timestamp tx ty tz qx qy qz qw), found 7",
        ),
        (
            "bad.csv",
            "t,x,y,z\n0,0,0,0\n1,1,0,0\n2,2,,0\n",
            "line 4, column 'y': '' is not a number",
        ),
        (
            "back.csv",
            "time,x,y,z\n0,0,0,0\n1,1,0,0\n0.5,2,0,0\n",
            "line 4, column 'time': time 0.5 s is not after the previous row's 1 s",
        ),
    ];
    for (name, text, cause) in cases {
        let p = d.path().join(name);
        std::fs::write(&p, text).unwrap();
        for (est, truth) in [(&p, &good), (&good, &p)] {
            let err = run_err(footmark().arg("score").arg(est).arg("--truth").arg(truth));
            let expect = format!("footmark: error: {}: {cause}", p.display());
            assert_eq!(err.trim_end(), expect);
        }
    }
}

/// `--plot` writes the aligned tracks as SVG or PDF; an unknown extension is an error.
#[test]
fn plot_svg_and_pdf() {
    let d = tempfile::tempdir().unwrap();
    let (est, truth) = simulated_pair(
        d.path(),
        "est",
        UnitQuaternion::identity(),
        Vector3::zeros(),
        1.0,
    );
    for ext in ["svg", "pdf"] {
        let plot = d.path().join(format!("aligned.{ext}"));
        let v = run_json(
            footmark()
                .arg("score")
                .arg(&est)
                .arg("--truth")
                .arg(&truth)
                .arg("--plot")
                .arg(&plot)
                .arg("--json"),
        );
        assert_eq!(v["plot"], plot.display().to_string());
        let bytes = std::fs::read(&plot).unwrap();
        match ext {
            "svg" => assert!(String::from_utf8_lossy(&bytes).contains("ground truth")),
            _ => assert!(bytes.starts_with(b"%PDF")),
        }
    }
    let err = run_err(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&truth)
            .arg("--plot")
            .arg(d.path().join("x.png")),
    );
    assert!(err.contains("expected a .svg or .pdf file"), "{err}");
}

/// Against the markers of a simulated hallway trial: `footmark ins`'s trajectory with the
/// settings of the campaign's `gamma_walk` variant, scored at the trigger presses, scores
/// exactly (bit for bit) as `footmark bench` scores that variant.
#[test]
fn markers_score_as_the_campaign_does() {
    let d = tempfile::tempdir().unwrap();
    simulate_hallway(d.path());
    let manifest = d.path().join("campaign/campaign.toml");
    let c = footmark_benchmark::Campaign::load(&manifest).unwrap();
    let t = &c.trials[0];
    let gamma = c.subjects[&t.subject].gamma_walk;
    let est = d.path().join("est.csv");
    run_ok(
        footmark()
            .arg("ins")
            .arg(&t.imu)
            .args(["--gamma", &gamma.to_string(), "--ekf", "paper", "--out"])
            .arg(&est),
    );
    let v = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--campaign")
            .arg(&manifest)
            .args(["--trial", &t.id, "--json"]),
    );
    let s = &v["marker_score"]["score"];
    assert_eq!(s["alignment"], "causal");
    assert_eq!(s["visits"].as_array().unwrap().len(), t.visits.len());
    let out = d.path().join("bench");
    run_ok(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(&out),
    );
    let r: Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let trial = r["trials"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["id"] == t.id.as_str())
        .unwrap();
    let walk = trial["variants"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["variant"] == "gamma_walk")
        .unwrap();
    let b = &walk["scores"][0];
    for k in [
        "furthest_point_error_m",
        "rmse_m",
        "mean_error_m",
        "max_error_m",
        "loop_closure_m",
        "path_length_m",
    ] {
        assert_eq!(s[k], b[k], "{k}");
    }
    // the same through --map, --triggers and --visits, the markers in a map file
    let markers: Vec<String> = c
        .markers
        .iter()
        .map(|(id, p)| {
            format!(
                "{{\"id\": {id}, \"position\": [{:?}, {:?}, {:?}], \"rotation\": {{\"w\": 1.0, \"x\": 0.0, \"y\": 0.0, \"z\": 0.0}}}}",
                p.x, p.y, p.z
            )
        })
        .collect();
    let map = d.path().join("map.json");
    std::fs::write(
        &map,
        format!(
            "{{\"schema_version\": 1, \"origin_marker\": 1, \"method\": \"truth\", \"markers\": [{}]}}",
            markers.join(", ")
        ),
    )
    .unwrap();
    let visits: Vec<String> = t.visits.iter().map(|v| v.to_string()).collect();
    let m = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--map")
            .arg(&map)
            .arg("--triggers")
            .arg(t.triggers.as_ref().unwrap())
            .arg("--visits")
            .arg(visits.join(","))
            .arg("--json"),
    );
    let ms = &m["marker_score"]["score"];
    for k in ["furthest_point_error_m", "rmse_m", "visits"] {
        assert_eq!(ms[k], s[k], "{k}");
    }
    // the simulated route is not straight between markers: the path length is the
    // straight lines' without the campaign's route polyline
    assert!(f(&ms["path_length_m"]) > 0.0);
    // a marker the map does not have
    let err = run_err(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--map")
            .arg(&map)
            .arg("--triggers")
            .arg(t.triggers.as_ref().unwrap())
            .args(["--visits", "1,99"]),
    );
    assert!(err.contains("visits: marker 99 is not in"), "{err}");
}

/// `footmark report` on a folder of `footmark score --json` results (two estimates of a
/// Vicon trial against its truth, one simulated hallway trial at its markers) draws each
/// study's figures from the files alone: per trial the aligned tracks against the truth,
/// the error against distance, the CDF, and the markers study's loop-closure bars.
#[test]
fn report_of_score_results() {
    let d = tempfile::tempdir().unwrap();
    let res = d.path().join("scores");
    std::fs::create_dir(&res).unwrap();
    let mat = trial();
    for g in ["2e7", "1e8"] {
        let est = d.path().join(format!("ins_{g}.csv"));
        run_ok(
            footmark()
                .arg("ins")
                .arg(&mat)
                .args(["--gamma", g, "--out"])
                .arg(&est),
        );
        let out = run_ok(
            footmark()
                .arg("score")
                .arg(&est)
                .arg("--truth")
                .arg(&mat)
                .arg("--json"),
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(v["track"]["points"].as_array().unwrap().len() > 10, "{g}");
        std::fs::write(res.join(format!("dense_{g}.json")), &out.stdout).unwrap();
    }
    simulate_hallway(d.path());
    let manifest = d.path().join("campaign/campaign.toml");
    let c = footmark_benchmark::Campaign::load(&manifest).unwrap();
    let t = &c.trials[0];
    let est = d.path().join("hallway_est.csv");
    run_ok(
        footmark()
            .arg("ins")
            .arg(&t.imu)
            .args([
                "--gamma",
                &c.subjects[&t.subject].gamma_walk.to_string(),
                "--out",
            ])
            .arg(&est),
    );
    let out = run_ok(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--campaign")
            .arg(&manifest)
            .args(["--trial", &t.id, "--json"]),
    );
    let m: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        m["track"]["points"].as_array().unwrap().len(),
        t.visits.len()
    );
    std::fs::write(res.join("markers.json"), &out.stdout).unwrap();
    let v = run_json(
        footmark()
            .arg("report")
            .arg(&res)
            .arg("--out")
            .arg(d.path().join("report"))
            .arg("--json"),
    );
    let names: Vec<&str> = v["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    let stem = mat.file_name().unwrap().to_string_lossy().replace('.', "_");
    let trig = t.triggers.as_ref().unwrap();
    let trig = trig
        .file_name()
        .unwrap()
        .to_string_lossy()
        .replace('.', "_");
    for want in [
        format!("dense_footmark_score_trial_{stem}"),
        "dense_footmark_score_error_vs_distance".into(),
        "dense_footmark_score_error_cdf".into(),
        format!("markers_footmark_score_trial_{trig}"),
        "markers_footmark_score_error_vs_distance".into(),
        "markers_footmark_score_error_cdf".into(),
        "markers_footmark_score_closures".into(),
    ] {
        assert!(names.contains(&want.as_str()), "{want} not in {names:?}");
    }
    let svg = std::fs::read_to_string(d.path().join(format!(
        "report/figures/dense_footmark_score_trial_{stem}.svg"
    )))
    .unwrap();
    for l in ["ins_2e7.csv", "ins_1e8.csv", "truth"] {
        assert!(svg.contains(l), "legend lacks {l}");
    }
    let findings = std::fs::read_to_string(
        d.path()
            .join("report/tables/dense_footmark_score_findings.csv"),
    )
    .unwrap();
    assert!(
        findings.contains("has the lowest mean 2D APE RMSE"),
        "{findings}"
    );
}
