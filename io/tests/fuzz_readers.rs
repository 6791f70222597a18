//! Stable-Rust fuzzing of the readers (run by `make test` through `cargo test`): seeded
//! random mutations of real sample files (shared/data) and of simulated ones, each reader
//! for a bounded time (`FOOTMARK_FUZZ_SECONDS`, default 3 s per reader). A reader must
//! never panic, and what it accepts must be finite and plausible. Longer, coverage-guided
//! runs: see docs/fuzzing.md (cargo-fuzz targets in fuzz/).

use footmark_classify::Model;
use footmark_core::imu::Severity;
use footmark_core::ImuLog;
use footmark_io::{parse_csv_bytes, parse_pyshoe_mat, write_mat, CsvOptions, MatValue};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

mod bag_writers;

fn budget() -> Duration {
    let s: f64 = std::env::var("FOOTMARK_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    Duration::from_secs_f64(s)
}

fn shared() -> PathBuf {
    let d = PathBuf::from(std::env::var("FOOTMARK_SHARED").unwrap_or_else(|_| "../shared".into()));
    let d = if d.is_relative() {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(d)
    } else {
        d
    };
    assert!(
        d.join("data/pyshoe-vicon").is_dir(),
        "shared data missing at {} (set FOOTMARK_SHARED)",
        d.display()
    );
    d
}

/// Tokens that readers have got wrong before: huge, non-finite, unit-shaped numbers,
/// line endings, byte-order marks, delimiters.
const TOKENS: &[&[u8]] = &[
    b"1e308",
    b"-1e308",
    b"NaN",
    b"inf",
    b"-0",
    b"0",
    b"",
    b"\r",
    b"\r\n",
    b"\n",
    b"\xef\xbb\xbf",
    b",",
    b";",
    b"\t",
    b"#",
    b"1e-320",
    b"99999999999999999999",
    b"[ms]",
    b"[g]",
    b"(deg/s)",
];

/// One random mutation of `seed_bytes`.
fn mutate(rng: &mut ChaCha8Rng, seed_bytes: &[u8]) -> Vec<u8> {
    let mut b = seed_bytes.to_vec();
    let rounds = rng.gen_range(1..=4);
    for _ in 0..rounds {
        if b.is_empty() {
            b.push(rng.gen());
            continue;
        }
        let at = rng.gen_range(0..b.len());
        match rng.gen_range(0..7) {
            0 => b[at] ^= 1 << rng.gen_range(0..8),
            1 => b[at] = rng.gen(),
            2 => {
                let end = (at + rng.gen_range(1..64)).min(b.len());
                b.drain(at..end);
            }
            3 => {
                let t = TOKENS[rng.gen_range(0..TOKENS.len())];
                b.splice(at..at, t.iter().copied());
            }
            4 => {
                // replace a run with a token (a number becomes 1e308, NaN, ...)
                let end = (at + rng.gen_range(1..12)).min(b.len());
                let t = TOKENS[rng.gen_range(0..TOKENS.len())];
                b.splice(at..end, t.iter().copied());
            }
            5 => b.truncate(at),
            _ => {
                // duplicate a chunk
                let end = (at + rng.gen_range(1..256)).min(b.len());
                let chunk = b[at..end].to_vec();
                let to = rng.gen_range(0..b.len());
                b.splice(to..to, chunk);
            }
        }
    }
    b
}

fn check_log(log: &ImuLog, what: &str) {
    assert!(log.len() >= 2, "{what}");
    assert!(log.t().iter().all(|t| t.is_finite()), "{what}: time");
    assert!(
        log.accel()
            .iter()
            .chain(log.gyro())
            .all(|v| v.iter().all(|x| x.is_finite())),
        "{what}: non-finite sample accepted"
    );
    assert!(
        log.plausibility()
            .iter()
            .all(|f| f.severity != Severity::Error),
        "{what}: implausible log accepted"
    );
    assert!(log.rate_hz().is_finite() && log.rate_hz() > 0.0, "{what}");
    assert!(log.duration_s().is_finite(), "{what}");
}

/// Runs `read` on mutations of every seed for the budget; returns (runs, accepted).
fn fuzz(name: &str, seeds: &[Vec<u8>], mut read: impl FnMut(&[u8]) -> bool) -> (usize, usize) {
    assert!(!seeds.is_empty());
    let mut rng = ChaCha8Rng::seed_from_u64(0x19);
    let start = Instant::now();
    let (mut runs, mut accepted) = (0, 0);
    // the seeds themselves first: they must be accepted
    for s in seeds {
        assert!(read(s), "{name}: an unmutated seed was rejected");
    }
    while start.elapsed() < budget() || runs < 50 {
        let seed = &seeds[runs % seeds.len()];
        let input = mutate(&mut rng, seed);
        let r = std::panic::catch_unwind(AssertUnwindSafe(|| read(&input)));
        match r {
            Ok(ok) => accepted += usize::from(ok),
            Err(_) => {
                let dump = std::env::temp_dir().join(format!("footmark-fuzz-{name}-crash.bin"));
                let _ = std::fs::write(&dump, &input);
                panic!(
                    "{name}: reader panicked on input saved to {}",
                    dump.display()
                );
            }
        }
        runs += 1;
    }
    eprintln!("fuzz {name}: {runs} inputs, {accepted} accepted");
    (runs, accepted)
}

/// A hand-written vendor export of tests/data/vendor.
fn vendor_sample(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/vendor")
            .join(name),
    )
    .unwrap()
}

