//! Error-state EKF (position, velocity, attitude) with zero-velocity updates.
