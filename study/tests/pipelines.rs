//! The study pipelines against their peers (the libraries called directly), closed forms
//! and round trips through the typed result files.

use footmark_classify::{FeatureKind, FeatureSpec, PaperProtocol, WindowConfig};
use footmark_core::format::Format;
use footmark_core::ImuLog;
use footmark_ins::ekf::{EkfConfig, Smoother};
use footmark_ins::eval::{evaluate_trial_with, ZvSource};
use footmark_study::inputs::QuietInputs;
use footmark_study::results::{read_result, ResultFile};
use footmark_study::train::WindowSets;
use footmark_study::vicon::{evaluate, ViconEvalConfig};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

fn vicon_dir() -> PathBuf {
    let d = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    assert!(d.is_dir(), "{} missing (set FOOTMARK_SHARED)", d.display());
    d
}

/// A folder with two of the shared trials (linked) and pyshoe's reference table.
fn two_trials(tmp: &Path) -> Vec<&'static str> {
    let names = ["2017-11-22-11-22-46", "2017-11-22-11-22-03"];
    for n in names {
        let f = format!("{n}.mat");
        std::os::unix::fs::symlink(vicon_dir().join(&f), tmp.join(&f)).unwrap();
    }
    std::os::unix::fs::symlink(
        vicon_dir().join("reference-pyshoe.csv"),
        tmp.join("reference-pyshoe.csv"),
    )
    .unwrap();
    names.to_vec()
}

