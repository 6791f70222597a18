//! The campaign manifest (TOML, `format = "footmark-campaign"`, `version = 1`): subjects
//! with their thresholds and classifier models, trials (IMU file, trigger file, marker
//! visit sequence, motion), the marker map, the INS variants and the frame alignments.
//! docs/campaign.md documents every field. Relative paths are relative to the manifest.

use crate::align::FrameAlignment;
use crate::error::BenchError;
use crate::manifest::{
    toml_message, RawDefaults, RawManifest, RawMap, RawSubject, RawTrial, RawVariant,
};
pub use crate::manifest::{GroundTruth, Layout, ManifestWriter, TrajectoryClock};
use crate::triggers::ClockMode;
use footmark_ins::detect::Detector;
use footmark_ins::ekf::EkfPreset;
use footmark_io::{TrajFrame, TrajInFormat};
use nalgebra::{Vector2, Vector3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The paper's visit sequence on the hallway: out and back over six markers.
pub use footmark_core::hallway::VISITS as HALLWAY_VISITS;

/// The motion of a trial (the rows of the paper's Table II): the project's one
/// [`Motion`]; a trial is one of
/// [`Motion::TRIALS`](footmark_core::Motion::TRIALS) (walking, running, run_walk), checked
/// when the campaign runs.
pub use footmark_core::motion::Motion;

/// footmark's own INS in a campaign: the one INS specification of footmark-ins
/// ([`InsSpec`]; `gamma` spells its threshold, `detector`, `ekf`, `smoother` the rest).
pub use footmark_ins::spec::{EkfSpec, InsSpec, ThresholdSpec};

/// [`Campaign`]'s format tag, for messages.
const CAMPAIGN_TAG_FORMAT: &str =
    <crate::manifest::RawManifest as footmark_core::format::Format>::FORMAT;
/// [`Campaign`]'s format tag, for messages.
const CAMPAIGN_TAG_VERSION: u32 =
    <crate::manifest::RawManifest as footmark_core::format::Format>::VERSION;

/// An INS variant: footmark's own EKF run (an [`InsSpec`]) or an external trajectory read
/// from files. Serialises flat: `name` and the source's fields (an INS variant as the
/// manifest spells it, `detector`, `gamma`, `ekf`, `smoother`, plus the full `spec`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Variant {
    /// Column name (`gamma_walk`, `gamma_run`, `gamma_adapt` for Table II).
    pub name: String,
    /// Where the trajectory comes from.
    #[serde(flatten)]
    pub source: VariantSource,
}

/// Where a variant's trajectory comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum VariantSource {
    /// footmark's zero-velocity-aided EKF on the trial's IMU file.
    Ins(#[serde(with = "crate::manifest::ins_variant")] InsSpec),
    /// Another estimator's trajectory, one file per trial.
    External(ExternalTrajectory),
}

impl Variant {
    /// A footmark INS variant.
    pub fn ins(name: &str, spec: InsSpec) -> Self {
        Self {
            name: name.into(),
            source: VariantSource::Ins(spec),
        }
    }

    /// The INS specification of a footmark INS variant (None for external trajectories).
    pub fn spec(&self) -> Option<&InsSpec> {
        match &self.source {
            VariantSource::Ins(s) => Some(s),
            VariantSource::External(_) => None,
        }
    }

    /// The threshold rule of a footmark INS variant (None for external trajectories).
    pub fn gamma(&self) -> Option<&ThresholdSpec> {
        self.spec().map(|s| &s.threshold)
    }

    /// The external trajectory, when the variant is one.
    pub fn external(&self) -> Option<&ExternalTrajectory> {
        match &self.source {
            VariantSource::External(e) => Some(e),
            VariantSource::Ins(_) => None,
        }
    }
}

/// An external trajectory variant: one file per trial.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExternalTrajectory {
    /// Path pattern with `{trial}` standing for the trial id (resolved against the
    /// manifest's folder).
    pub trajectory: String,
    /// File layout (`None`: detected per file by footmark-ins' trajectory reader: `.tum`,
    /// `.csv`, `.mat`, else by the first data line).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub format: Option<TrajInFormat>,
    /// The file's frame (`None`: z-up, except pyshoe `.mat` files: pyshoe's output frame).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<TrajFrame>,
    /// Clock relation.
    pub clock: TrajectoryClock,
    /// Given offset \[s\]: `t_imu = t_file + clock_offset_s` (with `clock = "same"`).
    pub clock_offset_s: f64,
    /// Sample rate \[Hz\] for CSV files without a time column (time 0 at the first row).
    pub rate_hz: Option<f64>,
    /// The trajectory topic of a ROS bag (`None`: its only PoseStamped, Odometry or Path
    /// topic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub topic: Option<String>,
}

impl ExternalTrajectory {
    /// The file of trial `trial`.
    pub fn path_for(&self, trial: &str) -> PathBuf {
        PathBuf::from(self.trajectory.replace("{trial}", trial))
    }
}

/// How far \[m\] the length of `end_offset_m` and `end_distance_m` may differ when a
/// manifest gives both.
pub const END_AGREEMENT_M: f64 = 0.01;

/// A trial's known end point relative to its start (end-point ground truth).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EndPoint {
    /// Horizontal straight-line distance `d` \[m\] from the start to the end point, > 0.
    pub distance_m: f64,
    /// The end point `r` \[m\] in the start's frame when known: x along the initial
    /// heading (the direction of the first steps), y to its left (z-up); `|r| = d`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset_m: Option<[f64; 2]>,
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
    /// What the trial is scored against.
    #[serde(skip_serializing_if = "is_markers")]
    pub ground_truth: GroundTruth,
    /// Length of the walked route \[m\] (loop and end-point ground truth), when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub route_length_m: Option<f64>,
    /// The known end point (end-point ground truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_point: Option<EndPoint>,
    /// IMU sample rate \[Hz\] for an IMU file without a time column.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// The footprint file (resolved; footprint ground truth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub footprints: Option<PathBuf>,
    /// Footprint ground truth: the causal alignment's heading runs from footprint 0 to
    /// this footprint (default [`crate::footprints::DEFAULT_ALIGN_FOOTPRINT`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub align_footprint: Option<usize>,
}

fn is_markers(g: &GroundTruth) -> bool {
    *g == GroundTruth::Markers
}

