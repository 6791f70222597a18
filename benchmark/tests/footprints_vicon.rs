//! Footprint ground truth on the 44 shared Vicon trials (FOOTMARK_SHARED; fails when the
//! data are missing): footprints from each trial's Vicon truth, a footprint campaign of
//! all trials, and its scores against the same trajectories scored densely.

use footmark_benchmark::campaign::Campaign;
use footmark_benchmark::dense::{score_dense, DenseAlignment, DenseOptions};
use footmark_benchmark::footprints::{
    footprints_csv, footprints_from_truth, positions_at_footprints, read_footprints, stances,
    TruthStanceOptions,
};
use footmark_benchmark::run::{run_loaded, write_results, RunOptions};
use footmark_benchmark::{FrameAlignment, Table2Metric};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{run as ekf_run, EkfConfig};
use footmark_io::{read_imu_checked, read_trajectory, CsvOptions, TrajReadOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn vicon_dir() -> PathBuf {
    let d = PathBuf::from(std::env::var("FOOTMARK_SHARED").unwrap_or_else(|_| "../shared".into()));
    let d = if d.is_relative() {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(d)
    } else {
        d
    };
    let v = d.join("data/pyshoe-vicon");
    assert!(v.is_dir(), "{} missing (set FOOTMARK_SHARED)", v.display());
    v
}

const GAMMAS: [(&str, f64); 2] = [("shoe_3e6", 3.0e6), ("shoe_1e7", 1.0e7)];

/// Writes footprints of every trial and the campaign manifest into `dir`; returns the
/// manifest and the trial files by id.
fn footprint_campaign(dir: &Path) -> (PathBuf, BTreeMap<String, PathBuf>) {
    let v = vicon_dir();
    let labels = std::fs::read_to_string(v.join("labels.csv")).unwrap();
    let labels: BTreeMap<&str, &str> = labels
        .lines()
        .skip(1)
        .filter_map(|l| l.split_once(','))
        .collect();
    let mut mats: Vec<PathBuf> = std::fs::read_dir(&v)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mat"))
        .collect();
    mats.sort();
    assert_eq!(mats.len(), 44);
    std::fs::create_dir_all(dir.join("footprints")).unwrap();
    let mut toml = String::from(
        "format = \"footmark-campaign\"\nversion = 1\nname = \"pyshoe Vicon, footprints\"\n\n[defaults]\nground_truth = \"footprints\"\ndetector = \"pyshoe\"\nekf = \"pyshoe\"\n\n[[subjects]]\nid = \"vicon\"\ngamma_walk = 3e6\ngamma_run = 1e7\n\n",
    );
    let mut files = BTreeMap::new();
    for m in &mats {
        let id = m.file_stem().unwrap().to_string_lossy().to_string();
        let truth = read_trajectory(m, &TrajReadOptions::default()).unwrap();
        let fps = footprints_from_truth(
            &truth.traj.t,
            &truth.traj.positions(),
            &TruthStanceOptions::default(),
        );
        assert!(fps.len() >= 4, "{id}: {} footprints", fps.len());
        let f = dir.join(format!("footprints/{id}.csv"));
        std::fs::write(&f, footprints_csv(&fps)).unwrap();
        let motion = match labels.get(id.as_str()) {
            Some(&"walk") => "walking",
            Some(&"run") => "running",
            _ => "run_walk",
        };
        toml.push_str(&format!(
            "[[trials]]\nid = \"{id}\"\nsubject = \"vicon\"\nmotion = \"{motion}\"\nimu = \"{}\"\nfootprints = \"footprints/{id}.csv\"\n\n",
            m.display()
        ));
        files.insert(id, m.clone());
    }
    for (name, g) in GAMMAS {
        toml.push_str(&format!(
            "[[variants]]\nname = \"{name}\"\ngamma = {g:e}\n\n"
        ));
    }
    let p = dir.join("campaign.toml");
    std::fs::write(&p, toml).unwrap();
    (p, files)
}

/// The footprint campaign of the 44 trials runs, and its scores relate to the dense
/// scores of the same trajectories as they must: the least-squares footprint alignment
/// (umeyama-2d) is at least as good at the footprints as the dense planar alignment's
/// transform, and at least as good as the causal one.
#[test]
fn footprint_campaign_of_the_vicon_trials_against_dense_scores() {
    let d = tempfile::tempdir().unwrap();
    let (manifest, files) = footprint_campaign(d.path());
    let c = Campaign::load(&manifest).unwrap();
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = run_loaded(&c, &opts).unwrap();
    write_results(&r, &d.path().join("out")).unwrap();
    assert_eq!(r.trials.len(), 44);
    assert_eq!(r.table2.metric, Table2Metric::FootprintMean);
    assert_eq!(r.table2_by_alignment.len(), 2);
    assert!(r.table2.alignment.starts_with("causal (footprint 0"));
    // a variant that never leaves zero velocity on a trial has no heading: it fails
    // there, alone, with that reason
    let failed: Vec<String> = r
        .trials
        .iter()
        .flat_map(|t| {
            t.variants.iter().filter_map(move |v| {
                v.error
                    .as_ref()
                    .map(|e| format!("{} {}: {e}", t.id, v.variant))
            })
        })
        .collect();
    assert!(failed.len() <= 4, "{failed:#?}");
    for f in &failed {
        assert!(
            f.contains("the trajectory does not move from footprint 0 to footprint 3"),
            "{f}"
        );
    }
    eprintln!("failed variant runs: {failed:#?}");

    let (mut fp_u, mut fp_c, mut dense, mut at_fp_dense) = (vec![], vec![], vec![], vec![]);
    let (mut missed, mut total, mut extra) = (0usize, 0usize, 0usize);
    let det = Detector::pyshoe();
    for t in &r.trials {
        let mat = &files[&t.id];
        let (log, _) = read_imu_checked(mat, &CsvOptions::default(), false).unwrap();
        let truth = read_trajectory(mat, &TrajReadOptions::default()).unwrap();
        let fps = read_footprints(&d.path().join(format!("footprints/{}.csv", t.id))).unwrap();
        let stat = det.statistic(&log).unwrap();
        for (j, (name, g)) in GAMMAS.iter().enumerate() {
            let v = &t.variants[j];
            assert_eq!(&v.variant, name);
            if v.error.is_some() {
                continue;
            }
            let (c_s, u_s) = (&v.footprint_scores[0], &v.footprint_scores[1]);
            assert_eq!(
                (c_s.alignment, u_s.alignment),
                (FrameAlignment::Causal, FrameAlignment::Umeyama2d)
            );
            assert_eq!(c_s.footprints.len(), fps.len());
            // the same trajectory, scored densely with the planar (yaw + translation) fit
            let zv = decide(&stat, &Threshold::Fixed(*g)).unwrap();
            let traj = ekf_run(&log, &zv, &EkfConfig::pyshoe()).unwrap();
            let ds = score_dense(
                &traj,
                false,
                &truth.traj,
                false,
                &DenseOptions {
                    alignment: DenseAlignment::Planar,
                    ..DenseOptions::default()
                },
            )
            .unwrap();
            // the dense fit's transform at the footprints: a planar rigid motion, so the
            // footprints' own least-squares fit cannot be worse there
            let at = positions_at_footprints(&traj, &stances(log.t(), &zv), &fps);
            let e2: Vec<f64> = at
                .iter()
                .zip(&fps)
                .map(|((p, _), f)| (ds.transform.apply(p).xy() - f.p.xy()).norm_squared())
                .collect();
            let rmse_dense_tf = (e2.iter().sum::<f64>() / e2.len() as f64).sqrt();
            assert!(
                u_s.rmse_m <= rmse_dense_tf + 1e-9,
                "{} {name}: footprint umeyama RMSE {} > {} under the dense planar transform",
                t.id,
                u_s.rmse_m,
                rmse_dense_tf
            );
            assert!(u_s.rmse_m <= c_s.rmse_m + 1e-9, "{} {name}", t.id);
            // and the in-stance flags agree with the trajectory's own stances
            let missed_here = at.iter().filter(|a| !a.1).count();
            assert_eq!(missed_here, c_s.missed_footprints, "{} {name}", t.id);
            fp_u.push(u_s.mean_error_m);
            fp_c.push(c_s.mean_error_m);
            dense.push(ds.ape_2d.mean_m);
            at_fp_dense.push(rmse_dense_tf);
            missed += c_s.missed_footprints;
            extra += c_s.extra_stances;
            total += c_s.footprints.len();
        }
    }
    let m = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    eprintln!(
        "44 trials x 2 variants: footprint mean error causal {:.3} m, umeyama-2d {:.3} m; dense planar APE mean {:.3} m; RMSE at the footprints under the dense transform {:.3} m; footprints in no stance {missed} of {total}; extra stances {extra}",
        m(&fp_c),
        m(&fp_u),
        m(&dense),
        m(&at_fp_dense)
    );
    // Table II's cells are the means of the trials' mean footprint errors
    let b = &r.table2_by_alignment[1];
    for (block, motion) in [
        (&b.walking, "walking"),
        (&b.running, "running"),
        (&b.run_walk, "run_walk"),
    ] {
        let ts: Vec<&_> = r
            .trials
            .iter()
            .filter(|t| t.motion.name() == motion)
            .collect();
        assert!(!ts.is_empty());
        for j in 0..2 {
            let mean = m(&ts
                .iter()
                .filter_map(|t| {
                    t.variants[j]
                        .footprint_scores
                        .get(1)
                        .map(|s| s.mean_error_m)
                })
                .collect::<Vec<_>>());
            assert!((block.errors_m[j].unwrap() - mean).abs() < 1e-12);
        }
    }
    // trials.csv and footprints.csv carry every score
    let csv = std::fs::read_to_string(d.path().join("out/trials.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 44 * 2 * 2 - failed.len());
    assert!(csv.lines().next().unwrap().contains("footprint_mean_m"));
    let fcsv = std::fs::read_to_string(d.path().join("out/footprints.csv")).unwrap();
    assert_eq!(fcsv.lines().count(), 1 + 2 * total);
}
