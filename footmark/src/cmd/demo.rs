//! `footmark demo`: the whole pipeline on simulated data (no files needed): motion-capture
//! sessions -> threshold tuning (Fig. 5a-d, Table I) -> classifier training (Fig. 3, 6)
//! -> survey (map, summary) -> hallway benchmark (Fig. 4, Table II) -> report.
//! Every step calls the libraries directly; results are seeded and deterministic.

use super::common::print_json;
use super::common::NameFile;
use super::report::output_json;
use anyhow::Context;
use footmark_ins::detect::Detector;
use footmark_ins::tune::{LogGrid, MocapDetector, Sweep};
use footmark_reports::fscore::ThresholdSweep;
use footmark_reports::mocap::MocapFigure;
use footmark_reports::report::{write_report, ReportInput};
use footmark_reports::speed::SpeedFigure;
use footmark_reports::survey_map::{SurveyMapFigure, SurveyMarker};
use footmark_reports::tables::SubjectGamma;
use footmark_reports::{InsVariant, Motion};
use footmark_sim::{mocap_options, mocap_session, MotionType, Subject};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark demo --out out/demo\n  footmark demo --out out/demo --subjects 2 --trials 1 --seed 7 --json"
)]
pub struct Args {
    /// Output folder: results/ (JSON) and report/ (figures, tables, report.pdf, index.html)
    #[arg(long)]
    pub out: PathBuf,
    /// Simulated subjects (the paper's campaign: 5)
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=5))]
    pub subjects: u32,
    /// Hallway trials per subject and kind (walking, running, run/walk; the paper's: 3)
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=3))]
    pub trials: u32,
    /// Seed of every random step
    #[arg(long, default_value_t = 2017)]
    pub seed: u64,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn step(name: &str, t0: Instant) {
    eprintln!("demo: {name} done ({:.1} s)", t0.elapsed().as_secs_f64());
}

/// Motion-capture sessions per subject and motion: foot speed truth, SHOE statistic,
/// F_beta sweeps (Fig. 5c, 5d), optimal gamma (Table I), foot speed (Fig. 5b) and one
/// INS trajectory against the truth (Fig. 5a).
fn tune_part(input: &mut ReportInput, subjects: u32, seed: u64) -> anyhow::Result<()> {
    let det = Detector::paper();
    let grid = LogGrid::paper();
    let options = mocap_options();
    for id in 1..=subjects as usize {
        let subject = Subject::seeded(id, seed);
        let mut gammas = SubjectGamma {
            subject: id.to_string(),
            walk: None,
            run: None,
        };
        for motion in [Motion::Walking, Motion::Running] {
            let session = mocap_session(&subject, motion, seed);
            let sim = session
                .simulate(&options)
                .with_context(|| format!("simulating {}", session.name()))?;
            let d = footmark_ins::tune::defaults(motion)?;
            let truth = MocapDetector::new(d.speed_threshold_mps)?
                .truth(&sim.log)
                .with_context(|| format!("motion-capture truth of {}", session.name()))?;
            let stat = det
                .try_statistic(&sim.log)
                .with_context(|| format!("SHOE statistic of {}", session.name()))?;
            let sweep = Sweep::new(&stat, &truth.zv, d.beta2)?;
            let pts = sweep.grid(&grid)?;
            let best = sweep.grid_optimum(&grid)?;
            if motion == Motion::Running {
                gammas.run = Some(best.gamma);
            } else {
                gammas.walk = Some(best.gamma);
            }
            input.sweeps.push(ThresholdSweep {
                subject: id.to_string(),
                motion,
                beta2: d.beta2,
                gamma: pts.iter().map(|p| p.gamma).collect(),
                precision: pts.iter().map(|p| p.precision).collect(),
                recall: pts.iter().map(|p| p.recall).collect(),
                f_beta: pts.iter().map(|p| p.f_beta).collect(),
            });
            if id == 1 && motion == Motion::Walking {
                let t = sim.log.t();
                let t0 = t.first().copied().unwrap_or(0.0);
                let n = t.iter().take_while(|x| **x - t0 <= 8.0).count();
                input.speed = Some(SpeedFigure {
                    trial: format!("simulated subject {id}, walk"),
                    t: t[..n].to_vec(),
                    speed_mps: truth.speed_mps[..n].to_vec(),
                    speed_threshold_mps: d.speed_threshold_mps,
                });
                let zv = footmark_ins::detect::decide(
                    &stat,
                    &footmark_ins::detect::Threshold::Fixed(best.gamma),
                )?;
                let traj =
                    footmark_ins::ekf::run(&sim.log, &zv, &footmark_ins::ekf::EkfConfig::paper())
                        .context("INS on the motion-capture walk")?;
                let est: Vec<_> = traj.states.iter().map(|s| s.p).collect();
                let truth_p = sim.log.truth().map(|p| p.to_vec()).unwrap_or_default();
                let al = footmark_ins::eval::pyshoe_align(&est, &truth_p)?;
                input.mocap = Some(MocapFigure {
                    trial: format!("simulated subject {id}, walk"),
                    truth: al.truth,
                    estimate: al.estimate,
                    variant: InsVariant::Walk,
                });
            }
        }
        input.table1.push(gammas);
    }
    Ok(())
}

