//! The demo: the whole pipeline on simulated data (no files needed): motion-capture
//! sessions -> threshold tuning (Fig. 5a-d, Table I) -> classifier training (Fig. 3, 6)
//! -> survey (map, summary) -> hallway benchmark (Fig. 4, Table II) -> report. Each step
//! is a function over a [`ReportInput`] that it fills; results are seeded and
//! deterministic.

use crate::error::{NameFile, NameWrite};
use crate::table1::{table1_sweep, Table1Config};
use crate::train::WindowSets;
use crate::{Result, StudyError};
use footmark_benchmark::CampaignResult;
use footmark_classify::{
    ConfusionMatrix, FeatureKind, FeatureSpec, Model, PaperProtocol, SvmParams, WindowConfig,
};
use footmark_reports::classification::ClassificationFigure;
use footmark_reports::confusion::ConfusionFigure;
use footmark_reports::hallway::{HallwayFigure, MapMarker, TrackVariant, VariantTrack};
use footmark_reports::report::{write_report, ReportInput, ReportOutput};
use footmark_reports::survey_map::{SurveyMapFigure, SurveyMarker};
use footmark_sim::{MotionType, SimOptions, Subject};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The demo's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoConfig {
    /// Output folder: results/ (JSON) and report/.
    pub out: PathBuf,
    /// Simulated subjects (1..=5; the paper's campaign: 5).
    pub subjects: u32,
    /// Hallway trials per subject and kind (1..=3).
    pub trials: u32,
    /// Seed of every random step.
    pub seed: u64,
    /// PNG resolution of the report [pixels per pt].
    pub png_scale: f32,
}

/// What the demo produced.
pub struct DemoOutput {
    /// The report input written to results/report-input.json.
    pub input: ReportInput,
    /// Its file.
    pub input_path: PathBuf,
    /// The written report.
    pub report: ReportOutput,
    /// The hallway campaign's result (also results/bench.json).
    pub bench: CampaignResult,
    /// Mean per-class accuracy of the six-class classifier.
    pub six_class_mean_accuracy: f64,
    /// Wall time \[s\] (not deterministic).
    pub elapsed_s: f64,
}

/// Motion-capture sessions per subject: Table I, Fig. 5a-d ([`crate::table1`]).
pub fn tune_step(input: &mut ReportInput, subjects: u32, seed: u64) -> Result<()> {
    let s = table1_sweep(&Table1Config::paper(subjects as usize, seed))?;
    input.sweeps.extend(s.sweeps);
    input.table1.extend(s.table1);
    input.speed = s.speed.or(input.speed.take());
    input.mocap = s.mocap.or(input.mocap.take());
    Ok(())
}

/// The simulated hallway survey (forward and backward passes, MS50 noise): marker map
/// with Monte Carlo 1-sigma ellipses and the loop closure (survey map, summary table).
pub fn survey_step(input: &mut ReportInput, seed: u64) -> Result<()> {
    use footmark_survey::chain::MarkerFitter;
    use footmark_survey::instrument::InstrumentSpec;
    use footmark_survey::pipeline::Surveyor;
    use footmark_survey::uncertainty::MonteCarlo;
    let spec = InstrumentSpec::ms50();
    let sim = footmark_survey::sim::simulate_hallway_survey(seed, &spec);
    let mut surveyor = Surveyor::new(MarkerFitter::new(sim.layout.clone()));
    surveyor.path_length_m = Some(sim.route_length_m);
    surveyor.monte_carlo = Some(MonteCarlo {
        spec,
        samples: 200,
        seed,
        progress: false,
    });
    let res = (surveyor.run(&sim.forward, Some(&sim.backward)))
        .map_err(|source| StudyError::SimulatedSurvey { source })?;
    let lc = (res.map.loop_closure.as_ref()).ok_or(StudyError::NoLoopClosure)?;
    input.survey = Some(SurveyMapFigure {
        campaign: "simulated UTIAS hallway".into(),
        markers: (res.map.markers.iter())
            .map(|m| SurveyMarker {
                id: m.id,
                p_nav: m.t_nav_marker.translation.vector,
                cov_xy: m.covariance.fixed_view::<2, 2>(0, 0).into_owned(),
            })
            .collect(),
        backward: Vec::new(),
        loop_closure_error_m: lc.translation_m,
        path_length_m: lc.path_length_m,
    });
    input
        .inputs
        .push("simulated: hallway survey, MS50 noise, 200 Monte Carlo samples".into());
    Ok(())
}