/// A simulated CSV: `n` samples at 100 Hz of walking-like motion, with truth columns.
fn simulated_csv(n: usize, header: &str) -> Vec<u8> {
    let mut s = format!("# simulated\n{header}\n");
    for i in 0..n {
        let t = i as f64 * 0.01;
        let w = (t * 6.0).sin();
        s.push_str(&format!(
            "{t},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.4},0,0.1\n",
            0.5 * w,
            0.1 * w,
            9.81 + w,
            0.2 * w,
            2.0 * w,
            0.05,
            0.01 * t
        ));
    }
    s.into_bytes()
}

#[test]
fn fuzz_csv_reader() {
    let seeds = vec![
        simulated_csv(300, "t,ax,ay,az,gx,gy,gz,px,py,pz"),
        simulated_csv(
            200,
            "time [s];acc_x [m/s^2];acc_y;acc_z;gyr_x (rad/s);gyr_y;gyr_z;pos_x;pos_y;pos_z",
        )
        .iter()
        .map(|&c| if c == b',' { b';' } else { c })
        .collect(),
        // vendors' exports (io/src/vendor.rs): Xsens MT Manager, MicroStrain
        vendor_sample("xsens-mtmanager.txt"),
        vendor_sample("microstrain-sensorconnect.csv"),
    ];
    let path = Path::new("fuzz.csv");
    let (runs, accepted) = fuzz("csv", &seeds, |b| {
        match parse_csv_bytes(path, b.to_vec(), &CsvOptions::default()) {
            Ok(log) => {
                check_log(&log, "csv");
                true
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.starts_with("fuzz.csv: "),
                    "error does not name the file: {msg}"
                );
                assert!(!msg.contains("fuzz.csv: fuzz.csv"), "repeated: {msg}");
                false
            }
        }
    });
    assert!(runs >= 50 && accepted > 0 && accepted < runs);
}

#[test]
fn fuzz_mat_reader() {
    // a real trial, cut to its first 2 s (the fuzzer's speed), and a simulated one
    let real =
        footmark_io::read_pyshoe_mat(&shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat"))
            .unwrap()
            .log;
    let dir = tempfile::tempdir().unwrap();
    let mut seeds = Vec::new();
    for (k, n) in [(0usize, 400usize), (1, 150)] {
        let log = real.slice(0..n).unwrap();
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
        let t: Vec<f64> = if k == 0 {
            log.t().to_vec()
        } else {
            (0..n).map(|i| i as f64 / 100.0).collect()
        };
        let p = dir.path().join(format!("seed{k}.mat"));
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
                        data: t,
                    },
                ),
                (
                    "G_shoe_opt",
                    MatValue::Double {
                        rows: 1,
                        cols: 1,
                        data: vec![2.5e6],
                    },
                ),
                (
                    "zv_shoe_opt",
                    MatValue::Int64 {
                        rows: 1,
                        cols: n,
                        data: vec![1; n],
                    },
                ),
            ],
        )
        .unwrap();
        seeds.push(std::fs::read(&p).unwrap());
    }
    let path = Path::new("fuzz.mat");
    let (runs, _) = fuzz("mat", &seeds, |b| match parse_pyshoe_mat(path, b) {
        Ok(trial) => {
            check_log(&trial.log, "mat");
            assert!(trial.gammas.values().all(|g| g.is_finite() && *g > 0.0));
            true
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.starts_with("fuzz.mat: "),
                "error does not name the file: {msg}"
            );
            false
        }
    });
    assert!(runs >= 50);
}

