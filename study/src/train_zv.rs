//! `footmark train-zv`: the learned zero-velocity detector ([`footmark_ins::learned`])
//! trained on a folder of pyshoe-vicon trials (targets: a stored flag field, by default
//! `zv_shoe_opt`), with its held-out scores: leave-one-recording-day-out (the day is the
//! `YYYY-MM-DD` prefix of a trial's file name), each day scored with the model trained
//! on the other days only (flag agreement; pyshoe's 2D/3D ARMSE with footmark's EKF,
//! forward filter and RTS smoother), then the model trained on every trial.

use crate::{Inputs, Result, StudyError};
use footmark_core::format::Format;
use footmark_ins::ekf::{smoother::run_with, EkfConfig, Smoother};
use footmark_ins::eval::score;
use footmark_ins::learned::{train, TrainOptions, TrainingTrial, ZvModel};
use footmark_ins::ImuLog;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What to train on and how.
#[derive(Debug, Clone)]
pub struct TrainZvConfig {
    /// The folder of pyshoe-vicon `.mat` trials.
    pub dir: PathBuf,
    /// The stored flag field used as the target (`zv_shoe_opt`).
    pub target: String,
    /// The net and its schedule.
    pub options: TrainOptions,
    /// Score every recording day held out before training the final model.
    pub hold_out_days: bool,
    /// The command line, for the model's training record.
    pub command: String,
}

/// One trial scored with the model that did not see its day.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeldOutTrial {
    /// Trial name (file stem).
    pub name: String,
    /// Its recording day.
    pub day: String,
    /// Samples.
    pub samples: usize,
    /// Share of samples whose flag equals the target's.
    pub agreement: f64,
    /// Share of the target's zero-velocity samples the model flags.
    pub recall: f64,
    /// Share of the model's zero-velocity samples that are the target's.
    pub precision: f64,
    /// pyshoe 2D ARMSE \[m\], forward filter (causal).
    pub armse_2d_causal: f64,
    /// pyshoe 3D ARMSE \[m\], forward filter.
    pub armse_3d_causal: f64,
    /// pyshoe 2D ARMSE \[m\], RTS smoother.
    pub armse_2d_rts: f64,
    /// pyshoe 3D ARMSE \[m\], RTS smoother.
    pub armse_3d_rts: f64,
}

/// Means over a set of held-out trials \[m\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeldOutMeans {
    /// `all` or the day.
    pub set: String,
    /// Trials in the set.
    pub trials: usize,
    /// Mean 2D ARMSE, forward filter.
    pub armse_2d_causal: f64,
    /// Mean 3D ARMSE, forward filter.
    pub armse_3d_causal: f64,
    /// Mean 2D ARMSE, RTS smoother.
    pub armse_2d_rts: f64,
    /// Mean 3D ARMSE, RTS smoother.
    pub armse_3d_rts: f64,
    /// Mean flag agreement.
    pub agreement: f64,
}

/// `footmark train-zv`'s result (its `--json` object; also the model's training record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainZvResult {
    /// [`TrainZvResult::FORMAT`].
    pub format: String,
    /// [`TrainZvResult::VERSION`].
    pub version: u32,
    /// The trial folder.
    pub dir: String,
    /// The target flag field.
    pub target: String,
    /// The command that trained the model.
    pub command: String,
    /// The net and schedule.
    pub options: TrainOptions,
    /// The model's sample rate \[Hz\] (the trials' median rate).
    pub rate_hz: f64,
    /// Trials per recording day (the data split).
    pub days: BTreeMap<String, Vec<String>>,
    /// Held-out trials (empty without the day split).
    pub held_out: Vec<HeldOutTrial>,
    /// Their means: all, then each day.
    pub held_out_means: Vec<HeldOutMeans>,
}

impl Format for TrainZvResult {
    const FORMAT: &'static str = "footmark-train-zv";
    const VERSION: u32 = 1;
}

struct Trial {
    name: String,
    day: String,
    log: ImuLog,
    inputs: Vec<f32>,
    target: Vec<bool>,
}

fn held_out_trial(t: &Trial, m: &ZvModel, ekf: &EkfConfig) -> Result<HeldOutTrial> {
    let zv = m.detect(&t.log)?;
    let both = zv.iter().zip(&t.target);
    let agree = both.clone().filter(|(a, b)| a == b).count();
    let tp = both.clone().filter(|(a, b)| **a && **b).count();
    let ratio = |a: usize, b: usize| if b == 0 { 1.0 } else { a as f64 / b as f64 };
    let truth = t.log.truth().ok_or_else(|| {
        StudyError::TrainingData(format!(
            "{}: no motion-capture truth to score against",
            t.name
        ))
    })?;
    let mut e = [(0.0, 0.0); 2];
    for (k, sm) in [Smoother::None, Smoother::Rts].into_iter().enumerate() {
        let traj = run_with(&t.log, &zv, ekf, sm)?;
        let s = score(&traj.positions(), truth)?;
        e[k] = (s.armse_2d, s.armse_3d);
    }
    Ok(HeldOutTrial {
        name: t.name.clone(),
        day: t.day.clone(),
        samples: zv.len(),
        agreement: ratio(agree, zv.len()),
        recall: ratio(tp, t.target.iter().filter(|v| **v).count()),
        precision: ratio(tp, zv.iter().filter(|v| **v).count()),
        armse_2d_causal: e[0].0,
        armse_3d_causal: e[0].1,
        armse_2d_rts: e[1].0,
        armse_3d_rts: e[1].1,
    })
}

