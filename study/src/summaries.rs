//! The typed `--json` objects of the commands that report one run: `info`, `detect`,
//! `ins`, `classify`, `simulate`, `survey` and `points`. Each carries `format`
//! (`footmark-<command>`) and `version`, like the result files of [`crate::results`];
//! the commands print them through `serde_json::to_value`, so keys are sorted.
//!
//! Units are SI (m, s, rad, m/s^2; rates in Hz), positions in the navigation frame, z-up.

use footmark_ins::adaptive::{AutoThreshold, MeanFilter, ZvShare};
use footmark_ins::detect::Detector;
use footmark_ins::ekf::{EkfConfig, Smoother};
use serde::Serialize;
use std::collections::BTreeMap;

macro_rules! summary_format {
    ($t:ty, $name:literal) => {
        impl footmark_core::format::Format for $t {
            const FORMAT: &'static str = $name;
            const VERSION: u32 = 1;
        }
        impl $t {
            /// The `format` field of this type.
            pub fn format() -> String {
                <$t as footmark_core::format::Format>::FORMAT.to_string()
            }
            /// The `version` field of this type.
            pub fn version() -> u32 {
                <$t as footmark_core::format::Format>::VERSION
            }
        }
    };
}
pub(crate) use summary_format;

/// Time gaps of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gaps {
    /// Number of gaps (periods over 1.5 times the median).
    pub count: usize,
    /// Longest gap \[s\].
    pub largest_s: f64,
}

/// `footmark info --json`: a summary of an IMU file (format `footmark-info`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InfoSummary {
    /// `footmark-info`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The IMU file.
    pub file: String,
    /// The file's layout (footmark CSV, a vendor's export, pyshoe .mat; `unknown`).
    pub layout: String,
    /// Samples.
    pub samples: usize,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Median sample rate \[Hz\].
    pub rate_hz: f64,
    /// Time gaps.
    pub gaps: Gaps,
    /// Whether the file has a ground-truth position.
    pub has_ground_truth: bool,
    /// A ROS bag's topics and what was read from it (absent for other files).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bag: Option<footmark_io::BagReport>,
}
summary_format!(InfoSummary, "footmark-info");

/// `footmark detect --json`: a detector run on one file (format `footmark-detect`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetectSummary {
    /// `footmark-detect`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The IMU file.
    pub file: String,
    /// The CSV written (t, statistic, zv).
    pub out: String,
    /// The detector.
    pub detector: Detector,
    /// The fixed threshold (units of the statistic), when one was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// The specification whose detector and threshold ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<footmark_ins::spec::InsSpec>,
    /// Samples.
    pub samples: usize,
    /// Samples detected stationary.
    pub zero_velocity_samples: usize,
    /// Their share of the samples.
    pub zero_velocity_fraction: f64,
}
summary_format!(DetectSummary, "footmark-detect");

/// The automatic threshold's parameters (`{"auto": ...}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AutoGamma {
    /// The parameters.
    pub auto: AutoThreshold,
}

/// The adaptive threshold of `footmark ins --adaptive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdaptiveSummary {
    /// The classifier model file.
    pub model: String,
    /// Threshold while walking (units of the statistic).
    pub gamma_walk: f64,
    /// Threshold otherwise.
    pub gamma_run: f64,
    /// Samples between classified windows.
    pub hop: usize,
    /// The mean filter of the window classes.
    pub filter: MeanFilter,
}

/// Where the zero-velocity flags of an INS run came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ZeroVelocitySummary {
    /// A `zv` column of a CSV file.
    File {
        /// The file.
        file: String,
    },
    /// A detector and a fixed threshold.
    Fixed {
        /// The detector.
        detector: Detector,
        /// The threshold (units of the statistic).
        gamma: f64,
    },
    /// A detector and the automatic threshold.
    Auto {
        /// The detector.
        detector: Detector,
        /// The automatic threshold's parameters.
        gamma: AutoGamma,
    },
    /// The learned detector.
    Learned {
        /// The model file, or `shipped (data/zv-lstm.json)`.
        model: String,
        /// Zero velocity where the net's probability exceeds this.
        probability: f64,
        /// The net's look-ahead \[samples\].
        lag_samples: usize,
        /// The model's sample rate \[Hz\].
        rate_hz: f64,
    },
    /// A detector and the adaptive threshold of a classifier.
    Adaptive {
        /// The detector.
        detector: Detector,
        /// `per-sample`.
        gamma: String,
        /// The adaptive threshold.
        adaptive: AdaptiveSummary,
    },
}

/// Times of the phases of a batch INS run \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InsPhases {
    /// Reading the file.
    pub read: f64,
    /// Detecting the zero-velocity samples.
    pub zero_velocity: f64,
    /// The filter and writing the trajectory.
    pub ekf_and_write: f64,
}

