//! Issue #30 regressions ("reliability, second pass"), through the built binaries: each
//! class of defect is checked by its exit status and its message.

mod common;
use common::{footmark, footmark_vision, run_err, run_json, run_ok, shared, trial};
use footmark_io::{write_mat, MatValue};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A plausible IMU CSV at 200 Hz: `n` samples, time stamps `time(i)`, gravity `az`.
fn imu_csv(n: usize, time: impl Fn(usize) -> String, az: f64) -> String {
    let mut s = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..n {
        let w = 0.01 * ((i as f64) * 0.1).sin();
        s.push_str(&format!("{},{w},0,{az},0,0,0.01\n", time(i)));
    }
    s
}

fn secs(i: usize) -> String {
    format!("{}", i as f64 * 0.005)
}

/// Runs `cmd` with `input` on stdin; returns (success, stderr).
fn with_stdin(cmd: &mut Command, input: &[u8]) -> (bool, String) {
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A walking-like trajectory: `n` samples every `dt` s from `t0`, positions of `t`.
fn walk_tum(n: usize, dt: f64, t0: f64, shift: f64) -> String {
    let mut s = String::from("# t x y z qx qy qz qw\n");
    for i in 0..n {
        let t = t0 + i as f64 * dt;
        let u = t + shift;
        let (x, y) = (
            3.0 * (0.21 * u).sin() + 0.4 * u,
            2.0 * (0.13 * u).cos() + 0.1 * (1.7 * u).sin(),
        );
        s.push_str(&format!("{t} {x} {y} {} 0 0 0 1\n", 0.05 * (2.3 * u).sin()));
    }
    s
}

// ---- panics: full disk -------------------------------------------------------------

/// Text output onto a full disk (`> /dev/full`) is an error naming stdout, exit 1, never
/// a panic (rc 101), in every command that prints text.
#[test]
fn text_output_to_a_full_disk_is_an_error_not_a_panic() {
    let d = tempfile::tempdir().unwrap();
    let csv = write(d.path(), "base.csv", &imu_csv(2000, secs, 9.81));
    let tum = write(d.path(), "walk.tum", &walk_tum(3000, 0.01, 0.0, 0.0));
    let runs: Vec<(&str, Vec<std::ffi::OsString>)> = vec![
        ("info", vec!["info".into(), csv.clone().into()]),
        (
            "score",
            vec![
                "score".into(),
                tum.clone().into(),
                "--truth".into(),
                tum.clone().into(),
            ],
        ),
        (
            "simulate",
            vec![
                "simulate".into(),
                "--scenario".into(),
                "survey".into(),
                "--out".into(),
                d.path().join("sim").into(),
            ],
        ),
        (
            "points",
            vec!["points".into(), d.path().join("sim/forward.gsi").into()],
        ),
    ];
    for (name, args) in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = footmark().args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {:?} {err}", out.status);
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(
            err.contains("writing to stdout") && err.contains("No space left on device"),
            "{name}: {err}"
        );
    }
    // the vision program too
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = footmark_vision()
        .args(["tags", "--ids", "0", "--out"])
        .arg(d.path().join("tags"))
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "tags: {err}");
    assert!(err.contains("writing to stdout"), "tags: {err}");
}

// ---- crash and memory --------------------------------------------------------------

/// `--max-offset 1e7` searched in bounded time and memory, finding the offset.
#[test]
fn a_huge_time_offset_range_is_searched_in_bounded_time() {
    let d = tempfile::tempdir().unwrap();
    let truth = write(d.path(), "truth.tum", &walk_tum(6000, 0.01, 0.0, 0.0));
    // the estimate's clock is 2.5 s behind: t_truth = t_est + 2.5
    let est = write(d.path(), "est.tum", &walk_tum(4000, 0.01, 5.0, 2.5));
    let start = Instant::now();
    let v = run_json(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&truth)
            .args(["--time-offset", "estimate", "--max-offset", "1e7", "--json"]),
    );
    let took = start.elapsed();
    let off = v["dense"]["time"]["offset_s"].as_f64().unwrap();
    assert!((off - 2.5).abs() < 1e-3, "offset {off}");
    assert!(v["dense"]["ape_3d"]["rmse_m"].as_f64().unwrap() < 1e-3);
    assert!(took < Duration::from_secs(60), "took {took:?}");
}

/// A line longer than any CSV row (no line end) is an error naming the line, from a
/// file or from standard input, line by line or in blocks.
#[test]
fn an_endless_streamed_line_is_an_error_naming_it() {
    let d = tempfile::tempdir().unwrap();
    let mut text = imu_csv(3, secs, 9.81).into_bytes();
    text.extend(std::iter::repeat_n(b'1', 4 << 20));
    let (ok, err) = with_stdin(footmark().args(["ins", "-", "--stream"]), &text);
    assert!(!ok);
    assert!(
        err.contains(
            "<stdin>: line 5: longer than 65536 bytes without a line end: not a row of IMU samples"
        ),
        "{err}"
    );
    let p = d.path().join("long.csv");
    std::fs::write(&p, &text).unwrap();
    let err = run_err(
        footmark()
            .arg("ins")
            .arg(&p)
            .arg("--out")
            .arg(d.path().join("o.csv")),
    );
    assert!(
        err.contains(&format!("{}: line 5: longer than 65536 bytes", p.display())),
        "{err}"
    );
}

