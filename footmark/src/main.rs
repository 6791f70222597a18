//! `footmark`: the command-line program. `main` only parses arguments and dispatches to
//! one module per subcommand under `cmd/`, each a thin shell over the libraries.

mod cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "footmark",
    version,
    about = "Foot-mounted inertial navigation research: INS, survey, benchmark, reports",
    long_about = None,
    after_help = "Run `footmark <COMMAND> --help` for a command's options and an example."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Summarise an IMU file (samples, duration, rate, gaps, ground truth)
    Info(cmd::info::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(a) => cmd::info::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("footmark: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