/// Lag of the written states behind their samples (streamed and live runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InsLag {
    /// Steady-state lag \[samples\].
    pub nominal_samples: usize,
    /// Steady-state lag \[s\].
    pub nominal_s: f64,
    /// Largest lag \[samples\].
    pub max_samples: usize,
    /// Largest lag \[s\].
    pub max_s: f64,
    /// Mean lag \[samples\].
    pub mean_samples: f64,
    /// Mean lag \[s\].
    pub mean_s: f64,
    /// Largest lag of the states written before the input ended \[samples\].
    pub max_live_samples: usize,
    /// States written before the input ended.
    pub live_states: usize,
}

/// Why a run's estimate is the forward filter's or the RTS smoother's (`footmark ins
/// --json`'s `smoother_reason`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmootherReason {
    /// The specification names it (`--smoother`, or the `--spec` file's `smoother`).
    Specified,
    /// No smoother named and the whole recording is read (batch): the RTS smoother, the
    /// offline default.
    WholeRecording,
    /// `--causal`: the real-time (forward) filter was asked for.
    CausalRequested,
    /// No smoother named and the input is streamed (a CSV read in blocks in constant
    /// memory, or live): no backward pass, the forward filter.
    StreamedInput,
}

/// `footmark ins --json`: one INS run (format `footmark-ins`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InsRunSummary {
    /// `footmark-ins`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The IMU file (`-`: standard input).
    pub file: String,
    /// The trajectory written (`-`: standard output).
    pub out: String,
    /// `batch`, `streamed` or `live`.
    pub mode: String,
    /// A ROS bag's time origin: the whole second (since 1970, on the clock read) its
    /// times count from; an MCAP trajectory's stamps are this plus each state's time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_origin_s: Option<i64>,
    /// Samples.
    pub samples: usize,
    /// Where the zero-velocity flags came from.
    pub zero_velocity: ZeroVelocitySummary,
    /// The INS specification the run followed (`footmark ins --spec` runs it again).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<footmark_ins::spec::InsSpec>,
    /// Share of the samples flagged stationary.
    pub zero_velocity_fraction: f64,
    /// The filter's configuration.
    pub ekf: EkfConfig,
    /// Forward filter (`none`) or RTS smoother (`rts`).
    pub smoother: Smoother,
    /// Why that estimate ran.
    pub smoother_reason: SmootherReason,
    /// Last position \[m\], navigation frame.
    pub final_position_m: [f64; 3],
    /// Length of the estimated path \[m\].
    pub path_length_m: f64,
    /// Wall time of the run \[s\].
    pub elapsed_s: f64,
    /// Samples per second of wall time.
    pub samples_per_s: f64,
    /// Sample rate \[Hz\].
    pub rate_hz: f64,
    /// Peak resident memory \[bytes\] (Linux).
    pub peak_rss_bytes: Option<u64>,
    /// Zero-velocity share overall and while moving (runs with a detector).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zero_velocity_share: Option<ZvShare>,
    /// Phase times (batch runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phases_s: Option<InsPhases>,
    /// Lag of the states (streamed and live runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lag: Option<InsLag>,
}
summary_format!(InsRunSummary, "footmark-ins");

/// `footmark classify --json`: window classes of one recording (format `footmark-classify`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassifySummary {
    /// `footmark-classify`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The IMU file.
    pub file: String,
    /// The model file.
    pub model: String,
    /// The model's classes.
    pub classes: Vec<String>,
    /// Window length K \[samples\].
    pub k: usize,
    /// Samples between window starts.
    pub hop: usize,
    /// Windows classified.
    pub windows: usize,
    /// Windows per class.
    pub counts: BTreeMap<String, usize>,
    /// Windows per class after the mean filter (walk and the other class).
    pub filtered_counts: BTreeMap<String, usize>,
    /// Lag of the filtered class \[s\]: K/2 + w_s hops.
    pub lag_s: f64,
    /// The per-sample CSV written, if any.
    pub out: Option<String>,
}
summary_format!(ClassifySummary, "footmark-classify");

/// `footmark simulate --json`: what a simulation wrote (format `footmark-simulate`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateSummary {
    /// `footmark-simulate`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// `hallway`, `mocap`, `classifier` or `survey`.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Subjects.
    pub subjects: usize,
    /// Output folder.
    pub out: String,
    /// The index file written.
    pub index: String,
    /// IMU trials written (training included).
    pub trials: usize,
    /// Their samples.
    pub samples: u64,
    /// Wall time \[s\].
    pub elapsed_s: f64,
}
summary_format!(SimulateSummary, "footmark-simulate");
