//! The learned zero-velocity detector: it learns stances from simulated truth, trains
//! deterministically, round-trips its file, refuses bad files and other rates by name,
//! streams the batch flags bit for bit, and the shipped model reads.

use footmark_ins::learned::{train, InputSet, TrainOptions, TrainingTrial, ZvModel, ZvModelError};
use footmark_sim::{vicon_session, MotionType, SimOptions, SimTrial, Subject};
use std::path::Path;

fn sim(seed: u64, motion: MotionType) -> SimTrial {
    vicon_session(&Subject::average(1), motion, seed)
        .simulate(&SimOptions::default())
        .unwrap()
}

fn small() -> TrainOptions {
    TrainOptions {
        hidden: 8,
        layers: 1,
        lag_samples: 10,
        steps: 100,
        warmup: 30,
        batch: 16,
        epochs: 12,
        learning_rate: 1e-2,
        ..TrainOptions::default()
    }
}

fn training(trials: &[&SimTrial], o: &TrainOptions) -> Vec<TrainingTrial> {
    trials
        .iter()
        .enumerate()
        .map(|(i, t)| TrainingTrial {
            name: format!("sim{i}"),
            inputs: o.inputs.of_log(&t.log, t.log.rate_hz()).unwrap(),
            target: t.stance.clone(),
        })
        .collect()
}

fn agreement(a: &[bool], b: &[bool]) -> f64 {
    a.iter().zip(b).filter(|(x, y)| x == y).count() as f64 / a.len() as f64
}

/// Trained on two simulated trials' true stances, the net flags a third (another seed,
/// walking and running) far better than the majority class does.
#[test]
fn learns_stances_from_simulated_truth() {
    let (a, b) = (sim(1, MotionType::Walking), sim(2, MotionType::Running));
    let o = small();
    let rate = a.log.rate_hz();
    let m = train(
        &training(&[&a, &b], &o),
        rate,
        &o,
        serde_json::json!({}),
        &mut |_, _| {},
    )
    .unwrap();
    for (seed, motion) in [(3, MotionType::Walking), (4, MotionType::Running)] {
        let t = sim(seed, motion);
        let zv = m.detect(&t.log).unwrap();
        let share = t.stance.iter().filter(|s| **s).count() as f64 / t.stance.len() as f64;
        let majority = share.max(1.0 - share);
        let agree = agreement(&zv, &t.stance);
        assert!(agree > 0.9, "{motion:?}: agreement {agree}");
        assert!(
            agree > majority + 0.1,
            "{motion:?}: {agree} against majority {majority}"
        );
    }
}

/// The same data, options and seed give the same model, byte for byte; another seed
/// another model. The file round-trips exactly.
#[test]
fn training_is_deterministic_and_the_file_round_trips() {
    let a = sim(1, MotionType::Walking);
    let o = TrainOptions {
        epochs: 2,
        ..small()
    };
    let data = training(&[&a], &o);
    let rate = a.log.rate_hz();
    let run = |o: &TrainOptions| {
        train(&data, rate, o, serde_json::json!({"x": 1}), &mut |_, _| {}).unwrap()
    };
    let (m1, m2) = (run(&o), run(&o));
    assert_eq!(m1.to_json(), m2.to_json());
    let m3 = run(&TrainOptions {
        seed: 2,
        ..o.clone()
    });
    assert_ne!(m1.to_json(), m3.to_json());
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.json");
    m1.save(&p).unwrap();
    let back = ZvModel::load(&p).unwrap();
    assert_eq!(back, m1);
    assert_eq!(back.detect(&a.log).unwrap(), m1.detect(&a.log).unwrap());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

/// Bad files are named with the field and the cause; another rate is refused.
#[test]
fn bad_files_and_rates_are_refused_by_name() {
    let p = Path::new("m.json");
    let good = ZvModel::embedded().to_json();
    let err = |s: &str| ZvModel::from_json(s, p).unwrap_err().to_string();
    assert_eq!(
        err(&good.replacen("\"version\":1", "\"version\":9", 1)),
        "m.json: format \"footmark-zv-model\" version 9 is not supported (this build reads format \"footmark-zv-model\" version 1)"
    );
    assert!(
        err("{").starts_with("m.json: not a footmark zero-velocity model: EOF"),
        "{}",
        err("{")
    );
    let v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let mut bad = v.clone();
    bad["probability"] = serde_json::json!(1.5);
    assert_eq!(
        err(&bad.to_string()),
        "m.json: probability: 1.5 is not in (0, 1)"
    );
    let mut bad = v.clone();
    bad["layers"][0]["b"] = serde_json::json!([0.0]);
    assert!(err(&bad.to_string()).starts_with("m.json: layers[0]: weights do not fit"));
    let mut bad = v.clone();
    bad["normaliser"]["scale"][0] = serde_json::json!(0.0);
    assert_eq!(
        err(&bad.to_string()),
        "m.json: normaliser: means must be finite and scales positive"
    );
    let mut bad = v.clone();
    bad["lag_samples"] = serde_json::json!(1u64 << 40);
    assert!(err(&bad.to_string())
        .starts_with("m.json: lag_samples: 1099511627776 samples is more than 10 s"));
    let mut bad = v;
    bad["gama"] = serde_json::json!(1);
    assert!(err(&bad.to_string()).contains("unknown field `gama`"));
    let m = ZvModel::embedded();
    assert!(matches!(
        m.check_rate(100.0),
        Err(ZvModelError::Rate { model_hz, log_hz }) if (model_hz - 200.0).abs() < 0.5 && log_hz == 100.0
    ));
    assert!(m.check_rate(205.0).is_ok());
}

/// The stream gives the batch flags bit for bit (all input sets), with the lag it states.
#[test]
fn stream_equals_batch() {
    let t = sim(5, MotionType::Walking);
    for inputs in [
        InputSet::Invariant,
        InputSet::Axes,
        InputSet::Context,
        InputSet::Relative,
    ] {
        let o = TrainOptions {
            inputs,
            epochs: 1,
            ..small()
        };
        let m = train(
            &training(&[&t], &o),
            t.log.rate_hz(),
            &o,
            serde_json::json!({}),
            &mut |_, _| {},
        )
        .unwrap();
        let batch = m.detect(&t.log).unwrap();
        let mut s = m.stream(t.log.rate_hz()).unwrap();
        let lag = s.lag_samples();
        let mut out = Vec::new();
        for (k, (a, w)) in t.log.accel().iter().zip(t.log.gyro()).enumerate() {
            s.push(*a, *w, &mut out);
            assert!(
                out.len() + lag > k,
                "{inputs:?}: sample {k}: only {} flags",
                out.len()
            );
        }
        s.finish(&mut out).unwrap();
        assert_eq!(out, batch, "{inputs:?}");
    }
}

/// The shipped model reads, was trained at about 200 Hz on the pyshoe-vicon trials, and
/// records its command, data split and held-out scores.
#[test]
fn the_shipped_model_reads_and_records_its_training() {
    let m = ZvModel::embedded();
    // the trials' median rate from their time stamps
    assert!((m.rate_hz - 200.0).abs() < 0.5, "{}", m.rate_hz);
    assert_eq!(m.inputs, InputSet::Relative);
    let t = &m.training;
    assert!(t["command"].as_str().unwrap().contains("train-zv"), "{t}");
    assert_eq!(t["data_split"].as_object().unwrap().len(), 3, "{t}");
    assert_eq!(t["held_out_means"][0]["set"], "all");
    assert_eq!(t["held_out_means"][0]["trials"], 44);
}