/// A loaded and validated campaign.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Campaign {
    /// The manifest file.
    pub path: PathBuf,
    /// Campaign name.
    pub name: String,
    /// Marker positions \[m\] in the map (navigation) frame, z-up, by id.
    pub markers: BTreeMap<u32, Vector3<f64>>,
    /// The route the subjects follow, as an xy polyline \[m\] in the map frame.
    pub route: Option<Vec<[f64; 2]>>,
    /// Subjects by id.
    pub subjects: BTreeMap<String, Subject>,
    /// Trials in manifest order.
    pub trials: Vec<TrialSpec>,
    /// INS variants.
    pub variants: Vec<Variant>,
    /// Frame alignments to score with (the first is the headline one).
    pub alignments: Vec<FrameAlignment>,
    /// The variant whose trajectory estimates unknown trigger clocks (and the clocks of
    /// external trajectories with `clock = "estimate-offset"`).
    pub clock_reference: String,
    /// The default detector (`defaults.detector`): it finds the leading and trailing
    /// stand-still of loop trials and the stances of footprint trials.
    pub detector: Detector,
}

/// Reads marker positions \[m\] (navigation frame, z-up) from a footmark-survey
/// `MarkerMap` JSON file: the translation of each marker's `t_nav_marker`.
pub fn read_map_json(path: &Path) -> Result<BTreeMap<u32, Vector3<f64>>, BenchError> {
    let map = footmark_survey::MarkerMap::load(path)?;
    Ok(map
        .markers
        .iter()
        .map(|m| (m.id, m.t_nav_marker.translation.vector))
        .collect())
}

/// Paths and error context of one manifest being parsed.
struct Ctx<'a> {
    path: &'a Path,
    base: PathBuf,
}

impl Ctx<'_> {
    fn field(&self, field: impl Into<String>, msg: impl Into<String>) -> BenchError {
        BenchError::Field {
            path: self.path.to_path_buf(),
            field: field.into(),
            msg: msg.into(),
        }
    }

    fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }

    fn must_exist(&self, field: String, p: &Path) -> Result<PathBuf, BenchError> {
        let r = self.resolve(p);
        if r.is_file() {
            Ok(r)
        } else {
            Err(BenchError::MissingFile {
                path: self.path.to_path_buf(),
                field,
                file: r,
            })
        }
    }

    fn positive(&self, field: String, v: Option<f64>) -> Result<Option<f64>, BenchError> {
        match v {
            Some(x) if !(x.is_finite() && x > 0.0) => {
                Err(self.field(field, format!("must be a positive number, found {x}")))
            }
            _ => Ok(v),
        }
    }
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
        let cx = Ctx {
            path,
            base: path.parent().unwrap_or(Path::new("")).to_path_buf(),
        };
        check_header(&cx, &raw)?;
        let (markers, route) = parse_map(&cx, raw.map.as_ref())?;
        let subjects = parse_subjects(&cx, &raw.subjects)?;
        let variants = parse_variants(&cx, &raw.defaults, &raw.variants, &subjects)?;
        let alignments = parse_alignments(&cx, &raw.defaults)?;
        let clock_reference = parse_clock_reference(&cx, &raw.defaults, &variants)?;
        let trials = parse_trials(&cx, &raw, &markers, &subjects)?;
        check_external_files(&cx, &variants, &trials)?;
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
            detector: raw.defaults.detector.unwrap_or_else(Detector::paper),
        })
    }

    /// The ground truth of the campaign's trials (all trials share one).
    pub fn ground_truth(&self) -> GroundTruth {
        self.trials
            .first()
            .map(|t| t.ground_truth)
            .unwrap_or_default()
    }
}

fn check_header(cx: &Ctx, raw: &RawManifest) -> Result<(), BenchError> {
    if raw.format != <crate::manifest::RawManifest as footmark_core::format::Format>::FORMAT {
        return Err(cx.field(
            "format",
            format!(
                "expected \"{CAMPAIGN_TAG_FORMAT}\", found \"{}\"",
                raw.format
            ),
        ));
    }
    if raw.version != <crate::manifest::RawManifest as footmark_core::format::Format>::VERSION {
        return Err(cx.field(
            "version",
            format!(
                "version {} is not supported (this footmark reads version {CAMPAIGN_TAG_VERSION})",
                raw.version
            ),
        ));
    }
    Ok(())
}

type Markers = BTreeMap<u32, Vector3<f64>>;
/// An xy polyline \[m\], map frame.
type Route = Vec<[f64; 2]>;

fn parse_map(cx: &Ctx, map: Option<&RawMap>) -> Result<(Markers, Option<Route>), BenchError> {
    let mut markers = BTreeMap::new();
    let Some(map) = map else {
        return Ok((markers, None));
    };
    if let Some(f) = &map.file {
        markers = read_map_json(&cx.must_exist("map.file".into(), f)?)?;
    }
    for (i, m) in map.markers.iter().enumerate() {
        if !m.p_nav.iter().all(|v| v.is_finite()) {
            return Err(cx.field(format!("map.markers[{i}].p_nav"), "not finite"));
        }
        if markers.insert(m.id, Vector3::from(m.p_nav)).is_some() {
            return Err(cx.field(
                format!("map.markers[{i}].id"),
                format!("marker {} is defined twice", m.id),
            ));
        }
    }
    if let Some(r) = &map.route {
        if r.len() < 2 || r.iter().flatten().any(|v| !v.is_finite()) {
            return Err(cx.field("map.route", "needs at least 2 finite [x, y] points"));
        }
    }
    Ok((markers, map.route.clone()))
}

fn parse_subjects(cx: &Ctx, raw: &[RawSubject]) -> Result<BTreeMap<String, Subject>, BenchError> {
    let mut subjects = BTreeMap::new();
    for (i, s) in raw.iter().enumerate() {
        for (name, g) in [("gamma_walk", s.gamma_walk), ("gamma_run", s.gamma_run)] {
            cx.positive(format!("subjects[{i}] ('{}').{name}", s.id), Some(g))?;
        }
        let model = match &s.model {
            Some(m) => Some(cx.must_exist(format!("subjects[{i}] ('{}').model", s.id), m)?),
            None => None,
        };
        let sub = Subject {
            id: s.id.clone(),
            gamma_walk: s.gamma_walk,
            gamma_run: s.gamma_run,
            model,
        };
        if subjects.insert(s.id.clone(), sub).is_some() {
            return Err(cx.field(
                format!("subjects[{i}].id"),
                format!("subject '{}' is defined twice", s.id),
            ));
        }
    }
    Ok(subjects)
}

