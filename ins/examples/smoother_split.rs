//! Chooses the RTS smoother's settings on one half of the 44 pyshoe-vicon trials and
//! reports both halves (docs/results/smoother.md).
//!
//! Split, fixed before any result was looked at: the trials sorted by name, positions
//! 1, 3, 5, ... (1-based) are the tuning half A, positions 2, 4, ... the held-out half B.
//! Every trial uses its stored `zv_shoe_opt` flags. The criterion on A is the sum of the
//! mean 2D and 3D ARMSE (pyshoe's definition, [`footmark_ins::eval`]).
//!
//! `cargo run --release -p footmark-ins --example smoother_split [-- --json]`
//! (FOOTMARK_SHARED as for the tests).

use footmark_ins::ekf::{BiasConfig, EkfConfig, LevelConfig, Smoother, ZaruConfig};
use footmark_ins::eval::{evaluate_trial_with, TrialErrors, ZvSource};
use footmark_io::{read_pyshoe_mat, PyshoeTrial};
use footmark_testdata::shared_dir;

#[derive(Clone, Copy)]
struct Candidate {
    smoother: Smoother,
    cfg: EkfConfig,
}

fn describe(c: &Candidate) -> String {
    let k = &c.cfg;
    let mut s = format!(
        "{:?} acc {} gyro {:.5} zupt {}",
        c.smoother, k.sigma_acc, k.sigma_gyro, k.sigma_zupt
    );
    if let Some(b) = k.biases {
        s += &format!(
            " biases(aw {} gw {} a0 {} g0 {})",
            b.accel_walk, b.gyro_walk, b.accel_init_std, b.gyro_init_std
        );
    }
    if let Some(z) = k.zaru {
        s += &format!(" zaru {}", z.sigma);
    }
    if let Some(l) = k.level {
        s += &format!(" level {}", l.sigma);
    }
    s
}

fn mean(trials: &[&PyshoeTrial], c: &Candidate) -> (f64, f64) {
    let zv = ZvSource::Stored("zv_shoe_opt".into());
    let e: Vec<TrialErrors> = trials
        .iter()
        .map(|t| {
            evaluate_trial_with(t, &zv, &c.cfg, c.smoother)
                .unwrap_or_else(|e| panic!("{}: {e}", describe(c)))
        })
        .collect();
    let n = e.len() as f64;
    (
        e.iter().map(|x| x.armse_2d).sum::<f64>() / n,
        e.iter().map(|x| x.armse_3d).sum::<f64>() / n,
    )
}

fn candidates() -> Vec<Candidate> {
    let base = EkfConfig::footmark();
    let mut out = vec![];
    for level in [None, Some(0.003), Some(0.01), Some(0.03)] {
        for smoother in [Smoother::None, Smoother::Rts] {
            for sigma_zupt in [0.005, 0.01, 0.02, 0.03] {
                for sigma_acc in [0.25, 0.5, 1.0] {
                    for sigma_gyro in [0.25f64, 0.5, 1.0] {
                        out.push(Candidate {
                            smoother,
                            cfg: EkfConfig {
                                sigma_zupt,
                                sigma_acc,
                                sigma_gyro: sigma_gyro.to_radians(),
                                level: level.map(|sigma| LevelConfig { sigma }),
                                ..base
                            },
                        });
                    }
                }
            }
        }
    }
    // bias states (and ZARU), smoother on, the preset's noise, with and without the level
    // floor
    for level in [None, Some(0.01)] {
        for gyro_init_std in [1e-4, 1e-3, 5e-3] {
            for accel_init_std in [1e-3, 0.01, 0.05] {
                for zaru in [None, Some(0.05), Some(0.2), Some(1.0)] {
                    out.push(Candidate {
                        smoother: Smoother::Rts,
                        cfg: EkfConfig {
                            biases: Some(BiasConfig {
                                accel_walk: 1e-4,
                                gyro_walk: 1e-5,
                                accel_init_std,
                                gyro_init_std,
                            }),
                            zaru: zaru.map(|sigma| ZaruConfig { sigma }),
                            level: level.map(|sigma| LevelConfig { sigma }),
                            covariance: footmark_ins::ekf::CovarianceMath::Dense,
                            ..base
                        },
                    });
                }
            }
        }
    }
    out
}

fn main() {
    let json = std::env::args().any(|a| a == "--json");
    let dir = shared_dir().join("data/pyshoe-vicon");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 44, "{}: expected 44 trials", dir.display());
    let trials: Vec<PyshoeTrial> = files
        .iter()
        .map(|f| read_pyshoe_mat(f).unwrap_or_else(|e| panic!("{}: {e}", f.display())))
        .collect();
    let a: Vec<&PyshoeTrial> = trials.iter().step_by(2).collect();
    let b: Vec<&PyshoeTrial> = trials.iter().skip(1).step_by(2).collect();
    let all: Vec<&PyshoeTrial> = trials.iter().collect();
    let mut best: Option<(f64, Candidate)> = None;
    let mut rows = vec![];
    for c in candidates() {
        let (e2, e3) = mean(&a, &c);
        eprintln!("A {e2:.4} {e3:.4}  {}", describe(&c));
        rows.push(
            serde_json::json!({"candidate": describe(&c), "a_armse_2d": e2, "a_armse_3d": e3}),
        );
        if best.as_ref().is_none_or(|(s, _)| e2 + e3 < *s) {
            best = Some((e2 + e3, c));
        }
    }
    let Some((_, chosen)) = best else {
        return;
    };
    let default = Candidate {
        smoother: Smoother::None,
        cfg: EkfConfig::footmark(),
    };
    let rts_default = Candidate {
        smoother: Smoother::Rts,
        ..default
    };
    let rts_level = Candidate {
        smoother: Smoother::Rts,
        cfg: EkfConfig {
            level: Some(LevelConfig { sigma: 0.01 }),
            ..EkfConfig::footmark()
        },
    };
    let mut report = vec![];
    for (name, c) in [
        ("forward, footmark preset", default),
        ("rts, footmark preset", rts_default),
        ("rts + level 0.01 m", rts_level),
        ("chosen on A", chosen),
    ] {
        let (a2, a3) = mean(&a, &c);
        let (b2, b3) = mean(&b, &c);
        let (l2, l3) = mean(&all, &c);
        println!(
            "{name:<26} A {a2:.4} {a3:.4} | B {b2:.4} {b3:.4} | all {l2:.4} {l3:.4}  [{}]",
            describe(&c)
        );
        report.push(serde_json::json!({
            "name": name, "settings": describe(&c), "cfg": c.cfg, "smoother": c.smoother,
            "a": [a2, a3], "b": [b2, b3], "all": [l2, l3],
        }));
    }
    if json {
        println!(
            "{}",
            serde_json::json!({ "split": "sorted names; A = odd positions (1-based), B = even", "report": report, "candidates_on_a": rows })
        );
    }
}
