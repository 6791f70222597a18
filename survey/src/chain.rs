//! Marker fits per station, marker-to-marker transforms, the compounded chain and the
//! loop closure (the paper's eq. T_(i+1,i) = T_(i+1,m) T_(i,m)^-1).

use crate::error::{Result, SurveyError};
use crate::layout::Layout;
use crate::map::{LoopClosure, MapMethod, Marker, MarkerMap, PointResidual};
use crate::obs::{Station, Survey};
use crate::role::Role;
use footmark_core::geometry::Umeyama;
use nalgebra::{Isometry3, Matrix3, Point3};
use std::collections::BTreeMap;

/// Default residual tolerance above which a point is flagged \[m\].
pub const DEFAULT_TOLERANCE_M: f64 = 0.003;

/// The pose of one marker seen from one station.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerFit {
    /// Station name.
    pub station: String,
    /// Marker id.
    pub marker: u32,
    /// Pose of the marker frame in the station frame (marker -> station coordinates) \[m\].
    pub t_station_marker: Isometry3<f64>,
    /// Scale of the fit (1 unless Sim(3) was asked for).
    pub scale: f64,
    /// Per point: its role, residual \[m\] in the station frame.
    pub residuals: Vec<(Role, nalgebra::Vector3<f64>)>,
}

/// A relative pose between two markers measured at one station.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// Marker whose frame the pose is expressed in.
    pub from: u32,
    /// Marker whose pose is given.
    pub to: u32,
    /// Pose of `to` in the frame of `from`: T_from_to = T_station_from^-1 T_station_to \[m\].
    pub t_from_to: Isometry3<f64>,
    /// Station that measured it.
    pub station: String,
}

/// Fitting of the markers of a survey: Umeyama of nominal (layout) to measured points.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerFitter {
    /// Nominal point coordinates.
    pub layout: Layout,
    /// The alignment (SE(3) by default, Sim(3) when `with_scale`).
    pub umeyama: Umeyama,
    /// Residual norm above which a point is flagged \[m\] (default 3 mm).
    pub tolerance_m: f64,
}

impl MarkerFitter {
    /// A fitter with the given layout, SE(3) alignment and the 3 mm tolerance.
    pub fn new(layout: Layout) -> Self {
        MarkerFitter {
            layout,
            umeyama: Umeyama::default(),
            tolerance_m: DEFAULT_TOLERANCE_M,
        }
    }

    /// Fits every marker a station measured.
    pub fn fit_station(&self, station: &Station) -> Result<Vec<MarkerFit>> {
        let mut out = Vec::new();
        for marker in station.markers() {
            let pts = station.points_of(marker);
            let degenerate = |reason: String| SurveyError::Degenerate {
                station: station.name.clone(),
                marker,
                reason,
            };
            let mut src = Vec::with_capacity(pts.len());
            let mut dst = Vec::with_capacity(pts.len());
            let mut roles = Vec::with_capacity(pts.len());
            for p in &pts {
                if roles.contains(&p.role) {
                    return Err(degenerate(format!("point {} measured twice", p.role)));
                }
                let nominal = self.layout.nominal(marker, p.role).ok_or_else(|| {
                    degenerate(format!("the layout has no nominal point {}", p.role))
                })?;
                roles.push(p.role);
                src.push(nominal);
                dst.push(p.p_station);
            }
            let a = self.umeyama.align(&src, &dst).map_err(|e| {
                degenerate(
                    e.to_string()
                        .replace("source", "nominal points")
                        .replace("destination", "measured points"),
                )
            })?;
            out.push(MarkerFit {
                station: station.name.clone(),
                marker,
                t_station_marker: a.transform,
                scale: a.scale,
                residuals: roles.into_iter().zip(a.residuals).collect(),
            });
        }
        Ok(out)
    }

    /// Fits every station of a pass.
    pub fn fit_survey(&self, survey: &Survey) -> Result<Vec<MarkerFit>> {
        let mut all = Vec::new();
        for s in &survey.stations {
            all.extend(self.fit_station(s)?);
        }
        Ok(all)
    }

    /// The residuals of fits, flagged against the tolerance, labelled with `pass`.
    pub fn residuals(&self, fits: &[MarkerFit], pass: &str) -> Vec<PointResidual> {
        fits.iter()
            .flat_map(|f| {
                f.residuals.iter().map(move |(role, r)| PointResidual {
                    station: f.station.clone(),
                    pass: pass.to_string(),
                    marker: f.marker,
                    role: *role,
                    residual_m: [r.x, r.y, r.z],
                    norm_m: r.norm(),
                    flagged: r.norm() > self.tolerance_m,
                })
            })
            .collect()
    }
}

/// Every relative pose between markers seen at the same station (all pairs, in station
/// order, `from < to`).
pub fn edges(fits: &[MarkerFit]) -> Vec<Edge> {
    let mut out = Vec::new();
    for (i, a) in fits.iter().enumerate() {
        for b in &fits[i + 1..] {
            if a.station == b.station && a.marker != b.marker {
                let (f, t) = if a.marker < b.marker { (a, b) } else { (b, a) };
                out.push(Edge {
                    from: f.marker,
                    to: t.marker,
                    t_from_to: f.t_station_marker.inverse() * t.t_station_marker,
                    station: a.station.clone(),
                });
            }
        }
    }
    out
}

