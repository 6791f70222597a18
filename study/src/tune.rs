//! The F-beta-optimal zero-velocity threshold of a detector against motion-capture truth
//! (paper section IV-A; `footmark tune`): all files pooled, each file alone, and Table I
//! of the labelled files.

use crate::error::{NameFile, NameWrite};
use crate::fscore::stem;
use crate::{Inputs, Result, StudyError};
use footmark_core::format::Format;
use footmark_ins::detect::Detector;
use footmark_ins::detect::DetectorOverrides;
use footmark_ins::tune::{
    read_labels, write_curve_csv, GammaTable, LogGrid, MocapDetector, Motion, OperatingPoint,
    SubjectGammas, Sweep,
};
use footmark_reports::tables::SubjectGamma;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A tuning run.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneConfig {
    /// IMU files with motion-capture positions, pooled sample-wise for the main result.
    pub files: Vec<PathBuf>,
    /// The motion class whose defaults were asked for (recorded in the result).
    pub motion: Motion,
    /// Motion-capture truth: foot speed threshold \[m/s\] and position smoothing.
    pub mocap: MocapDetector,
    /// beta^2 of the F-beta score (below 1 favours precision).
    pub beta2: f64,
    /// Detector preset.
    pub base: Detector,
    /// Detector options over the preset.
    pub detector: DetectorOverrides,
    /// Search a log grid of thresholds (else every distinct threshold).
    pub grid: Option<LogGrid>,
    /// Write the pooled curve here (CSV gamma,precision,recall,f_beta).
    pub curves: Option<PathBuf>,
    /// labels.csv (trial,motion): each labelled file is also tuned with its motion's defaults.
    pub labels: Option<PathBuf>,
    /// Write Table I here (.json, .csv or .md; needs `labels`).
    pub table: Option<PathBuf>,
}

/// One file's optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunedFile {
    /// File stem.
    pub name: String,
    /// Optimal threshold (units of the statistic).
    pub gamma: f64,
    /// F-beta at the optimum.
    pub f_beta: f64,
    /// Precision at the optimum.
    pub precision: f64,
    /// Recall at the optimum.
    pub recall: f64,
    /// Samples with truth.
    pub scored: usize,
    /// Stationary samples by the truth.
    pub stationary: usize,
}

/// Table I as the tune result holds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneTable {
    /// One entry per labelled file.
    pub subjects: Vec<SubjectGamma>,
    /// Means of each row (`walk`, `run`; null = not tuned).
    pub mean: BTreeMap<String, Option<f64>>,
}

/// The result of a tuning run (`footmark tune --json`), format `footmark-tune`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuneResult {
    /// `footmark-tune`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The motion whose defaults were asked for (`walk` or `run`).
    #[serde(with = "footmark_core::motion::short")]
    pub motion: footmark_reports::Motion,
    /// Number of files.
    pub files: usize,
    /// The detector (of the last file).
    pub detector: Option<Detector>,
    /// Foot speed threshold of the truth \[m/s\].
    pub speed_threshold_mps: f64,
    /// Position smoothing of the truth.
    pub smoothing: Value,
    /// beta^2 of the F-beta score.
    pub beta2: f64,
    /// `exact` or `{"grid": {lo, hi, points}}`.
    pub search: Value,
    /// Pooled samples with truth.
    pub scored: usize,
    /// Pooled stationary samples.
    pub stationary: usize,
    /// Pooled optimal threshold (units of the statistic).
    pub gamma: f64,
    /// Pooled F-beta at the optimum.
    pub f_beta: f64,
    /// Pooled precision at the optimum.
    pub precision: f64,
    /// Pooled recall at the optimum.
    pub recall: f64,
    /// Each file alone.
    pub per_file: Vec<TunedFile>,
    /// Table I, when asked for.
    pub table: Option<TuneTable>,
    /// The pooled curve's CSV file, when written.
    pub curves: Option<String>,
}

/// One file's statistic and truth.
struct FileScores {
    name: String,
    statistic: Vec<f64>,
    truth: Vec<Option<bool>>,
    motion: Option<Motion>,
    /// Truth at the labelled motion's default speed threshold (for Table I).
    label_truth: Option<Vec<Option<bool>>>,
}

fn score_file(
    c: &TuneConfig,
    f: &Path,
    labels: Option<&BTreeMap<String, Motion>>,
    inputs: &dyn Inputs,
) -> Result<(FileScores, Detector)> {
    let log = inputs.read_imu(f)?;
    let det = (c.detector.build(c.base, log.len())).map_err(StudyError::detector_for(f))?;
    let truth = (c.mocap.truth(&log)).map_err(StudyError::mocap_truth(f.display()))?;
    let name = stem(f);
    let motion = labels.and_then(|l| l.get(&name).copied());
    let label_truth = match motion {
        Some(m) => Some(
            MocapDetector::new(footmark_ins::tune::defaults(m)?.speed_threshold_mps)?
                .with_smoothing(c.mocap.smoothing)
                .truth(&log)?
                .zv,
        ),
        None => None,
    };
    let s = FileScores {
        name,
        statistic: det.statistic(&log)?,
        truth: truth.zv,
        motion,
        label_truth,
    };
    Ok((s, det))
}

