//! Simulator: foot-mounted IMU, motion capture and hallway campaigns with known truth.
