//! Detector settings given by the user on top of a preset: the navigation library's
//! [`DetectorOverrides`], the one place where options become a detector.

pub use footmark_ins::detect::DetectorOverrides;
