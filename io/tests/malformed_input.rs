#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Every reader rejects malformed input with an error naming the file and the place.

use footmark_io::{read_csv, read_imu, read_pyshoe_mat, write_mat, CsvOptions, MatValue};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn csv_err(text: &str) -> String {
    let d = tempfile::tempdir().unwrap();
    let p = write(d.path(), "bad.csv", text);
    let e = read_csv(&p, &CsvOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.csv"), "error does not name the file: {e}");
    e
}

const HDR: &str = "t,ax,ay,az,gx,gy,gz\n";

#[test]
fn csv_wrong_column_count() {
    let e = csv_err(&format!("{HDR}0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0\n"));
    assert!(e.contains("line 3") && e.contains("6 columns"), "{e}");
}

#[test]
fn csv_non_numeric_cell() {
    let e = csv_err(&format!("{HDR}0,0,0,9.8,0,0,0\n0.01,0,abc,9.8,0,0,0\n"));
    assert!(
        e.contains("line 3") && e.contains("'ay'") && e.contains("abc"),
        "{e}"
    );
}

#[test]
fn csv_nan_value() {
    let e = csv_err(&format!("{HDR}0,0,0,9.8,0,0,0\n0.01,0,0,NaN,0,0,0\n"));
    assert!(
        e.contains("line 3") && e.contains("'az'") && e.contains("not finite"),
        "{e}"
    );
}

#[test]
fn csv_infinite_value() {
    let e = csv_err(&format!("{HDR}0,0,0,9.8,0,0,inf\n0.01,0,0,9.8,0,0,0\n"));
    assert!(e.contains("line 2") && e.contains("'gz'"), "{e}");
}

#[test]
fn csv_non_increasing_time() {
    let e = csv_err(&format!(
        "{HDR}0,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,0\n0.01,0,0,9.8,0,0,0\n"
    ));
    assert!(e.contains("line 4") && e.contains("not after"), "{e}");
}

#[test]
fn csv_empty_file() {
    let e = csv_err("");
    assert!(e.contains("empty"), "{e}");
    let e = csv_err(HDR);
    assert!(e.contains("empty"), "{e}");
}

#[test]
fn csv_missing_header_column() {
    let e = csv_err("t,ax,ay,az,gx,gy\n0,0,0,9.8,0,0\n0.1,0,0,9.8,0,0\n");
    assert!(e.contains("missing column") && e.contains("gz"), "{e}");
}

#[test]
fn csv_single_sample() {
    let e = csv_err(&format!("{HDR}0,0,0,9.8,0,0,0\n"));
    assert!(e.contains("at least 2 samples"), "{e}");
}

#[test]
fn csv_no_time_column_names_rate_option() {
    let e = csv_err("acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n0,0,9.8,0,0,0\n");
    assert!(e.contains("--rate HZ"), "{e}");
}

#[test]
fn csv_unknown_unit() {
    let e = csv_err("t,ax [furlong],ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n");
    assert!(e.contains("unknown specific-force unit 'furlong'"), "{e}");
}

fn mat_err(arrays: &[(&str, MatValue)]) -> String {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("bad.mat");
    write_mat(&p, arrays).unwrap();
    let e = read_pyshoe_mat(&p).unwrap_err().to_string();
    assert!(e.contains("bad.mat"), "error does not name the file: {e}");
    e
}

fn imu(n: usize) -> MatValue {
    let mut data = vec![0.0; n * 6];
    for i in 0..n {
        data[2 * n + i] = -9.8;
    }
    MatValue::Double {
        rows: n,
        cols: 6,
        data,
    }
}

fn ts(n: usize) -> MatValue {
    MatValue::Double {
        rows: 1,
        cols: n,
        data: (0..n).map(|i| i as f64 * 0.005).collect(),
    }
}

#[test]
fn mat_round_trip() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("ok.mat");
    let zv = MatValue::Int64 {
        rows: 1,
        cols: 4,
        data: vec![1, 0, 0, 1],
    };
    let gt = MatValue::Double {
        rows: 4,
        cols: 3,
        data: (0..12).map(|i| i as f64).collect(),
    };
    let g = MatValue::Double {
        rows: 1,
        cols: 1,
        data: vec![2.5e6],
    };
    write_mat(
        &p,
        &[
            ("imu", imu(4)),
            ("ts", ts(4)),
            ("gt", gt),
            ("zv_shoe_opt", zv),
            ("G_shoe_opt", g),
        ],
    )
    .unwrap();
    let t = read_pyshoe_mat(&p).unwrap();
    assert_eq!(t.log.len(), 4);
    assert_eq!(t.log.accel()[3].z, -9.8);
    assert_eq!(
        t.log.truth().unwrap()[1],
        nalgebra::Vector3::new(1.0, 5.0, 9.0)
    );
    assert_eq!(t.zv["zv_shoe_opt"], vec![true, false, false, true]);
    assert_eq!(t.gammas["G_shoe_opt"], 2.5e6);
}

#[test]
fn mat_missing_field() {
    let e = mat_err(&[("imu", imu(4))]);
    assert!(e.contains("field 'ts'") && e.contains("missing"), "{e}");
}

#[test]
fn mat_wrong_shape() {
    let e = mat_err(&[
        (
            "imu",
            MatValue::Double {
                rows: 4,
                cols: 5,
                data: vec![0.0; 20],
            },
        ),
        ("ts", ts(4)),
    ]);
    assert!(e.contains("field 'imu'") && e.contains("4 x 5"), "{e}");
    let e = mat_err(&[("imu", imu(4)), ("ts", ts(5))]);
    assert!(e.contains("field 'ts'"), "{e}");
    let gt = MatValue::Double {
        rows: 3,
        cols: 3,
        data: vec![0.0; 9],
    };
    let e = mat_err(&[("imu", imu(4)), ("ts", ts(4)), ("gt", gt)]);
    assert!(e.contains("field 'gt'"), "{e}");
}

#[test]
fn mat_bad_flags() {
    let zv = MatValue::Int64 {
        rows: 1,
        cols: 4,
        data: vec![1, 0, 2, 1],
    };
    let e = mat_err(&[("imu", imu(4)), ("ts", ts(4)), ("zv_shoe_opt", zv)]);
    assert!(e.contains("zv_shoe_opt") && e.contains("element 2"), "{e}");
}

#[test]
fn mat_nan_sample_names_index() {
    let mut data = vec![0.0; 24];
    data[4 * 3 + 2] = f64::NAN;
    let e = mat_err(&[
        (
            "imu",
            MatValue::Double {
                rows: 4,
                cols: 6,
                data,
            },
        ),
        ("ts", ts(4)),
    ]);
    assert!(e.contains("sample 2") && e.contains("gyro"), "{e}");
}

#[test]
fn mat_truncated() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("cut.mat");
    write_mat(&p, &[("imu", imu(50)), ("ts", ts(50))]).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    for cut in [0usize, 60, 200, bytes.len() - 9] {
        std::fs::write(&p, &bytes[..cut]).unwrap();
        let e = read_pyshoe_mat(&p).unwrap_err().to_string();
        assert!(e.contains("cut.mat"), "{e}");
        if cut >= 200 {
            assert!(e.contains("truncated"), "{e}");
        }
    }
}

#[test]
fn missing_file_names_it() {
    let e = read_imu(Path::new("/nonexistent/x.csv"), &CsvOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/x.csv") && e.contains("cannot read"),
        "{e}"
    );
}
