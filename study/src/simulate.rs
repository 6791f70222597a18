//! `footmark simulate`: simulated campaigns with known truth (IMU, triggers, labels,
//! survey), written with a typed index file per scenario.
//!
//! [`simulate`] writes one scenario's files into a folder and its index: `hallway.json`
//! ([`HallwayIndex`]), `mocap.json` or `classifier.json` ([`CircleIndex`]) or
//! `survey.json` ([`SurveyIndex`]); [`read_index`] reads an index back by its `format`.
//! The index is removed before the first recording is written and written again after
//! the last one: the files of a folder belong together when, and only when, its index
//! lists them, and an interrupted run leaves no index (only files to be overwritten).
//! Paths in an index are relative to its folder, except the campaign manifest's. Units
//! are SI (m, s, rad, Hz); positions are in the navigation frame of marker 1, z-up.

use crate::error::{NameFile, NameWrite};
use crate::{Result, StudyError};
use footmark_core::format::Format;
use footmark_sim::{
    self as sim, classifier_session, hallway_campaign, mocap_options, mocap_session, GaitParams,
    MocapModel, MotionType, SensorModel, SimOptions, SimTrial, Subject,
};
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize, Serializer};
use std::path::{Path, PathBuf};

/// Which campaign to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// The paper's hallway: subjects x {walk, run, run_walk} x 3 trials, plus training data.
    Hallway,
    /// Motion-capture circle sessions: walking and running, 10 laps of a 3 m circle.
    Mocap,
    /// Classifier data: the six motion types per subject on the circle.
    Classifier,
    /// The hallway's marker survey (forward and backward passes, layout, truth).
    Survey,
}

impl Scenario {
    /// The scenario's name, as in the index's `scenario` field.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Hallway => "hallway",
            Scenario::Mocap => "mocap",
            Scenario::Classifier => "classifier",
            Scenario::Survey => "survey",
        }
    }

    /// The index file's name in the output folder.
    pub fn index_file(self) -> &'static str {
        match self {
            Scenario::Hallway => "hallway.json",
            Scenario::Mocap => "mocap.json",
            Scenario::Classifier => "classifier.json",
            Scenario::Survey => "survey.json",
        }
    }
}

/// What to simulate, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateConfig {
    /// The campaign.
    pub scenario: Scenario,
    /// Number of subjects (ids 1..=N); at least 1 except for the survey.
    pub subjects: usize,
    /// Seed: the same seed gives byte-identical files.
    pub seed: u64,
    /// Output folder (created if missing).
    pub out: PathBuf,
    /// The IMU error model (and its sample rate \[Hz\]).
    pub sensor: SensorModel,
}

/// Writes `v` through a `serde_json::Value`, so that its object keys come out sorted (as
/// the index files have always had them).
fn sorted<T: Serialize, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    serde_json::to_value(v)
        .map_err(serde::ser::Error::custom)?
        .serialize(s)
}

/// Reads a [`SensorModel`] as [`sorted`] wrote it: JSON has no infinity, so an unlimited
/// range (`accel_range`, `gyro_range` of a noise-free sensor) was written as `null`.
fn sensor_from_json<'de, D: serde::Deserializer<'de>>(d: D) -> Result<SensorModel, D::Error> {
    let mut v = serde_json::Value::deserialize(d)?;
    for key in ["accel_range", "gyro_range"] {
        if let Some(x) = v.get_mut(key).filter(|x| x.is_null()) {
            *x = serde_json::json!(f64::MAX);
        }
    }
    let mut sensor: SensorModel = serde_json::from_value(v).map_err(serde::de::Error::custom)?;
    for range in [&mut sensor.accel_range, &mut sensor.gyro_range] {
        if *range == f64::MAX {
            *range = f64::INFINITY;
        }
    }
    Ok(sensor)
}

