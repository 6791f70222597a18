//! Per-sample compute time of the streaming INS (`footmark ins --stream`'s core): every
//! `InsStream::push` timed on its own, over real trials (FOOTMARK_SHARED), with a fixed
//! threshold and with the adaptive one (a walk/run classifier trained here on two trials,
//! as ins/tests/stream.rs does). Prints the mean, the median, the 99th and 99.9th
//! percentiles and the worst case [µs]; the figures are in BENCHMARKS.md. With the adaptive
//! threshold the work comes in bursts: a push that completes a classifier window (every
//! `hop` samples) runs the SVM and releases `hop` states into the filter at once.
//!
//! `cargo bench -p footmark-ins --bench stream_latency`

use footmark_classify::{FeatureKind, FeatureMatrix, FeatureSpec, Model, SvmParams};
use footmark_classify::{PaperProtocol, WindowConfig};
use footmark_ins::adaptive::{AdaptiveThreshold, MeanFilter};
use footmark_ins::detect::Detector;
use footmark_ins::ekf::EkfConfig;
use footmark_ins::stream::{InsStream, StreamThreshold, ZvSource};
use footmark_ins::ImuLog;
use footmark_io::{read_pyshoe_mat, StateBlock};
use std::time::Instant;

fn trial(name: &str) -> ImuLog {
    let dir = footmark_testdata::pyshoe_vicon_dir().expect("FOOTMARK_SHARED data");
    read_pyshoe_mat(&dir.join(format!("{name}.mat")))
        .expect("trial reads")
        .log
}

fn model(walk: &ImuLog, run: &ImuLog) -> Model {
    let spec = FeatureSpec {
        kind: FeatureKind::Paper,
        window: WindowConfig::paper(200.0).unwrap(),
    };
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 200,
    };
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (c, log) in [walk, run].into_iter().enumerate() {
        let (tr, _) = p.split(log.len(), spec.window.k, "trial").unwrap();
        x.append(&spec.extract(log, &tr));
        y.extend(std::iter::repeat_n(c, tr.len()));
    }
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    Model::train(vec!["walk".into(), "run".into()], spec, &x, &y, &params).unwrap()
}

fn time_pushes(logs: &[ImuLog], zv: ZvSource<'_>) -> Vec<f64> {
    let mut s = InsStream::new(EkfConfig::footmark(), zv, "bench").unwrap();
    let mut out = StateBlock::with_capacity(1024);
    let mut us = Vec::new();
    let mut t0 = 0.0;
    for log in logs {
        for k in 0..log.len() {
            let t = t0 + log.t()[k] - log.t()[0];
            let start = Instant::now();
            s.push(t, log.accel()[k], log.gyro()[k], None, &mut out)
                .unwrap();
            us.push(start.elapsed().as_secs_f64() * 1e6);
            out.t.clear();
            out.states.clear();
        }
        t0 += log.t()[log.len() - 1] - log.t()[0] + 0.005;
    }
    us
}

fn report(name: &str, mut us: Vec<f64>) {
    us.sort_by(f64::total_cmp);
    let q = |p: f64| us[((us.len() - 1) as f64 * p).round() as usize];
    let mean = us.iter().sum::<f64>() / us.len() as f64;
    println!(
        "{name:<28} {:>9} samples  mean {:>5.2} µs  median {:>6.2} µs  p99 {:>7.2} µs  p99.9 {:>8.2} µs  worst {:>9.2} µs",
        us.len(),
        mean,
        q(0.5),
        q(0.99),
        q(0.999),
        us[us.len() - 1]
    );
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` runs it once too (quick)
    let names = [
        "2017-11-22-11-22-03",
        "2017-11-22-11-44-47",
        "2017-11-27-11-11-24",
        "2017-11-22-11-25-20",
    ];
    // the four trials, five times over (about 108,000 samples)
    let logs: Vec<ImuLog> = names.iter().map(|n| trial(n)).collect();
    let m = model(&logs[0], &logs[1]);
    let logs: Vec<ImuLog> = (0..5).flat_map(|_| logs.iter().cloned()).collect();
    let det = Detector::paper();
    let fixed = || ZvSource::Detect {
        detector: det,
        threshold: StreamThreshold::Fixed(1e7),
    };
    // warm-up
    let _ = time_pushes(&logs[..1], fixed());
    report("fixed gamma (SHOE, W = 5)", time_pushes(&logs, fixed()));
    let k = m.features.window.k;
    let adaptive = ZvSource::Detect {
        detector: det,
        threshold: StreamThreshold::Adaptive {
            model: &m,
            params: AdaptiveThreshold {
                gamma_walk: 2e7,
                gamma_run: 2e8,
                filter: MeanFilter::default(),
                hop: (k / 5).max(1),
                walk_class: "walk".into(),
            },
        },
    };
    println!("adaptive model: {} support vectors", m.svm.n_support());
    report("adaptive (K = 200, hop 40)", time_pushes(&logs, adaptive));
}
