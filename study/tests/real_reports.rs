//! Reports of real studies, end to end: a footprint campaign of the 44 shared Vicon trials
//! (FOOTMARK_SHARED; fails when the data are missing) and a loop campaign of simulated
//! out-and-back walks, each benchmarked, written as `bench` writes it, collected from its
//! folder and reported; `vicon-eval` runs and `footmark score` results on shared Vicon
//! trials, written as those commands write them, and a folder holding both; every figure
//! present, its data equal to the result files, and every character of report.pdf inside
//! its page and over no other text.

use footmark_benchmark::campaign::Campaign;
use footmark_benchmark::footprints::{footprints_csv, footprints_from_truth, TruthStanceOptions};
use footmark_benchmark::run::{run_loaded, write_results, CampaignResult, RunOptions};
use footmark_io::{read_trajectory, TrajReadOptions};
use footmark_reports::pdf::{text_layout_faults, text_positions};
use footmark_reports::report::{write_report, ReportOutput};
use footmark_study::collect::collect;
use footmark_study::simulated_campaign::SimulatedCampaign;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn opts() -> RunOptions {
    RunOptions {
        progress: false,
        ..RunOptions::default()
    }
}

/// The footprint campaign of the 44 Vicon trials in `dir` (footprints from each trial's
/// own Vicon foot speed).
fn footprint_manifest(dir: &Path) -> PathBuf {
    let v = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    assert!(v.is_dir(), "{} missing (set FOOTMARK_SHARED)", v.display());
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
        "format = \"footmark-campaign\"\nversion = 1\nname = \"Vicon footprints\"\n\n[defaults]\nground_truth = \"footprints\"\ndetector = \"pyshoe\"\nekf = \"pyshoe\"\n\n[[subjects]]\nid = \"vicon\"\ngamma_walk = 3e6\ngamma_run = 1e7\n\n",
    );
    for m in &mats {
        let id = m.file_stem().unwrap().to_string_lossy().to_string();
        let truth = read_trajectory(m, &TrajReadOptions::default()).unwrap();
        let fps = footprints_from_truth(
            &truth.traj.t,
            &truth.traj.positions(),
            &TruthStanceOptions::default(),
        );
        std::fs::write(
            dir.join(format!("footprints/{id}.csv")),
            footprints_csv(&fps),
        )
        .unwrap();
        let motion = match labels.get(id.as_str()) {
            Some(&"walk") => "walking",
            Some(&"run") => "running",
            _ => "run_walk",
        };
        toml.push_str(&format!(
            "[[trials]]\nid = \"{id}\"\nsubject = \"vicon\"\nmotion = \"{motion}\"\nimu = \"{}\"\nfootprints = \"footprints/{id}.csv\"\n\n",
            m.display()
        ));
    }
    toml.push_str("[[variants]]\nname = \"pyshoe_detector_gamma_3e6\"\ngamma = 3e6\n\n[[variants]]\nname = \"pyshoe_detector_gamma_1e7_long_name\"\ngamma = 1e7\n");
    let p = dir.join("campaign.toml");
    std::fs::write(&p, toml).unwrap();
    p
}

