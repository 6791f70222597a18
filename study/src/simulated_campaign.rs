//! The simulated campaign of the paper (five subjects; walking, running and run/walk;
//! three trials each) written as files and a manifest: simulated hallway trials (the
//! simulator of footmark-ins), per-subject thresholds tuned by F-beta on simulated
//! motion-capture sessions (footmark-ins `tune`), and per-subject walk/run classifiers
//! trained on the campaign's training sessions (footmark-ins `classify`).

use footmark_benchmark::campaign::{ManifestWriter, Motion};
use footmark_benchmark::triggers::ClockMode;
use footmark_benchmark::BenchError;
use footmark_classify::{sliding_starts, FeatureKind, FeatureMatrix, Model, SvmParams};
use footmark_classify::{FeatureSpec, WindowConfig};
use footmark_ins::detect::Detector;
use footmark_ins::tune::{LogGrid, MocapDetector, Sweep};
use footmark_sim::{
    hallway_campaign, mocap_options, mocap_session, write_triggers_csv, HallwayCampaign,
    HallwayKind, HallwayTrialSpec, MotionType, SimOptions, Subject,
};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatedCampaign {
    /// Subjects (1..=5 in the paper).
    pub subjects: usize,
    /// Seed of every random step.
    pub seed: u64,
    /// Trials per subject and motion (at most 3, the paper's).
    pub trials_per_kind: usize,
}

impl Default for SimulatedCampaign {
    fn default() -> Self {
        Self {
            subjects: 5,
            seed: 2017,
            trials_per_kind: 3,
        }
    }
}

fn err(msg: String) -> BenchError {
    BenchError::Input(msg)
}

/// F-beta optimal gamma of a subject and motion (walking or running) from a simulated
/// motion-capture session.
fn tune_gamma(subject: &Subject, m: MotionType, seed: u64) -> Result<f64, BenchError> {
    let session = mocap_session(subject, m, seed);
    let sim = session
        .simulate(&mocap_options())
        .map_err(|e| err(format!("simulating {}: {e}", session.name())))?;
    let d = footmark_ins::tune::defaults(m).map_err(|e| err(e.to_string()))?;
    let truth = MocapDetector::new(d.speed_threshold_mps)
        .and_then(|det| det.truth(&sim.log))
        .map_err(|e| err(format!("motion-capture truth of {}: {e}", session.name())))?;
    let stat = Detector::paper()
        .statistic(&sim.log)
        .map_err(|e| err(format!("statistic of {}: {e}", session.name())))?;
    let sweep = Sweep::new(&stat, &truth.zv, d.beta2)
        .map_err(|e| err(format!("F-beta sweep of {}: {e}", session.name())))?;
    let best = sweep
        .grid_optimum(&LogGrid::paper())
        .map_err(|e| err(format!("F-beta optimum of {}: {e}", session.name())))?;
    Ok(best.gamma)
}

/// A manifest row of a subject: (id, gamma walking, gamma running, model file).
type SubjectRow = (String, f64, f64, Option<PathBuf>);
/// A manifest row of a trial: (id, subject, motion, IMU file, trigger file).
type TrialRow = (String, String, Motion, PathBuf, PathBuf);