/// pyshoe's own 2D ARMSE of `name`, read from the reference table independently.
fn pyshoe_armse(name: &str) -> f64 {
    let text = std::fs::read_to_string(vicon_dir().join("reference-pyshoe.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "pyshoe_process_armse2d")
        .unwrap();
    let row = lines.find(|l| l.starts_with(name)).unwrap();
    row.split(',').nth(col).unwrap().parse().unwrap()
}

#[test]
fn vicon_evaluation_equals_the_ins_library_per_trial_and_round_trips_as_a_result_file() {
    let tmp = tempfile::tempdir().unwrap();
    let mut names = two_trials(tmp.path());
    names.sort();
    let c = ViconEvalConfig {
        dir: tmp.path().to_path_buf(),
        spec: footmark_ins::spec::InsSpec {
            detector: footmark_ins::detect::Detector::pyshoe(),
            threshold: footmark_ins::spec::ThresholdSpec::StoredFlags("zv_shoe_opt".into()),
            ..Default::default()
        },
        tuning: None,
    };
    let ekf = EkfConfig::footmark();
    let r = evaluate(&c, &QuietInputs::default()).unwrap();
    assert_eq!(r.format, "footmark-vicon-eval");
    assert_eq!(r.version, 3);
    let got: Vec<&str> = r.trials.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(got, names, "trials sorted by file name");
    for t in &r.trials {
        let trial =
            footmark_io::read_pyshoe_mat(&tmp.path().join(format!("{}.mat", t.name))).unwrap();
        let zv = ZvSource::Stored("zv_shoe_opt".into());
        let e = evaluate_trial_with(&trial, &zv, &ekf, Smoother::None).unwrap();
        assert_eq!(t.armse_2d, e.armse_2d);
        assert_eq!(t.armse_3d, e.armse_3d);
        assert_eq!(t.rmse_2d, e.rmse_2d);
        assert_eq!(t.rmse_3d, e.rmse_3d);
        assert_eq!(t.rmse_2d_umeyama, e.rmse_2d_umeyama);
        assert_eq!(t.pyshoe_armse_2d, Some(pyshoe_armse(&t.name)));
    }
    let mean = |f: fn(&footmark_study::vicon::ViconTrial) -> f64| {
        r.trials.iter().map(f).sum::<f64>() / 2.0
    };
    assert_eq!(r.mean_armse_2d, mean(|t| t.armse_2d));
    assert_eq!(r.mean_rmse_3d, mean(|t| t.rmse_3d));
    // the reference table lists 44 trials, this folder 2: no pyshoe mean
    assert_eq!(r.pyshoe_mean_armse_2d, None);
    assert_eq!(
        r.zero_velocity.label().as_deref(),
        Some("stored zv_shoe_opt")
    );

    let file = tmp.path().join("vicon.json");
    std::fs::write(&file, serde_json::to_vec_pretty(&r).unwrap()).unwrap();
    match read_result(&file).unwrap() {
        Some(ResultFile::ViconEval(back)) => assert_eq!(*back, r),
        other => panic!("read back as {other:?}"),
    }
    // a version-2 file (no stance recall) still reads, as the same result without it; a
    // version-1 file (no tracks either) too
    let mut old = serde_json::to_value(&r).unwrap();
    let o = old.as_object_mut().unwrap();
    o.remove("stance_recall").unwrap();
    o.remove("by_day").unwrap();
    let mut want = r.clone();
    want.stance_recall = None;
    want.by_day.clear();
    for version in [2, 1] {
        old["version"] = version.into();
        for t in old["trials"].as_array_mut().unwrap() {
            let t = t.as_object_mut().unwrap();
            t.remove("stance");
            if version == 1 {
                t.remove("track").unwrap();
            }
        }
        std::fs::write(&file, serde_json::to_vec_pretty(&old).unwrap()).unwrap();
        want.version = version;
        for t in &mut want.trials {
            t.stance = None;
            if version == 1 {
                t.track = None;
            }
        }
        match read_result(&file).unwrap() {
            Some(ResultFile::ViconEval(back)) => assert_eq!(*back, want),
            other => panic!("read back as {other:?}"),
        }
    }
}

/// The stance recall of the stored oracle flags (zv_shoe_opt) on three shared trials,
/// against counts made independently by `scripts/stance_recall.py` (scipy reads the .mat
/// files, numpy finds the capture holds, differentiates the positions and counts with the
/// definition of `footmark_ins::tune::recall`; it agrees with `vicon-eval --zv stored
/// --json` on all 44 trials): 2017-11-22-11-22-03 has 23 truth stances, none missed, 12
/// split, no false stance; 2017-11-22-11-28-39 30, 8 missed (the oracle's flags skip
/// them), 6 split, none false; 2017-11-27-11-12-44 20, 4 missed, 1 split, 1 false.
#[test]
fn stance_recall_of_the_stored_flags_matches_an_independent_count() {
    let tmp = tempfile::tempdir().unwrap();
    let names = [
        "2017-11-22-11-22-03",
        "2017-11-22-11-28-39",
        "2017-11-27-11-12-44",
    ];
    for n in names {
        let f = format!("{n}.mat");
        std::os::unix::fs::symlink(vicon_dir().join(&f), tmp.path().join(&f)).unwrap();
    }
    let c = ViconEvalConfig {
        dir: tmp.path().to_path_buf(),
        spec: footmark_ins::spec::InsSpec {
            threshold: footmark_ins::spec::ThresholdSpec::StoredFlags("zv_shoe_opt".into()),
            ..Default::default()
        },
        tuning: None,
    };
    let r = evaluate(&c, &QuietInputs::default()).unwrap();
    let counts: Vec<(&str, [usize; 4])> = (r.trials.iter())
        .map(|t| {
            let s = t.stance.as_ref().unwrap();
            (
                t.name.as_str(),
                [s.stances, s.missed, s.split, s.false_stances],
            )
        })
        .collect();
    assert_eq!(
        counts,
        vec![
            (names[0], [23, 0, 12, 0]),
            (names[1], [30, 8, 6, 0]),
            (names[2], [20, 4, 1, 1]),
        ]
    );
    let total = r.stance_recall.clone().unwrap();
    assert_eq!(
        (
            total.total.stances,
            total.total.missed,
            total.total.split,
            total.total.false_stances
        ),
        (73, 12, 19, 1)
    );
    assert_eq!(total.trials_with_missed, 2);
    assert_eq!(total.options.hold_s, Some(0.05));
    let missed_at = &r.trials[1].stance.as_ref().unwrap().missed_at_s;
    assert_eq!(missed_at.len(), 8);
    assert!(missed_at.windows(2).all(|w| w[0] < w[1]), "{missed_at:?}");
    // per day: 2017-11-22 (two trials) and 2017-11-27 (one)
    let days: Vec<(&str, usize, usize, usize)> = (r.by_day.iter())
        .map(|d| {
            (
                d.day.as_str(),
                d.trials,
                d.stance.missed,
                d.trials_with_missed,
            )
        })
        .collect();
    assert_eq!(days, vec![("2017-11-22", 2, 8, 1), ("2017-11-27", 1, 4, 1)]);
    let d0 = &r.by_day[0];
    assert_eq!(
        d0.mean_armse_2d,
        (r.trials[0].armse_2d + r.trials[1].armse_2d) / 2.0
    );
    assert_eq!(r.by_day[1].mean_armse_3d, r.trials[2].armse_3d);
    let table = r.table_text();
    let lines: Vec<&str> = table.lines().collect();
    assert!(
        lines[0].ends_with("stances missed  split  false"),
        "{table}"
    );
    assert!(lines[4].starts_with("mean "), "{table}");
    assert!(
        lines[4].ends_with("      73     12     19      1"),
        "{table}"
    );
    assert!(lines[5].starts_with("2017-11-22 (2) "), "{table}");
    assert!(
        lines[5].ends_with("      53      8     18      0"),
        "{table}"
    );
    assert!(
        lines[6].ends_with("      20      4      1      1"),
        "{table}"
    );
}

/// An error and its sources, `outer: inner: ...`, as the command line prints it.
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut next = e.source();
    while let Some(s) = next {
        text = format!("{text}: {s}");
        next = s.source();
    }
    text
}

#[test]
fn result_files_are_told_apart_by_format_and_version_only() {
    let tmp = tempfile::tempdir().unwrap();
    let f = tmp.path().join("x.json");
    // fields of a vicon-eval result but no format: not a result
    std::fs::write(&f, r#"{"trials": [{"name": "a", "armse_2d": 1.0}]}"#).unwrap();
    assert_eq!(read_result(&f).unwrap(), None);
    std::fs::write(&f, r#"{"format": "somebody-else", "version": 1}"#).unwrap();
    assert_eq!(read_result(&f).unwrap(), None);
    std::fs::write(&f, r#"{"format": "footmark-tune", "version": 2}"#).unwrap();
    let e = chain(&read_result(&f).unwrap_err());
    assert_eq!(
        e,
        format!(
            "{}: `version`: footmark-tune version 2 is not supported (this footmark reads version 1)",
            f.display()
        )
    );
    std::fs::write(
        &f,
        "{\"format\": \"footmark-tune\", \"version\": 1,\n\"files\": \"two\"}",
    )
    .unwrap();
    let e = chain(&read_result(&f).unwrap_err());
    assert!(
        e.starts_with(&format!(
            "{}: not a valid footmark-tune file: invalid type: string \"two\", expected usize at line 2",
            f.display()
        )),
        "{e}"
    );
    assert_eq!(footmark_study::tune::TuneResult::FORMAT, "footmark-tune");
}

/// A tune result as JSON with `motion`, naming `curves`.
fn tune_json(motion: &str, curves: &str, beta2: f64) -> String {
    format!(
        r#"{{"format": "footmark-tune", "version": 1, "motion": "{motion}", "files": 3,
            "detector": null, "speed_threshold_mps": 0.1, "smoothing": "none", "beta2": {beta2},
            "search": "exact", "scored": 2, "stationary": 1, "gamma": 100.0, "f_beta": 0.5,
            "precision": 0.9, "recall": 0.1, "per_file": [], "table": null,
            "curves": "{curves}"}}"#
    )
}

#[test]
fn collect_takes_a_curve_motion_from_its_tune_result_not_from_the_file_name() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let csv = "gamma,precision,recall,f_beta\n100,0.9,0.1,0.5\n200,0.8,0.3,0.6\n";
    // named "walk" but tuned as run; and a loose curve named "run" that nothing names
    std::fs::write(d.join("curves-walk.csv"), csv).unwrap();
    std::fs::write(d.join("loose-run.csv"), csv).unwrap();
    std::fs::write(
        d.join("tune.json"),
        tune_json("run", "curves-walk.csv", 0.4),
    )
    .unwrap();
    let c = footmark_study::collect::collect(d).unwrap();
    assert_eq!(c.input.sweeps.len(), 1);
    let s = &c.input.sweeps[0];
    assert_eq!(s.motion, footmark_reports::Motion::Running);
    assert_eq!(s.beta2, 0.4);
    assert_eq!(s.subject, "tune (3 trials)");
    assert_eq!(s.gamma, vec![100.0, 200.0]);
    assert!(
        c.walk_tune.is_none(),
        "a run tune is not Fig. 5a's walking tune"
    );
}

/// A log of `n` samples at 100 Hz whose specific force x is the sample index.
fn ramp_log(n: usize) -> ImuLog {
    let t = (0..n).map(|i| i as f64 * 0.01).collect();
    let a = (0..n).map(|i| Vector3::new(i as f64, 0.0, 9.81)).collect();
    let g = vec![Vector3::zeros(); n];
    ImuLog::new(t, a, g, None).unwrap()
}

#[test]
fn paper_protocol_windows_fall_in_the_halves_of_the_cropped_trial() {
    let spec = FeatureSpec {
        kind: FeatureKind::Paper,
        window: WindowConfig::paper(100.0).unwrap(),
    };
    let k = spec.window.k;
    assert_eq!(k, 100, "1 s at 100 Hz");
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 20,
    };
    let mut w = WindowSets::new(spec);
    w.add(&ramp_log(5000), 1, &p, "a").unwrap();
    w.add(&ramp_log(4000), 0, &p, "b").unwrap();
    assert_eq!(w.train.rows(), 40);
    assert_eq!(w.test.rows(), 40);
    assert_eq!(w.train_y, [vec![1; 20], vec![0; 20]].concat());
    assert_eq!(w.train_trial, [vec![0; 20], vec![1; 20]].concat());
    assert_eq!(w.test_y, [vec![1; 20], vec![0; 20]].concat());
    // the paper features start with a_x of the window's first sample = its start index:
    // trial a keeps [1000, 4000): training starts in [1000, 2500 - K], test in [2500, 4000 - K]
    let first = |m: &footmark_classify::FeatureMatrix, r: usize| m.row(r)[0];
    for r in 0..20 {
        let s = first(&w.train, r);
        assert!((1000.0..=2400.0).contains(&s), "train start {s}");
        let s = first(&w.test, r);
        assert!((2500.0..=3900.0).contains(&s), "test start {s}");
    }
}

#[test]
fn collect_reads_table_one_files_by_their_format() {
    let tmp = tempfile::tempdir().unwrap();
    let t = footmark_ins::tune::GammaTable::paper();
    t.write(&tmp.path().join("t1.json")).unwrap();
    let c = footmark_study::collect::collect(tmp.path()).unwrap();
    assert_eq!(c.input.table1.len(), 5);
    for (got, want) in c.input.table1.iter().zip(&t.subjects) {
        assert_eq!(got.subject, want.subject);
        assert_eq!(got.walk, want.walk);
        assert_eq!(got.run, want.run);
    }
}
