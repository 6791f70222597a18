//! Umeyama alignment against closed forms and its degenerate-geometry errors.

use footmark_core::geometry::Umeyama;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn pts(v: &[[f64; 3]]) -> Vec<Point3<f64>> {
    v.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect()
}

#[test]
fn recovers_a_known_similarity_exactly() {
    let src = pts(&[
        [0.0, 0.0, 0.0],
        [0.3, 0.0, 0.1],
        [0.0, 0.5, 0.0],
        [0.2, 0.2, 0.7],
        [1.0, -0.4, 0.3],
    ]);
    let rot = UnitQuaternion::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vector3::new(1.0, -2.0, 0.5)),
        2.1,
    );
    let iso = Isometry3::from_parts(Translation3::new(10.0, -3.0, 1.5), rot);
    for (with_scale, scale) in [(false, 1.0), (true, 2.5)] {
        let dst: Vec<_> = src
            .iter()
            .map(|p| iso * Point3::from(p.coords * scale))
            .collect();
        let u = Umeyama {
            with_scale,
            ..Umeyama::default()
        };
        let a = u.align(&src, &dst).unwrap();
        assert!((a.scale - scale).abs() < 1e-12);
        assert!((a.transform.translation.vector - iso.translation.vector).norm() < 1e-12);
        assert!(a.transform.rotation.angle_to(&rot) < 1e-12);
        assert!(a.rms_m() < 1e-12);
        for (p, d) in src.iter().zip(&dst) {
            assert!((a.apply(p) - d).norm() < 1e-12);
        }
    }
}

#[test]
fn stretched_cross_has_the_closed_form_scale_and_residuals() {
    // src: unit cross; dst: the cross stretched to a along x and b along y. The optimum
    // is R = I, t = 0, scale = (a + b) / 2 (Sim(3)); residuals a - c, b - c (or a - 1,
    // b - 1 for SE(3)).
    let (a, b) = (1.3, 0.9);
    let src = pts(&[
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
    ]);
    let dst = pts(&[[a, 0.0, 0.0], [-a, 0.0, 0.0], [0.0, b, 0.0], [0.0, -b, 0.0]]);
    for with_scale in [false, true] {
        let u = Umeyama {
            with_scale,
            ..Umeyama::default()
        };
        let al = u.align(&src, &dst).unwrap();
        let c = if with_scale { (a + b) / 2.0 } else { 1.0 };
        assert!((al.scale - c).abs() < 1e-12, "{}", al.scale);
        assert!(al.transform.rotation.angle() < 1e-12);
        assert!(al.transform.translation.vector.norm() < 1e-12);
        assert!((al.residuals[0] - Vector3::new(a - c, 0.0, 0.0)).norm() < 1e-12);
        assert!((al.residuals[3] - Vector3::new(0.0, c - b, 0.0)).norm() < 1e-12);
    }
}

#[test]
fn degenerate_point_sets_are_errors() {
    let u = Umeyama::default();
    let msg = |src: &[[f64; 3]], dst: &[[f64; 3]]| match u.align(&pts(src), &pts(dst)) {
        Err(e) => e.to_string(),
        Ok(a) => panic!("expected a degenerate-points error, got {a:?}"),
    };
    let two = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    assert_eq!(msg(&two, &two), "source: 2 point(s), at least 3 needed");
    let line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    assert_eq!(msg(&line, &line), "source: points are collinear");
    let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let dup = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    assert_eq!(msg(&tri, &dup), "destination: points 2 and 3 coincide");
    assert_eq!(msg(&tri, &two), "3 source points but 2 destination points");
}
