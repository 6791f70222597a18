//! The marker map: every marker's pose in the navigation frame, with its uncertainty,
//! the loop closure and the per-point residuals; JSON (format `footmark-map`, version 1)
//! and CSV.
//!
//! The navigation frame is the frame of the origin marker (marker 1 by default): z up,
//! metres. See docs/survey.md for the JSON schema. A map file without `format` (written
//! by footmark before the typed result files) is read as version 0: the same content,
//! identified by `schema_version` 1 alone.

use crate::error::{Result, SurveyError};
use crate::role::Role;
use footmark_core::atomic::write_atomic;
use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// [`MarkerMap`]'s format tag, for messages.
const MARKERMAP_TAG_FORMAT: &str = <crate::map::MarkerMap as footmark_core::format::Format>::FORMAT;
/// [`MarkerMap`]'s format tag, for messages.
const MARKERMAP_TAG_VERSION: u32 =
    <crate::map::MarkerMap as footmark_core::format::Format>::VERSION;

/// Version of the map JSON schema written by [`MarkerMap::save`] (the `schema_version`
/// field, still written so that older footmark versions read new maps).
pub const SCHEMA_VERSION: u32 = 1;

/// One marker of the map.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Marker (AprilTag) id.
    pub id: u32,
    /// Pose of the marker frame in the navigation frame (maps marker coordinates \[m\] to
    /// navigation coordinates \[m\]). Its translation is the marker's position.
    pub t_nav_marker: Isometry3<f64>,
    /// 1-sigma covariance of the position \[m^2\], navigation frame (zero when unknown).
    pub covariance: Matrix3<f64>,
}

impl Marker {
    /// Position of the marker origin in the navigation frame \[m\].
    pub fn position(&self) -> Point3<f64> {
        Point3::from(self.t_nav_marker.translation.vector)
    }

    /// Heading of the marker x axis about nav z \[rad\], counter-clockwise from +x.
    pub fn yaw(&self) -> f64 {
        let x = self.t_nav_marker.rotation * Vector3::x();
        x.y.atan2(x.x)
    }
}

/// Loop closure of a forward and a backward chain.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoopClosure {
    /// Position discrepancy of the loop \[m\].
    pub translation_m: f64,
    /// Rotation discrepancy of the loop (angle of the relative rotation) \[deg\].
    pub rotation_deg: f64,
    /// Path length along the route out and back \[m\].
    pub path_length_m: f64,
    /// `translation_m / path_length_m * 100` \[%\].
    pub percent: f64,
}

/// Residual of one surveyed point after the alignment of its marker at its station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResidual {
    /// Station name.
    pub station: String,
    /// Which survey pass the station belongs to (`forward`, `backward`, ...).
    pub pass: String,
    /// Marker id.
    pub marker: u32,
    /// Which point of the marker.
    pub role: Role,
    /// Measured minus fitted position, station frame \[m\].
    pub residual_m: [f64; 3],
    /// Norm of the residual \[m\].
    pub norm_m: f64,
    /// True when the norm exceeds the tolerance of the fit.
    pub flagged: bool,
}

/// How the map's poses were computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapMethod {
    /// Chained forward measurements only (the paper's choice).
    Forward,
    /// Pose-graph relaxation of all measurements.
    Relaxed,
    /// Simulated truth.
    Truth,
}

/// Certificate of the SDP pose-graph relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelaxCertificate {
    /// Optimal value of the SDP relaxation (a lower bound of the rotation cost).
    pub sdp_cost: f64,
    /// Rotation cost of the rounded solution (an upper bound).
    pub rounded_cost: f64,
    /// `rounded_cost - sdp_cost` (>= 0 up to solver tolerance); near zero certifies the
    /// rounded rotations globally optimal.
    pub duality_gap: f64,
    /// Relative gap `duality_gap / max(|rounded_cost|, 1e-12)`.
    pub relative_gap: f64,
    /// Number of relative-pose measurements (graph edges).
    pub edges: usize,
}

/// Markers in the navigation frame of `origin`, with how they were obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerMap {
    /// Id of the marker whose frame is the navigation frame.
    pub origin: u32,
    /// How the poses were computed.
    pub method: MapMethod,
    /// The markers, sorted by id.
    pub markers: Vec<Marker>,
    /// Loop closure of forward vs backward chain, when both were surveyed.
    pub loop_closure: Option<LoopClosure>,
    /// Residuals of every surveyed point.
    pub residuals: Vec<PointResidual>,
    /// Certificate of the relaxation, for relaxed maps.
    pub certificate: Option<RelaxCertificate>,
}

#[derive(Serialize, Deserialize)]
struct QuatJson {
    w: f64,
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Serialize, Deserialize)]
struct MarkerJson {
    id: u32,
    position: [f64; 3],
    rotation: QuatJson,
    #[serde(default)]
    yaw_deg: Option<f64>,
    #[serde(default)]
    covariance: Option<[[f64; 3]; 3]>,
}

