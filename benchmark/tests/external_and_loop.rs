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
use footmark_benchmark::{write_results, Campaign, Motion, RunOptions, Table2Metric};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{run as ekf_run, EkfConfig};
use footmark_io::{read_imu_checked, write_trajectory_csv, write_trajectory_tum, CsvOptions};
use footmark_study::simulated_campaign::SimulatedCampaign;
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

/// footmark's INS with the paper's detector and EKF and a fixed threshold on `imu` (the
/// variants it is compared with name `ekf = "paper"`: a listed variant's default EKF is
/// footmark's).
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
    let extra = "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\nekf = \"paper\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\nekf = \"paper\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\nekf = \"paper\"\n\n[[variants]]\nname = \"ext_csv\"\ntrajectory = \"estimates/{trial}.csv\"\n\n[[variants]]\nname = \"ext_tum\"\ntrajectory = \"estimates/{trial}.tum\"\nframe = \"z-up\"\nclock = \"same\"\n";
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
    let extra2 = "\n[[variants]]\nname = \"gamma_walk\"\ntrajectory = \"estimates/{trial}.csv\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\nekf = \"paper\"\n\n[[variants]]\nname = \"gamma_adapt\"\ngamma = \"adapt\"\nekf = \"paper\"\n\n[[variants]]\nname = \"ext_csv\"\ngamma = \"walk\"\nekf = \"paper\"\n\n[[variants]]\nname = \"ext_tum\"\ntrajectory = \"estimates/{trial}.tum\"\n";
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
        "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\nekf = \"paper\"\n\n[[variants]]\nname = \"shifted\"\ntrajectory = \"estimates/{{trial}}.csv\"\nclock = \"estimate-offset\"\n\n[[variants]]\nname = \"given\"\ntrajectory = \"estimates/{{trial}}.csv\"\nclock_offset_s = {OFFSET}\n"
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

/// IMU CSV without its time column (`ax..gz` only) and the rate \[Hz\] of its samples.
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
    // the stand-stills that bound a loop do not depend on the subject's guessed threshold
    // (issue #30: gamma_run = 1e8 once made the whole trial "one stand-still only")
    let huge = text.replace(
        &format!("\ngamma_run = {:?}\n", s.gamma_run),
        "\ngamma_run = 100000000.0\n",
    );
    assert!(huge.contains("\ngamma_run = 100000000.0\n"));
    let m8 = d.path().join("loops-1e8.toml");
    std::fs::write(&m8, &huge).unwrap();
    let r8 = footmark_benchmark::run_campaign(&m8, &opts()).unwrap();
    for (a, b) in r.trials.iter().zip(&r8.trials) {
        let (wa, wb) = (a.loop_window.unwrap(), b.loop_window.unwrap());
        assert_eq!(
            (wa.t_start_s, wa.t_end_s),
            (wb.t_start_s, wb.t_end_s),
            "{}",
            a.id
        );
    }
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

/// One simulated trial of subject 1 of the simulated campaign along `plan` (the
/// campaign's simulator options), its IMU CSV written to `imu`; returns the trial.
fn simulate_plan(plan: &footmark_sim::PathPlan, seed: u64, imu: &Path) -> footmark_sim::SimTrial {
    let subject = footmark_sim::hallway_campaign(1, 2017).subjects[0];
    let opts = footmark_sim::SimOptions {
        mocap: None,
        ..footmark_sim::mocap_options()
    };
    let sim = footmark_sim::simulate(plan, &subject, &opts, seed).unwrap();
    footmark_io::write_imu_csv(imu, &sim.log).unwrap();
    sim
}

/// Standing 5 s, 8 m at 30 degrees from the navigation x axis, a left turn, 6 m, standing
/// 5 s: the true end is about (8, 6) m from the start in the start's frame.
fn l_walk(motion: footmark_sim::MotionType) -> footmark_sim::PathPlan {
    let h = 30f64.to_radians();
    let a = nalgebra::Vector3::new(8.0 * h.cos(), 8.0 * h.sin(), 0.0);
    let b = a + nalgebra::Vector3::new(-6.0 * h.sin(), 6.0 * h.cos(), 0.0);
    footmark_sim::PathPlan::new(nalgebra::Vector3::zeros())
        .pause(5.0)
        .to(a, motion)
        .to(b, motion)
        .pause(5.0)
}

