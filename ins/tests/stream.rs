//! The streaming INS against the batch path, bit for bit, on real trials (FOOTMARK_SHARED;
//! the tests fail when the data are missing).

use footmark_classify::{FeatureKind, FeatureMatrix, FeatureSpec, Model, SvmParams};
use footmark_classify::{PaperProtocol, WindowConfig};
use footmark_ins::adaptive::{
    auto_rate_hz, AdaptiveSchedule, AdaptiveThreshold, AutoThreshold, MeanFilter, AUTO_RATE_PERIODS,
};
use footmark_ins::detect::{decide, Detector, DetectorKind, Threshold, WindowMode};
use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::stream::{run_csv, AutoStream, CsvRun, InsStream, StreamThreshold, ZvSource};
use footmark_ins::{ImuLog, Trajectory};
use footmark_io::{read_pyshoe_mat, write_trajectory_csv, StateBlock};

fn trial(name: &str) -> ImuLog {
    let dir = footmark_testdata::pyshoe_vicon_dir().expect("FOOTMARK_SHARED data");
    read_pyshoe_mat(&dir.join(format!("{name}.mat")))
        .expect("trial reads")
        .log
}

const WALK: &str = "2017-11-22-11-22-03";
const RUN: &str = "2017-11-22-11-44-47";

fn batch(log: &ImuLog, det: &Detector, gamma: &Threshold, cfg: &EkfConfig) -> Trajectory {
    let zv = decide(&det.try_statistic(log).unwrap(), gamma).unwrap();
    ekf::run(log, &zv, cfg).unwrap()
}

fn streamed(log: &ImuLog, zv: ZvSource<'_>, cfg: &EkfConfig) -> Trajectory {
    let mut s = InsStream::new(*cfg, zv, "trial").unwrap();
    let mut out = StateBlock::default();
    let lag = s.nominal_lag_samples();
    for k in 0..log.len() {
        s.push(log.t()[k], log.accel()[k], log.gyro()[k], None, &mut out)
            .unwrap();
        // constant memory: only the lag (and the first state's alignment) is held
        assert!(s.pending() <= lag + 402, "{} pending at {k}", s.pending());
    }
    let sum = s.finish(&mut out).unwrap();
    assert_eq!(sum.samples, log.len());
    Trajectory {
        t: out.t,
        states: out.states,
    }
}

fn assert_same(a: &Trajectory, b: &Trajectory, what: &str) {
    assert_eq!(a.t, b.t, "{what}");
    assert_eq!(a.states.len(), b.states.len(), "{what}");
    for (k, (x, y)) in a.states.iter().zip(&b.states).enumerate() {
        assert!(x == y, "{what}: state {k} differs: {x:?} vs {y:?}");
    }
}

#[test]
fn fixed_thresholds_every_detector_and_preset_bit_for_bit() {
    let log = trial(WALK);
    let cases = [
        (Detector::paper(), 1e7, EkfConfig::footmark()),
        // pyshoe's preset takes its step from the whole file's rate (1 / round(rate)),
        // which the stream refuses (below): the same filter with that step given
        (
            Detector::pyshoe(),
            2.75e6,
            EkfConfig {
                dt: ekf::DtSource::Fixed(ekf::nominal_period_s(&log)),
                ..EkfConfig::pyshoe()
            },
        ),
        (Detector::paper(), 1e8, EkfConfig::paper()),
        (
            Detector::paper().with_kind(DetectorKind::Ared),
            0.1,
            EkfConfig::footmark(),
        ),
        (
            Detector {
                mode: WindowMode::Block,
                window: 7,
                ..Detector::paper().with_kind(DetectorKind::Amvd)
            },
            0.5,
            EkfConfig::footmark(),
        ),
    ];
    let zv = ZvSource::Detect {
        detector: Detector::pyshoe(),
        threshold: StreamThreshold::Fixed(2.75e6),
    };
    assert!(matches!(
        InsStream::new(EkfConfig::pyshoe(), zv, "trial"),
        Err(footmark_ins::stream::StreamError::NeedsWholeRecording)
    ));
    let nominal = EkfConfig {
        dt: ekf::DtSource::Fixed(ekf::nominal_period_s(&log)),
        ..EkfConfig::pyshoe()
    };
    assert!(
        batch(
            &log,
            &Detector::pyshoe(),
            &Threshold::Fixed(2.75e6),
            &nominal
        )
        .states
            == batch(
                &log,
                &Detector::pyshoe(),
                &Threshold::Fixed(2.75e6),
                &EkfConfig::pyshoe()
            )
            .states,
        "the nominal-rate step is 1 / the file's rate"
    );
    for (det, g, cfg) in cases {
        let want = batch(&log, &det, &Threshold::Fixed(g), &cfg);
        let got = streamed(
            &log,
            ZvSource::Detect {
                detector: det,
                threshold: StreamThreshold::Fixed(g),
            },
            &cfg,
        );
        assert_same(&got, &want, &format!("{det:?} gamma {g}"));
    }
}

