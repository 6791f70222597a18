//! A results folder read back into a report input (`footmark report`): every JSON file is
//! identified by its `format` ([`crate::results::read_result`]) and read as its type;
//! curve CSVs are read when a tune result names them (its motion and beta2 are the
//! curve's).

use crate::error::NameFile;
use crate::results::{read_result, ResultFile};
use crate::tune::{TuneResult, TuneTable};
use crate::vicon::ViconEvalResult;
use crate::{Result, StudyError};
use footmark_benchmark::single::ScoreReport;
use footmark_ins::detect::Detector;
use footmark_reports::fscore::sweep_of_points;
use footmark_reports::report::ReportInput;
use footmark_reports::tables::{ViconEvalRow, ViconEvalSet};
use footmark_reports::{InsVariant, Motion};
use std::path::{Path, PathBuf};

/// A tune result's detector, threshold and truth settings (for Fig. 5a, 5b of a trial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialTune {
    /// The detector.
    pub detector: Detector,
    /// Its threshold (units of the statistic).
    pub gamma: f64,
    /// Foot speed threshold of the truth \[m/s\].
    pub speed_threshold_mps: f64,
    /// The tune result's motion.
    pub motion: Motion,
}

/// The report input gathered from a results folder, and the walking tune result in it.
pub struct Collected {
    /// The report input.
    pub input: ReportInput,
    /// The first walking tune result with a curve and a detector.
    pub walk_tune: Option<TrialTune>,
}

fn file_stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// What a folder's files gave so far.
struct Gathered {
    input: ReportInput,
    used_csv: Vec<PathBuf>,
    walk_tune: Option<TrialTune>,
    /// The vicon-eval runs read so far (label, result), for their study figures.
    vicon_runs: Vec<(String, ViconEvalResult)>,
    /// The `footmark score` results read so far.
    scores: Vec<ScoreReport>,
}