#[test]
fn fuzz_model_reader() {
    // a small model trained here on simulated windows
    use footmark_classify::{FeatureKind, FeatureSpec, SvmParams, WindowConfig};
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let spec = FeatureSpec {
        kind: FeatureKind::Stats,
        window: WindowConfig {
            k: 50,
            rate_hz: 100.0,
        },
    };
    let n = 24;
    let mut raw = footmark_classify::FeatureMatrix::new(spec.dim());
    for i in 0..n {
        let row: Vec<f64> = (0..spec.dim())
            .map(|_| rng.gen::<f64>() + if i % 2 == 0 { 0.0 } else { 3.0 })
            .collect();
        assert!(raw.push(&row));
    }
    let y: Vec<usize> = (0..n).map(|i| i % 2).collect();
    let model = Model::train(
        vec!["walk".into(), "run".into()],
        spec,
        &raw,
        &y,
        &SvmParams::default(),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.json");
    model.save(&p).unwrap();
    let seeds = vec![std::fs::read(&p).unwrap()];
    let path = Path::new("fuzz.json");
    let (runs, _) = fuzz("model", &seeds, |b| {
        let Ok(text) = std::str::from_utf8(b) else {
            return false;
        };
        match Model::from_json(text, path) {
            Ok(m) => {
                assert!(m.svm.gamma > 0.0 && m.normaliser.scale.iter().all(|s| *s > 0.0));
                assert!(m.svm.sv_class.iter().all(|&c| c < m.classes.len()));
                // an accepted model predicts without panicking
                let _ = m.predict(&raw);
                true
            }
            Err(e) => {
                assert!(
                    e.to_string().contains("fuzz.json"),
                    "error does not name the file: {e}"
                );
                false
            }
        }
    });
    assert!(runs >= 50);
}

/// A footmark trajectory as TUM (`tum`) or footmark CSV text: a 200 Hz walk of `n` samples.
fn trajectory_text(n: usize, tum: bool) -> Vec<u8> {
    let mut s = String::from(if tum {
        "# timestamp tx ty tz qx qy qz qw\n"
    } else {
        "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz\n"
    });
    for i in 0..n {
        let t = 10.0 + i as f64 * 0.005;
        let (x, y) = (1.2 * t, 0.3 * (t * 2.0).sin());
        let h = 0.5 * (t * 0.1).sin();
        let (qw, qz) = (h.cos(), h.sin());
        if tum {
            s.push_str(&format!("{t} {x:.4} {y:.4} 0.01 0 0 {qz:.6} {qw:.6}\n"));
        } else {
            s.push_str(&format!(
                "{t},{x:.4},{y:.4},0.01,1.2,0,0,{qw:.6},0,0,{qz:.6}\n"
            ));
        }
    }
    s.into_bytes()
}

#[test]
fn fuzz_trajectory_readers() {
    use footmark_io::{parse_trajectory, TrajReadOptions, TRAJ_MAX_COORD_M};
    for (name, file, tum) in [("tum", "fuzz.tum", true), ("traj-csv", "fuzz.csv", false)] {
        let seeds = vec![trajectory_text(300, tum), trajectory_text(40, tum)];
        let path = Path::new(file);
        let (runs, accepted) = fuzz(name, &seeds, |b| {
            let Ok(text) = std::str::from_utf8(b) else {
                return false; // read_trajectory's own UTF-8 error
            };
            match parse_trajectory(path, text, &TrajReadOptions::default()) {
                Ok(r) => {
                    let t = &r.traj;
                    assert!(!t.is_empty() && t.t.len() == t.states.len(), "{name}");
                    assert!(
                        t.t.windows(2).all(|w| w[1] > w[0]) && t.t.iter().all(|x| x.is_finite()),
                        "{name}: times not finite and increasing"
                    );
                    for s in &t.states {
                        assert!(
                            s.p.iter()
                                .all(|x| x.is_finite() && x.abs() <= TRAJ_MAX_COORD_M),
                            "{name}: position {:?} accepted",
                            s.p
                        );
                        assert!((s.q.norm() - 1.0).abs() < 1e-9, "{name}: not unit");
                    }
                    true
                }
                Err(e) => {
                    let msg = e.to_string();
                    assert!(
                        msg.starts_with(&format!("{file}: ")),
                        "error does not name the file: {msg}"
                    );
                    assert!(!msg.contains(&format!("{file}: {file}")), "repeated: {msg}");
                    false
                }
            }
        });
        assert!(runs >= 50 && accepted > 0 && accepted < runs, "{name}");
    }
}

#[test]
fn fuzz_streamed_csv_reader() {
    use footmark_io::CsvStream;
    let seeds = vec![
        simulated_csv(300, "t,ax,ay,az,gx,gy,gz,px,py,pz"),
        simulated_csv(
            200,
            "time [ms],acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,px,py,pz",
        ),
    ];
    let path = Path::new("fuzz.csv");
    let mut k = 0usize;
    let (runs, accepted) = fuzz("csv-stream", &seeds, |b| {
        // alternate line by line (live) and blocks of a few sizes
        k += 1;
        let block = [None, Some(1), Some(97), Some(4096)][k % 4];
        let r: Box<dyn std::io::Read + Send> = Box::new(std::io::Cursor::new(b.to_vec()));
        let run = || -> Result<usize, footmark_io::ReadError> {
            let mut s = CsvStream::from_reader(path, r, &CsvOptions::default())?;
            let mut n = 0;
            let mut last = f64::NEG_INFINITY;
            loop {
                let got = match block {
                    Some(bytes) => s.next_block(bytes)?,
                    None => s.next_line()?,
                };
                let Some(got) = got else { break };
                assert_eq!(got.first_index, n, "blocks out of order");
                for i in 0..got.len() {
                    assert!(got.t[i].is_finite() && got.t[i] > last, "time order");
                    last = got.t[i];
                    assert!(
                        got.accel[i]
                            .iter()
                            .chain(got.gyro[i].iter())
                            .all(|x| x.is_finite()),
                        "non-finite sample accepted"
                    );
                }
                n += got.len();
            }
            s.finish()?;
            Ok(n)
        };
        match run() {
            Ok(n) => {
                assert!(n >= 2);
                true
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.starts_with("fuzz.csv: "),
                    "error does not name the file: {msg}"
                );
                assert!(!msg.contains("fuzz.csv: fuzz.csv"), "repeated: {msg}");
                false
            }
        }
    });
    assert!(runs >= 50 && accepted > 0 && accepted < runs);
    // a line without end: an error naming its line, in bounded memory
    let mut long = b"t,ax,ay,az,gx,gy,gz\n0,0,0,9.81,0,0,0\n".to_vec();
    long.extend(std::iter::repeat_n(b'1', 3 * footmark_io::MAX_LINE_BYTES));
    for block in [None, Some(1 << 20)] {
        let r: Box<dyn std::io::Read + Send> = Box::new(std::io::Cursor::new(long.clone()));
        let mut s = CsvStream::from_reader(path, r, &CsvOptions::default()).unwrap();
        let e = loop {
            let got = match block {
                Some(bytes) => s.next_block(bytes),
                None => s.next_line(),
            };
            match got {
                Ok(Some(_)) => continue,
                Ok(None) => panic!("the endless line was accepted"),
                Err(e) => break e,
            }
        };
        assert_eq!(
            e.to_string(),
            "fuzz.csv: line 3: longer than 65536 bytes without a line end: not a row of IMU samples",
            "{block:?}"
        );
    }
}

