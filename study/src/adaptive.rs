//! The adaptive threshold of a trained walk/run classifier, as `footmark ins --adaptive`
//! and `footmark vicon-eval --adaptive MODEL` use it.

use crate::{Result, StudyError};
use footmark_classify::Model;
use footmark_core::ImuLog;
use footmark_ins::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};
use footmark_ins::detect::Threshold;
use std::path::Path;

/// The adaptive-threshold settings for `model`: `gamma_walk` while the mean-filtered class
/// is `walk` (or `stand`), `gamma_run` otherwise (units of the detector statistic), windows
/// every 0.2 s ([`footmark_classify::WindowConfig::default_hop`]: K/5 of a 1 s window).
pub fn adaptive_params(model: &Model, gamma_walk: f64, gamma_run: f64) -> AdaptiveThreshold {
    AdaptiveThreshold {
        gamma_walk,
        gamma_run,
        filter: MeanFilter::default(),
        hop: model.features.window.default_hop(),
        walk_class: "walk".to_string(),
    }
}

/// The per-sample threshold of `log` from the classifier at `model_path` (`what` names the
/// recording in errors).
pub fn adaptive_threshold(
    model_path: &Path,
    log: &ImuLog,
    gamma_walk: f64,
    gamma_run: f64,
    what: &str,
) -> Result<Threshold> {
    let model = Model::load(model_path)?;
    let p = adaptive_params(&model, gamma_walk, gamma_run);
    let s = AdaptiveSchedule::compute(&model, log, &p, what).map_err(|source| {
        StudyError::Classifying {
            what: what.to_string(),
            model: model_path.to_path_buf(),
            source,
        }
    })?;
    Ok(Threshold::PerSample(s.gamma))
}
