//! `footmark simulate`: simulated campaigns with known truth (IMU, triggers, labels, survey).

use super::common::print_json;
use footmark_sim::SensorModel;
use footmark_study::simulate::{self as simulate, SimIndex, SimulateConfig};
use footmark_study::summaries::SimulateSummary;
use std::path::PathBuf;

/// Which campaign to simulate.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scenario {
    /// The paper's hallway: subjects x {walk, run, run_walk} x 3 trials, plus training data
    Hallway,
    /// Motion-capture circle sessions: walking and running, 10 laps of a 3 m circle
    Mocap,
    /// Classifier data: the six motion types per subject on the circle (ladder: 10 climbs)
    Classifier,
    /// The hallway's marker survey (forward and backward passes, layout, truth)
    Survey,
}
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark simulate --scenario hallway --subjects 5 --seed 1 --out out/sim/hallway --json\n  footmark simulate --scenario mocap --subjects 2 --seed 7 --out out/sim/mocap\n  footmark simulate --scenario survey --seed 3 --out out/sim/survey"
)]
pub struct Args {
    /// Campaign to simulate
    #[arg(long, value_enum)]
    pub scenario: Scenario,
    /// Number of subjects (ids 1..=N, each with seeded gait variation)
    #[arg(long, default_value_t = 5)]
    pub subjects: usize,
    /// Seed: the same seed gives byte-identical files
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output folder (created if missing)
    #[arg(long)]
    pub out: PathBuf,
    /// Noise-free sensor (no noise, bias, scale, misalignment, jitter or saturation)
    #[arg(long)]
    pub ideal: bool,
    /// IMU sample rate \[Hz\]
    #[arg(long, value_name = "HZ", default_value_t = 125.0)]
    pub rate: f64,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// The flags as the library's configuration.
fn config(a: &Args) -> SimulateConfig {
    let sensor = if a.ideal {
        SensorModel::ideal(a.rate)
    } else {
        SensorModel {
            sample_rate_hz: a.rate,
            ..SensorModel::default()
        }
    };
    let scenario = match a.scenario {
        Scenario::Hallway => simulate::Scenario::Hallway,
        Scenario::Mocap => simulate::Scenario::Mocap,
        Scenario::Classifier => simulate::Scenario::Classifier,
        Scenario::Survey => simulate::Scenario::Survey,
    };
    SimulateConfig {
        scenario,
        subjects: a.subjects,
        seed: a.seed,
        out: a.out.clone(),
        sensor,
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let done = simulate::simulate(&config(&a))?;
    let recordings = done.index.recordings();
    let trials = recordings.len();
    let samples: u64 = recordings.iter().map(|t| t.samples as u64).sum();
    let scenario = done.index.scenario().to_string();
    let index_path = done.index_path.display().to_string();
    if a.json {
        let summary = SimulateSummary {
            format: SimulateSummary::format(),
            version: SimulateSummary::version(),
            scenario,
            seed: a.seed,
            subjects: a.subjects,
            out: a.out.display().to_string(),
            index: index_path,
            trials,
            samples,
            elapsed_s: started.elapsed().as_secs_f64(),
        };
        return print_json(&serde_json::to_value(&summary)?);
    }
    let what = match &done.index {
        // a survey writes files, no IMU trials
        SimIndex::Survey(s) => format!("{} files", s.files.len()),
        _ => format!("{trials} trials, {samples} samples"),
    };
    let elapsed = started.elapsed().as_secs_f64();
    outln!("{scenario}: {what}, index {index_path} ({elapsed:.1} s)")?;
    Ok(())
}
