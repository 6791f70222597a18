//! `footmark simulate`: simulated campaigns with known truth (IMU, triggers, labels, survey).

use super::common::print_json;
use super::common::NameFile;
use anyhow::Context;
use footmark_sim::{
    self as sim, classifier_session, hallway_campaign, mocap_options, mocap_session, MotionType,
    SensorModel, SimOptions, SimTrial, Subject,
};
use footmark_study::summaries::SimulateSummary;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Which campaign to simulate.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scenario {
    /// The paper's hallway: subjects x {walk, run, run_walk} x 3 trials, plus training data
    Hallway,
    /// Motion-capture circle sessions: walking and running, 10 laps of a 3 m circle
    Mocap,
    /// Classifier data: the six motion types per subject on the circle (ladder: 10 climbs)
    Classifier,
    /// The hallway's marker survey (forward and backward passes, layout, truth)
    Survey,
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark simulate --scenario hallway --subjects 5 --seed 1 --out out/sim/hallway --json\n  footmark simulate --scenario mocap --subjects 2 --seed 7 --out out/sim/mocap\n  footmark simulate --scenario survey --seed 3 --out out/sim/survey"
)]
pub struct Args {
    /// Campaign to simulate
    #[arg(long, value_enum)]
    pub scenario: Scenario,
    /// Number of subjects (ids 1..=N, each with seeded gait variation)
    #[arg(long, default_value_t = 5)]
    pub subjects: usize,
    /// Seed: the same seed gives byte-identical files
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (created if missing)
    #[arg(long)]
    pub out: PathBuf,
    /// Noise-free sensor (no noise, bias, scale, misalignment, jitter or saturation)
    #[arg(long)]
    pub ideal: bool,
    /// IMU sample rate \[Hz\]
    #[arg(long, value_name = "HZ", default_value_t = 125.0)]
    pub rate: f64,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn sensor(a: &Args) -> SensorModel {
    if a.ideal {
        SensorModel::ideal(a.rate)
    } else {
        SensorModel {
            sample_rate_hz: a.rate,
            ..SensorModel::default()
        }
    }
}

/// Writes one trial's files into `dir` as `<stem>.csv`, `<stem>.mat`, `<stem>_motion.csv`,
/// `<stem>_truth.csv` and (when it has markers) `<stem>_triggers.csv`; returns its index
/// entry with paths relative to `root`.
fn write_trial(root: &Path, sub: &str, stem: &str, trial: &SimTrial) -> anyhow::Result<Value> {
    let dir = root.join(sub);
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let rel = |suffix: &str| format!("{sub}/{stem}{suffix}");
    let csv = dir.join(format!("{stem}.csv"));
    sim::write_imu_csv(&csv, trial).name_file(&csv)?;
    let mat = dir.join(format!("{stem}.mat"));
    sim::write_pyshoe_mat(&mat, trial).name_file(&mat)?;
    let motion = dir.join(format!("{stem}_motion.csv"));
    sim::write_motion_csv(&motion, trial).name_file(&motion)?;
    let truth = dir.join(format!("{stem}_truth.csv"));
    footmark_io::write_trajectory_csv(&truth, &trial.truth).name_file(&truth)?;
    let mut v = json!({
        "imu_csv": rel(".csv"),
        "imu_mat": rel(".mat"),
        "motion_file": rel("_motion.csv"),
        "truth_file": rel("_truth.csv"),
        "samples": trial.log.len(),
        "duration_s": trial.log.duration_s(),
        "stance_fraction": trial.stance.iter().filter(|s| **s).count() as f64 / trial.stance.len() as f64,
    });
    if !trial.triggers.is_empty() {
        let trig = dir.join(format!("{stem}_triggers.csv"));
        sim::write_triggers_csv(&trig, trial).name_file(&trig)?;
        v["triggers"] = json!(rel("_triggers.csv"));
        v["triggers_s"] = json!(trial.triggers);
        v["marker_pass_s"] = json!(trial.marker_pass_s);
        v["visits"] = json!(trial.marker_visits);
    }
    Ok(v)
}

fn vec3(p: &nalgebra::Vector3<f64>) -> Value {
    json!([p.x, p.y, p.z])
}

fn write_index(path: &Path, v: &Value) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(v)?;
    footmark_core::atomic::write_atomic(path, |w| {
        w.write_all(text.as_bytes())?;
        w.write_all(b"\n")
    })
    .name_file(path)
}

