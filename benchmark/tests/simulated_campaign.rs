//! The simulated campaign end to end: simulate, tune, train, write the manifest, run
//! every variant, and check what the paper found (measured, not assumed).

use footmark_benchmark::campaign::{ThresholdSpec, VariantSource};
use footmark_benchmark::run::run_loaded;
use footmark_benchmark::triggers::ClockMode;
use footmark_benchmark::{run_campaign, write_results, Campaign, Motion, RunOptions};
use footmark_study::simulated_campaign::SimulatedCampaign;

fn with_oracle(mut c: Campaign) -> Campaign {
    let mut oracle = c.variants[0].clone();
    oracle.name = "gamma_oracle".into();
    if let VariantSource::Ins(i) = &mut oracle.source {
        i.threshold = ThresholdSpec::Oracle;
    }
    c.variants.push(oracle);
    c
}

#[test]
fn simulated_campaign_runs_scores_and_reports_findings() {
    let dir = tempfile::tempdir().unwrap();
    let sim = SimulatedCampaign {
        subjects: 1,
        seed: 2017,
        trials_per_kind: 1,
    };
    let manifest = sim.write(dir.path()).unwrap();
    let opts = RunOptions {
        progress: false,
        ..RunOptions::default()
    };
    let r = run_campaign(&manifest, &opts).unwrap();
    eprintln!("{}", r.table2.to_markdown());
    eprintln!("{}", serde_json::to_string_pretty(&r.findings).unwrap());
    assert_eq!(r.trials.len(), 3);
    for t in &r.trials {
        for v in &t.variants {
            assert!(v.error.is_none(), "{} {}: {:?}", t.id, v.variant, v.error);
        }
    }
    let t2 = &r.table2;
    assert!(t2.alignment.starts_with("causal"));
    // SVM accuracy on pure trials is high
    assert!(t2.walking.svm_accuracy.unwrap() > 90.0, "{:?}", t2.walking);
    assert!(t2.running.svm_accuracy.unwrap() > 90.0, "{:?}", t2.running);
    // the findings are what the table says (whether the paper's hold is reported, not assumed)
    let col = |name: &str| t2.column(name).unwrap();
    let rw = &t2.run_walk;
    let (w, run, a) = (
        rw.errors_m[col("gamma_walk")].unwrap(),
        rw.errors_m[col("gamma_run")].unwrap(),
        rw.errors_m[col("gamma_adapt")].unwrap(),
    );
    assert_eq!(
        r.findings.adaptive_beats_fixed_on_run_walk,
        a < w && a < run
    );
    let (w, run) = (
        t2.running.errors_m[col("gamma_walk")].unwrap(),
        t2.running.errors_m[col("gamma_run")].unwrap(),
    );
    assert_eq!(r.findings.walk_threshold_fails_on_running, w >= 3.0 * run);
    // per-subject means equal the per-trial scores they came from (one trial each)
    let fp: Vec<f64> = r
        .trials
        .iter()
        .filter(|t| t.motion == footmark_benchmark::Motion::RunWalk)
        .map(|t| t.variants[0].scores[0].furthest_point_error_m)
        .collect();
    assert_eq!(t2.run_walk.per_subject[0].errors_m[0], Some(fp[0]));
    // one column per variant, in manifest order
    let names: Vec<&str> = r.variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(t2.variants, names);
    let walk = &r.trials[0].variants[0].scores[0];
    assert!(walk.loop_closure_m.is_finite() && walk.rmse_m <= walk.max_error_m);
    // outputs
    let out = dir.path().join("bench");
    write_results(&r, &out).unwrap();
    for f in [
        "results.json",
        "table2.csv",
        "table2.md",
        "table2.tex",
        "trials.csv",
        "table2-umeyama-2d.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(j["version"], 4);
    assert_eq!(j["table2"]["variants"], serde_json::json!(names));
    for k in ["walking", "running", "run_walk"] {
        for f in ["svm_accuracy", "errors_m", "per_subject"] {
            assert!(j["table2"][k].get(f).is_some(), "table2.{k}.{f}");
        }
        let e = j["table2"][k]["errors_m"].as_array().unwrap();
        assert_eq!(e.len(), names.len(), "table2.{k}.errors_m");
    }
    // the oracle threshold (true motion per segment) is gamma_walk on walking, gamma_run on
    // running, and in between on run/walk (decisions are monotone in the threshold)
    let r3 = run_loaded(&with_oracle(Campaign::load(&manifest).unwrap()), &opts).unwrap();
    for t in &r3.trials {
        let var = |name: &str| t.variants.iter().find(|v| v.variant == name).unwrap();
        let fp = |name: &str| var(name).scores[0].furthest_point_error_m;
        match t.motion {
            Motion::Walking => assert_eq!(fp("gamma_oracle"), fp("gamma_walk")),
            Motion::Running => assert_eq!(fp("gamma_oracle"), fp("gamma_run")),
            Motion::RunWalk => {
                let z = |name: &str| var(name).zero_velocity_share.unwrap();
                assert!(
                    z("gamma_walk") < z("gamma_oracle") && z("gamma_oracle") < z("gamma_run"),
                    "{} {} {}",
                    z("gamma_walk"),
                    z("gamma_oracle"),
                    z("gamma_run")
                );
            }
            other => panic!("trial {}: {other} is not a Table II trial kind", t.id),
        }
    }
    // a gait that is not a Table II trial kind is rejected before any work, by name
    let mut jog = Campaign::load(&manifest).unwrap();
    jog.trials[0].motion = Motion::Jogging;
    let e = run_loaded(&jog, &opts).unwrap_err().to_string();
    assert!(
        e.ends_with(&format!(
            "trials[0] ('{}').motion: a Table II trial: motion 'jogging' is not allowed here: expected walking, running or run_walk",
            jog.trials[0].id
        )),
        "{e}"
    );
    // the trigger clock: shift one trial's presses by a known offset and estimate it back
    let c = Campaign::load(&manifest).unwrap();
    let t = &c.trials[2];
    let trig = t.triggers.clone().unwrap();
    let text = std::fs::read_to_string(&trig).unwrap();
    let shifted: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("{l}\n")
            } else {
                let (a, b) = l.split_once(',').unwrap();
                format!("{},{b}\n", a.parse::<f64>().unwrap() - 1234.5)
            }
        })
        .collect();
    std::fs::write(&trig, shifted).unwrap();
    let mut c2 = c.clone();
    c2.trials = vec![t.clone()];
    c2.trials[0].clock = ClockMode::EstimateOffset;
    let r2 = footmark_benchmark::run::run_loaded(&c2, &opts).unwrap();
    let off = r2.trials[0].clock.offset_s;
    assert!((off - 1234.5).abs() < 0.5, "estimated offset {off}");
    let a = r.trials[2].variants[2].scores[0].furthest_point_error_m;
    let b = r2.trials[0].variants[2].scores[0].furthest_point_error_m;
    assert!((a - b).abs() < 0.5, "{a} vs {b}");
    // the oracle needs the presses on the IMU clock
    let r4 = run_loaded(&with_oracle(c2), &opts).unwrap();
    let e = r4.trials[0].variants[3].error.clone().unwrap_or_default();
    assert!(e.contains("clock = \"same\""), "{e}");
}