/// A loop campaign of the simulated hallway's out-and-back trials (they stand 5 s at the
/// start and at the end) in `dir`.
fn loop_manifest(dir: &Path) -> PathBuf {
    let sim = SimulatedCampaign {
        subjects: 1,
        seed: 2017,
        trials_per_kind: 1,
    };
    let src = dir.join("sim");
    let c = Campaign::load(&sim.write(&src).unwrap()).unwrap();
    let s = &c.subjects["1"];
    let mut text = format!(
        "format = \"footmark-campaign\"\nversion = 1\nname = \"simulated loops\"\n\n[defaults]\nground_truth = \"loop\"\nroute_length_m = 140.0\n\n[[subjects]]\nid = \"1\"\ngamma_walk = {:?}\ngamma_run = {:?}\nmodel = \"{}\"\n",
        s.gamma_walk,
        s.gamma_run,
        s.model.as_ref().unwrap().display()
    );
    for t in &c.trials {
        text.push_str(&format!(
            "\n[[trials]]\nid = \"{}\"\nsubject = \"1\"\nmotion = \"{}\"\nimu = \"{}\"\n",
            t.id,
            t.motion.name(),
            t.imu.display()
        ));
    }
    let p = dir.join("loops.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// bench, then report on the bench folder; returns the result and the report.
fn bench_and_report(manifest: &Path, dir: &Path) -> (CampaignResult, ReportOutput) {
    let c = Campaign::load(manifest).unwrap();
    let r = run_loaded(&c, &opts()).unwrap();
    let bench = dir.join("bench");
    write_results(&r, &bench).unwrap();
    let collected = collect(&bench).unwrap();
    let out = write_report(&collected.input, &dir.join("report"), 1.0).unwrap();
    (r, out)
}

/// Every character of report.pdf lies inside its page and over no other character.
fn check_pdf_text(out: &ReportOutput) {
    let pdf = std::fs::read(&out.pdf).unwrap();
    let (boxes, chars) = text_positions("report.pdf", &pdf).unwrap();
    assert_eq!(boxes.len(), out.pages);
    assert!(chars.len() > 1000, "{} characters", chars.len());
    let faults = text_layout_faults(&boxes, &chars, 0.3);
    assert!(
        faults.is_empty(),
        "{} faults: {:#?}",
        faults.len(),
        &faults[..faults.len().min(20)]
    );
}

fn figure<'a>(out: &'a ReportOutput, name: &str) -> &'a footmark_reports::report::FigureFiles {
    out.figures
        .iter()
        .find(|f| f.figure.name == name)
        .unwrap_or_else(|| {
            panic!(
                "no figure {name}; figures: {:?}",
                out.figures
                    .iter()
                    .map(|f| &f.figure.name)
                    .collect::<Vec<_>>()
            )
        })
}

#[test]
fn report_of_the_vicon_footprint_campaign_has_every_figure() {
    let d = tempfile::tempdir().unwrap();
    let manifest = footprint_manifest(d.path());
    let t0 = std::time::Instant::now();
    let (r, out) = bench_and_report(&manifest, d.path());
    eprintln!(
        "bench + report of the 44-trial footprint campaign: {:.1} s (debug build), {} pages",
        t0.elapsed().as_secs_f64(),
        out.pages
    );
    // a top-down figure per trial, error growth and CDF; no closure bars (no closure)
    for t in &r.trials {
        let f = figure(&out, &format!("footprints_Vicon_footprints_trial_{}", t.id));
        for v in &r.variants {
            assert!(
                f.figure.svg.contains(&v.name),
                "{}: legend lacks {}",
                t.id,
                v.name
            );
        }
        assert!(f.figure.svg.contains("footprints"));
    }
    figure(&out, "footprints_Vicon_footprints_error_vs_distance");
    figure(&out, "footprints_Vicon_footprints_error_cdf");
    assert_eq!(out.figures.len(), 44 + 2);
    assert_eq!(
        out.missing
            .iter()
            .filter(|m| m.contains("closure bars"))
            .count(),
        1,
        "{:?}",
        out.missing
    );
    // the figures' data are results.json's: the CDF holds every footprint error
    let json: CampaignResult =
        serde_json::from_slice(&std::fs::read(d.path().join("bench/results.json")).unwrap())
            .unwrap();
    let figs = footmark_study::study_figures::campaign_figures(&json);
    let cdf = figs.cdf_data();
    for (j, v) in json.variants.iter().enumerate() {
        let mut e: Vec<f64> = json
            .trials
            .iter()
            .filter_map(|t| t.variants[j].footprint_scores.first())
            .flat_map(|s| &s.footprints)
            .map(|f| f.error_m)
            .collect();
        e.sort_by(f64::total_cmp);
        assert_eq!(cdf[j], e, "{}", v.name);
    }
    for (t, ft) in json.trials.iter().zip(&figs.trials) {
        let truth: Vec<[f64; 2]> = t.footprints.iter().map(|f| [f.p.x, f.p.y]).collect();
        assert_eq!(ft.truth, truth);
        for (v, fv) in t.variants.iter().zip(&ft.variants) {
            assert_eq!(fv.track_xy, v.track_xy);
            let n = v.footprint_scores.first().map_or(0, |s| s.footprints.len());
            assert_eq!(fv.points.len(), n);
        }
    }
    // tables: Table II of the footprint metric, per-trial scores, findings in words
    let names: Vec<&str> = out.tables.iter().map(|t| t.name.as_str()).collect();
    assert!(names.contains(&"table2_footprint_mean_error"), "{names:?}");
    assert!(
        names.contains(&"footprints_Vicon_footprints_trials"),
        "{names:?}"
    );
    assert!(
        names.contains(&"footprints_Vicon_footprints_findings"),
        "{names:?}"
    );
    let findings = std::fs::read_to_string(
        d.path()
            .join("report/tables/footprints_Vicon_footprints_findings.csv"),
    )
    .unwrap();
    assert!(
        findings.contains("has the lowest mean mean error at the footprints"),
        "{findings}"
    );
    assert!(findings.contains("footprints ("), "{findings}");
    let html = std::fs::read_to_string(&out.index_html).unwrap();
    for f in &out.figures {
        assert!(html.contains(&format!("figures/{}.svg", f.figure.name)));
    }
    check_pdf_text(&out);
}