/// One simulated IMU recording of an index: its files (relative to the index's folder)
/// and what it holds. Fields in the order of the file (alphabetical).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialEntry {
    /// Recording length \[s\].
    pub duration_s: f64,
    /// The IMU CSV.
    pub imu_csv: String,
    /// The same samples as a pyshoe .mat file.
    pub imu_mat: String,
    /// Motion class label (circle scenarios).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<usize>,
    /// True times \[s\] the foot passed each visited marker (trials with markers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub marker_pass_s: Option<Vec<f64>>,
    /// Motion (`walking`, ...) or hallway trial kind (`walk`, `run`, `run_walk`).
    pub motion: String,
    /// The per-sample motion labels CSV.
    pub motion_file: String,
    /// The recording's name (file stem).
    pub name: String,
    /// Number of IMU samples.
    pub samples: usize,
    /// The recording's seed.
    pub seed: u64,
    /// Motion of each hallway segment (hallway trials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<Vec<String>>,
    /// Fraction of samples in true stance.
    pub stance_fraction: f64,
    /// Subject id.
    pub subject: usize,
    /// Trial number of its kind (hallway trials).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trial: Option<usize>,
    /// The trigger CSV (trials with markers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triggers: Option<String>,
    /// Trigger press times \[s\] on the IMU clock.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triggers_s: Option<Vec<f64>>,
    /// The truth trajectory CSV (sensor position, navigation frame).
    pub truth_file: String,
    /// Marker ids in visit order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visits: Option<Vec<footmark_core::hallway::MarkerId>>,
}

/// What a job knows of its recording before simulating it.
#[derive(Debug, Clone, Default)]
struct TrialMeta {
    subject: usize,
    motion: String,
    seed: u64,
    label: Option<usize>,
    trial: Option<usize>,
    segments: Option<Vec<String>>,
}

/// A simulated subject's gait variation. Fields in file order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubjectEntry {
    /// Subject id.
    pub id: usize,
    /// Running gait.
    #[serde(serialize_with = "sorted")]
    pub running: GaitParams,
    /// Delay of the subject's trigger presses \[s\].
    pub trigger_delay_s: f64,
    /// Walking gait.
    #[serde(serialize_with = "sorted")]
    pub walking: GaitParams,
}

impl SubjectEntry {
    fn new(s: &Subject) -> Result<Self, sim::SimError> {
        Ok(Self {
            id: s.id,
            running: s.gait(MotionType::Running)?,
            trigger_delay_s: s.trigger_delay_s,
            walking: s.gait(MotionType::Walking)?,
        })
    }
}

/// A hallway marker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarkerEntry {
    /// Marker id (from 1).
    pub id: footmark_core::hallway::MarkerId,
    /// Position \[m\], navigation frame.
    pub position: Vector3<f64>,
    /// Yaw \[rad\] of the marker about z.
    pub yaw_rad: f64,
}

/// `hallway.json` (format `footmark-sim-hallway`): the hallway campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HallwayIndex {
    /// `footmark-sim-hallway`.
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// The benchmark campaign manifest's path (default sensor only, else null).
    pub campaign: Option<String>,
    /// Corner of the hallway \[m\], navigation frame.
    pub corner: Vector3<f64>,
    /// The frame of positions, in words.
    pub frame: String,
    /// The markers.
    pub markers: Vec<MarkerEntry>,
    /// Length of a walk trial's path \[m\].
    pub path_length_m: f64,
    /// IMU sample rate \[Hz\].
    pub rate_hz: f64,
    /// `hallway`.
    pub scenario: String,
    /// Campaign seed.
    pub seed: u64,
    /// The IMU error model (an unlimited range is written as `null`).
    #[serde(serialize_with = "sorted", deserialize_with = "sensor_from_json")]
    pub sensor: SensorModel,
    /// The subjects.
    pub subjects: Vec<SubjectEntry>,
    /// Classifier training recordings (folder `training/`).
    pub training: Vec<TrialEntry>,
    /// Hallway trials (folder `trials/`).
    pub trials: Vec<TrialEntry>,
    /// Marker visit sequence of every trial.
    pub visits: Vec<footmark_core::hallway::MarkerId>,
}

/// `mocap.json` (format `footmark-sim-mocap`) or `classifier.json`
/// (`footmark-sim-classifier`): sessions on the motion-capture circle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CircleIndex {
    /// `footmark-sim-mocap` or `footmark-sim-classifier`.
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// Circle radius \[m\].
    pub circle_radius_m: f64,
    /// Laps per session.
    pub laps: usize,
    /// The motion-capture error model (null: exact truth).
    #[serde(serialize_with = "sorted")]
    pub mocap: Option<MocapModel>,
    /// IMU sample rate \[Hz\].
    pub rate_hz: f64,
    /// `mocap` or `classifier`.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// The IMU error model (an unlimited range is written as `null`).
    #[serde(serialize_with = "sorted", deserialize_with = "sensor_from_json")]
    pub sensor: SensorModel,
    /// The subjects.
    pub subjects: Vec<SubjectEntry>,
    /// The sessions (folder `trials/`).
    pub trials: Vec<TrialEntry>,
}