impl Gathered {
    fn vicon(&mut self, r: ViconEvalResult, file: &Path) -> Vec<&'static str> {
        let line = format!("motion-capture trials: {}", r.dir);
        if !self.input.inputs.contains(&line) {
            self.input.inputs.push(line);
        }
        let mut label = r.zero_velocity.label().unwrap_or_else(|| file_stem(file));
        if self.input.vicon_eval.iter().any(|s| s.label == label) {
            label = format!("{label} ({})", file_stem(file));
        }
        self.vicon_runs.push((label.clone(), r.clone()));
        let trials = (r.trials.into_iter())
            .map(|t| ViconEvalRow {
                name: t.name,
                armse_2d: t.armse_2d,
                armse_3d: t.armse_3d,
                rmse_2d: t.rmse_2d,
                rmse_3d: t.rmse_3d,
                pyshoe_armse_2d: t.pyshoe_armse_2d,
                motion: t.motion,
            })
            .collect();
        self.input.vicon_eval.push(ViconEvalSet {
            label,
            trials,
            threshold_source: Some(r.zero_velocity.threshold_source.clone()),
            oracle: r.zero_velocity.oracle,
        });
        vec!["vicon-eval"]
    }

    fn table1(&mut self, t: TuneTable) -> Vec<&'static str> {
        // `tune --table t1.json --json > tune.json` holds the same rows twice.
        for r in t.subjects {
            if !self.input.table1.contains(&r) {
                self.input.table1.push(r);
            }
        }
        vec!["Table I"]
    }

    fn tune(&mut self, r: TuneResult, file: &Path, dir: &Path) -> Result<Vec<&'static str>> {
        let mut used = match r.table.clone() {
            Some(t) => self.table1(t),
            None => Vec::new(),
        };
        let Some(c) = &r.curves else {
            return Ok(used);
        };
        let given = PathBuf::from(c);
        let path = if given.is_file() {
            given
        } else {
            let beside = dir.join(given.file_name().unwrap_or_default());
            if !beside.is_file() {
                return Err(StudyError::CurvesNotFound { given, beside });
            }
            beside
        };
        let subject = format!("{} ({} trials)", file_stem(file), r.files);
        let points = footmark_io::read_curves_csv(&path)?;
        let what = path.display().to_string();
        let points = points
            .iter()
            .map(|p| [p.gamma, p.precision, p.recall, p.f_beta]);
        (self.input.sweeps).push(sweep_of_points(&what, &subject, r.motion, r.beta2, points)?);
        self.used_csv.push(path);
        used.push("threshold sweep (curves)");
        if let (Motion::Walking, Some(detector)) = (r.motion, r.detector) {
            self.walk_tune.get_or_insert(TrialTune {
                detector,
                gamma: r.gamma,
                speed_threshold_mps: r.speed_threshold_mps,
                motion: r.motion,
            });
        }
        Ok(used)
    }

    /// Takes what the report shows from one result file; returns what it took.
    fn absorb(&mut self, r: ResultFile, file: &Path, dir: &Path) -> Result<Vec<&'static str>> {
        Ok(match r {
            ResultFile::ViconEval(r) => self.vicon(*r, file),
            ResultFile::Tune(r) => self.tune(r, file, dir)?,
            ResultFile::Table1(t) => self.table1(t),
            ResultFile::Bench(r) => {
                // the demo's results folder holds Table II in report-input.json and bench.json
                if !self.input.table2.contains(&r.table2) {
                    self.input.table2.push(r.table2.clone());
                }
                let figs = crate::study_figures::campaign_figures(&r);
                if self.input.campaigns.iter().any(|c| c == &figs) {
                    vec!["Table II"]
                } else {
                    self.input.campaigns.push(figs);
                    vec![
                        "Table II",
                        "campaign figures, per-trial scores and findings",
                    ]
                }
            }
            ResultFile::Score(r) => {
                self.scores.push(*r);
                vec!["score: trial figures, per-trial scores and findings"]
            }
            ResultFile::Train(_) => Vec::new(),
        })
    }
}

/// True when `p` is a curve CSV (`footmark tune --curves` header; only the first line
/// is read).
fn is_curve_csv(p: &Path) -> bool {
    use std::io::BufRead;
    let mut first = String::new();
    std::fs::File::open(p)
        .map(|f| std::io::BufReader::new(f).read_line(&mut first).is_ok())
        .unwrap_or(false)
        && first.trim() == "gamma,precision,recall,f_beta"
}

/// The `report-input.json` of `dir` (as `footmark demo` writes it) or an empty input.
fn base_input(base: &Path, dir: &Path) -> Result<ReportInput> {
    let mut input = if base.is_file() {
        footmark_reports::input_file::read_input(base)?
    } else {
        ReportInput {
            title: format!("footmark report: {}", dir.display()),
            ..ReportInput::default()
        }
    };
    if input.version.is_empty() {
        input.version = env!("CARGO_PKG_VERSION").to_string();
    }
    Ok(input)
}