#[test]
fn fuzz_bag_readers() {
    // a real trial's first 2 s as a ROS 2 bag (MCAP, zstd chunks), and a footmark
    // trajectory bag (uncompressed chunks)
    let real =
        footmark_io::read_pyshoe_mat(&shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat"))
            .unwrap()
            .log;
    let imu = footmark_io::write_imu_mcap(
        Vec::new(),
        &real.slice(0..400).unwrap(),
        "/imu",
        "imu_link",
        1_700_000_000,
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let traj_seed = dir.path().join("seed.mcap");
    let states = footmark_core::Trajectory {
        t: real.t()[..300].to_vec(),
        states: vec![footmark_core::NavState::default(); 300],
    };
    footmark_io::write_trajectory(&traj_seed, &states).unwrap();
    let traj = std::fs::read(&traj_seed).unwrap();
    let p = dir.path().join("fuzz.mcap");
    let name = p.display().to_string();
    let (runs, accepted) = fuzz("bag", &[imu, traj], |b| {
        std::fs::write(&p, b).unwrap();
        let imu = footmark_io::read_imu_checked(&p, &CsvOptions::default(), false);
        let tr = footmark_io::read_trajectory(&p, &Default::default());
        for e in [imu.as_ref().err(), tr.as_ref().err()]
            .into_iter()
            .flatten()
        {
            let msg = e.to_string();
            assert!(
                msg.starts_with(&format!("{name}: ")),
                "error does not name the file: {msg}"
            );
            assert!(!msg.contains(&format!("{name}: {name}")), "repeated: {msg}");
        }
        if let Ok((log, _)) = &imu {
            check_log(log, "bag");
        }
        if let Ok(t) = &tr {
            assert!(
                t.traj.t.windows(2).all(|w| w[1] > w[0]),
                "bag trajectory times"
            );
        }
        // each seed is read by one of the two readers
        imu.is_ok() || tr.is_ok()
    });
    assert!(runs >= 50 && accepted > 0 && accepted < runs);
}

/// The errors of the whole and the streamed IMU readers and of the trajectory reader on
/// the bag at `p` (named `name`): each names the file first, once; what is read is a
/// plausible log. True when some reader accepted the bag.
fn read_bag_everyway(p: &Path, name: &str) -> bool {
    let imu = footmark_io::read_imu_checked(p, &CsvOptions::default(), false);
    let streamed = (|| {
        let mut s = footmark_io::CsvStream::open(p, &CsvOptions::default())?;
        let mut n = 0;
        while let Some(b) = s.next_block(1 << 16)? {
            assert_eq!(b.first_index, n);
            assert!(
                b.accel
                    .iter()
                    .chain(&b.gyro)
                    .all(|v| v.iter().all(|x| x.is_finite())),
                "bag stream: non-finite sample"
            );
            n += b.len();
        }
        s.finish().map(|()| n)
    })();
    let tr = footmark_io::read_trajectory(p, &Default::default());
    for e in [
        imu.as_ref().err(),
        streamed.as_ref().err(),
        tr.as_ref().err(),
    ]
    .into_iter()
    .flatten()
    {
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("{name}: ")),
            "error does not name the file: {msg}"
        );
        assert!(!msg.contains(&format!("{name}: {name}")), "repeated: {msg}");
        assert_eq!(msg.matches(name).count(), 1, "the file named twice: {msg}");
    }
    if let Ok((log, _)) = &imu {
        check_log(log, "bag");
        // the stream reads what the whole reader reads
        assert_eq!(streamed.as_ref().ok(), Some(&log.len()), "bag stream");
    }
    if let Ok(t) = &tr {
        assert!(
            t.traj.t.windows(2).all(|w| w[1] > w[0]),
            "bag trajectory times"
        );
    }
    imu.is_ok() || tr.is_ok()
}

