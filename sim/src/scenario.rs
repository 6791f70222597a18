//! Scenario builders: the paper's hallway campaign, motion-capture circle sessions and
//! the six-motion classifier sessions. Builders return cheap specifications; each
//! `simulate` call produces one trial (so campaigns can run in parallel, in any order,
//! with identical results).

use super::motion::mix;
use super::{simulate, MocapModel, MotionType, PathPlan, SimError, SimOptions, SimTrial, Subject};
use footmark_core::hallway::{self, MarkerId};
use nalgebra::Vector3;
use serde::Serialize;

/// Motion of a hallway trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HallwayKind {
    /// Walking the whole trial.
    Walk,
    /// Running the whole trial.
    Run,
    /// Alternating per marker segment, starting with walking and ending with running.
    RunWalk,
}

impl HallwayKind {
    /// `walk`, `run` or `run_walk`.
    pub fn name(self) -> &'static str {
        match self {
            HallwayKind::Walk => "walk",
            HallwayKind::Run => "run",
            HallwayKind::RunWalk => "run_walk",
        }
    }

    /// Motion of each of the 10 marker-to-marker segments.
    pub fn segments(self) -> [MotionType; 10] {
        let mut m = [MotionType::Walking; 10];
        for (k, x) in m.iter_mut().enumerate() {
            *x = match self {
                HallwayKind::Walk => MotionType::Walking,
                HallwayKind::Run => MotionType::Running,
                HallwayKind::RunWalk if k % 2 == 0 => MotionType::Walking,
                HallwayKind::RunWalk => MotionType::Running,
            };
        }
        m
    }
}

/// Standing time \[s\] at M1 at the start and the end of a hallway trial.
pub const HALLWAY_END_PAUSE_S: f64 = 5.0;
/// Standing time \[s\] at the furthest marker M6 before turning back.
pub const HALLWAY_TURN_PAUSE_S: f64 = 2.0;

/// One hallway trial to simulate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HallwayTrialSpec {
    /// The simulated subject (gait variation, id used in the file name).
    pub subject: Subject,
    /// The trial's motion: walk, run or alternating.
    pub kind: HallwayKind,
    /// Trial number for this subject and kind (1-based).
    pub number: usize,
    /// Seed of this trial (derived from the campaign seed).
    pub seed: u64,
    /// The path to follow: [`PathPlan::hallway`] with this trial's motion per leg.
    pub plan: PathPlan,
}

impl HallwayTrialSpec {
    /// File stem, e.g. `s1_walk_2`.
    pub fn name(&self) -> String {
        format!("s{}_{}_{}", self.subject.id, self.kind.name(), self.number)
    }

    /// Runs the trial (exact truth positions, no motion capture in a hallway).
    pub fn simulate(&self, options: &SimOptions) -> Result<SimTrial, SimError> {
        simulate(&self.plan, &self.subject, options, self.seed)
    }
}

/// One circle (or ladder) session of one subject and motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SessionTrial {
    /// The simulated subject (gait variation, id used in the file name).
    pub subject: Subject,
    /// The motion of the whole session.
    pub motion: MotionType,
    /// Seed of this session's sensor noise and gait variation (derived from the
    /// campaign's or session's seed).
    pub seed: u64,
    /// The path to follow (circle laps or a ladder), navigation frame z-up \[m\].
    pub plan: PathPlan,
}

impl SessionTrial {
    /// File stem, e.g. `s1_running`.
    pub fn name(&self) -> String {
        format!("s{}_{}", self.subject.id, self.motion.name())
    }

    /// Runs the session.
    pub fn simulate(&self, options: &SimOptions) -> Result<SimTrial, SimError> {
        simulate(&self.plan, &self.subject, options, self.seed)
    }
}

/// The paper's hallway campaign: `subjects` x {walk, run, run/walk} x 3 trials along
/// [`PathPlan::hallway`], plus per subject about 1 minute each of walking and running on
/// the 3 m circle (classifier training data).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HallwayCampaign {
    /// The campaign seed every subject's and trial's seed derives from.
    pub seed: u64,
    /// The subjects, ids 1..=n.
    pub subjects: Vec<Subject>,
    /// The hallway trials: per subject, 3 each of walk, run and run/walk.
    pub trials: Vec<HallwayTrialSpec>,
    /// Classifier training sessions on the 3 m circle (walking and running per subject).
    pub training: Vec<SessionTrial>,
    /// True marker positions M1..M6 \[m\], navigation frame.
    pub markers: Vec<Vector3<f64>>,
    /// Marker visit sequence of every trial.
    pub visits: Vec<MarkerId>,
}

/// Trials per subject and kind in the paper's campaign.
pub const HALLWAY_TRIALS_PER_KIND: usize = 3;

