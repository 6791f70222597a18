//! `footmark ins` streamed (CSV in blocks, `--stream` from a pipe) against the batch path,
//! byte for byte, on a real trial (FOOTMARK_SHARED; fails when the data are missing); the
//! live mode writes states before its input ends; `footmark info` streamed.

mod common;

use common::{footmark, run_err, run_json, run_ok};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::mpsc;
use std::time::Duration;

fn trial_path(name: &str) -> PathBuf {
    footmark_testdata::pyshoe_vicon_dir()
        .expect("FOOTMARK_SHARED data")
        .join(format!("{name}.mat"))
}

const WALK: &str = "2017-11-22-11-22-03";
const RUN: &str = "2017-11-22-11-44-47";

/// The trial as a CSV (numbers in shortest round-trip form: the same f64 values), with
/// a comment and the truth columns.
fn trial_csv(name: &str, dir: &Path) -> PathBuf {
    let log = footmark_io::read_pyshoe_mat(&trial_path(name)).unwrap().log;
    let mut text = String::from("# converted from the .mat\nt,ax,ay,az,gx,gy,gz,px,py,pz\n");
    let truth = log.truth().unwrap();
    for (k, p) in truth.iter().enumerate() {
        let (a, w) = (log.accel()[k], log.gyro()[k]);
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            log.t()[k],
            a.x,
            a.y,
            a.z,
            w.x,
            w.y,
            w.z,
            p.x,
            p.y,
            p.z
        ));
    }
    let p = dir.join(format!("{name}.csv"));
    std::fs::write(&p, text).unwrap();
    p
}

fn ins(input: &Path, out: &Path, extra: &[&str]) -> serde_json::Value {
    run_json(
        footmark()
            .arg("ins")
            .arg(input)
            .arg("--out")
            .arg(out)
            .arg("--json")
            .args(extra),
    )
}

#[test]
fn streamed_csv_writes_the_batch_bytes() {
    let d = tempfile::tempdir().unwrap();
    let csv = trial_csv(WALK, d.path());
    for (extra, ext) in [
        (vec!["--gamma", "1e7"], "csv"),
        (
            vec![
                "--ekf",
                "paper",
                "--mode",
                "block",
                "--sigma-a",
                "0.00098",
                "--sigma-w",
                "8.7266463e-5",
                "--gamma",
                "2.75e6",
            ],
            "tum",
        ),
        (
            vec!["--detector", "ared", "--gamma", "0.1", "--biases"],
            "csv",
        ),
    ] {
        let batch = d.path().join(format!("batch.{ext}"));
        // the batch references are the causal filter (a recording read whole is smoothed by
        // default, a streamed one never)
        let b = ins(
            &trial_path(WALK),
            &batch,
            &[extra.clone(), vec!["--causal"]].concat(),
        );
        assert_eq!(b["mode"], "batch");
        let streamed = d.path().join(format!("streamed.{ext}"));
        let s = ins(&csv, &streamed, &extra);
        // pyshoe's preset takes its step from the whole file's rate: the batch path
        let pyshoe = extra.contains(&"pyshoe");
        assert_eq!(
            s["mode"],
            if pyshoe { "batch" } else { "streamed" },
            "{extra:?}"
        );
        let mem = d.path().join(format!("mem.{ext}"));
        let m = ins(
            &csv,
            &mem,
            &[extra.clone(), vec!["--in-memory", "--causal"]].concat(),
        );
        assert_eq!(m["mode"], "batch");
        let want = std::fs::read(&batch).unwrap();
        assert!(std::fs::read(&streamed).unwrap() == want, "{extra:?}");
        assert!(std::fs::read(&mem).unwrap() == want, "{extra:?}");
        for k in [
            "samples",
            "path_length_m",
            "final_position_m",
            "zero_velocity_fraction",
        ] {
            assert_eq!(s[k], b[k], "{k} {extra:?}");
        }
        // W - 1; with the automatic threshold (no flag) also w - 1 - w/2 = 99 at 200 Hz
        let lag = if extra.is_empty() { 4 + 99 } else { 4 };
        if !pyshoe {
            assert_eq!(s["lag"]["nominal_samples"], lag, "{extra:?}");
        }
    }
}

