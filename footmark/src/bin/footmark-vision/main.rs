//! `footmark-vision`: the AprilTag commands of footmark (sheets, detection, camera ground
//! truth). A program of its own because it links OpenCV, whose start-up cost every other
//! command would otherwise pay; `footmark tags|detect-tags|camera-gt ...` runs it.

// The doc comments of the commands' options are clap's --help text: units in brackets
// (`[m]`, `[Hz]`) and `G_<detector>_opt` are what a user reads there, not links or HTML.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

#[path = "../../json_out.rs"]
#[macro_use]
mod json_out;
mod camera_gt;
mod detect_tags;
mod tags;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "footmark-vision",
    version,
    about = "AprilTag sheets, detection and camera ground truth (footmark's vision commands)",
    long_about = None,
    after_help = "Usually run as `footmark <COMMAND>`, which forwards here."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Printable AprilTag (tag36h11) sheets, SVG and PDF at true size
    Tags(tags::Args),
    /// AprilTag detections (id, corners, margin) in a JPEG or PNG image
    DetectTags(detect_tags::Args),
    /// Camera poses in the navigation frame from AprilTags and a marker map (TUM output)
    CameraGt(camera_gt::Args),
}

fn main() -> ExitCode {
    json_out::default_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Tags(a) => tags::run(a),
        Command::DetectTags(a) => detect_tags::run(a),
        Command::CameraGt(a) => camera_gt::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            errln!(
                "footmark: error: {}",
                json_out::printable(&format!("{e:#}"))
            );
            ExitCode::FAILURE
        }
    }
}
