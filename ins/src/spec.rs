//! Which INS: one specification ([`InsSpec`]) of everything that turns an IMU recording
//! into a trajectory: the zero-velocity detector, its threshold, the EKF (preset and
//! overrides) and the smoother. `footmark ins`, `detect`, `vicon-eval` and the campaign
//! variants of `bench` all take it, and every result that ran an INS records the
//! specification it ran, so that a reader can run it again.
//!
//! [`InsSpec::default`] is what `footmark ins FILE --causal` runs (and `footmark ins` on a
//! CSV it streams): the paper's sliding SHOE detector (W = 5), the automatic threshold
//! ([`AutoThreshold::default`]), footmark's tuned EKF ([`EkfPreset::Footmark`]) and no
//! smoother. On a recording it reads whole, `footmark ins FILE` with no flag runs the
//! same with `smoother` = [`Smoother::Rts`] (offline smoothing by default).
//!
//! Serialised (JSON, TOML) with every field optional on input (a missing field keeps the
//! default) and unknown keys refused:
//! ```
//! use footmark_ins::spec::{InsSpec, ThresholdSpec};
//! use footmark_ins::ekf::{EkfPreset, Smoother};
//! let s: InsSpec = serde_json::from_str(
//!     r#"{"threshold": "auto", "ekf": "footmark", "smoother": "rts"}"#).unwrap();
//! assert_eq!(s.smoother, Smoother::Rts);
//! assert_eq!(s.ekf.preset, EkfPreset::Footmark);
//! assert!(matches!(s.threshold, ThresholdSpec::Auto(_)));
//! assert!(serde_json::from_str::<InsSpec>(r#"{"gama": 3}"#).is_err());
//! ```

use crate::adaptive::AutoThreshold;
use crate::detect::{Detector, DetectorKind};
use crate::ekf::{BiasConfig, EkfConfig, EkfPreset, InsError, LevelConfig, Smoother, ZaruConfig};
use crate::{ImuLog, Trajectory};
use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;
use std::path::PathBuf;

/// Which INS: detector, threshold, EKF and smoother (units: see each field).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InsSpec {
    /// The zero-velocity detector (statistic with its noise figures \[m/s^2, rad/s\],
    /// window in samples or seconds, sliding or block windows). Default: [`Detector::paper`].
    /// On input also a preset name: `paper`, `pyshoe`, `ared`, `amvd`, `mbgtd`.
    #[serde(default = "Detector::paper", deserialize_with = "detector_de")]
    pub detector: Detector,
    /// The detector's threshold (units of its statistic). Default: automatic.
    #[serde(default)]
    pub threshold: ThresholdSpec,
    /// The filter: a preset and overrides. Default: footmark's tuned filter. On input
    /// also a bare preset name.
    #[serde(default, deserialize_with = "ekf_spec_de")]
    pub ekf: EkfSpec,
    /// The estimate: the forward filter or the RTS smoother over it. Default: none (the
    /// causal filter, as a campaign variant and the streamed paths run it); `footmark ins`
    /// on a whole recording read in memory, with no smoother named, runs `rts` and records
    /// it here (`footmark_study::ins_run::InsRun::with_default_smoother`).
    #[serde(default)]
    pub smoother: Smoother,
}

impl Default for InsSpec {
    /// What `footmark ins FILE` runs with no flag, but for the smoother: the run adds the
    /// RTS smoother when it reads the whole recording (see [`InsSpec::smoother`]).
    fn default() -> Self {
        Self {
            detector: Detector::paper(),
            threshold: ThresholdSpec::default(),
            ekf: EkfSpec::default(),
            smoother: Smoother::None,
        }
    }
}

impl InsSpec {
    /// The EKF configuration of the specification (preset with overrides, validated).
    pub fn ekf_config(&self) -> Result<EkfConfig, InsError> {
        self.ekf.config()
    }

    /// The trajectory of the filter (or smoother) over `log` with the zero-velocity flags
    /// `zv` (one per sample): [`crate::ekf::smoother::run_with`] with this specification's
    /// EKF and smoother. `footmark ins` writes the same states.
    pub fn trajectory(&self, log: &ImuLog, zv: &[bool]) -> Result<Trajectory, InsError> {
        crate::ekf::smoother::run_with(log, zv, &self.ekf_config()?, self.smoother)
    }
}