/// A walk/run classifier trained on the first halves of two real trials.
fn model() -> Model {
    let spec = FeatureSpec {
        kind: FeatureKind::Paper,
        window: WindowConfig::paper(200.0).unwrap(),
    };
    let p = PaperProtocol {
        crop: 1000,
        windows_per_half: 60,
    };
    let mut x = FeatureMatrix::new(spec.dim());
    let mut y = Vec::new();
    for (c, name) in [WALK, RUN].into_iter().enumerate() {
        let log = trial(name);
        let (tr, _) = p.split(log.len(), spec.window.k, name).unwrap();
        x.append(&spec.extract(&log, &tr));
        y.extend(std::iter::repeat_n(c, tr.len()));
    }
    let params = SvmParams {
        gamma: 1.0 / spec.dim() as f64,
        ..SvmParams::default()
    };
    Model::train(vec!["walk".into(), "run".into()], spec, &x, &y, &params).unwrap()
}

#[test]
fn adaptive_threshold_bit_for_bit_with_its_lag() {
    let m = model();
    let cfg = EkfConfig::footmark();
    let det = Detector::paper();
    let mut both = 0;
    for name in [WALK, RUN, "2018-02-09-11-16-53"] {
        let log = trial(name);
        for (hop, w_s) in [(40, 15), (1, 3), (33, 0)] {
            let p = AdaptiveThreshold {
                gamma_walk: 2e7,
                gamma_run: 2e8,
                filter: MeanFilter {
                    w_s,
                    threshold: 0.2,
                },
                hop,
                walk_class: "walk".into(),
            };
            let sched = AdaptiveSchedule::compute(&m, &log, &p, name).unwrap();
            let runs = sched.sample_run.iter().filter(|&&r| r).count();
            both += usize::from(runs > 0 && runs < log.len());
            let want = batch(&log, &det, &Threshold::PerSample(sched.gamma), &cfg);
            let zv = ZvSource::Detect {
                detector: det,
                threshold: StreamThreshold::Adaptive {
                    model: &m,
                    params: p.clone(),
                },
            };
            let mut s = InsStream::new(cfg, zv, name).unwrap();
            let lag = s.nominal_lag_samples();
            assert_eq!(
                lag,
                100 + w_s * hop + hop.div_ceil(2),
                "K/2 + w_s hop + hop/2"
            );
            let mut out = StateBlock::default();
            for k in 0..log.len() {
                s.push(log.t()[k], log.accel()[k], log.gyro()[k], None, &mut out)
                    .unwrap();
            }
            let sum = s.finish(&mut out).unwrap();
            assert!(sum.lag_max_live_samples <= lag + 400, "{sum:?}");
            let got = Trajectory {
                t: out.t,
                states: out.states,
            };
            assert_same(
                &got,
                &want,
                &format!("{name} hop {hop} w_s {w_s} ({runs} run)"),
            );
        }
    }
    assert!(both > 0, "no trial switched between the thresholds");
}

#[test]
fn run_csv_in_small_blocks_writes_the_batch_bytes() {
    let log = trial(WALK);
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("walk.csv");
    let mut text = String::from("t,ax,ay,az,gx,gy,gz\n");
    for k in 0..log.len() {
        let (a, w) = (log.accel()[k], log.gyro()[k]);
        text.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            log.t()[k],
            a.x,
            a.y,
            a.z,
            w.x,
            w.y,
            w.z
        ));
    }
    std::fs::write(&csv, text).unwrap();
    let cfg = EkfConfig::footmark();
    let det = Detector::paper();
    let want = batch(&log, &det, &Threshold::Fixed(1e7), &cfg);
    let want_path = d.path().join("want.csv");
    write_trajectory_csv(&want_path, &want).unwrap();
    for block in [1, 1000, 1 << 16, 1 << 30] {
        let out = d.path().join("got.csv");
        let ((), rows) = footmark_io::write_trajectory_blocks(&out, |sink| {
            run_csv(
                &csv,
                &CsvRun {
                    block_bytes: block,
                    ..CsvRun::default()
                },
                cfg,
                ZvSource::Detect {
                    detector: det,
                    threshold: StreamThreshold::Fixed(1e7),
                },
                sink,
            )
            .map(|s| assert_eq!(s.ins.samples, log.len()))
        })
        .unwrap();
        assert_eq!(rows, log.len());
        assert!(
            std::fs::read(&out).unwrap() == std::fs::read(&want_path).unwrap(),
            "blocks of {block} bytes"
        );
    }
}