#[test]
fn report_of_a_loop_campaign_has_every_figure() {
    let d = tempfile::tempdir().unwrap();
    let manifest = loop_manifest(d.path());
    let (r, out) = bench_and_report(&manifest, d.path());
    assert!(r.trials.iter().all(|t| t.error.is_none()));
    for t in &r.trials {
        figure(&out, &format!("loop_simulated_loops_trial_{}", t.id));
    }
    figure(&out, "loop_simulated_loops_error_vs_distance");
    figure(&out, "loop_simulated_loops_error_cdf");
    let bars = figure(&out, "loop_simulated_loops_closures");
    assert!(bars.figure.caption.contains("% of the route length"));
    assert!(
        out.missing.iter().all(|m| !m.contains("closure bars")),
        "{:?}",
        out.missing
    );
    // the bars are the loop closures in % of the route of results.json
    let figs = footmark_study::study_figures::campaign_figures(&r);
    let (data, pct) = figs.bar_data();
    assert!(pct);
    assert_eq!(data.len(), r.trials.len());
    for (row, t) in data.iter().zip(&r.trials) {
        assert_eq!(row.0, t.id);
        for (x, v) in row.1.iter().zip(&t.variants) {
            assert_eq!(*x, Some(v.loop_score.as_ref().unwrap().loop_closure_pct));
        }
    }
    let names: Vec<&str> = out.tables.iter().map(|t| t.name.as_str()).collect();
    assert!(names.contains(&"table2_loop_closure_error"), "{names:?}");
    assert!(
        names.contains(&"loop_simulated_loops_findings"),
        "{names:?}"
    );
    check_pdf_text(&out);
}

/// Four shared Vicon trials (the first two walking and the first two running ones of
/// labels.csv) in `dir/vicon4`, with a labels.csv naming them.
fn vicon_subset(dir: &Path) -> (PathBuf, Vec<(String, String)>) {
    let v = footmark_testdata::shared_dir().join("data/pyshoe-vicon");
    assert!(v.is_dir(), "{} missing (set FOOTMARK_SHARED)", v.display());
    let labels = std::fs::read_to_string(v.join("labels.csv")).unwrap();
    let mut picked: Vec<(String, String)> = Vec::new();
    for m in ["walk", "run"] {
        let of: Vec<(String, String)> = labels
            .lines()
            .skip(1)
            .filter_map(|l| l.split_once(','))
            .filter(|(_, x)| x.trim() == m)
            .take(2)
            .map(|(n, x)| (n.to_string(), x.trim().to_string()))
            .collect();
        assert_eq!(of.len(), 2, "{m}");
        picked.extend(of);
    }
    let sub = dir.join("vicon4");
    std::fs::create_dir_all(&sub).unwrap();
    let mut csv = String::from("trial,motion\n");
    for (n, m) in &picked {
        std::fs::copy(v.join(format!("{n}.mat")), sub.join(format!("{n}.mat"))).unwrap();
        csv.push_str(&format!("{n},{m}\n"));
    }
    std::fs::write(sub.join("labels.csv"), csv).unwrap();
    (sub, picked)
}

