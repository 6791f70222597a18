//! Simulator: foot-mounted IMU, motion capture and hallway campaigns with known truth.
//!
//! - [`MotionType`], [`GaitParams`], [`Subject`]: the six motion types of the paper's
//!   Fig. 1b, their gait (cadence, stride, stance fraction, mid-stance, swing height, foot
//!   pitch at toe-off and heel strike, stance and swing wobble, heel-strike impact) and
//!   seeded per-subject variation.
//! - [`PathPlan`]: polylines with a motion per leg, markers, pauses; the paper's hallway,
//!   the motion-capture circle and a step ladder.
//! - [`simulate`]: a C2 foot pose (the sensor's position truly still in stance), specific force
//!   `a_b = R^T (p'' - g)` and angular rate from `R'` computed exactly (second-order jets),
//!   then [`SensorModel`] errors and an optional [`MocapModel`].
//! - scenarios: [`hallway_campaign`], [`mocap_session`], [`classifier_session`], and
//!   [`vicon_session`] with [`vicon_options`] shaped like the real pyshoe-vicon captures
//!   (docs/realism.md compares them).
//!
//! Navigation frame z-up, gravity along -z, metres, seconds, radians.

#![warn(missing_docs)]

mod gait;
mod jet;
mod motion;
mod path;
mod scenario;
mod sensor;
pub mod stats;
mod trial;
mod write;

pub use gait::{HEEL_BEHIND_M, SENSOR_HEIGHT_M, TOE_AHEAD_M};
pub use motion::{
    default_gait, GaitParams, MotionType, Subject, UnknownMotion, WOBBLE_SPEED_EXPONENT,
};
pub use path::{Leg, PathPlan, Waypoint};
pub use scenario::{
    classifier_session, hallway_campaign, mocap_options, mocap_session, vicon_options,
    vicon_session, HallwayCampaign, HallwayKind, HallwayTrialSpec, SessionTrial, CIRCLE_LAPS,
    CIRCLE_RADIUS_M, HALLWAY_END_PAUSE_S, HALLWAY_TRIALS_PER_KIND, HALLWAY_TURN_PAUSE_S,
    LADDER_HEIGHT_M, VICON_LATERAL_ACCEL_MPS2, VICON_MOVING_RUN_S, VICON_MOVING_WALK_S,
    VICON_RADIUS_M, VICON_STAND_S,
};
pub use sensor::{MocapModel, SensorModel};
pub use trial::{simulate, SimOptions, SimTrial, TRIGGER_JITTER_S};
pub use write::{write_motion_csv, write_pyshoe_mat, write_triggers_csv};

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A plan without legs.
    #[error("the path plan has no legs")]
    EmptyPlan,
    /// A malformed plan.
    #[error("path plan: {0}")]
    Plan(String),
    /// A parameter out of its range.
    #[error("parameter {name} = {value} is out of range")]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// The refused value (in the parameter's documented unit).
        value: f64,
    },
    /// A leg whose motion is not a gait ([`MotionType::RunWalk`] is a trial kind of
    /// alternating walking and running legs).
    #[error("motion '{0}' is not a gait: a simulated leg needs walking, jogging, running, sprinting, crouch_walking or ladder_climbing")]
    NotAGait(MotionType),
    /// The generated samples failed validation (a bug or an extreme parameter).
    #[error("simulated samples are invalid: {0}")]
    Imu(#[from] footmark_core::ImuError),
}
