//! The campaign manifest's TOML layout as serde types: what [`crate::campaign::Campaign`]
//! deserialises (unknown keys and values are errors) and what [`ManifestWriter`]
//! serialises. Validation and path resolution live in `campaign`; docs/campaign.md
//! documents every key.

use crate::align::FrameAlignment;
use crate::campaign::{
    DetectorChoice, EkfChoice, GammaChoice, GroundTruth, Layout, Motion, TrajectoryClock,
    HALLWAY_VISITS, MANIFEST_FORMAT, MANIFEST_VERSION,
};
use crate::triggers::ClockMode;
use footmark_io::{TrajFrame, TrajInFormat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The whole manifest (field order is the written order).
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawManifest {
    pub format: String,
    pub version: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default)]
    pub defaults: RawDefaults,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<RawMap>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub subjects: Vec<RawSubject>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trials: Vec<RawTrial>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<RawVariant>,
}

/// `[map]`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMap {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub markers: Vec<RawMarker>,
}

/// `[[map.markers]]`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMarker {
    pub id: u32,
    pub p_nav: [f64; 3],
}

/// `[defaults]`.
#[derive(Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDefaults {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visits: Option<Vec<u32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock: Option<ClockMode>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alignments: Option<Vec<FrameAlignment>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detector: Option<DetectorChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ekf: Option<EkfChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock_reference: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_truth: Option<GroundTruth>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route_length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_distance_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_offset_m: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub align_footprint: Option<usize>,
}

/// `[[subjects]]`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSubject {
    pub id: String,
    pub gamma_walk: f64,
    pub gamma_run: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
}

/// `[[trials]]`.
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTrial {
    pub id: String,
    pub subject: String,
    pub motion: Motion,
    pub imu: PathBuf,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triggers: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visits: Option<Vec<u32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock: Option<ClockMode>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub layout: Layout,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_truth: Option<GroundTruth>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub route_length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_distance_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_offset_m: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub footprints: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub align_footprint: Option<usize>,
}

/// `[[variants]]`: footmark's own INS (`gamma`, `detector`, `ekf`) or an external
/// trajectory (`trajectory`, `format`, `frame`, `clock`, `clock_offset_s`, `rate_hz`,
/// `topic`).
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVariant {
    pub name: String,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "gamma_de",
        serialize_with = "gamma_ser"
    )]
    pub gamma: Option<GammaChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detector: Option<DetectorChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ekf: Option<EkfChoice>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<TrajInFormat>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<TrajFrame>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock: Option<TrajectoryClock>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock_offset_s: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub topic: Option<String>,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// The manifest's spelling of a gamma choice: `"walk"`, `"run"`, `"adapt"`, `"oracle"` or
/// a positive number.
const GAMMA_EXPECTED: &str = "\"walk\", \"run\", \"adapt\", \"oracle\" or a positive number";

fn gamma_de<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<GammaChoice>, D::Error> {
    d.deserialize_any(GammaVisitor).map(Some)
}

fn gamma_ser<S: serde::Serializer>(g: &Option<GammaChoice>, s: S) -> Result<S::Ok, S::Error> {
    match g {
        Some(GammaChoice::Walk) => s.serialize_str("walk"),
        Some(GammaChoice::Run) => s.serialize_str("run"),
        Some(GammaChoice::Adapt) => s.serialize_str("adapt"),
        Some(GammaChoice::Oracle) => s.serialize_str("oracle"),
        Some(GammaChoice::Fixed(g)) => s.serialize_f64(*g),
        None => s.serialize_none(),
    }
}

struct GammaVisitor;

impl GammaVisitor {
    fn number<E: serde::de::Error>(
        g: f64,
        shown: &dyn std::fmt::Display,
    ) -> Result<GammaChoice, E> {
        if g.is_finite() && g > 0.0 {
            Ok(GammaChoice::Fixed(g))
        } else {
            Err(E::custom(format!(
                "expected {GAMMA_EXPECTED}, found {shown}"
            )))
        }
    }
}

impl serde::de::Visitor<'_> for GammaVisitor {
    type Value = GammaChoice;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(GAMMA_EXPECTED)
    }
    fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<GammaChoice, E> {
        match s {
            "walk" => Ok(GammaChoice::Walk),
            "run" => Ok(GammaChoice::Run),
            "adapt" => Ok(GammaChoice::Adapt),
            "oracle" => Ok(GammaChoice::Oracle),
            _ => Err(E::custom(format!(
                "expected {GAMMA_EXPECTED}, found \"{s}\""
            ))),
        }
    }
    fn visit_f64<E: serde::de::Error>(self, g: f64) -> Result<GammaChoice, E> {
        Self::number(g, &g)
    }
    fn visit_i64<E: serde::de::Error>(self, g: i64) -> Result<GammaChoice, E> {
        Self::number(g as f64, &g)
    }
    fn visit_u64<E: serde::de::Error>(self, g: u64) -> Result<GammaChoice, E> {
        Self::number(g as f64, &g)
    }
}