#[test]
fn default_threshold_streams_with_the_batch_bytes() {
    let d = tempfile::tempdir().unwrap();
    let csv = trial_csv(RUN, d.path());
    // no threshold flag: the automatic threshold, streamed in blocks
    let streamed = d.path().join("streamed.csv");
    let s = ins(&csv, &streamed, &[]);
    assert_eq!(s["mode"], "streamed");
    assert!(s["zero_velocity"]["gamma"]["auto"].is_object(), "{s}");
    assert_eq!(s["lag"]["nominal_samples"], 4 + 99);
    let mem = d.path().join("mem.csv");
    // read whole, the causal filter (the default there is the smoother)
    let m = ins(&csv, &mem, &["--in-memory", "--causal"]);
    assert_eq!(m["mode"], "batch");
    let mat = d.path().join("mat.csv");
    ins(&trial_path(RUN), &mat, &["--causal"]);
    let want = std::fs::read(&mem).unwrap();
    assert!(
        std::fs::read(&streamed).unwrap() == want,
        "streamed vs --in-memory"
    );
    assert!(std::fs::read(&mat).unwrap() == want, ".mat vs --in-memory");
    for k in [
        "samples",
        "path_length_m",
        "final_position_m",
        "zero_velocity_fraction",
    ] {
        assert_eq!(s[k], m[k], "{k}");
    }
    // live from a pipe with the default threshold
    let out = footmark()
        .args(["ins", "-", "--stream", "--json"])
        .stdin(std::fs::File::open(&csv).unwrap())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout == want, "piped states differ from the batch run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("4 + (w - 1 - w/2) samples after its sample"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(err.lines().last().unwrap()).expect("JSON summary on stderr");
    assert_eq!(summary["mode"], "live");
    assert_eq!(summary["lag"]["nominal_samples"], 4 + 99);
    assert_eq!(summary["path_length_m"], m["path_length_m"]);
}

#[test]
fn adaptive_streamed_and_piped_equal_the_batch_run() {
    let d = tempfile::tempdir().unwrap();
    let model = d.path().join("m.json");
    run_ok(
        footmark()
            .args(["train", "--folds", "0", "--windows", "60"])
            .arg("--class")
            .arg(format!("walk={}", trial_path(WALK).display()))
            .arg("--class")
            .arg(format!("run={}", trial_path(RUN).display()))
            .arg("--out")
            .arg(&model),
    );
    let m = model.display().to_string();
    let extra = [
        "--adaptive",
        m.as_str(),
        "--gamma-walk",
        "2e7",
        "--gamma-run",
        "2e8",
    ];
    let csv = trial_csv(RUN, d.path());
    let batch = d.path().join("batch.csv");
    let b = ins(
        &trial_path(RUN),
        &batch,
        &[&extra[..], &["--causal"]].concat(),
    );
    let streamed = d.path().join("streamed.csv");
    let s = ins(&csv, &streamed, &extra);
    let want = std::fs::read(&batch).unwrap();
    assert!(std::fs::read(&streamed).unwrap() == want);
    assert_eq!(s["path_length_m"], b["path_length_m"]);
    // K = 200 at 200 Hz, hop 40, w_s 15: 100 + 600 + 20 samples
    assert_eq!(s["lag"]["nominal_samples"], 720);
    // through a pipe, live, flushing every 50 states
    let out = footmark()
        .args(["ins", "-", "--stream", "--flush-every", "50", "--json"])
        .args(extra)
        .stdin(std::fs::File::open(&csv).unwrap())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout == want, "piped states differ from the batch run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("720 samples after its sample"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(err.lines().last().unwrap()).expect("JSON summary on stderr");
    assert_eq!(summary["mode"], "live");
    assert_eq!(summary["path_length_m"], b["path_length_m"]);
    let live = summary["lag"]["max_live_samples"].as_u64().unwrap();
    assert!((720..=720 + 400).contains(&live), "{summary}");
}