/// Two `vicon-eval` runs of the subset (stored flags; one fixed gamma), written as
/// `vicon-eval --json > FILE` writes them.
fn vicon_eval_runs(trials: &Path, out: &Path) -> Vec<footmark_study::vicon::ViconEvalResult> {
    use footmark_ins::spec::{InsSpec, ThresholdSpec};
    use footmark_study::vicon::{evaluate, ViconEvalConfig};
    std::fs::create_dir_all(out).unwrap();
    let mut rs = Vec::new();
    for (file, threshold) in [
        (
            "a_stored.json",
            ThresholdSpec::StoredFlags("zv_shoe_opt".into()),
        ),
        ("b_fixed.json", ThresholdSpec::Fixed(3e7)),
    ] {
        let c = ViconEvalConfig {
            dir: trials.to_path_buf(),
            spec: InsSpec {
                detector: footmark_ins::detect::Detector::pyshoe(),
                threshold,
                ..InsSpec::default()
            },
            tuning: None,
        };
        let r = evaluate(&c, &footmark_study::inputs::QuietInputs::default()).unwrap();
        let json = footmark_study::results::to_json(&r).unwrap();
        std::fs::write(out.join(file), serde_json::to_string_pretty(&json).unwrap()).unwrap();
        rs.push(r);
    }
    rs
}