/// The detector presets by name: `paper` ([`Detector::paper`]), `pyshoe`
/// ([`Detector::pyshoe`]), and the paper's detector with another statistic (`ared`,
/// `amvd`, `mbgtd`; `shoe` is `paper`).
pub fn detector_preset(name: &str) -> Option<Detector> {
    Some(match name {
        "paper" | "shoe" => Detector::paper(),
        "pyshoe" => Detector::pyshoe(),
        "ared" => Detector::paper().with_kind(DetectorKind::Ared),
        "amvd" => Detector::paper().with_kind(DetectorKind::Amvd),
        "mbgtd" => Detector::paper().with_kind(DetectorKind::Mbgtd),
        _ => return None,
    })
}

/// The preset names [`detector_preset`] knows, in the order errors list them.
pub const DETECTOR_PRESETS: [&str; 5] = ["paper", "pyshoe", "ared", "amvd", "mbgtd"];

/// The preset name of `d`, when it is one of [`DETECTOR_PRESETS`] exactly.
pub fn detector_preset_name(d: &Detector) -> Option<&'static str> {
    DETECTOR_PRESETS
        .into_iter()
        .find(|n| detector_preset(n).as_ref() == Some(d))
}

/// Deserialises a detector from a preset name or its table.
pub fn detector_de<'de, D: Deserializer<'de>>(d: D) -> Result<Detector, D::Error> {
    struct V;
    impl<'de> Visitor<'de> for V {
        type Value = Detector;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(
                f,
                "a detector preset ({}) or a detector table",
                DETECTOR_PRESETS.join(", ")
            )
        }
        fn visit_str<E: de::Error>(self, s: &str) -> Result<Detector, E> {
            detector_preset(s).ok_or_else(|| {
                E::custom(format!(
                    "unknown detector '{s}': expected {} or a detector table",
                    DETECTOR_PRESETS.join(", ")
                ))
            })
        }
        fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<Detector, A::Error> {
            Detector::deserialize(de::value::MapAccessDeserializer::new(m))
        }
    }
    d.deserialize_any(V)
}

/// Where the zero-velocity threshold comes from (units of the detector's statistic).
///
/// Spelled (JSON, TOML, the `gamma` key of a campaign variant): a positive number;
/// `"auto"` or `{auto = {window_s, fraction, min_range_dec, window, gentle}}`; `"walk"`,
/// `"run"`, `"adapt"`, `"oracle"` (a campaign subject's thresholds); `"stored"` (a pyshoe
/// trial's stored `G_<detector>_opt`, an oracle); `{adaptive = {model, gamma_walk,
/// gamma_run}}`; `{flags = "zv.csv"}` (given flags, no detector); `{stored_flags =
/// "zv_shoe_opt"}` (a pyshoe trial's stored flags, an oracle).
#[derive(Debug, Clone, PartialEq)]
pub enum ThresholdSpec {
    /// One threshold for every sample.
    Fixed(f64),
    /// The automatic threshold from the recording's own statistic (no truth, no
    /// training).
    Auto(AutoThreshold),
    /// A motion classifier picks `gamma_walk` or `gamma_run` per sample.
    Adaptive(AdaptiveSpec),
    /// A campaign subject's `gamma_walk`.
    SubjectWalk,
    /// A campaign subject's `gamma_run`.
    SubjectRun,
    /// The true motion of each marker segment picks the subject's `gamma_walk` or
    /// `gamma_run` (a campaign diagnostic: the adaptive threshold with a perfect
    /// classifier).
    Oracle,
    /// A pyshoe trial's stored threshold `G_<detector>_opt` (its own truth: an oracle).
    StoredGamma,
    /// Flags given in a CSV file with a `zv` column (0/1), one row per sample.
    Flags(PathBuf),
    /// A pyshoe trial's stored flags, a field such as `zv_shoe_opt` (an oracle).
    StoredFlags(String),
    /// The learned zero-velocity detector ([`crate::learned::ZvModel`]): no statistic,
    /// no threshold; the specification's `detector` is not used.
    Learned(LearnedSpec),
}

/// The learned detector of a specification: a model file (`None`: the model shipped
/// with footmark, [`crate::learned::ZvModel::embedded`]) and the probability above which
/// a sample is a stance (`None`: the model's own).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnedSpec {
    /// The model file (`footmark train-zv`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Zero velocity where the net's probability exceeds this (0..1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probability: Option<f64>,
}

