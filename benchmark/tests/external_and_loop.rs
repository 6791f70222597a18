//! External trajectories as variants and loop-closure campaigns, on the simulated
//! hallway campaign (one subject, one trial per motion):
//! - footmark's own trajectory, written as footmark CSV and as TUM and fed back as
//!   external variants, scores bit for bit like the built-in variant, in every table;
//! - an external trajectory on a shifted clock gets its offset estimated back;
//! - a loop-closure campaign over the same out-and-back trials (IMU files without a time
//!   column, rate in the manifest): the truth fed back closes the loop, a truth with a
//!   known drift closes it by the drift, and footmark's variants are scored the same way.

use footmark_benchmark::loops::PercentOf;
use footmark_benchmark::run::run_loaded;
use footmark_benchmark::{write_results, Campaign, RunOptions, SimulatedCampaign, Table2Metric};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{run as ekf_run, EkfConfig};
use footmark_io::{read_imu_checked, write_trajectory_csv, write_trajectory_tum, CsvOptions};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The simulated campaign, written once per test binary.
fn simulated() -> &'static (tempfile::TempDir, PathBuf) {
    static SIM: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    SIM.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let sim = SimulatedCampaign {
            subjects: 1,
            seed: 2017,
            trials_per_kind: 1,
        };
        let manifest = sim.write(dir.path()).unwrap();
        (dir, manifest)
    })
}

fn opts() -> RunOptions {
    RunOptions {
        progress: false,
        ..RunOptions::default()
    }
}

/// footmark's INS with the paper's detector and EKF and a fixed threshold on `imu`.
fn footmark_trajectory(imu: &Path, gamma: f64) -> footmark_core::Trajectory {
    let (log, _) = read_imu_checked(imu, &CsvOptions::default(), false).unwrap();
    let stat = Detector::paper().statistic(&log).unwrap();
    let zv = decide(&stat, &Threshold::Fixed(gamma)).unwrap();
    ekf_run(&log, &zv, &EkfConfig::paper()).unwrap()
}

/// A copy of the simulated campaign in `dir` whose manifest gets `extra` appended.
fn with_manifest(dir: &Path, extra: &str) -> PathBuf {
    let (_, manifest) = simulated();
    let text = std::fs::read_to_string(manifest).unwrap();
    let src = manifest.parent().unwrap();
    let p = dir.join("campaign.toml");
    // paths relative to the simulated campaign's folder
    let text = text
        .replace("imu = \"", &format!("imu = \"{}/", src.display()))
        .replace("triggers = \"", &format!("triggers = \"{}/", src.display()))
        .replace("model = \"", &format!("model = \"{}/", src.display()));
    std::fs::write(&p, format!("{text}{extra}")).unwrap();
    p
}

