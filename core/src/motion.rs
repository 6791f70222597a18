//! The project's one motion-class vocabulary: the six motion types of the paper's Fig. 1b
//! and the combined run/walk trial of its Table II, in one enum.
//!
//! Spellings: serde and [`Motion::name`] use the long snake_case names (`walking`, ...,
//! `ladder_climbing`, `run_walk`), the spelling of the simulator's truth files and the
//! campaign manifest and results; [`Motion::short_name`] and the serde adapter [`short`]
//! give the short spelling (`walk`, `run`, ...) of the tuning outputs and the report
//! inputs. [`FromStr`] and deserialisation accept both.
//!
//! A context that allows only some classes (a simulated leg needs a gait, a Table II trial
//! is walking, running or run/walk, a threshold is tuned for walking or running) checks its
//! subset with [`Motion::expect_one_of`], which names the context and the allowed classes.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A motion class. The discriminant is the paper's integer label (0 walking ... 5 ladder
/// climbing, Fig. 1b); [`Motion::RunWalk`] (6) is a trial kind, not a gait.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Walking (label 0).
    #[serde(alias = "walk")]
    Walking = 0,
    /// Jogging (label 1).
    #[serde(alias = "jog")]
    Jogging = 1,
    /// Running (label 2).
    #[serde(alias = "run")]
    Running = 2,
    /// Sprinting (label 3).
    #[serde(alias = "sprint")]
    Sprinting = 3,
    /// Crouch walking (label 4).
    #[serde(alias = "crouch")]
    CrouchWalking = 4,
    /// Ladder climbing (label 5).
    #[serde(alias = "ladder")]
    LadderClimbing = 5,
    /// Walking and running alternating between consecutive markers, starting with walking
    /// and ending with running (the paper's combined trials); a trial kind, not a gait.
    #[serde(alias = "run-walk", alias = "runwalk")]
    RunWalk = 6,
}

/// A motion name that [`Motion::from_str`](std::str::FromStr) does not know.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown motion type '{0}': expected walking, jogging, running, sprinting, crouch_walking or ladder_climbing")]
pub struct UnknownMotion(pub String);

/// A motion class that a context does not allow (see [`Motion::expect_one_of`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{context}: motion '{got}' is not allowed here: expected {expected}")]
pub struct MotionNotAllowed {
    /// What asked (e.g. `a simulated leg`, `a Table II trial`).
    pub context: String,
    /// The motion given.
    pub got: Motion,
    /// The allowed names, joined with `, ` and a final `or`.
    pub expected: String,
}

impl Motion {
    /// Every class: the six motion types in label order, then [`Motion::RunWalk`].
    pub const ALL: [Motion; 7] = [
        Motion::Walking,
        Motion::Jogging,
        Motion::Running,
        Motion::Sprinting,
        Motion::CrouchWalking,
        Motion::LadderClimbing,
        Motion::RunWalk,
    ];

    /// The six motion types of the paper's Fig. 1b (the gaits), in label order (0..=5):
    /// the classes of the motion classifier and of simulated legs.
    pub const GAITS: [Motion; 6] = [
        Motion::Walking,
        Motion::Jogging,
        Motion::Running,
        Motion::Sprinting,
        Motion::CrouchWalking,
        Motion::LadderClimbing,
    ];

    /// The trial kinds of the paper's Table II, in its row order.
    pub const TRIALS: [Motion; 3] = [Motion::Walking, Motion::Running, Motion::RunWalk];