/// The automatic threshold of `stat` streamed ([`AutoStream`]: time stamps and statistic
/// values pushed as they come), bits of every threshold.
fn auto_streamed(log: &ImuLog, stat: &[f64]) -> Vec<f64> {
    let mut s = AutoStream::new(AutoThreshold::default()).unwrap();
    let mut out = Vec::new();
    for (k, &t) in log.t().iter().enumerate() {
        s.push_time(t, &mut out).unwrap();
        s.push_statistic(stat[k], &mut out);
    }
    s.finish(&mut out).unwrap();
    out
}

#[test]
fn automatic_threshold_streamed_bit_for_bit_on_every_trial() {
    let trials = footmark_testdata::pyshoe_vicon_trials().expect("FOOTMARK_SHARED data");
    assert_eq!(trials.len(), 44, "the 44 vicon trials");
    for path in &trials {
        let log = read_pyshoe_mat(path).unwrap().log;
        let name = path.display().to_string();
        // the early rate sizes the same window as the whole file's median rate: the
        // batch thresholds (and vicon-eval --gamma auto) are unchanged by the definition
        let a = AutoThreshold::default();
        let rate = auto_rate_hz(log.t());
        assert_eq!(
            a.window_samples(rate),
            a.window_samples(log.rate_hz()),
            "{name}: {rate} Hz vs {} Hz",
            log.rate_hz()
        );
        for det in [Detector::paper(), Detector::pyshoe()] {
            let stat = det.try_statistic(&log).unwrap();
            let want = a.thresholds(&stat, rate).unwrap();
            let got = auto_streamed(&log, &stat);
            assert_eq!(got.len(), want.len(), "{name}");
            for (k, (x, y)) in got.iter().zip(&want).enumerate() {
                assert_eq!(x.to_bits(), y.to_bits(), "{name} {det:?}: sample {k}");
            }
        }
    }
}

#[test]
fn automatic_threshold_ins_streamed_bit_for_bit() {
    let cfg = EkfConfig::footmark();
    let det = Detector::paper();
    for name in [WALK, RUN] {
        let full = trial(name);
        // the whole trial, and a head shorter than the rate's periods (rate known only at
        // the end of the input)
        for log in [full.clone(), full.slice(0..700).unwrap()] {
            let stat = det.try_statistic(&log).unwrap();
            let gamma = AutoThreshold::default()
                .thresholds(&stat, auto_rate_hz(log.t()))
                .unwrap();
            let want = batch(&log, &det, &Threshold::PerSample(gamma), &cfg);
            let zv = ZvSource::Detect {
                detector: det,
                threshold: StreamThreshold::Auto(AutoThreshold::default()),
            };
            let mut s = InsStream::new(cfg, zv, name).unwrap();
            let mut out = StateBlock::default();
            let mut steady = 0;
            for k in 0..log.len() {
                s.push(log.t()[k], log.accel()[k], log.gyro()[k], None, &mut out)
                    .unwrap();
                // constant memory: until the rate is known, its samples; then the lag
                assert!(
                    s.pending() <= AUTO_RATE_PERIODS + 1 + 402,
                    "{} pending at {k}",
                    s.pending()
                );
                if k > 2 * (AUTO_RATE_PERIODS + 402) {
                    // W - 1 = 4, and w - 1 - w/2 = 99 at 200 Hz
                    assert_eq!(s.nominal_lag_samples(), 4 + 99);
                    assert!(s.pending() <= 4 + 99 + 1, "{} pending at {k}", s.pending());
                    steady += 1;
                }
            }
            let sum = s.finish(&mut out).unwrap();
            assert_eq!(sum.samples, log.len());
            if log.len() == full.len() {
                assert!(steady > 1000, "{name}: {steady} samples in steady state");
                assert!(
                    sum.lag_max_live_samples <= AUTO_RATE_PERIODS + 402,
                    "{sum:?}"
                );
            }
            let got = Trajectory {
                t: out.t,
                states: out.states,
            };
            assert_same(&got, &want, &format!("{name}, {} samples", log.len()));
        }
    }
}