// ---- silent nonsense ---------------------------------------------------------------

/// `ins --stream` (stdin or a file) refuses and warns exactly as the batch path does.
#[test]
fn the_streamed_path_has_the_batch_paths_plausibility_checks() {
    let d = tempfile::tempdir().unwrap();
    let mut zero = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..1000 {
        zero.push_str(&format!("{},0,0,0,0,0,0\n", secs(i)));
    }
    let cases = [
        (
            "ms",
            imu_csv(1000, |i| format!("{}", i * 5), 9.81),
            "--time-unit ms",
        ),
        (
            "gap",
            imu_csv(
                6000,
                |i| format!("{}", i as f64 * 0.005 + if i >= 5000 { 1e6 } else { 0.0 }),
                9.81,
            ),
            "sample 5000: a gap of 1000000",
        ),
        ("zero", zero, "zero in every sample"),
    ];
    for (name, text, want) in &cases {
        // batch, file streamed, stdin streamed
        let p = write(d.path(), &format!("{name}.csv"), text);
        let out = d.path().join("o.csv");
        let batch = run_err(footmark().arg("ins").arg(&p).arg("--out").arg(&out));
        assert!(batch.contains(want), "{name} batch: {batch}");
        let file = run_err(
            footmark()
                .arg("ins")
                .arg(&p)
                .arg("--stream")
                .arg("--out")
                .arg(&out),
        );
        assert!(file.contains(want), "{name} file --stream: {file}");
        assert!(!out.exists(), "{name}: an output was written");
        let (ok, err) = with_stdin(footmark().args(["ins", "-", "--stream"]), text.as_bytes());
        assert!(!ok && err.contains(want), "{name} stdin: {err}");
        assert!(err.contains("<stdin>: "), "{name}: {err}");
    }
    // g units: a warning (also in the JSON), an error under --strict
    let g = imu_csv(1000, secs, 1.0);
    let p = write(d.path(), "g.csv", &g);
    let out = run_ok(
        footmark()
            .arg("ins")
            .arg(&p)
            .args(["--stream", "--json", "--out"])
            .arg(d.path().join("g-out.csv")),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning") && err.contains("looks like g"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["warnings"][0]
            .as_str()
            .unwrap()
            .contains("--accel-unit g"),
        "{v}"
    );
    let (ok, err) = with_stdin(
        footmark().args(["ins", "-", "--stream", "--strict"]),
        g.as_bytes(),
    );
    assert!(
        !ok && err.contains("looks like g") && err.contains("--strict"),
        "{err}"
    );
    // the same samples with the right unit: no warning
    let (ok, err) = with_stdin(
        footmark().args(["ins", "-", "--stream", "--strict", "--accel-unit", "g"]),
        g.as_bytes(),
    );
    assert!(ok, "{err}");
}