/// The subject block of the simulated campaign's subject 1 (thresholds and classifier).
fn subject_block(c: &Campaign) -> String {
    let s = &c.subjects["1"];
    format!(
        "\n[[subjects]]\nid = \"1\"\ngamma_walk = {:?}\ngamma_run = {:?}\nmodel = \"{}\"\n",
        s.gamma_walk,
        s.gamma_run,
        s.model.as_ref().unwrap().display()
    )
}

/// footmark trajectory CSV `t,x,y,z` of the simulator's true sensor positions (on the
/// IMU's time stamps), plus `jump` \[m\] from sample `from` on.
fn write_truth(sim: &footmark_sim::SimTrial, dst: &Path, from: usize, jump: [f64; 2]) {
    let mut out = String::from("t,x,y,z\n");
    let p = sim.log.truth().unwrap();
    for (k, t) in sim.log.t().iter().enumerate() {
        let j = if k >= from { jump } else { [0.0, 0.0] };
        out.push_str(&format!(
            "{t},{},{},{}\n",
            p[k].x + j[0],
            p[k].y + j[1],
            p[k].z
        ));
    }
    std::fs::write(dst, out).unwrap();
}

#[test]
fn end_point_campaign_on_simulated_walks_scores_against_the_truth() {
    use footmark_benchmark::loops::EndPointScore;
    use footmark_sim::MotionType;
    let (_, manifest) = simulated();
    let c = Campaign::load(manifest).unwrap();
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(d.path().join("est")).unwrap();
    const JUMP: [f64; 2] = [0.3, -0.4];
    let mut truth_offsets = Vec::new();
    let mut ids = Vec::new();
    for (id, motion, m, seed) in [
        ("walk", MotionType::Walking, "walking", 31),
        ("run", MotionType::Running, "running", 32),
    ] {
        let sim = simulate_plan(&l_walk(motion), seed, &d.path().join(format!("{id}.csv")));
        let n = sim.log.len();
        write_truth(
            &sim,
            &d.path().join(format!("est/truth-{id}.csv")),
            n,
            [0.0, 0.0],
        );
        write_truth(
            &sim,
            &d.path().join(format!("est/jump-{id}.csv")),
            n / 2,
            JUMP,
        );
        // the true end in the start's frame: the sensor standing still 1 s after the
        // recording starts and 1 s before it ends, turned by the first leg's heading
        let p = sim.log.truth().unwrap();
        let k1 = sim.log.t().iter().position(|&t| t >= 1.0).unwrap();
        let k2 = sim
            .log
            .t()
            .iter()
            .rposition(|&t| t <= sim.log.t()[n - 1] - 1.0)
            .unwrap();
        let disp = (p[k2] - p[k1]).xy();
        let r = nalgebra::Rotation2::new(-30f64.to_radians()) * disp;
        truth_offsets.push((disp, r));
        ids.push((id, m));
    }
    // the trials, with the end point given by `end(r)` (r: the true end, start's frame)
    let trials = |end: &dyn Fn(nalgebra::Vector2<f64>) -> String| -> String {
        ids.iter()
            .zip(&truth_offsets)
            .map(|((id, m), (_, r))| {
                format!(
                    "\n[[trials]]\nid = \"{id}\"\nsubject = \"1\"\nmotion = \"{m}\"\nimu = \"{id}.csv\"\n{}\n",
                    end(*r)
                )
            })
            .collect()
    };
    let variants = "\n[[variants]]\nname = \"gamma_walk\"\ngamma = \"walk\"\n\n[[variants]]\nname = \"gamma_run\"\ngamma = \"run\"\n\n[[variants]]\nname = \"truth\"\ntrajectory = \"est/truth-{trial}.csv\"\n\n[[variants]]\nname = \"jump\"\ntrajectory = \"est/jump-{trial}.csv\"\n";
    let head = "format = \"footmark-campaign\"\nversion = 1\nname = \"end points\"\n\n[defaults]\nground_truth = \"end-point\"\n";
    let m = d.path().join("ends.toml");
    let with_offsets = trials(&|r| format!("end_offset_m = [{:?}, {:?}]", r.x, r.y));
    std::fs::write(
        &m,
        format!("{head}{}{with_offsets}{variants}", subject_block(&c)),
    )
    .unwrap();
    let r = footmark_benchmark::run_campaign(&m, &opts()).unwrap();
    assert_eq!(r.table2.metric, Table2Metric::EndPoint);
    let end = |t: &footmark_benchmark::run::TrialResult, n: &str| -> EndPointScore {
        let v = t.variants.iter().find(|v| v.variant == n).unwrap();
        assert!(v.error.is_none(), "{} {n}: {:?}", t.id, v.error);
        v.loop_score.as_ref().unwrap().end_point.clone().unwrap()
    };
    for (k, t) in r.trials.iter().enumerate() {
        assert!(t.error.is_none());
        let (disp, r_true) = truth_offsets[k];
        // the truth: it ends at the known point, its first steps head 30 degrees off x
        let truth = end(t, "truth");
        let e_truth = truth.end_error_m.unwrap();
        assert!(e_truth < 0.05, "{} truth end error {e_truth}", t.id);
        let psi = truth.initial_heading_rad.unwrap().to_degrees();
        assert!((psi - 30.0).abs() < 1.0, "{} heading {psi}", t.id);
        assert!((truth.estimated_distance_m - disp.norm()).abs() < 0.02);
        assert!((truth.end_distance_m - r_true.norm()).abs() < 1e-12);
        // a position jump of |JUMP| = 0.5 m halfway: the end error is the jump, the lower
        // bound the closed form from the truth's displacement
        let jump = end(t, "jump");
        let e = jump.end_error_m.unwrap();
        assert!(
            (e - 0.5).abs() < e_truth + 0.01,
            "{} jump end error {e}",
            t.id
        );
        let ts = t.variants.iter().find(|v| v.variant == "truth").unwrap();
        let ls = ts.loop_score.as_ref().unwrap();
        let moved = ls.p_end.xy() - ls.p_start.xy() + nalgebra::Vector2::from(JUMP);
        let lb = (moved.norm() - r_true.norm()).abs();
        assert!(
            (jump.end_error_lower_bound_m - lb).abs() < 1e-9,
            "{} {lb}",
            t.id
        );
        // every variant: the distance gives a lower bound of the end-point error
        for v in &t.variants {
            let s = v.loop_score.as_ref().unwrap().end_point.clone().unwrap();
            assert!(
                s.end_error_lower_bound_m <= s.end_error_m.unwrap() + 1e-9,
                "{} {}",
                t.id,
                v.variant
            );
            assert!(s.end_error_m.unwrap().is_finite());
        }
    }
    let walk = &r.trials[0];
    assert_eq!(
        r.table2.walking.errors_m[r.table2.column("gamma_walk").unwrap()],
        end(walk, "gamma_walk").end_error_m
    );
    let out = d.path().join("out");
    write_results(&r, &out).unwrap();
    let md = std::fs::read_to_string(out.join("table2.md")).unwrap();
    assert!(
        md.starts_with(
            "Table II: SVM accuracy and end-point error [m]; frame alignment: initial heading"
        ),
        "{md}"
    );
    let loops = std::fs::read_to_string(out.join("loops.csv")).unwrap();
    let header = loops.lines().next().unwrap();
    assert!(
        header.contains(",end_error_lower_bound_m,")
            && header.ends_with(",end_error_m,end_error_pct,error")
    );
    assert_eq!(loops.lines().count(), 1 + 2 * 4);
    let trials_csv = std::fs::read_to_string(out.join("trials.csv")).unwrap();
    assert!(
        trials_csv.lines().nth(1).unwrap().contains(",,,,,"),
        "{trials_csv}"
    );
    let sum = r
        .loop_summary
        .iter()
        .find(|s| s.subject == "all" && s.variant == "jump" && s.motion == Motion::Walking)
        .unwrap();
    assert_eq!(sum.end_error_m, end(walk, "jump").end_error_m);

    // the distance only: Table II holds the lower bound, labelled so
    let with_distances = trials(&|r| format!("end_distance_m = {:?}", r.norm()));
    std::fs::write(
        &m,
        format!("{head}{}{with_distances}{variants}", subject_block(&c)),
    )
    .unwrap();
    let r2 = footmark_benchmark::run_campaign(&m, &opts()).unwrap();
    assert_eq!(r2.table2.metric, Table2Metric::EndDistance);
    let walk2 = &r2.trials[0];
    let lb = end(walk2, "gamma_walk");
    assert_eq!(lb.end_error_m, None);
    assert_eq!(
        lb.end_error_lower_bound_m,
        end(walk, "gamma_walk").end_error_lower_bound_m
    );
    assert_eq!(
        r2.table2.walking.errors_m[r2.table2.column("gamma_walk").unwrap()],
        Some(lb.end_error_lower_bound_m)
    );
    assert!(end(walk2, "truth").end_error_lower_bound_m < 0.02);
    write_results(&r2, &out).unwrap();
    let md = std::fs::read_to_string(out.join("table2.md")).unwrap();
    assert!(
        md.starts_with("Table II: SVM accuracy and end-distance error (a lower bound of the end-point error) [m]"),
        "{md}"
    );
}