/// The default variants when the manifest names none: the paper's gamma_walk, gamma_run
/// and, when every subject has a classifier, gamma_adapt, with the paper's filter
/// (`ekf = "paper"`) unless `[defaults]` names another.
fn default_variants(d: &RawDefaults, subjects: &BTreeMap<String, Subject>) -> Vec<Variant> {
    let all_models = subjects.values().all(|s| s.model.is_some());
    [
        ("gamma_walk", "walk"),
        ("gamma_run", "run"),
        ("gamma_adapt", "adapt"),
    ]
    .into_iter()
    .filter(|(_, g)| *g != "adapt" || all_models)
    .filter_map(|(name, g)| {
        let threshold = ThresholdSpec::parse(g).ok()?;
        Some(Variant::ins(
            name,
            InsSpec {
                detector: d.detector.unwrap_or_else(Detector::paper),
                threshold,
                ekf: d.ekf.unwrap_or(EkfSpec::preset(EkfPreset::Paper)),
                smoother: d.smoother.unwrap_or_default(),
            },
        ))
    })
    .collect()
}

fn parse_variants(
    cx: &Ctx,
    d: &RawDefaults,
    raw: &[RawVariant],
    subjects: &BTreeMap<String, Subject>,
) -> Result<Vec<Variant>, BenchError> {
    let mut variants = if raw.is_empty() {
        default_variants(d, subjects)
    } else {
        Vec::new()
    };
    for (i, v) in raw.iter().enumerate() {
        let at = |f: &str| format!("variants[{i}] ('{}').{f}", v.name);
        if variants.iter().any(|x| x.name == v.name) {
            return Err(cx.field(
                format!("variants[{i}].name"),
                format!("variant '{}' is defined twice", v.name),
            ));
        }
        let source = match (&v.gamma, &v.trajectory) {
            (Some(g), None) => {
                VariantSource::Ins(parse_ins_variant(cx, d, v, g.clone(), &at, subjects)?)
            }
            (None, Some(pattern)) => VariantSource::External(parse_external(cx, v, pattern, &at)?),
            (Some(_), Some(_)) => {
                return Err(cx.field(
                    at("trajectory"),
                    "a variant is footmark's INS (`gamma`) or an external trajectory (`trajectory`), not both",
                ))
            }
            (None, None) => {
                return Err(cx.field(
                    at("gamma"),
                    "missing: give `gamma` (footmark's INS) or `trajectory` (an external estimate)",
                ))
            }
        };
        variants.push(Variant {
            name: v.name.clone(),
            source,
        });
    }
    if variants.is_empty() {
        return Err(cx.field("variants", "no INS variant to run"));
    }
    Ok(variants)
}

fn parse_ins_variant(
    cx: &Ctx,
    d: &RawDefaults,
    v: &RawVariant,
    gamma: ThresholdSpec,
    at: &dyn Fn(&str) -> String,
    subjects: &BTreeMap<String, Subject>,
) -> Result<InsSpec, BenchError> {
    let external_keys = [
        ("format", v.format.is_some()),
        ("frame", v.frame.is_some()),
        ("clock", v.clock.is_some()),
        ("clock_offset_s", v.clock_offset_s.is_some()),
        ("rate_hz", v.rate_hz.is_some()),
        ("topic", v.topic.is_some()),
    ];
    if let Some((k, _)) = external_keys.iter().find(|(_, set)| *set) {
        return Err(cx.field(at(k), "only for external trajectories (`trajectory = ...`)"));
    }
    match &gamma {
        t if t.is_subject_adaptive() => {
            if let Some(s) = subjects.values().find(|s| s.model.is_none()) {
                return Err(cx.field(
                    at("gamma"),
                    format!(
                        "\"adapt\" needs a classifier model for every subject; subject '{}' has none",
                        s.id
                    ),
                ));
            }
        }
        ThresholdSpec::Adaptive(_) => {
            return Err(cx.field(
                at("gamma"),
                "a campaign's adaptive threshold is the subjects' (`gamma = \"adapt\"`, models and gammas in [[subjects]])",
            ))
        }
        ThresholdSpec::Flags(_) | ThresholdSpec::StoredFlags(_) | ThresholdSpec::StoredGamma => {
            return Err(cx.field(
                at("gamma"),
                "given or stored flags and stored thresholds are per-recording settings, not a campaign variant's",
            ))
        }
        _ => {}
    }
    let spec = InsSpec {
        detector: v.detector.or(d.detector).unwrap_or_else(Detector::paper),
        threshold: gamma,
        ekf: v.ekf.or(d.ekf).unwrap_or_default(),
        smoother: v.smoother.or(d.smoother).unwrap_or_default(),
    };
    spec.ekf_config()
        .map_err(|e| cx.field(at("ekf"), e.to_string()))?;
    Ok(spec)
}

fn parse_external(
    cx: &Ctx,
    v: &RawVariant,
    pattern: &str,
    at: &dyn Fn(&str) -> String,
) -> Result<ExternalTrajectory, BenchError> {
    if let Some(k) = [
        ("detector", v.detector.is_some()),
        ("ekf", v.ekf.is_some()),
        ("smoother", v.smoother.is_some()),
    ]
    .iter()
    .find(|(_, set)| *set)
    {
        return Err(cx.field(at(k.0), "only for footmark's INS variants (`gamma = ...`)"));
    }
    if !pattern.contains("{trial}") {
        return Err(cx.field(
            at("trajectory"),
            format!("\"{pattern}\" has no {{trial}}: one file per trial is needed"),
        ));
    }
    let clock = v.clock.unwrap_or_default();
    if clock == TrajectoryClock::EstimateOffset && v.clock_offset_s.is_some() {
        return Err(cx.field(
            at("clock_offset_s"),
            "a given offset and clock = \"estimate-offset\" exclude each other",
        ));
    }
    if let Some(o) = v.clock_offset_s.filter(|o| !o.is_finite()) {
        return Err(cx.field(at("clock_offset_s"), format!("not finite: {o}")));
    }
    Ok(ExternalTrajectory {
        trajectory: cx
            .resolve(Path::new(pattern))
            .to_string_lossy()
            .into_owned(),
        format: v.format,
        frame: v.frame,
        clock,
        clock_offset_s: v.clock_offset_s.unwrap_or(0.0),
        rate_hz: cx.positive(at("rate_hz"), v.rate_hz)?,
        topic: v.topic.clone(),
    })
}

