#![allow(clippy::needless_range_loop)] // index loops read as the maths in these tests
//! Six-class evaluation on simulated data (the paper's section III-B protocol): three
//! simulated subjects perform the six motions of `sim::MotionType`; 1000 samples dropped
//! at each end, first half for training, second half for testing; the test confusion
//! matrix against the simulated truth. Run with `--nocapture` to see the matrices.

use footmark_classify::{
    ConfusionMatrix, FeatureKind, FeatureMatrix, FeatureSpec, Model, PaperProtocol, SvmParams,
    WindowConfig,
};
use footmark_sim::{classifier_session, MotionType, SimOptions, Subject};

#[test]
fn six_motion_classes_on_simulated_subjects() {
    let opts = SimOptions::default();
    let mut trials = Vec::new();
    for id in 1..=3 {
        let subject = Subject::seeded(id, 42);
        for s in classifier_session(&subject, 42) {
            let t = s.simulate(&opts).unwrap();
            trials.push((s.name(), s.motion.label(), t.log));
        }
    }
    let names: Vec<String> = MotionType::GAITS
        .iter()
        .map(|m| m.name().to_string())
        .collect();
    assert_eq!(names.len(), 6);
    let rate = trials[0].2.rate_hz();
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 100,
    };
    for (kind, min_mean) in [(FeatureKind::Stats, 0.85), (FeatureKind::Paper, 0.8)] {
        let spec = FeatureSpec {
            kind,
            window: WindowConfig::paper(rate).unwrap(),
        };
        let (mut xtr, mut xte) = (
            FeatureMatrix::new(spec.dim()),
            FeatureMatrix::new(spec.dim()),
        );
        let (mut ytr, mut yte) = (Vec::new(), Vec::new());
        for (name, label, log) in &trials {
            let (tr, te) = p.split(log.len(), spec.window.k, name).unwrap();
            xtr.append(&spec.extract(log, &tr));
            xte.append(&spec.extract(log, &te));
            ytr.extend(std::iter::repeat_n(*label, tr.len()));
            yte.extend(std::iter::repeat_n(*label, te.len()));
        }
        let params = SvmParams {
            gamma: 1.0 / spec.dim() as f64,
            c: 10.0,
            ..SvmParams::default()
        };
        let model = Model::train(names.clone(), spec, &xtr, &ytr, &params).unwrap();
        let pred = model.predict(&xte).unwrap();
        let cm = ConfusionMatrix::new(names.clone(), &yte, &pred);
        eprintln!(
            "{} (K = {}): mean accuracy {:.4}, per class {:?}\n{:?}",
            kind.name(),
            spec.window.k,
            cm.mean_accuracy(),
            cm.per_class_accuracy(),
            cm.counts
        );
        assert_eq!(model.svm.pairs.len(), 15);
        assert!(
            cm.mean_accuracy() >= min_mean,
            "{}: {}",
            kind.name(),
            cm.mean_accuracy()
        );
    }
}
