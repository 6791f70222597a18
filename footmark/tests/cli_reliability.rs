//! Issue #19 regressions, through the built binaries: no crash, no silent nonsense, no
//! litter. Each failure case checks the exit status and that the message names the file,
//! the place (line, column, field, sample) and the cause, once.

mod common;
use common::{
    footmark, footmark_vision, run_err, run_json, run_ok, shared, simulate_hallway, trial,
};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A plausible IMU CSV: `n` samples at 200 Hz, at rest with gravity on z, a slow yaw.
fn csv_text(n: usize, time: impl Fn(usize) -> String, accel_z: f64, gyro_x: f64) -> String {
    let mut s = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..n {
        let wobble = 0.01 * ((i as f64) * 0.1).sin();
        s.push_str(&format!(
            "{},{wobble},0,{accel_z},{gyro_x},0,0.01\n",
            time(i)
        ));
    }
    s
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `--out DIR/traj.csv` for `ins` (which needs an output), nothing for other commands.
fn out_arg(dir: &Path, cmd: &str) -> Vec<std::ffi::OsString> {
    if cmd == "ins" {
        vec!["--out".into(), dir.join("traj.csv").into()]
    } else {
        Vec::new()
    }
}

fn secs(i: usize) -> String {
    format!("{}", i as f64 * 0.005)
}

/// The message names the file once (no "X: X: msg" repetition).
fn names_file_once(err: &str, file: &Path) {
    let name = file.display().to_string();
    assert_eq!(
        err.matches(&name).count(),
        1,
        "file not named exactly once: {err}"
    );
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
}

#[test]
fn impossible_gyro_value_is_rejected_with_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let mut text = csv_text(400, secs, 9.81, 0.0);
    text = text.replacen("\n0.5,", "\n0.5,0,0,9.81,1e308,0,0\n0.50001,", 1);
    let p = write(d.path(), "gyro.csv", &text);
    for cmd in ["info", "ins"] {
        let err = run_err(
            footmark()
                .arg(cmd)
                .arg(&p)
                .arg("--json")
                .args(out_arg(d.path(), cmd)),
        );
        names_file_once(&err, &p);
        assert!(
            err.contains("line 102, column 'gx'") && err.contains("beyond any sensor"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn time_in_ms_or_ns_without_unit_is_an_error_that_names_the_remedy() {
    let d = tempfile::tempdir().unwrap();
    let ms = write(
        d.path(),
        "ms.csv",
        &csv_text(400, |i| format!("{}", i * 5), 9.81, 0.0),
    );
    let err = run_err(
        footmark()
            .arg("ins")
            .arg(&ms)
            .args(out_arg(d.path(), "ins")),
    );
    names_file_once(&err, &ms);
    assert!(
        err.contains("0.2") && err.contains("--time-unit ms"),
        "{err}"
    );
    // with the unit it is fine
    let v = run_json(
        footmark()
            .arg("info")
            .arg(&ms)
            .args(["--time-unit", "ms", "--json"]),
    );
    assert!((v["rate_hz"].as_f64().unwrap() - 200.0).abs() < 1e-6);

    let ns = write(
        d.path(),
        "ns.csv",
        &csv_text(
            400,
            |i| format!("{}", 1_700_000_000_000_000_000u64 + 5_000_000 * i as u64),
            9.81,
            0.0,
        ),
    );
    let err = run_err(footmark().arg("info").arg(&ns));
    assert!(err.contains("--time-unit ns"), "{err}");
}

#[test]
fn a_huge_gap_is_an_error_with_its_sample() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "gap.csv",
        &csv_text(
            400,
            |i| format!("{}", i as f64 * 0.005 + if i >= 200 { 1e6 } else { 0.0 }),
            9.81,
            0.0,
        ),
    );
    let err = run_err(footmark().arg("ins").arg(&p).args(out_arg(d.path(), "ins")));
    names_file_once(&err, &p);
    assert!(err.contains("sample 200: a gap of 1000000"), "{err}");
}

#[test]
fn accel_in_g_is_a_warning_in_stderr_and_json_and_an_error_under_strict() {
    let d = tempfile::tempdir().unwrap();
    let p = write(d.path(), "g.csv", &csv_text(400, secs, 1.0, 0.0));
    let out = run_ok(footmark().arg("info").arg(&p).arg("--json"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning") && err.contains("looks like g"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["warnings"].as_array().expect("warnings in the JSON");
    assert_eq!(w.len(), 1);
    assert!(w[0].as_str().unwrap().contains("--accel-unit g"));
    let err = run_err(footmark().arg("info").arg(&p).arg("--strict"));
    names_file_once(&err, &p);
    assert!(
        err.contains("looks like g") && err.contains("--strict"),
        "{err}"
    );
    // the right unit: no warning
    let out = run_ok(
        footmark()
            .arg("info")
            .arg(&p)
            .args(["--accel-unit", "g", "--json"]),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.get("warnings").is_none(), "{v}");
    // deg/s read as rad/s
    let p = write(d.path(), "deg.csv", &csv_text(400, secs, 9.81, 200.0));
    let err = run_err(footmark().arg("info").arg(&p).arg("--strict"));
    assert!(err.contains("deg/s") && err.contains("sample "), "{err}");
}

#[test]
fn all_zero_imu_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let mut s = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..400 {
        s.push_str(&format!("{},0,0,0,0,0,0\n", secs(i)));
    }
    let p = write(d.path(), "zero.csv", &s);
    let err = run_err(footmark().arg("ins").arg(&p).args(out_arg(d.path(), "ins")));
    names_file_once(&err, &p);
    assert!(err.contains("zero in every sample"), "{err}");
}

#[test]
fn bad_parameters_are_errors() {
    let d = tempfile::tempdir().unwrap();
    let mut s = String::from("ax,ay,az,gx,gy,gz\n");
    for _ in 0..400 {
        s.push_str("0.01,0,9.81,0,0,0\n");
    }
    let p = write(d.path(), "norate.csv", &s);
    for r in ["1e300", "-5", "0", "NaN", "inf"] {
        let err = run_err(footmark().arg("info").arg(&p).arg(format!("--rate={r}")));
        assert!(
            err.contains("norate.csv") && err.contains("--rate"),
            "{r}: {err}"
        );
    }
    run_ok(footmark().arg("info").arg(&p).args(["--rate", "200"]));
    for g in ["-1", "0", "nan"] {
        let err = run_err(
            footmark()
                .arg("ins")
                .arg(trial())
                .arg(format!("--gamma={g}")),
        );
        assert!(
            err.contains("--gamma") && err.contains("above 0"),
            "{g}: {err}"
        );
    }
}

#[test]
fn cr_only_and_bom_csv_read_as_the_plain_file() {
    let d = tempfile::tempdir().unwrap();
    let text = csv_text(400, secs, 9.81, 0.0);
    let plain = write(d.path(), "plain.csv", &text);
    let cr = write(d.path(), "cr.csv", &text.replace('\n', "\r"));
    let bom = write(d.path(), "bom.csv", &format!("\u{feff}{text}"));
    let want = run_json(footmark().arg("info").arg(&plain).arg("--json"));
    for p in [cr, bom] {
        let v = run_json(footmark().arg("info").arg(&p).arg("--json"));
        assert_eq!(v["samples"], want["samples"], "{}", p.display());
        assert_eq!(v["rate_hz"], want["rate_hz"], "{}", p.display());
    }
}

// ---- MATLAB files, built here byte by byte (level 5, either byte order) ----

struct Mat {
    be: bool,
    buf: Vec<u8>,
}

impl Mat {
    fn new(be: bool) -> Self {
        let mut buf = b"MATLAB 5.0 MAT-file, test".to_vec();
        buf.resize(116, b' ');
        buf.extend_from_slice(&[0u8; 8]);
        if be {
            buf.extend_from_slice(&0x0100u16.to_be_bytes());
            buf.extend_from_slice(b"MI");
        } else {
            buf.extend_from_slice(&0x0100u16.to_le_bytes());
            buf.extend_from_slice(b"IM");
        }
        Self { be, buf }
    }

    fn u32(&self, v: u32) -> [u8; 4] {
        if self.be {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    }

    fn sub(&self, out: &mut Vec<u8>, dtype: u32, data: &[u8]) {
        out.extend_from_slice(&self.u32(dtype));
        out.extend_from_slice(&self.u32(data.len() as u32));
        out.extend_from_slice(data);
        while !out.len().is_multiple_of(8) {
            out.push(0);
        }
    }

    /// An array element: `class` (6 double, 12 int32, 4 char, 5 sparse, 1 cell), data of
    /// type `dtype` already in the file's byte order; `imag` makes it complex.
    #[allow(clippy::too_many_arguments)] // the fields of a MATLAB array header
    fn array(
        &mut self,
        name: &str,
        class: u32,
        rows: usize,
        cols: usize,
        dtype: u32,
        real: &[u8],
        imag: Option<&[u8]>,
    ) {
        let mut body = Vec::new();
        let flags = class | if imag.is_some() { 0x0800 } else { 0 };
        let fl = [self.u32(flags), self.u32(0)].concat();
        self.sub(&mut body, 6, &fl);
        let dims = [self.u32(rows as u32), self.u32(cols as u32)].concat();
        self.sub(&mut body, 5, &dims);
        self.sub(&mut body, 1, name.as_bytes());
        self.sub(&mut body, dtype, real);
        if let Some(im) = imag {
            self.sub(&mut body, dtype, im);
        }
        let tag = [self.u32(14), self.u32(body.len() as u32)].concat();
        self.buf.extend_from_slice(&tag);
        self.buf.extend_from_slice(&body);
    }

    fn doubles(&self, v: &[f64]) -> Vec<u8> {
        v.iter()
            .flat_map(|x| {
                if self.be {
                    x.to_be_bytes()
                } else {
                    x.to_le_bytes()
                }
            })
            .collect()
    }

    /// imu (n x 6, column-major) and ts of a plausible recording at 200 Hz.
    fn imu_columns(n: usize) -> (Vec<f64>, Vec<f64>) {
        let mut imu = Vec::with_capacity(6 * n);
        for c in 0..6 {
            for i in 0..n {
                imu.push(match c {
                    0 => 0.01 * (i as f64 * 0.1).sin(),
                    2 => -9.81,
                    5 => 0.01,
                    _ => 0.0,
                });
            }
        }
        (imu, (0..n).map(|i| i as f64 * 0.005).collect())
    }

    fn trial(be: bool, n: usize) -> Self {
        let mut m = Self::new(be);
        let (imu, ts) = Self::imu_columns(n);
        let (imu, ts) = (m.doubles(&imu), m.doubles(&ts));
        m.array("imu", 6, n, 6, 9, &imu, None);
        m.array("ts", 6, 1, n, 9, &ts, None);
        m
    }

    fn save(&self, dir: &Path, name: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, &self.buf).unwrap();
        p
    }
}

#[test]
fn big_endian_mat_reads_like_little_endian() {
    let d = tempfile::tempdir().unwrap();
    let le = Mat::trial(false, 400).save(d.path(), "le.mat");
    let be = Mat::trial(true, 400).save(d.path(), "be.mat");
    let a = run_json(footmark().arg("info").arg(&le).arg("--json"));
    let b = run_json(footmark().arg("info").arg(&be).arg("--json"));
    assert_eq!(a["samples"], 400);
    assert_eq!(a["samples"], b["samples"]);
    assert_eq!(a["rate_hz"], b["rate_hz"]);
    assert_eq!(a["duration_s"], b["duration_s"]);
}

#[test]
fn mat_ts_in_ms_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let n = 400;
    let (imu, ts) = Mat::imu_columns(n);
    let mut m = Mat::new(false);
    let imu = m.doubles(&imu);
    m.array("imu", 6, n, 6, 9, &imu, None);
    let ms: Vec<f64> = ts.iter().map(|t| t * 1e3).collect();
    let ms = m.doubles(&ms);
    m.array("ts", 6, 1, n, 9, &ms, None);
    let p = m.save(d.path(), "ms.mat");
    let err = run_err(footmark().arg("ins").arg(&p).args(out_arg(d.path(), "ins")));
    names_file_once(&err, &p);
    assert!(
        err.contains("in ms?") && err.contains("store ts in s"),
        "{err}"
    );
}

#[test]
fn mat_imu_of_another_class_or_complex_is_named_exactly() {
    let d = tempfile::tempdir().unwrap();
    let n = 400;
    let (imu, ts) = Mat::imu_columns(n);
    // (name, class, data type, data, complex, expected cause)
    type Case = (&'static str, u32, u32, Vec<u8>, bool, &'static str);
    let cases: Vec<Case> = vec![
        (
            "int32",
            12,
            5,
            imu.iter().flat_map(|&x| (x as i32).to_le_bytes()).collect(),
            false,
            "int32",
        ),
        (
            "char",
            4,
            16,
            vec![b'a'; 2 * n * 6],
            false,
            "character array",
        ),
        (
            "sparse",
            5,
            9,
            imu.iter().flat_map(|x| x.to_le_bytes()).collect(),
            false,
            "sparse",
        ),
        ("cell", 1, 9, vec![0; 8], false, "cell array"),
        (
            "complex",
            6,
            9,
            imu.iter().flat_map(|x| x.to_le_bytes()).collect(),
            true,
            "complex-valued",
        ),
    ];
    for (name, class, dtype, data, complex, want) in cases {
        let mut m = Mat::new(false);
        let im = complex.then(|| data.clone());
        m.array("imu", class, n, 6, dtype, &data, im.as_deref());
        let t = m.doubles(&ts);
        m.array("ts", 6, 1, n, 9, &t, None);
        let p = m.save(d.path(), &format!("{name}.mat"));
        let err = run_err(footmark().arg("info").arg(&p));
        names_file_once(&err, &p);
        assert!(
            err.contains("field 'imu'") && err.contains(want),
            "{name}: {err}"
        );
    }
}

#[test]
fn mat_v73_corrupt_compressed_and_bad_threshold_have_clear_errors() {
    let d = tempfile::tempdir().unwrap();
    // v7.3: an HDF5 file with a MATLAB text header
    let mut v73 = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, HDF5 schema 1.00".to_vec();
    v73.resize(512, b' ');
    v73.extend_from_slice(b"\x89HDF\r\n\x1a\n");
    v73.resize(2048, 0);
    let p = d.path().join("v73.mat");
    std::fs::write(&p, &v73).unwrap();
    let err = run_err(footmark().arg("info").arg(&p));
    names_file_once(&err, &p);
    assert!(err.contains("v7.3") && err.contains("-v7"), "{err}");

    // a compressed element that does not inflate: no debug print, one line
    let mut m = Mat::new(false);
    let junk = [0x78u8, 0x9c, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14];
    let tag = [m.u32(15), m.u32(junk.len() as u32)].concat();
    m.buf.extend_from_slice(&tag);
    m.buf.extend_from_slice(&junk);
    let p = m.save(d.path(), "zlib.mat");
    let out = footmark().arg("info").arg(&p).output().unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    names_file_once(&err, &p);
    assert!(err.contains("byte 128") && err.contains("corrupt"), "{err}");

    // a stored threshold of 0 or below
    let mut m = Mat::trial(false, 400);
    let g = m.doubles(&[-1.0]);
    m.array("G_shoe_opt", 6, 1, 1, 9, &g, None);
    let p = m.save(d.path(), "gamma.mat");
    let err = run_err(footmark().arg("info").arg(&p));
    names_file_once(&err, &p);
    assert!(
        err.contains("field 'G_shoe_opt'") && err.contains("not positive"),
        "{err}"
    );
}

#[test]
fn closed_stdout_ends_quietly_in_text_and_json() {
    use std::os::unix::process::ExitStatusExt;
    let d = tempfile::tempdir().unwrap();
    let csv = write(d.path(), "ok.csv", &csv_text(400, secs, 9.81, 0.0));
    let photo = shared().join("data/apriltag-photos/33369213973_9d9bb4cc96_c.jpg");
    let runs: Vec<Vec<std::ffi::OsString>> = vec![
        vec!["info".into(), csv.clone().into()],
        vec!["info".into(), csv.clone().into(), "--json".into()],
        vec!["info".into(), trial().into()],
        vec!["detect-tags".into(), photo.into()],
        vec![
            "tags".into(),
            "--ids".into(),
            "1".into(),
            "--out".into(),
            d.path().join("t").into(),
        ],
    ];
    for args in runs {
        let mut child = footmark_vision()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader goes away before anything is printed
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.is_empty(), "{args:?}: {err}");
        assert!(
            out.status.signal() == Some(13) || out.status.success(),
            "{args:?}: {:?}",
            out.status
        );
    }
}

#[test]
fn tiny_and_huge_images_are_refused_before_decoding() {
    let d = tempfile::tempdir().unwrap();
    // PNG writer: grey 8-bit, one zlib-stored IDAT
    fn png(path: &Path, w: u32, h: u32, rows: u32) {
        fn crc(data: &[u8]) -> u32 {
            let mut c = 0xFFFF_FFFFu32;
            for &b in data {
                c ^= b as u32;
                for _ in 0..8 {
                    c = if c & 1 != 0 {
                        0xEDB8_8320 ^ (c >> 1)
                    } else {
                        c >> 1
                    };
                }
            }
            !c
        }
        fn chunk(out: &mut Vec<u8>, kind: &[u8], data: &[u8]) {
            out.extend_from_slice(&(data.len() as u32).to_be_bytes());
            let mut t = kind.to_vec();
            t.extend_from_slice(data);
            out.extend_from_slice(&t);
            out.extend_from_slice(&crc(&t).to_be_bytes());
        }
        let mut raw = Vec::new();
        for _ in 0..rows {
            raw.push(0u8);
            raw.extend(std::iter::repeat_n(128u8, w as usize));
        }
        // zlib with stored blocks
        let mut z = vec![0x78, 0x01];
        let blocks: Vec<&[u8]> = raw.chunks(65535).collect();
        for (i, b) in blocks.iter().enumerate() {
            z.push(u8::from(i + 1 == blocks.len()));
            z.extend_from_slice(&(b.len() as u16).to_le_bytes());
            z.extend_from_slice(&(!(b.len() as u16)).to_le_bytes());
            z.extend_from_slice(b);
        }
        let (mut a, mut b) = (1u32, 0u32);
        for &x in &raw {
            a = (a + x as u32) % 65521;
            b = (b + a) % 65521;
        }
        z.extend_from_slice(&((b << 16) | a).to_be_bytes());
        let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
        let mut ihdr = Vec::new();
        ihdr.extend_from_slice(&w.to_be_bytes());
        ihdr.extend_from_slice(&h.to_be_bytes());
        ihdr.extend_from_slice(&[8, 0, 0, 0, 0]);
        chunk(&mut out, b"IHDR", &ihdr);
        chunk(&mut out, b"IDAT", &z);
        chunk(&mut out, b"IEND", &[]);
        std::fs::write(path, out).unwrap();
    }
    for (w, h) in [(1, 1), (2, 2), (100, 1), (1000, 2)] {
        let p = d.path().join(format!("{w}x{h}.png"));
        png(&p, w, h, h);
        let out = footmark_vision()
            .arg("detect-tags")
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{w}x{h}: {:?}", out.status);
        let err = String::from_utf8_lossy(&out.stderr);
        names_file_once(&err, &p);
        assert!(err.contains("smaller than a tag could be"), "{err}");
    }
    // 20000 x 20000 declared, one row of data: refused from the header, at once
    let p = d.path().join("huge.png");
    png(&p, 20000, 20000, 1);
    let start = std::time::Instant::now();
    let err = run_err(footmark_vision().arg("detect-tags").arg(&p));
    names_file_once(&err, &p);
    assert!(
        err.contains("pixel budget of 64000000") && err.contains("--max-pixels"),
        "{err}"
    );
    assert!(start.elapsed().as_secs_f64() < 5.0);
    let err = run_err(
        footmark_vision()
            .arg("detect-tags")
            .arg(&p)
            .args(["--max-pixels", "1000"]),
    );
    assert!(err.contains("pixel budget of 1000"), "{err}");
}

#[test]
fn broken_classifier_models_are_rejected_at_load() {
    let d = tempfile::tempdir().unwrap();
    simulate_hallway(d.path());
    let model_path = d.path().join("campaign/models/subject1.json");
    let good: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&model_path).unwrap()).unwrap();
    let imu = d.path().join("campaign/trials/s1_walk_1.csv");
    // the model as written works, also behind a byte-order mark
    let bom = d.path().join("bom.json");
    let mut f = std::fs::File::create(&bom).unwrap();
    write!(f, "\u{feff}{good}").unwrap();
    drop(f);
    run_ok(footmark().arg("classify").arg(&bom).arg(&imu));
    type Edit = fn(&mut serde_json::Value);
    let cases: Vec<(&str, Edit, &str)> = vec![
        ("gamma", |m| m["svm"]["gamma"] = (-1.0).into(), "svm.gamma"),
        (
            "scale",
            |m| m["normaliser"]["scale"][0] = 0.0.into(),
            "normaliser.scale",
        ),
        (
            "pairs",
            |m| m["svm"]["pairs"] = serde_json::json!([]),
            "svm.pairs",
        ),
        (
            "class",
            |m| m["svm"]["sv_class"][0] = 7.into(),
            "svm.sv_class",
        ),
    ];
    for (name, edit, field) in cases {
        let mut m = good.clone();
        edit(&mut m);
        let p = d.path().join(format!("{name}.json"));
        std::fs::write(&p, m.to_string()).unwrap();
        let err = run_err(footmark().arg("classify").arg(&p).arg(&imu));
        assert!(
            err.contains(&format!("{}: {field}: ", p.display())),
            "{name}: {err}"
        );
    }
}

