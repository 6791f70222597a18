//! The text report of a survey run (`footmark survey` without `--json`): the markers with
//! their 1-sigma ellipses, then the loop closure, residuals, flagged, repeated and skipped
//! points, the relaxation's certificate and the errors against a truth.

use crate::map::MarkerMap;
use crate::summary::{RepeatedPoint, TruthErrors, UnmatchedPoint};
use crate::uncertainty::Ellipse;

/// The report of `map` written to `out`, one line per fact (no trailing newline).
pub fn survey_text(
    out: &str,
    map: &MarkerMap,
    repeats: &[RepeatedPoint],
    unmatched: &[UnmatchedPoint],
    truth_errors: Option<&TruthErrors>,
) -> String {
    let mut t = vec![format!("map ({:?}) written to {out}", map.method)];
    for m in &map.markers {
        let p = m.position();
        let e = Ellipse::from_covariance(&m.covariance);
        t.push(format!(
            "  marker {:>3}  ({:9.4}, {:9.4}, {:7.4}) m  yaw {:8.3} deg  1-sigma {:.1} x {:.1} mm",
            m.id,
            p.x,
            p.y,
            p.z,
            m.yaw().to_degrees(),
            e.semi_major_m * 1e3,
            e.semi_minor_m * 1e3
        ));
    }
    checks(&mut t, map, repeats, unmatched);
    if let Some(c) = map.certificate {
        t.push(format!(
            "  relaxation: SDP {:.3e}, rounded {:.3e}, duality gap {:.2e}",
            c.sdp_cost, c.rounded_cost, c.duality_gap
        ));
    }
    if let Some(e) = truth_errors {
        t.push(format!(
            "  vs truth: map mean {:.4} m, forward-only mean {:.4} m",
            e.map.mean_m, e.forward_only.mean_m
        ));
    }
    t.join("\n")
}

/// Loop closure, largest residual, flagged, repeated and skipped points.
fn checks(
    t: &mut Vec<String>,
    map: &MarkerMap,
    repeats: &[RepeatedPoint],
    unmatched: &[UnmatchedPoint],
) {
    if let Some(l) = map.loop_closure {
        t.push(format!(
            "  loop closure {:.4} m, {:.3} deg over {:.1} m ({:.3} %)",
            l.translation_m, l.rotation_deg, l.path_length_m, l.percent
        ));
    }
    if let Some(r) = map.largest_residual() {
        t.push(format!(
            "  largest residual {:.2} mm (marker {} {} at {})",
            r.norm_m * 1e3,
            r.marker,
            r.role,
            r.station
        ));
    }
    for f in map.residuals.iter().filter(|r| r.flagged) {
        t.push(format!(
            "  FLAGGED: marker {} {} at {} ({}): {:.2} mm",
            f.marker,
            f.role,
            f.station,
            f.pass,
            f.norm_m * 1e3
        ));
    }
    for RepeatedPoint { pass, repeat: r } in repeats.iter().filter(|r| r.repeat.flagged) {
        t.push(format!(
            "  REPEATS DISAGREE: marker {} {} at {} ({pass}): {} shots, spread {:.2} mm",
            r.marker,
            r.role,
            r.station,
            r.shots,
            r.spread_m * 1e3
        ));
    }
    if !repeats.is_empty() {
        t.push(format!(
            "  {} point(s) measured more than once, averaged",
            repeats.len()
        ));
    }
    for UnmatchedPoint {
        pass,
        file,
        point: u,
    } in unmatched
    {
        t.push(format!(
            "  SKIPPED ({pass}) {file}:{}: {}",
            u.line, u.reason
        ));
    }
}