    /// Long snake_case name (`walking`, ..., `ladder_climbing`, `run_walk`): the serde
    /// spelling.
    pub fn name(self) -> &'static str {
        match self {
            Motion::Walking => "walking",
            Motion::Jogging => "jogging",
            Motion::Running => "running",
            Motion::Sprinting => "sprinting",
            Motion::CrouchWalking => "crouch_walking",
            Motion::LadderClimbing => "ladder_climbing",
            Motion::RunWalk => "run_walk",
        }
    }

    /// Short name (`walk`, `jog`, `run`, `sprint`, `crouch`, `ladder`, `run_walk`): the
    /// spelling of the tuning outputs and report inputs (adapter [`short`]).
    pub fn short_name(self) -> &'static str {
        match self {
            Motion::Walking => "walk",
            Motion::Jogging => "jog",
            Motion::Running => "run",
            Motion::Sprinting => "sprint",
            Motion::CrouchWalking => "crouch",
            Motion::LadderClimbing => "ladder",
            Motion::RunWalk => "run_walk",
        }
    }

    /// The paper's integer label (0 walking ... 5 ladder climbing; 6 for
    /// [`Motion::RunWalk`], which no classifier predicts).
    pub fn label(self) -> usize {
        self as usize
    }

    /// Whether this is one of the six gaits ([`Motion::GAITS`]), i.e. not
    /// [`Motion::RunWalk`].
    pub fn is_gait(self) -> bool {
        self != Motion::RunWalk
    }

    /// `Ok(self)` when `self` is in `allowed`, else an error naming `context`, this motion
    /// and the allowed names.
    pub fn expect_one_of(
        self,
        allowed: &[Motion],
        context: &str,
    ) -> Result<Motion, MotionNotAllowed> {
        if allowed.contains(&self) {
            return Ok(self);
        }
        let names: Vec<&str> = allowed.iter().map(|m| m.name()).collect();
        let expected = match names.split_last() {
            None => "nothing".to_string(),
            Some((last, [])) => last.to_string(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        };
        Err(MotionNotAllowed {
            context: context.to_string(),
            got: self,
            expected,
        })
    }

    /// The walk/run class (0 = walk, 1 = run) on the segment after marker visit `k`
    /// (0-based) of `segments` segments of a Table II trial: constant for pure trials; for
    /// run/walk alternating from walk and ending with run (the paper's instruction).
    /// `None` for the gaits that are neither walking nor running.
    pub fn segment_class(&self, k: usize, segments: usize) -> Option<u8> {
        match self {
            Motion::Walking => Some(0),
            Motion::Running => Some(1),
            Motion::RunWalk => {
                // the last segment is run; alternate backwards
                let segments = segments.max(1);
                Some((segments - 1 - k.min(segments - 1)).is_multiple_of(2) as u8)
            }
            _ => None,
        }
    }

    /// The walk/run class at time `t` \[s\] between marker visits at `visits_t` \[s\]
    /// (increasing; segment k runs from visit k to visit k + 1). Before the first visit the
    /// first segment's class, after the last visit the last segment's. `None` as
    /// [`Motion::segment_class`].
    pub fn class_at(&self, visits_t: &[f64], t: f64) -> Option<u8> {
        let segments = visits_t.len().saturating_sub(1).max(1);
        let k = visits_t.partition_point(|&v| v <= t).saturating_sub(1);
        self.segment_class(k.min(segments - 1), segments)
    }
}

impl fmt::Display for Motion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Motion {
    type Err = UnknownMotion;
    /// Accepts the long and short names, case-insensitive, with `-`/space for `_`, and
    /// `run/walk` for [`Motion::RunWalk`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let k = s.trim().to_ascii_lowercase().replace(['-', ' '], "_");
        Ok(match k.as_str() {
            "walking" | "walk" => Motion::Walking,
            "jogging" | "jog" => Motion::Jogging,
            "running" | "run" => Motion::Running,
            "sprinting" | "sprint" => Motion::Sprinting,
            "crouch_walking" | "crouchwalking" | "crouch" => Motion::CrouchWalking,
            "ladder_climbing" | "ladderclimbing" | "ladder" => Motion::LadderClimbing,
            "run_walk" | "runwalk" | "run/walk" => Motion::RunWalk,
            _ => return Err(UnknownMotion(s.to_string())),
        })
    }
}