/// Builds the hallway campaign (see [`HallwayCampaign`]); subjects are
/// [`Subject::seeded`]`(id, seed)` with ids 1..=subjects.
pub fn hallway_campaign(subjects: usize, seed: u64) -> HallwayCampaign {
    let subs: Vec<Subject> = (1..=subjects).map(|id| Subject::seeded(id, seed)).collect();
    let mut trials = Vec::new();
    let mut training = Vec::new();
    for s in &subs {
        for (ki, kind) in [HallwayKind::Walk, HallwayKind::Run, HallwayKind::RunWalk]
            .into_iter()
            .enumerate()
        {
            for number in 1..=HALLWAY_TRIALS_PER_KIND {
                let stream = 1_000_000 + (s.id as u64) * 1000 + (ki as u64) * 10 + number as u64;
                trials.push(HallwayTrialSpec {
                    subject: *s,
                    kind,
                    number,
                    seed: mix(seed, stream),
                    plan: PathPlan::hallway(
                        &kind.segments(),
                        HALLWAY_END_PAUSE_S,
                        HALLWAY_TURN_PAUSE_S,
                    ),
                });
            }
        }
        for (mi, motion) in [MotionType::Walking, MotionType::Running]
            .into_iter()
            .enumerate()
        {
            let g = s
                .gait(motion)
                .expect("walking and running are gaits (a constant list)");
            let laps = ((60.0 * g.speed_mps()) / (std::f64::consts::TAU * CIRCLE_RADIUS_M))
                .ceil()
                .max(1.0) as usize;
            training.push(SessionTrial {
                subject: *s,
                motion,
                seed: mix(seed, 2_000_000 + (s.id as u64) * 10 + mi as u64),
                plan: training_plan(laps, motion),
            });
        }
    }
    HallwayCampaign {
        seed,
        subjects: subs,
        trials,
        training,
        markers: hallway::MARKERS.to_vec(),
        visits: hallway::VISITS.to_vec(),
    }
}

/// A classifier training walk of the hallway campaign: `laps` of the 3 m circle, then
/// the turns a hallway has (twice round a 6 m square with 90-degree corners, and 10 m out
/// and back with a 180-degree turn on the spot), standing 3 s at both ends and at the far
/// end of the out-and-back.
fn training_plan(laps: usize, motion: MotionType) -> PathPlan {
    let mut plan = PathPlan::circle(Vector3::zeros(), CIRCLE_RADIUS_M, laps, motion, 3.0);
    let o = Vector3::new(CIRCLE_RADIUS_M, 0.0, 0.0);
    for _ in 0..2 {
        for c in [(6.0, 0.0), (6.0, -6.0), (0.0, -6.0), (0.0, 0.0)] {
            plan = plan.to(o + Vector3::new(c.0, c.1, 0.0), motion);
        }
    }
    plan.to(o + Vector3::new(10.0, 0.0, 0.0), motion)
        .pause(3.0)
        .to(o, motion)
        .pause(3.0)
}

/// Radius \[m\] of the motion-capture circle (the paper's section IV-A: about 3 m).
pub const CIRCLE_RADIUS_M: f64 = 3.0;
/// Laps per motion-capture session (the paper's 10).
pub const CIRCLE_LAPS: usize = 10;
/// Height \[m\] of the step ladder of the ladder-climbing sessions.
pub const LADDER_HEIGHT_M: f64 = 1.0;

/// A motion-capture session: `subject` performing `motion` for 10 laps of the 3 m circle
/// (ladder climbing: up and down a step ladder 10 times), standing 3 s at both ends. Run it
/// with a [`MocapModel`] in the options to get capture-like truth.
pub fn mocap_session(subject: &Subject, motion: MotionType, seed: u64) -> SessionTrial {
    let plan = match motion {
        MotionType::LadderClimbing => {
            PathPlan::ladder(Vector3::zeros(), LADDER_HEIGHT_M, CIRCLE_LAPS, 3.0)
        }
        m => PathPlan::circle(Vector3::zeros(), CIRCLE_RADIUS_M, CIRCLE_LAPS, m, 3.0),
    };
    SessionTrial {
        subject: *subject,
        motion,
        seed: mix(
            seed,
            3_000_000 + (subject.id as u64) * 10 + motion.label() as u64,
        ),
        plan,
    }
}

/// The classifier's data of one subject: a [`mocap_session`] of each of the six motions.
pub fn classifier_session(subject: &Subject, seed: u64) -> Vec<SessionTrial> {
    MotionType::GAITS
        .iter()
        .map(|&m| mocap_session(subject, m, seed))
        .collect()
}

/// Default options of motion-capture sessions: the default sensor and a Vicon-like capture.
pub fn mocap_options() -> SimOptions {
    SimOptions {
        mocap: Some(MocapModel::default()),
        ..SimOptions::default()
    }
}