impl LearnedSpec {
    /// The model (loaded, or the shipped one) with this specification's probability.
    pub fn model(&self) -> Result<crate::learned::ZvModel, crate::learned::ZvModelError> {
        let mut m = match &self.model {
            Some(p) => crate::learned::ZvModel::load(p)?,
            None => crate::learned::ZvModel::embedded(),
        };
        if let Some(p) = self.probability {
            if !(p > 0.0 && p < 1.0) {
                return Err(crate::learned::ZvModelError::Probability(p));
            }
            m.probability = p;
        }
        Ok(m)
    }
}

impl Default for ThresholdSpec {
    /// The automatic threshold with its default parameters.
    fn default() -> Self {
        Self::Auto(AutoThreshold::default())
    }
}

/// The adaptive threshold: a classifier model and the two thresholds it picks between.
/// A field left out is the campaign subject's (`gamma = "adapt"` leaves all three out);
/// outside a campaign all three are needed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSpec {
    /// The model file (`footmark train`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// Threshold while walking.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_walk: Option<f64>,
    /// Threshold while running or any non-walk class.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_run: Option<f64>,
}

/// What [`ThresholdSpec`]'s spellings are, for error messages.
pub const THRESHOLD_EXPECTED: &str = "a positive number, \"auto\", \"learned\", \"walk\", \"run\", \"adapt\", \"oracle\", \"stored\", or a table {auto | learned | adaptive | flags | stored_flags = ...}";

impl ThresholdSpec {
    /// Whether the threshold uses the scored trial's own truth (an oracle).
    pub fn is_oracle(&self) -> bool {
        matches!(
            self,
            Self::Oracle | Self::StoredGamma | Self::StoredFlags(_)
        )
    }

    /// Whether this is a campaign subject's adaptive threshold (`"adapt"`: model and
    /// gammas from the subject).
    pub fn is_subject_adaptive(&self) -> bool {
        matches!(self, Self::Adaptive(a) if a.model.is_none() && a.gamma_walk.is_none() && a.gamma_run.is_none())
    }

    /// Whether the specification's detector runs (false for given or stored flags and
    /// the learned detector).
    pub fn runs_detector(&self) -> bool {
        !matches!(
            self,
            Self::Flags(_) | Self::StoredFlags(_) | Self::Learned(_)
        )
    }

    /// Parses the string spellings (`auto`, `walk`, `run`, `adapt`, `oracle`, `stored`, a
    /// positive number).
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s {
            "auto" => Self::default(),
            "learned" => Self::Learned(LearnedSpec::default()),
            "walk" => Self::SubjectWalk,
            "run" => Self::SubjectRun,
            "adapt" => Self::Adaptive(AdaptiveSpec {
                model: None,
                gamma_walk: None,
                gamma_run: None,
            }),
            "oracle" => Self::Oracle,
            "stored" => Self::StoredGamma,
            _ => match s.trim().parse::<f64>() {
                Ok(g) => Self::positive(g)?,
                Err(_) => return Err(format!("expected {THRESHOLD_EXPECTED}, found \"{s}\"")),
            },
        })
    }

    fn positive(g: f64) -> Result<Self, String> {
        if g.is_finite() && g > 0.0 {
            Ok(Self::Fixed(g))
        } else {
            Err(format!("expected {THRESHOLD_EXPECTED}, found {g}"))
        }
    }
}

/// The table spellings of [`ThresholdSpec`].
#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
enum ThresholdTable {
    Auto(AutoThreshold),
    Adaptive(AdaptiveSpec),
    Flags(PathBuf),
    StoredFlags(String),
    Learned(LearnedSpec),
}