/// Builds the report input from the files of `dir` (sorted by name, so the result does
/// not depend on directory order): `report-input.json`, then every result JSON by its
/// `format`; JSON of no known format is ignored with a note on stderr, and so is a curve
/// CSV that no tune result names (its motion would be unknown).
pub fn collect(dir: &Path) -> Result<Collected> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(StudyError::read_path(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "csv"))
        .collect();
    files.sort();
    let base = dir.join("report-input.json");
    let mut g = Gathered {
        input: base_input(&base, dir)?,
        used_csv: Vec::new(),
        walk_tune: None,
        vicon_runs: Vec::new(),
        scores: Vec::new(),
    };
    let mut known = usize::from(base.is_file());
    let json = files
        .iter()
        .filter(|f| **f != base && f.extension().is_some_and(|x| x == "json"));
    for f in json {
        let used = match read_result(f)? {
            Some(r) => g.absorb(r, f, dir).name_file(f)?,
            None => Vec::new(),
        };
        if used.is_empty() {
            crate::log_line(format_args!(
                "footmark report: {}: no known result in it, ignored",
                f.display()
            ));
        } else {
            known += 1;
            (g.input.inputs).push(format!("{} ({})", f.display(), used.join(", ")));
        }
    }
    for f in files
        .iter()
        .filter(|f| f.extension().is_some_and(|x| x == "csv"))
    {
        if !g.used_csv.iter().any(|u| same_file(u, f)) && is_curve_csv(f) {
            crate::log_line(format_args!(
                "footmark report: {}: a curve CSV that no tune result in the folder names (its motion is unknown), ignored",
                f.display()
            ));
        }
    }
    if known == 0 {
        return Err(StudyError::NoResultFiles {
            dir: dir.to_path_buf(),
        });
    }
    let runs: Vec<(String, &ViconEvalResult)> =
        g.vicon_runs.iter().map(|(l, r)| (l.clone(), r)).collect();
    (g.input.campaigns).extend(crate::study_figures::vicon_figures(&runs));
    let scores: Vec<&ScoreReport> = g.scores.iter().collect();
    (g.input.campaigns).extend(crate::study_figures::score_figures(&scores));
    Ok(Collected {
        input: g.input,
        walk_tune: g.walk_tune,
    })
}

/// Fig. 5a and 5b of a real trial: the INS (footmark EKF preset) with `tune.detector` and
/// `gamma` against the trial's Vicon positions after pyshoe's alignment, and the first
/// 10 s of the Vicon foot speed with the speed threshold.
pub fn real_trial(
    input: &mut ReportInput,
    path: &Path,
    tune: &TrialTune,
    gamma: f64,
) -> Result<()> {
    use footmark_ins::detect::{decide, Threshold};
    use footmark_reports::mocap::MocapFigure;
    use footmark_reports::speed::SpeedFigure;
    let trial = footmark_io::read_pyshoe_mat(path)?; // the error names the file
    let log = &trial.log;
    let name = file_stem(path);
    let truth = footmark_ins::tune::MocapDetector::new(tune.speed_threshold_mps)?
        .truth(log)
        .map_err(StudyError::trial_step(path, "Vicon foot speed"))?;
    let stat = (tune.detector.statistic(log))
        .map_err(StudyError::trial_step(path, "detector statistic"))?;
    let zv = decide(&stat, &Threshold::Fixed(gamma))?;
    let traj = footmark_ins::ekf::run(log, &zv, &footmark_ins::ekf::EkfConfig::footmark())
        .map_err(StudyError::trial_step(path, "INS"))?;
    let est: Vec<_> = traj.states.iter().map(|s| s.p).collect();
    let truth_p = (log.truth())
        .ok_or_else(|| StudyError::NoViconPositions {
            path: path.to_path_buf(),
        })?
        .to_vec();
    let al = footmark_ins::eval::pyshoe_align(&est, &truth_p)
        .map_err(StudyError::trial_step(path, "aligning to the Vicon truth"))?;
    input.mocap = Some(MocapFigure {
        trial: name.clone(),
        truth: al.truth,
        estimate: al.estimate,
        variant: InsVariant::Walk,
    });
    let t = log.t();
    let t0 = t.first().copied().unwrap_or(0.0);
    let n = t.iter().take_while(|x| **x - t0 <= 10.0).count();
    input.speed = Some(SpeedFigure {
        trial: name,
        t: t[..n].to_vec(),
        speed_mps: truth.speed_mps[..n].to_vec(),
        speed_threshold_mps: tune.speed_threshold_mps,
    });
    input.inputs.push(format!(
        "{} (Fig. 5a, 5b: {} detector, fixed γ_walk = {gamma:.6e}, footmark EKF)",
        path.display(),
        tune.motion.short_name()
    ));
    Ok(())
}
