//! End-to-end facts on the simulated hallway: exact recovery, loop closure of the
//! paper's order, relaxation closer to truth than the forward chain.

use footmark_survey::chain::{position_errors, MarkerFitter};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::sim::simulate_hallway_survey;
use footmark_survey::uncertainty::{Ellipse, MonteCarlo};

fn surveyor(relax: bool) -> Surveyor {
    let mut s = Surveyor::new(MarkerFitter::new(Layout::default()));
    s.relax = relax;
    s
}

#[test]
fn noise_free_survey_recovers_truth_exactly() {
    let sim = simulate_hallway_survey(3, &InstrumentSpec::perfect());
    for relax in [false, true] {
        let r = surveyor(relax)
            .run(&sim.forward, Some(&sim.backward))
            .unwrap();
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
fn noisy_hallway_loop_closure_is_of_the_papers_order_and_relaxation_helps() {
    // The paper: 0.31 m over 130.6 m (0.24 %) with a Leica MS50.
    let mut fwd_sum = 0.0;
    let mut rel_sum = 0.0;
    let mut lc_sum = 0.0;
    let seeds = 0..8u64;
    let n = seeds.clone().count() as f64;
    for seed in seeds {
        let sim = simulate_hallway_survey(seed, &InstrumentSpec::ms50());
        let f = surveyor(false)
            .run(&sim.forward, Some(&sim.backward))
            .unwrap();
        let r = surveyor(true)
            .run(&sim.forward, Some(&sim.backward))
            .unwrap();
        let lc = f.map.loop_closure.unwrap();
        assert_eq!(r.map.loop_closure, Some(lc));
        assert!(
            lc.translation_m > 0.02 && lc.translation_m < 1.5,
            "seed {seed}: {lc:?}"
        );
        assert!((lc.percent - 100.0 * lc.translation_m / lc.path_length_m).abs() < 1e-12);
        let c = r.map.certificate.unwrap();
        assert_eq!(c.edges, 10);
        assert!(c.rounded_cost >= c.sdp_cost - 1e-7, "{c:?}");
        assert!(c.duality_gap.abs() < 1e-6, "seed {seed}: {c:?}");
        let ef: f64 = position_errors(&f.map, &sim.truth)
            .unwrap()
            .iter()
            .map(|e| e.1)
            .sum();
        let er: f64 = position_errors(&r.map, &sim.truth)
            .unwrap()
            .iter()
            .map(|e| e.1)
            .sum();
        // With MS50 noise, fits are good to a few mm.
        assert!(f.map.largest_residual().unwrap().norm_m < 0.006);
        fwd_sum += ef;
        rel_sum += er;
        lc_sum += lc.translation_m;
    }
    let lc_mean = lc_sum / n;
    assert!(
        lc_mean > 0.1 && lc_mean < 0.8,
        "mean loop closure {lc_mean} m"
    );
    assert!(
        rel_sum < 0.8 * fwd_sum,
        "relaxed {rel_sum} vs forward {fwd_sum}"
    );
}

#[test]
fn path_length_is_twice_the_marker_polyline_unless_given() {
    let sim = simulate_hallway_survey(2, &InstrumentSpec::perfect());
    let p: Vec<_> = sim.truth.markers.iter().map(|m| m.position()).collect();
    let poly: f64 = p.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let r = surveyor(false)
        .run(&sim.forward, Some(&sim.backward))
        .unwrap();
    let lc = r.map.loop_closure.unwrap();
    assert!((lc.path_length_m - 2.0 * poly).abs() < 1e-9);
    let mut s = surveyor(false);
    s.path_length_m = Some(sim.route_length_m);
    let lc = s
        .run(&sim.forward, Some(&sim.backward))
        .unwrap()
        .map
        .loop_closure
        .unwrap();
    assert_eq!(lc.path_length_m, 140.0);
    // Without a backward pass there is no loop closure.
    assert!(surveyor(false)
        .run(&sim.forward, None)
        .unwrap()
        .map
        .loop_closure
        .is_none());
}

#[test]
fn monte_carlo_covariance_scales_with_the_instrument_variance() {
    let sim = simulate_hallway_survey(4, &InstrumentSpec::perfect());
    let run = |k: f64| {
        let ms50 = InstrumentSpec::ms50();
        let mut s = surveyor(false);
        s.monte_carlo = Some(MonteCarlo {
            spec: InstrumentSpec {
                sigma_angle_rad: k * ms50.sigma_angle_rad,
                sigma_distance_m: k * ms50.sigma_distance_m,
                sigma_distance_ppm: k * ms50.sigma_distance_ppm,
            },
            samples: 100,
            seed: 9,
            progress: false,
        });
        s.run(&sim.forward, None).unwrap().map
    };
    let a = run(1.0);
    let b = run(2.0);
    // Marker 1 defines the frame: no uncertainty.
    assert_eq!(a.markers[0].covariance, nalgebra::Matrix3::zeros());
    for (ma, mb) in a.markers.iter().zip(&b.markers).skip(1) {
        let ratio = mb.covariance.trace() / ma.covariance.trace();
        // Same draws, linear regime: the variance scales with k^2 = 4.
        assert!((ratio - 4.0).abs() < 0.04, "marker {}: {ratio}", ma.id);
    }
    // Errors accumulate along the chain.
    let tr: Vec<f64> = a.markers.iter().map(|m| m.covariance.trace()).collect();
    assert!(tr.windows(2).all(|w| w[1] > w[0]), "{tr:?}");
    let e6 = Ellipse::from_covariance(&a.markers[5].covariance);
    assert!(e6.semi_major_m > 0.01 && e6.semi_major_m < 1.0, "{e6:?}");
    assert!(e6.semi_minor_m <= e6.semi_major_m);
}

#[test]
fn ellipse_of_a_rotated_diagonal_covariance() {
    // cov = R diag(4, 1) R^T with R a 30 degree rotation: axes 2 and 1, orientation 30.
    let (s, c) = 30f64.to_radians().sin_cos();
    let r = nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    let cov = r
        * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(4.0, 1.0, 0.5))
        * r.transpose();
    let e = Ellipse::from_covariance(&cov);
    assert!((e.semi_major_m - 2.0).abs() < 1e-12);
    assert!((e.semi_minor_m - 1.0).abs() < 1e-12);
    assert!((e.orientation_deg - 30.0).abs() < 1e-9, "{e:?}");
}

#[test]
fn redundant_passes_enter_the_relaxation_only() {
    let sim = simulate_hallway_survey(5, &InstrumentSpec::ms50());
    let extra = [sim.forward.clone()];
    let r = surveyor(true)
        .run_all(&sim.forward, Some(&sim.backward), &extra)
        .unwrap();
    assert_eq!(r.map.certificate.unwrap().edges, 15);
    assert_eq!(
        r.map
            .residuals
            .iter()
            .filter(|p| p.pass == "extra1")
            .count(),
        50
    );
    // The forward-only map ignores them.
    let f = surveyor(false)
        .run_all(&sim.forward, Some(&sim.backward), &extra)
        .unwrap();
    let f0 = surveyor(false)
        .run(&sim.forward, Some(&sim.backward))
        .unwrap();
    assert_eq!(f.map.markers, f0.map.markers);
}