/// `survey.json` (format `footmark-sim-survey`): the hallway's simulated survey.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyIndex {
    /// `footmark-sim-survey`.
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// Files written, relative to the index's folder.
    pub files: Vec<String>,
    /// The simulated instrument, in words.
    pub instrument: String,
    /// Length of the survey route \[m\].
    pub route_length_m: f64,
    /// `survey`.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
}

impl Format for HallwayIndex {
    const FORMAT: &'static str = "footmark-sim-hallway";
    const VERSION: u32 = 1;
}

impl Format for SurveyIndex {
    const FORMAT: &'static str = "footmark-sim-survey";
    const VERSION: u32 = 1;
}

/// Format name of `mocap.json`.
pub const MOCAP_FORMAT: &str = "footmark-sim-mocap";
/// Format name of `classifier.json`.
pub const CLASSIFIER_FORMAT: &str = "footmark-sim-classifier";
/// Version of every index format.
pub const INDEX_VERSION: u32 = 1;

/// One index file, by its `format`.
#[derive(Debug, Clone, PartialEq)]
pub enum SimIndex {
    /// `hallway.json`.
    Hallway(HallwayIndex),
    /// `mocap.json` or `classifier.json`.
    Circle(CircleIndex),
    /// `survey.json`.
    Survey(SurveyIndex),
}

impl SimIndex {
    /// The scenario name (`hallway`, `mocap`, `classifier`, `survey`).
    pub fn scenario(&self) -> &str {
        match self {
            SimIndex::Hallway(h) => &h.scenario,
            SimIndex::Circle(c) => &c.scenario,
            SimIndex::Survey(s) => &s.scenario,
        }
    }

    /// Every IMU recording (hallway: trials, then training).
    pub fn recordings(&self) -> Vec<&TrialEntry> {
        match self {
            SimIndex::Hallway(h) => h.trials.iter().chain(&h.training).collect(),
            SimIndex::Circle(c) => c.trials.iter().collect(),
            SimIndex::Survey(_) => Vec::new(),
        }
    }

    /// Writes the index as pretty JSON and a newline, atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let text = match self {
            SimIndex::Hallway(h) => serde_json::to_string_pretty(h),
            SimIndex::Circle(c) => serde_json::to_string_pretty(c),
            SimIndex::Survey(s) => serde_json::to_string_pretty(s),
        }?;
        footmark_core::atomic::write_atomic(path, |w| {
            w.write_all(text.as_bytes())?;
            w.write_all(b"\n")
        })
        .name_write(path)
    }
}

#[derive(Deserialize)]
struct Tag {
    format: Option<String>,
    version: Option<u64>,
}

/// Reads an index file written by [`simulate`], by its `format` and `version`; the error
/// names the file, then the field, then the cause.
pub fn read_index(path: &Path) -> Result<SimIndex> {
    let text = std::fs::read_to_string(path).map_err(StudyError::read_path(path))?;
    parse_index(&text).map_err(|(what, source)| StudyError::BadIndex {
        path: path.to_path_buf(),
        what,
        source,
    })
}

/// What is wrong with an index: the field and cause, and the parser's error if any.
type IndexFault = (String, Option<serde_json::Error>);

fn parse_index(text: &str) -> std::result::Result<SimIndex, IndexFault> {
    let tag: Tag =
        serde_json::from_str(text).map_err(|e| ("not a JSON object".to_string(), Some(e)))?;
    let Some(format) = tag.format else {
        return Err((
            "`format`: missing (not a footmark simulate index)".into(),
            None,
        ));
    };
    if tag.version != Some(u64::from(INDEX_VERSION)) {
        let what = format!("`version`: {format} version {INDEX_VERSION} expected");
        return Err((what, None));
    }
    let bad = |e| (format!("not a valid {format} file"), Some(e));
    Ok(match format.as_str() {
        HallwayIndex::FORMAT => SimIndex::Hallway(serde_json::from_str(text).map_err(bad)?),
        MOCAP_FORMAT | CLASSIFIER_FORMAT => {
            SimIndex::Circle(serde_json::from_str(text).map_err(bad)?)
        }
        SurveyIndex::FORMAT => SimIndex::Survey(serde_json::from_str(text).map_err(bad)?),
        other => {
            let what = format!("`format`: {other} is not a footmark simulate index");
            return Err((what, None));
        }
    })
}

