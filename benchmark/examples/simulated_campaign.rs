//! Writes and runs the simulated campaign, printing Table II and the findings.
//!
//! `cargo run --release -p footmark-benchmark --example simulated_campaign -- DIR [SUBJECTS] [TRIALS_PER_KIND] [SEED]`

use footmark_benchmark::campaign::{ThresholdSpec, VariantSource};
use footmark_benchmark::run::run_loaded;
use footmark_benchmark::{write_results, Campaign, Motion, RunOptions};
use footmark_study::simulated_campaign::SimulatedCampaign;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let dir = PathBuf::from(
        args.get(1)
            .map(String::as_str)
            .unwrap_or("out/sim-campaign"),
    );
    let num = |i: usize, d: u64| -> Result<u64, Box<dyn std::error::Error>> {
        Ok(match args.get(i) {
            Some(s) => s.parse()?,
            None => d,
        })
    };
    let sim = SimulatedCampaign {
        subjects: num(2, 5)? as usize,
        trials_per_kind: num(3, 3)? as usize,
        seed: num(4, 2017)?,
    };
    let t0 = std::time::Instant::now();
    let manifest = sim.write(&dir)?;
    eprintln!(
        "wrote {} in {:.1} s",
        manifest.display(),
        t0.elapsed().as_secs_f64()
    );
    // Table II's variants plus the diagnostic oracle (true motion per marker segment).
    let mut c = Campaign::load(&manifest)?;
    let mut oracle = c.variants[0].clone();
    oracle.name = "gamma_oracle".into();
    if let VariantSource::Ins(i) = &mut oracle.source {
        i.threshold = ThresholdSpec::Oracle;
    }
    c.variants.push(oracle);
    let r = run_loaded(&c, &RunOptions::default())?;
    write_results(&r, &dir.join("bench"))?;
    println!("{}", r.table2.to_markdown());
    println!("Mean furthest-point error [m] per variant (causal alignment):\n");
    println!("| variant | walking | running | run/walk |\n|---|---:|---:|---:|");
    for v in &c.variants {
        let cell = |m: Motion| {
            r.summary
                .iter()
                .find(|s| s.motion == m && s.subject == "all" && s.variant == v.name)
                .map_or("-".to_string(), |s| {
                    format!("{:.2}", s.furthest_point_error_m)
                })
        };
        println!(
            "| {} | {} | {} | {} |",
            v.name,
            cell(Motion::Walking),
            cell(Motion::Running),
            cell(Motion::RunWalk)
        );
    }
    println!();
    println!("{}", serde_json::to_string_pretty(&r.findings)?);
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
    Ok(())
}