/// `score`: a position of 1e308 is refused naming its line; an estimate of 2 samples
/// is too few; a partial coverage is reported, warned about, an error under --strict.
#[test]
fn score_refuses_impossible_positions_and_reports_coverage() {
    let d = tempfile::tempdir().unwrap();
    let truth = write(d.path(), "truth.tum", &walk_tum(3000, 0.01, 0.0, 0.0));
    let mut bad = walk_tum(3000, 0.01, 0.0, 0.0);
    bad = bad.replacen("\n1 ", "\n1 1e308 0 0 0 0 0 1\n1.000001 ", 1);
    let bad = write(d.path(), "bad.tum", &bad);
    for align in ["planar", "sim3"] {
        let err = run_err(
            footmark()
                .arg("score")
                .arg(&bad)
                .arg("--truth")
                .arg(&truth)
                .args(["--align", align]),
        );
        assert!(
            err.contains(&format!(
                "{}: line 102, column 'x': position 1e308 m is beyond 1e7 m",
                bad.display()
            )),
            "{align}: {err}"
        );
    }
    let two = write(d.path(), "two.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
    let err = run_err(footmark().arg("score").arg(&two).arg("--truth").arg(&truth));
    assert!(
        err.contains("only 2 of the estimate's 2 samples fall on a finite truth")
            && err.contains("at least 10 are needed"),
        "{err}"
    );
    // 30 s of estimate, of which the truth covers the first 10 s: 33 % scored
    let short_truth = write(d.path(), "short.tum", &walk_tum(1001, 0.01, 0.0, 0.0));
    let est = write(d.path(), "est.tum", &walk_tum(3000, 0.01, 0.0, 0.0));
    let out = run_ok(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&short_truth)
            .arg("--json"),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cov = v["dense"]["time"]["coverage"].as_f64().unwrap();
    assert!((cov - 1001.0 / 3000.0).abs() < 1e-12, "{cov}");
    let w = v["warnings"][0].as_str().unwrap();
    assert!(
        w.contains("only 33.4 % of the estimate's samples were scored (1001 associated, 1999 outside the truth's times, 0 on truth dropouts), below the 50 %"),
        "{w}"
    );
    let err = run_err(
        footmark()
            .arg("score")
            .arg(&est)
            .arg("--truth")
            .arg(&short_truth)
            .arg("--strict"),
    );
    assert!(
        err.contains("only 33.4 %") && err.contains("under --strict"),
        "{err}"
    );
}

/// The trajectory readers (score, bench's external trajectories) refuse times in ms and
/// a long gap, naming the file and the place.
#[test]
fn trajectory_readers_check_the_time_unit_and_gaps() {
    let d = tempfile::tempdir().unwrap();
    let truth = write(d.path(), "truth.tum", &walk_tum(3000, 0.01, 0.0, 0.0));
    let ms = write(d.path(), "ms.tum", &walk_tum(3000, 10.0, 0.0, 0.0));
    let err = run_err(footmark().arg("score").arg(&ms).arg("--truth").arg(&truth));
    assert!(
        err.contains(&format!(
            "{}: column 'timestamp': median sample period 10 s",
            ms.display()
        )) && err.contains("(time stamps in ms? store them in s)"),
        "{err}"
    );
    // a 55 s gap after line 1001 (sample 1000)
    let mut text = String::from("t,x,y,z\n");
    for i in 0..3000 {
        let t = i as f64 * 0.01 + if i >= 1000 { 55.0 } else { 0.0 };
        text.push_str(&format!("{t},{},0,0\n", 0.01 * i as f64));
    }
    let gap = write(d.path(), "gap.csv", &text);
    let err = run_err(footmark().arg("score").arg(&gap).arg("--truth").arg(&truth));
    assert!(
        err.contains(&format!(
            "{}: line 1002: column 't': a gap of 55.00999999999999 s after line 1001",
            gap.display()
        )) || err.contains(&format!(
            "{}: line 1002: column 't': a gap of 55.0",
            gap.display()
        )),
        "{err}"
    );
}

/// vicon-eval: a trial too short for the detector or for pyshoe's alignment is a failed
/// trial, listed, in no mean; a reference-pyshoe.csv of garbage is an error naming it.
#[test]
fn vicon_eval_lists_short_trials_as_failed_and_refuses_a_garbage_reference() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("trials");
    std::fs::create_dir(&dir).unwrap();
    std::fs::copy(trial(), dir.join("2017-11-22-11-22-03.mat")).unwrap();
    // 3 samples at 200 Hz, standing
    let n = 3;
    let mut imu = vec![0.0; 6 * n];
    for i in 0..n {
        imu[2 * n + i] = -9.81;
    }
    write_mat(
        &dir.join("short.mat"),
        &[
            (
                "imu",
                MatValue::Double {
                    rows: n,
                    cols: 6,
                    data: imu,
                },
            ),
            (
                "ts",
                MatValue::Double {
                    rows: 1,
                    cols: n,
                    data: (0..n).map(|i| i as f64 * 0.005).collect(),
                },
            ),
            (
                "gt",
                MatValue::Double {
                    rows: n,
                    cols: 3,
                    data: vec![0.0; 3 * n],
                },
            ),
        ],
    )
    .unwrap();
    let v = run_json(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--gamma", "1e7", "--json"]),
    );
    let trials = v["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 1, "{v}");
    assert_eq!(v["mean_armse_2d"], trials[0]["armse_2d"]);
    let failed = v["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0]["name"], "short");
    assert_eq!(
        failed[0]["reason"],
        "3 samples, shorter than the detector's window of 5 samples"
    );
    // garbage in reference-pyshoe.csv
    write(&dir, "reference-pyshoe.csv", "\u{1}\u{2}garbage\nzz\n");
    let err = run_err(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--gamma", "1e7"]),
    );
    assert!(
        err.contains(&format!(
            "{}: line 1: the header names no pyshoe_process_armse2d column",
            dir.join("reference-pyshoe.csv").display()
        )),
        "{err}"
    );
    write(
        &dir,
        "reference-pyshoe.csv",
        "trial,pyshoe_process_armse2d\n2017-11-22-11-22-03,abc\u{0}\n",
    );
    let err = run_err(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--gamma", "1e7"]),
    );
    assert!(
        err.contains("line 2: column 'pyshoe_process_armse2d': 'abc\\u{0}' is not an error in m"),
        "{err}"
    );
}

/// An int16 or int64 `imu` in a .mat is refused, not read as SI values.
#[test]
fn integer_imu_in_a_mat_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let n = 400;
    let p = d.path().join("int.mat");
    write_mat(
        &p,
        &[
            (
                "imu",
                MatValue::Int64 {
                    rows: n,
                    cols: 6,
                    data: (0..6 * n)
                        .map(|k| if k / n == 2 { -981 } else { 1 })
                        .collect(),
                },
            ),
            (
                "ts",
                MatValue::Double {
                    rows: 1,
                    cols: n,
                    data: (0..n).map(|i| i as f64 * 0.005).collect(),
                },
            ),
        ],
    )
    .unwrap();
    let err = run_err(footmark().arg("info").arg(&p));
    assert!(
        err.contains(&format!("{}: field 'imu': is an int64 array (raw sensor counts are not SI units: store imu as double, converted to m/s^2 and rad/s)", p.display())),
        "{err}"
    );
}

// ---- signals -----------------------------------------------------------------------

/// A long IMU CSV (about 1.5 M samples): long enough for `ins` to be caught writing.
fn long_csv(dir: &Path) -> PathBuf {
    let n = 1_500_000;
    let mut s = String::with_capacity(n * 40);
    s.push_str("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..n {
        let a = 0.3 * ((i as f64) * 0.01).sin();
        s.push_str(&format!(
            "{},{a:.4},0,9.81,0,{:.4},0.01\n",
            i as f64 * 0.005,
            a * 0.1
        ));
    }
    write(dir, "long.csv", &s)
}

fn wait_for_temporary(dir: &Path) -> bool {
    (0..4000).any(|_| {
        std::thread::sleep(Duration::from_millis(5));
        std::fs::read_dir(dir).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".traj.csv.")
        })
    })
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// SIGUSR1, SIGUSR2, SIGALRM, SIGQUIT... end the run as killed by them and leave no
/// temporary; an inherited "ignore" (nohup) stays ignored and the run completes.
#[test]
fn every_terminating_signal_removes_the_temporary_and_ignored_ones_stay_ignored() {
    use std::os::unix::process::ExitStatusExt;
    let d = tempfile::tempdir().unwrap();
    let csv = long_csv(d.path());
    let out = d.path().join("traj.csv");
    let mut killed = 0;
    for (sig, num) in [
        ("USR1", libc::SIGUSR1),
        ("USR2", libc::SIGUSR2),
        ("ALRM", libc::SIGALRM),
        ("PROF", libc::SIGPROF),
    ] {
        std::fs::write(&out, "old").unwrap();
        let mut child = footmark()
            .arg("ins")
            .arg(&csv)
            .arg("--out")
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        assert!(wait_for_temporary(d.path()), "SIG{sig}: never wrote");
        // SAFETY: sending a signal to our own child
        unsafe {
            libc::kill(child.id() as i32, num);
        }
        let status = child.wait().unwrap();
        if !status.success() {
            assert_eq!(status.signal(), Some(num), "SIG{sig}: {status:?}");
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "old", "SIG{sig}");
            killed += 1;
        }
        assert_eq!(
            names(d.path()),
            vec!["long.csv", "traj.csv"],
            "SIG{sig}: litter"
        );
    }
    assert!(killed >= 3, "only {killed} of 4 runs were caught writing");
    // nohup: SIGHUP ignored by the parent stays ignored
    std::fs::write(&out, "old").unwrap();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg("trap '' HUP; exec \"$0\" ins \"$1\" --out \"$2\"")
        .arg(env!("CARGO_BIN_EXE_footmark"))
        .arg(&csv)
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    assert!(wait_for_temporary(d.path()), "never wrote");
    unsafe {
        libc::kill(child.id() as i32, libc::SIGHUP);
    }
    let status = child.wait().unwrap();
    assert!(
        status.success(),
        "an ignored SIGHUP ended the run: {status:?}"
    );
    assert!(std::fs::read_to_string(&out).unwrap().len() > 1000);
    assert_eq!(names(d.path()), vec!["long.csv", "traj.csv"]);
}