/// What [`simulate`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateOutput {
    /// The index file's path.
    pub index_path: PathBuf,
    /// Its content.
    pub index: SimIndex,
}

/// Simulates `cfg.scenario` into `cfg.out`: every recording's files, then the index.
pub fn simulate(cfg: &SimulateConfig) -> Result<SimulateOutput> {
    if cfg.subjects == 0 && cfg.scenario != Scenario::Survey {
        let why = "--subjects must be at least 1";
        return Err(StudyError::InvalidOption(why.into()));
    }
    std::fs::create_dir_all(&cfg.out).map_err(|source| StudyError::CreateOutputDir {
        path: cfg.out.clone(),
        source,
    })?;
    cfg.sensor.validate().map_err(StudyError::BadSensor)?;
    // The index is what says which files belong together: the old one goes before the
    // first file is replaced, the new one comes after the last file is written, so an
    // interrupted run leaves no index over a mix of old and new files.
    let index_path = cfg.out.join(cfg.scenario.index_file());
    match std::fs::remove_file(&index_path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        r => r.name_write(&index_path)?,
    }
    let index = match cfg.scenario {
        Scenario::Hallway => SimIndex::Hallway(hallway(cfg)?),
        Scenario::Mocap => SimIndex::Circle(sessions(cfg, false)?),
        Scenario::Classifier => SimIndex::Circle(sessions(cfg, true)?),
        Scenario::Survey => SimIndex::Survey(survey(cfg)?),
    };
    index.write(&index_path)?;
    Ok(SimulateOutput { index_path, index })
}

/// Writes one trial's files into `root/sub` as `<stem>.csv`, `<stem>.mat`,
/// `<stem>_motion.csv`, `<stem>_truth.csv` and (when it has markers)
/// `<stem>_triggers.csv`; returns its index entry with paths relative to `root`.
fn write_trial(
    root: &Path,
    sub: &str,
    stem: &str,
    trial: &SimTrial,
    meta: TrialMeta,
) -> Result<TrialEntry> {
    let dir = root.join(sub);
    std::fs::create_dir_all(&dir).map_err(|source| StudyError::CreateDir {
        path: dir.clone(),
        source,
    })?;
    let rel = |suffix: &str| format!("{sub}/{stem}{suffix}");
    let file = |suffix: &str| dir.join(format!("{stem}{suffix}"));
    let csv = file(".csv");
    footmark_io::write_imu_csv(&csv, &trial.log).name_write(&csv)?;
    let mat = file(".mat");
    sim::write_pyshoe_mat(&mat, trial).name_write(&mat)?;
    let motion = file("_motion.csv");
    sim::write_motion_csv(&motion, trial).name_write(&motion)?;
    let truth = file("_truth.csv");
    footmark_io::write_trajectory_csv(&truth, &trial.truth).name_write(&truth)?;
    let marked = !trial.triggers.is_empty();
    if marked {
        let trig = file("_triggers.csv");
        sim::write_triggers_csv(&trig, trial).name_write(&trig)?;
    }
    let stance = trial.stance.iter().filter(|s| **s).count() as f64;
    Ok(TrialEntry {
        duration_s: trial.log.duration_s(),
        imu_csv: rel(".csv"),
        imu_mat: rel(".mat"),
        label: meta.label,
        marker_pass_s: marked.then(|| trial.marker_pass_s.clone()),
        motion: meta.motion,
        motion_file: rel("_motion.csv"),
        name: stem.to_string(),
        samples: trial.log.len(),
        seed: meta.seed,
        segments: meta.segments,
        stance_fraction: stance / trial.stance.len() as f64,
        subject: meta.subject,
        trial: meta.trial,
        triggers: marked.then(|| rel("_triggers.csv")),
        triggers_s: marked.then(|| trial.triggers.clone()),
        truth_file: rel("_truth.csv"),
        visits: marked.then(|| trial.marker_visits.clone()),
    })
}