fn parse_alignments(cx: &Ctx, d: &RawDefaults) -> Result<Vec<FrameAlignment>, BenchError> {
    let given = d
        .alignments
        .clone()
        .unwrap_or_else(|| vec![FrameAlignment::Causal, FrameAlignment::Umeyama2d]);
    let mut alignments = Vec::new();
    for a in given {
        if !alignments.contains(&a) {
            alignments.push(a);
        }
    }
    if alignments.is_empty() {
        return Err(cx.field("defaults.alignments", "is empty"));
    }
    Ok(alignments)
}

/// The named reference, else the adaptive variant, else the first footmark INS variant,
/// else the first variant. It must not itself need a reference for its clock.
fn parse_clock_reference(
    cx: &Ctx,
    d: &RawDefaults,
    variants: &[Variant],
) -> Result<String, BenchError> {
    let chosen = match &d.clock_reference {
        Some(c) => variants.iter().find(|v| &v.name == c).ok_or_else(|| {
            cx.field(
                "defaults.clock_reference",
                format!("no variant named '{c}'"),
            )
        })?,
        None => variants
            .iter()
            .find(|v| v.gamma().is_some_and(ThresholdSpec::is_subject_adaptive))
            .or_else(|| variants.iter().find(|v| v.gamma().is_some()))
            .unwrap_or(&variants[0]),
    };
    if chosen.external().map(|e| e.clock) == Some(TrajectoryClock::EstimateOffset) {
        return Err(cx.field(
            "defaults.clock_reference",
            format!(
                "'{}' estimates its own clock from the reference: it cannot be the reference",
                chosen.name
            ),
        ));
    }
    Ok(chosen.name.clone())
}

fn parse_trials(
    cx: &Ctx,
    raw: &RawManifest,
    markers: &Markers,
    subjects: &BTreeMap<String, Subject>,
) -> Result<Vec<TrialSpec>, BenchError> {
    let mut trials: Vec<TrialSpec> = Vec::new();
    for (i, t) in raw.trials.iter().enumerate() {
        if trials.iter().any(|x| x.id == t.id) {
            return Err(cx.field(
                format!("trials[{i}].id"),
                format!("trial '{}' is defined twice", t.id),
            ));
        }
        let gt = t
            .ground_truth
            .or(raw.defaults.ground_truth)
            .unwrap_or_default();
        if let Some(first) = trials.first().filter(|f| f.ground_truth != gt) {
            return Err(cx.field(
                format!("trials[{i}] ('{}').ground_truth", t.id),
                format!(
                    "a campaign scores all its trials one way; trial '{}' has {:?}, this one {gt:?}",
                    first.id, first.ground_truth
                ),
            ));
        }
        trials.push(parse_trial(cx, i, t, &raw.defaults, markers, subjects)?);
    }
    if trials.is_empty() {
        return Err(cx.field("trials", "the campaign has no trials"));
    }
    let gt = trials[0].ground_truth;
    if gt.stand_still() {
        // what only marker trials use is an error in the defaults and the map too
        let unused = [
            ("defaults.visits", raw.defaults.visits.is_some()),
            ("defaults.clock", raw.defaults.clock.is_some()),
            ("map", raw.map.is_some()),
        ];
        if let Some((k, _)) = unused.iter().find(|(_, set)| *set) {
            return Err(cx.field(
                k.to_string(),
                format!(
                    "not used with ground_truth = \"{}\" (no markers: start and end are the stand-stills)",
                    gt.name()
                ),
            ));
        }
    }
    Ok(trials)
}

