#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The tuning module on real pyshoe-vicon trials (fails when ../shared is missing).

use footmark_ins::detect::Detector;
use footmark_ins::tune::{read_labels, Confusion, LogGrid, MocapDetector, Motion, Sweep};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::pyshoe_vicon_dir;

#[test]
fn stored_pyshoe_flags_are_one_point_of_the_exact_sweep() {
    let dir = pyshoe_vicon_dir().unwrap_or_else(|e| panic!("{e}"));
    let labels = read_labels(&dir.join("labels.csv")).unwrap();
    assert_eq!(labels.len(), 9);
    assert_eq!(
        labels.values().filter(|m| **m == Motion::Walking).count(),
        4
    );
    for name in ["2017-11-22-11-22-03", "2017-11-27-11-11-24"] {
        let trial = read_pyshoe_mat(&dir.join(format!("{name}.mat"))).unwrap();
        let motion = labels[name];
        let d = footmark_ins::tune::defaults(motion).unwrap();
        let truth = MocapDetector::new(d.speed_threshold_mps)
            .unwrap()
            .truth(&trial.log)
            .unwrap();
        assert!(truth.scored() > trial.log.len() * 9 / 10, "{name}");
        let stat = Detector::pyshoe().statistic(&trial.log).unwrap();
        let sweep = Sweep::new(&stat, &truth.zv, d.beta2).unwrap();
        // pyshoe's stored flags are `statistic < G_shoe_opt` of this very statistic.
        let stored = &trial.zv["zv_shoe_opt"];
        let c = Confusion::count(stored, &truth.zv).unwrap();
        assert_eq!(c, sweep.at(trial.gammas["G_shoe_opt"]).counts, "{name}");
        let best = sweep.optimum();
        assert!(best.f_beta >= c.f_beta(d.beta2).unwrap(), "{name}");
        // The exact optimum is never beaten by the paper's log grid.
        let grid = sweep.grid_optimum(&LogGrid::paper()).unwrap();
        assert!(best.f_beta >= grid.f_beta, "{name}");
        // ...and equals a brute-force check at its own threshold.
        let dec: Vec<bool> = stat.iter().map(|&s| s < best.gamma).collect();
        assert_eq!(Confusion::count(&dec, &truth.zv).unwrap(), best.counts);
    }
}
