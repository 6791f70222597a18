//! Vendor IMU exports (Xsens MT Manager, Xsens-style plain, MicroStrain SensorConnect,
//! gaitmap): each hand-written sample in tests/data/vendor read to the same samples, bit
//! for bit, as the equivalent plain CSV beside it, and malformed variants of each with
//! errors that name the file, the line and the column.

use footmark_core::ImuLog;
use footmark_io::{
    layout_of, read_csv, AccelUnit, Convention, CsvOptions, CsvStream, GyroUnit, Layout, ReadError,
};
use std::path::{Path, PathBuf};

fn sample(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/vendor")
        .join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(sample(name)).unwrap()
}

fn with_rate(r: f64) -> CsvOptions {
    CsvOptions {
        rate_hz: Some(r),
        ..Default::default()
    }
}

fn sensor(name: &str) -> CsvOptions {
    CsvOptions {
        sensor: Some(name.into()),
        ..Default::default()
    }
}

/// The same samples, bit for bit.
fn assert_same(a: &ImuLog, b: &ImuLog) {
    assert_eq!(a.len(), b.len());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a.t()), bits(b.t()), "{:?}\n{:?}", a.t(), b.t());
    for i in 0..a.len() {
        for k in 0..3 {
            assert_eq!(
                a.accel()[i][k].to_bits(),
                b.accel()[i][k].to_bits(),
                "accel {i} {k}"
            );
            assert_eq!(
                a.gyro()[i][k].to_bits(),
                b.gyro()[i][k].to_bits(),
                "gyro {i} {k}"
            );
        }
    }
}

/// Writes `content` to a file named `name` in a new temporary folder.
fn write(dir: &tempfile::TempDir, name: &str, content: &str) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// The error of reading `content` (as a file named `name`) with `opts`, as printed.
fn error_of(name: &str, content: &str, opts: &CsvOptions) -> (PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, name, content);
    let e = read_csv(&p, opts).unwrap_err().to_string();
    (p, e)
}

/// Replaces line `n` (1-based) of `text` with `new`.
fn replace_line(text: &str, n: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn each_layout_is_detected_from_the_file() {
    let d = CsvOptions::default();
    for (name, want) in [
        ("xsens-mtmanager.txt", Layout::Xsens),
        ("xsens-plain.csv", Layout::Plain),
        ("microstrain-sensorconnect.csv", Layout::Microstrain),
        ("gaitmap-two-sensors.csv", Layout::Gaitmap),
        // one sensor, no preamble: acc_x..gyr_z are footmark's names too
        ("gaitmap-one-sensor.csv", Layout::Plain),
        ("xsens-mtmanager.plain.csv", Layout::Plain),
    ] {
        assert_eq!(layout_of(&sample(name), &d).unwrap(), want, "{name}");
    }
    let gaitmap = CsvOptions {
        convention: Convention::Gaitmap,
        ..Default::default()
    };
    assert_eq!(
        layout_of(&sample("gaitmap-one-sensor.csv"), &gaitmap).unwrap(),
        Layout::Gaitmap
    );
    // a comment naming gaitmap is enough
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        &dir,
        "g.csv",
        &format!(
            "# exported with gaitmap 2.5\n{}",
            text("gaitmap-one-sensor.csv")
        ),
    );
    assert_eq!(layout_of(&p, &d).unwrap(), Layout::Gaitmap);
    // footmark's convention forces the plain reader
    let footmark = CsvOptions {
        convention: Convention::Footmark,
        ..Default::default()
    };
    assert_eq!(
        layout_of(&sample("gaitmap-two-sensors.csv"), &footmark).unwrap(),
        Layout::Plain
    );
}