/// The six-class classifier on simulated subjects with the paper's protocol (1000 samples
/// dropped at each end, first half for training, second half for testing, 200 windows per
/// half): Fig. 6. Returns the mean per-class accuracy.
pub fn classifier_step(input: &mut ReportInput, subjects: u32, seed: u64) -> Result<f64> {
    use footmark_sim::classifier_session;
    let opts = SimOptions::default();
    let names: Vec<String> = MotionType::GAITS
        .iter()
        .map(|m| m.name().to_string())
        .collect();
    let protocol = PaperProtocol {
        crop: 1000,
        windows_per_half: 200,
    };
    let mut sets: Option<WindowSets> = None;
    for id in 1..=subjects as usize {
        let subject = Subject::seeded(id, seed);
        for s in classifier_session(&subject, seed) {
            let t = (s.simulate(&opts)).map_err(StudyError::simulating(s.name()))?;
            let w = match &mut sets {
                Some(w) => w,
                None => sets.insert(WindowSets::new(FeatureSpec {
                    kind: FeatureKind::Paper,
                    window: WindowConfig::paper(t.log.rate_hz())?,
                })),
            };
            w.add(&t.log, s.motion.label(), &protocol, &s.name())?;
        }
    }
    let w = sets.ok_or(StudyError::NoClassifierSessions)?;
    let params = SvmParams {
        gamma: 1.0 / w.spec.dim() as f64,
        c: 10.0,
        ..SvmParams::default()
    };
    let model = Model::train(names.clone(), w.spec, &w.train, &w.train_y, &params)?;
    let pred = model.predict(&w.test)?;
    let cm = ConfusionMatrix::new(names.clone(), &w.test_y, &pred);
    input.confusion = Some(ConfusionFigure {
        classes: names,
        counts: (cm.counts.iter())
            .map(|r| r.iter().map(|&c| c as u64).collect())
            .collect(),
    });
    input.inputs.push(format!(
        "simulated: six-class classifier sessions, {subjects} subjects, paper features (K = {})",
        w.spec.window.k
    ));
    Ok(cm.mean_accuracy())
}

/// Fig. 3: `model` (the campaign's walk/run classifier of subject 1, as the paper's
/// binary classifier) on subject 1's simulated run/walk hallway trial: raw window classes
/// and the paper's mean filter (w_s = 15, 0.2) against the simulated motion at each
/// window centre (jogging, running and sprinting count as run).
pub fn run_walk_classification(
    model: &Model,
    seed: u64,
    opts: &SimOptions,
) -> Result<ClassificationFigure> {
    use footmark_ins::adaptive::MeanFilter;
    use footmark_sim::{hallway_campaign, HallwayKind};
    let running = |m: MotionType| {
        matches!(
            m,
            MotionType::Jogging | MotionType::Running | MotionType::Sprinting
        )
    };
    let spec = (hallway_campaign(1, seed).trials.into_iter())
        .find(|t| t.kind == HallwayKind::RunWalk)
        .ok_or(StudyError::NoRunWalkTrial)?;
    let trial = (spec.simulate(opts)).map_err(StudyError::simulating(spec.name()))?;
    let is_run: Vec<bool> = model.classes.iter().map(|c| c == "run").collect();
    let hop = (model.features.window.k / 5).max(1);
    let w = model.classify_log(&trial.log, hop, &spec.name())?;
    let raw: Vec<bool> = (w.class.iter())
        .map(|&c| is_run.get(c).copied().unwrap_or(false))
        .collect();
    let filtered = MeanFilter::default().apply(&raw);
    let last = trial.log.len().saturating_sub(1);
    let centres: Vec<usize> = w.starts.iter().map(|&s| (s + w.k / 2).min(last)).collect();
    let t = trial.log.t();
    Ok(ClassificationFigure {
        trial: format!("simulated subject 1, run/walk ({})", spec.name()),
        classes: vec!["walk".into(), "run".into()],
        t: centres.iter().map(|&c| t[c]).collect(),
        truth: (centres.iter())
            .map(|&c| usize::from(running(trial.motion[c])))
            .collect(),
        unfiltered: raw.iter().map(|&r| usize::from(r)).collect(),
        filtered: filtered.iter().map(|&r| usize::from(r)).collect(),
    })
}