#[test]
fn report_of_vicon_eval_runs_has_every_figure() {
    use footmark_study::results::{read_result, ResultFile};
    let d = tempfile::tempdir().unwrap();
    let (trials, picked) = vicon_subset(d.path());
    let results = d.path().join("results");
    let runs = vicon_eval_runs(&trials, &results);
    // a bench folder's results too: one folder of several kinds of results
    let loops = run_loaded(&Campaign::load(&loop_manifest(d.path())).unwrap(), &opts()).unwrap();
    write_results(&loops, &results).unwrap();
    let out = write_report(
        &collect(&results).unwrap().input,
        &d.path().join("report"),
        1.0,
    )
    .unwrap();
    let labels: Vec<String> = runs
        .iter()
        .map(|r| r.zero_velocity.label().unwrap())
        .collect();
    assert_eq!(labels, ["stored zv_shoe_opt", "shoe, γ 3e7"]);
    let prefix = "dense_vicon-eval_vicon4";
    for (n, _) in &picked {
        let f = figure(&out, &format!("{prefix}_trial_{n}"));
        for l in &labels {
            assert!(f.figure.svg.contains(l.as_str()), "{n}: legend lacks {l}");
        }
        assert!(f.figure.svg.contains("Vicon truth"), "{n}");
    }
    figure(&out, &format!("{prefix}_error_vs_distance"));
    figure(&out, &format!("{prefix}_error_cdf"));
    for t in &loops.trials {
        figure(&out, &format!("loop_simulated_loops_trial_{}", t.id));
    }
    figure(&out, "loop_simulated_loops_closures");
    // absent: only the closure bars (no loop or end point in a dense study) and the parts
    // of other kinds of study
    assert!(
        out.missing
            .iter()
            .all(|m| !m.contains("vicon-eval") || m.starts_with("closure bars of vicon-eval")),
        "{:?}",
        out.missing
    );
    // the figures' data are the result files': read back as the report reads them
    let mut back = Vec::new();
    for f in ["a_stored.json", "b_fixed.json"] {
        match read_result(&results.join(f)).unwrap() {
            Some(ResultFile::ViconEval(r)) => back.push(*r),
            other => panic!("{f}: {other:?}"),
        }
    }
    assert_eq!(back, runs);
    let figs = footmark_study::study_figures::vicon_figures(
        &labels.iter().cloned().zip(back.iter()).collect::<Vec<_>>(),
    );
    assert_eq!(figs.len(), 1);
    let s = &figs[0];
    let cdf = s.cdf_data();
    for (j, r) in back.iter().enumerate() {
        assert_eq!(r.trials.len(), 4, "{}", labels[j]);
        let mut e: Vec<f64> = (r.trials.iter())
            .flat_map(|t| &t.track.as_ref().unwrap().points)
            .map(|p| p.error_m)
            .collect();
        e.sort_by(f64::total_cmp);
        assert!(e.len() > 4 * 20, "{} points", e.len());
        assert_eq!(cdf[j], e, "{}", labels[j]);
        for (t, st) in r.trials.iter().zip(&s.trials) {
            let tr = t.track.as_ref().unwrap();
            assert_eq!(st.id, t.name);
            assert_eq!(st.variants[j].track_xy, tr.estimate_xy);
            assert_eq!(
                st.truth_track,
                back[0]
                    .trials
                    .iter()
                    .find(|x| x.name == t.name)
                    .unwrap()
                    .track
                    .as_ref()
                    .unwrap()
                    .truth_xy
            );
            // pyshoe's alignment starts both at the origin; each error is the distance
            // of the two (rounded) positions; one point per spacing of the truth's path
            assert_eq!(tr.points[0].distance_m, 0.0);
            assert!(tr.points[0].error_m < 1e-3, "{:?}", tr.points[0]);
            for w in tr.points.windows(2) {
                let k = |d: f64| (d / tr.step_m).floor();
                assert!(k(w[1].distance_m) > k(w[0].distance_m), "{w:?}");
            }
            for p in &tr.points {
                let d = ((p.estimate[0] - p.truth[0]).powi(2)
                    + (p.estimate[1] - p.truth[1]).powi(2))
                .sqrt();
                assert!((d - p.error_m).abs() < 2e-4, "{p:?}");
            }
            let motion = if t.motion.as_deref() == Some("walk") {
                "walking"
            } else {
                "running"
            };
            assert_eq!(st.motion, motion);
        }
    }
    // tables: per-trial scores (= the result's ARMSE) and findings in words
    let names: Vec<&str> = out.tables.iter().map(|t| t.name.as_str()).collect();
    assert!(
        names.contains(&format!("{prefix}_trials").as_str()),
        "{names:?}"
    );
    let findings = std::fs::read_to_string(
        d.path()
            .join(format!("report/tables/{prefix}_findings.csv")),
    )
    .unwrap();
    for m in ["walking (2 trials)", "running (2 trials)"] {
        assert!(findings.contains(m), "{findings}");
    }
    assert!(
        findings.contains("has the lowest mean 2D ARMSE"),
        "{findings}"
    );
    let trials_csv =
        std::fs::read_to_string(d.path().join(format!("report/tables/{prefix}_trials.csv")))
            .unwrap();
    for (r, l) in back.iter().zip(&labels) {
        for t in &r.trials {
            let row = trials_csv
                .lines()
                .find(|x| x.starts_with(&t.name) && x.contains(l.as_str()))
                .unwrap_or_else(|| panic!("no row {} {l}: {trials_csv}", t.name));
            assert!(
                row.contains(&format!("{}", t.armse_2d)),
                "{row} {}",
                t.armse_2d
            );
        }
    }
    for ext in ["md", "tex"] {
        assert!(d
            .path()
            .join(format!("report/tables/{prefix}_trials.{ext}"))
            .is_file());
    }
    let html = std::fs::read_to_string(&out.index_html).unwrap();
    for f in &out.figures {
        assert!(html.contains(&format!("figures/{}.svg", f.figure.name)));
    }
    check_pdf_text(&out);
}