#[test]
fn xsens_mt_manager_export_reads_as_its_plain_csv_across_the_tick_wrap() {
    let x = read_csv(&sample("xsens-mtmanager.txt"), &CsvOptions::default()).unwrap();
    let plain = read_csv(&sample("xsens-mtmanager.plain.csv"), &CsvOptions::default()).unwrap();
    assert_same(&x, &plain);
    // SampleTimeFine wrapped at 2^32 between rows 4 and 5: still 10 ms apart
    assert_eq!(x.len(), 12);
    assert!((x.t()[4] - x.t()[3] - 0.01).abs() < 1e-9);
    assert!((x.rate_hz() - 100.0).abs() < 1e-6);
    // Acc_*, not FreeAcc_*: gravity is in the specific force
    assert_eq!(x.accel()[0].z, 9.804511);
}

#[test]
fn xsens_export_with_semicolons_and_decimal_commas_reads_the_same() {
    let t = text("xsens-mtmanager.txt");
    let semi: String = t
        .lines()
        .map(|l| {
            if l.starts_with("//") {
                l.to_string()
            } else {
                l.replace('.', ",").replace('\t', ";")
            }
        })
        .collect::<Vec<_>>()
        .join("\r\n");
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "semi.txt", &semi);
    let a = read_csv(&p, &CsvOptions::default()).unwrap();
    let b = read_csv(&sample("xsens-mtmanager.txt"), &CsvOptions::default()).unwrap();
    assert_same(&a, &b);
    // commas as delimiter (and decimal points) too
    let p = write(&dir, "comma.txt", &t.replace('\t', ","));
    assert_same(&read_csv(&p, &CsvOptions::default()).unwrap(), &b);
}

#[test]
fn xsens_time_bases_packet_counter_and_preamble_rate() {
    let t = text("xsens-mtmanager.txt");
    // without SampleTimeFine: the PacketCounter (wrapping at 2^16) and the preamble's
    // 100 Hz
    let no_fine: String = t
        .lines()
        .map(|l| {
            if l.starts_with("//") {
                l.to_string()
            } else {
                let c: Vec<&str> = l.split('\t').collect();
                [&c[..1], &c[2..]].concat().join("\t")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "counter.txt", &no_fine);
    let l = read_csv(&p, &CsvOptions::default()).unwrap();
    assert_eq!(l.t()[0], 65532.0 / 100.0);
    assert_eq!(l.t()[4], 65536.0 / 100.0);
    assert_eq!(l.t()[11], 65543.0 / 100.0);
    // --rate overrides the preamble
    let l = read_csv(&p, &with_rate(50.0)).unwrap();
    assert_eq!(l.t()[4], 65536.0 / 50.0);
    // no rate line and no --rate: the error says what to give
    let no_rate = no_fine.replace("// Update Rate: 100.0Hz\n", "");
    let (p, e) = error_of("counter.txt", &no_rate, &CsvOptions::default());
    assert_eq!(
        e,
        format!(
            "{}: header: no SampleTimeFine column and no rate line in the preamble: the \
             PacketCounter (column 'PacketCounter') counts samples, give the rate with --rate HZ",
            p.display()
        )
    );
}

#[test]
fn xsens_malformed_exports_name_file_line_and_column() {
    let t = text("xsens-mtmanager.txt");
    let d = CsvOptions::default();
    // a missing column
    let (p, e) = error_of("a.txt", &t.replace("\tGyr_Z", "\tGyr_W"), &d);
    assert_eq!(
        e,
        format!(
            "{}: header: missing column(s) Gyr_Z (line 6: '{}')",
            p.display(),
            t.lines().nth(5).unwrap().replace("\tGyr_Z", "\tGyr_W")
        )
    );
    // FreeAcc only: named as the wrong quantity
    let (_, e) = error_of("a.txt", &t.replace("\tAcc_", "\tAccel_"), &d);
    assert!(
        e.contains("missing column(s) Acc_X, Acc_Y, Acc_Z")
            && e.contains("FreeAcc_* is the acceleration in the earth frame without gravity"),
        "{e}"
    );
    // a tick counter that jumps back (not a wrap): line 14 goes from 200 to 50
    let bad = replace_line(
        &t,
        14,
        &t.lines().nth(13).unwrap().replacen("\t300\t", "\t50\t", 1),
    );
    let (p, e) = error_of("a.txt", &bad, &d);
    assert_eq!(
        e,
        format!(
            "{}: line 14, column 'SampleTimeFine': the counter jumps back from 200 to 50 (not \
             a wrap of the counter, which wraps at 4294967296 or 864000000)",
            p.display()
        )
    );
    // a repeated tick
    let bad = replace_line(
        &t,
        14,
        &t.lines().nth(13).unwrap().replacen("\t300\t", "\t200\t", 1),
    );
    let (_, e) = error_of("a.txt", &bad, &d);
    assert!(
        e.ends_with(
            "line 14, column 'SampleTimeFine': the counter repeats the previous row's value"
        ),
        "{e}"
    );
    // a line with commas among tab-separated lines
    let l9 = t.lines().nth(8).unwrap().replace('\t', ",");
    let (p, e) = error_of("a.txt", &replace_line(&t, 9, &l9), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 9, column 'SampleTimeFine': 1 fields, the header has 14; the fields of \
             this line are separated by ',', the header's by tabs (mixed delimiters)",
            p.display()
        )
    );
    // a row cut short
    let l10: Vec<&str> = t.lines().nth(9).unwrap().split('\t').take(8).collect();
    let (p, e) = error_of("a.txt", &replace_line(&t, 10, &l10.join("\t")), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 10, column 'Gyr_X': 8 fields, the header has 14",
            p.display()
        )
    );
    // an empty cell, a text cell
    let l11 = t.lines().nth(10).unwrap().replacen("0.155602", "", 1);
    let (p, e) = error_of("a.txt", &replace_line(&t, 11, &l11), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 11, column 'Acc_X': empty cell (no sample in this row)",
            p.display()
        )
    );
    let l11 = t.lines().nth(10).unwrap().replacen("0.001571", "n/a", 1);
    let (p, e) = error_of("a.txt", &replace_line(&t, 11, &l11), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 11, column 'Gyr_X': 'n/a' is not a number",
            p.display()
        )
    );
    // a tick count that is not a whole number
    let l7 = t
        .lines()
        .nth(6)
        .unwrap()
        .replacen("4294966896", "4294966896.5", 1);
    let (_, e) = error_of("a.txt", &replace_line(&t, 7, &l7), &d);
    assert!(
        e.ends_with("line 7, column 'SampleTimeFine': '4294966896.5' is not a whole count"),
        "{e}"
    );
}

