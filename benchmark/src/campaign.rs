//! The campaign manifest (TOML, `format = "footmark-campaign"`, `version = 1`): subjects
//! with their thresholds and classifier models, trials (IMU file, trigger file, marker
//! visit sequence, motion), the marker map, the INS variants and the frame alignments.
//! docs/campaign.md documents every field. Relative paths are relative to the manifest.

use crate::align::FrameAlignment;
use crate::error::BenchError;
use crate::triggers::ClockMode;
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The manifest format version this library reads.
pub const MANIFEST_VERSION: u32 = 1;
/// The value of the manifest's `format` key.
pub const MANIFEST_FORMAT: &str = "footmark-campaign";

/// The paper's visit sequence on the hallway: out and back over six markers.
pub use footmark_core::hallway::VISITS as HALLWAY_VISITS;

/// The motion of a trial (the rows of the paper's Table II): the project's one
/// [`Motion`](footmark_core::Motion); a trial is one of
/// [`Motion::TRIALS`](footmark_core::Motion::TRIALS) (walking, running, run_walk), checked
/// when the campaign runs.
pub use footmark_core::motion::Motion;

/// Which zero-velocity detector a variant uses (parameters in footmark-ins).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DetectorChoice {
    /// SHOE with the paper's parameters (W = 5, sigma_a = 0.01, sigma_w = 0.00174).
    Paper,
    /// pyshoe's block SHOE settings.
    Pyshoe,
    /// ARED with the paper's window and noise values.
    Ared,
    /// AMVD with the paper's window and noise values.
    Amvd,
    /// MBGTD with the paper's window and noise values.
    Mbgtd,
}

/// Which EKF settings a variant uses (from footmark-ins).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EkfChoice {
    /// `EkfConfig::paper()`.
    #[default]
    Paper,
    /// `EkfConfig::pyshoe()`.
    Pyshoe,
}

/// The threshold of a variant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GammaChoice {
    /// The subject's `gamma_walk`.
    Walk,
    /// The subject's `gamma_run`.
    Run,
    /// The adaptive threshold: the subject's classifier picks `gamma_walk` or `gamma_run`
    /// per sample (mean filter w_s, threshold 0.2 as the paper).
    Adapt,
    /// The true motion of each marker segment picks `gamma_walk` or `gamma_run` (segments
    /// between trigger presses): the adaptive threshold with a perfect classifier, a
    /// diagnostic bound for `gamma_adapt`. Needs the triggers on the IMU clock
    /// (`clock = "same"`).
    Oracle,
    /// One fixed threshold for every subject (dimensionless detector statistic).
    Fixed(f64),
}

/// An INS variant: a detector, a threshold rule and EKF settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Variant {
    /// Column name (`gamma_walk`, `gamma_run`, `gamma_adapt` for Table II).
    pub name: String,
    /// Detector.
    pub detector: DetectorChoice,
    /// Threshold.
    pub gamma: GammaChoice,
    /// EKF settings.
    pub ekf: EkfChoice,
}

/// A subject: thresholds and the optional classifier model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Subject {
    /// Subject id.
    pub id: String,
    /// Walking threshold gamma_walk (dimensionless SHOE statistic).
    pub gamma_walk: f64,
    /// Running threshold gamma_run.
    pub gamma_run: f64,
    /// Classifier model file (footmark-ins `classify::Model` JSON), needed by `adapt`.
    pub model: Option<PathBuf>,
}

/// Where a trial's marker times come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// The project's layout: an IMU file (CSV or .mat) and a trigger file.
    #[default]
    Footmark,
    /// pyshoe's hallway `processed_data.mat`: `imu`, `ts`, `gt` (marker positions [m])
    /// and `gt_idx` (the sample index of each marker visit); no trigger file, no map.
    PyshoeHallway,
}

/// One trial of the campaign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrialSpec {
    /// Trial id (unique).
    pub id: String,
    /// Subject id (one of the campaign's subjects).
    pub subject: String,
    /// Motion.
    pub motion: Motion,
    /// Layout of the files.
    pub layout: Layout,
    /// IMU file (resolved path).
    pub imu: PathBuf,
    /// Trigger file (resolved), for the footmark layout.
    pub triggers: Option<PathBuf>,
    /// Marker ids in visit order (one per trigger press).
    pub visits: Vec<u32>,
    /// How the trigger clock relates to the IMU clock.
    pub clock: ClockMode,
}