/// A simulation job: sub-folder, stem, what is known of it, and its runner.
struct Job<'a> {
    sub: &'static str,
    stem: String,
    meta: TrialMeta,
    runner: Box<dyn Fn() -> Result<SimTrial, sim::SimError> + Send + Sync + 'a>,
}

/// Runs the jobs in parallel (progress on stderr) and writes their files; entries in job
/// order.
fn run_jobs(root: &Path, jobs: Vec<Job<'_>>) -> Result<Vec<TrialEntry>> {
    let bar = footmark_core::progress::bar(Some(jobs.len()));
    let out: Vec<Result<TrialEntry>> = jobs
        .par_iter()
        .map(|job| {
            let stem = &job.stem;
            let trial = (job.runner)().map_err(StudyError::simulating(stem.clone()))?;
            let entry = write_trial(root, job.sub, stem, &trial, job.meta.clone())?;
            bar.inc(1);
            Ok(entry)
        })
        .collect();
    bar.finish_and_clear();
    out.into_iter().collect()
}

/// The subjects' entries.
fn subject_entries(subjects: &[Subject]) -> Result<Vec<SubjectEntry>> {
    Ok(subjects
        .iter()
        .map(SubjectEntry::new)
        .collect::<Result<_, _>>()?)
}

fn hallway_jobs<'a>(camp: &'a sim::HallwayCampaign, opts: &'a SimOptions) -> Vec<Job<'a>> {
    let trials = camp.trials.iter().map(|spec| Job {
        sub: "trials",
        stem: spec.name(),
        meta: TrialMeta {
            subject: spec.subject.id,
            motion: spec.kind.name().to_string(),
            seed: spec.seed,
            trial: Some(spec.number),
            segments: Some(spec.kind.segments().map(|m| m.name().to_string()).into()),
            ..TrialMeta::default()
        },
        runner: Box::new(move || spec.simulate(opts)),
    });
    let training = camp.training.iter().map(|s| Job {
        sub: "training",
        stem: format!("{}_train", s.name()),
        meta: TrialMeta {
            subject: s.subject.id,
            motion: s.motion.name().to_string(),
            seed: s.seed,
            ..TrialMeta::default()
        },
        runner: Box::new(move || s.simulate(opts)),
    });
    trials.chain(training).collect()
}

const HALLWAY_FRAME: &str = "navigation frame of marker 1, z-up, metres; truth = sensor position (8 cm above the floor at mid-stance)";

fn hallway(cfg: &SimulateConfig) -> Result<HallwayIndex> {
    let camp = hallway_campaign(cfg.subjects, cfg.seed);
    let opts = SimOptions {
        sensor: cfg.sensor,
        mocap: None,
    };
    let mut trials = run_jobs(&cfg.out, hallway_jobs(&camp, &opts))?;
    let campaign = write_campaign(cfg)?;
    let training = trials.split_off(camp.trials.len());
    let walk = sim::HallwayKind::Walk.segments();
    Ok(HallwayIndex {
        format: HallwayIndex::FORMAT.to_string(),
        version: HallwayIndex::VERSION,
        campaign,
        corner: footmark_core::hallway::CORNER,
        frame: HALLWAY_FRAME.to_string(),
        markers: hallway_markers(&camp.markers),
        path_length_m: sim::PathPlan::hallway(&walk, 0.0, 0.0).length_m(),
        rate_hz: cfg.sensor.sample_rate_hz,
        scenario: Scenario::Hallway.name().to_string(),
        seed: cfg.seed,
        sensor: cfg.sensor,
        subjects: subject_entries(&camp.subjects)?,
        training,
        trials,
        visits: camp.visits.clone(),
    })
}

/// The benchmark campaign (thresholds tuned on simulated motion capture, classifiers
/// trained, manifest for `footmark bench`) on the default sensor the tuning assumes: the
/// manifest's path, or `None` for another sensor.
fn write_campaign(cfg: &SimulateConfig) -> Result<Option<String>> {
    if cfg.sensor != SensorModel::default() {
        return Ok(None);
    }
    let dir = cfg.out.join("campaign");
    let manifest = crate::simulated_campaign::SimulatedCampaign {
        subjects: cfg.subjects,
        trials_per_kind: sim::HALLWAY_TRIALS_PER_KIND,
        seed: cfg.seed,
    }
    .write(&dir)
    .name_file(&dir)?;
    Ok(Some(manifest.display().to_string()))
}