#[test]
fn xsens_style_plain_export_needs_the_rate_and_reads_as_its_plain_csv() {
    let e = read_csv(&sample("xsens-plain.csv"), &CsvOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no time column") && e.contains("--rate HZ"),
        "{e}"
    );
    let x = read_csv(&sample("xsens-plain.csv"), &with_rate(100.0)).unwrap();
    let plain = read_csv(&sample("xsens-plain.plain.csv"), &CsvOptions::default()).unwrap();
    assert_same(&x, &plain);
    // malformed: a missing column, mixed delimiters
    let t = text("xsens-plain.csv");
    let (p, e) = error_of("x.csv", &t.replace(",GyrZ", ",MagZ"), &with_rate(100.0));
    assert_eq!(
        e,
        format!(
            "{}: header: missing column(s) gz (line 1: 'AccX,AccY,AccZ,GyrX,GyrY,MagZ'); \
             expected t, ax, ay, az, gx, gy, gz and optional px, py, pz",
            p.display()
        )
    );
    let l3 = t.lines().nth(2).unwrap().replace(',', ";");
    let (p, e) = error_of("x.csv", &replace_line(&t, 3, &l3), &with_rate(100.0));
    assert_eq!(
        e,
        format!("{}: line 3: 1 columns, the header has 6", p.display())
    );
}