/// A loaded and validated campaign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Campaign {
    /// The manifest file.
    pub path: PathBuf,
    /// Campaign name.
    pub name: String,
    /// Marker positions [m] in the map (navigation) frame, z-up, by id.
    pub markers: BTreeMap<u32, Vector3<f64>>,
    /// The route the subjects follow, as an xy polyline [m] in the map frame.
    pub route: Option<Vec<[f64; 2]>>,
    /// Subjects by id.
    pub subjects: BTreeMap<String, Subject>,
    /// Trials in manifest order.
    pub trials: Vec<TrialSpec>,
    /// INS variants.
    pub variants: Vec<Variant>,
    /// Frame alignments to score with (the first is the headline one).
    pub alignments: Vec<FrameAlignment>,
    /// The variant whose trajectory estimates unknown trigger clocks.
    pub clock_reference: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    format: String,
    version: u32,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    map: Option<RawMap>,
    #[serde(default)]
    defaults: RawDefaults,
    #[serde(default)]
    subjects: Vec<RawSubject>,
    #[serde(default)]
    trials: Vec<RawTrial>,
    #[serde(default)]
    variants: Vec<RawVariant>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    #[serde(default)]
    file: Option<PathBuf>,
    #[serde(default)]
    markers: Vec<RawMarker>,
    #[serde(default)]
    route: Option<Vec<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMarker {
    id: u32,
    p_nav: [f64; 3],
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawDefaults {
    #[serde(default)]
    visits: Option<Vec<u32>>,
    #[serde(default)]
    clock: Option<ClockMode>,
    #[serde(default)]
    alignments: Option<Vec<String>>,
    #[serde(default)]
    detector: Option<DetectorChoice>,
    #[serde(default)]
    ekf: Option<EkfChoice>,
    #[serde(default)]
    clock_reference: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSubject {
    id: String,
    gamma_walk: f64,
    gamma_run: f64,
    #[serde(default)]
    model: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTrial {
    id: String,
    subject: String,
    motion: Motion,
    imu: PathBuf,
    #[serde(default)]
    triggers: Option<PathBuf>,
    #[serde(default)]
    visits: Option<Vec<u32>>,
    #[serde(default)]
    clock: Option<ClockMode>,
    #[serde(default)]
    layout: Layout,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariant {
    name: String,
    gamma: toml::Value,
    #[serde(default)]
    detector: Option<DetectorChoice>,
    #[serde(default)]
    ekf: Option<EkfChoice>,
}

/// Reads marker positions [m] (navigation frame, z-up) from a footmark-survey
/// `MarkerMap` JSON file: the translation of each marker's `t_nav_marker`.
pub fn read_map_json(path: &Path) -> Result<BTreeMap<u32, Vector3<f64>>, BenchError> {
    let map = footmark_survey::MarkerMap::load(path).map_err(|e| BenchError::Manifest {
        path: path.to_path_buf(),
        msg: format!("not a marker map: {e}"),
    })?;
    Ok(map
        .markers
        .iter()
        .map(|m| (m.id, m.t_nav_marker.translation.vector))
        .collect())
}

impl Campaign {
    /// Reads and validates a manifest. Errors name the manifest, the field (with its
    /// trial or subject) and, for TOML syntax, the line and column.
    pub fn load(path: &Path) -> Result<Self, BenchError> {
        let text = std::fs::read_to_string(path).map_err(|e| BenchError::io(path, e))?;
        Self::parse(&text, path)
    }

    /// Parses manifest text; `path` names it in errors and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, BenchError> {
        let raw: RawManifest = toml::from_str(text).map_err(|e| BenchError::Manifest {
            path: path.to_path_buf(),
            msg: toml_message(text, &e),
        })?;
        let field = |field: String, msg: String| BenchError::Field {
            path: path.to_path_buf(),
            field,
            msg,
        };
        if raw.format != MANIFEST_FORMAT {
            return Err(field(
                "format".into(),
                format!("expected \"{MANIFEST_FORMAT}\", found \"{}\"", raw.format),
            ));
        }
        if raw.version != MANIFEST_VERSION {
            return Err(field(
                "version".into(),
                format!(
                    "version {} is not supported (this footmark reads version {MANIFEST_VERSION})",
                    raw.version
                ),
            ));
        }
        let base = path.parent().unwrap_or(Path::new("")).to_path_buf();
        let resolve = |p: &Path| -> PathBuf {
            if p.is_absolute() {
                p.to_path_buf()
            } else {
                base.join(p)
            }
        };
        let must_exist = |name: String, p: &Path| -> Result<PathBuf, BenchError> {
            let r = resolve(p);
            if r.is_file() {
                Ok(r)
            } else {
                Err(BenchError::MissingFile {
                    path: path.to_path_buf(),
                    field: name,
                    file: r,
                })
            }
        };
        // map
        let mut markers = BTreeMap::new();
        let mut route = None;
        if let Some(map) = &raw.map {
            if let Some(f) = &map.file {
                let p = must_exist("map.file".into(), f)?;
                markers = read_map_json(&p)?;
            }
            for (i, m) in map.markers.iter().enumerate() {
                if !m.p_nav.iter().all(|v| v.is_finite()) {
                    return Err(field(
                        format!("map.markers[{i}].p_nav"),
                        "not finite".into(),
                    ));
                }
                if markers.insert(m.id, Vector3::from(m.p_nav)).is_some() {
                    return Err(field(
                        format!("map.markers[{i}].id"),
                        format!("marker {} is defined twice", m.id),
                    ));
                }
            }
            if let Some(r) = &map.route {
                if r.len() < 2 || r.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(field(
                        "map.route".into(),
                        "needs at least 2 finite [x, y] points".into(),
                    ));
                }
                route = Some(r.clone());
            }
        }
        // subjects
        let mut subjects = BTreeMap::new();
        for (i, s) in raw.subjects.iter().enumerate() {
            for (name, g) in [("gamma_walk", s.gamma_walk), ("gamma_run", s.gamma_run)] {
                if !(g.is_finite() && g > 0.0) {
                    return Err(field(
                        format!("subjects[{i}] ('{}').{name}", s.id),
                        format!("must be a positive number, found {g}"),
                    ));
                }
            }
            let model = match &s.model {
                Some(m) => Some(must_exist(format!("subjects[{i}] ('{}').model", s.id), m)?),
                None => None,
            };
            let sub = Subject {
                id: s.id.clone(),
                gamma_walk: s.gamma_walk,
                gamma_run: s.gamma_run,
                model,
            };
            if subjects.insert(s.id.clone(), sub).is_some() {
                return Err(field(
                    format!("subjects[{i}].id"),
                    format!("subject '{}' is defined twice", s.id),
                ));
            }
        }
        // variants
        let det = raw.defaults.detector.unwrap_or(DetectorChoice::Paper);
        let ekf = raw.defaults.ekf.unwrap_or_default();
        let mut variants = Vec::new();
        if raw.variants.is_empty() {
            for (name, gamma) in [
                ("gamma_walk", GammaChoice::Walk),
                ("gamma_run", GammaChoice::Run),
                ("gamma_adapt", GammaChoice::Adapt),
            ] {
                if gamma == GammaChoice::Adapt && subjects.values().any(|s| s.model.is_none()) {
                    continue;
                }
                variants.push(Variant {
                    name: name.into(),
                    detector: det,
                    gamma,
                    ekf,
                });
            }
        }
        for (i, v) in raw.variants.iter().enumerate() {
            let gamma = match &v.gamma {
                toml::Value::String(s) if s == "walk" => GammaChoice::Walk,
                toml::Value::String(s) if s == "run" => GammaChoice::Run,
                toml::Value::String(s) if s == "adapt" => GammaChoice::Adapt,
                toml::Value::String(s) if s == "oracle" => GammaChoice::Oracle,
                toml::Value::Float(g) if g.is_finite() && *g > 0.0 => GammaChoice::Fixed(*g),
                toml::Value::Integer(g) if *g > 0 => GammaChoice::Fixed(*g as f64),
                other => {
                    return Err(field(
                        format!("variants[{i}] ('{}').gamma", v.name),
                        format!(
                        "expected \"walk\", \"run\", \"adapt\", \"oracle\" or a positive number, found {other}"
                    ),
                    ))
                }
            };
            if gamma == GammaChoice::Adapt {
                if let Some(s) = subjects.values().find(|s| s.model.is_none()) {
                    return Err(field(
                        format!("variants[{i}] ('{}').gamma", v.name),
                        format!("\"adapt\" needs a classifier model for every subject; subject '{}' has none", s.id),
                    ));
                }
            }
            if variants.iter().any(|x: &Variant| x.name == v.name) {
                return Err(field(
                    format!("variants[{i}].name"),
                    format!("variant '{}' is defined twice", v.name),
                ));
            }
            variants.push(Variant {
                name: v.name.clone(),
                detector: v.detector.unwrap_or(det),
                gamma,
                ekf: v.ekf.unwrap_or(ekf),
            });
        }
        if variants.is_empty() {
            return Err(field("variants".into(), "no INS variant to run".into()));
        }
        // alignments
        let mut alignments = Vec::new();
        for (i, a) in raw
            .defaults
            .alignments
            .clone()
            .unwrap_or_else(|| vec!["causal".into(), "umeyama-2d".into()])
            .iter()
            .enumerate()
        {
            let al = FrameAlignment::parse(a).ok_or_else(|| {
                field(
                    format!("defaults.alignments[{i}]"),
                    format!("expected \"causal\" or \"umeyama-2d\", found \"{a}\""),
                )
            })?;
            if !alignments.contains(&al) {
                alignments.push(al);
            }
        }
        if alignments.is_empty() {
            return Err(field("defaults.alignments".into(), "is empty".into()));
        }
        let clock_reference = match &raw.defaults.clock_reference {
            Some(c) => {
                if !variants.iter().any(|v| &v.name == c) {
                    return Err(field(
                        "defaults.clock_reference".into(),
                        format!("no variant named '{c}'"),
                    ));
                }
                c.clone()
            }
            None => variants
                .iter()
                .find(|v| v.gamma == GammaChoice::Adapt)
                .unwrap_or(&variants[0])
                .name
                .clone(),
        };
        // trials
        let default_visits = raw
            .defaults
            .visits
            .clone()
            .unwrap_or_else(|| HALLWAY_VISITS.to_vec());
        let default_clock = raw.defaults.clock.unwrap_or(ClockMode::Same);
        let mut trials: Vec<TrialSpec> = Vec::new();
        for (i, t) in raw.trials.iter().enumerate() {
            let at = |f: &str| format!("trials[{i}] ('{}').{f}", t.id);
            if trials.iter().any(|x| x.id == t.id) {
                return Err(field(
                    format!("trials[{i}].id"),
                    format!("trial '{}' is defined twice", t.id),
                ));
            }
            if !subjects.contains_key(&t.subject) {
                return Err(field(
                    at("subject"),
                    format!(
                        "no subject '{}' (subjects: {})",
                        t.subject,
                        subjects.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let imu = must_exist(at("imu"), &t.imu)?;
            let visits = t.visits.clone().unwrap_or_else(|| default_visits.clone());
            let triggers = match t.layout {
                Layout::Footmark => {
                    let Some(tr) = &t.triggers else {
                        return Err(field(
                            at("triggers"),
                            "missing (the footmark layout needs a trigger file)".into(),
                        ));
                    };
                    if visits.len() < 2 {
                        return Err(field(
                            at("visits"),
                            format!("needs at least 2 visits, found {}", visits.len()),
                        ));
                    }
                    if let Some(id) = visits.iter().find(|id| !markers.contains_key(id)) {
                        return Err(field(
                            at("visits"),
                            format!(
                                "marker {id} is not in the map (map has {})",
                                known(&markers)
                            ),
                        ));
                    }
                    Some(must_exist(at("triggers"), tr)?)
                }
                Layout::PyshoeHallway => None,
            };
            trials.push(TrialSpec {
                id: t.id.clone(),
                subject: t.subject.clone(),
                motion: t.motion,
                layout: t.layout,
                imu,
                triggers,
                visits,
                clock: t.clock.unwrap_or(default_clock),
            });
        }
        if trials.is_empty() {
            return Err(field("trials".into(), "the campaign has no trials".into()));
        }
        Ok(Campaign {
            path: path.to_path_buf(),
            name: raw.name.unwrap_or_else(|| "campaign".into()),
            markers,
            route,
            subjects,
            trials,
            variants,
            alignments,
            clock_reference,
        })
    }
}

/// The ids of a map, comma-separated ("none" when empty).
pub(crate) fn known(markers: &BTreeMap<u32, Vector3<f64>>) -> String {
    if markers.is_empty() {
        "none".into()
    } else {
        markers
            .keys()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(", ")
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
    /// Inline markers [m] by id, map frame.
    pub markers: BTreeMap<u32, Vector3<f64>>,
    /// Route polyline [m].
    pub route: Option<Vec<[f64; 2]>>,
    /// (id, gamma_walk, gamma_run, model file).
    pub subjects: Vec<(String, f64, f64, Option<PathBuf>)>,
    /// (id, subject, motion, imu, triggers).
    pub trials: Vec<(String, String, Motion, PathBuf, PathBuf)>,
    /// Default trigger clock handling.
    pub clock: ClockMode,
}

impl ManifestWriter {
    /// The manifest as TOML text (deterministic: fields in a fixed order).
    pub fn to_toml(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let q = |p: &Path| toml::Value::String(p.to_string_lossy().into_owned()).to_string();
        let qs = |p: &str| toml::Value::String(p.to_string()).to_string();
        let _ = writeln!(s, "# footmark campaign manifest (docs/campaign.md)");
        let _ = writeln!(s, "format = \"{MANIFEST_FORMAT}\"");
        let _ = writeln!(s, "version = {MANIFEST_VERSION}");
        let _ = writeln!(s, "name = {}", qs(&self.name));
        let _ = writeln!(s, "\n[defaults]");
        let v: Vec<String> = HALLWAY_VISITS.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(s, "visits = [{}]", v.join(", "));
        let clock = match self.clock {
            ClockMode::Same => "same",
            ClockMode::EstimateOffset => "estimate-offset",
            ClockMode::EstimateDrift => "estimate-drift",
        };
        let _ = writeln!(s, "clock = \"{clock}\"");
        let _ = writeln!(s, "\n[map]");
        if let Some(f) = &self.map_file {
            let _ = writeln!(s, "file = {}", q(f));
        }
        if let Some(r) = &self.route {
            let pts: Vec<String> = r
                .iter()
                .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
                .collect();
            let _ = writeln!(s, "route = [{}]", pts.join(", "));
        }
        for (id, p) in &self.markers {
            let _ = writeln!(
                s,
                "\n[[map.markers]]\nid = {id}\np_nav = [{:?}, {:?}, {:?}]",
                p.x, p.y, p.z
            );
        }
        for (id, gw, gr, model) in &self.subjects {
            let _ = writeln!(
                s,
                "\n[[subjects]]\nid = {}\ngamma_walk = {gw:?}\ngamma_run = {gr:?}",
                qs(id)
            );
            if let Some(m) = model {
                let _ = writeln!(s, "model = {}", q(m));
            }
        }
        for (id, sub, motion, imu, trig) in &self.trials {
            let _ = writeln!(
                s,
                "\n[[trials]]\nid = {}\nsubject = {}\nmotion = \"{}\"\nimu = {}\ntriggers = {}",
                qs(id),
                qs(sub),
                motion.name(),
                q(imu),
                q(trig)
            );
        }
        s
    }
}

/// A TOML parse error on one line: `line L, column C: cause` (toml's own text spans
/// several lines with a snippet of the file).
pub(crate) fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let cause = e.message().trim_end().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text.as_bytes()[..span.start.min(text.len())];
            let line = 1 + before.iter().filter(|&&c| c == b'\n').count();
            let col = 1 + before.iter().rev().take_while(|&&c| c != b'\n').count();
            format!("line {line}, column {col}: {cause}")
        }
        None => cause,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (tempfile::TempDir, PathBuf) {
        let d = tempfile::tempdir().unwrap();
        for f in ["a.csv", "a-trig.csv", "m1.json"] {
            std::fs::write(d.path().join(f), "x").unwrap();
        }
        let p = d.path().join("campaign.toml");
        (d, p)
    }

    fn writer() -> ManifestWriter {
        let markers: BTreeMap<u32, Vector3<f64>> = footmark_core::hallway::MARKERS
            .iter()
            .enumerate()
            .map(|(i, p)| (i as u32 + 1, *p))
            .collect();
        ManifestWriter {
            name: "test".into(),
            map_file: None,
            markers,
            route: Some(vec![[0.0, 0.0], [50.0, 0.0], [50.0, -20.0]]),
            subjects: vec![("s1".into(), 1.0e5, 6.0e5, Some("m1.json".into()))],
            trials: vec![(
                "t1".into(),
                "s1".into(),
                Motion::RunWalk,
                "a.csv".into(),
                "a-trig.csv".into(),
            )],
            clock: ClockMode::EstimateOffset,
        }
    }

    #[test]
    fn written_manifest_round_trips() {
        let (d, p) = setup();
        let w = writer();
        std::fs::write(&p, w.to_toml()).unwrap();
        let c = Campaign::load(&p).unwrap();
        assert_eq!(c.markers, w.markers);
        assert_eq!(c.route, w.route);
        assert_eq!(c.trials.len(), 1);
        let t = &c.trials[0];
        assert_eq!(t.motion, Motion::RunWalk);
        assert_eq!(t.imu, d.path().join("a.csv"));
        assert_eq!(t.visits, HALLWAY_VISITS.to_vec());
        assert_eq!(t.clock, ClockMode::EstimateOffset);
        let names: Vec<_> = c.variants.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["gamma_walk", "gamma_run", "gamma_adapt"]);
        assert_eq!(c.clock_reference, "gamma_adapt");
        assert_eq!(
            c.alignments,
            [FrameAlignment::Causal, FrameAlignment::Umeyama2d]
        );
        assert_eq!(c.subjects["s1"].model, Some(d.path().join("m1.json")));
    }

    #[test]
    fn clear_errors() {
        let (d, p) = setup();
        let good = writer().to_toml();
        let check = |text: &str, expect: &str| {
            let e = Campaign::parse(text, &p).unwrap_err().to_string();
            assert!(
                e.contains(expect),
                "got: {e}\nexpected to contain: {expect}"
            );
            assert!(e.starts_with(&p.display().to_string()), "{e}");
        };
        check(
            &good.replace("version = 1", "version = 7"),
            "version: version 7 is not supported (this footmark reads version 1)",
        );
        check(
            &good.replace("imu = \"a.csv\"", "imu = \"missing.csv\""),
            &format!(
                "trials[0] ('t1').imu: file not found: {}",
                d.path().join("missing.csv").display()
            ),
        );
        check(
            &good.replace("subject = \"s1\"", "subject = \"s9\""),
            "trials[0] ('t1').subject: no subject 's9' (subjects: s1)",
        );
        check(
            &good.replace("gamma_run = 600000.0", "gamma_run = -1.0"),
            "subjects[0] ('s1').gamma_run: must be a positive number, found -1",
        );
        check(
            &good.replace("motion = \"run_walk\"", "motion = \"crawl\""),
            "unknown variant `crawl`",
        );
        check(
            &good.replace("visits = [1, 2", "visits = [9, 2"),
            "trials[0] ('t1').visits: marker 9 is not in the map (map has 1, 2, 3, 4, 5, 6)",
        );
        check(&good.replace("name = ", "nmae = "), "unknown field `nmae`");
        check(
            &format!(
                "{good}\n[[variants]]\nname = \"x\"\ngamma = \"fast\"\n"
            ),
            "variants[0] ('x').gamma: expected \"walk\", \"run\", \"adapt\", \"oracle\" or a positive number, found \"fast\"",
        );
    }
}
