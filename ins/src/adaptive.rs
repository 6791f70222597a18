//! The adaptive INS: mean filter of the classifier output and the per-sample threshold.
