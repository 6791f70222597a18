#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The INS on the 44 real vicon trials, scored as pyshoe scores them: pyshoe's
//! configuration matches pyshoe's own reference error (`pyshoe_process_armse2d/3d` of
//! reference-pyshoe.csv: pyshoe's pipeline as it is, 0.0558 / 0.1299 m), footmark's beats it.

use footmark_ins::ekf::EkfConfig;
use footmark_ins::eval::{evaluate_trial, score, TrialErrors, ZvSource};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_dir, pyshoe_vicon_trials, shared_dir};
use nalgebra::Vector3;

fn per_trial(cfg: &EkfConfig) -> Vec<TrialErrors> {
    let trials = pyshoe_vicon_trials().expect("shared data");
    assert_eq!(trials.len(), 44);
    let z = ZvSource::Stored("zv_shoe_opt".into());
    trials
        .iter()
        .map(|p| evaluate_trial(&read_pyshoe_mat(p).unwrap(), &z, cfg).unwrap())
        .collect()
}

fn mean(v: &[TrialErrors], f: fn(&TrialErrors) -> f64) -> f64 {
    v.iter().map(f).sum::<f64>() / v.len() as f64
}

/// Mean of column `col` of reference-pyshoe.csv.
fn reference_mean(col: &str) -> f64 {
    let p = pyshoe_vicon_dir().unwrap().join("reference-pyshoe.csv");
    let text = std::fs::read_to_string(p).unwrap();
    let mut l = text.lines();
    let h: Vec<&str> = l.next().unwrap().split(',').collect();
    let c = h.iter().position(|x| *x == col).unwrap();
    let v: Vec<f64> = l
        .map(|r| r.split(',').nth(c).unwrap().parse().unwrap())
        .collect();
    assert_eq!(v.len(), 44);
    v.iter().sum::<f64>() / 44.0
}

#[test]
fn pyshoe_config_is_no_worse_than_pyshoe_and_footmark_beats_it() {
    let reference = reference_mean("pyshoe_process_armse2d");
    let reference_3d = reference_mean("pyshoe_process_armse3d");
    assert!((reference - 0.0558).abs() < 5e-5, "{reference}");
    assert!((reference_3d - 0.1299).abs() < 5e-5, "{reference_3d}");
    let py = per_trial(&EkfConfig::pyshoe());
    let fm = per_trial(&EkfConfig::footmark());
    let (py2, fm2) = (mean(&py, |e| e.armse_2d), mean(&fm, |e| e.armse_2d));
    let py3 = mean(&py, |e| e.armse_3d);
    // pyshoe rounds each trial's error to 3 decimals: the means agree within 0.5 mm.
    assert!(
        (py2 - reference).abs() < 5e-4,
        "pyshoe config {py2} vs reference {reference}"
    );
    assert!(
        (py3 - reference_3d).abs() < 5e-4,
        "pyshoe config 3D {py3} vs reference {reference_3d}"
    );
    assert!(fm2 < py2, "footmark {fm2} not below pyshoe config {py2}");
    assert!(
        fm2 < reference,
        "footmark {fm2} not below pyshoe {reference}"
    );
    // the usual RMSE is larger than ARMSE (RMSE >= mean error >= ARMSE in 2D)
    for e in &py {
        assert!(e.rmse_2d >= e.armse_2d && e.rmse_3d >= e.armse_3d);
    }
}

#[test]
fn pyshoe_golden_trajectory_scores_like_footmarks_pyshoe_reproduction() {
    let t =
        read_pyshoe_mat(&shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat")).unwrap();
    let text = std::fs::read_to_string(
        shared_dir().join("golden/pyshoe-2017-11-22-11-22-03-trajectory.csv"),
    )
    .unwrap();
    let golden: Vec<Vector3<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            Vector3::new(f[0], -f[1], f[2]) // golden (x, -y, z) of the z-up frame
        })
        .collect();
    let g = score(&golden, t.log.truth().unwrap()).unwrap();
    let ours = evaluate_trial(
        &t,
        &ZvSource::Stored("zv_shoe_opt".into()),
        &EkfConfig::pyshoe(),
    )
    .unwrap();
    assert!(
        (g.armse_2d - ours.armse_2d).abs() < 1e-4,
        "{g:?} vs {ours:?}"
    );
    assert!(
        (g.armse_3d - ours.armse_3d).abs() < 1e-4,
        "{g:?} vs {ours:?}"
    );
}
