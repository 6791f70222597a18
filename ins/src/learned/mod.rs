//! A learned zero-velocity detector: a small LSTM over per-sample IMU inputs that gives
//! the probability of a stance at every sample, trained on recordings with known
//! zero-velocity flags (after Wagstaff, Peretroukhin and Kelly, "Robust data-driven
//! zero-velocity detection for foot-mounted inertial navigation", IEEE Sensors Journal
//! 2020).
//!
//! - [`features`]: the inputs per sample and their normaliser;
//! - [`net`]: the recurrent net (inference step, training pass);
//! - [`model`]: [`ZvModel`], the trained detector and its versioned file;
//! - [`mod@train`]: training (seeded, deterministic).

pub mod features;
pub mod model;
pub mod net;
pub mod train;

pub use features::InputSet;
pub use model::{ZvModel, ZvModelError, ZvStream};
pub use train::{train, TrainOptions, TrainingTrial};
