//! Motion classes and the paper's tuning defaults per class.
//!
//! The class is the project's one [`Motion`] (footmark-core); tuning knows walking and
//! running only ([`TUNED`]), spelled `walk` and `run` in its outputs
//! ([`Motion::short_name`], serde adapter `footmark_core::motion::short`).

use serde::Serialize;

pub use footmark_core::motion::{Motion, MotionNotAllowed};

/// The motion classes for which the paper tunes its own threshold.
pub const TUNED: [Motion; 2] = [Motion::Walking, Motion::Running];

/// The tuning parameters of one motion class.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TuneDefaults {
    /// Foot speed \[m/s\] below which the motion-capture truth declares zero velocity.
    pub speed_threshold_mps: f64,
    /// `beta^2` of the F-beta score (below 1 favours precision).
    pub beta2: f64,
}

/// `motion` if tuning knows it (one of [`TUNED`]), else an error naming the allowed ones.
pub fn tuned(motion: Motion) -> Result<Motion, MotionNotAllowed> {
    motion.expect_one_of(&TUNED, "threshold tuning")
}

/// The paper's defaults (section IV-A): walking 0.1 m/s and beta^2 = 0.16, running
/// 0.25 m/s and beta^2 = 0.4; an error for the other classes.
pub fn defaults(motion: Motion) -> Result<TuneDefaults, MotionNotAllowed> {
    Ok(match tuned(motion)? {
        Motion::Running => TuneDefaults {
            speed_threshold_mps: 0.25,
            beta2: 0.4,
        },
        _ => TuneDefaults {
            speed_threshold_mps: 0.1,
            beta2: 0.16,
        },
    })
}

/// Parses a tuning motion: `walk`/`walking` or `run`/`running` (any case); any other
/// class or name is an error that says so (for command-line flags and label files).
pub fn parse_motion(s: &str) -> Result<Motion, String> {
    let m: Motion = s
        .parse()
        .map_err(|_| format!("unknown motion '{s}': expected walk or run"))?;
    tuned(m).map_err(|_| format!("motion '{s}' cannot be tuned: expected walk or run"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_subset() {
        assert_eq!(defaults(Motion::Walking).unwrap().beta2, 0.16);
        assert_eq!(defaults(Motion::Running).unwrap().speed_threshold_mps, 0.25);
        assert_eq!(
            defaults(Motion::Jogging).unwrap_err().to_string(),
            "threshold tuning: motion 'jogging' is not allowed here: expected walking or running"
        );
        assert_eq!(parse_motion("Walk"), Ok(Motion::Walking));
        assert_eq!(parse_motion("running"), Ok(Motion::Running));
        assert_eq!(
            parse_motion("hop").unwrap_err(),
            "unknown motion 'hop': expected walk or run"
        );
        assert_eq!(
            parse_motion("sprint").unwrap_err(),
            "motion 'sprint' cannot be tuned: expected walk or run"
        );
    }
}