/// A still recording of `n` samples at 100 Hz from 1 700 000 000 s.
fn still_messages(n: usize) -> Vec<bag_writers::Imu> {
    (0..n)
        .map(|i| {
            let ns = i as u64 * 10_000_000;
            bag_writers::Imu {
                sec: 1_700_000_000 + (ns / 1_000_000_000) as i32,
                nsec: (ns % 1_000_000_000) as u32,
                log_ns: 1_700_000_000_000_000_000 + ns + 1_000_000,
                accel: [0.01 * (i % 3) as f64, -0.02, 9.81],
                gyro: [0.001, 0.0, -0.001 * (i % 2) as f64],
            }
        })
        .collect()
}

#[test]
fn fuzz_ros1_and_sqlite_bag_readers() {
    // seeds written by the tests' bag writers: a ROS 1 bag in three chunks, and the .db3
    // of a rosbag2 SQLite folder; each mutated, read whole, streamed and as a trajectory
    let dir = tempfile::tempdir().unwrap();
    let msgs = still_messages(240);
    let ros1 = std::fs::read(bag_writers::write_ros1(
        &dir.path().join("seed.bag"),
        &msgs,
        "sensor_msgs/Imu",
        80,
    ))
    .unwrap();
    let folder = bag_writers::write_sqlite_folder(&dir.path().join("seed_sqlite"), &msgs[..120]);
    let db3 = std::fs::read(folder.join("bag_0.db3")).unwrap();
    for (ext, seed) in [("bag", ros1), ("db3", db3)] {
        let p = dir.path().join(format!("fuzz.{ext}"));
        let name = p.display().to_string();
        let (runs, accepted) = fuzz(ext, &[seed], |b| {
            std::fs::write(&p, b).unwrap();
            read_bag_everyway(&p, &name)
        });
        assert!(
            runs >= 50 && accepted < runs,
            "{ext}: {runs} runs, {accepted} accepted"
        );
    }
}
