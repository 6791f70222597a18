//! `footmark info`: a summary of an IMU file (the pipeline is
//! `footmark_study::info_run::summarise`).

use super::common::{print_json, ImuInput};
use footmark_study::info_run::{summarise, topics_text};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark info ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --json\n  footmark info walk.csv --accel-unit g --gyro-unit deg --rate 125\n  footmark info MT_012005D6-000.txt    (an Xsens MT Manager export, as it comes)"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz]),
    /// a vendor's export (Xsens MT Manager, MicroStrain SensorConnect, gaitmap), or a ROS
    /// bag (MCAP): its topics are listed, its sensor_msgs/Imu topic read
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let csv = a.input.csv_options();
    let is_bag = matches!(
        footmark_io::layout_of(&a.file, &csv),
        Ok(footmark_io::Layout::Bag(_))
    );
    if is_bag && !a.json {
        // the topics first: they tell what --topic to give when the reading fails
        outln!("{}", a.file.display())?;
        outln!("{}", topics_text(&footmark_io::bag_topics(&a.file)?))?;
    }
    let v = summarise(&a.file, &csv, a.input.strictness(), &mut super::ins::Stderr)?;
    if a.json {
        print_json(&serde_json::to_value(&v)?)
    } else {
        outln!("{}", v.text())
    }
}
