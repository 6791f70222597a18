//! Motion classes and the paper's tuning defaults per class.

use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// A motion class for which the paper tunes its own threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// Walking: speed threshold 0.1 m/s, beta^2 = 0.16.
    Walk,
    /// Running: speed threshold 0.25 m/s, beta^2 = 0.4.
    Run,
}

/// The tuning parameters of one motion class.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TuneDefaults {
    /// Foot speed [m/s] below which the motion-capture truth declares zero velocity.
    pub speed_threshold_mps: f64,
    /// `beta^2` of the F-beta score (below 1 favours precision).
    pub beta2: f64,
}

impl Motion {
    /// The paper's defaults (section IV-A): walk 0.1 m/s and beta^2 = 0.16, run 0.25 m/s
    /// and beta^2 = 0.4.
    pub fn defaults(self) -> TuneDefaults {
        match self {
            Motion::Walk => TuneDefaults {
                speed_threshold_mps: 0.1,
                beta2: 0.16,
            },
            Motion::Run => TuneDefaults {
                speed_threshold_mps: 0.25,
                beta2: 0.4,
            },
        }
    }

    /// Lower-case name: `walk` or `run`.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Walk => "walk",
            Motion::Run => "run",
        }
    }
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Motion {
    type Err = String;
    /// Accepts `walk`/`walking` and `run`/`running` (any case).
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "walk" | "walking" => Ok(Motion::Walk),
            "run" | "running" => Ok(Motion::Run),
            _ => Err(format!("unknown motion '{s}': expected walk or run")),
        }
    }
}