/// Writes a manifest for the simulated hallway layout written by `footmark simulate
/// --scenario hallway`: one entry per trial. Used by the simulator's command.
#[derive(Debug, Clone)]
pub struct ManifestWriter {
    /// Campaign name.
    pub name: String,
    /// Map file (relative to the manifest) or inline markers.
    pub map_file: Option<PathBuf>,
    /// Inline markers \[m\] by id, map frame (z-up).
    pub markers: BTreeMap<u32, Vector3<f64>>,
    /// Route polyline \[m\], map frame xy.
    pub route: Option<Vec<[f64; 2]>>,
    /// (id, gamma_walk, gamma_run, model file).
    pub subjects: Vec<(String, f64, f64, Option<PathBuf>)>,
    /// (id, subject, motion, imu, triggers).
    pub trials: Vec<(String, String, Motion, PathBuf, PathBuf)>,
    /// Default trigger clock handling.
    pub clock: ClockMode,
}

impl ManifestWriter {
    /// The manifest as TOML text (the `toml` crate's serialiser; deterministic: keys in a
    /// fixed order).
    pub fn to_toml(&self) -> String {
        let raw = self.raw();
        let body = toml::to_string(&raw).unwrap_or_else(|e| format!("# not serialisable: {e}\n"));
        format!("# footmark campaign manifest (docs/campaign.md)\n{body}")
    }

    fn raw(&self) -> RawManifest {
        RawManifest {
            format: MANIFEST_FORMAT.into(),
            version: MANIFEST_VERSION,
            name: Some(self.name.clone()),
            defaults: RawDefaults {
                visits: Some(HALLWAY_VISITS.to_vec()),
                clock: Some(self.clock),
                ..RawDefaults::default()
            },
            map: Some(RawMap {
                file: self.map_file.clone(),
                route: self.route.clone(),
                markers: self
                    .markers
                    .iter()
                    .map(|(&id, p)| RawMarker {
                        id,
                        p_nav: [p.x, p.y, p.z],
                    })
                    .collect(),
            }),
            subjects: self
                .subjects
                .iter()
                .map(|(id, gw, gr, model)| RawSubject {
                    id: id.clone(),
                    gamma_walk: *gw,
                    gamma_run: *gr,
                    model: model.clone(),
                })
                .collect(),
            trials: self.trials.iter().map(raw_trial).collect(),
            variants: Vec::new(),
        }
    }
}

fn raw_trial(t: &(String, String, Motion, PathBuf, PathBuf)) -> RawTrial {
    let (id, subject, motion, imu, triggers) = t;
    RawTrial {
        id: id.clone(),
        subject: subject.clone(),
        motion: *motion,
        imu: imu.clone(),
        triggers: Some(triggers.clone()),
        visits: None,
        clock: None,
        layout: Layout::Footmark,
        ground_truth: None,
        route_length_m: None,
        end_distance_m: None,
        end_offset_m: None,
        rate_hz: None,
        footprints: None,
        align_footprint: None,
    }
}

/// A TOML parse error on one line: `line L, column C: KEY: cause`, where KEY is the
/// manifest key at the error (`variants[0].gamma`, `trials[2]`, ...) when it can be told
/// from the text (toml's own text spans several lines with a snippet of the file).
pub(crate) fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let cause = e.message().trim_end().replace('\n', " ");
    let Some(span) = e.span() else {
        return cause;
    };
    let start = span.start.min(text.len());
    let before = &text.as_bytes()[..start];
    let line = 1 + before.iter().filter(|&&c| c == b'\n').count();
    let col = 1 + before.iter().rev().take_while(|&&c| c != b'\n').count();
    match key_at(text, line) {
        Some(key) if !cause.contains(&format!("`{key}`")) => {
            format!("line {line}, column {col}: {key}: {cause}")
        }
        _ => format!("line {line}, column {col}: {cause}"),
    }
}

/// The key path of 1-based line `line`: its table header (`[[name]]` numbered by its
/// occurrences so far) and the key before `=` on that line.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?.trim();
    let mut table: Option<String> = None;
    for (i, l) in lines.iter().enumerate().take(line) {
        let l = l.trim();
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.split_once("]]")) {
            let name = name.0.trim();
            let n = lines[..=i]
                .iter()
                .filter(|x| {
                    x.trim().strip_prefix("[[").map(|r| r.split("]]").next()) == Some(Some(name))
                })
                .count();
            table = Some(format!("{name}[{}]", n - 1));
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.split_once(']')) {
            table = Some(name.0.trim().to_string());
        }
    }
    let key = (!here.starts_with('['))
        .then(|| here.split_once('=').map(|(k, _)| k.trim().to_string()))
        .flatten();
    match (table, key) {
        (Some(t), Some(k)) => Some(format!("{t}.{k}")),
        (None, Some(k)) => Some(k),
        (Some(t), None) => Some(t),
        (None, None) => None,
    }
}
