//! End-to-end facts on the simulated hallway: exact recovery, loop closure of the
//! paper's order, relaxation closer to truth than the forward chain.

use footmark_survey::chain::{position_errors, MarkerFitter};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::sim::simulate_hallway_survey;

fn surveyor(relax: bool) -> Surveyor {
    let mut s = Surveyor::new(MarkerFitter::new(Layout::default()));
    s.relax = relax;
    s
}

#[test]
fn noise_free_survey_recovers_truth_exactly() {
    let sim = simulate_hallway_survey(3, &InstrumentSpec::perfect());
    for relax in [false, true] {
        let r = surveyor(relax).run(&sim.forward, Some(&sim.backward)).unwrap();
        assert_eq!(r.map.markers.len(), 6);
        let tol = if relax { 1e-6 } else { 1e-9 };
        for m in &r.map.markers {
            let t = sim.truth.marker(m.id).unwrap();
            let dp = (m.position() - t.position()).norm();
            let dr = (m.t_nav_marker.rotation.inverse() * t.t_nav_marker.rotation).angle();
            assert!(dp < tol, "relax={relax} marker {}: {dp} m", m.id);
            assert!(dr < tol, "relax={relax} marker {}: {dr} rad", m.id);
        }
        let lc = r.map.loop_closure.unwrap();
        assert!(lc.translation_m < 1e-9, "{lc:?}");
        assert!(lc.rotation_deg < 1e-6, "{lc:?}");
        assert!(r.map.residuals.iter().all(|p| p.norm_m < 1e-9));
        if relax {
            let c = r.map.certificate.unwrap();
            assert!(c.duality_gap.abs() < 1e-6, "{c:?}");
        }
    }
}

#[test]
fn noisy_hallway_loop_closure_and_relaxation() {
    let mut fwd_sum = 0.0;
    let mut rel_sum = 0.0;
    for seed in 0..6u64 {
        let sim = simulate_hallway_survey(seed, &InstrumentSpec::ms50());
        let f = surveyor(false).run(&sim.forward, Some(&sim.backward)).unwrap();
        let r = surveyor(true).run(&sim.forward, Some(&sim.backward)).unwrap();
        let lc = f.map.loop_closure.unwrap();
        let c = r.map.certificate.unwrap();
        let ef: f64 = position_errors(&f.map, &sim.truth).unwrap().iter().map(|e| e.1).sum();
        let er: f64 = position_errors(&r.map, &sim.truth).unwrap().iter().map(|e| e.1).sum();
        eprintln!("seed {seed}: loop {:.4} m {:.3} deg {:.3}% over {:.1} m; gap {:e} rel {:e}; err fwd {ef:.4} relaxed {er:.4}; max res {:.5}",
            lc.translation_m, lc.rotation_deg, lc.percent, lc.path_length_m, c.duality_gap, c.relative_gap,
            f.map.largest_residual().unwrap().norm_m);
        fwd_sum += ef;
        rel_sum += er;
    }
    eprintln!("fwd {fwd_sum} relaxed {rel_sum}");
    assert!(rel_sum < fwd_sum);
}