#[test]
fn a_trial_without_a_stand_still_fails_alone() {
    use footmark_sim::MotionType;
    let (_, manifest) = simulated();
    let c = Campaign::load(manifest).unwrap();
    let d = tempfile::tempdir().unwrap();
    let good = d.path().join("good.csv");
    simulate_plan(&l_walk(MotionType::Walking), 41, &good);
    // the same kind of walk without its first 6 s: it starts walking
    let cut = d.path().join("cut.csv");
    simulate_plan(&l_walk(MotionType::Walking), 42, &cut);
    let text = std::fs::read_to_string(&cut).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|(i, l)| *i == 0 || l.split(',').next().unwrap().parse::<f64>().unwrap() >= 6.0)
        .map(|(_, l)| l)
        .collect();
    std::fs::write(&cut, kept.join("\n") + "\n").unwrap();
    let mut text = String::from(
        "format = \"footmark-campaign\"\nversion = 1\n\n[defaults]\nground_truth = \"loop\"\n",
    );
    text.push_str(&subject_block(&c));
    for id in ["good", "cut"] {
        text.push_str(&format!(
            "\n[[trials]]\nid = \"{id}\"\nsubject = \"1\"\nmotion = \"walking\"\nimu = \"{id}.csv\"\n"
        ));
    }
    let m = d.path().join("loops.toml");
    std::fs::write(&m, &text).unwrap();
    let r = footmark_benchmark::run_campaign(&m, &opts()).unwrap();
    let (ok, bad) = (&r.trials[0], &r.trials[1]);
    assert!(ok.error.is_none() && ok.loop_window.is_some());
    assert!(ok.variants.iter().all(|v| v.loop_score.is_some()));
    let why = bad.error.clone().unwrap();
    assert!(
        why.starts_with(&format!("{}: one stand-still only (", cut.display())),
        "{why}"
    );
    assert!(
        why.contains("a loop trial must start and end with the foot still"),
        "{why}"
    );
    assert_eq!(bad.loop_window, None);
    assert!(bad.samples > 0);
    for v in &bad.variants {
        assert_eq!(v.error.as_deref(), Some(why.as_str()));
        assert!(v.loop_score.is_none());
    }
    // the failed trial counts in no table
    assert_eq!(r.table2.walking.per_subject[0].trials, 1);
    assert_eq!(
        r.table2.walking.errors_m[r.table2.column("gamma_walk").unwrap()],
        Some(ok.variants[0].loop_score.as_ref().unwrap().loop_closure_m)
    );
    let out = d.path().join("out");
    write_results(&r, &out).unwrap();
    let loops = std::fs::read_to_string(out.join("loops.csv")).unwrap();
    let bad_rows: Vec<&str> = loops.lines().filter(|l| l.starts_with("cut,")).collect();
    assert_eq!(bad_rows.len(), r.variants.len());
    assert!(
        bad_rows.iter().all(|l| l.contains("one stand-still only")),
        "{loops}"
    );
    let back: footmark_benchmark::CampaignResult =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(back.trials[1].error.as_deref(), Some(why.as_str()));
}
