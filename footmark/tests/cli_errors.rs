//! Issue #19, second round, through the built binaries: plausibility warnings in
//! vicon-eval, bench and vicon-eval's F-beta tuning (`--strict` makes them errors); one
//! error style in every command (the file, once, first, on one line); a closed stdout in
//! every computing command; CSV files with mixed line endings.

mod common;
use common::{
    footmark, footmark_vision, run_err, run_json, run_ok, shared, simulate_hallway, trial,
};
use footmark_io::{read_pyshoe_mat, write_mat, MatValue};
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Stdio;

fn photo() -> PathBuf {
    shared().join("data/apriltag-photos/33369213973_9d9bb4cc96_c.jpg")
}

/// A plausible IMU CSV text: `n` samples at 200 Hz at rest, gravity on z, a slow yaw.
fn csv_text(n: usize) -> String {
    let mut s = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..n {
        let wobble = 0.01 * ((i as f64) * 0.1).sin();
        s.push_str(&format!("{},{wobble},0,9.81,0,0,0.01\n", i as f64 * 0.005));
    }
    s
}

/// What is wrong with the style of `err` (one line, naming `file` once, first, no part
/// repeated), if anything.
fn style_problem(err: &str, file: &Path) -> Option<String> {
    let name = file.display().to_string();
    let msg = err.trim_end();
    let body = msg.strip_prefix("footmark: error: ").unwrap_or(msg);
    let parts: Vec<&str> = body.split(": ").collect();
    if msg.lines().count() != 1 {
        Some("not one line".into())
    } else if msg.matches(&name).count() != 1 {
        Some("file not named exactly once".into())
    } else if !body.starts_with(&name) {
        Some("does not lead with the file".into())
    } else {
        parts
            .windows(2)
            .find(|w| w[0] == w[1])
            .map(|w| format!("'{}' repeated", w[0]))
    }
}

/// The message names `file` exactly once, first, on one line.
fn leads_with_file_once(err: &str, file: &Path, what: &str) {
    if let Some(p) = style_problem(err, file) {
        panic!("{what}: {p}: {err}");
    }
}

/// The real trial with its specific force divided by g (a file recorded in g, read as m/s^2).
fn trial_in_g(dir: &Path) -> PathBuf {
    let t = read_pyshoe_mat(&trial()).unwrap();
    let log = &t.log;
    let n = log.len();
    let mut imu = Vec::with_capacity(6 * n);
    for c in 0..3 {
        imu.extend(log.accel().iter().map(|a| a[c] / 9.80665));
    }
    for c in 0..3 {
        imu.extend(log.gyro().iter().map(|g| g[c]));
    }
    let truth = log.truth().expect("the trial has truth");
    let mut gt = Vec::with_capacity(3 * n);
    for c in 0..3 {
        gt.extend(truth.iter().map(|p| p[c]));
    }
    let zv: Vec<f64> = t.zv["zv_shoe_opt"]
        .iter()
        .map(|&z| f64::from(u8::from(z)))
        .collect();
    let p = dir.join("2017-11-22-11-22-03.mat");
    let d = |rows, cols, data| MatValue::Double { rows, cols, data };
    write_mat(
        &p,
        &[
            ("imu", d(n, 6, imu)),
            ("ts", d(1, n, log.t().to_vec())),
            ("gt", d(n, 3, gt)),
            ("zv_shoe_opt", d(1, n, zv)),
            ("G_shoe_opt", d(1, 1, vec![t.gammas["G_shoe_opt"]])),
        ],
    )
    .unwrap();
    p
}

#[test]
fn vicon_eval_and_its_fscore_tuning_warn_about_g_units_and_fail_under_strict() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("trials");
    std::fs::create_dir(&dir).unwrap();
    let p = trial_in_g(&dir);
    let out = run_ok(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--zv", "stored", "--json"]),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning") && err.contains("looks like g"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["warnings"].as_array().expect("warnings in the JSON");
    assert_eq!(w.len(), 1, "{w:?}");
    let w = w[0].as_str().unwrap();
    assert!(w.starts_with(&p.display().to_string()), "{w}");
    assert!(
        w.contains("--accel-unit g") || w.contains("looks like g"),
        "{w}"
    );
    for gamma in [None, Some("fscore"), Some("fscore-global")] {
        let mut c = footmark();
        c.arg("vicon-eval").arg(&dir).arg("--strict");
        match gamma {
            Some(g) => c.args(["--gamma", g]),
            None => c.args(["--zv", "stored"]),
        };
        let err = run_err(&mut c);
        leads_with_file_once(&err, &p, &format!("vicon-eval --strict {gamma:?}"));
        assert!(
            err.contains("looks like g") && err.contains("--strict"),
            "{err}"
        );
    }
    // the original trial: no warning
    let v = run_json(
        footmark()
            .arg("vicon-eval")
            .arg(trial().parent().unwrap())
            .args(["--zv", "stored", "--strict", "--json"]),
    );
    assert!(v.get("warnings").is_none(), "{v}");
}