#[test]
fn bench_fails_when_the_imu_ends_before_the_last_trigger() {
    let d = tempfile::tempdir().unwrap();
    simulate_hallway(d.path());
    let imu = d.path().join("campaign/trials/s1_walk_1.csv");
    let text = std::fs::read_to_string(&imu).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(&imu, lines[..lines.len() / 2].join("\n") + "\n").unwrap();
    let err = run_err(
        footmark()
            .arg("bench")
            .arg(d.path().join("campaign/campaign.toml"))
            .arg("--out")
            .arg(d.path().join("bench")),
    );
    assert!(
        err.contains("trial 's1_walk_1'")
            && err.contains("s1_walk_1.csv")
            && err.contains("5 of 11 trigger presses fall outside"),
        "{err}"
    );
}

#[test]
fn a_killed_ins_leaves_no_temporary_and_the_old_output() {
    use std::os::unix::process::ExitStatusExt;
    let d = tempfile::tempdir().unwrap();
    // about 1.5 M samples: long enough to be caught writing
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
    let csv = write(d.path(), "long.csv", &s);
    drop(s);
    let mut killed = 0;
    for (sig, num) in [("TERM", 15), ("INT", 2), ("HUP", 1)] {
        let out = d.path().join("traj.csv");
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
        let tmp_seen = (0..2000).any(|_| {
            std::thread::sleep(std::time::Duration::from_millis(5));
            std::fs::read_dir(d.path()).unwrap().any(|e| {
                e.unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with(".traj.csv.")
            })
        });
        assert!(tmp_seen, "the run never wrote its temporary file");
        let st = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(st.success());
        let status = child.wait().unwrap();
        let names: Vec<String> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        if status.success() {
            // finished before the signal arrived: the output is whole, nothing else left
            assert!(std::fs::read_to_string(&out).unwrap().len() > 1000);
        } else {
            assert_eq!(status.signal(), Some(num), "SIG{sig}: {status:?}");
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "old", "SIG{sig}");
            killed += 1;
        }
        let mut names = names;
        names.sort();
        assert_eq!(names, vec!["long.csv", "traj.csv"], "SIG{sig}: litter");
    }
    assert!(killed >= 2, "only {killed} of 3 runs were caught writing");
}