/// `simulate` removes the folder's index before it replaces the first file: a run that
/// fails part way leaves no index over a mix of old and new files.
#[test]
fn an_interrupted_simulate_leaves_no_index() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("sim");
    let args = ["simulate", "--scenario", "survey", "--seed", "3", "--out"];
    run_ok(footmark().args(args).arg(&out));
    assert!(out.join("survey.json").is_file());
    // a later run fails writing a file (a folder where the GSI goes)
    std::fs::remove_file(out.join("forward.gsi")).unwrap();
    std::fs::create_dir(out.join("forward.gsi")).unwrap();
    let err = run_err(footmark().args(args).arg(&out));
    assert!(err.contains("forward.gsi"), "{err}");
    assert!(!out.join("survey.json").exists(), "the old index survived");
}

// ---- outputs onto FIFOs, symlinks, devices -----------------------------------------

/// `--out` onto a FIFO writes through it; onto a symlink replaces the target (the link
/// stays); onto a device writes to it (the node stays).
#[test]
fn out_onto_a_fifo_a_symlink_or_a_device() {
    use std::os::unix::fs::FileTypeExt;
    let d = tempfile::tempdir().unwrap();
    let csv = write(d.path(), "base.csv", &imu_csv(2000, secs, 9.81));
    // FIFO
    let fifo = d.path().join("pipe.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    run_ok(footmark().arg("ins").arg(&csv).arg("--out").arg(&fifo));
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n"),
        "{text:.80}"
    );
    assert_eq!(text.lines().count(), 2001);
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert_eq!(names(d.path()), vec!["base.csv", "pipe.csv"]);
    // symlink
    let target = d.path().join("real.csv");
    std::fs::write(&target, "old").unwrap();
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    run_ok(footmark().arg("ins").arg(&csv).arg("--out").arg(&link));
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_to_string(&target).unwrap().lines().count(),
        2001
    );
    // devices: /dev/null takes it, /dev/full is a clean error; both stay devices
    run_ok(footmark().arg("ins").arg(&csv).args(["--out", "/dev/null"]));
    let err = run_err(footmark().arg("ins").arg(&csv).args(["--out", "/dev/full"]));
    assert!(
        err.contains("/dev/full") && err.contains("No space left"),
        "{err}"
    );
    for dev in ["/dev/null", "/dev/full"] {
        assert!(std::fs::metadata(dev).unwrap().file_type().is_char_device());
    }
}