/// Radius \[m\] of the loop of a [`vicon_session`] (inside a ~3 x 3 m capture volume).
pub const VICON_RADIUS_M: f64 = 1.2;
/// Moving time \[s\] of a [`vicon_session`] of walking: the real pyshoe-vicon walks last
/// 27-51 s in all, standing included.
pub const VICON_MOVING_WALK_S: f64 = 30.0;
/// Moving time \[s\] of a [`vicon_session`] of any other motion: the real runs last 21-28 s
/// in all, standing included.
pub const VICON_MOVING_RUN_S: f64 = 18.0;
/// Standing time \[s\] at the start and the end of a [`vicon_session`]: the real trials
/// stand still for 4.9-8.9 s in all (truth speed below 0.1 m/s for more than 0.5 s).
pub const VICON_STAND_S: f64 = 3.0;
/// Largest lateral (centripetal) acceleration \[m/s^2\] a subject holds on the loop of a
/// [`vicon_session`]: the speed is capped at `sqrt(a R)` (1.55 m/s on the 1.2 m loop) by
/// shortening the stride at the subject's cadence. The real runs in the capture volume move
/// at 1.46-2.17 m/s while off the ground (mean 1.85 m/s,
/// [`super::stats::GaitStats::moving_speed_mps`]; the capped simulated runs: 1.71-1.77),
/// slower than a hallway run (2.1 m/s stride-averaged, default running gait).
pub const VICON_LATERAL_ACCEL_MPS2: f64 = 2.0;

/// A session shaped like the real pyshoe-vicon captures (for realism comparisons): laps of
/// a 1.2 m circle for [`VICON_MOVING_WALK_S`] or [`VICON_MOVING_RUN_S`], standing
/// [`VICON_STAND_S`] at both ends, at most as fast as [`VICON_LATERAL_ACCEL_MPS2`] allows.
/// Run it with [`vicon_options`] (200 Hz IMU and capture, as the real data).
pub fn vicon_session(subject: &Subject, motion: MotionType, seed: u64) -> SessionTrial {
    let v_max = (VICON_LATERAL_ACCEL_MPS2 * VICON_RADIUS_M).sqrt();
    // run_walk is not a gait: the plan keeps it and its simulate() fails with
    // SimError::NotAGait, so no speed is needed for it here
    let speed = subject.gait(motion).map_or(v_max, |g| g.speed_mps());
    let subject = Subject {
        stride_scale: subject.stride_scale * (v_max / speed).min(1.0),
        ..*subject
    };
    let moving_s = if motion == MotionType::Walking {
        VICON_MOVING_WALK_S
    } else {
        VICON_MOVING_RUN_S
    };
    let laps = (moving_s * speed.min(v_max) / (std::f64::consts::TAU * VICON_RADIUS_M))
        .round()
        .max(1.0) as usize;
    SessionTrial {
        subject,
        motion,
        seed: mix(
            seed,
            4_000_000 + (subject.id as u64) * 10 + motion.label() as u64,
        ),
        plan: PathPlan::circle(
            Vector3::zeros(),
            VICON_RADIUS_M,
            laps,
            motion,
            VICON_STAND_S,
        ),
    }
}

/// White accelerometer noise [m/s^2 per sample] of [`vicon_options`].
pub const VICON_SIGMA_A: f64 = 0.03;
/// White gyroscope noise [rad/s per sample] of [`vicon_options`].
pub const VICON_SIGMA_W: f64 = 0.0085;

/// Constant accelerometer bias [m/s^2 per axis, standard deviation] of [`vicon_options`]:
/// on the real trials' standing periods, |mean specific force| - g lies within +-0.02 m/s^2.
pub const VICON_ACCEL_BIAS: f64 = 0.01;
/// Constant gyroscope bias [rad/s per axis, standard deviation] of [`vicon_options`]
/// (0.05 deg/s): the stillest real standing periods average 0.04-0.14 deg/s in |omega|.
pub const VICON_GYRO_BIAS: f64 = 0.05 * std::f64::consts::PI / 180.0;

/// Options matching the real pyshoe-vicon recordings: the default sensor at 200 Hz with the
/// white noise and constant biases of the real recordings' sensor, and a 200 Hz capture.
/// The noise is measured on the real trials' standing periods (first differences / sqrt 2,
/// per axis): 0.02-0.04 m/s^2 and 0.0075-0.009 rad/s per sample, about 3 and 5 times the
/// paper's detector noise. The biases: `VICON_ACCEL_BIAS` (0.01 m/s^2) and `VICON_GYRO_BIAS`
/// (0.05 deg/s) of this module.
pub fn vicon_options() -> SimOptions {
    SimOptions {
        sensor: super::SensorModel {
            sample_rate_hz: 200.0,
            sigma_a: VICON_SIGMA_A,
            sigma_w: VICON_SIGMA_W,
            accel_bias: VICON_ACCEL_BIAS,
            gyro_bias: VICON_GYRO_BIAS,
            ..super::SensorModel::default()
        },
        mocap: Some(MocapModel::default()),
    }
}
