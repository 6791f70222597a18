//! footmark-tags: AprilTag markers (sheets, detection, camera ground truth).