// ---- misleading errors -------------------------------------------------------------

#[test]
fn window_zero_says_what_is_wrong() {
    let d = tempfile::tempdir().unwrap();
    let csv = write(d.path(), "base.csv", &imu_csv(2000, secs, 9.81));
    let err = run_err(
        footmark()
            .arg("ins")
            .arg(&csv)
            .args(["--window", "0", "--out"])
            .arg(d.path().join("o.csv")),
    );
    assert!(
        err.contains("window W = 0 samples is invalid (need W >= 1; MBGTD needs W >= 2)"),
        "{err}"
    );
    assert!(!err.contains("18446744073709551615"), "{err}");
}

/// A byte-order mark and CR-only line ends are read in `score` (TUM) and in
/// `ins - --stream` as everywhere else.
#[test]
fn bom_and_cr_line_ends_in_score_and_streamed_ins() {
    let d = tempfile::tempdir().unwrap();
    let truth = walk_tum(3000, 0.01, 0.0, 0.0);
    let t = write(d.path(), "truth.tum", &truth);
    for (name, text) in [
        ("bom.tum", format!("\u{feff}{truth}")),
        ("cr.tum", truth.replace('\n', "\r")),
        ("crlf.tum", truth.replace('\n', "\r\n")),
    ] {
        let p = write(d.path(), name, &text);
        let v = run_json(
            footmark()
                .arg("score")
                .arg(&p)
                .arg("--truth")
                .arg(&t)
                .arg("--json"),
        );
        assert_eq!(v["estimate"]["samples"], 3000, "{name}");
        assert!(
            v["dense"]["ape_3d"]["max_m"].as_f64().unwrap() < 1e-9,
            "{name}"
        );
    }
    let csv = imu_csv(2000, secs, 9.81);
    for (name, text) in [
        ("bom", format!("\u{feff}{csv}")),
        ("cr", csv.replace('\n', "\r")),
        ("crlf", csv.replace('\n', "\r\n")),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_footmark"))
            .args(["ins", "-", "--stream", "--json", "--out"])
            .arg(d.path().join(format!("{name}.csv")))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .and_then(|mut c| {
                c.stdin.take().unwrap().write_all(text.as_bytes())?;
                c.wait_with_output()
            })
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["samples"], 2000, "{name}: {v}");
    }
}

#[test]
fn survey_names_bad_bytes_and_the_truth_file() {
    let d = tempfile::tempdir().unwrap();
    let rnd = d.path().join("random.gsi");
    std::fs::write(&rnd, b"*110001+0000000000000A01 \n\xff\xfe\x01 junk\n").unwrap();
    let err = run_err(
        footmark()
            .arg("survey")
            .arg(&rnd)
            .arg("--out")
            .arg(d.path().join("m.json")),
    );
    assert!(
        err.contains(&format!(
            "{}:2: byte 1 (0xff): not UTF-8 text",
            rnd.display()
        )),
        "{err}"
    );
    let xml = write(d.path(), "x.xml", "<abc>\u{1}</abc>\n");
    let err = run_err(
        footmark()
            .arg("survey")
            .arg(&xml)
            .arg("--out")
            .arg(d.path().join("m.json")),
    );
    assert!(
        err.contains("starts with '<' but has no LandXML element: not a survey file"),
        "{err}"
    );
    // --truth with an empty map names the truth file
    let sim = d.path().join("sim");
    run_ok(
        footmark()
            .args(["simulate", "--scenario", "survey", "--seed", "2", "--out"])
            .arg(&sim),
    );
    let empty = write(
        d.path(),
        "empty.json",
        &std::fs::read_to_string(sim.join("truth.json"))
            .map(|t| {
                let mut v: serde_json::Value = serde_json::from_str(&t).unwrap();
                v["markers"] = serde_json::json!([]);
                v.to_string()
            })
            .unwrap(),
    );
    let out = run_err(
        footmark()
            .arg("survey")
            .arg(sim.join("forward.csv"))
            .arg("--backward")
            .arg(sim.join("backward.csv"))
            .arg("--layout")
            .arg(sim.join("layout.json"))
            .arg("--out")
            .arg(d.path().join("map.json"))
            .arg("--truth")
            .arg(&empty),
    );
    assert!(out.contains(&empty.display().to_string()), "{out}");
}