/// The hallway markers (ids from 1) with their positions \[m\] and yaws \[rad\].
fn hallway_markers(markers: &[Vector3<f64>]) -> Vec<MarkerEntry> {
    (1..)
        .zip(markers.iter().zip(footmark_core::hallway::MARKER_YAW_RAD))
        .map(|(id, (p, yaw_rad))| MarkerEntry {
            id,
            position: *p,
            yaw_rad,
        })
        .collect()
}

fn circle_jobs<'a>(specs: &'a [sim::SessionTrial], opts: &'a SimOptions) -> Vec<Job<'a>> {
    specs
        .iter()
        .map(|s| Job {
            sub: "trials",
            stem: s.name(),
            meta: TrialMeta {
                subject: s.subject.id,
                motion: s.motion.name().to_string(),
                seed: s.seed,
                label: Some(s.motion.label()),
                ..TrialMeta::default()
            },
            runner: Box::new(move || s.simulate(opts)),
        })
        .collect()
}

fn sessions(cfg: &SimulateConfig, all_motions: bool) -> Result<CircleIndex> {
    let opts = SimOptions {
        sensor: cfg.sensor,
        ..mocap_options()
    };
    let subjects: Vec<Subject> = (1..=cfg.subjects)
        .map(|id| Subject::seeded(id, cfg.seed))
        .collect();
    let specs: Vec<_> = subjects
        .iter()
        .flat_map(|s| {
            if all_motions {
                classifier_session(s, cfg.seed)
            } else {
                [MotionType::Walking, MotionType::Running]
                    .iter()
                    .map(|&m| mocap_session(s, m, cfg.seed))
                    .collect()
            }
        })
        .collect();
    let trials = run_jobs(&cfg.out, circle_jobs(&specs, &opts))?;
    let (format, scenario) = if all_motions {
        (CLASSIFIER_FORMAT, Scenario::Classifier)
    } else {
        (MOCAP_FORMAT, Scenario::Mocap)
    };
    Ok(CircleIndex {
        format: format.to_string(),
        version: INDEX_VERSION,
        circle_radius_m: sim::CIRCLE_RADIUS_M,
        laps: sim::CIRCLE_LAPS,
        mocap: opts.mocap,
        rate_hz: cfg.sensor.sample_rate_hz,
        scenario: scenario.name().to_string(),
        seed: cfg.seed,
        sensor: cfg.sensor,
        subjects: subject_entries(&subjects)?,
        trials,
    })
}

/// The files `survey` writes.
const SURVEY_FILES: [&str; 6] = [
    "forward.csv",
    "backward.csv",
    "layout.json",
    "truth.json",
    "forward.gsi",
    "backward.gsi",
];

fn survey(cfg: &SimulateConfig) -> Result<SurveyIndex> {
    use footmark_survey::instrument::InstrumentSpec;
    let spec = InstrumentSpec::ms50();
    let s = footmark_survey::sim::simulate_hallway_survey(cfg.seed, &spec);
    footmark_survey::sim::write_survey_sim(&s, &cfg.out).name_file(&cfg.out)?;
    footmark_survey::sim::write_survey_gsi(&s, &cfg.out).name_file(&cfg.out)?;
    Ok(SurveyIndex {
        format: SurveyIndex::FORMAT.to_string(),
        version: SurveyIndex::VERSION,
        files: SURVEY_FILES.map(String::from).into(),
        instrument: "Leica Nova MS50 (1 arc second, 1 mm + 1.5 ppm)".to_string(),
        route_length_m: s.route_length_m,
        scenario: Scenario::Survey.name().to_string(),
        seed: cfg.seed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_index_of_another_format_or_version_is_refused() {
        let what = |text: &str| parse_index(text).unwrap_err().0;
        assert_eq!(
            what(r#"{"format":"footmark-map","version":1}"#),
            "`format`: footmark-map is not a footmark simulate index"
        );
        assert_eq!(
            what(r#"{"format":"footmark-sim-survey","version":2}"#),
            "`version`: footmark-sim-survey version 1 expected"
        );
        assert_eq!(
            what(r#"{"scenario":"survey"}"#),
            "`format`: missing (not a footmark simulate index)"
        );
        let (what, source) = parse_index("[").unwrap_err();
        assert_eq!(what, "not a JSON object");
        assert!(source.is_some());
    }
}