#[test]
fn microstrain_sensorconnect_csv_reads_as_its_plain_csv() {
    let m = read_csv(
        &sample("microstrain-sensorconnect.csv"),
        &CsvOptions::default(),
    )
    .unwrap();
    let plain = read_csv(
        &sample("microstrain-sensorconnect.plain.csv"),
        &CsvOptions::default(),
    )
    .unwrap();
    assert_same(&m, &plain);
    // scaledAccel in g
    assert!((m.accel()[3].z - 1.000046 * 9.80665).abs() < 1e-12);
    // without the Time column: the GPS time of week (its own origin), same samples
    let t = text("microstrain-sensorconnect.csv");
    let no_time: String = t
        .lines()
        .map(|l| l.split_once(',').map_or(l, |(_, rest)| rest))
        .collect::<Vec<_>>()
        .join("\n");
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "tow.csv", &no_time);
    let tow = read_csv(&p, &CsvOptions::default()).unwrap();
    assert_eq!(tow.t()[0], 214937.985);
    assert_eq!(tow.accel(), m.accel());
    assert!((tow.rate_hz() - 200.0).abs() < 1e-3);
    // a week rollover: the time of week starts again, the week number counts on
    let rollover = no_time
        .replace("214938.0", "0.0")
        .replace("214937.985,2305", "604799.985,2304")
        .replace("214937.990,2305", "604799.990,2304")
        .replace("214937.995,2305", "604799.995,2304");
    let p = write(&dir, "week.csv", &rollover);
    let w = read_csv(&p, &CsvOptions::default()).unwrap();
    assert!((w.t()[3] - w.t()[2] - 0.005).abs() < 1e-6, "{:?}", w.t());
}

#[test]
fn microstrain_malformed_files_name_file_line_and_column() {
    let t = text("microstrain-sensorconnect.csv");
    let d = CsvOptions::default();
    let (p, e) = error_of("m.csv", &t.replace(",scaledGyroZ", ",scaledMagZ"), &d);
    assert!(
        e.starts_with(&format!(
            "{}: header: missing column(s) scaledGyroZ (line 2: 'Time,",
            p.display()
        )),
        "{e}"
    );
    let l5 = t.lines().nth(4).unwrap().replace(',', ";");
    let (p, e) = error_of("m.csv", &replace_line(&t, 5, &l5), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 5, column 'gpsCorrelTimestampTow': 1 fields, the header has 13; the \
             fields of this line are separated by ';', the header's by ',' (mixed delimiters)",
            p.display()
        )
    );
    let l6 = t
        .lines()
        .nth(5)
        .unwrap()
        .replacen("2024-03-12 10:42:00.000", "12/03/2024", 1);
    let (p, e) = error_of("m.csv", &replace_line(&t, 6, &l6), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 6, column 'Time': '12/03/2024' is not a date-time YYYY-MM-DD hh:mm:ss[.f]",
            p.display()
        )
    );
    // time going back
    let l6 = t
        .lines()
        .nth(5)
        .unwrap()
        .replacen("10:42:00.000", "10:41:59.000", 1);
    let (_, e) = error_of("m.csv", &replace_line(&t, 6, &l6), &d);
    assert!(
        e.contains("line 6, column 'Time': time 59 s is not after the previous row's 59.995 s"),
        "{e}"
    );
}

#[test]
fn gaitmap_files_read_as_their_plain_csv_in_deg_per_s() {
    let plain = read_csv(
        &sample("gaitmap-two-sensors.left.plain.csv"),
        &CsvOptions::default(),
    )
    .unwrap();
    let left = read_csv(&sample("gaitmap-two-sensors.csv"), &sensor("left_sensor")).unwrap();
    assert_same(&left, &plain);
    let right = read_csv(&sample("gaitmap-two-sensors.csv"), &sensor("right_sensor")).unwrap();
    assert_eq!(right.accel()[0].y, -2.3986);
    assert_eq!(
        right.gyro()[0].x,
        -0.3230f64 * (std::f64::consts::PI / 180.0)
    );
    // one sensor, time in samples: --convention gaitmap and the rate
    let one = CsvOptions {
        convention: Convention::Gaitmap,
        rate_hz: Some(200.0),
        ..Default::default()
    };
    let l = read_csv(&sample("gaitmap-one-sensor.csv"), &one).unwrap();
    assert_same(&l, &plain);
    // the units may still be overridden
    let si = CsvOptions {
        gyro_unit: Some(GyroUnit::RadPerSecond),
        accel_unit: Some(AccelUnit::MetersPerSecond2),
        ..one.clone()
    };
    assert_eq!(
        read_csv(&sample("gaitmap-one-sensor.csv"), &si)
            .unwrap()
            .gyro()[0]
            .x,
        -0.1124
    );
}