#[test]
fn live_states_come_out_before_the_input_ends() {
    let d = tempfile::tempdir().unwrap();
    let csv = trial_csv(WALK, d.path());
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut child = footmark()
        .args(["ins", "-", "--stream", "--gamma", "1e7"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel::<String>();
    let reader = std::thread::spawn(move || {
        for l in BufReader::new(stdout).lines() {
            if tx.send(l.unwrap()).is_err() {
                break;
            }
        }
    });
    // the header, the comment and 3000 samples; the sensor then "pauses"
    let first = 3002;
    for l in &lines[..first] {
        writeln!(stdin, "{l}").unwrap();
    }
    stdin.flush().unwrap();
    let mut got = Vec::new();
    // the output header and the states up to about 3000 minus the lag, while the input is open
    while got.len() < 1 + 2500 {
        let l = rx
            .recv_timeout(Duration::from_secs(30))
            .expect("states while the input is still open");
        got.push(l);
    }
    for l in &lines[first..] {
        writeln!(stdin, "{l}").unwrap();
    }
    drop(stdin);
    got.extend(rx.iter());
    reader.join().unwrap();
    assert!(child.wait().unwrap().success());
    // the same states as the batch run
    let batch = d.path().join("batch.csv");
    ins(&trial_path(WALK), &batch, &["--gamma", "1e7", "--causal"]);
    let want = std::fs::read_to_string(&batch).unwrap();
    assert_eq!(got.len(), want.lines().count());
    assert!(got.iter().map(String::as_str).eq(want.lines()));
}

#[test]
fn info_streamed_equals_the_in_memory_summary() {
    let d = tempfile::tempdir().unwrap();
    let csv = trial_csv(WALK, d.path());
    let a = run_json(footmark().arg("info").arg(&csv).arg("--json"));
    let b = run_json(footmark().arg("info").arg(trial_path(WALK)).arg("--json"));
    for k in [
        "samples",
        "duration_s",
        "rate_hz",
        "gaps",
        "has_ground_truth",
    ] {
        assert_eq!(a[k], b[k], "{k}");
    }
}

#[test]
fn streamed_errors_name_the_file_and_the_line() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("bad.csv");
    let mut text = String::from("t,ax,ay,az,gx,gy,gz\n");
    for k in 0..100 {
        text.push_str(&format!("{},0,0,9.8,0,0,0\n", k as f64 * 0.005));
    }
    text.push_str("0.6,0,x,9.8,0,0,0\n");
    std::fs::write(&p, &text).unwrap();
    let out = d.path().join("t.csv");
    let e = run_err(footmark().arg("ins").arg(&p).arg("--out").arg(&out));
    assert!(
        e.contains("bad.csv: line 102, column 'ay': 'x' is not a number"),
        "{e}"
    );
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(d.path()).unwrap().count(),
        1,
        "no temporary left"
    );
    let e = run_err(
        footmark()
            .args(["ins", "-", "--stream", "--gamma", "1e7"])
            .stdin(std::fs::File::open(&p).unwrap()),
    );
    assert!(e.contains("<stdin>: line 102, column 'ay'"), "{e}");
    let e = run_err(footmark().args(["ins", "-", "--out", "x.csv"]));
    assert!(e.contains("needs --stream"), "{e}");
    // too short for the detector's window, as the batch path says it
    std::fs::write(
        &p,
        "t,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.005,0,0,9.8,0,0,0\n",
    )
    .unwrap();
    let e = run_err(footmark().arg("ins").arg(&p).arg("--out").arg(&out));
    let f = run_err(
        footmark()
            .arg("ins")
            .arg(&p)
            .arg("--out")
            .arg(&out)
            .arg("--in-memory"),
    );
    assert!(e.contains("window W = 5 is invalid for 2 samples"), "{e}");
    assert_eq!(e, f);
}