impl SimulatedCampaign {
    /// Simulates, tunes, trains and writes everything into `dir`; returns the manifest
    /// path (`dir/campaign.toml`). Deterministic for a given value of `self`.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, BenchError> {
        std::fs::create_dir_all(dir).map_err(|e| BenchError::write(dir, e))?;
        let camp = hallway_campaign(self.subjects, self.seed);
        let opts = SimOptions {
            mocap: None,
            ..mocap_options()
        };
        // thresholds and classifiers per subject
        let subjects: Vec<SubjectRow> = camp
            .subjects
            .par_iter()
            .map(|s| self.subject_row(&camp, s, &opts, dir))
            .collect::<Result<_, _>>()?;
        // hallway trials
        let specs: Vec<_> = camp
            .trials
            .iter()
            .filter(|t| t.number <= self.trials_per_kind)
            .collect();
        std::fs::create_dir_all(dir.join("trials"))
            .map_err(|e| BenchError::write(&dir.join("trials"), e))?;
        let trials: Vec<TrialRow> = specs
            .par_iter()
            .map(|spec| write_trial(spec, &opts, dir))
            .collect::<Result<_, _>>()?;
        let w = self.manifest(&camp, subjects, trials);
        let path = dir.join("campaign.toml");
        let text = w.to_toml();
        footmark_core::atomic::write_atomic(&path, |f| f.write_all(text.as_bytes()))
            .map_err(|e| BenchError::write(&path, e))?;
        Ok(path)
    }

    /// Tunes subject `s`'s thresholds, trains its walk/run classifier on its training
    /// sessions and saves it as `dir/models/subject<id>.json`.
    fn subject_row(
        &self,
        camp: &HallwayCampaign,
        s: &Subject,
        opts: &SimOptions,
        dir: &Path,
    ) -> Result<SubjectRow, BenchError> {
        let gw = tune_gamma(s, MotionType::Walking, self.seed)?;
        let gr = tune_gamma(s, MotionType::Running, self.seed)?;
        let model = train_walk_run(camp, s, opts)?;
        let rel = PathBuf::from(format!("models/subject{}.json", s.id));
        let path = dir.join(&rel);
        std::fs::create_dir_all(dir.join("models"))
            .map_err(|e| BenchError::write(&dir.join("models"), e))?;
        model
            .save(&path)
            .map_err(|e| err(format!("{}: {e}", path.display())))?;
        Ok((format!("{}", s.id), gw, gr, Some(rel)))
    }

    /// The manifest: inline markers, the route through the corner, the rows.
    fn manifest(
        &self,
        camp: &HallwayCampaign,
        subjects: Vec<SubjectRow>,
        trials: Vec<TrialRow>,
    ) -> ManifestWriter {
        let markers: BTreeMap<u32, _> = camp
            .markers
            .iter()
            .enumerate()
            .map(|(i, p)| (i as u32 + 1, *p))
            .collect();
        let c = footmark_core::hallway::CORNER;
        let route: Vec<[f64; 2]> = [camp.markers.first(), Some(&c), camp.markers.last()]
            .into_iter()
            .flatten()
            .map(|p| [p.x, p.y])
            .collect();
        ManifestWriter {
            name: format!(
                "simulated hallway ({} subjects, seed {})",
                self.subjects, self.seed
            ),
            map_file: None,
            markers,
            route: Some(route),
            subjects,
            trials,
            clock: ClockMode::Same,
        }
    }
}

/// Subject `s`'s walk (class 0) / run (class 1) classifier on the paper's features,
/// trained on its training sessions of `camp`.
fn train_walk_run(
    camp: &HallwayCampaign,
    s: &Subject,
    opts: &SimOptions,
) -> Result<Model, BenchError> {
    let mut logs = Vec::new();
    for t in camp.training.iter().filter(|t| t.subject.id == s.id) {
        let sim = t
            .simulate(opts)
            .map_err(|e| err(format!("simulating {}: {e}", t.name())))?;
        let class = usize::from(t.motion != MotionType::Walking);
        logs.push((sim.log, sim.stance, class));
    }
    let rate = logs.first().map(|l| l.0.rate_hz()).unwrap_or(125.0);
    let window = WindowConfig::paper(rate).map_err(|e| err(format!("classifier window: {e}")))?;
    let spec = FeatureSpec {
        kind: FeatureKind::Paper,
        window,
    };
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (log, still, class) in &logs {
        let starts = sliding_starts(log.len(), window.k, window.k / 2);
        x.append(&spec.extract(log, &starts));
        // Standing (a window with the foot still throughout) is walking's class in both
        // sessions: either threshold detects it, and one label keeps the classes apart.
        y.extend(starts.iter().map(|&s| {
            if still[s..s + window.k].iter().all(|&z| z) {
                0
            } else {
                *class
            }
        }));
    }
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    Model::train(vec!["walk".into(), "run".into()], spec, &x, &y, &params)
        .map_err(|e| err(format!("training the classifier of subject {}: {e}", s.id)))
}

/// Simulates hallway trial `spec` and writes its IMU and trigger files under
/// `dir/trials/`.
fn write_trial(
    spec: &HallwayTrialSpec,
    opts: &SimOptions,
    dir: &Path,
) -> Result<TrialRow, BenchError> {
    let sim = spec
        .simulate(opts)
        .map_err(|e| err(format!("simulating {}: {e}", spec.name())))?;
    let name = spec.name();
    let imu = PathBuf::from(format!("trials/{name}.csv"));
    let trig = PathBuf::from(format!("trials/{name}-triggers.csv"));
    footmark_io::write_imu_csv(&dir.join(&imu), &sim.log)
        .map_err(|e| BenchError::write(&dir.join(&imu), e))?;
    write_triggers_csv(&dir.join(&trig), &sim)
        .map_err(|e| BenchError::write(&dir.join(&trig), e))?;
    let motion = match spec.kind {
        HallwayKind::Walk => Motion::Walking,
        HallwayKind::Run => Motion::Running,
        HallwayKind::RunWalk => Motion::RunWalk,
    };
    Ok((name, format!("{}", spec.subject.id), motion, imu, trig))
}