/// `footmark score --json` of the INS (pyshoe detector, gamma `g`, footmark EKF) on the
/// Vicon trial `mat` against the trial's own truth (planar alignment), as the command
/// builds it: the estimate named `ins_<g>.csv`.
fn score_result(mat: &Path, g: f64) -> footmark_benchmark::single::ScoreReport {
    use footmark_benchmark::dense::{score_dense, DenseOptions};
    use footmark_benchmark::single::{ScoreReport, TrajectorySource};
    use footmark_ins::detect::{decide, Detector, Threshold};
    let trial = footmark_io::read_pyshoe_mat(mat).unwrap();
    let stat = Detector::pyshoe().statistic(&trial.log).unwrap();
    let zv = decide(&stat, &Threshold::Fixed(g)).unwrap();
    let est =
        footmark_ins::ekf::run(&trial.log, &zv, &footmark_ins::ekf::EkfConfig::footmark()).unwrap();
    let truth = read_trajectory(mat, &TrajReadOptions::default()).unwrap();
    let src = |path: String, t: &footmark_core::Trajectory, format: &str| TrajectorySource {
        path,
        format: format.into(),
        frame: "z-up".into(),
        samples: t.len(),
        time_source: "t".into(),
        span_s: [t.t[0], t.t[t.len() - 1]],
    };
    let s = score_dense(&est, true, &truth.traj, false, &DenseOptions::default()).unwrap();
    let mut r = ScoreReport::new(src(format!("est/ins_{g:e}.csv"), &est, "csv"));
    r.set_dense(src(mat.display().to_string(), &truth.traj, "mat"), s);
    r
}

