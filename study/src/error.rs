//! The error type of every fallible study pipeline.
//!
//! Messages name the file first, then the place, then the cause, each once: a variant
//! that adds context holds the underlying crate's error as its `#[source]` and does not
//! repeat it in its own message (the CLI prints the chain, `outer: inner: ...`); the
//! libraries' errors that need no context pass through unchanged (`transparent`).

use std::path::{Path, PathBuf};

/// Everything that can go wrong in a study pipeline (vicon evaluation, tuning, training,
/// Table I, demo, report collection).
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    // --- the libraries' errors, unchanged (each names its file or subject itself) ---
    /// An IMU or trial file could not be read (names the file and the place).
    #[error(transparent)]
    Read(#[from] footmark_io::ReadError),
    /// A detector could not be built or run.
    #[error(transparent)]
    Detect(#[from] footmark_ins::detect::DetectError),
    /// Threshold tuning failed (truth, sweep, grid, Table I).
    #[error(transparent)]
    Tune(#[from] footmark_ins::tune::TuneError),
    /// A motion class has no tuning defaults.
    #[error(transparent)]
    Motion(#[from] footmark_core::motion::MotionNotAllowed),
    /// An input this pipeline cannot use as it is (a threshold of the INS specification it
    /// cannot resolve, a truth without footprints), with the reason.
    #[error("{0}")]
    ThresholdNotHere(String),
    /// Trials that the learned detector cannot be trained on (a missing target field, no
    /// recording day, another rate), with the file and the reason.
    #[error("{0}")]
    TrainingData(String),
    /// A labels file is malformed (names the file and the line).
    #[error(transparent)]
    Labels(#[from] footmark_ins::tune::LabelsError),
    /// A leave-one-out fit of the adaptive threshold failed.
    #[error(transparent)]
    Loo(#[from] footmark_ins::tune::LooError),
    /// A trial could not be evaluated or aligned.
    #[error(transparent)]
    Eval(#[from] footmark_ins::eval::EvalError),
    /// The learned zero-velocity detector (its model file, the recording's rate).
    #[error(transparent)]
    ZvModel(#[from] footmark_ins::learned::ZvModelError),
    /// The automatic threshold failed.
    #[error(transparent)]
    AutoThreshold(#[from] footmark_ins::adaptive::AutoThresholdError),
    /// The filter failed.
    #[error(transparent)]
    Ins(#[from] footmark_ins::ekf::InsError),
    /// A classifier could not be loaded, saved, trained or applied.
    #[error(transparent)]
    Model(#[from] footmark_classify::ModelError),
    /// Windows could not be cut from a recording.
    #[error(transparent)]
    Window(#[from] footmark_classify::WindowError),
    /// The SVM grid search failed.
    #[error(transparent)]
    Svm(#[from] footmark_classify::SvmError),
    /// A simulation failed.
    #[error(transparent)]
    Sim(#[from] footmark_sim::SimError),
    /// A benchmark campaign could not be loaded or run.
    #[error(transparent)]
    Bench(#[from] footmark_benchmark::BenchError),
    /// From the survey crate.
    #[error(transparent)]
    Survey(#[from] footmark_survey::SurveyError),
    /// A report could not be read or written.
    #[error(transparent)]
    Report(#[from] footmark_reports::ReportError),
    /// A result could not be turned into JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// An I/O error whose message names its file already (see [`StudyError::Write`]).
    #[error(transparent)]
    Io(std::io::Error),

    // --- files and folders ---
    /// A file or folder could not be read.
    #[error("{}", path.display())]
    ReadPath {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A folder could not be created.
    #[error("creating {}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// An error about the file at `path` whose message did not name it.
    #[error("{}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What went wrong in it.
        #[source]
        source: Box<StudyError>,
    },

    // --- result files (`footmark report`) ---
    /// A result file is not JSON.
    #[error("{}: not JSON", path.display())]
    NotJson {
        /// The file.
        path: PathBuf,
        /// The parser's error (line and column).
        #[source]
        source: serde_json::Error,
    },
    /// A result file has a version this library does not read.
    #[error("{}: `version`: {format} version {version} is not supported (this footmark reads version {supported})", path.display())]
    UnsupportedVersion {
        /// The file.
        path: PathBuf,
        /// Its `format`.
        format: &'static str,
        /// Its `version`.
        version: u64,
        /// The version this library reads.
        supported: u32,
    },
    /// A campaign result file (`footmark-bench-results`) of a version this library does
    /// not read (it reads version 1, upgraded on reading, version 2 and `newest`).
    #[error("{}: `version`: {format} version {version} is not supported (this footmark reads versions 1 to {newest})", path.display())]
    UnsupportedBenchVersion {
        /// The file.
        path: PathBuf,
        /// Its `format`.
        format: &'static str,
        /// Its `version`.
        version: u64,
        /// The newest version this library reads.
        newest: u32,
    },
    /// A Table II of a version-1 campaign result file that does not have that version's
    /// layout.
    #[error("{}: `{field}`: not a valid {format} version 1 Table II", path.display())]
    InvalidOldTable2 {
        /// The file.
        path: PathBuf,
        /// Its `format`.
        format: &'static str,
        /// The field holding the table (`table2`, `table2_by_alignment[i]`).
        field: String,
        /// What is wrong with it.
        #[source]
        source: serde_json::Error,
    },
    /// A result file has no numeric `version`.
    #[error("{}: `version`: expected the {format} version number", path.display())]
    MissingVersion {
        /// The file.
        path: PathBuf,
        /// Its `format`.
        format: &'static str,
    },
    /// A result file does not match its format.
    #[error("{}: not a valid {format} file", path.display())]
    InvalidResult {
        /// The file.
        path: PathBuf,
        /// Its `format`.
        format: &'static str,
        /// The field, line and column at fault.
        #[source]
        source: serde_json::Error,
    },
    /// A tune result names a curve CSV that is neither where it says nor beside it.
    #[error("field `curves`: {} not found (nor {})", given.display(), beside.display())]
    CurvesNotFound {
        /// The file the result names.
        given: PathBuf,
        /// The same name in the results folder.
        beside: PathBuf,
    },
    /// A results folder holds no result the report knows.
    #[error("{}: no known result files (report-input.json, vicon-eval, tune or benchmark JSON)", dir.display())]
    NoResultFiles {
        /// The folder.
        dir: PathBuf,
    },

    // --- trials and recordings ---
    /// A folder has no `.mat` trials.
    #[error("{}: no .mat trials", dir.display())]
    NoMatTrials {
        /// The folder.
        dir: PathBuf,
    },
    /// A trial could not be evaluated.
    #[error("evaluating {}", path.display())]
    Evaluating {
        /// The trial.
        path: PathBuf,
        /// Why.
        #[source]
        source: footmark_ins::eval::EvalError,
    },
    /// The detector options do not fit a recording.
    #[error("detector for {}", path.display())]
    DetectorFor {
        /// The recording.
        path: PathBuf,
        /// Why.
        #[source]
        source: footmark_ins::detect::DetectError,
    },
    /// The motion-capture truth of a recording (file or simulated session) failed.
    #[error("motion-capture truth of {what}")]
    MocapTruth {
        /// The recording (file or session name).
        what: String,
        /// Why.
        #[source]
        source: footmark_ins::tune::TuneError,
    },
    /// A step of Fig. 5a, 5b on a real trial failed.
    #[error("{}: {step}", path.display())]
    TrialStep {
        /// The trial.
        path: PathBuf,
        /// The step: `Vicon foot speed`, `detector statistic`, `INS`, `aligning to the
        /// Vicon truth`.
        step: &'static str,
        /// Why (a library error, passed through).
        #[source]
        source: Box<StudyError>,
    },
    /// A trial has no Vicon positions.
    #[error("{} has no Vicon positions", path.display())]
    NoViconPositions {
        /// The trial.
        path: PathBuf,
    },
    /// Recordings of one training run have different sample rates.
    #[error("{}: sampled at {rate_hz:.3} Hz, but the first recording is at {first_hz:.3} Hz (all must share one rate)", path.display())]
    RateMismatch {
        /// The recording.
        path: PathBuf,
        /// Its rate \[Hz\].
        rate_hz: f64,
        /// The first recording's rate \[Hz\].
        first_hz: f64,
    },

    // --- threshold tuning ---
    /// An F-beta sweep of one file or trial failed.
    #[error("scoring {name}")]
    Scoring {
        /// The file stem.
        name: String,
        /// Why.
        #[source]
        source: footmark_ins::tune::TuneError,
    },
    /// The files could not be pooled.
    #[error("pooling the trials")]
    Pooling {
        /// Why.
        #[source]
        source: footmark_ins::tune::TuneError,
    },
    /// No file of a Table I run is in the labels file.
    #[error("no file is labelled in {labels}")]
    NoLabelledFile {
        /// The labels file, as given (empty when none).
        labels: String,
    },
    /// `--gamma fscore*` with no trials.
    #[error("no trials to tune")]
    NoTrials,
    /// Leave-one-out tuning with fewer than two trials.
    #[error("leave-one-out tuning needs at least 2 trials")]
    TooFewTrials,
    /// One mode of F-beta tuning failed: `tuning NAME` (per trial), `pooled tuning`,
    /// `leave-one-out tuning`.
    #[error("{step}")]
    Fscore {
        /// The step, as the message shows it.
        step: String,
        /// Why.
        #[source]
        source: footmark_ins::tune::TuneError,
    },
    /// A gamma choice that needs the whole folder was asked of one trial.
    #[error("--gamma {choice} is tuned over all trials first")]
    GammaNeedsAllTrials {
        /// The choice (`fscore`, `fscore-global`, `fscore-loo`).
        choice: &'static str,
    },
    /// A trial has no F-beta-tuned gamma.
    #[error("no tuned gamma for {name}")]
    NoTunedGamma {
        /// The trial name.
        name: String,
    },
    /// The labelled trials of a leave-one-out run could not be prepared.
    #[error("preparing {}", path.display())]
    PreparingLabels {
        /// The labels file.
        path: PathBuf,
        /// Why.
        #[source]
        source: footmark_ins::tune::LooError,
    },
    /// A leave-one-out run has no fit for a trial.
    #[error("no leave-one-out fit")]
    NoLooFit,
    /// A leave-one-out run was not prepared.
    #[error("leave-one-out fits are missing")]
    LooFitsMissing,

    /// A vicon folder's `reference-pyshoe.csv` is unreadable.
    #[error("{}: line {line}: {msg}", path.display())]
    BadReference {
        /// The file.
        path: PathBuf,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// No trial of a vicon folder could be scored.
    #[error("{}: no trial could be scored ({failed})", dir.display())]
    NoScorableTrials {
        /// The folder.
        dir: PathBuf,
        /// Each trial and why it failed.
        failed: String,
    },

    // --- simulation (`footmark simulate`) ---
    /// The output folder could not be created.
    #[error("creating output folder {}", path.display())]
    CreateOutputDir {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The sensor model (its rate, noise or ranges) is not valid.
    #[error("--rate")]
    BadSensor(#[source] footmark_sim::SimError),
    /// A simulation index file that is not one (`what` names the field and the cause).
    #[error("{}: {what}", path.display())]
    BadIndex {
        /// The index file.
        path: PathBuf,
        /// The field and what is wrong with it.
        what: String,
        /// The parser's error, when there is one.
        #[source]
        source: Option<serde_json::Error>,
    },

    // --- classifiers ---
    /// An option out of its range (the message names the option, e.g. `--hop must be at
    /// least 1`).
    #[error("{0}")]
    InvalidOption(String),
    /// The classifier could not classify a recording for the adaptive threshold.
    #[error("classifying {what} with {}", model.display())]
    Classifying {
        /// The recording.
        what: String,
        /// The model file.
        model: PathBuf,
        /// Why.
        #[source]
        source: footmark_classify::ModelError,
    },
    /// A test class is not a training class.
    #[error("class '{class}' is not one of the training classes")]
    UnknownClass {
        /// The class name.
        class: String,
    },
    /// A training run with fewer than two classes (checked after the training recordings
    /// are read, so that a bad file is named first).
    #[error("at least two classes are needed")]
    TooFewClasses,

    // --- simulated data (demo, Table I) ---
    /// A simulated session or trial failed.
    #[error("simulating {name}")]
    Simulating {
        /// The session or trial name.
        name: String,
        /// Why.
        #[source]
        source: footmark_sim::SimError,
    },
    /// The detector statistic of a simulated session failed.
    #[error("SHOE statistic of {what}")]
    SessionStatistic {
        /// The session name.
        what: String,
        /// Why.
        #[source]
        source: footmark_ins::detect::DetectError,
    },
    /// The INS of Fig. 5a failed.
    #[error("INS on the motion-capture walk")]
    MocapIns {
        /// Why.
        #[source]
        source: footmark_ins::ekf::InsError,
    },
    /// The simulated hallway survey failed.
    #[error("survey of the simulated hallway")]
    SimulatedSurvey {
        /// Why.
        #[source]
        source: footmark_survey::SurveyError,
    },
    /// The simulated survey has no loop closure.
    #[error("the survey gave no loop closure")]
    NoLoopClosure,
    /// No classifier session was simulated (no subjects).
    #[error("no classifier sessions were simulated")]
    NoClassifierSessions,
    /// The simulated campaign has no run/walk trial.
    #[error("the simulated campaign has no run/walk trial")]
    NoRunWalkTrial,
    /// The simulated campaign could not be written.
    #[error("simulating the hallway campaign")]
    SimulatedCampaign {
        /// Why.
        #[source]
        source: footmark_benchmark::BenchError,
    },
    /// The benchmark of a campaign failed.
    #[error("benchmark of {}", manifest.display())]
    Benchmark {
        /// The campaign manifest.
        manifest: PathBuf,
        /// Why.
        #[source]
        source: footmark_benchmark::BenchError,
    },
    /// The simulated campaign has no classifier for subject 1.
    #[error("the simulated campaign has no classifier for subject 1")]
    NoSubjectModel,
    /// Fig. 3 could not be made.
    #[error("Fig. 3: classifying the simulated run/walk trial")]
    Fig3 {
        /// Why.
        #[source]
        source: Box<StudyError>,
    },
}

impl StudyError {
    /// [`StudyError::ReadPath`] of the file or folder at `path`, for `map_err`.
    pub(crate) fn read_path(path: &Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::ReadPath {
            path: path.to_path_buf(),
            source,
        }
    }

    /// [`StudyError::DetectorFor`] the recording at `path`, for `map_err`.
    pub(crate) fn detector_for(
        path: &Path,
    ) -> impl FnOnce(footmark_ins::detect::DetectError) -> Self + '_ {
        move |source| Self::DetectorFor {
            path: path.to_path_buf(),
            source,
        }
    }

    /// [`StudyError::MocapTruth`] of the recording `what`, for `map_err`.
    pub(crate) fn mocap_truth(
        what: impl std::fmt::Display,
    ) -> impl FnOnce(footmark_ins::tune::TuneError) -> Self {
        move |source| Self::MocapTruth {
            what: what.to_string(),
            source,
        }
    }

    /// [`StudyError::Scoring`] of the file `name`, for `map_err`.
    pub(crate) fn scoring(name: &str) -> impl FnOnce(footmark_ins::tune::TuneError) -> Self + '_ {
        move |source| Self::Scoring {
            name: name.to_string(),
            source,
        }
    }

    /// [`StudyError::Fscore`] of `step`, for `map_err`.
    pub(crate) fn fscore(
        step: impl Into<String>,
    ) -> impl FnOnce(footmark_ins::tune::TuneError) -> Self {
        move |source| Self::Fscore {
            step: step.into(),
            source,
        }
    }

    /// [`StudyError::Simulating`] the session or trial `name`, for `map_err`.
    pub(crate) fn simulating(name: String) -> impl FnOnce(footmark_sim::SimError) -> Self {
        move |source| Self::Simulating { name, source }
    }

    /// [`StudyError::TrialStep`] of `step` on the trial at `path`, for `map_err`.
    pub(crate) fn trial_step<'a, E: Into<Self>>(
        path: &'a Path,
        step: &'static str,
    ) -> impl FnOnce(E) -> Self + 'a {
        move |e| Self::TrialStep {
            path: path.to_path_buf(),
            step,
            source: Box::new(e.into()),
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

/// The whole message of `e` as the command line prints it: `e: source: source ...`.
fn chain_text(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut next = e.source();
    while let Some(s) = next {
        text.push_str(": ");
        text.push_str(&s.to_string());
        next = s.source();
    }
    text
}

/// True when the message of `e` names the file at `path` already.
fn names(e: &dyn std::error::Error, path: &Path) -> bool {
    chain_text(e).contains(&path.display().to_string())
}

/// Names a file in an error once, first: `path: cause`, unless the error already names it
/// (the readers and writers of the libraries do).
pub(crate) trait NameFile<T> {
    fn name_file(self, path: &Path) -> Result<T>;
}

impl<T, E: Into<StudyError>> NameFile<T> for Result<T, E> {
    fn name_file(self, path: &Path) -> Result<T> {
        self.map_err(|e| {
            let e = e.into();
            match names(&e, path) {
                true => e,
                false => StudyError::InFile {
                    path: path.to_path_buf(),
                    source: Box::new(e),
                },
            }
        })
    }
}

/// [`NameFile`] for the writers that return plain I/O errors.
pub(crate) trait NameWrite<T> {
    fn name_write(self, path: &Path) -> Result<T>;
}

impl<T> NameWrite<T> for std::io::Result<T> {
    fn name_write(self, path: &Path) -> Result<T> {
        self.map_err(|e| match names(&e, path) {
            true => StudyError::Io(e),
            false => StudyError::Write {
                path: path.to_path_buf(),
                source: e,
            },
        })
    }
}

/// `s` with control characters (NUL, CR, ...) shown escaped, for messages that quote a
/// file's text.
pub(crate) fn printable(s: &str) -> String {
    s.chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_default().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    /// The message the command line prints (its `{:#}` of anyhow walks the same chain).
    fn shown(e: StudyError) -> String {
        chain_text(&e)
    }

    fn io(msg: &str) -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::NotFound, msg.to_string())
    }

    fn json_error() -> serde_json::Error {
        serde_json::from_str::<u32>("\"x\"").unwrap_err()
    }

    #[test]
    fn library_errors_pass_through_unchanged() {
        let inner = footmark_io::ReadError::Empty {
            path: "a.csv".into(),
        };
        let text = inner.to_string();
        let e = StudyError::from(inner);
        assert_eq!(shown(e), text);
        assert_eq!(text, "a.csv: the file is empty");
    }

    #[test]
    fn file_and_folder_errors_name_the_path_then_the_cause() {
        let e = StudyError::ReadPath {
            path: "runs".into(),
            source: io("gone"),
        };
        assert_eq!(shown(e), "runs: gone");
        let e = StudyError::CreateDir {
            path: "out/results".into(),
            source: io("denied"),
        };
        assert_eq!(shown(e), "creating out/results: denied");
        // a writer's error that names the file is not wrapped, one that does not is
        let named: std::io::Result<()> = Err(io("t.csv: not a file name"));
        assert_eq!(
            shown(named.name_write(Path::new("t.csv")).unwrap_err()),
            "t.csv: not a file name"
        );
        let bare: std::io::Result<()> = Err(io("denied"));
        assert_eq!(
            shown(bare.name_write(Path::new("t.csv")).unwrap_err()),
            "t.csv: denied"
        );
        let inner: Result<()> = Err(StudyError::CurvesNotFound {
            given: "c.csv".into(),
            beside: "dir/c.csv".into(),
        });
        assert_eq!(
            shown(inner.name_file(Path::new("dir/t.json")).unwrap_err()),
            "dir/t.json: field `curves`: c.csv not found (nor dir/c.csv)"
        );
    }

    #[test]
    fn result_file_errors_name_the_file_the_field_and_the_cause() {
        let p = PathBuf::from("r/a.json");
        let e = StudyError::NotJson {
            path: p.clone(),
            source: json_error(),
        };
        assert_eq!(
            shown(e),
            "r/a.json: not JSON: invalid type: string \"x\", expected u32 at line 1 column 3"
        );
        let e = StudyError::UnsupportedVersion {
            path: p.clone(),
            format: "footmark-tune",
            version: 2,
            supported: 1,
        };
        assert_eq!(
            shown(e),
            "r/a.json: `version`: footmark-tune version 2 is not supported (this footmark reads version 1)"
        );
        let e = StudyError::MissingVersion {
            path: p.clone(),
            format: "footmark-tune",
        };
        assert_eq!(
            shown(e),
            "r/a.json: `version`: expected the footmark-tune version number"
        );
        let e = StudyError::InvalidResult {
            path: p,
            format: "footmark-train",
            source: json_error(),
        };
        let text = shown(e);
        assert!(
            text.starts_with("r/a.json: not a valid footmark-train file: invalid type"),
            "{text}"
        );
        let e = StudyError::NoResultFiles { dir: "r".into() };
        assert_eq!(
            shown(e),
            "r: no known result files (report-input.json, vicon-eval, tune or benchmark JSON)"
        );
    }

    #[test]
    fn context_variants_print_their_source_once() {
        let e = StudyError::Evaluating {
            path: "d/t.mat".into(),
            source: footmark_ins::eval::EvalError::MissingZv("zv_x".into()),
        };
        let source = e.source().map(ToString::to_string).unwrap_or_default();
        let text = shown(e);
        assert_eq!(text, format!("evaluating d/t.mat: {source}"));
        assert_eq!(text.matches(&source).count(), 1, "{text}");
        let e = StudyError::TrialStep {
            path: "d/t.mat".into(),
            step: "INS",
            source: Box::new(StudyError::NoMatTrials { dir: "d".into() }),
        };
        assert_eq!(shown(e), "d/t.mat: INS: d: no .mat trials");
        let e = StudyError::Fig3 {
            source: Box::new(StudyError::NoRunWalkTrial),
        };
        assert_eq!(
            shown(e),
            "Fig. 3: classifying the simulated run/walk trial: the simulated campaign has no run/walk trial"
        );
    }

    #[test]
    fn trial_and_training_errors_name_the_recording() {
        let e = StudyError::RateMismatch {
            path: "b.csv".into(),
            rate_hz: 100.0,
            first_hz: 200.0,
        };
        assert_eq!(
            shown(e),
            "b.csv: sampled at 100.000 Hz, but the first recording is at 200.000 Hz (all must share one rate)"
        );
        let e = StudyError::NoViconPositions {
            path: "t.mat".into(),
        };
        assert_eq!(shown(e), "t.mat has no Vicon positions");
        let e = StudyError::UnknownClass {
            class: "jump".into(),
        };
        assert_eq!(shown(e), "class 'jump' is not one of the training classes");
        assert_eq!(
            shown(StudyError::TooFewClasses),
            "at least two classes are needed"
        );
    }

    #[test]
    fn tuning_errors_say_which_step() {
        assert_eq!(
            shown(StudyError::GammaNeedsAllTrials {
                choice: "fscore-loo"
            }),
            "--gamma fscore-loo is tuned over all trials first"
        );
        assert_eq!(
            shown(StudyError::TooFewTrials),
            "leave-one-out tuning needs at least 2 trials"
        );
        assert_eq!(
            shown(StudyError::NoLabelledFile {
                labels: "l.csv".into()
            }),
            "no file is labelled in l.csv"
        );
        assert_eq!(
            shown(StudyError::NoTunedGamma { name: "t1".into() }),
            "no tuned gamma for t1"
        );
    }
}