fn means(set: &str, v: &[&HeldOutTrial]) -> HeldOutMeans {
    let n = v.len().max(1) as f64;
    let m = |f: fn(&HeldOutTrial) -> f64| v.iter().map(|t| f(t)).sum::<f64>() / n;
    HeldOutMeans {
        set: set.into(),
        trials: v.len(),
        armse_2d_causal: m(|t| t.armse_2d_causal),
        armse_3d_causal: m(|t| t.armse_3d_causal),
        armse_2d_rts: m(|t| t.armse_2d_rts),
        armse_3d_rts: m(|t| t.armse_3d_rts),
        agreement: m(|t| t.agreement),
    }
}

fn training_set(trials: &[&Trial]) -> Vec<TrainingTrial> {
    (trials.iter())
        .map(|t| TrainingTrial {
            name: t.name.clone(),
            inputs: t.inputs.clone(),
            target: t.target.clone(),
        })
        .collect()
}

/// Trains the model (and scores the days held out, when asked). `progress` gets a line
/// per finished training.
pub fn train_zv(
    c: &TrainZvConfig,
    inputs: &dyn Inputs,
    progress: &(dyn Fn(String) + Sync),
) -> Result<(ZvModel, TrainZvResult)> {
    let files = crate::vicon::mat_files(&c.dir)?;
    let mut trials = Vec::new();
    for f in &files {
        let tr = inputs.read_trial(f)?;
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let target = tr.zv.get(&c.target).cloned().ok_or_else(|| {
            StudyError::TrainingData(format!(
                "{}: no stored flag field '{}' to train on",
                f.display(),
                c.target
            ))
        })?;
        let day = match crate::vicon::recording_day(&name) {
            Some(d) => d.to_string(),
            None if !c.hold_out_days => String::new(),
            None => {
                return Err(StudyError::TrainingData(format!(
                    "{}: the name has no YYYY-MM-DD prefix, so its recording day is unknown (train without the day split: --no-hold-out)",
                    f.display()
                )))
            }
        };
        trials.push((name, day, tr.log, target));
    }
    let mut rates: Vec<f64> = trials.iter().map(|t| t.2.rate_hz()).collect();
    rates.sort_by(f64::total_cmp);
    let rate_hz = rates[rates.len() / 2];
    let trials: Vec<Trial> = trials
        .into_iter()
        .map(|(name, day, log, target)| -> Result<Trial> {
            if (log.rate_hz() - rate_hz).abs() > footmark_ins::learned::model::RATE_TOLERANCE * rate_hz {
                return Err(StudyError::TrainingData(format!(
                    "{name}: sampled at {:.1} Hz, the other trials at {rate_hz:.1} Hz: one model has one rate",
                    log.rate_hz()
                )));
            }
            Ok(Trial {
                inputs: c.options.inputs.of_log(&log, rate_hz).map_err(footmark_ins::learned::ZvModelError::from)?,
                name,
                day,
                log,
                target,
            })
        })
        .collect::<Result<_>>()?;
    let mut days: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for t in &trials {
        days.entry(t.day.clone()).or_default().push(t.name.clone());
    }
    let ekf = EkfConfig::footmark();
    let rec = |held: &str| serde_json::json!({ "command": c.command, "target": c.target, "held_out_day": held });
    // the folds and the final model, trained in parallel (each single-threaded: deterministic)
    let mut jobs: Vec<Option<String>> = Vec::new();
    if c.hold_out_days {
        if days.len() < 2 {
            return Err(StudyError::TrainingData(format!(
                "{}: all trials are of one recording day: nothing to hold out (--no-hold-out)",
                c.dir.display()
            )));
        }
        jobs.extend(days.keys().cloned().map(Some));
    }
    jobs.push(None);
    let models: Vec<(Option<String>, ZvModel)> = jobs
        .into_par_iter()
        .map(|held| -> Result<_> {
            let set: Vec<&Trial> = (trials.iter())
                .filter(|t| held.as_deref() != Some(t.day.as_str()))
                .collect();
            let m = train(
                &training_set(&set),
                rate_hz,
                &c.options,
                rec(held.as_deref().unwrap_or("none")),
                &mut |_, _| {},
            )?;
            progress(match &held {
                Some(d) => format!("trained without {d} ({} trials)", set.len()),
                None => format!("trained the final model ({} trials)", set.len()),
            });
            Ok((held, m))
        })
        .collect::<Result<_>>()?;
    let held_out: Vec<HeldOutTrial> = (trials.par_iter())
        .filter_map(|t| {
            let m = models
                .iter()
                .find(|(h, _)| h.as_deref() == Some(t.day.as_str()))?;
            Some(held_out_trial(t, &m.1, &ekf))
        })
        .collect::<Result<_>>()?;
    let mut held_out_means = Vec::new();
    if !held_out.is_empty() {
        held_out_means.push(means("all", &held_out.iter().collect::<Vec<_>>()));
        for d in days.keys() {
            let v: Vec<&HeldOutTrial> = held_out.iter().filter(|t| &t.day == d).collect();
            held_out_means.push(means(d, &v));
        }
    }
    let result = TrainZvResult {
        format: TrainZvResult::FORMAT.into(),
        version: TrainZvResult::VERSION,
        dir: c.dir.display().to_string(),
        target: c.target.clone(),
        command: c.command.clone(),
        options: c.options.clone(),
        rate_hz,
        days,
        held_out,
        held_out_means,
    };
    let (_, mut model) = models
        .into_iter()
        .find(|(h, _)| h.is_none())
        .expect("the final job");
    if let serde_json::Value::Object(m) = &mut model.training {
        m.insert("data_split".into(), serde_json::to_value(&result.days)?);
        m.insert(
            "held_out_means".into(),
            serde_json::to_value(&result.held_out_means)?,
        );
    }
    Ok((model, result))
}