impl TuneConfig {
    fn optimum(&self, s: &Sweep) -> Result<OperatingPoint> {
        Ok(match &self.grid {
            Some(g) => s.grid_optimum(g)?,
            None => s.optimum(),
        })
    }

    /// Table I of the labelled files, written to `path`.
    fn table(&self, path: &Path, files: &[FileScores]) -> Result<TuneTable> {
        let mut t = GammaTable::default();
        for f in files {
            let (Some(m), Some(lt)) = (f.motion, &f.label_truth) else {
                crate::log_line(format_args!(
                    "footmark tune: {} has no label; left out of the table",
                    f.name
                ));
                continue;
            };
            let s = Sweep::new(&f.statistic, lt, footmark_ins::tune::defaults(m)?.beta2)
                .map_err(StudyError::scoring(&f.name))?;
            let g = self.optimum(&s)?.gamma;
            t.subjects.push(SubjectGammas {
                subject: f.name.clone(),
                walk: (m == Motion::Walking).then_some(g),
                run: (m == Motion::Running).then_some(g),
            });
        }
        if t.subjects.is_empty() {
            let labels = self.labels.as_deref().map(Path::display);
            return Err(StudyError::NoLabelledFile {
                labels: labels.map(|d| d.to_string()).unwrap_or_default(),
            });
        }
        t.write(path).name_file(path)?;
        Ok(serde_json::from_value(t.to_json())?)
    }
}

fn tuned_file(name: &str, p: &OperatingPoint, s: &Sweep) -> TunedFile {
    TunedFile {
        name: name.to_string(),
        gamma: p.gamma,
        f_beta: p.f_beta,
        precision: p.precision,
        recall: p.recall,
        scored: s.scored(),
        stationary: s.stationary(),
    }
}

/// Runs the tuning of `c`, writing the curve and the table files it names.
pub fn tune(c: &TuneConfig, inputs: &dyn Inputs) -> Result<TuneResult> {
    let labels = match &c.labels {
        Some(p) => Some(read_labels(p)?), // the error names the file
        None => None,
    };
    let bar = footmark_core::progress::bar(Some(c.files.len()));
    let (mut files, mut detector) = (Vec::with_capacity(c.files.len()), None);
    for f in &c.files {
        let (s, d) = score_file(c, f, labels.as_ref(), inputs)?;
        files.push(s);
        detector = Some(d);
        bar.inc(1);
    }
    bar.finish_and_clear();
    let pooled = Sweep::pooled(
        files.iter().map(|f| (&f.statistic[..], &f.truth[..])),
        c.beta2,
    )
    .map_err(|source| StudyError::Pooling { source })?;
    let best = c.optimum(&pooled)?;
    if let Some(path) = &c.curves {
        let pts = match &c.grid {
            Some(g) => pooled.grid(g)?,
            None => pooled.exact(),
        };
        write_curve_csv(path, &pts).name_write(path)?;
    }
    let mut per_file = Vec::new();
    for f in &files {
        let s =
            Sweep::new(&f.statistic, &f.truth, c.beta2).map_err(StudyError::scoring(&f.name))?;
        per_file.push(tuned_file(&f.name, &c.optimum(&s)?, &s));
    }
    let table = match &c.table {
        Some(path) => Some(c.table(path, &files)?),
        None => None,
    };
    Ok(TuneResult {
        format: TuneResult::FORMAT.into(),
        version: TuneResult::VERSION,
        motion: c.motion,
        files: files.len(),
        detector,
        speed_threshold_mps: c.mocap.speed_threshold_mps,
        smoothing: serde_json::to_value(c.mocap.smoothing)?,
        beta2: c.beta2,
        search: match &c.grid {
            Some(g) => json!({ "grid": g }),
            None => json!("exact"),
        },
        scored: pooled.scored(),
        stationary: pooled.stationary(),
        gamma: best.gamma,
        f_beta: best.f_beta,
        precision: best.precision,
        recall: best.recall,
        per_file,
        table,
        curves: c.curves.as_ref().map(|p| p.display().to_string()),
    })
}

impl TuneResult {
    /// The two lines `footmark tune` prints: the data scored, then the optimal threshold
    /// with its F-beta, precision and recall.
    pub fn text(&self) -> String {
        format!(
            "{} file(s), {} scored samples ({} stationary at < {} m/s), beta2 = {}\noptimal gamma {:.6e}: F_beta {:.4}, precision {:.4}, recall {:.4}",
            self.files,
            self.scored,
            self.stationary,
            self.speed_threshold_mps,
            self.beta2,
            self.gamma,
            self.f_beta,
            self.precision,
            self.recall
        )
    }
}

impl Format for TuneResult {
    const FORMAT: &'static str = "footmark-tune";
    const VERSION: u32 = 1;
}

impl Format for TuneTable {
    const FORMAT: &'static str =
        <footmark_ins::tune::GammaTable as footmark_core::format::Format>::FORMAT;
    const VERSION: u32 = <footmark_ins::tune::GammaTable as footmark_core::format::Format>::VERSION;
}
