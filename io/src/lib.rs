//! Readers and writers: pyshoe's MATLAB files, CSV (footmark's plain layout and vendors'
//! exports: Xsens MT Manager, MicroStrain SensorConnect, gaitmap), trajectories (CSV and
//! TUM).
//!
//! Every reader names the file and the row, column or field of any defect; every writer
//! writes atomically (`footmark_core::atomic`: a temporary file in the same folder, then a
//! rename). Units SI (m/s^2, rad/s, s, m) once read; frames as in `footmark-core`.

#![warn(missing_docs)]

mod bag;
mod csv_imu;
mod csv_stream;
mod curves;
mod error;
mod mat;
mod spellings;
mod traj_in;
mod traj_out;
mod traj_stream;
mod vendor;
mod zv_flags;

pub use bag::{
    bag_kind, bag_seconds, bag_topics, imu_time_origin, read_bag_imu, write_imu_mcap, BagKind,
    BagReport, BagStream, BagTime, PoseMcap, TopicInfo, BAG_BLOCK_SAMPLES, CLOCK_SPREAD_S,
    POSE_FRAME, POSE_TOPIC,
};
pub use csv_imu::{
    parse_csv_bytes, read_csv, write_imu_csv, AccelUnit, CsvOptions, GyroUnit, TimeUnit,
};
pub use csv_stream::{is_cr_only, CsvStream, SampleBlock, MAX_LINE_BYTES};
pub use curves::{read_curves_csv, write_curves_csv, CurvePoint, CURVES_HEADER};
pub use error::{
    check_findings, check_plausible, finding_text, read_pyshoe_mat_checked, ReadError,
};
pub use mat::{parse_pyshoe_mat, read_pyshoe_mat, write_mat, MatValue, PyshoeTrial};
pub use traj_in::{
    parse_trajectory, read_trajectory, read_trajectory_topic, ExternalTrajectory, TrajFrame,
    TrajInFormat, TrajReadOptions, TRAJ_MAX_COORD_M, TRAJ_MAX_GAP_S, TRAJ_RATE_RANGE_HZ,
};
pub use traj_out::{
    write_trajectory, write_trajectory_csv, write_trajectory_streamed, write_trajectory_tum,
    TrajectoryFormat,
};
pub use traj_stream::{
    write_trajectory_blocks, write_trajectory_blocks_at, StateBlock, TrajectoryLines,
};
pub use vendor::{detect as detect_layout, layout_of, Convention, Layout};
pub use zv_flags::{read_zv_flags, write_zv_flags};

use footmark_core::ImuLog;
use std::path::Path;

/// Reads an IMU file by its extension: `.mat` (pyshoe layout), a ROS bag ([`bag_kind`]:
/// its Imu topic, [`read_bag_imu`]) or anything else as CSV (footmark's plain layout or
/// a vendor's export, detected: [`Layout`]).
/// Both readers reject data no IMU records ([`footmark_core::ImuLog::plausibility`] errors).
pub fn read_imu(path: &Path, csv: &CsvOptions) -> Result<ImuLog, ReadError> {
    Ok(read_imu_checked(path, csv, false)?.0)
}

/// [`read_imu`], with the plausibility warnings (unit mistakes a user may mean) returned
/// beside the log, or, with `strict`, turned into errors.
pub fn read_imu_checked(
    path: &Path,
    csv: &CsvOptions,
    strict: impl Into<footmark_core::imu::Strictness>,
) -> Result<(ImuLog, Vec<footmark_core::imu::Finding>), ReadError> {
    let is_mat = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"));
    let (log, notes) = if is_mat {
        (read_pyshoe_mat(path)?.log, Vec::new())
    } else if bag_kind(path).is_some() {
        let (log, _, notes) = read_bag_imu(path, csv.topic.as_deref(), csv.bag_time)?;
        (log, notes)
    } else {
        csv_imu::read_csv_noted(path, csv)?
    };
    // the reader's findings (rows left out, channels chosen) first, then the data's
    let mut findings = notes;
    findings.extend(log.plausibility());
    let findings = check_findings(path, findings, strict)?;
    Ok((log, findings))
}
