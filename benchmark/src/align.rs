//! Frame alignment of an INS trajectory (its own navigation frame) to the marker map.
//!
//! Only the horizontal plane is aligned: a rotation about z (yaw) and an xy translation,
//! `p_map = R(yaw) p_ins + t`. The INS frame is z-up like the map, so roll and pitch need
//! no alignment and z is left alone.

use crate::error::BenchError;
pub use footmark_core::geometry::PlanarTransform;
use footmark_core::geometry::{umeyama_planar, wrap_angle, GeometryError};
use nalgebra::{Rotation2, Vector3};

/// How the trajectory is put into the map frame. Every table says which was used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrameAlignment {
    /// Causal, as pyshoe (the default): the position at the first marker visit is put on
    /// that marker, and the heading is turned so the displacement from the first to the
    /// second visit points from the first to the second marker. Uses nothing later.
    #[default]
    Causal,
    /// Optimistic: the 2D rigid transform (Umeyama, no scale) that best fits the positions
    /// at every visit to their markers in the least-squares sense. Uses the answers, so it
    /// understates the error a user would see.
    #[serde(alias = "umeyama-2d", alias = "umeyama", alias = "optimistic")]
    Umeyama2d,
}

impl FrameAlignment {
    /// The label a table prints.
    pub fn label(&self) -> &'static str {
        match self {
            FrameAlignment::Causal => "causal (first marker, first-segment heading)",
            FrameAlignment::Umeyama2d => "optimistic (2D Umeyama over all markers)",
        }
    }

    /// Parses `causal` or `umeyama-2d` (also `umeyama`).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "causal" => Some(Self::Causal),
            "umeyama-2d" | "umeyama" | "optimistic" => Some(Self::Umeyama2d),
            _ => None,
        }
    }
}

/// Finds the transform of `alignment` from INS positions at the visits (`ins`, \[m\]) to
/// the visited markers' map positions (`map`, \[m\]); both in visit order.
pub fn align(
    alignment: FrameAlignment,
    ins: &[Vector3<f64>],
    map: &[Vector3<f64>],
) -> Result<PlanarTransform, BenchError> {
    if ins.len() != map.len() || ins.len() < 2 {
        return Err(BenchError::Alignment(format!(
            "frame alignment needs at least 2 visits with positions, found {} INS and {} map",
            ins.len(),
            map.len()
        )));
    }
    if let Some(k) = ins.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(BenchError::Alignment(format!(
            "the INS position at visit {} is not finite (the filter diverged)",
            k + 1
        )));
    }
    match alignment {
        FrameAlignment::Causal => {
            let di = ins[1].xy() - ins[0].xy();
            let dm = map[1].xy() - map[0].xy();
            if di.norm() < 1e-9 || dm.norm() < 1e-9 {
                return Err(BenchError::Alignment(
                    "causal alignment: no displacement between the first two visits".into(),
                ));
            }
            let yaw = dm.y.atan2(dm.x) - di.y.atan2(di.x);
            let r = Rotation2::new(yaw);
            Ok(PlanarTransform {
                yaw_rad: wrap_angle(yaw),
                translation_m: map[0].xy() - r * ins[0].xy(),
            })
        }
        FrameAlignment::Umeyama2d => umeyama_planar(ins, map).map_err(|e| match e {
            GeometryError::Degenerate(_) => BenchError::Alignment(
                "Umeyama alignment: the positions at the visits do not spread".into(),
            ),
            other => BenchError::Alignment(format!("Umeyama alignment: {other}")),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn markers() -> Vec<Vector3<f64>> {
        footmark_core::hallway::MARKERS.to_vec()
    }

    /// The map moved into an arbitrary INS frame: both alignments recover it exactly.
    #[test]
    fn recovers_a_rigid_motion() {
        let m = markers();
        let yaw = 1.234;
        let t = Vector2::new(-3.0, 7.5);
        let inv = |p: &Vector3<f64>| {
            let q = Rotation2::new(-yaw) * (p.xy() - t);
            Vector3::new(q.x, q.y, p.z + 0.1)
        };
        let ins: Vec<_> = m.iter().map(inv).collect();
        for a in [FrameAlignment::Causal, FrameAlignment::Umeyama2d] {
            let tr = align(a, &ins, &m).unwrap();
            assert!((tr.yaw_rad - yaw).abs() < 1e-12, "{a:?} {tr:?}");
            assert!((tr.translation_m - t).norm() < 1e-12);
            for (p, q) in ins.iter().zip(&m) {
                assert!((tr.apply(p).xy() - q.xy()).norm() < 1e-12);
                assert!((tr.apply(p).z - 0.1).abs() < 1e-12);
            }
        }
    }

    /// Umeyama minimises the sum of squares: a brute-force search over yaw finds no better.
    #[test]
    fn umeyama_is_least_squares() {
        let m = markers();
        let ins: Vec<_> = m
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let q = Rotation2::new(0.3) * p.xy()
                    + Vector2::new((i as f64 * 1.7).sin(), (i as f64 * 0.9).cos());
                Vector3::new(q.x, q.y, 0.0)
            })
            .collect();
        let tr = align(FrameAlignment::Umeyama2d, &ins, &m).unwrap();
        let sse = |yaw: f64| {
            let r = Rotation2::new(yaw);
            let n = ins.len() as f64;
            let ci = ins.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
            let cm = m.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
            let t = cm - r * ci;
            ins.iter()
                .zip(&m)
                .map(|(p, q)| (r * p.xy() + t - q.xy()).norm_squared())
                .sum::<f64>()
        };
        let best = sse(tr.yaw_rad);
        for i in 0..3600 {
            let y = -std::f64::consts::PI + i as f64 * std::f64::consts::TAU / 3600.0;
            assert!(sse(y) >= best - 1e-9);
        }
        // and the causal alignment is worse or equal on the same data
        let c = align(FrameAlignment::Causal, &ins, &m).unwrap();
        let sse_c: f64 = ins
            .iter()
            .zip(&m)
            .map(|(p, q)| (c.apply(p).xy() - q.xy()).norm_squared())
            .sum();
        assert!(sse_c >= best);
    }

    #[test]
    fn diverged_positions_are_an_error() {
        let m = markers();
        let mut ins = m.clone();
        ins[3].x = f64::NAN;
        let e = align(FrameAlignment::Umeyama2d, &ins, &m).unwrap_err();
        assert_eq!(
            e.to_string(),
            "alignment: the INS position at visit 4 is not finite (the filter diverged)"
        );
    }
}