/// A chain of markers compounded from one pass.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Marker whose frame is the chain's frame.
    pub origin: u32,
    /// Pose of every reached marker in the origin's frame, keyed by id.
    pub poses: BTreeMap<u32, Isometry3<f64>>,
    /// Markers in the order the chain reached them (origin first).
    pub order: Vec<u32>,
}

/// Compounds edges from `origin`: repeatedly, in edge order, the first edge that links a
/// reached marker to an unreached one extends the chain (the paper's forward pass when
/// stations see consecutive markers). Fails when some marker of the edges is unreachable.
pub fn compound(edges: &[Edge], origin: u32) -> Result<Chain> {
    let mut ids: Vec<u32> = edges.iter().flat_map(|e| [e.from, e.to]).collect();
    ids.sort_unstable();
    ids.dedup();
    if !ids.contains(&origin) {
        return Err(SurveyError::Graph(format!(
            "origin marker {origin} is not measured together with any other marker"
        )));
    }
    let mut poses = BTreeMap::from([(origin, Isometry3::identity())]);
    let mut order = vec![origin];
    loop {
        let mut grew = false;
        for e in edges {
            let (known, new, t_known_new) = match (poses.get(&e.from), poses.get(&e.to)) {
                (Some(p), None) => (*p, e.to, e.t_from_to),
                (None, Some(p)) => (*p, e.from, e.t_from_to.inverse()),
                _ => continue,
            };
            poses.insert(new, known * t_known_new);
            order.push(new);
            grew = true;
        }
        if !grew {
            break;
        }
    }
    let missing: Vec<String> = ids
        .iter()
        .filter(|i| !poses.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(SurveyError::Graph(format!(
            "markers {} are not connected to marker {origin}",
            missing.join(", ")
        )));
    }
    Ok(Chain {
        origin,
        poses,
        order,
    })
}

/// Length of the polyline through the chain's markers in their order \[m\].
pub fn polyline_length(chain: &Chain) -> f64 {
    chain
        .order
        .windows(2)
        .map(|w| {
            let a = chain.poses[&w[0]].translation.vector;
            let b = chain.poses[&w[1]].translation.vector;
            (b - a).norm()
        })
        .sum()
}

/// Loop closure of a forward chain (from `forward.origin` out to its last marker) and a
/// backward chain (from that far marker back): the pose of the origin after the loop,
/// forward(far) * backward(origin), compared with the identity. `path_length_m` is the
/// route length out and back; `None` uses twice the forward polyline length.
pub fn loop_closure(
    forward: &Chain,
    backward: &Chain,
    path_length_m: Option<f64>,
) -> Result<LoopClosure> {
    let far = *forward.order.last().unwrap_or(&forward.origin);
    let t_nav_far = forward.poses[&far];
    let t_far_origin = backward.poses.get(&forward.origin).ok_or_else(|| {
        SurveyError::Graph(format!(
            "the backward pass does not reach the origin marker {}",
            forward.origin
        ))
    })?;
    let t_far_far_b = backward.poses.get(&far).ok_or_else(|| {
        SurveyError::Graph(format!(
            "the backward pass does not see the far marker {far}"
        ))
    })?;
    let closed = t_nav_far * (t_far_far_b.inverse() * t_far_origin);
    let translation_m = closed.translation.vector.norm();
    let rotation_deg = closed.rotation.angle().to_degrees();
    let path_length_m = path_length_m.unwrap_or_else(|| 2.0 * polyline_length(forward));
    Ok(LoopClosure {
        translation_m,
        rotation_deg,
        path_length_m,
        percent: if path_length_m > 0.0 {
            100.0 * translation_m / path_length_m
        } else {
            0.0
        },
    })
}

/// A chain as a map (zero covariances).
pub fn chain_to_map(chain: &Chain, method: MapMethod) -> MarkerMap {
    MarkerMap {
        origin: chain.origin,
        method,
        markers: chain
            .poses
            .iter()
            .map(|(id, t)| Marker {
                id: *id,
                t_nav_marker: *t,
                covariance: Matrix3::zeros(),
            })
            .collect(),
        loop_closure: None,
        residuals: Vec::new(),
        certificate: None,
    }
}

/// Position error of `map` against `truth` per common marker \[m\], ascending id
/// (after expressing both in the frame of `map.origin`).
pub fn position_errors(map: &MarkerMap, truth: &MarkerMap) -> Result<Vec<(u32, f64)>> {
    let truth = truth.rebased(map.origin)?;
    Ok(map
        .markers
        .iter()
        .filter_map(|m| {
            truth
                .position(m.id)
                .map(|p: Point3<f64>| (m.id, (m.position() - p).norm()))
        })
        .collect())
}