/// Serde adapter for the short spelling ([`Motion::short_name`]): use as
/// `#[serde(with = "footmark_core::motion::short")]`. Deserialisation accepts every
/// spelling [`Motion::from_str`](std::str::FromStr) accepts.
pub mod short {
    use super::Motion;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes [`Motion::short_name`].
    pub fn serialize<S: Serializer>(m: &Motion, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(m.short_name())
    }

    /// Reads any spelling of [`Motion::from_str`](std::str::FromStr).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Motion, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_from_str_and_serde() {
        #[derive(Serialize, Deserialize)]
        struct Short(#[serde(with = "short")] Motion);
        for m in Motion::ALL {
            assert_eq!(m.name().parse::<Motion>(), Ok(m));
            assert_eq!(m.short_name().parse::<Motion>(), Ok(m));
            let long = serde_json::to_string(&m).unwrap();
            assert_eq!(long, format!("\"{}\"", m.name()));
            assert_eq!(serde_json::from_str::<Motion>(&long).unwrap(), m);
            let short = serde_json::to_string(&Short(m)).unwrap();
            assert_eq!(short, format!("\"{}\"", m.short_name()));
            assert_eq!(serde_json::from_str::<Short>(&short).unwrap().0, m);
            assert_eq!(serde_json::from_str::<Short>(&long).unwrap().0, m);
        }
        assert_eq!(
            serde_json::from_str::<Motion>("\"walk\"").unwrap(),
            Motion::Walking
        );
        assert_eq!(
            serde_json::from_str::<Motion>("\"run-walk\"").unwrap(),
            Motion::RunWalk
        );
        assert!(serde_json::from_str::<Short>("\"hop\"").is_err());
        assert_eq!("Run/Walk".parse::<Motion>(), Ok(Motion::RunWalk));
        assert_eq!(
            "Crouch Walking".parse::<Motion>(),
            Ok(Motion::CrouchWalking)
        );
    }

    #[test]
    fn labels_follow_the_paper_order() {
        for (i, m) in Motion::GAITS.iter().enumerate() {
            assert_eq!(m.label(), i);
            assert!(m.is_gait());
        }
        assert_eq!(Motion::RunWalk.label(), 6);
        assert!(!Motion::RunWalk.is_gait());
    }

    #[test]
    fn unknown_names_and_disallowed_classes_are_clear_errors() {
        assert_eq!(
            "hop".parse::<Motion>().unwrap_err().to_string(),
            "unknown motion type 'hop': expected walking, jogging, running, sprinting, crouch_walking or ladder_climbing"
        );
        let e = Motion::Jogging
            .expect_one_of(&Motion::TRIALS, "trial 3")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "trial 3: motion 'jogging' is not allowed here: expected walking, running or run_walk"
        );
        assert_eq!(
            Motion::RunWalk.expect_one_of(&Motion::TRIALS, "x"),
            Ok(Motion::RunWalk)
        );
    }

    #[test]
    fn run_walk_alternates_from_walk_and_ends_with_run() {
        // 10 segments: walk, run, ..., run
        let c: Vec<u8> = (0..10)
            .map(|k| Motion::RunWalk.segment_class(k, 10).unwrap())
            .collect();
        assert_eq!(c, [0, 1, 0, 1, 0, 1, 0, 1, 0, 1]);
        assert_eq!(Motion::Walking.segment_class(3, 10), Some(0));
        assert_eq!(Motion::Running.segment_class(3, 10), Some(1));
        assert_eq!(Motion::Jogging.segment_class(3, 10), None);
        let visits = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(Motion::RunWalk.class_at(&visits, -1.0), Some(1));
        assert_eq!(Motion::RunWalk.class_at(&visits, 1.5), Some(0));
        assert_eq!(Motion::RunWalk.class_at(&visits, 9.0), Some(1));
    }
}