impl Serialize for ThresholdSpec {
    /// Numbers and names as themselves; the automatic threshold always with its parameters
    /// (`{"auto": {...}}`), so that a record names every number it ran.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Fixed(g) => s.serialize_f64(*g),
            Self::Auto(p) => ThresholdTable::Auto(*p).serialize(s),
            Self::Adaptive(_) if self.is_subject_adaptive() => s.serialize_str("adapt"),
            Self::Adaptive(a) => ThresholdTable::Adaptive(a.clone()).serialize(s),
            Self::SubjectWalk => s.serialize_str("walk"),
            Self::SubjectRun => s.serialize_str("run"),
            Self::Oracle => s.serialize_str("oracle"),
            Self::StoredGamma => s.serialize_str("stored"),
            Self::Flags(p) => ThresholdTable::Flags(p.clone()).serialize(s),
            Self::StoredFlags(f) => ThresholdTable::StoredFlags(f.clone()).serialize(s),
            Self::Learned(l) if *l == LearnedSpec::default() => s.serialize_str("learned"),
            Self::Learned(l) => ThresholdTable::Learned(l.clone()).serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for ThresholdSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ThresholdSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(THRESHOLD_EXPECTED)
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<ThresholdSpec, E> {
                ThresholdSpec::parse(s).map_err(E::custom)
            }
            fn visit_f64<E: de::Error>(self, g: f64) -> Result<ThresholdSpec, E> {
                ThresholdSpec::positive(g).map_err(E::custom)
            }
            fn visit_i64<E: de::Error>(self, g: i64) -> Result<ThresholdSpec, E> {
                self.visit_f64(g as f64)
            }
            fn visit_u64<E: de::Error>(self, g: u64) -> Result<ThresholdSpec, E> {
                self.visit_f64(g as f64)
            }
            fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<ThresholdSpec, A::Error> {
                let t = ThresholdTable::deserialize(de::value::MapAccessDeserializer::new(m))?;
                Ok(match t {
                    ThresholdTable::Auto(p) => {
                        p.validate().map_err(de::Error::custom)?;
                        ThresholdSpec::Auto(p)
                    }
                    ThresholdTable::Adaptive(a) => ThresholdSpec::Adaptive(a),
                    ThresholdTable::Flags(p) => ThresholdSpec::Flags(p),
                    ThresholdTable::StoredFlags(f) => ThresholdSpec::StoredFlags(f),
                    ThresholdTable::Learned(l) => ThresholdSpec::Learned(l),
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// The EKF of a specification: a preset and the values that override it (`None` keeps
/// the preset's). On input also a bare preset name (`"footmark"`, `"paper"`,
/// `"pyshoe"`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EkfSpec {
    /// The preset.
    #[serde(default)]
    pub preset: EkfPreset,
    /// Accelerometer process noise std \[m/s^2\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_acc: Option<f64>,
    /// Gyroscope process noise std \[rad/s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_gyro: Option<f64>,
    /// Zero-velocity measurement noise std \[m/s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_zupt: Option<f64>,
    /// Gyroscope lag behind the accelerometer \[sample periods, 0 to 0.5\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyro_lag: Option<f64>,
    /// Bias states (15-state filter) with these random walks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub biases: Option<BiasConfig>,
    /// Zero-angular-rate updates during stances (needs `biases`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zaru: Option<ZaruConfig>,
    /// Level-floor height updates during stances (flat floor; wrong on stairs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<LevelConfig>,
}

impl EkfSpec {
    /// A preset without overrides.
    pub fn preset(preset: EkfPreset) -> Self {
        Self {
            preset,
            ..Self::default()
        }
    }

    /// Whether only the preset is given (no override).
    pub fn is_bare_preset(&self) -> bool {
        *self == Self::preset(self.preset)
    }

    /// The preset's configuration with the overrides, validated.
    pub fn config(&self) -> Result<EkfConfig, InsError> {
        let mut c = self.preset.config();
        if let Some(x) = self.sigma_acc {
            c.sigma_acc = x;
        }
        if let Some(x) = self.sigma_gyro {
            c.sigma_gyro = x;
        }
        if let Some(x) = self.sigma_zupt {
            c.sigma_zupt = x;
        }
        if let Some(x) = self.gyro_lag {
            c.gyro_lag = x;
        }
        if self.biases.is_some() {
            c.biases = self.biases;
        }
        if self.zaru.is_some() {
            c.zaru = self.zaru;
        }
        if self.level.is_some() {
            c.level = self.level;
        }
        c.validate()?;
        Ok(c)
    }
}

/// Deserialises an [`EkfSpec`] from a preset name or its table.
pub fn ekf_spec_de<'de, D: Deserializer<'de>>(d: D) -> Result<EkfSpec, D::Error> {
    struct V;
    impl<'de> Visitor<'de> for V {
        type Value = EkfSpec;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str(
                "an EKF preset (footmark, paper, pyshoe) or a table {preset, sigma_acc, ...}",
            )
        }
        fn visit_str<E: de::Error>(self, s: &str) -> Result<EkfSpec, E> {
            s.parse::<EkfPreset>().map(EkfSpec::preset).map_err(|_| {
                E::custom(format!(
                    "unknown EKF preset '{s}': expected footmark, paper or pyshoe"
                ))
            })
        }
        fn visit_map<A: MapAccess<'de>>(self, m: A) -> Result<EkfSpec, A::Error> {
            EkfSpec::deserialize(de::value::MapAccessDeserializer::new(m))
        }
    }
    d.deserialize_any(V)
}

/// An optional [`EkfSpec`] from a preset name or a table (manifests).
pub fn ekf_spec_opt_de<'de, D: Deserializer<'de>>(d: D) -> Result<Option<EkfSpec>, D::Error> {
    ekf_spec_de(d).map(Some)
}

/// An optional [`Detector`] from a preset name or a table (manifests).
pub fn detector_opt_de<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Detector>, D::Error> {
    detector_de(d).map(Some)
}

/// The bias states `--biases` adds: random walks 1e-3 m/s^2/sqrt(s) and 1e-4
/// rad/s/sqrt(s), initial standard deviations 0.05 m/s^2 and 0.005 rad/s.
pub const DEFAULT_BIASES: BiasConfig = BiasConfig {
    accel_walk: 1e-3,
    gyro_walk: 1e-4,
    accel_init_std: 0.05,
    gyro_init_std: 0.005,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_footmark_ins_with_no_flag() {
        let s = InsSpec::default();
        assert_eq!(s.detector, Detector::paper());
        assert_eq!(s.threshold, ThresholdSpec::Auto(AutoThreshold::default()));
        assert_eq!(s.ekf_config().unwrap(), EkfConfig::footmark());
        assert_eq!(s.smoother, Smoother::None);
        let empty: InsSpec = serde_json::from_str("{}").unwrap();
        assert_eq!(empty, s);
    }

    #[test]
    fn every_spelling_round_trips() {
        let specs = [
            r#"{"threshold":3000000.0}"#,
            r#"{"threshold":"walk"}"#,
            r#"{"threshold":"run"}"#,
            r#"{"threshold":"adapt"}"#,
            r#"{"threshold":"oracle"}"#,
            r#"{"threshold":"stored"}"#,
            r#"{"threshold":{"flags":"zv.csv"}}"#,
            r#"{"threshold":{"stored_flags":"zv_shoe_opt"}}"#,
            r#"{"threshold":{"adaptive":{"model":"m.json","gamma_walk":3e6,"gamma_run":1e7}}}"#,
            r#"{"detector":"pyshoe","ekf":{"preset":"paper","sigma_zupt":0.02},"smoother":"rts"}"#,
            r#"{"detector":"ared","ekf":"pyshoe"}"#,
        ];
        for text in specs {
            let s: InsSpec = serde_json::from_str(text).unwrap();
            let back: InsSpec = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
            assert_eq!(back, s, "{text}");
        }
        let s: InsSpec =
            serde_json::from_str(r#"{"ekf":{"preset":"paper","sigma_zupt":0.02}}"#).unwrap();
        assert_eq!(s.ekf_config().unwrap().sigma_zupt, 0.02);
        assert_eq!(
            s.ekf_config().unwrap().sigma_acc,
            EkfConfig::paper().sigma_acc
        );
        let auto = serde_json::to_value(ThresholdSpec::default()).unwrap();
        assert_eq!(auto["auto"]["window_s"], 1.0);
        assert_eq!(auto["auto"]["fraction"], 0.2);
    }

    #[test]
    fn bad_specifications_say_what_is_wrong() {
        let err = |t: &str| serde_json::from_str::<InsSpec>(t).unwrap_err().to_string();
        assert!(
            err(r#"{"gama":3}"#).starts_with("unknown field `gama`"),
            "{}",
            err(r#"{"gama":3}"#)
        );
        assert_eq!(
            err(r#"{"threshold":"fast"}"#),
            format!("expected {THRESHOLD_EXPECTED}, found \"fast\" at line 1 column 19")
        );
        assert!(err(r#"{"threshold":-3}"#).contains("found -3"));
        assert!(err(r#"{"ekf":"kalman"}"#).starts_with("unknown EKF preset 'kalman'"));
        assert!(err(r#"{"detector":"fast"}"#).starts_with("unknown detector 'fast'"));
        assert!(err(r#"{"threshold":{"auto":{"window_s":-1,"fraction":0.2,"min_range_dec":2,"window":"centred"}}}"#)
            .contains("window_s"));
        assert!(err(r#"{"ekf":{"preset":"paper","sigma":1}}"#).starts_with("unknown field `sigma`"));
    }
}