fn subject_json(s: &Subject) -> Result<Value, sim::SimError> {
    Ok(json!({
        "id": s.id,
        "walking": s.gait(MotionType::Walking)?,
        "running": s.gait(MotionType::Running)?,
        "trigger_delay_s": s.trigger_delay_s,
    }))
}

/// A named job: (sub-folder, stem, index fields, runner).
type Job<'a> = (
    &'static str,
    String,
    Value,
    Box<dyn Fn() -> Result<SimTrial, sim::SimError> + Send + Sync + 'a>,
);

fn run_jobs(root: &Path, jobs: Vec<Job<'_>>) -> anyhow::Result<Vec<Value>> {
    let bar = footmark_core::progress::bar(Some(jobs.len()));
    let out: Vec<anyhow::Result<Value>> = jobs
        .par_iter()
        .map(|(sub, stem, extra, runner)| {
            let trial = runner().with_context(|| format!("simulating {stem}"))?;
            let mut v = write_trial(root, sub, stem, &trial)?;
            if let (Some(o), Some(e)) = (v.as_object_mut(), extra.as_object()) {
                for (k, x) in e {
                    o.insert(k.clone(), x.clone());
                }
            }
            o_name(&mut v, stem);
            bar.inc(1);
            Ok(v)
        })
        .collect();
    bar.finish_and_clear();
    out.into_iter().collect()
}

fn o_name(v: &mut Value, stem: &str) {
    if let Some(o) = v.as_object_mut() {
        o.insert("name".into(), json!(stem));
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    if a.subjects == 0 && a.scenario != Scenario::Survey {
        anyhow::bail!("--subjects must be at least 1");
    }
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("creating output folder {}", a.out.display()))?;
    let sensor = sensor(&a);
    sensor.validate().context("--rate")?;
    let started = std::time::Instant::now();
    let (index_name, index) = match a.scenario {
        Scenario::Hallway => ("hallway.json", hallway(&a, sensor)?),
        Scenario::Mocap => ("mocap.json", sessions(&a, sensor, false)?),
        Scenario::Classifier => ("classifier.json", sessions(&a, sensor, true)?),
        Scenario::Survey => ("survey.json", survey(&a)?),
    };
    let index_path = a.out.join(index_name);
    write_index(&index_path, &index)?;
    let trials = index["trials"].as_array().map_or(0, |t| t.len())
        + index["training"].as_array().map_or(0, |t| t.len());
    let samples: u64 = ["trials", "training"]
        .iter()
        .filter_map(|k| index[*k].as_array())
        .flatten()
        .filter_map(|t| t["samples"].as_u64())
        .sum();
    let summary = SimulateSummary {
        format: SimulateSummary::format(),
        version: SimulateSummary::version(),
        scenario: index["scenario"].as_str().unwrap_or_default().to_string(),
        seed: a.seed,
        subjects: a.subjects,
        out: a.out.display().to_string(),
        index: index_path.display().to_string(),
        trials,
        samples,
        elapsed_s: started.elapsed().as_secs_f64(),
    };
    if a.json {
        print_json(&serde_json::to_value(&summary)?)
    } else {
        let what = match index["files"].as_array() {
            // a survey writes files, no IMU trials
            Some(files) if trials == 0 => format!("{} files", files.len()),
            _ => format!("{trials} trials, {samples} samples"),
        };
        println!(
            "{}: {what}, index {} ({:.1} s)",
            index["scenario"].as_str().unwrap_or(""),
            index_path.display(),
            started.elapsed().as_secs_f64()
        );
        Ok(())
    }
}

fn hallway(a: &Args, sensor: SensorModel) -> anyhow::Result<Value> {
    let camp = hallway_campaign(a.subjects, a.seed);
    let opts = SimOptions {
        sensor,
        mocap: None,
    };
    let mut jobs: Vec<Job<'_>> = Vec::new();
    for spec in &camp.trials {
        let extra = json!({
            "subject": spec.subject.id,
            "motion": spec.kind.name(),
            "trial": spec.number,
            "seed": spec.seed,
            "segments": spec.kind.segments().map(|m| m.name()),
        });
        jobs.push((
            "trials",
            spec.name(),
            extra,
            Box::new(move || spec.simulate(&opts)),
        ));
    }
    for s in &camp.training {
        let extra = json!({ "subject": s.subject.id, "motion": s.motion.name(), "seed": s.seed });
        jobs.push((
            "training",
            format!("{}_train", s.name()),
            extra,
            Box::new(move || s.simulate(&opts)),
        ));
    }
    let n_trials = camp.trials.len();
    let mut entries = run_jobs(&a.out, jobs)?;
    let campaign = write_campaign(a, sensor)?;
    let training = entries.split_off(n_trials);
    Ok(json!({
        "scenario": "hallway",
        "seed": a.seed,
        "rate_hz": sensor.sample_rate_hz,
        "sensor": sensor,
        "frame": "navigation frame of marker 1, z-up, metres; truth = sensor position (8 cm above the floor at mid-stance)",
        "markers": hallway_markers(&camp.markers),
        "corner": vec3(&footmark_core::hallway::CORNER),
        "visits": camp.visits,
        "path_length_m": sim::PathPlan::hallway(&sim::HallwayKind::Walk.segments(), 0.0, 0.0).length_m(),
        "subjects": camp.subjects.iter().map(subject_json).collect::<Result<Vec<_>, _>>()?,
        "trials": entries,
        "training": training,
        "campaign": campaign,
    }))
}