/// A one-trial campaign simulated into `dir`; returns the manifest and the trial's IMU CSV.
fn one_trial_campaign(dir: &Path) -> (PathBuf, PathBuf) {
    simulate_hallway(dir);
    let manifest = dir.join("campaign/campaign.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    // keep the first trial only
    let first = text.find("[[trials]]").unwrap();
    let second = text[first + 1..]
        .find("[[trials]]")
        .map_or(text.len(), |k| first + 1 + k);
    std::fs::write(&manifest, &text[..second]).unwrap();
    (manifest, dir.join("campaign/trials/s1_walk_1.csv"))
}

#[test]
fn bench_warns_about_g_units_and_fails_under_strict() {
    let d = tempfile::tempdir().unwrap();
    let (manifest, imu) = one_trial_campaign(d.path());
    let text = std::fs::read_to_string(&imu).unwrap();
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        if i == 0 {
            out.push_str(l);
        } else {
            let c: Vec<&str> = l.split(',').collect();
            let g = |k: usize| c[k].parse::<f64>().unwrap() / 9.80665;
            out.push_str(&format!(
                "{},{},{},{},{}",
                c[0],
                g(1),
                g(2),
                g(3),
                c[4..].join(",")
            ));
        }
        out.push('\n');
    }
    std::fs::write(&imu, out).unwrap();
    let o = run_ok(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(d.path().join("bench"))
            .arg("--json"),
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["warnings"].as_array().expect("warnings in the JSON");
    assert_eq!(w.len(), 1, "{w:?}");
    let w = w[0].as_str().unwrap();
    assert!(
        w.starts_with(&imu.display().to_string()) && w.contains("looks like g"),
        "{w}"
    );
    let err = run_err(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(d.path().join("bench2"))
            .arg("--strict"),
    );
    leads_with_file_once(&err, &imu, "bench --strict");
    assert!(
        err.contains("looks like g") && err.contains("--strict") && err.contains("s1_walk_1'"),
        "{err}"
    );
}

#[test]
fn mixed_line_endings_read_as_the_plain_file_and_errors_name_the_line() {
    let d = tempfile::tempdir().unwrap();
    let text = csv_text(400);
    let ends = ["\r", "\n", "\r\n"];
    let mixed = |text: &str| -> String {
        text.lines()
            .enumerate()
            .map(|(i, l)| format!("{l}{}", ends[i % 3]))
            .collect()
    };
    let plain = d.path().join("plain.csv");
    std::fs::write(&plain, &text).unwrap();
    let mix = d.path().join("mixed.csv");
    std::fs::write(&mix, mixed(&text)).unwrap();
    let want = run_json(footmark().arg("info").arg(&plain).arg("--json"));
    let got = run_json(footmark().arg("info").arg(&mix).arg("--json"));
    for k in ["samples", "rate_hz", "duration_s"] {
        assert_eq!(got[k], want[k], "{k}");
    }
    // a bad cell on line 150 (after a CR-only line end and before one) is found there
    let bad: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 149 {
                "0.74,x,0,9.81,0,0,0.01"
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let p = d.path().join("bad.csv");
    std::fs::write(&p, mixed(&bad)).unwrap();
    let err = run_err(footmark().arg("info").arg(&p));
    leads_with_file_once(&err, &p, "mixed");
    assert!(err.contains("line 150"), "{err}");
}

/// (command and arguments, needs footmark-vision)
fn computing_commands(d: &Path) -> Vec<(Vec<OsString>, bool)> {
    let csv = d.join("ok.csv");
    std::fs::write(&csv, csv_text(400)).unwrap();
    let (manifest, _) = one_trial_campaign(&d.join("sim"));
    let model = d.join("sim/campaign/models/subject1.json");
    run_ok(
        footmark()
            .args(["simulate", "--scenario", "survey", "--seed", "3", "--out"])
            .arg(d.join("svy")),
    );
    let vicon = d.join("vicon");
    std::fs::create_dir(&vicon).unwrap();
    std::fs::copy(trial(), vicon.join("2017-11-22-11-22-03.mat")).unwrap();
    let est = d.join("est.tum");
    run_ok(footmark().arg("ins").arg(trial()).arg("--out").arg(&est));
    let o = |s: &str| OsString::from(s);
    let p = |p: PathBuf| p.into_os_string();
    vec![
        (vec![o("info"), p(csv.clone())], false),
        (vec![o("score"), p(est), o("--truth"), p(trial())], false),
        (
            vec![
                o("survey"),
                p(d.join("svy/forward.csv")),
                o("--mc-samples"),
                o("0"),
                o("--out"),
                p(d.join("map.json")),
            ],
            false,
        ),
        (
            vec![
                o("classify"),
                p(model),
                p(d.join("sim/campaign/trials/s1_walk_1.csv")),
            ],
            false,
        ),
        (vec![o("detect-tags"), p(photo())], true),
        (vec![o("tune"), p(trial())], false),
        (
            vec![o("tags"), o("--ids"), o("1"), o("--out"), p(d.join("tags"))],
            true,
        ),
        (
            vec![
                o("simulate"),
                o("--scenario"),
                o("survey"),
                o("--out"),
                p(d.join("svy2")),
            ],
            false,
        ),
        (
            vec![o("vicon-eval"), p(vicon), o("--zv"), o("stored")],
            false,
        ),
        (
            vec![o("bench"), p(manifest), o("--out"), p(d.join("bench"))],
            false,
        ),
        (
            vec![
                o("demo"),
                o("--subjects"),
                o("1"),
                o("--trials"),
                o("1"),
                o("--out"),
                p(d.join("demo")),
            ],
            false,
        ),
    ]
}

#[test]
fn every_computing_command_ends_quietly_on_a_closed_stdout() {
    use std::os::unix::process::ExitStatusExt;
    let d = tempfile::tempdir().unwrap();
    for (args, vision) in computing_commands(d.path()) {
        for json in [false, true] {
            let mut c = if vision {
                footmark_vision()
            } else {
                footmark()
            };
            c.args(&args);
            if json {
                c.arg("--json");
            }
            let mut child = c
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            drop(child.stdout.take()); // the reader is gone before anything is printed
            let out = child.wait_with_output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                !err.contains("panicked") && !err.contains("Broken pipe"),
                "{args:?} json {json}: {err}"
            );
            assert!(
                out.status.signal() == Some(13) || out.status.success(),
                "{args:?} json {json}: {:?}\n{err}",
                out.status
            );
        }
    }
}

/// Every command that reads a file, with a missing, an empty and a malformed one: the
/// error leads with the file, names it once and is one line.
#[test]
fn every_command_names_a_bad_file_once_first_on_one_line() {
    let d = tempfile::tempdir().unwrap();
    let dp = d.path();
    let good_csv = dp.join("ok.csv");
    std::fs::write(&good_csv, csv_text(400)).unwrap();
    let good_svy = dp.join("svy");
    run_ok(
        footmark()
            .args(["simulate", "--scenario", "survey", "--seed", "3", "--out"])
            .arg(&good_svy),
    );
    // (name, extension, malformed content)
    let kinds: [(&str, &str, &[u8]); 5] = [
        ("csv", "csv", b"t,ax,ay,az,gx,gy,gz\n0,1,2\n"),
        ("mat", "mat", b"MATLAB 5.0 MAT-file, nothing else"),
        ("json", "json", b"{\"classes\": [1, 2"),
        ("image", "png", b"\x89PNG\r\n\x1a\nnot an image"),
        (
            "toml",
            "toml",
            b"format = \"footmark-campaign\"\nversion = [\n",
        ),
    ];
    let file = |kind: &str, bad: &str| -> PathBuf {
        let (_, ext, content) = kinds.iter().find(|k| k.0 == kind).unwrap();
        let p = dp.join(format!("{bad}-{kind}.{ext}"));
        match bad {
            "missing" => {}
            "empty" => std::fs::write(&p, "").unwrap(),
            _ => std::fs::write(&p, content).unwrap(),
        }
        p
    };
    let out = dp.join("out");
    let (_, _) = one_trial_campaign(&dp.join("sim"));
    let good_model = dp.join("sim/campaign/models/subject1.json");
    // (command words before the file, words after, kind of the file, vision)
    type Case = (Vec<OsString>, Vec<OsString>, &'static str, bool);
    let o = |s: &str| OsString::from(s);
    let cases: Vec<Case> = vec![
        (vec![o("info")], vec![], "csv", false),
        (vec![o("info")], vec![], "mat", false),
        (
            vec![o("ins")],
            vec![o("--out"), out.join("t.csv").into()],
            "csv",
            false,
        ),
        (
            vec![o("detect")],
            vec![o("--gamma"), o("1e5"), o("--out"), out.join("d.csv").into()],
            "csv",
            false,
        ),
        (vec![o("tune")], vec![], "mat", false),
        (vec![o("tune")], vec![], "csv", false),
        (
            vec![o("classify")],
            vec![good_csv.clone().into()],
            "json",
            false,
        ),
        (
            vec![o("survey")],
            vec![o("--out"), out.join("m.json").into()],
            "csv",
            false,
        ),
        (
            vec![
                o("survey"),
                good_svy.join("forward.csv").into(),
                o("--out"),
                out.join("m.json").into(),
                o("--layout"),
            ],
            vec![],
            "json",
            false,
        ),
        (vec![o("points")], vec![], "csv", false),
        (
            vec![o("bench")],
            vec![o("--out"), out.join("b").into()],
            "toml",
            false,
        ),
        (vec![o("detect-tags")], vec![], "image", true),
        (
            vec![o("classify"), good_model.clone().into()],
            vec![],
            "csv",
            false,
        ),
        (
            vec![
                o("survey"),
                good_svy.join("forward.csv").into(),
                o("--out"),
                out.join("m.json").into(),
                o("--backward"),
            ],
            vec![],
            "csv",
            false,
        ),
        (
            vec![o("tune"), trial().into(), o("--labels")],
            vec![],
            "csv",
            false,
        ),
        (
            vec![o("train"), o("--out"), out.join("model.json").into()],
            vec![],
            "walk=csv",
            false,
        ),
        (
            vec![
                o("camera-gt"),
                photo().into(),
                o("--intrinsics"),
                o("640,480,500,500,320,240"),
                o("--out"),
                out.join("cam.tum").into(),
                o("--map"),
            ],
            vec![],
            "json",
            true,
        ),
    ];
    let mut failures = Vec::new();
    for (before, after, kind, vision) in &cases {
        for bad in ["missing", "empty", "malformed"] {
            let mut c = if *vision {
                footmark_vision()
            } else {
                footmark()
            };
            c.args(before);
            let p = match kind.strip_prefix("walk=") {
                Some(k) => {
                    let p = file(k, bad);
                    let mut arg = OsString::from("--class=walk=");
                    arg.push(&p);
                    c.arg(arg);
                    p
                }
                None => {
                    let p = file(kind, bad);
                    c.arg(&p);
                    p
                }
            };
            c.args(after);
            let o = c.output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr).into_owned();
            let what = format!("{before:?} {bad} {kind}");
            if o.status.success() {
                failures.push(format!("{what}: succeeded"));
                continue;
            }
            if let Some(problem) = style_problem(&err, &p) {
                failures.push(format!("{what}: {problem}: {err}"));
            }
        }
    }
    // commands on a folder: a bad file in it is named
    for (cmd, name, content) in [
        ("report", "vicon-eval.json", &b"{\"trials\": [1"[..]),
        ("report", "vicon-eval.json", b""),
        ("vicon-eval", "2017-11-22-00-00-00.mat", b""),
        (
            "vicon-eval",
            "2017-11-22-00-00-00.mat",
            b"MATLAB 5.0 MAT-file, nothing else",
        ),
    ] {
        let dir = dp.join(format!("dir-{cmd}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, content).unwrap();
        let mut c = footmark();
        c.arg(cmd).arg(&dir);
        if cmd == "report" {
            c.arg("--out").arg(out.join("report"));
        } else {
            c.args(["--zv", "stored"]);
        }
        let o = c.output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        if o.status.success() {
            failures.push(format!("{cmd} {name} {content:?}: succeeded"));
        } else if let Some(problem) = style_problem(&err, &p) {
            failures.push(format!("{cmd} {name}: {problem}: {err}"));
        }
    }
    // an output that cannot be written (its folder is a file): named once, first
    let blocker = dp.join("a-file");
    std::fs::write(&blocker, "").unwrap();
    let target = blocker.join("out.csv");
    let runs: Vec<Vec<OsString>> = vec![
        vec![
            o("survey"),
            good_svy.join("forward.csv").into(),
            o("--mc-samples"),
            o("0"),
            o("--out"),
        ],
        vec![o("points"), good_svy.join("forward.csv").into(), o("--out")],
        vec![
            o("detect"),
            good_csv.clone().into(),
            o("--gamma"),
            o("1e5"),
            o("--out"),
        ],
        vec![
            o("classify"),
            good_model.clone().into(),
            dp.join("sim/campaign/trials/s1_walk_1.csv").into(),
            o("--out"),
        ],
    ];
    for args in runs {
        let o = footmark().args(&args).arg(&target).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        if o.status.success() {
            failures.push(format!("{args:?} writing into a file: succeeded"));
        } else if let Some(problem) = style_problem(&err, &target) {
            failures.push(format!("{args:?} output: {problem}: {err}"));
        }
    }
    // a missing folder is named once, first
    for cmd in ["report", "vicon-eval"] {
        let dir = dp.join("no-such-folder");
        let o = footmark()
            .arg(cmd)
            .arg(&dir)
            .args(
                ["--out", "x", "--zv", "stored"]
                    .iter()
                    .skip(usize::from(cmd != "report") * 2)
                    .take(2),
            )
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        if let Some(problem) = style_problem(&err, &dir) {
            failures.push(format!("{cmd} missing folder: {problem}: {err}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