#[test]
fn footmark_trajectory_fed_back_scores_bit_for_bit() {
    let (_, manifest) = simulated();
    let c = Campaign::load(manifest).unwrap();
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(d.path().join("estimates")).unwrap();
    let gamma_walk = c.subjects["1"].gamma_walk;
    for t in &c.trials {
        let traj = footmark_trajectory(&t.imu, gamma_walk);
        let est = d.path().join("estimates");
        write_trajectory_csv(&est.join(format!("{}.csv", t.id)), &traj).unwrap();
        write_trajectory_tum(&est.join(format!("{}.tum", t.id)), &traj).unwrap();
    }
    let extra = "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\n\n[[variants]]\nname = \"ext_csv\"\ntrajectory = \"estimates/{trial}.csv\"\n\n[[variants]]\nname = \"ext_tum\"\ntrajectory = \"estimates/{trial}.tum\"\nframe = \"z-up\"\nclock = \"same\"\n";
    let m = with_manifest(d.path(), extra);
    let r = run_loaded(&Campaign::load(&m).unwrap(), &opts()).unwrap();
    for t in &r.trials {
        let v = |n: &str| t.variants.iter().find(|v| v.variant == n).unwrap();
        let own = v("gamma_walk");
        assert!(own.error.is_none(), "{:?}", own.error);
        assert_eq!(own.scores.len(), 2);
        for ext in ["ext_csv", "ext_tum"] {
            let e = v(ext);
            assert!(e.error.is_none(), "{ext}: {:?}", e.error);
            // every score, transform, visit error and the kept track: bit for bit
            assert_eq!(e.scores, own.scores, "{} {ext}", t.id);
            assert_eq!(e.track_xy, own.track_xy, "{} {ext}", t.id);
            assert_eq!(e.zero_velocity_share, None);
            assert_eq!(own.zero_velocity_share.map(|z| z > 0.0), Some(true));
        }
    }
    for ext in ["ext_csv", "ext_tum"] {
        let s = |n: &str| {
            r.summary
                .iter()
                .filter(|s| s.variant == n)
                .map(|s| {
                    (
                        s.motion,
                        s.subject.clone(),
                        s.furthest_point_error_m,
                        s.rmse_m,
                    )
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(s(ext), s("gamma_walk"));
    }
    // Table II has one column per variant, in manifest order: the external ones too, with
    // the numbers of the built-in column they copy, in every block, row and file
    let t2 = &r.table2;
    assert_eq!(
        t2.variants,
        [
            "gamma_walk",
            "gamma_run",
            "gamma_adapt",
            "ext_csv",
            "ext_tum"
        ]
    );
    for (_, b) in t2.blocks() {
        assert_eq!(b.errors_m[3], b.errors_m[0]);
        assert_eq!(b.errors_m[4], b.errors_m[0]);
        for row in &b.per_subject {
            assert!(row.errors_m[0].is_some());
            assert_eq!(row.errors_m[3..], [row.errors_m[0], row.errors_m[0]]);
        }
    }
    let o = d.path().join("out-ext");
    write_results(&r, &o).unwrap();
    let csv = std::fs::read_to_string(o.join("table2.csv")).unwrap();
    let md = std::fs::read_to_string(o.join("table2.md")).unwrap();
    let tex = std::fs::read_to_string(o.join("table2.tex")).unwrap();
    assert!(csv.starts_with(
        "motion,subject,trials,svm_accuracy_pct,gamma_walk_m,gamma_run_m,gamma_adapt_m,ext_csv_m,ext_tum_m\n"
    ));
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!((f.len(), f[7], f[8]), (9, f[4], f[4]), "{line}");
    }
    assert!(md.contains("| gamma_walk | gamma_run | gamma_adapt | ext_csv | ext_tum |\n"));
    assert!(tex.contains("\\begin{tabular}{cccccccc}\n"), "{tex}");
    assert!(tex.contains(" & & & $\\gamma_{walk}$ & $\\gamma_{run}$ & $\\gamma_{adapt}$ & ext\\_csv & ext\\_tum \\\\ \\midrule\n"), "{tex}");
    // Table II reads its columns by name: the external trajectory named gamma_walk gives
    // the same table (and the same files) as footmark's own gamma_walk
    let d2 = d.path().join("swapped");
    std::fs::create_dir_all(d2.join("estimates")).unwrap();
    for e in std::fs::read_dir(d.path().join("estimates")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), d2.join("estimates").join(e.file_name())).unwrap();
    }
    let extra2 = "\n[[variants]]\nname = \"gamma_walk\"\ntrajectory = \"estimates/{trial}.csv\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\n\n[[variants]]\nname = \"ext_csv\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"ext_tum\"\ntrajectory = \"estimates/{trial}.tum\"\n";
    let m2 = with_manifest(&d2, extra2);
    let r2 = run_loaded(&Campaign::load(&m2).unwrap(), &opts()).unwrap();
    assert_eq!(r2.table2, r.table2);
    assert_eq!(r2.table2_by_alignment, r.table2_by_alignment);
    let (o1, o2) = (d.path().join("out"), d2.join("out"));
    write_results(&r, &o1).unwrap();
    write_results(&r2, &o2).unwrap();
    for f in [
        "table2.csv",
        "table2.md",
        "table2.tex",
        "table2-umeyama-2d.md",
    ] {
        assert_eq!(
            std::fs::read(o1.join(f)).unwrap(),
            std::fs::read(o2.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn external_clock_offset_is_estimated() {
    let (_, manifest) = simulated();
    let c = Campaign::load(manifest).unwrap();
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(d.path().join("estimates")).unwrap();
    let t = &c.trials[0];
    let mut traj = footmark_trajectory(&t.imu, c.subjects["1"].gamma_walk);
    const OFFSET: f64 = 12.34;
    traj.t.iter_mut().for_each(|x| *x -= OFFSET);
    let est = d.path().join("estimates");
    for tr in &c.trials {
        write_trajectory_csv(&est.join(format!("{}.csv", tr.id)), &traj).unwrap();
    }
    let extra = format!(
        "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"shifted\"\ntrajectory = \"estimates/{{trial}}.csv\"\nclock = \"estimate-offset\"\n\n[[variants]]\nname = \"given\"\ntrajectory = \"estimates/{{trial}}.csv\"\nclock_offset_s = {OFFSET}\n"
    );
    // one trial only (the shifted file is trial 0's)
    let m = with_manifest(d.path(), &extra);
    let mut c2 = Campaign::load(&m).unwrap();
    c2.trials.truncate(1);
    let r = run_loaded(&c2, &opts()).unwrap();
    let v = |n: &str| {
        r.trials[0]
            .variants
            .iter()
            .find(|v| v.variant == n)
            .unwrap()
    };
    let off = v("shifted").clock_offset_s.unwrap();
    assert!((off - OFFSET).abs() <= 0.011, "estimated {off}");
    assert_eq!(v("given").clock_offset_s, Some(OFFSET));
    let fp = |n: &str| v(n).scores[0].furthest_point_error_m;
    assert!(
        (fp("shifted") - fp("gamma_walk")).abs() < 0.05,
        "{} {}",
        fp("shifted"),
        fp("gamma_walk")
    );
    assert!((fp("given") - fp("gamma_walk")).abs() < 1e-9);
    // a trajectory that does not cover the visits is an error naming the file
    let m = with_manifest(
        d.path(),
        "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"late\"\ntrajectory = \"estimates/{trial}.csv\"\n"
    );
    let mut c3 = Campaign::load(&m).unwrap();
    c3.trials.truncate(1);
    let r = run_loaded(&c3, &opts()).unwrap();
    let e = r.trials[0].variants[1].error.clone().unwrap();
    assert!(
        e.contains(&format!("{}.csv: the trajectory covers", t.id)),
        "{e}"
    );
    assert!(e.contains("check the variant's clock"), "{e}");
}

/// IMU CSV without its time column (`ax..gz` only) and the rate [Hz] of its samples.
fn strip_time(src: &Path, dst: &Path) -> f64 {
    let text = std::fs::read_to_string(src).unwrap();
    let mut out = String::from("ax,ay,az,gx,gy,gz\n");
    let mut t = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        t.push(f[0].parse::<f64>().unwrap());
        out.push_str(&f[1..7].join(","));
        out.push('\n');
    }
    std::fs::write(dst, out).unwrap();
    ((t.len() - 1) as f64 / (t[t.len() - 1] - t[0])).round()
}

/// Truth positions `x,y,z` of a simulated IMU CSV (columns px, py, pz), plus `drift(k)`.
fn truth_csv(src: &Path, dst: &Path, drift: &dyn Fn(usize) -> [f64; 2]) {
    let text = std::fs::read_to_string(src).unwrap();
    let mut out = String::from("x,y,z\n");
    for (k, line) in text.lines().skip(1).enumerate() {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let d = drift(k);
        out.push_str(&format!("{},{},{}\n", f[7] + d[0], f[8] + d[1], f[9]));
    }
    std::fs::write(dst, out).unwrap();
}

#[test]
fn loop_closure_campaign_on_simulated_out_and_back_trials() {
    let (_, manifest) = simulated();
    let c = Campaign::load(manifest).unwrap();
    let d = tempfile::tempdir().unwrap();
    let mut text = String::from(
        "format = \"footmark-campaign\"\nversion = 1\nname = \"loops\"\n\n[defaults]\nground_truth = \"loop\"\nroute_length_m = 140.0\n",
    );
    let s = &c.subjects["1"];
    text.push_str(&format!(
        "\n[[subjects]]\nid = \"1\"\ngamma_walk = {:?}\ngamma_run = {:?}\nmodel = \"{}\"\n",
        s.gamma_walk,
        s.gamma_run,
        s.model.as_ref().unwrap().display()
    ));
    std::fs::create_dir_all(d.path().join("est")).unwrap();
    let mut n_samples = Vec::new();
    for t in &c.trials {
        let imu = d.path().join(format!("{}-imu.csv", t.id));
        let rate = strip_time(&t.imu, &imu);
        n_samples.push(std::fs::read_to_string(&imu).unwrap().lines().count() - 1);
        truth_csv(
            &t.imu,
            &d.path().join(format!("est/truth-{}.csv", t.id)),
            &|_| [0.0, 0.0],
        );
        // a drift growing linearly to (3, 4) m over the recording
        let n = n_samples[n_samples.len() - 1] as f64;
        truth_csv(
            &t.imu,
            &d.path().join(format!("est/drift-{}.csv", t.id)),
            &|k| [3.0 * k as f64 / n, 4.0 * k as f64 / n],
        );
        text.push_str(&format!(
            "\n[[trials]]\nid = \"{}\"\nsubject = \"1\"\nmotion = \"{}\"\nimu = \"{}\"\nrate_hz = {rate:?}\n",
            t.id,
            t.motion.name(),
            imu.file_name().unwrap().to_string_lossy()
        ));
    }
    let rate = strip_time(&c.trials[0].imu, &d.path().join("scratch.csv"));
    text.push_str(&format!(
        "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\n\n[[variants]]\nname = \"truth\"\ntrajectory = \"est/truth-{{trial}}.csv\"\nrate_hz = {rate:?}\n\n[[variants]]\nname = \"drift\"\ntrajectory = \"est/drift-{{trial}}.csv\"\nrate_hz = {rate:?}\n"
    ));
    let m = d.path().join("loops.toml");
    std::fs::write(&m, &text).unwrap();
    let r = footmark_benchmark::run_campaign(&m, &opts()).unwrap();
    assert_eq!(r.table2.metric, Table2Metric::LoopClosure);
    assert!(r.summary.is_empty() && r.alignments.is_empty());
    for (k, t) in r.trials.iter().enumerate() {
        let w = t.loop_window.unwrap();
        assert_eq!(t.samples, n_samples[k]);
        // the simulated trials stand 5 s at the start and at the end
        assert!(
            w.t_start_s > 3.0 && w.t_start_s < 6.5,
            "{} start {}",
            t.id,
            w.t_start_s
        );
        let dur = t.duration_s;
        assert!(
            w.t_end_s > dur - 6.5 && w.t_end_s < dur - 3.0,
            "{} end {} of {dur}",
            t.id,
            w.t_end_s
        );
        let v = |n: &str| t.variants.iter().find(|v| v.variant == n).unwrap();
        for vr in &t.variants {
            assert!(
                vr.error.is_none(),
                "{} {}: {:?}",
                t.id,
                vr.variant,
                vr.error
            );
        }
        // the truth: the loop closes (the foot stands on the start marker again) and its
        // path is the out-and-back route
        let truth = v("truth").loop_score.clone().unwrap();
        assert!(
            truth.loop_closure_m < 0.1,
            "{} truth closure {}",
            t.id,
            truth.loop_closure_m
        );
        assert!(
            (truth.estimated_path_length_m - 140.0).abs() < 3.0,
            "{}",
            truth.estimated_path_length_m
        );
        assert_eq!(truth.percent_of, PercentOf::RouteLength);
        assert!((truth.loop_closure_pct - 100.0 * truth.loop_closure_m / 140.0).abs() < 1e-12);
        // the drift: the closure is the drift accumulated between start and end
        let drift = v("drift").loop_score.clone().unwrap();
        let n = n_samples[k] as f64;
        let frac = (w.t_end_s - w.t_start_s) * rate / n;
        let expect = 5.0 * frac;
        assert!(
            (drift.loop_closure_m - expect).abs() < truth.loop_closure_m + 0.02,
            "{} drift closure {} expected {expect}",
            t.id,
            drift.loop_closure_m
        );
        // footmark's own variants are scored the same way: closure = |p(end) - p(start)|
        let own = v("gamma_walk").loop_score.clone().unwrap();
        assert_eq!(
            own.loop_closure_m,
            (own.p_end.xy() - own.p_start.xy()).norm()
        );
        assert!(own.loop_closure_m.is_finite() && own.estimated_path_length_m > 50.0);
    }
    // Table II: per motion, the mean loop closure of each column
    let walk = r
        .trials
        .iter()
        .find(|t| t.motion == footmark_benchmark::Motion::Walking)
        .unwrap();
    let lc = walk.variants[0].loop_score.as_ref().unwrap().loop_closure_m;
    assert_eq!(r.table2.walking.errors_m[0], Some(lc));
    // loop campaigns: the same layout, one column per variant
    assert_eq!(
        r.table2.variants,
        ["gamma_walk", "gamma_run", "gamma_adapt", "truth", "drift"]
    );
    let truth = walk.variants[3].loop_score.as_ref().unwrap().loop_closure_m;
    assert_eq!(r.table2.walking.errors_m[3], Some(truth));
    assert!(r.table2.walking.svm_accuracy.unwrap() > 90.0);
    assert_eq!(r.table2.run_walk.svm_accuracy, None);
    let out = d.path().join("out");
    write_results(&r, &out).unwrap();
    let md = std::fs::read_to_string(out.join("table2.md")).unwrap();
    assert!(
        md.starts_with("Table II: SVM accuracy and loop-closure error [m]"),
        "{md}"
    );
    let loops = std::fs::read_to_string(out.join("loops.csv")).unwrap();
    assert_eq!(loops.lines().count(), 1 + 3 * 5);
    assert!(loops.contains(",route_length,"));
    let sum = r
        .loop_summary
        .iter()
        .find(|s| {
            s.subject == "all"
                && s.variant == "truth"
                && s.motion == footmark_benchmark::Motion::Walking
        })
        .unwrap();
    assert_eq!(sum.trials, 1);
    assert!(sum.path_length_error_m.unwrap().abs() < 3.0);
}
