//! The campaign manifest's TOML layout as serde types: what [`crate::campaign::Campaign`]
//! deserialises (unknown keys and values are errors) and what [`ManifestWriter`]
//! serialises, with the value types of its keys (ground truth, layout, clocks). Validation and path resolution live in `campaign`; docs/campaign.md
//! documents every key.

use crate::align::FrameAlignment;
use crate::triggers::ClockMode;
use footmark_core::hallway::VISITS as HALLWAY_VISITS;
use footmark_core::motion::Motion;
use footmark_ins::detect::Detector;
use footmark_ins::ekf::Smoother;
use footmark_ins::spec::{
    detector_opt_de, detector_preset_name, ekf_spec_opt_de, EkfSpec, ThresholdSpec,
};
use footmark_io::{TrajFrame, TrajInFormat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// How an external trajectory's clock relates to the IMU's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectoryClock {
    /// The file's times plus `clock_offset_s` (default 0: the same clock) are IMU times.
    #[default]
    Same,
    /// The offset is estimated by matching the trajectory's horizontal speed profile to the
    /// clock reference variant's (grid search, 10 ms), as trigger clocks are estimated
    /// from a reference trajectory.
    EstimateOffset,
}

/// What a trial is scored against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroundTruth {
    /// Surveyed markers visited at trigger presses (the paper's hallway).
    #[default]
    Markers,
    /// The trial ends where it started: start and end are the leading and trailing stand
    /// still; no triggers, no map.
    Loop,
    /// The trial ends at a second known point, given by its distance from the start
    /// (`end_distance_m`) and/or its offset in the start's frame (`end_offset_m`); start
    /// and end as for `Loop`.
    EndPoint,
    /// Footprints: where the foot stood at every stride, with the stance's time on the
    /// IMU clock (a `footprints` CSV per trial, [`crate::footprints`]).
    Footprints,
}

impl GroundTruth {
    /// The manifest's spelling: `markers`, `loop`, `end-point`, `footprints`.
    pub fn name(self) -> &'static str {
        match self {
            GroundTruth::Markers => "markers",
            GroundTruth::Loop => "loop",
            GroundTruth::EndPoint => "end-point",
            GroundTruth::Footprints => "footprints",
        }
    }

    /// Start and end are the leading and trailing stand-still (`Loop`, `EndPoint`).
    pub fn stand_still(self) -> bool {
        matches!(self, GroundTruth::Loop | GroundTruth::EndPoint)
    }
}
/// Where a trial's marker times come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// The project's layout: an IMU file (CSV or .mat) and a trigger file.
    #[default]
    Footmark,
    /// pyshoe's hallway `processed_data.mat`: `imu`, `ts`, `gt` (marker positions \[m\])
    /// and `gt_idx` (the sample index of each marker visit); no trigger file, no map.
    PyshoeHallway,
}

/// The format tag of a campaign manifest (`format = "footmark-campaign"`, `version = 1`).
impl footmark_core::format::Format for RawManifest {
    const FORMAT: &'static str = "footmark-campaign";
    const VERSION: u32 = 1;
}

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
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "detector_opt_de",
        serialize_with = "detector_opt_ser"
    )]
    pub detector: Option<Detector>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "ekf_spec_opt_de",
        serialize_with = "ekf_opt_ser"
    )]
    pub ekf: Option<EkfSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoother: Option<Smoother>,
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

/// `[[variants]]`: footmark's own INS (`gamma`, `detector`, `ekf`, `smoother`: an
/// [`footmark_ins::spec::InsSpec`]) or an external trajectory (`trajectory`, `format`,
/// `frame`, `clock`, `clock_offset_s`, `rate_hz`, `topic`).
#[derive(Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawVariant {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<ThresholdSpec>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "detector_opt_de",
        serialize_with = "detector_opt_ser"
    )]
    pub detector: Option<Detector>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "ekf_spec_opt_de",
        serialize_with = "ekf_opt_ser"
    )]
    pub ekf: Option<EkfSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoother: Option<Smoother>,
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

/// A detector as its preset name when it is one, else its table.
fn detector_ser<S: serde::Serializer>(d: &Detector, s: S) -> Result<S::Ok, S::Error> {
    match detector_preset_name(d) {
        Some(n) => s.serialize_str(n),
        None => d.serialize(s),
    }
}

fn detector_opt_ser<S: serde::Serializer>(d: &Option<Detector>, s: S) -> Result<S::Ok, S::Error> {
    match d {
        Some(d) => detector_ser(d, s),
        None => s.serialize_none(),
    }
}

/// An EKF as its preset name when nothing overrides it, else its table.
fn ekf_ser<S: serde::Serializer>(e: &EkfSpec, s: S) -> Result<S::Ok, S::Error> {
    if e.is_bare_preset() {
        s.serialize_str(e.preset.name())
    } else {
        e.serialize(s)
    }
}

fn ekf_opt_ser<S: serde::Serializer>(e: &Option<EkfSpec>, s: S) -> Result<S::Ok, S::Error> {
    match e {
        Some(e) => ekf_ser(e, s),
        None => s.serialize_none(),
    }
}

/// How a campaign result writes and reads an INS variant: as the manifest spells it
/// (`detector`, `gamma`, `ekf`, and `smoother` when not `none`), then the full `spec`
/// (every number). Reading prefers `spec`; files without it (results.json versions 1 to
/// 3) are read from the short fields, a missing `ekf` being the paper's filter (their
/// default).
pub(crate) mod ins_variant {
    use super::*;
    use footmark_ins::spec::{ekf_spec_de, InsSpec};

    #[derive(Serialize)]
    struct Out<'a> {
        #[serde(serialize_with = "detector_ser")]
        detector: &'a Detector,
        gamma: &'a ThresholdSpec,
        #[serde(serialize_with = "ekf_ser")]
        ekf: &'a EkfSpec,
        #[serde(skip_serializing_if = "is_none_smoother")]
        smoother: Smoother,
        spec: &'a InsSpec,
    }

    fn is_none_smoother(s: &Smoother) -> bool {
        *s == Smoother::None
    }

    fn paper_ekf() -> EkfSpec {
        EkfSpec::preset(footmark_ins::ekf::EkfPreset::Paper)
    }

    #[derive(Deserialize)]
    struct In {
        #[serde(
            default = "Detector::paper",
            deserialize_with = "footmark_ins::spec::detector_de"
        )]
        detector: Detector,
        gamma: ThresholdSpec,
        #[serde(default = "paper_ekf", deserialize_with = "ekf_spec_de")]
        ekf: EkfSpec,
        #[serde(default)]
        smoother: Smoother,
        #[serde(default)]
        spec: Option<InsSpec>,
    }

    pub fn serialize<S: serde::Serializer>(spec: &InsSpec, s: S) -> Result<S::Ok, S::Error> {
        Out {
            detector: &spec.detector,
            gamma: &spec.threshold,
            ekf: &spec.ekf,
            smoother: spec.smoother,
            spec,
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<InsSpec, D::Error> {
        let i = In::deserialize(d)?;
        Ok(i.spec.unwrap_or(InsSpec {
            detector: i.detector,
            threshold: i.gamma,
            ekf: i.ekf,
            smoother: i.smoother,
        }))
    }
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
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
            format: <RawManifest as footmark_core::format::Format>::FORMAT.into(),
            version: <RawManifest as footmark_core::format::Format>::VERSION,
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
