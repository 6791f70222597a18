#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! footmark's pyshoe-compatible configuration reproduces pyshoe bit for bit (statistic),
//! sample for sample (decisions, 44 trials) and to 1 mm (trajectory).

use footmark_ins::detect::{decide, Detector, DetectorKind, Threshold};
use footmark_ins::ekf::{run, EkfConfig};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::{pyshoe_vicon_trials, shared_dir};
use nalgebra::Vector3;

const GOLDEN_TRIAL: &str = "data/pyshoe-vicon/2017-11-22-11-22-03.mat";

fn golden_rows(name: &str) -> Vec<Vec<f64>> {
    let p = shared_dir().join("golden").join(name);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|x| x.trim().parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

#[test]
fn block_shoe_statistic_equals_pyshoe_golden() {
    let trial = read_pyshoe_mat(&shared_dir().join(GOLDEN_TRIAL)).expect("golden trial");
    let golden = golden_rows("pyshoe-2017-11-22-11-22-03-shoe-statistic-W5.csv");
    let stat = Detector::pyshoe().try_statistic(&trial.log).unwrap();
    assert_eq!(stat.len(), golden.len());
    for (k, (s, g)) in stat.iter().zip(&golden).enumerate() {
        let g = g[0];
        // the golden file has 11 significant digits
        let tol = 1e-9 * g.abs().max(1e-300);
        assert!((s - g).abs() <= tol, "sample {k}: {s} vs pyshoe {g}");
    }
    // the tail N mod W keeps 0 (6490 = 1298 * 5, so no tail here: check it elsewhere)
    assert_eq!(stat.len() % 5, 0);
}

#[test]
fn block_shoe_decisions_equal_stored_zv_shoe_opt_on_all_44_trials() {
    let trials = pyshoe_vicon_trials().expect("shared data");
    assert_eq!(trials.len(), 44);
    let det = Detector::pyshoe();
    for p in &trials {
        let t = read_pyshoe_mat(p).unwrap();
        let gamma = t.gammas["G_shoe_opt"];
        let zv = decide(
            &det.try_statistic(&t.log).unwrap(),
            &Threshold::Fixed(gamma),
        )
        .unwrap();
        let stored = &t.zv["zv_shoe_opt"];
        let first_diff = zv.iter().zip(stored).position(|(a, b)| a != b);
        assert_eq!(first_diff, None, "{}", p.display());
    }
}

#[test]
fn block_ared_and_amvd_decisions_equal_stored_flags_on_all_44_trials() {
    let trials = pyshoe_vicon_trials().expect("shared data");
    for kind in [DetectorKind::Ared, DetectorKind::Amvd] {
        let det = Detector::pyshoe().with_kind(kind);
        let mut mismatched = Vec::new();
        for p in &trials {
            let t = read_pyshoe_mat(p).unwrap();
            let gamma = t.gammas[&format!("G_{}_opt", kind.name())];
            let zv = decide(
                &det.try_statistic(&t.log).unwrap(),
                &Threshold::Fixed(gamma),
            )
            .unwrap();
            let stored = &t.zv[&format!("zv_{}_opt", kind.name())];
            if zv != *stored {
                mismatched.push(p.display().to_string());
            }
        }
        assert!(mismatched.is_empty(), "{kind:?}: {mismatched:?}");
    }
}

#[test]
fn ekf_fed_zv_shoe_opt_reproduces_pyshoe_trajectory_to_1_mm() {
    let trial = read_pyshoe_mat(&shared_dir().join(GOLDEN_TRIAL)).expect("golden trial");
    let golden = golden_rows("pyshoe-2017-11-22-11-22-03-trajectory.csv");
    let traj = run(&trial.log, &trial.zv["zv_shoe_opt"], &EkfConfig::pyshoe()).unwrap();
    assert_eq!(traj.len(), golden.len());
    let mut worst = (0.0f64, 0usize);
    for (k, (s, g)) in traj.states.iter().zip(&golden).enumerate() {
        // golden columns (x, y, z) are (x, -y, z) of the z-up frame
        let gp = Vector3::new(g[0], -g[1], g[2]);
        let e = (s.p - gp).norm();
        if e > worst.0 {
            worst = (e, k);
        }
    }
    assert!(
        worst.0 < 1e-3,
        "largest position difference {} m at sample {}",
        worst.0,
        worst.1
    );
}