#[test]
fn a_missing_file_is_named_once_with_its_cause_once() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("missing.csv");
    let err = run_err(footmark().arg("info").arg(&p));
    names_file_once(&err, &p);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    let p = d.path().join("missing.mat");
    let err = run_err(footmark().arg("ins").arg(&p).args(out_arg(d.path(), "ins")));
    names_file_once(&err, &p);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
}

#[test]
fn an_impossible_gyro_in_a_mat_stops_ins_and_vicon_eval_naming_the_sample() {
    let d = tempfile::tempdir().unwrap();
    let n = 400;
    let (mut imu, ts) = Mat::imu_columns(n);
    imu[4 * n + 123] = 1e308; // gyro y of sample 123
    let mut m = Mat::new(false);
    let imu = m.doubles(&imu);
    m.array("imu", 6, n, 6, 9, &imu, None);
    let ts = m.doubles(&ts);
    m.array("ts", 6, 1, n, 9, &ts, None);
    let dir = d.path().join("trials");
    std::fs::create_dir(&dir).unwrap();
    let p = m.save(&dir, "2017-11-22-00-00-00.mat");
    for args in [
        vec![
            "vicon-eval".into(),
            dir.clone().into_os_string(),
            "--zv".into(),
            "stored".into(),
        ],
        {
            let mut v: Vec<std::ffi::OsString> = vec!["ins".into(), p.clone().into_os_string()];
            v.extend(out_arg(d.path(), "ins"));
            v
        },
    ] {
        let err = run_err(footmark().args(&args));
        names_file_once(&err, &p);
        assert!(
            err.contains("sample 123: gyro 1e308 rad/s is beyond any sensor"),
            "{err}"
        );
    }
}