#[derive(Serialize, Deserialize)]
struct MapJson {
    /// `footmark-map`; absent in files of older versions.
    #[serde(default)]
    format: Option<String>,
    /// `1`; absent in files of older versions.
    #[serde(default)]
    version: Option<u32>,
    /// [`SCHEMA_VERSION`]: required in files without `format`.
    #[serde(default)]
    schema_version: Option<u32>,
    #[serde(default)]
    frame: Option<String>,
    origin_marker: u32,
    method: MapMethod,
    markers: Vec<MarkerJson>,
    #[serde(default)]
    loop_closure: Option<LoopClosure>,
    #[serde(default)]
    largest_residual_m: Option<f64>,
    #[serde(default)]
    residuals: Vec<PointResidual>,
    #[serde(default)]
    certificate: Option<RelaxCertificate>,
}

/// The identifying fields of a map file, read before the rest.
#[derive(Deserialize)]
struct MapTag {
    #[serde(default)]
    format: Option<serde_json::Value>,
    #[serde(default)]
    version: Option<serde_json::Value>,
    #[serde(default)]
    schema_version: Option<serde_json::Value>,
}

/// Checks the `format`, `version` and `schema_version` of a map file; the message names
/// the field.
fn check_tag(tag: &MapTag) -> std::result::Result<(), String> {
    use serde_json::Value;
    let schema = || match &tag.schema_version {
        None | Some(Value::Null) => Ok(()),
        Some(v) if v.as_u64() == Some(u64::from(SCHEMA_VERSION)) => Ok(()),
        Some(v) => Err(format!(
            "unsupported schema_version {v} (this program reads {SCHEMA_VERSION})"
        )),
    };
    match &tag.format {
        None | Some(Value::Null) => match &tag.schema_version {
            // version 0: older footmark versions wrote schema_version alone
            None | Some(Value::Null) => Err(format!(
                "not a marker map: no `format` (expected \"{MARKERMAP_TAG_FORMAT}\") and no `schema_version`"
            )),
            Some(_) => schema(),
        },
        Some(Value::String(f)) if f == <crate::map::MarkerMap as footmark_core::format::Format>::FORMAT => match &tag.version {
            Some(v) if v.as_u64() == Some(u64::from(<crate::map::MarkerMap as footmark_core::format::Format>::VERSION)) => schema(),
            Some(v) => Err(format!(
                "`version`: {MARKERMAP_TAG_FORMAT} version {v} is not supported (this program reads version {MARKERMAP_TAG_VERSION})"
            )),
            None => Err(format!("`version`: expected the {MARKERMAP_TAG_FORMAT} version number")),
        },
        Some(f) => Err(format!(
            "`format`: {f} is not a marker map (expected \"{MARKERMAP_TAG_FORMAT}\")"
        )),
    }
}

impl MarkerMap {
    /// The marker with this id.
    pub fn marker(&self, id: u32) -> Option<&Marker> {
        self.markers.iter().find(|m| m.id == id)
    }

    /// Position \[m\] of marker `id` in the navigation frame.
    pub fn position(&self, id: u32) -> Option<Point3<f64>> {
        self.marker(id).map(Marker::position)
    }

    /// Largest residual norm over all points \[m\] (0 when there are none).
    pub fn largest_residual(&self) -> Option<&PointResidual> {
        self.residuals
            .iter()
            .max_by(|a, b| a.norm_m.total_cmp(&b.norm_m))
    }

    /// The map expressed in the frame of another marker `origin` (all poses
    /// premultiplied by the inverse of that marker's pose; covariances rotated).
    pub fn rebased(&self, origin: u32) -> Result<MarkerMap> {
        let o = self.marker(origin).ok_or_else(|| SurveyError::Parameter {
            name: "origin",
            reason: format!("marker {origin} is not in the map"),
        })?;
        let inv = o.t_nav_marker.inverse();
        let r = inv.rotation.to_rotation_matrix();
        let mut out = self.clone();
        out.origin = origin;
        for m in &mut out.markers {
            m.t_nav_marker = inv * m.t_nav_marker;
            m.covariance = r.matrix() * m.covariance * r.matrix().transpose();
        }
        Ok(out)
    }

    /// The JSON text of the map (schema version [`SCHEMA_VERSION`]).
    pub fn to_json_string(&self) -> String {
        let j = MapJson {
            format: Some(<crate::map::MarkerMap as footmark_core::format::Format>::FORMAT.into()),
            version: Some(<crate::map::MarkerMap as footmark_core::format::Format>::VERSION),
            schema_version: Some(SCHEMA_VERSION),
            frame: Some(format!(
                "navigation frame = frame of marker {}: z up, metres",
                self.origin
            )),
            origin_marker: self.origin,
            method: self.method,
            markers: self
                .markers
                .iter()
                .map(|m| {
                    let q = m.t_nav_marker.rotation.into_inner();
                    let t = m.t_nav_marker.translation.vector;
                    let c = m.covariance;
                    MarkerJson {
                        id: m.id,
                        position: [t.x, t.y, t.z],
                        rotation: QuatJson {
                            w: q.w,
                            x: q.i,
                            y: q.j,
                            z: q.k,
                        },
                        yaw_deg: Some(m.yaw().to_degrees()),
                        covariance: Some([
                            [c[(0, 0)], c[(0, 1)], c[(0, 2)]],
                            [c[(1, 0)], c[(1, 1)], c[(1, 2)]],
                            [c[(2, 0)], c[(2, 1)], c[(2, 2)]],
                        ]),
                    }
                })
                .collect(),
            loop_closure: self.loop_closure,
            largest_residual_m: self.largest_residual().map(|r| r.norm_m),
            residuals: self.residuals.clone(),
            certificate: self.certificate,
        };
        // Serialising plain structs of numbers and strings cannot fail except on
        // non-finite floats, which serde_json writes as null.
        serde_json::to_string_pretty(&j).unwrap_or_else(|_| String::from("{}"))
    }