#[test]
fn gaitmap_malformed_files_and_missing_choices_are_named() {
    let t = text("gaitmap-two-sensors.csv");
    let d = CsvOptions::default();
    let p = sample("gaitmap-two-sensors.csv");
    let e = read_csv(&p, &d).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: header: 2 sensors in the file (line 1: left_sensor, right_sensor): choose one \
             with --sensor NAME",
            p.display()
        )
    );
    let e = read_csv(&p, &sensor("middle")).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: option --sensor: no sensor 'middle' in the file (line 1: left_sensor, \
             right_sensor)",
            p.display()
        )
    );
    // the left sensor's gyr_z missing
    let bad = t.replacen(",gyr_z,", ",mag_z,", 1);
    let (p, e) = error_of("g.csv", &bad, &sensor("left_sensor"));
    assert!(
        e.starts_with(&format!(
            "{}: header: missing column(s) gyr_z of sensor 'left_sensor' (line 2: 'axis,",
            p.display()
        )),
        "{e}"
    );
    // the body frame is not right-handed
    let body = t
        .replace("acc_x", "acc_pa")
        .replace("acc_y", "acc_ml")
        .replace("acc_z", "acc_si");
    let (_, e) = error_of("g.csv", &body, &sensor("left_sensor"));
    assert!(
        e.contains(
            "column 'acc_pa' (line 2) is in gaitmap's foot body frame, which is not right-handed"
        ),
        "{e}"
    );
    // mixed delimiters
    let l6 = t.lines().nth(5).unwrap().replace(',', "\t");
    let (p, e) = error_of("g.csv", &replace_line(&t, 6, &l6), &sensor("left_sensor"));
    assert_eq!(
        e,
        format!(
            "{}: line 6, column 'acc_x': 1 fields, the header has 13; the fields of this line \
             are separated by tabs, the header's by ',' (mixed delimiters)",
            p.display()
        )
    );
    // one sensor without a rate: gaitmap counts samples
    let gm = CsvOptions {
        convention: Convention::Gaitmap,
        ..Default::default()
    };
    let p = sample("gaitmap-one-sensor.csv");
    let e = read_csv(&p, &gm).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: header: gaitmap counts time in samples (no time column in s): give the \
             sample rate with --rate HZ",
            p.display()
        )
    );
}

#[test]
fn the_streamed_reader_leaves_vendor_exports_to_the_whole_file_reader() {
    for name in [
        "xsens-mtmanager.txt",
        "microstrain-sensorconnect.csv",
        "gaitmap-two-sensors.csv",
    ] {
        let p = sample(name);
        match CsvStream::open(&p, &CsvOptions::default()) {
            Err(ReadError::VendorLayout { layout, .. }) => {
                assert_eq!(
                    layout,
                    layout_of(&p, &CsvOptions::default()).unwrap().name()
                )
            }
            Err(e) => panic!("{name}: {e}"),
            Ok(_) => panic!("{name}: streamed"),
        }
    }
    assert!(CsvStream::open(&sample("xsens-plain.plain.csv"), &CsvOptions::default()).is_ok());
}