/// Fig. 4b-d: the tracks of one trial (the first run/walk one) with the campaign's map:
/// one panel per variant of the campaign (manifest order).
pub fn hallway_figure(
    res: &CampaignResult,
    loaded: &footmark_benchmark::Campaign,
) -> Option<HallwayFigure> {
    let t = (res.trials.iter())
        .find(|t| t.motion == footmark_benchmark::Motion::RunWalk)
        .or(res.trials.first())?;
    let tracks = (t.variants.iter())
        .map(|v| VariantTrack {
            variant: TrackVariant::of_variant(&v.variant),
            positions: (v.track_xy.iter())
                .map(|p| nalgebra::Vector3::new(p[0], p[1], 0.0))
                .collect(),
        })
        .collect();
    Some(HallwayFigure {
        trial: format!("subject {}, {}", t.subject, t.id),
        markers: (loaded.markers.iter())
            .map(|(id, p)| MapMarker { id: *id, p_nav: *p })
            .collect(),
        tracks,
    })
}

/// The simulated hallway campaign (per-subject thresholds from motion-capture sessions,
/// per-subject classifiers, walking / running / run-walk trials) written under `dir`:
/// Table II, Fig. 3 and Fig. 4b-d; the result is also written to `dir/bench.json`.
pub fn bench_step(
    input: &mut ReportInput,
    subjects: u32,
    trials: u32,
    seed: u64,
    dir: &Path,
) -> Result<CampaignResult> {
    let campaign = crate::simulated_campaign::SimulatedCampaign {
        subjects: subjects as usize,
        seed,
        trials_per_kind: trials as usize,
    };
    let manifest = (campaign.write(&dir.join("campaign")))
        .map_err(|source| StudyError::SimulatedCampaign { source })?;
    let opts = footmark_benchmark::RunOptions::default();
    let res = footmark_benchmark::run_campaign(&manifest, &opts).map_err(|source| {
        StudyError::Benchmark {
            manifest: manifest.clone(),
            source,
        }
    })?;
    input.table2.push(res.table2.clone());
    let loaded = footmark_benchmark::Campaign::load(&manifest)?;
    let model_path = (loaded.subjects.get("1").and_then(|s| s.model.clone()))
        .ok_or(StudyError::NoSubjectModel)?;
    let model = Model::load(&model_path)?; // names the file
    input.classification = Some(
        run_walk_classification(&model, seed, &SimOptions::default()).map_err(|e| {
            StudyError::Fig3 {
                source: Box::new(e),
            }
        })?,
    );
    input.inputs.push(
        "simulated: subject 1 run/walk hallway trial, the campaign's walk/run classifier of subject 1 and the paper's mean filter (Fig. 3)"
            .into(),
    );
    if let Some(h) = hallway_figure(&res, &loaded) {
        input.hallway = Some(h);
    }
    write_json(&dir.join("bench.json"), &serde_json::to_value(&res)?)?;
    input.inputs.push(format!(
        "simulated: hallway campaign, {subjects} subjects x walking, running, run/walk ({})",
        manifest.display()
    ));
    Ok(res)
}

/// Writes `v` as pretty JSON, atomically.
pub fn write_json(path: &Path, v: &serde_json::Value) -> Result<()> {
    let bytes = serde_json::to_vec_pretty(v)?;
    footmark_core::atomic::write_atomic(path, |w| w.write_all(&bytes)).name_write(path)
}

/// Runs every step, writes results/ and report/ under `c.out`; `on_step` hears each
/// step's name when it is done.
pub fn run_demo(c: &DemoConfig, on_step: &mut dyn FnMut(&str, Instant)) -> Result<DemoOutput> {
    let start = Instant::now();
    let results = c.out.join("results");
    std::fs::create_dir_all(&results).map_err(|source| StudyError::CreateDir {
        path: results.clone(),
        source,
    })?;
    let mut input = ReportInput {
        title: "footmark demo (simulated data)".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        inputs: vec![format!(
            "simulated: {} subjects, motion-capture sessions (walk, run)",
            c.subjects
        )],
        seeds: [("demo".to_string(), c.seed)].into_iter().collect(),
        ..ReportInput::default()
    };
    tune_step(&mut input, c.subjects, c.seed)?;
    on_step("simulate + tune", start);
    survey_step(&mut input, c.seed)?;
    on_step("survey", start);
    let six_class_mean_accuracy = classifier_step(&mut input, c.subjects, c.seed)?;
    on_step("six-class classifier", start);
    let bench = bench_step(&mut input, c.subjects, c.trials, c.seed, &results)?;
    on_step("simulate + tune + train + bench", start);
    let input_path = results.join("report-input.json");
    let file = footmark_reports::input_file::ReportInputFile::new(&input);
    write_json(&input_path, &serde_json::to_value(file)?)?;
    let report_dir = c.out.join("report");
    let report = write_report(&input, &report_dir, c.png_scale).name_file(&report_dir)?;
    on_step("report", start);
    Ok(DemoOutput {
        input,
        input_path,
        report,
        bench,
        six_class_mean_accuracy,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