    /// Parses a map from JSON text; `path` names the source in errors. The text must be
    /// a `footmark-map` of version `1`, or a map without `format` (version 0,
    /// older footmark versions) with `schema_version` [`SCHEMA_VERSION`]; any other
    /// format or version is an error naming the file and the field.
    pub fn from_json_str(text: &str, path: &Path) -> Result<MarkerMap> {
        let json_error = |source| SurveyError::Json {
            path: path.to_path_buf(),
            source,
        };
        let content = |message: String| SurveyError::Content {
            path: path.to_path_buf(),
            message,
        };
        // The tag first: another result file given as a map is named as such.
        let tag: MapTag = serde_json::from_str(text).map_err(json_error)?;
        check_tag(&tag).map_err(content)?;
        let j: MapJson = serde_json::from_str(text).map_err(json_error)?;
        let mut markers = Vec::with_capacity(j.markers.len());
        for m in j.markers {
            let q = Quaternion::new(m.rotation.w, m.rotation.x, m.rotation.y, m.rotation.z);
            let n = q.norm();
            if !n.is_finite() || (n - 1.0).abs() > 1e-6 {
                return Err(content(format!(
                    "marker {}: rotation quaternion has norm {n}, expected 1",
                    m.id
                )));
            }
            if m.position.iter().any(|v| !v.is_finite()) {
                return Err(content(format!("marker {}: position is not finite", m.id)));
            }
            if markers.iter().any(|k: &Marker| k.id == m.id) {
                return Err(content(format!("marker {} appears twice", m.id)));
            }
            let c = m.covariance.unwrap_or([[0.0; 3]; 3]);
            markers.push(Marker {
                id: m.id,
                t_nav_marker: Isometry3::from_parts(
                    Translation3::new(m.position[0], m.position[1], m.position[2]),
                    UnitQuaternion::from_quaternion(q),
                ),
                covariance: Matrix3::from_fn(|r, k| c[r][k]),
            });
        }
        markers.sort_by_key(|m| m.id);
        Ok(MarkerMap {
            origin: j.origin_marker,
            method: j.method,
            markers,
            loop_closure: j.loop_closure,
            residuals: j.residuals,
            certificate: j.certificate,
        })
    }

    /// Reads a map JSON file (see [`MarkerMap::from_json_str`] for the versions read).
    pub fn load(path: &Path) -> Result<MarkerMap> {
        let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json_str(&text, path)
    }

    /// Writes the map as JSON, atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        let text = self.to_json_string();
        write_atomic(path, |w| {
            w.write_all(text.as_bytes())?;
            w.write_all(b"\n")
        })
        .map_err(SurveyError::io(path))
    }

    /// Writes the markers as CSV, atomically: `id,x_m,y_m,z_m,qw,qx,qy,qz,yaw_deg,
    /// sigma_x_m,sigma_y_m,sigma_z_m` (sigmas are square roots of the covariance diagonal).
    pub fn save_csv(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| {
            writeln!(
                w,
                "id,x_m,y_m,z_m,qw,qx,qy,qz,yaw_deg,sigma_x_m,sigma_y_m,sigma_z_m"
            )?;
            for m in &self.markers {
                let t = m.t_nav_marker.translation.vector;
                let q = m.t_nav_marker.rotation.into_inner();
                let c = m.covariance;
                writeln!(
                    w,
                    "{},{:.9},{:.9},{:.9},{:.12},{:.12},{:.12},{:.12},{:.6},{:.9},{:.9},{:.9}",
                    m.id,
                    t.x,
                    t.y,
                    t.z,
                    q.w,
                    q.i,
                    q.j,
                    q.k,
                    m.yaw().to_degrees(),
                    c[(0, 0)].max(0.0).sqrt(),
                    c[(1, 1)].max(0.0).sqrt(),
                    c[(2, 2)].max(0.0).sqrt()
                )?;
            }
            Ok(())
        })
        .map_err(SurveyError::io(path))
    }
}

/// The format tag of [`MarkerMap`] files (`format`, `version`).
impl footmark_core::format::Format for MarkerMap {
    const FORMAT: &'static str = "footmark-map";
    const VERSION: u32 = 1;
}
