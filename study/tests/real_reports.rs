//! Reports of real studies, end to end: a footprint campaign of the 44 shared Vicon trials
//! (FOOTMARK_SHARED; fails when the data are missing) and a loop campaign of simulated
//! out-and-back walks, each benchmarked, written as `bench` writes it, collected from its
//! folder and reported; every figure present, its data equal to results.json, and every
//! character of report.pdf inside its page and over no other text.

use footmark_benchmark::campaign::Campaign;
use footmark_benchmark::footprints::{footprints_csv, footprints_from_truth, TruthStanceOptions};
use footmark_benchmark::run::{run_loaded, write_results, CampaignResult, RunOptions};
use footmark_benchmark::SimulatedCampaign;
use footmark_io::{read_trajectory, TrajReadOptions};
use footmark_reports::pdf::{text_layout_faults, text_positions};
use footmark_reports::report::{write_report, ReportOutput};
use footmark_study::collect::collect;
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
