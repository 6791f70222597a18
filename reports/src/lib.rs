//! footmark-reports