#[test]
fn mangled_vendor_files_are_errors_never_panics() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let pieces: [&[u8]; 12] = [
        b"\t",
        b",",
        b";",
        b"\n",
        b"\r",
        b"//",
        b"-",
        b".",
        b"",
        b"99999999999999999999",
        b"4294967295",
        b"left_sensor",
    ];
    for name in [
        "xsens-mtmanager.txt",
        "microstrain-sensorconnect.csv",
        "gaitmap-two-sensors.csv",
        "gaitmap-one-sensor.csv",
    ] {
        let base = std::fs::read(sample(name)).unwrap();
        for _ in 0..400 {
            let mut b = base.clone();
            for _ in 0..rng.gen_range(1..4) {
                let at = rng.gen_range(0..b.len());
                let end = (at + rng.gen_range(0..6)).min(b.len());
                let piece = pieces[rng.gen_range(0..pieces.len())];
                b.splice(at..end, piece.iter().copied());
            }
            if rng.gen_bool(0.1) {
                b.truncate(rng.gen_range(0..b.len()));
            }
            for opts in [
                CsvOptions::default(),
                sensor("left_sensor"),
                with_rate(100.0),
            ] {
                // Ok or a named error; a panic fails the test
                if let Err(e) = footmark_io::parse_csv_bytes(Path::new(name), b.clone(), &opts) {
                    assert!(e.to_string().starts_with(name), "{e}");
                }
            }
        }
    }
}

#[test]
fn xsens_dot_exports_count_sample_time_fine_in_microseconds() {
    // Xsens DOT: PacketCounter, SampleTimeFine in µs (60 Hz: 16667 ticks), wrapping at
    // 2^32 in the middle
    let mut s = String::from("PacketCounter,SampleTimeFine,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n");
    let start = (1u64 << 32) - 3 * 16_667;
    let totals: Vec<u64> = (0..10).map(|k| start + k * 16_667).collect();
    for (k, total) in totals.iter().enumerate() {
        s.push_str(&format!(
            "{k},{},0.1,0.2,9.8,0.01,0.02,0.03\n",
            total % (1 << 32)
        ));
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("dot.csv", s.clone()),
        ("dot-rate.csv", format!("// Update Rate: 60.0Hz\n{s}")),
    ] {
        let p = write(&dir, name, &text);
        let l = read_csv(&p, &CsvOptions::default()).unwrap();
        assert!((l.rate_hz() - 60.0).abs() < 0.01, "{name}: {}", l.rate_hz());
        for (t, total) in l.t().iter().zip(&totals) {
            assert_eq!(*t, *total as f64 / 1e6);
        }
    }
    // --time-unit us says so explicitly, the same times
    let p = write(&dir, "dot.csv", &s);
    let us = CsvOptions {
        time_unit: Some(footmark_io::TimeUnit::Microseconds),
        ..Default::default()
    };
    assert_eq!(
        read_csv(&p, &us).unwrap().t(),
        read_csv(&p, &CsvOptions::default()).unwrap().t()
    );
}

/// The warnings of reading the file at `p` (not strict), as messages.
fn findings_of(p: &Path) -> Vec<(footmark_core::imu::FindingKind, Option<usize>, String)> {
    let (_, f) = footmark_io::read_imu_checked(p, &CsvOptions::default(), false).unwrap();
    f.into_iter()
        .map(|f| (f.kind, f.sample, f.message))
        .collect()
}

#[test]
fn microstrain_estimation_filter_channels_read_as_their_plain_csv_without_invalid_rows() {
    use footmark_core::imu::FindingKind;
    let p = sample("microstrain-estfilter.csv");
    assert_eq!(
        layout_of(&p, &CsvOptions::default()).unwrap(),
        Layout::Microstrain
    );
    let m = read_csv(&p, &CsvOptions::default()).unwrap();
    let plain = read_csv(
        &sample("microstrain-estfilter.plain.csv"),
        &CsvOptions::default(),
    )
    .unwrap();
    // estCompensatedAccel in m/s^2, estAngularRate in rad/s; lines 9-10 (':valid' 0)
    // are left out: 12 rows, 10 samples
    assert_same(&m, &plain);
    assert_eq!(m.len(), 10);
    assert_eq!(m.accel()[0].z, 9.8046);
    // 250 Hz kept; the two rows left out are one gap of 3 periods before sample 6
    assert!((m.rate_hz() - 250.0).abs() < 1e-6, "{}", m.rate_hz());
    let gaps = m.gaps();
    assert_eq!(gaps.len(), 1);
    assert_eq!(gaps[0].index, 6);
    assert!((gaps[0].duration_s - 0.012).abs() < 1e-9);
    assert_eq!(
        findings_of(&p),
        vec![(
            FindingKind::Gap,
            Some(6),
            "2 row(s) flagged invalid by the estimation filter (':valid' 0; line(s) 9-10) \
             are left out, never integrated: 1 gap(s) in the samples"
                .to_string()
        )]
    );
    // a gap: an error under --strict, naming the file and the sample
    let e = footmark_io::read_imu_checked(&p, &CsvOptions::default(), true)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "{}: sample 6: 2 row(s) flagged invalid by the estimation filter (':valid' 0; \
             line(s) 9-10) are left out, never integrated: 1 gap(s) in the samples (a \
             warning, an error under --strict)",
            p.display()
        )
    );
}

