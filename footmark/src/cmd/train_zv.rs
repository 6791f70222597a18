//! `footmark train-zv`: train the learned zero-velocity detector on a folder of
//! pyshoe-vicon trials, score each recording day held out, write the model. The pipeline
//! is `footmark_study::train_zv::train_zv`; this file turns the flags into its
//! configuration.

use super::common::{print_json, ImuInput};
use footmark_ins::learned::{InputSet, TrainOptions};
use footmark_study::train_zv::{train_zv, TrainZvConfig};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example (the shipped model data/zv-lstm.json):\n  footmark train-zv ../shared/data/pyshoe-vicon --out data/zv-lstm.json --json"
)]
pub struct Args {
    /// Folder of pyshoe-vicon .mat trials (targets: their stored flags)
    pub dir: PathBuf,
    /// Where to write the model (JSON)
    #[arg(long)]
    pub out: PathBuf,
    /// The stored flag field to learn
    #[arg(long, default_value = "zv_shoe_opt")]
    pub target: String,
    /// Inputs per sample: relative (where the SHOE statistic sits in its 1 s neighbourhood,
    /// |a|/g - 1, |w|), context (relative and the statistic's level), invariant, axes
    #[arg(long, default_value = "relative", value_parser = parse_inputs)]
    pub inputs: InputSet,
    /// Hidden units per LSTM layer
    #[arg(long, default_value_t = TrainOptions::default().hidden)]
    pub hidden: usize,
    /// LSTM layers
    #[arg(long, default_value_t = TrainOptions::default().layers)]
    pub layers: usize,
    /// Look-ahead of the net [samples]
    #[arg(long, default_value_t = TrainOptions::default().lag_samples)]
    pub lag: usize,
    /// Passes over the data
    #[arg(long, default_value_t = TrainOptions::default().epochs)]
    pub epochs: usize,
    /// Seed of the initial weights and the training windows
    #[arg(long, default_value_t = TrainOptions::default().seed)]
    pub seed: u64,
    /// Zero velocity where the probability exceeds this
    #[arg(long, default_value_t = TrainOptions::default().probability)]
    pub probability: f64,
    /// Skip the leave-one-recording-day-out scores (train the model only)
    #[arg(long)]
    pub no_hold_out: bool,
    #[command(flatten)]
    pub plausibility: super::common::Strict,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn parse_inputs(s: &str) -> Result<InputSet, String> {
    serde_json::from_value(serde_json::Value::String(s.to_string()))
        .map_err(|_| format!("'{s}': expected relative, context, invariant or axes"))
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let options = TrainOptions {
        inputs: a.inputs,
        hidden: a.hidden,
        layers: a.layers,
        lag_samples: a.lag,
        epochs: a.epochs,
        seed: a.seed,
        probability: a.probability,
        ..TrainOptions::default()
    };
    // the command as a user would type it again (the folder and output as given)
    let args: Vec<String> = std::env::args().skip(1).collect();
    let config = TrainZvConfig {
        dir: a.dir.clone(),
        target: a.target.clone(),
        options,
        hold_out_days: !a.no_hold_out,
        command: format!("footmark {}", args.join(" ")),
    };
    let inputs = ImuInput {
        plausibility: a.plausibility,
        ..ImuInput::default()
    };
    let (model, r) = train_zv(&config, &inputs, &|line| errln!("{line}"))?;
    model.save(&a.out)?;
    if a.json {
        print_json(&serde_json::to_value(&r)?)
    } else {
        let mut text = format!(
            "wrote {} (trained on {} trials at {:.1} Hz)",
            a.out.display(),
            r.days.values().map(Vec::len).sum::<usize>(),
            r.rate_hz
        );
        for m in &r.held_out_means {
            text += &format!(
                "\nheld out {:<10} {:>2} trials: 2D ARMSE {:.4} m causal, {:.4} m RTS; 3D {:.4} / {:.4} m; flag agreement {:.3}",
                m.set, m.trials, m.armse_2d_causal, m.armse_2d_rts, m.armse_3d_causal, m.armse_3d_rts, m.agreement
            );
        }
        outln!("{text}")
    }
}
