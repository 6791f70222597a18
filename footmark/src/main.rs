//! `footmark`: the command-line program. `main` only parses arguments and dispatches to
//! one module per subcommand under `cmd/`, each a thin shell over the libraries.

// The doc comments of the commands' options are clap's --help text: units in brackets
// (`[m]`, `[Hz]`) and `G_<detector>_opt` are what a user reads there, not links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

#[macro_use]
mod json_out;
mod cmd;
mod vision;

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
    /// Marker map from total-station observations: chain, loop closure, SDP relaxation
    Survey(cmd::survey::Args),
    /// What a survey file (GSI-8/16, LandXML, CSV) says, point by point, before a survey run
    Points(cmd::points::Args),
    /// Zero-velocity detector statistic and decisions per sample (SHOE, ARED, AMVD, MBGTD)
    Detect(cmd::detect::Args),
    /// Zero-velocity-aided INS (error-state EKF) on one IMU file
    Ins(cmd::ins::Args),
    /// INS on every pyshoe-vicon trial of a folder, scored as pyshoe does (ARMSE) and by RMSE
    ViconEval(cmd::vicon_eval::Args),
    /// F-beta-optimal zero-velocity threshold against motion-capture truth (paper IV-A)
    Tune(cmd::tune::Args),
    /// Train a motion classifier (RBF SVM) on labelled recordings
    Train(cmd::train::Args),
    /// Train the learned zero-velocity detector (LSTM) on pyshoe-vicon trials, days held out
    TrainZv(cmd::train_zv::Args),
    /// Classify the motion of a recording with a trained model
    Classify(cmd::classify::Args),
    /// Simulated campaigns with known truth: hallway, mocap circle, classifier, survey
    Simulate(cmd::simulate::Args),
    /// Figures, tables, report PDF and index.html from a folder of result JSON files
    Report(cmd::report::Args),
    /// The whole pipeline on simulated data, ending in a report (`make demo`)
    Demo(cmd::demo::Args),
    /// One trajectory (TUM, CSV, pyshoe .mat) against a dense truth or a marker map: APE, ARMSE, drift per 10 m
    Score(cmd::score::Args),
    /// Footprints (one per stance of the foot) from a dense truth: the footprint CSV of a campaign
    Footprints(cmd::footprints::Args),
    /// Hallway benchmark of a campaign manifest: trigger and frame alignment, furthest-point error, Table II
    Bench(cmd::bench::Args),
    /// Printable AprilTag (tag36h11) sheets, SVG and PDF at true size (runs footmark-vision)
    #[command(disable_help_flag = true)]
    Tags(vision::Forwarded),
    /// AprilTag detections (id, corners, margin) in a JPEG or PNG image (runs footmark-vision)
    #[command(disable_help_flag = true)]
    DetectTags(vision::Forwarded),
    /// Camera poses in the navigation frame from AprilTags and a marker map, TUM output (runs footmark-vision)
    #[command(disable_help_flag = true)]
    CameraGt(vision::Forwarded),
}

fn main() -> ExitCode {
    json_out::default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Tags(f) => return exit(vision::forward("tags", f)),
        Command::DetectTags(f) => return exit(vision::forward("detect-tags", f)),
        Command::CameraGt(f) => return exit(vision::forward("camera-gt", f)),
        Command::Info(a) => cmd::info::run(a),
        Command::Survey(a) => cmd::survey::run(a),
        Command::Points(a) => cmd::points::run(a),
        Command::Detect(a) => cmd::detect::run(a),
        Command::Ins(a) => cmd::ins::run(a),
        Command::ViconEval(a) => cmd::vicon_eval::run(a),
        Command::Tune(a) => cmd::tune::run(a),
        Command::Train(a) => cmd::train::run(a),
        Command::TrainZv(a) => cmd::train_zv::run(a),
        Command::Classify(a) => cmd::classify::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Report(a) => cmd::report::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Score(a) => cmd::score::run(a),
        Command::Footprints(a) => cmd::footprints::run(a),
    };
    exit(result.map(|()| ExitCode::SUCCESS))
}

/// The exit code of a command, its error (if any) printed on stderr.
fn exit(result: anyhow::Result<ExitCode>) -> ExitCode {
    result.unwrap_or_else(|e| {
        errln!(
            "footmark: error: {}",
            json_out::printable(&format!("{e:#}"))
        );
        ExitCode::FAILURE
    })
}