/// A Vicon trial without `gt` says so; without `G_shoe_opt` the message names the file.
#[test]
fn vicon_trials_missing_fields_are_named() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path().join("t");
    std::fs::create_dir(&dir).unwrap();
    let n = 1000;
    let mut imu = vec![0.0; 6 * n];
    for i in 0..n {
        imu[2 * n + i] = -9.81;
        imu[i] = 0.01 * (i as f64 * 0.1).sin();
    }
    let p = dir.join("nogt.mat");
    write_mat(
        &p,
        &[
            (
                "imu",
                MatValue::Double {
                    rows: n,
                    cols: 6,
                    data: imu,
                },
            ),
            (
                "ts",
                MatValue::Double {
                    rows: 1,
                    cols: n,
                    data: (0..n).map(|i| i as f64 * 0.005).collect(),
                },
            ),
        ],
    )
    .unwrap();
    let err = run_err(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--gamma", "1e7"]),
    );
    assert!(
        err.contains(&format!("evaluating {}", p.display()))
            && err.contains("trial has no truth field 'gt'"),
        "{err}"
    );
    let err = run_err(
        footmark()
            .arg("vicon-eval")
            .arg(&dir)
            .args(["--gamma", "stored"]),
    );
    assert!(
        err.contains(&p.display().to_string()) && err.contains("G_shoe_opt"),
        "{err}"
    );
}

/// NUL and CR bytes quoted from a file are printed escaped.
#[test]
fn control_bytes_in_messages_are_escaped() {
    let d = tempfile::tempdir().unwrap();
    let mut text = imu_csv(400, secs, 9.81);
    text = text.replacen("\n0.5,", "\n0.5,zz\u{0}\u{1b}[2J", 1);
    let p = write(d.path(), "nul.csv", &text);
    let out = footmark().arg("info").arg(&p).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        !err.contains('\0') && !err.contains('\r') && !err.contains('\u{1b}'),
        "{err:?}"
    );
    assert!(err.contains("'zz\\0\\u{1b}[2J"), "{err}");
}

/// A corrupted array inside a .mat says the array is malformed (not "missing").
#[test]
fn a_corrupt_mat_array_is_not_called_missing() {
    let d = tempfile::tempdir().unwrap();
    let src = trial();
    let mut b = std::fs::read(&src).unwrap();
    // the real trials are compressed; write an uncompressed copy and corrupt the length
    // of imu's data sub-element
    let log = footmark_io::read_pyshoe_mat(&src).unwrap().log;
    let n = 2000.min(log.len());
    let mut imu = Vec::with_capacity(6 * n);
    for c in 0..6 {
        for i in 0..n {
            imu.push(if c < 3 {
                log.accel()[i][c]
            } else {
                log.gyro()[i][c - 3]
            });
        }
    }
    let p = d.path().join("corrupt.mat");
    write_mat(
        &p,
        &[
            (
                "imu",
                MatValue::Double {
                    rows: n,
                    cols: 6,
                    data: imu,
                },
            ),
            (
                "ts",
                MatValue::Double {
                    rows: 1,
                    cols: n,
                    data: log.t()[..n].to_vec(),
                },
            ),
        ],
    )
    .unwrap();
    b.clear();
    b.extend(std::fs::read(&p).unwrap());
    // the imu element's data sub-element: tag miDOUBLE (9) then its byte count 8*6*n
    let want = ((8 * 6 * n) as u32).to_le_bytes();
    let at = b
        .windows(8)
        .position(|w| w[..4] == 9u32.to_le_bytes() && w[4..] == want)
        .expect("imu data tag");
    b[at + 4..at + 8].copy_from_slice(&((8 * 6 * n - 8) as u32).to_le_bytes());
    std::fs::write(&p, &b).unwrap();
    let err = run_err(footmark().arg("info").arg(&p));
    assert!(!err.contains("missing"), "{err}");
    assert!(
        err.contains(&format!(
            "{}: not a readable MATLAB level-5 file (truncated or malformed)",
            p.display()
        )),
        "{err}"
    );
}

/// A classifier model whose offset `rho` no input can overcome is refused at load.
#[test]
fn a_model_with_an_impossible_rho_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let sim = d.path().join("sim");
    common::simulate_hallway(&sim);
    let model = sim.join("campaign/models/subject1.json");
    assert!(
        std::fs::read_to_string(&model).unwrap().contains("\"rho\""),
        "no classifier model at {}",
        model.display()
    );
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    fn set_rho(v: &mut serde_json::Value) -> bool {
        match v {
            serde_json::Value::Object(m) => {
                if let Some(r) = m.get_mut("rho") {
                    *r = serde_json::json!(1e308);
                    return true;
                }
                m.values_mut().any(set_rho)
            }
            serde_json::Value::Array(a) => a.iter_mut().any(set_rho),
            _ => false,
        }
    }
    assert!(set_rho(&mut v));
    let bad = write(d.path(), "bad-model.json", &v.to_string());
    let csv = write(d.path(), "base.csv", &imu_csv(2000, secs, 9.81));
    let err = run_err(footmark().arg("classify").arg(&bad).arg(&csv));
    assert!(
        err.contains("rho = 1e308 is beyond what its coefficients reach")
            && err.contains("for every input"),
        "{err}"
    );
    let _ = shared();
}

