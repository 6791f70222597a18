//! Nominal coordinates of each marker's five surveyed points in the marker frame \[m\].
//!
//! Default: a 28 cm tag, origin at its bottom-left corner, x along the bottom edge, y
//! along the left edge, z up; x1 at (0.14, 0, 0) (middle of the bottom edge), x2 at
//! (0.28, 0, 0) (bottom-right corner), y1 at (0, 0.14, 0), y2 at (0, 0.28, 0)
//! (top-left corner). A layout file may override the default and any single marker.

use crate::error::{Result, SurveyError};
use crate::role::Role;
use footmark_core::atomic::write_atomic;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Side length of the paper's AprilTags \[m\].
pub const PAPER_TAG_SIZE_M: f64 = 0.28;

/// Nominal point coordinates of one marker, marker frame \[m\], keyed by role.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarkerLayout(pub BTreeMap<Role, [f64; 3]>);

impl MarkerLayout {
    /// The layout of a square tag of side `size_m` \[m\]: origin corner, edge midpoints
    /// (x1, y1) and the two far corners along the edges (x2, y2).
    pub fn square_tag(size_m: f64) -> MarkerLayout {
        let h = size_m / 2.0;
        MarkerLayout(BTreeMap::from([
            (Role::Origin, [0.0, 0.0, 0.0]),
            (Role::X1, [h, 0.0, 0.0]),
            (Role::X2, [size_m, 0.0, 0.0]),
            (Role::Y1, [0.0, h, 0.0]),
            (Role::Y2, [0.0, size_m, 0.0]),
        ]))
    }

    /// Nominal position of `role` \[m\], marker frame.
    pub fn point(&self, role: Role) -> Option<Point3<f64>> {
        self.0.get(&role).map(|p| Point3::new(p[0], p[1], p[2]))
    }
}

/// Layout of every marker: a default plus per-marker overrides. Unknown keys are an
/// error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Layout of markers without an override.
    pub default: MarkerLayout,
    /// Per-marker overrides, keyed by marker id.
    #[serde(default)]
    pub markers: BTreeMap<u32, MarkerLayout>,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            default: MarkerLayout::square_tag(PAPER_TAG_SIZE_M),
            markers: BTreeMap::new(),
        }
    }
}

impl Layout {
    /// The layout of marker `id`.
    pub fn marker(&self, id: u32) -> &MarkerLayout {
        self.markers.get(&id).unwrap_or(&self.default)
    }

    /// Nominal position \[m\] of point `role` of marker `id`, marker frame.
    pub fn nominal(&self, id: u32, role: Role) -> Option<Point3<f64>> {
        self.marker(id).point(role)
    }

    /// Parses a layout JSON text (`{"default": {"origin": [x,y,z], ...}, "markers":
    /// {"5": {...}}}`, metres); `path` names the source in errors.
    pub fn from_json_str(text: &str, path: &Path) -> Result<Layout> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let l: Layout = serde_json::from_str(text).map_err(|source| SurveyError::Json {
            path: path.to_path_buf(),
            source,
        })?;
        for (name, ml) in std::iter::once(("default".to_string(), &l.default))
            .chain(l.markers.iter().map(|(k, v)| (format!("marker {k}"), v)))
        {
            if ml.0.values().flatten().any(|v| !v.is_finite()) {
                return Err(SurveyError::Content {
                    path: path.to_path_buf(),
                    message: format!("{name}: coordinates must be finite"),
                });
            }
            for (role, p) in &ml.0 {
                for v in p {
                    crate::records::check_coordinate(&format!("{name} {role}"), *v).map_err(
                        |message| SurveyError::Content {
                            path: path.to_path_buf(),
                            message,
                        },
                    )?;
                }
            }
        }
        Ok(l)
    }

    /// Reads a layout JSON file.
    pub fn load(path: &Path) -> Result<Layout> {
        let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json_str(&text, path)
    }

    /// Writes the layout as JSON, atomically.
    pub fn save(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(|source| SurveyError::Json {
            path: path.to_path_buf(),
            source,
        })?;
        write_atomic(path, |w| writeln!(w, "{text}")).map_err(SurveyError::io(path))
    }
}