#[test]
fn report_of_score_results_and_vicon_eval_in_one_folder() {
    use footmark_study::results::{read_result, ResultFile};
    let d = tempfile::tempdir().unwrap();
    let (trials, picked) = vicon_subset(d.path());
    let results = d.path().join("results");
    // a vicon-eval run and, for two trials (one walking, one running), two scorings
    let runs = vicon_eval_runs(&trials, &results);
    std::fs::remove_file(results.join("b_fixed.json")).unwrap();
    let mut written = Vec::new();
    for (n, _) in [&picked[0], &picked[2]] {
        for g in [3e6, 3e7] {
            let r = score_result(&trials.join(format!("{n}.mat")), g);
            let f = results.join(format!("score_{n}_{g:e}.json"));
            std::fs::write(&f, serde_json::to_string_pretty(&r).unwrap()).unwrap();
            written.push((f, r));
        }
    }
    let out = write_report(
        &collect(&results).unwrap().input,
        &d.path().join("report"),
        1.0,
    )
    .unwrap();
    // both studies: vicon-eval's and score's
    figure(&out, "dense_vicon-eval_vicon4_error_cdf");
    let variants = ["ins_3e6.csv", "ins_3e7.csv"];
    for (n, _) in [&picked[0], &picked[2]] {
        let f = figure(&out, &format!("dense_footmark_score_trial_{n}_mat"));
        for v in variants {
            assert!(f.figure.svg.contains(v), "{n}: legend lacks {v}");
        }
    }
    figure(&out, "dense_footmark_score_error_vs_distance");
    figure(&out, "dense_footmark_score_error_cdf");
    assert_eq!(
        (out.missing.iter())
            .filter(|m| m.starts_with("closure bars of"))
            .count(),
        2,
        "{:?}",
        out.missing
    );
    assert!(
        out.missing.iter().all(|m| !m.starts_with("tracks of")),
        "{:?}",
        out.missing
    );
    // the result files read back are what was written; the figures' data are theirs
    let mut back = Vec::new();
    for (f, r) in &written {
        match read_result(f).unwrap() {
            Some(ResultFile::Score(b)) => {
                assert_eq!(b.track, r.track);
                // every serialised field reads back equal (the plot-only vectors are not
                // written)
                let (bd, rd) = (b.dense.as_ref().unwrap(), r.dense.as_ref().unwrap());
                assert_eq!(bd.transform, rd.transform);
                assert_eq!(bd.transform.rotation(), rd.transform.rotation());
                assert_eq!((bd.time, bd.rpe, bd.ape_3d), (rd.time, rd.rpe, rd.ape_3d));
                assert_eq!(bd.alignment_label, rd.alignment_label);
                assert_eq!((&b.estimate, &b.truth), (&r.estimate, &r.truth));
                assert_eq!(
                    b.dense.as_ref().unwrap().ape_2d,
                    r.dense.as_ref().unwrap().ape_2d
                );
                back.push(*b);
            }
            other => panic!("{}: {other:?}", f.display()),
        }
    }
    let refs: Vec<&footmark_benchmark::single::ScoreReport> = back.iter().collect();
    let figs = footmark_study::study_figures::score_figures(&refs);
    assert_eq!(figs.len(), 1);
    let s = &figs[0];
    assert_eq!(s.variants, variants);
    let cdf = s.cdf_data();
    for (j, v) in variants.iter().enumerate() {
        let mut e: Vec<f64> = (back.iter())
            .filter(|r| r.estimate.path.ends_with(v))
            .flat_map(|r| &r.track.as_ref().unwrap().points)
            .map(|p| p.error_m)
            .collect();
        e.sort_by(f64::total_cmp);
        assert!(e.len() > 40);
        assert_eq!(cdf[j], e, "{v}");
    }
    for r in &back {
        let t = s
            .trials
            .iter()
            .find(|t| r.truth.as_ref().unwrap().path.ends_with(&t.id))
            .unwrap();
        let tr = r.track.as_ref().unwrap();
        assert_eq!(t.truth_track, tr.truth_xy);
        let v = (t.variants.iter())
            .find(|v| r.estimate.path.ends_with(&v.variant))
            .unwrap();
        assert_eq!(v.track_xy, tr.estimate_xy);
        // every point's error is one the dense score counted: within its 2D APE range
        let ape = &r.dense.as_ref().unwrap().ape_2d;
        assert!(tr.points.iter().all(|p| p.error_m <= ape.max_m + 1e-6));
    }
    let findings = std::fs::read_to_string(
        d.path()
            .join("report/tables/dense_footmark_score_findings.csv"),
    )
    .unwrap();
    assert!(
        findings.contains("has the lowest mean 2D APE RMSE"),
        "{findings}"
    );
    let names: Vec<&str> = out.tables.iter().map(|t| t.name.as_str()).collect();
    assert!(names.contains(&"dense_footmark_score_trials"), "{names:?}");
    assert!(
        names.contains(&"dense_vicon-eval_vicon4_trials"),
        "{names:?}"
    );
    let html = std::fs::read_to_string(&out.index_html).unwrap();
    for f in &out.figures {
        assert!(html.contains(&format!("figures/{}.svg", f.figure.name)));
    }
    assert_eq!(runs.len(), 2);
    check_pdf_text(&out);

    // a version-1 score file (no track) still reads: its scores and findings, and its
    // figures listed absent with the reason
    let old = d.path().join("old");
    std::fs::create_dir(&old).unwrap();
    let mut v1 = serde_json::to_value(&written[0].1).unwrap();
    v1["version"] = 1.into();
    v1.as_object_mut().unwrap().remove("track").unwrap();
    std::fs::write(old.join("score.json"), v1.to_string()).unwrap();
    let c = collect(&old).unwrap().input;
    assert_eq!(c.campaigns.len(), 1);
    assert_eq!(
        c.campaigns[0].absent,
        ["tracks of 1 score results (footmark score version 1 results hold no tracks: re-run footmark score for their figures)"]
    );
    let (figs, missing) = c.campaigns[0].render().unwrap();
    assert!(figs.is_empty());
    assert_eq!(missing.len(), 2, "{missing:?}");
    assert_eq!(c.campaigns[0].trials_table().unwrap().rows.len(), 1);
}