#[test]
fn microstrain_with_scaled_and_filter_channels_reads_the_scaled_ones_and_says_so() {
    use footmark_core::imu::FindingKind;
    let t = text("microstrain-estfilter.csv");
    let both: String = t
        .lines()
        .enumerate()
        .map(|(i, l)| match i {
            0 => l.to_string(),
            1 => format!(
                "{l},scaledAccelX,scaledAccelY,scaledAccelZ,scaledGyroX,scaledGyroY,scaledGyroZ"
            ),
            _ => format!("{l},0.5,0.25,1,0.125,0.0625,0.03125"),
        })
        .collect::<Vec<_>>()
        .join("\n");
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "both.csv", &both);
    let (log, f) = footmark_io::read_imu_checked(&p, &CsvOptions::default(), true).unwrap();
    // the scaled channels (g, rad/s): every row, the filter's validity flags not consulted
    assert_eq!(log.len(), 12);
    assert_eq!(log.accel()[7].x, 0.5 * 9.80665);
    assert_eq!(log.gyro()[7].z, 0.03125);
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(f[0].kind, FindingKind::Source);
    assert_eq!(
        f[0].message,
        "the file holds the scaled (raw) channels and the estimation filter's \
         (estCompensatedAccel, estAngularRate): the scaled channels are read"
    );
}

#[test]
fn microstrain_filter_files_without_specific_force_or_with_bad_flags_are_named_errors() {
    let t = text("microstrain-estfilter.csv");
    let d = CsvOptions::default();
    // estLinearAccel alone: gravity removed, not the specific force
    let lin = t.replace(":estCompensatedAccel", ":estOtherAccel");
    let (p, e) = error_of("m.csv", &lin, &d);
    assert!(
        e.starts_with(&format!(
            "{}: header: missing column(s) estCompensatedAccelX, estCompensatedAccelY, \
             estCompensatedAccelZ (line 2: 'Time,",
            p.display()
        )),
        "{e}"
    );
    assert!(
        e.ends_with(
            "'); estLinearAccel* is the acceleration with gravity removed, not the \
             specific force the filter needs: export estCompensatedAccelX..Z (or the \
             scaled channels scaledAccelX..Z, scaledGyroX..Z)"
        ),
        "{e}"
    );
    // a validity flag that is not a number
    let l4 = t.lines().nth(3).unwrap().replacen(",1,", ",yes,", 1);
    let (p, e) = error_of("m.csv", &replace_line(&t, 4, &l4), &d);
    assert_eq!(
        e,
        format!(
            "{}: line 4, column 'inertial-6253.76535:estCompensatedAccelX:valid': 'yes' is \
             not a validity flag (0 or 1)",
            p.display()
        )
    );
    // every row invalid: no samples
    let none = t.replace(",1,", ",0,").replace(",1,", ",0,");
    let (p, e) = error_of("m.csv", &none, &d);
    assert_eq!(
        e,
        format!(
            "{}: line 3: every data row (12) is flagged invalid by the estimation filter \
             (':valid' 0): no samples to read",
            p.display()
        )
    );
}
