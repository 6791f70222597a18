//! pyshoe's hallway layout (processed_data.mat: imu, ts, gt, gt_idx) scored like the
//! project's own layout: a simulated walking trial written in both.

use footmark_benchmark::campaign::HALLWAY_VISITS;
use footmark_benchmark::{run_campaign, RunOptions};
use footmark_core::hallway::MARKERS as HALLWAY_MARKERS;
use footmark_io::{write_mat, MatValue};
use footmark_sim::{hallway_campaign, mocap_options, SimOptions};
use footmark_study::simulated_campaign::SimulatedCampaign;

#[test]
fn pyshoe_hallway_layout_scores_like_triggers() {
    let dir = tempfile::tempdir().unwrap();
    let sim = SimulatedCampaign {
        subjects: 1,
        seed: 5,
        trials_per_kind: 1,
    };
    let manifest = sim.write(dir.path()).unwrap();
    let opts = RunOptions {
        progress: false,
        tracks: false,
        ..RunOptions::default()
    };
    let own = run_campaign(&manifest, &opts).unwrap();
    // the same walking trial in pyshoe's layout: gt rows at the true marker passes
    let camp = hallway_campaign(1, 5);
    let spec = &camp.trials[0];
    let t = spec
        .simulate(&SimOptions {
            mocap: None,
            ..mocap_options()
        })
        .unwrap();
    let log = &t.log;
    let n = log.len();
    let mut imu = Vec::with_capacity(6 * n);
    for c in 0..3 {
        imu.extend(log.accel().iter().map(|a| a[c]));
    }
    for c in 0..3 {
        imu.extend(log.gyro().iter().map(|g| g[c]));
    }
    let idx: Vec<usize> = t
        .marker_pass_s
        .iter()
        .map(|&tp| log.t().partition_point(|&x| x < tp).min(n - 1))
        .collect();
    let m = idx.len();
    let mut gt = vec![0.0; 3 * m];
    for (k, &v) in t.marker_visits.iter().enumerate() {
        let p = HALLWAY_MARKERS[v as usize - 1];
        for c in 0..3 {
            gt[c * m + k] = p[c];
        }
    }
    let mat = dir.path().join("processed_data.mat");
    write_mat(
        &mat,
        &[
            (
                "imu",
                MatValue::Double {
                    rows: n,
                    cols: 6,
                    data: imu,
                },
            ),
            (
                "ts",
                MatValue::Double {
                    rows: 1,
                    cols: n,
                    data: log.t().to_vec(),
                },
            ),
            (
                "gt",
                MatValue::Double {
                    rows: m,
                    cols: 3,
                    data: gt,
                },
            ),
            (
                "gt_idx",
                MatValue::Int64 {
                    rows: 1,
                    cols: m,
                    data: idx.iter().map(|&i| i as i64).collect(),
                },
            ),
        ],
    )
    .unwrap();
    let text = std::fs::read_to_string(&manifest).unwrap();
    let head = text.split("\n[[trials]]").next().unwrap();
    let own_trial = &own.trials[0];
    let pm = dir.path().join("pyshoe.toml");
    std::fs::write(
        &pm,
        format!(
            "{head}\n[[trials]]\nid = \"pyshoe\"\nsubject = \"{}\"\nmotion = \"walking\"\nimu = \"processed_data.mat\"\nlayout = \"pyshoe-hallway\"\n",
            own_trial.subject
        ),
    )
    .unwrap();
    let r = run_campaign(&pm, &opts).unwrap();
    let tr = &r.trials[0];
    let ids: Vec<u32> = tr.visits.iter().map(|v| v.marker).collect();
    assert_eq!(ids, HALLWAY_VISITS.to_vec());
    for (v, &i) in tr.visits.iter().zip(&idx) {
        assert_eq!(v.t_s, log.t()[i]);
    }
    assert_eq!(own_trial.motion, footmark_benchmark::Motion::Walking);
    for (a, b) in tr.variants.iter().zip(&own_trial.variants) {
        let (ea, eb) = (
            a.scores[0].furthest_point_error_m,
            b.scores[0].furthest_point_error_m,
        );
        // same trajectory; only the visit times differ (exact pass vs a human trigger)
        assert!((ea - eb).abs() < 0.6, "{}: {ea} vs {eb}", a.variant);
        assert_eq!(a.scores[0].furthest_marker, 6);
    }
}
