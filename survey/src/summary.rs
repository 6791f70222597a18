//! The summary of a survey run (`footmark survey --json`, format `footmark-survey`): the
//! markers with their 1-sigma ellipses, the loop closure, flagged, repeated and skipped
//! points, and the errors against a simulated truth.
//!
//! Positions \[m\] in the navigation frame of the map (z up), angles in degrees where the
//! field name says so.

use crate::chain::position_errors;
use crate::error::Result;
use crate::map::{MapMethod, MarkerMap, RelaxCertificate};
use crate::points::{Repeat, Unmatched};
use crate::role::Role;
use crate::uncertainty::Ellipse;
use serde::Serialize;

/// One marker of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarkerSummary {
    /// Marker id.
    pub id: u32,
    /// Position \[m\], navigation frame.
    pub position: [f64; 3],
    /// Heading of the marker x axis about nav z \[deg\].
    pub yaw_deg: f64,
    /// Horizontal 1-sigma ellipse of the position.
    pub sigma_ellipse: Ellipse,
}

/// Where a point is: station, pass, marker and role.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointPlace {
    /// Station name.
    pub station: String,
    /// Survey pass (`forward`, `backward`, ...).
    pub pass: String,
    /// Marker id.
    pub marker: u32,
    /// Which point of the marker.
    pub role: Role,
}

/// A point whose residual exceeds the tolerance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlaggedPoint {
    /// Where it is.
    #[serde(flatten)]
    pub place: PointPlace,
    /// Norm of its residual \[m\].
    pub norm_m: f64,
}

/// A point measured more than once, in its pass.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RepeatedPoint {
    /// Survey pass.
    pub pass: String,
    /// The repeat.
    #[serde(flatten)]
    pub repeat: Repeat,
}

/// A point that no naming scheme matched, skipped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnmatchedPoint {
    /// Survey pass.
    pub pass: String,
    /// The file.
    pub file: String,
    /// The point.
    #[serde(flatten)]
    pub point: Unmatched,
}

/// The position error of one marker against the truth \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MarkerError {
    /// Marker id.
    pub id: u32,
    /// Distance from the true position \[m\].
    pub error_m: f64,
}

/// Position errors of a map against the truth \[m\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Mean over the markers \[m\].
    pub mean_m: f64,
    /// Largest \[m\].
    pub max_m: f64,
    /// Per marker.
    pub per_marker_m: Vec<MarkerError>,
}

impl ErrorStats {
    /// The statistics of `(id, error [m])` pairs.
    pub fn of(v: &[(u32, f64)]) -> Self {
        let n = v.len().max(1) as f64;
        Self {
            mean_m: v.iter().map(|x| x.1).sum::<f64>() / n,
            max_m: v.iter().map(|x| x.1).fold(0.0, f64::max),
            per_marker_m: v
                .iter()
                .map(|&(id, error_m)| MarkerError { id, error_m })
                .collect(),
        }
    }
}

/// Errors of the map and of the forward pass alone against a truth map \[m\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TruthErrors {
    /// The map.
    pub map: ErrorStats,
    /// The forward pass alone.
    pub forward_only: ErrorStats,
}

impl TruthErrors {
    /// Position errors \[m\] of `map` and of `forward` against `truth`.
    pub fn compare(map: &MarkerMap, forward: &MarkerMap, truth: &MarkerMap) -> Result<Self> {
        Ok(Self {
            map: ErrorStats::of(&position_errors(map, truth)?),
            forward_only: ErrorStats::of(&position_errors(forward, truth)?),
        })
    }
}

/// `footmark survey --json` (format `footmark-survey`, version `1`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurveySummary {
    /// `footmark-survey`.
    pub format: String,
    /// `1`.
    pub version: u32,
    /// The map file written.
    pub out: String,
    /// How the poses were computed.
    pub method: MapMethod,
    /// The markers.
    pub markers: Vec<MarkerSummary>,
    /// Loop closure, position \[m\].
    pub loop_closure_m: Option<f64>,
    /// Loop closure, rotation \[deg\].
    pub loop_closure_deg: Option<f64>,
    /// Loop closure [% of the path length].
    pub loop_closure_percent: Option<f64>,
    /// Path length out and back \[m\].
    pub path_length_m: Option<f64>,
    /// Largest residual norm \[m\].
    pub largest_residual_m: Option<f64>,
    /// Where the largest residual is.
    pub largest_residual: Option<PointPlace>,
    /// Points beyond the tolerance.
    pub flagged_points: Vec<FlaggedPoint>,
    /// Certificate of the relaxation (relaxed maps).
    pub certificate: Option<RelaxCertificate>,
    /// Errors against the truth, when one was given.
    pub truth_errors: Option<TruthErrors>,
    /// Points measured more than once.
    pub repeated_points: Vec<RepeatedPoint>,
    /// Points skipped (no naming scheme matched).
    pub unmatched_points: Vec<UnmatchedPoint>,
}

impl SurveySummary {
    /// The summary of `map` written to `out`, with the passes' repeated and skipped points.
    pub fn new(
        out: String,
        map: &MarkerMap,
        repeated_points: Vec<RepeatedPoint>,
        unmatched_points: Vec<UnmatchedPoint>,
        truth_errors: Option<TruthErrors>,
    ) -> Self {
        let lc = map.loop_closure;
        let place = |r: &crate::map::PointResidual| PointPlace {
            station: r.station.clone(),
            pass: r.pass.clone(),
            marker: r.marker,
            role: r.role,
        };
        let largest = map.largest_residual();
        Self {
            format: <crate::summary::SurveySummary as footmark_core::format::Format>::FORMAT.into(),
            version: <crate::summary::SurveySummary as footmark_core::format::Format>::VERSION,
            out,
            method: map.method,
            markers: (map.markers.iter())
                .map(|m| {
                    let p = m.position();
                    MarkerSummary {
                        id: m.id,
                        position: [p.x, p.y, p.z],
                        yaw_deg: m.yaw().to_degrees(),
                        sigma_ellipse: Ellipse::from_covariance(&m.covariance),
                    }
                })
                .collect(),
            loop_closure_m: lc.map(|l| l.translation_m),
            loop_closure_deg: lc.map(|l| l.rotation_deg),
            loop_closure_percent: lc.map(|l| l.percent),
            path_length_m: lc.map(|l| l.path_length_m),
            largest_residual_m: largest.map(|r| r.norm_m),
            largest_residual: largest.map(place),
            flagged_points: (map.residuals.iter().filter(|r| r.flagged))
                .map(|r| FlaggedPoint {
                    place: place(r),
                    norm_m: r.norm_m,
                })
                .collect(),
            certificate: map.certificate,
            truth_errors,
            repeated_points,
            unmatched_points,
        }
    }
}

/// The format tag of [`SurveySummary`] files (`format`, `version`).
impl footmark_core::format::Format for SurveySummary {
    const FORMAT: &'static str = "footmark-survey";
    const VERSION: u32 = 1;
}
