//! `footmark footprints`, then `footmark bench` and `footmark report` on a footprint
//! campaign of shared Vicon trials, as a user runs them (FOOTMARK_SHARED; fails when the
//! data are missing).

mod common;
use common::{footmark, run_err, run_json, run_ok, shared};

#[test]
fn footprints_from_vicon_then_bench_then_report() {
    let d = tempfile::tempdir().unwrap();
    let trials = ["2017-11-22-11-22-03", "2017-11-22-11-22-46"];
    std::fs::create_dir_all(d.path().join("fp")).unwrap();
    let mut manifest = String::from(
        "format = \"footmark-campaign\"\nversion = 1\nname = \"two Vicon walks\"\n[defaults]\nground_truth = \"footprints\"\ndetector = \"pyshoe\"\nekf = \"pyshoe\"\n[[subjects]]\nid = \"s\"\ngamma_walk = 3e6\ngamma_run = 1e7\n",
    );
    for id in trials {
        let mat = shared().join(format!("data/pyshoe-vicon/{id}.mat"));
        let out = d.path().join(format!("fp/{id}.csv"));
        let j = run_json(
            footmark()
                .arg("footprints")
                .arg(&mat)
                .arg("--out")
                .arg(&out)
                .arg("--json"),
        );
        assert_eq!(j["format"], "footmark-footprints");
        let text = std::fs::read_to_string(&out).unwrap();
        assert_eq!(text.lines().next(), Some("t,x,y,z"));
        let n = j["footprints"].as_u64().unwrap() as usize;
        assert_eq!(text.lines().count(), n + 1);
        // a walk of about 30 s: one footprint per stride of the tracked foot
        assert!(n > 15 && n < 60, "{n} footprints");
        let median = j["median_interval_s"].as_f64().unwrap();
        assert!(median > 0.6 && median < 1.6, "median stride {median} s");
        manifest.push_str(&format!(
            "[[trials]]\nid = \"{id}\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"{}\"\nfootprints = \"fp/{id}.csv\"\n",
            mat.display()
        ));
    }
    let m = d.path().join("campaign.toml");
    std::fs::write(&m, manifest).unwrap();
    let bench = d.path().join("bench");
    let b = run_json(
        footmark()
            .arg("bench")
            .arg(&m)
            .arg("--out")
            .arg(&bench)
            .arg("--json"),
    );
    assert_eq!(b["table2"]["metric"], "footprint_mean");
    assert!(b["failed"].as_array().unwrap().is_empty(), "{b}");
    let text =
        String::from_utf8(run_ok(footmark().arg("bench").arg(&m).arg("--out").arg(&bench)).stdout)
            .unwrap();
    assert!(text.contains("mean error at the footprints"), "{text}");
    let rep = d.path().join("report");
    let r = run_json(
        footmark()
            .arg("report")
            .arg(&bench)
            .arg("--out")
            .arg(&rep)
            .arg("--json"),
    );
    let figs: Vec<String> = r["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap_or_default().to_string())
        .collect();
    for id in trials {
        let name = format!("footprints_two_Vicon_walks_trial_{id}");
        assert!(figs.contains(&name), "{figs:?}");
    }
    assert!(rep.join("report.pdf").is_file() && rep.join("index.html").is_file());
    // a truth without a moving foot has no footprints: a clear error naming the file
    let still = d.path().join("still.csv");
    std::fs::write(&still, "t,x,y,z\n0,0,0,0\n0.01,0,0,0\n0.02,0,0,0\n").unwrap();
    let e = run_err(
        footmark()
            .arg("footprints")
            .arg(&still)
            .arg("--out")
            .arg(d.path().join("x.csv")),
    );
    assert!(
        e.contains(&format!("{}: 0 stance(s)", still.display())),
        "{e}"
    );
    assert!(!d.path().join("x.csv").exists());
}
