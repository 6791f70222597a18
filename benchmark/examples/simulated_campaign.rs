//! Writes and runs the simulated campaign, printing Table II and the findings.
//!
//! `cargo run --release -p footmark-benchmark --example simulated_campaign -- DIR [SUBJECTS] [TRIALS_PER_KIND] [SEED]`

use footmark_benchmark::{run_campaign, write_results, RunOptions, SimulatedCampaign};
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
    let r = run_campaign(&manifest, &RunOptions::default())?;
    write_results(&r, &dir.join("bench"))?;
    println!("{}", r.table2.to_markdown());
    println!("{}", serde_json::to_string_pretty(&r.findings)?);
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
    Ok(())
}