// ---- gaps closed (notes/30.md) -------------------------------------------------------

fn photo() -> PathBuf {
    shared().join("data/apriltag-photos/33369213973_9d9bb4cc96_c.jpg")
}

/// The simulated hallway campaign cut to its first trial (s1_walk_1): no running and no
/// run/walk trial. Returns the manifest.
fn one_walk_campaign(dir: &Path) -> PathBuf {
    common::simulate_hallway(dir);
    let manifest = dir.join("campaign/campaign.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let first = text.find("[[trials]]").unwrap();
    let second = text[first + 1..]
        .find("[[trials]]")
        .map_or(text.len(), |k| first + 1 + k);
    std::fs::write(&manifest, &text[..second]).unwrap();
    manifest
}

/// Output onto /dev/full of `cmd`: rc 1, the stdout error, no panic.
fn full_disk(name: &str, cmd: &mut Command) {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = cmd.stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{name}: {:?} {err}", out.status);
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(
        err.contains("footmark: error: writing to stdout: No space left on device"),
        "{name}: {err}"
    );
}

/// The text commands not in `text_output_to_a_full_disk_is_an_error_not_a_panic`:
/// train, classify, vicon-eval, bench, report and detect-tags.
#[test]
fn the_other_text_commands_on_a_full_disk_are_an_error_not_a_panic() {
    let d = tempfile::tempdir().unwrap();
    let sim = d.path().join("sim");
    let manifest = one_walk_campaign(&sim);
    let trials = sim.join("campaign/trials");
    full_disk(
        "train",
        footmark()
            .args(["train", "--folds", "0", "--windows", "60"])
            .arg("--class")
            .arg(format!("walk={}", trials.join("s1_walk_1.csv").display()))
            .arg("--class")
            .arg(format!("run={}", trials.join("s1_run_1.csv").display()))
            .arg("--out")
            .arg(d.path().join("m.json")),
    );
    full_disk(
        "classify",
        footmark()
            .arg("classify")
            .arg(sim.join("campaign/models/subject1.json"))
            .arg(trials.join("s1_walk_1.csv")),
    );
    let vicon = d.path().join("vicon");
    std::fs::create_dir(&vicon).unwrap();
    std::fs::copy(trial(), vicon.join("2017-11-22-11-22-03.mat")).unwrap();
    full_disk(
        "vicon-eval",
        footmark()
            .arg("vicon-eval")
            .arg(&vicon)
            .args(["--zv", "stored"]),
    );
    let bench = d.path().join("bench");
    full_disk(
        "bench",
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(&bench),
    );
    // bench wrote its results before its text: report reads them
    full_disk(
        "report",
        footmark()
            .arg("report")
            .arg(&bench)
            .arg("--out")
            .arg(d.path().join("report")),
    );
    full_disk(
        "detect-tags",
        footmark_vision().arg("detect-tags").arg(photo()),
    );
}

/// bench on a campaign with no running and no run/walk trial: both findings are "not
/// measured", never "false".
#[test]
fn bench_text_without_run_or_run_walk_trials_says_not_measured() {
    let d = tempfile::tempdir().unwrap();
    let manifest = one_walk_campaign(&d.path().join("sim"));
    let out = run_ok(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(d.path().join("bench")),
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("adaptive beats both fixed thresholds on run/walk: not measured (no run/walk mean of gamma_walk, gamma_run and gamma_adapt)"),
        "{text}"
    );
    assert!(
        text.contains("fixed walking threshold fails on running:        not measured (no running mean of gamma_walk and gamma_run)"),
        "{text}"
    );
    assert!(!text.contains("false"), "{text}");
}

/// bench with an external trajectory in ms, or with a 55 s gap inside: the variant
/// fails with the reader's message naming the file, and Table II has no number for it.
#[test]
fn bench_refuses_an_external_trajectory_in_ms_or_with_a_long_gap() {
    let d = tempfile::tempdir().unwrap();
    let manifest = one_walk_campaign(&d.path().join("sim"));
    let camp = manifest.parent().unwrap().to_path_buf();
    let est = camp.join("est");
    std::fs::create_dir(&est).unwrap();
    let good = est.join("good.csv");
    run_ok(
        footmark()
            .arg("ins")
            .arg(camp.join("trials/s1_walk_1.csv"))
            .arg("--out")
            .arg(&good),
    );
    let text = std::fs::read_to_string(&good).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    let n = rows.len();
    let retime = |name: &str, f: &dyn Fn(usize, f64) -> f64| {
        let mut s = format!("{header}\n");
        for (i, r) in rows.iter().enumerate() {
            let (t, rest) = r.split_once(',').unwrap();
            s.push_str(&format!("{},{rest}\n", f(i, t.parse().unwrap())));
        }
        std::fs::write(est.join(name), s).unwrap();
    };
    retime("s1_walk_1-ms.csv", &|_, t| t * 1000.0);
    retime("s1_walk_1-gap.csv", &|i, t| {
        if i > n / 2 {
            t + 55.0
        } else {
            t
        }
    });
    let base = std::fs::read_to_string(&manifest).unwrap();
    for (kind, want) in [
        (
            "ms",
            "s1_walk_1-ms.csv: column 't': median sample period 7.99",
        ),
        (
            "gap",
            "s1_walk_1-gap.csv: line 9508: column 't': a gap of 55.0",
        ),
    ] {
        let m = camp.join(format!("{kind}.toml"));
        std::fs::write(
            &m,
            format!(
                "{base}\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"ext\"\ntrajectory = \"est/{{trial}}-{kind}.csv\"\n"
            ),
        )
        .unwrap();
        let out = run_ok(
            footmark()
                .arg("bench")
                .arg(&m)
                .arg("--out")
                .arg(d.path().join(format!("bench-{kind}"))),
        );
        let stdout = String::from_utf8(out.stdout).unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(
            stderr.contains("footmark bench: s1_walk_1 ext: ") && stderr.contains(want),
            "{kind}: {stderr}"
        );
        if kind == "ms" {
            assert!(
                stderr.contains("(time stamps in ms? store them in s)"),
                "{stderr}"
            );
        } else {
            assert!(stderr.contains("split the file"), "{stderr}");
        }
        // Table II: gamma_walk scored, the external column has no number
        assert!(
            stdout.contains("| Trial | Subject | SVM accuracy (%) | gamma_walk | ext |"),
            "{stdout}"
        );
        let walking = stdout
            .lines()
            .find(|l| l.starts_with("| Walking | 1 |"))
            .unwrap();
        assert!(walking.ends_with("| - |"), "{kind}: {walking}");
        assert!(
            stdout.contains("|  | Mean |") && stdout.contains("| **-** |"),
            "{stdout}"
        );
    }
}

/// An int16 `imu` (hand-written level-5 file: write_mat has no int16) is refused.
#[test]
fn int16_imu_in_a_mat_is_refused() {
    fn sub(out: &mut Vec<u8>, dtype: u32, data: &[u8]) {
        out.extend_from_slice(&dtype.to_le_bytes());
        out.extend_from_slice(&(data.len() as u32).to_le_bytes());
        out.extend_from_slice(data);
        while !out.len().is_multiple_of(8) {
            out.push(0);
        }
    }
    fn array(
        buf: &mut Vec<u8>,
        name: &str,
        class: u32,
        rows: i32,
        cols: i32,
        dtype: u32,
        payload: &[u8],
    ) {
        let mut body = Vec::new();
        sub(
            &mut body,
            6,
            &[class.to_le_bytes(), 0u32.to_le_bytes()].concat(),
        );
        sub(
            &mut body,
            5,
            &[rows.to_le_bytes(), cols.to_le_bytes()].concat(),
        );
        sub(&mut body, 1, name.as_bytes());
        sub(&mut body, dtype, payload);
        buf.extend_from_slice(&14u32.to_le_bytes());
        buf.extend_from_slice(&(body.len() as u32).to_le_bytes());
        buf.extend_from_slice(&body);
    }
    let n = 400usize;
    let mut buf = b"MATLAB 5.0 MAT-file, Platform: test".to_vec();
    buf.resize(116, b' ');
    buf.extend_from_slice(&[0u8; 8]);
    buf.extend_from_slice(&0x0100u16.to_le_bytes());
    buf.extend_from_slice(b"IM");
    let imu: Vec<u8> = (0..6 * n)
        .flat_map(|k| (if k / n == 2 { -981i16 } else { 1 }).to_le_bytes())
        .collect();
    // mxINT16_CLASS = 10, miINT16 = 3
    array(&mut buf, "imu", 10, n as i32, 6, 3, &imu);
    let ts: Vec<u8> = (0..n)
        .flat_map(|i| (i as f64 * 0.005).to_le_bytes())
        .collect();
    array(&mut buf, "ts", 6, 1, n as i32, 9, &ts);
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("int16.mat");
    std::fs::write(&p, buf).unwrap();
    let err = run_err(footmark().arg("info").arg(&p));
    assert!(
        err.contains(&format!("{}: field 'imu': is an int16 array (raw sensor counts are not SI units: store imu as double, converted to m/s^2 and rad/s)", p.display())),
        "{err}"
    );
}

/// A photo cut short is refused as truncated, naming its size, before the decoder fills
/// the missing part with grey (libjpeg only warns), and no raw decoder warning is printed.
#[test]
fn a_truncated_photo_is_named_as_truncated() {
    let d = tempfile::tempdir().unwrap();
    let whole = std::fs::read(photo()).unwrap();
    let cut = d.path().join("cut.jpg");
    std::fs::write(&cut, &whole[..whole.len() / 2]).unwrap();
    let out = footmark_vision()
        .arg("detect-tags")
        .arg(&cut)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(&format!("{}: cannot read the image: its header says", cut.display()))
            && err.contains("but the file ends early (truncated: the JPEG has no end-of-image marker after its last scan;"),
        "{err}"
    );
    assert!(!err.contains("Premature end of JPEG"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
