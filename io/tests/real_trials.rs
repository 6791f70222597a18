#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! The 44 real pyshoe-vicon trials load, at 200 +- 1 Hz, with ground truth.

use footmark_io::read_pyshoe_mat;
use footmark_testdata::pyshoe_vicon_trials;

#[test]
fn all_44_trials_load_at_200_hz() {
    let trials = pyshoe_vicon_trials().expect("shared data");
    assert_eq!(trials.len(), 44);
    for p in &trials {
        let t = read_pyshoe_mat(p).unwrap_or_else(|e| panic!("{e}"));
        let r = t.log.rate_hz();
        assert!((r - 200.0).abs() <= 1.0, "{}: {r} Hz", p.display());
        assert!(t.log.truth().is_some());
        assert_eq!(t.zv["zv_shoe_opt"].len(), t.log.len());
        assert!(t.gammas.contains_key("G_shoe_opt"));
    }
}