/// The simulated hallway survey (forward and backward passes, MS50 noise): marker map
/// with Monte Carlo 1-sigma ellipses and the loop closure (survey map, summary table).
fn survey_part(input: &mut ReportInput, seed: u64) -> anyhow::Result<()> {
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
    let res = surveyor
        .run(&sim.forward, Some(&sim.backward))
        .context("survey of the simulated hallway")?;
    let lc = res
        .map
        .loop_closure
        .as_ref()
        .context("the survey gave no loop closure")?;
    input.survey = Some(SurveyMapFigure {
        campaign: "simulated UTIAS hallway".into(),
        markers: res
            .map
            .markers
            .iter()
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
/// dropped at each end, first half for training, second half for testing): Fig. 6.
fn classifier_part(input: &mut ReportInput, subjects: u32, seed: u64) -> anyhow::Result<f64> {
    use footmark_classify::{
        ConfusionMatrix, FeatureKind, FeatureMatrix, FeatureSpec, Model, PaperProtocol, SvmParams,
        WindowConfig,
    };
    use footmark_reports::confusion::ConfusionFigure;
    use footmark_sim::{classifier_session, SimOptions};
    let opts = SimOptions::default();
    let names: Vec<String> = MotionType::GAITS
        .iter()
        .map(|m| m.name().to_string())
        .collect();
    let protocol = PaperProtocol {
        crop: 1000,
        windows_per_half: 200,
    };
    let mut spec = None;
    let (mut xtr, mut xte, mut ytr, mut yte) = (None, None, Vec::new(), Vec::new());
    for id in 1..=subjects as usize {
        let subject = Subject::seeded(id, seed);
        for s in classifier_session(&subject, seed) {
            let t = s
                .simulate(&opts)
                .with_context(|| format!("simulating {}", s.name()))?;
            let sp = *spec.get_or_insert(FeatureSpec {
                kind: FeatureKind::Paper,
                window: WindowConfig::paper(t.log.rate_hz())?,
            });
            let (tr, te) = protocol.split(t.log.len(), sp.window.k, &s.name())?;
            xtr.get_or_insert_with(|| FeatureMatrix::new(sp.dim()))
                .append(&sp.extract(&t.log, &tr));
            xte.get_or_insert_with(|| FeatureMatrix::new(sp.dim()))
                .append(&sp.extract(&t.log, &te));
            ytr.extend(std::iter::repeat_n(s.motion.label(), tr.len()));
            yte.extend(std::iter::repeat_n(s.motion.label(), te.len()));
        }
    }
    let (Some(spec), Some(xtr), Some(xte)) = (spec, xtr, xte) else {
        anyhow::bail!("no classifier sessions were simulated");
    };
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        c: 10.0,
        ..SvmParams::default()
    };
    let model = Model::train(names.clone(), spec, &xtr, &ytr, &params)?;
    let pred = model.predict(&xte)?;
    let cm = ConfusionMatrix::new(names.clone(), &yte, &pred);
    input.confusion = Some(ConfusionFigure {
        classes: names,
        counts: cm
            .counts
            .iter()
            .map(|r| r.iter().map(|&c| c as u64).collect())
            .collect(),
    });
    input.inputs.push(format!(
        "simulated: six-class classifier sessions, {subjects} subjects, paper features (K = {})",
        spec.window.k
    ));
    Ok(cm.mean_accuracy())
}

/// Fig. 3: `model` (the campaign's walk/run classifier of subject 1, as the paper's
/// binary classifier) on subject 1's simulated run/walk hallway trial: raw window classes
/// and the paper's mean filter (footmark_ins::adaptive::MeanFilter, w_s = 15, 0.2)
/// against the simulated motion at each window centre (jogging, running and sprinting
/// count as run).
fn run_walk_classification(
    model: &footmark_classify::Model,
    seed: u64,
    opts: &footmark_sim::SimOptions,
) -> anyhow::Result<footmark_reports::classification::ClassificationFigure> {
    use footmark_ins::adaptive::MeanFilter;
    use footmark_sim::{hallway_campaign, HallwayKind};
    let running = |m: MotionType| {
        matches!(
            m,
            MotionType::Jogging | MotionType::Running | MotionType::Sprinting
        )
    };
    let spec = hallway_campaign(1, seed)
        .trials
        .into_iter()
        .find(|t| t.kind == HallwayKind::RunWalk)
        .context("the simulated campaign has no run/walk trial")?;
    let trial = spec
        .simulate(opts)
        .with_context(|| format!("simulating {}", spec.name()))?;
    let is_run: Vec<bool> = model.classes.iter().map(|c| c == "run").collect();
    let hop = (model.features.window.k / 5).max(1);
    let w = model.classify_log(&trial.log, hop, &spec.name())?;
    let raw: Vec<bool> = w
        .class
        .iter()
        .map(|&c| is_run.get(c).copied().unwrap_or(false))
        .collect();
    let filtered = MeanFilter::default().apply(&raw);
    let last = trial.log.len().saturating_sub(1);
    let centres: Vec<usize> = w.starts.iter().map(|&s| (s + w.k / 2).min(last)).collect();
    let t = trial.log.t();
    Ok(footmark_reports::classification::ClassificationFigure {
        trial: format!("simulated subject 1, run/walk ({})", spec.name()),
        classes: vec!["walk".into(), "run".into()],
        t: centres.iter().map(|&c| t[c]).collect(),
        truth: centres
            .iter()
            .map(|&c| usize::from(running(trial.motion[c])))
            .collect(),
        unfiltered: raw.iter().map(|&r| usize::from(r)).collect(),
        filtered: filtered.iter().map(|&r| usize::from(r)).collect(),
    })
}

/// The simulated hallway campaign (per-subject thresholds from motion-capture sessions,
/// per-subject classifiers, walking / running / run-walk trials): Table II and Fig. 4b-d.
fn bench_part(
    input: &mut ReportInput,
    subjects: u32,
    trials: u32,
    seed: u64,
    dir: &Path,
) -> anyhow::Result<footmark_benchmark::CampaignResult> {
    use footmark_reports::hallway::{HallwayFigure, MapMarker, VariantTrack};
    use footmark_reports::tables::Table2Row;
    let campaign = footmark_benchmark::SimulatedCampaign {
        subjects: subjects as usize,
        seed,
        trials_per_kind: trials as usize,
    };
    let manifest = campaign
        .write(&dir.join("campaign"))
        .context("simulating the hallway campaign")?;
    let opts = footmark_benchmark::RunOptions::default();
    let res = footmark_benchmark::run_campaign(&manifest, &opts)
        .with_context(|| format!("benchmark of {}", manifest.display()))?;
    for (name, block) in [
        ("walking", &res.table2.walking),
        ("running", &res.table2.running),
        ("run/walk", &res.table2.run_walk),
    ] {
        for r in &block.per_subject {
            input.table2.push(Table2Row {
                trial: name.into(),
                subject: r.subject.clone(),
                svm_accuracy_pct: r.svm_accuracy,
                error_walk_m: r.gamma_walk,
                error_run_m: r.gamma_run,
                error_adaptive_m: r.gamma_adapt,
            });
        }
    }
    let loaded = footmark_benchmark::Campaign::load(&manifest)?;
    let model_path = loaded
        .subjects
        .get("1")
        .and_then(|s| s.model.clone())
        .context("the simulated campaign has no classifier for subject 1")?;
    let model = footmark_classify::Model::load(&model_path)?; // names the file
    input.classification = Some(
        run_walk_classification(&model, seed, &footmark_sim::SimOptions::default())
            .context("Fig. 3: classifying the simulated run/walk trial")?,
    );
    input.inputs.push(
        "simulated: subject 1 run/walk hallway trial, the campaign's walk/run classifier of subject 1 and the paper's mean filter (Fig. 3)"
            .into(),
    );
    let shown = res
        .trials
        .iter()
        .find(|t| t.motion == footmark_benchmark::Motion::RunWalk)
        .or(res.trials.first());
    if let Some(t) = shown {
        let tracks = t
            .variants
            .iter()
            .filter_map(|v| {
                let variant = match v.variant.as_str() {
                    "gamma_walk" => InsVariant::Walk,
                    "gamma_run" => InsVariant::Run,
                    "gamma_adapt" => InsVariant::Adaptive,
                    _ => return None,
                };
                let positions = v
                    .track_xy
                    .iter()
                    .map(|p| nalgebra::Vector3::new(p[0], p[1], 0.0))
                    .collect();
                Some(VariantTrack { variant, positions })
            })
            .collect();
        input.hallway = Some(HallwayFigure {
            trial: format!("subject {}, {}", t.subject, t.id),
            markers: loaded
                .markers
                .iter()
                .map(|(id, p)| MapMarker { id: *id, p_nav: *p })
                .collect(),
            tracks,
        });
    }
    write_json(&dir.join("bench.json"), &serde_json::to_value(&res)?)?;
    input.inputs.push(format!(
        "simulated: hallway campaign, {subjects} subjects x walking, running, run/walk ({})",
        manifest.display()
    ));
    Ok(res)
}

fn write_json(path: &Path, v: &serde_json::Value) -> anyhow::Result<()> {
    let bytes = serde_json::to_vec_pretty(v)?;
    footmark_core::atomic::write_atomic(path, |w| w.write_all(&bytes)).name_file(path)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let results = a.out.join("results");
    std::fs::create_dir_all(&results).with_context(|| format!("creating {}", results.display()))?;
    let mut input = ReportInput {
        title: "footmark demo (simulated data)".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        inputs: vec![format!(
            "simulated: {} subjects, motion-capture sessions (walk, run)",
            a.subjects
        )],
        seeds: [("demo".to_string(), a.seed)].into_iter().collect(),
        ..ReportInput::default()
    };
    tune_part(&mut input, a.subjects, a.seed)?;
    step("simulate + tune", start);
    survey_part(&mut input, a.seed)?;
    step("survey", start);
    let six_class_accuracy = classifier_part(&mut input, a.subjects, a.seed)?;
    step("six-class classifier", start);
    let bench = bench_part(&mut input, a.subjects, a.trials, a.seed, &results)?;
    step("simulate + tune + train + bench", start);
    let input_path = results.join("report-input.json");
    write_json(&input_path, &serde_json::to_value(&input)?)?;
    let report_dir = a.out.join("report");
    let out = write_report(&input, &report_dir, 2.0).name_file(&report_dir)?;
    step("report", start);
    let elapsed = start.elapsed().as_secs_f64();
    if a.json {
        let mut v = output_json(&out);
        v["results"] = json!(input_path.display().to_string());
        v["elapsed_s"] = json!(elapsed);
        v["table1"] = serde_json::to_value(&input.table1)?;
        v["table2"] = serde_json::to_value(&bench.table2)?;
        v["findings"] = serde_json::to_value(&bench.findings)?;
        v["six_class_mean_accuracy"] = json!(six_class_accuracy);
        print_json(&v)
    } else {
        println!("report: {} ({} pages)", out.pdf.display(), out.pages);
        println!("index:  {}", out.index_html.display());
        println!("demo took {elapsed:.1} s");
        Ok(())
    }
}