/// The benchmark campaign (thresholds tuned on simulated motion capture, classifiers
/// trained, manifest for `footmark bench`) on the default sensor the tuning assumes: the
/// manifest's path, or null for another sensor.
fn write_campaign(a: &Args, sensor: SensorModel) -> anyhow::Result<Value> {
    if sensor != SensorModel::default() {
        return Ok(json!(null));
    }
    let dir = a.out.join("campaign");
    let manifest = footmark_benchmark::SimulatedCampaign {
        subjects: a.subjects,
        trials_per_kind: sim::HALLWAY_TRIALS_PER_KIND,
        seed: a.seed,
    }
    .write(&dir)
    .name_file(&dir)?;
    Ok(json!(manifest.display().to_string()))
}

/// The hallway markers (ids from 1) with their positions \[m\] and yaws \[rad\].
fn hallway_markers(markers: &[nalgebra::Vector3<f64>]) -> Vec<Value> {
    (markers
        .iter()
        .zip(footmark_core::hallway::MARKER_YAW_RAD)
        .enumerate())
    .map(|(i, (p, yaw))| json!({ "id": i + 1, "position": vec3(p), "yaw_rad": yaw }))
    .collect()
}

fn sessions(a: &Args, sensor: SensorModel, all_motions: bool) -> anyhow::Result<Value> {
    let opts = SimOptions {
        sensor,
        ..mocap_options()
    };
    let subjects: Vec<Subject> = (1..=a.subjects)
        .map(|id| Subject::seeded(id, a.seed))
        .collect();
    let specs: Vec<_> = subjects
        .iter()
        .flat_map(|s| {
            if all_motions {
                classifier_session(s, a.seed)
            } else {
                [MotionType::Walking, MotionType::Running]
                    .iter()
                    .map(|&m| mocap_session(s, m, a.seed))
                    .collect()
            }
        })
        .collect();
    let jobs: Vec<Job<'_>> = specs
        .iter()
        .map(|s| -> Job<'_> {
            let extra = json!({
                "subject": s.subject.id,
                "motion": s.motion.name(),
                "label": s.motion.label(),
                "seed": s.seed,
            });
            (
                "trials",
                s.name(),
                extra,
                Box::new(move || s.simulate(&opts)),
            )
        })
        .collect();
    let entries = run_jobs(&a.out, jobs)?;
    Ok(json!({
        "scenario": if all_motions { "classifier" } else { "mocap" },
        "seed": a.seed,
        "rate_hz": sensor.sample_rate_hz,
        "sensor": sensor,
        "mocap": opts.mocap,
        "circle_radius_m": sim::CIRCLE_RADIUS_M,
        "laps": sim::CIRCLE_LAPS,
        "subjects": subjects.iter().map(subject_json).collect::<Result<Vec<_>, _>>()?,
        "trials": entries,
    }))
}

fn survey(a: &Args) -> anyhow::Result<Value> {
    use footmark_survey::instrument::InstrumentSpec;
    let spec = InstrumentSpec::ms50();
    let s = footmark_survey::sim::simulate_hallway_survey(a.seed, &spec);
    footmark_survey::sim::write_survey_sim(&s, &a.out).name_file(&a.out)?;
    footmark_survey::sim::write_survey_gsi(&s, &a.out).name_file(&a.out)?;
    Ok(json!({
        "scenario": "survey",
        "seed": a.seed,
        "instrument": "Leica Nova MS50 (1 arc second, 1 mm + 1.5 ppm)",
        "files": ["forward.csv", "backward.csv", "layout.json", "truth.json", "forward.gsi", "backward.gsi"],
        "route_length_m": s.route_length_m,
    }))
}
