//! footmark-benchmark
