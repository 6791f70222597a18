//! footmark-survey