fn parse_trial(
    cx: &Ctx,
    i: usize,
    t: &RawTrial,
    d: &RawDefaults,
    markers: &Markers,
    subjects: &BTreeMap<String, Subject>,
) -> Result<TrialSpec, BenchError> {
    let at = |f: &str| format!("trials[{i}] ('{}').{f}", t.id);
    if !subjects.contains_key(&t.subject) {
        return Err(cx.field(
            at("subject"),
            format!(
                "no subject '{}' (subjects: {})",
                t.subject,
                subjects.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    let imu = cx.must_exist(at("imu"), &t.imu)?;
    let ground_truth = t.ground_truth.or(d.ground_truth).unwrap_or_default();
    let visits = t
        .visits
        .clone()
        .or_else(|| d.visits.clone())
        .unwrap_or_else(|| HALLWAY_VISITS.to_vec());
    let end_point = parse_end_point(cx, t, d, ground_truth, &at)?;
    let (footprints, align_footprint) = parse_footprint_fields(cx, t, d, ground_truth, &at)?;
    let triggers = match (ground_truth, t.layout) {
        (GroundTruth::Loop | GroundTruth::EndPoint | GroundTruth::Footprints, _) => {
            check_loop_trial(cx, t, ground_truth, &at)?;
            None
        }
        (GroundTruth::Markers, Layout::Footmark) => {
            Some(check_marker_trial(cx, t, &visits, markers, &at)?)
        }
        (GroundTruth::Markers, Layout::PyshoeHallway) => None,
    };
    let route_length_m =
        cx.positive(at("route_length_m"), t.route_length_m.or(d.route_length_m))?;
    if !ground_truth.stand_still() && t.route_length_m.is_some() {
        return Err(cx.field(
            at("route_length_m"),
            "only for ground_truth = \"loop\" or \"end-point\"",
        ));
    }
    if let (Some(r), Some(e)) = (route_length_m, &end_point) {
        if r < e.distance_m {
            return Err(cx.field(
                at("route_length_m"),
                format!(
                    "{r} m is shorter than the straight-line distance to the end point ({} m)",
                    e.distance_m
                ),
            ));
        }
    }
    Ok(TrialSpec {
        id: t.id.clone(),
        subject: t.subject.clone(),
        motion: t.motion,
        layout: t.layout,
        imu,
        triggers,
        visits,
        clock: t.clock.or(d.clock).unwrap_or(ClockMode::Same),
        ground_truth,
        route_length_m: route_length_m.filter(|_| ground_truth.stand_still()),
        end_point,
        rate_hz: cx.positive(at("rate_hz"), t.rate_hz.or(d.rate_hz))?,
        footprints,
        align_footprint,
    })
}

/// The footprint file and heading footprint of a footprint trial; other ground truths
/// must give neither.
fn parse_footprint_fields(
    cx: &Ctx,
    t: &RawTrial,
    d: &RawDefaults,
    gt: GroundTruth,
    at: &dyn Fn(&str) -> String,
) -> Result<(Option<PathBuf>, Option<usize>), BenchError> {
    let align = t.align_footprint.or(d.align_footprint);
    let align_field = if t.align_footprint.is_some() {
        at("align_footprint")
    } else {
        "defaults.align_footprint".into()
    };
    if gt != GroundTruth::Footprints {
        let why = "only for ground_truth = \"footprints\"";
        if t.footprints.is_some() {
            return Err(cx.field(at("footprints"), why));
        }
        if align.is_some() {
            return Err(cx.field(align_field, why));
        }
        return Ok((None, None));
    }
    let Some(f) = &t.footprints else {
        return Err(cx.field(
            at("footprints"),
            "missing: ground_truth = \"footprints\" needs a footprint CSV (t,x,y[,z]) per trial",
        ));
    };
    if align == Some(0) {
        return Err(cx.field(
            align_field,
            "must be at least 1 (the heading runs from footprint 0 to this footprint)",
        ));
    }
    let file = cx.must_exist(at("footprints"), f)?;
    Ok((
        Some(file),
        Some(align.unwrap_or(crate::footprints::DEFAULT_ALIGN_FOOTPRINT)),
    ))
}

/// The end point of an end-point trial (`end_distance_m` and/or `end_offset_m`, the
/// trial's or the defaults'); other ground truths must not give one.
fn parse_end_point(
    cx: &Ctx,
    t: &RawTrial,
    d: &RawDefaults,
    gt: GroundTruth,
    at: &dyn Fn(&str) -> String,
) -> Result<Option<EndPoint>, BenchError> {
    let field = |k: &str, own: bool| {
        if own {
            at(k)
        } else {
            format!("defaults.{k}")
        }
    };
    let dist = t.end_distance_m.or(d.end_distance_m);
    let dist_field = field("end_distance_m", t.end_distance_m.is_some());
    let offset = t.end_offset_m.or(d.end_offset_m);
    let offset_field = field("end_offset_m", t.end_offset_m.is_some());
    if gt != GroundTruth::EndPoint {
        let why = match gt {
            GroundTruth::Loop => "contradicts ground_truth = \"loop\" (a loop ends where it started); a trial ending at a second known point is ground_truth = \"end-point\"",
            _ => "only for ground_truth = \"end-point\"",
        };
        return match (dist, offset) {
            (Some(_), _) => Err(cx.field(dist_field, why)),
            (None, Some(_)) => Err(cx.field(offset_field, why)),
            (None, None) => Ok(None),
        };
    }
    let zero = "(a trial that ends where it started is ground_truth = \"loop\")";
    if let Some(x) = dist.filter(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(cx.field(
            dist_field,
            format!("must be a positive distance [m], found {x} {zero}"),
        ));
    }
    if let Some(r) = offset {
        let n = Vector2::from(r).norm();
        if !n.is_finite() || n == 0.0 {
            return Err(cx.field(
                offset_field,
                format!(
                    "must be a finite, non-zero [x, y] [m], found [{}, {}] {zero}",
                    r[0], r[1]
                ),
            ));
        }
        if let Some(x) = dist.filter(|x| (x - n).abs() > END_AGREEMENT_M) {
            return Err(cx.field(
                offset_field,
                format!(
                    "[{}, {}] is {n:.3} m from the start, but end_distance_m is {x} m \
                     (give one of them, or both agreeing within {END_AGREEMENT_M} m)",
                    r[0], r[1]
                ),
            ));
        }
    }
    match (dist, offset) {
        (None, None) => Err(cx.field(
            at("end_distance_m"),
            "missing: ground_truth = \"end-point\" needs end_distance_m (distance [m] from the \
             start to the end point) and/or end_offset_m ([x, y] [m] in the start's frame)",
        )),
        (Some(x), r) => Ok(Some(EndPoint {
            distance_m: x,
            offset_m: r,
        })),
        (None, Some(r)) => Ok(Some(EndPoint {
            distance_m: Vector2::from(r).norm(),
            offset_m: Some(r),
        })),
    }
}

/// A loop or end-point trial has no triggers, visits, trigger clock or pyshoe layout.
fn check_loop_trial(
    cx: &Ctx,
    t: &RawTrial,
    gt: GroundTruth,
    at: &dyn Fn(&str) -> String,
) -> Result<(), BenchError> {
    let unused = [
        ("triggers", t.triggers.is_some()),
        ("visits", t.visits.is_some()),
        ("clock", t.clock.is_some()),
        ("layout", t.layout != Layout::Footmark),
    ];
    match unused.iter().find(|(_, set)| *set) {
        Some((k, _)) => Err(cx.field(
            at(k),
            format!(
                "not used with ground_truth = \"{}\" ({})",
                gt.name(),
                if gt == GroundTruth::Footprints {
                    "the footprints' times are on the IMU clock"
                } else {
                    "start and end are the stand-stills"
                }
            ),
        )),
        None => Ok(()),
    }
}

/// The footmark layout needs a trigger file and at least 2 visits of mapped markers.
fn check_marker_trial(
    cx: &Ctx,
    t: &RawTrial,
    visits: &[u32],
    markers: &Markers,
    at: &dyn Fn(&str) -> String,
) -> Result<PathBuf, BenchError> {
    let Some(tr) = &t.triggers else {
        return Err(cx.field(
            at("triggers"),
            "missing (the footmark layout needs a trigger file)",
        ));
    };
    if visits.len() < 2 {
        return Err(cx.field(
            at("visits"),
            format!("needs at least 2 visits, found {}", visits.len()),
        ));
    }
    if let Some(id) = visits.iter().find(|id| !markers.contains_key(id)) {
        return Err(cx.field(
            at("visits"),
            format!("marker {id} is not in the map (map has {})", known(markers)),
        ));
    }
    cx.must_exist(at("triggers"), tr)
}

/// Every external variant has a file for every trial.
fn check_external_files(
    cx: &Ctx,
    variants: &[Variant],
    trials: &[TrialSpec],
) -> Result<(), BenchError> {
    for (i, v) in variants.iter().enumerate() {
        let Some(e) = v.external() else { continue };
        for t in trials {
            let f = e.path_for(&t.id);
            if !f.is_file() {
                return Err(BenchError::MissingFile {
                    path: cx.path.to_path_buf(),
                    field: format!("variants[{i}] ('{}').trajectory (trial '{}')", v.name, t.id),
                    file: f,
                });
            }
        }
    }
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The whole chain of an error, as the command line prints it (`{:#}` of anyhow).
    fn chain(e: &dyn std::error::Error) -> String {
        let mut s = e.to_string();
        let mut cur = e.source();
        while let Some(c) = cur {
            s.push_str(": ");
            s.push_str(&c.to_string());
            cur = c.source();
        }
        s
    }

    #[test]
    fn a_map_file_that_is_no_map_is_named_once() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("tune.json");
        std::fs::write(&p, r#"{"format": "footmark-tune", "version": 1}"#).unwrap();
        let e = chain(&read_map_json(&p).unwrap_err());
        assert_eq!(
            e,
            format!(
                "{}: `format`: \"footmark-tune\" is not a marker map (expected \"footmark-map\")",
                p.display()
            )
        );
        std::fs::write(&p, "{").unwrap();
        let e = chain(&read_map_json(&p).unwrap_err());
        assert_eq!(e.matches(&p.display().to_string()).count(), 1, "{e}");
    }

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
            "line 52, column 9: variants[0].gamma: expected a positive number, \"auto\", \"learned\", \"walk\", \"run\", \"adapt\", \"oracle\", \"stored\", or a table {auto | learned | adaptive | flags | stored_flags = ...}, found \"fast\"",
        );
    }

    #[test]
    fn writer_output_is_stable() {
        let mut w = writer();
        w.markers.retain(|&id, _| id <= 2);
        assert_eq!(
            w.to_toml(),
            "# footmark campaign manifest (docs/campaign.md)\nformat = \"footmark-campaign\"\nversion = 1\nname = \"test\"\n\n[defaults]\nvisits = [1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1]\nclock = \"estimate-offset\"\n\n[map]\nroute = [[0.0, 0.0], [50.0, 0.0], [50.0, -20.0]]\n\n[[map.markers]]\nid = 1\np_nav = [0.0, 0.0, 0.0]\n\n[[map.markers]]\nid = 2\np_nav = [15.0, 0.0, 0.0]\n\n[[subjects]]\nid = \"s1\"\ngamma_walk = 100000.0\ngamma_run = 600000.0\nmodel = \"m1.json\"\n\n[[trials]]\nid = \"t1\"\nsubject = \"s1\"\nmotion = \"run_walk\"\nimu = \"a.csv\"\ntriggers = \"a-trig.csv\"\n"
        );
    }

    #[test]
    fn unknown_keys_and_values_name_the_key() {
        let (_d, p) = setup();
        let good = writer().to_toml();
        let err = |text: &str| Campaign::parse(text, &p).unwrap_err().to_string();
        let e = err(&good.replace("clock = \"estimate-offset\"", "clock = \"sometimes\""));
        assert!(
            e.contains("defaults.clock: unknown variant `sometimes`"),
            "{e}"
        );
        let e = err(&format!(
            "{good}\n[[variants]]\nname = \"x\"\ngamma = \"walk\"\ngama = 3\n"
        ));
        assert!(e.contains("unknown field `gama`"), "{e}");
        let e = err(&good.replace(
            "[defaults]\n",
            "[defaults]\nalignments = [\"causal\", \"best\"]\n",
        ));
        assert!(
            e.contains("defaults.alignments: unknown variant `best`"),
            "{e}"
        );
        let e = err(&good.replace("id = \"t1\"", "id = \"t1\"\nground_truth = \"loops\""));
        assert!(
            e.contains("trials[0].ground_truth: unknown variant `loops`"),
            "{e}"
        );
        // the alignments' aliases and a positive integer gamma are accepted
        let c = Campaign::parse(
            &format!(
                "{}\n[[variants]]\nname = \"g\"\ngamma = 200000\n",
                good.replace(
                    "[defaults]\n",
                    "[defaults]\nalignments = [\"optimistic\"]\n"
                )
            ),
            &p,
        )
        .unwrap();
        assert_eq!(c.alignments, [FrameAlignment::Umeyama2d]);
        assert_eq!(c.variants[0].gamma(), Some(&ThresholdSpec::Fixed(2.0e5)));
        let e = err(&format!("{good}\n[[variants]]\nname = \"g\"\ngamma = -3\n"));
        assert!(e.contains("variants[0].gamma: expected a positive number, \"auto\", \"learned\", \"walk\", \"run\", \"adapt\", \"oracle\", \"stored\", or a table {auto | learned | adaptive | flags | stored_flags = ...}, found -3"), "{e}");
    }

    #[test]
    fn variants_are_ins_specifications() {
        use footmark_ins::ekf::{EkfPreset, Smoother};
        let (_d, p) = setup();
        let good = writer().to_toml();
        let text = format!(
            "{good}\n[[variants]]\nname = \"auto\"\ngamma = \"auto\"\nekf = \"footmark\"\n\
             [[variants]]\nname = \"auto_rts\"\ngamma = \"auto\"\nsmoother = \"rts\"\n\
             [[variants]]\nname = \"walk_pyshoe\"\ngamma = \"walk\"\ndetector = \"pyshoe\"\nekf = {{ preset = \"paper\", sigma_zupt = 0.02 }}\n"
        );
        let c = Campaign::parse(&text, &p).unwrap();
        let auto = c.variants[0].spec().unwrap();
        // `gamma = "auto"` with the default EKF is exactly what `footmark ins FILE` runs
        assert_eq!(auto, &InsSpec::default());
        let rts = c.variants[1].spec().unwrap();
        assert_eq!(rts.smoother, Smoother::Rts);
        assert_eq!(rts.ekf.preset, EkfPreset::Footmark);
        let w = c.variants[2].spec().unwrap();
        assert_eq!(w.threshold, ThresholdSpec::SubjectWalk);
        assert_eq!(w.detector, footmark_ins::detect::Detector::pyshoe());
        assert_eq!(w.ekf_config().unwrap().sigma_zupt, 0.02);
        // no variants listed: the paper's three, with the paper's filter
        let d = Campaign::parse(&good, &p).unwrap();
        let names: Vec<_> = d.variants.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["gamma_walk", "gamma_run", "gamma_adapt"]);
        for v in &d.variants {
            assert_eq!(v.spec().unwrap().ekf, EkfSpec::preset(EkfPreset::Paper));
        }
        // the variants as results.json writes and reads them
        let json = serde_json::to_value(&c.variants).unwrap();
        assert_eq!(json[0]["gamma"]["auto"]["window_s"], 1.0);
        assert_eq!(json[0]["ekf"], "footmark");
        assert_eq!(json[1]["smoother"], "rts");
        assert_eq!(json[2]["detector"], "pyshoe");
        assert_eq!(json[2]["ekf"]["sigma_zupt"], 0.02);
        let back: Vec<Variant> = serde_json::from_value(json).unwrap();
        assert_eq!(back, c.variants);
        // a version-3 results.json variant (no `spec`, the paper's filter by default)
        let old: Variant =
            serde_json::from_str(r#"{"name":"gamma_walk","detector":"paper","gamma":"walk"}"#)
                .unwrap();
        assert_eq!(old.spec().unwrap().ekf, EkfSpec::preset(EkfPreset::Paper));
        let e = Campaign::parse(
            &format!("{good}\n[[variants]]\nname = \"f\"\ngamma = {{ flags = \"zv.csv\" }}\n"),
            &p,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("variants[0] ('f').gamma: given or stored flags"),
            "{e}"
        );
        // an adaptive threshold with its own gammas would silently run the subjects': refused
        let e = Campaign::parse(
            &format!("{good}\n[[variants]]\nname = \"a\"\ngamma = {{ adaptive = {{ gamma_walk = 1e6 }} }}\n"),
            &p,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("variants[0] ('a').gamma: a campaign's adaptive threshold is the subjects'"),
            "{e}"
        );
        let e = Campaign::parse(
            &format!("{good}\n[[variants]]\nname = \"e\"\ngamma = 3e6\nekf = \"kalman\"\n"),
            &p,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("unknown EKF preset 'kalman'"), "{e}");
    }

    #[test]
    fn external_variants_are_checked() {
        let (d, p) = setup();
        let good = writer().to_toml();
        let err = |extra: &str| {
            Campaign::parse(&format!("{good}\n[[variants]]\nname = \"e\"\n{extra}"), &p)
                .unwrap_err()
                .to_string()
        };
        let e = err("trajectory = \"est/{trial}.tum\"\n");
        assert!(
            e.ends_with(&format!(
                "variants[0] ('e').trajectory (trial 't1'): file not found: {}",
                d.path().join("est/t1.tum").display()
            )),
            "{e}"
        );
        let e = err("trajectory = \"est/all.tum\"\n");
        assert!(
            e.contains("has no {trial}: one file per trial is needed"),
            "{e}"
        );
        let e = err("trajectory = \"est/{trial}.tum\"\nformat = \"xml\"\n");
        assert!(
            e.contains("variants[0].format: unknown variant `xml`"),
            "{e}"
        );
        let e = err("trajectory = \"est/{trial}.tum\"\ngamma = \"walk\"\n");
        assert!(e.contains("not both"), "{e}");
        let e = err("gamma = \"walk\"\nframe = \"z-down\"\n");
        assert!(
            e.contains("variants[0] ('e').frame: only for external trajectories"),
            "{e}"
        );
        let e = err("gamma = \"walk\"\ntopic = \"/pose\"\n");
        assert!(
            e.contains("variants[0] ('e').topic: only for external trajectories"),
            "{e}"
        );
        let e = err("trajectory = \"est/{trial}.tum\"\nekf = \"pyshoe\"\n");
        assert!(
            e.contains("variants[0] ('e').ekf: only for footmark's INS variants"),
            "{e}"
        );
        let e = err("trajectory = \"est/{trial}.tum\"\nframe = \"z-sideways\"\n");
        assert!(
            e.contains("variants[0].frame: unknown variant `z-sideways`"),
            "{e}"
        );
        let e = err(
            "trajectory = \"est/{trial}.tum\"\nclock = \"estimate-offset\"\nclock_offset_s = 1.0\n",
        );
        assert!(e.contains("exclude each other"), "{e}");
        let e = err("\n");
        assert!(
            e.contains("variants[0] ('e').gamma: missing: give `gamma`"),
            "{e}"
        );
        std::fs::create_dir_all(d.path().join("est")).unwrap();
        std::fs::write(d.path().join("est/t1.tum"), "0 0 0 0\n").unwrap();
        let c = Campaign::parse(
            &format!("{good}\n[[variants]]\nname = \"e\"\ntrajectory = \"est/{{trial}}.tum\"\nframe = \"z-down\"\nclock_offset_s = -0.5\n"),
            &p,
        )
        .unwrap();
        let x = c.variants[0].external().unwrap();
        assert_eq!(x.path_for("t1"), d.path().join("est/t1.tum"));
        assert_eq!(
            (x.format, x.frame, x.clock_offset_s),
            (None, Some(TrajFrame::ZDown), -0.5)
        );
        assert_eq!(x.topic, None);
        assert_eq!(c.clock_reference, "e");
        std::fs::write(d.path().join("est/t1.mcap"), b"").unwrap();
        let c = Campaign::parse(
            &format!("{good}\n[[variants]]\nname = \"b\"\ntrajectory = \"est/{{trial}}.mcap\"\ntopic = \"/slam/pose\"\n"),
            &p,
        )
        .unwrap();
        assert_eq!(
            c.variants[0].external().unwrap().topic.as_deref(),
            Some("/slam/pose")
        );
    }

    #[test]
    fn loop_trials_need_no_triggers_or_map() {
        let (_d, p) = setup();
        let text = "format = \"footmark-campaign\"\nversion = 1\n[defaults]\nground_truth = \"loop\"\n\n[[subjects]]\nid = \"s\"\ngamma_walk = 1e5\ngamma_run = 1e6\n\n[[trials]]\nid = \"a\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"a.csv\"\nrate_hz = 100\nroute_length_m = 42.8\n";
        let c = Campaign::parse(text, &p).unwrap();
        let t = &c.trials[0];
        assert_eq!(t.ground_truth, GroundTruth::Loop);
        assert_eq!(
            (t.rate_hz, t.route_length_m, t.triggers.clone()),
            (Some(100.0), Some(42.8), None)
        );
        assert_eq!(c.ground_truth(), GroundTruth::Loop);
        let err = |text: &str| Campaign::parse(text, &p).unwrap_err().to_string();
        let e = err(&text.replace("rate_hz = 100", "triggers = \"a-trig.csv\""));
        assert!(
            e.contains("trials[0] ('a').triggers: not used with ground_truth = \"loop\""),
            "{e}"
        );
        let e = err(&text.replace("rate_hz = 100", "rate_hz = 0"));
        assert!(
            e.contains("trials[0] ('a').rate_hz: must be a positive number, found 0"),
            "{e}"
        );
        let e = err(&format!("{text}\n[[trials]]\nid = \"b\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"a.csv\"\nground_truth = \"markers\"\ntriggers = \"a-trig.csv\"\nvisits = [1, 2]\n"));
        assert!(
            e.contains("trials[1] ('b').ground_truth: a campaign scores all its trials one way"),
            "{e}"
        );
        // what only marker trials use is an error in the defaults and as a map too
        for (extra, field) in [
            ("visits = [1, 2]\n", "defaults.visits"),
            ("clock = \"estimate-offset\"\n", "defaults.clock"),
        ] {
            let e = err(&text.replace(
                "ground_truth = \"loop\"\n",
                &format!("ground_truth = \"loop\"\n{extra}"),
            ));
            assert!(
                e.ends_with(&format!(
                    "{field}: not used with ground_truth = \"loop\" (no markers: start and end are the stand-stills)"
                )),
                "{e}"
            );
        }
        let e = err(&format!(
            "{text}\n[map]\nmarkers = [{{ id = 1, p_nav = [0.0, 0.0, 0.0] }}]\n"
        ));
        assert!(
            e.ends_with("map: not used with ground_truth = \"loop\" (no markers: start and end are the stand-stills)"),
            "{e}"
        );
    }

    #[test]
    fn end_point_trials_are_checked() {
        let (_d, p) = setup();
        let head = "format = \"footmark-campaign\"\nversion = 1\n[defaults]\nground_truth = \"end-point\"\n\n[[subjects]]\nid = \"s\"\ngamma_walk = 1e5\ngamma_run = 1e6\n\n[[trials]]\nid = \"a\"\nsubject = \"s\"\nmotion = \"walking\"\nimu = \"a.csv\"\nrate_hz = 100\n";
        let ok = |extra: &str| {
            Campaign::parse(&format!("{head}{extra}"), &p)
                .unwrap()
                .trials
                .remove(0)
        };
        let t = ok("end_distance_m = 42.8\n");
        assert_eq!(t.ground_truth, GroundTruth::EndPoint);
        assert_eq!(
            t.end_point,
            Some(EndPoint {
                distance_m: 42.8,
                offset_m: None
            })
        );
        // the offset alone gives the distance; both agreeing are accepted
        let t = ok("end_offset_m = [3.0, 4.0]\n");
        assert_eq!(t.end_point.unwrap().distance_m, 5.0);
        let t = ok("end_offset_m = [3.0, 4.0]\nend_distance_m = 5.005\nroute_length_m = 7.0\n");
        assert_eq!(
            t.end_point,
            Some(EndPoint {
                distance_m: 5.005,
                offset_m: Some([3.0, 4.0])
            })
        );
        assert_eq!(t.route_length_m, Some(7.0));
        let err = |text: &str| {
            let e = Campaign::parse(text, &p).unwrap_err().to_string();
            assert!(e.starts_with(&p.display().to_string()), "{e}");
            e
        };
        let e = err(&format!("{head}end_distance_m = -3.0\n"));
        assert!(
            e.contains("trials[0] ('a').end_distance_m: must be a positive distance [m], found -3"),
            "{e}"
        );
        let e = err(&format!("{head}end_distance_m = 0.0\n"));
        assert!(e.contains("is ground_truth = \"loop\""), "{e}");
        let e = err(&format!(
            "{head}end_offset_m = [3.0, 4.0]\nend_distance_m = 6.0\n"
        ));
        assert!(
            e.contains("trials[0] ('a').end_offset_m: [3, 4] is 5.000 m from the start, but end_distance_m is 6 m"),
            "{e}"
        );
        let e = err(&format!("{head}end_offset_m = [0.0, 0.0]\n"));
        assert!(
            e.contains("trials[0] ('a').end_offset_m: must be a finite, non-zero"),
            "{e}"
        );
        let e = err(head);
        assert!(
            e.contains(
                "trials[0] ('a').end_distance_m: missing: ground_truth = \"end-point\" needs"
            ),
            "{e}"
        );
        let e = err(&format!(
            "{head}end_distance_m = 42.8\nroute_length_m = 40.0\n"
        ));
        assert!(
            e.contains("trials[0] ('a').route_length_m: 40 m is shorter than the straight-line distance to the end point (42.8 m)"),
            "{e}"
        );
        // loop and end-point fields contradict each other, in the trial or the defaults
        let looped = head.replace("\"end-point\"", "\"loop\"");
        let e = err(&format!("{looped}end_distance_m = 42.8\n"));
        assert!(
            e.contains("trials[0] ('a').end_distance_m: contradicts ground_truth = \"loop\" (a loop ends where it started)"),
            "{e}"
        );
        let e = err(&looped.replace("[defaults]\n", "[defaults]\nend_offset_m = [1.0, 2.0]\n"));
        assert!(
            e.contains("defaults.end_offset_m: contradicts ground_truth = \"loop\""),
            "{e}"
        );
        let e = err(&format!(
            "{}end_distance_m = 4.0\n",
            head.replace("\"end-point\"", "\"markers\"")
        ));
        assert!(
            e.contains("trials[0] ('a').end_distance_m: only for ground_truth = \"end-point\""),
            "{e}"
        );
        let e = err(&format!(
            "{head}end_distance_m = 4.0\ntriggers = \"a-trig.csv\"\n"
        ));
        assert!(
            e.contains("trials[0] ('a').triggers: not used with ground_truth = \"end-point\""),
            "{e}"
        );
    }
}
