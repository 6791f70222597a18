//! The few ROS messages footmark reads and writes, decoded and encoded by hand: only the
//! fields it needs.
//!
//! - ROS 2 (CDR, OMG XCDR1 as rosbag2 stores it): a 4-byte encapsulation header
//!   (`00 01`: little-endian, `00 00`: big-endian, then two option bytes), then the fields,
//!   each aligned to its own size counted from the byte after the header.
//! - ROS 1: the fields little-endian, packed (no alignment), strings as a u32 length then
//!   the bytes (no NUL), and a `uint32 seq` first in every `std_msgs/Header`.

/// The fields of a `sensor_msgs/Imu` footmark uses (the orientation and the three
/// covariances are skipped).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ImuMsg {
    /// `header.stamp`: whole seconds (ROS 2: int32; ROS 1: uint32).
    pub(crate) sec: i64,
    /// `header.stamp`: nanoseconds into the second (below 10^9).
    pub(crate) nsec: u32,
    /// `header.frame_id`.
    pub(crate) frame_id: String,
    /// `angular_velocity` \[rad/s\].
    pub(crate) gyro: [f64; 3],
    /// `linear_acceleration` \[m/s^2\] (the specific force: gravity included, as REP 145
    /// asks of an IMU driver).
    pub(crate) accel: [f64; 3],
}

/// The serialization of a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Wire {
    /// ROS 2 CDR (with its encapsulation header).
    Cdr,
    /// ROS 1 serialization.
    Ros1,
}

/// A reader over the bytes of one message.
struct Cursor<'a> {
    buf: &'a [u8],
    pos: usize,
    /// Where alignment is counted from (CDR: after the encapsulation header).
    origin: usize,
    little: bool,
    align: bool,
}

impl<'a> Cursor<'a> {
    fn new(buf: &'a [u8], wire: Wire) -> Result<Self, String> {
        match wire {
            Wire::Ros1 => Ok(Self {
                buf,
                pos: 0,
                origin: 0,
                little: true,
                align: false,
            }),
            Wire::Cdr => {
                let Some(head) = buf.get(..4) else {
                    return Err(format!(
                        "{} bytes, shorter than the 4-byte CDR encapsulation header",
                        buf.len()
                    ));
                };
                let little = match (head[0], head[1]) {
                    (0, 1) => true,
                    (0, 0) => false,
                    (a, b) => {
                        return Err(format!(
                            "CDR encapsulation {a:02x} {b:02x} is not plain CDR (00 00 big-endian, \
                             00 01 little-endian): XCDR2 and other encodings are not read"
                        ))
                    }
                };
                Ok(Self {
                    buf,
                    pos: 4,
                    origin: 4,
                    little,
                    align: true,
                })
            }
        }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.align && matches!(n, 2 | 4 | 8) {
            let off = (self.pos - self.origin) % n;
            if off != 0 {
                self.pos += n - off;
            }
        }
        let end = self.pos.checked_add(n).filter(|&e| e <= self.buf.len());
        let Some(end) = end else {
            return Err(format!(
                "the message ends ({} bytes) before its field {what}",
                self.buf.len()
            ));
        };
        let s = &self.buf[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b: [u8; 4] = self.take(4, what)?.try_into().expect("4 bytes");
        Ok(if self.little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        let b: [u8; 8] = self.take(8, what)?.try_into().expect("8 bytes");
        Ok(if self.little {
            f64::from_le_bytes(b)
        } else {
            f64::from_be_bytes(b)
        })
    }

    fn vec3(&mut self, what: &str) -> Result<[f64; 3], String> {
        Ok([self.f64(what)?, self.f64(what)?, self.f64(what)?])
    }

    fn skip_f64(&mut self, n: usize, what: &str) -> Result<(), String> {
        for _ in 0..n {
            self.f64(what)?;
        }
        Ok(())
    }

    /// A string: u32 length, then the bytes (CDR: the length counts a final NUL).
    fn string(&mut self, what: &str, cdr: bool) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let bytes = self.take(n, what)?;
        let bytes = if cdr {
            bytes.strip_suffix(&[0]).unwrap_or(bytes)
        } else {
            bytes
        };
        String::from_utf8(bytes.to_vec()).map_err(|_| format!("{what} is not UTF-8 text"))
    }

    /// `std_msgs/Header`: stamp (seconds, nanoseconds) and frame_id.
    fn header(&mut self, wire: Wire) -> Result<(i64, u32, String), String> {
        if wire == Wire::Ros1 {
            self.u32("header.seq")?;
        }
        let sec_raw = self.u32("header.stamp.sec")?;
        let sec = match wire {
            Wire::Cdr => sec_raw as i32 as i64,
            Wire::Ros1 => sec_raw as i64,
        };
        let nsec = self.u32("header.stamp.nanosec")?;
        if nsec >= 1_000_000_000 {
            return Err(format!(
                "header.stamp.nanosec {nsec} is not below 10^9 (not a time stamp)"
            ));
        }
        let frame = self.string("header.frame_id", wire == Wire::Cdr)?;
        Ok((sec, nsec, frame))
    }
}

/// Decodes a `sensor_msgs/Imu` (`sensor_msgs/msg/Imu` in ROS 2), or says which field
/// is missing or malformed.
pub(crate) fn decode_imu(buf: &[u8], wire: Wire) -> Result<ImuMsg, String> {
    let mut c = Cursor::new(buf, wire)?;
    let (sec, nsec, frame_id) = c.header(wire)?;
    c.skip_f64(4, "orientation")?;
    c.skip_f64(9, "orientation_covariance")?;
    let gyro = c.vec3("angular_velocity")?;
    c.skip_f64(9, "angular_velocity_covariance")?;
    let accel = c.vec3("linear_acceleration")?;
    c.skip_f64(9, "linear_acceleration_covariance")?;
    Ok(ImuMsg {
        sec,
        nsec,
        frame_id,
        gyro,
        accel,
    })
}

/// A pose of a trajectory message: time stamp, position \[m\] and orientation (unit
/// quaternion w, x, y, z), in the message's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PoseMsg {
    /// `header.stamp` whole seconds.
    pub(crate) sec: i64,
    /// `header.stamp` nanoseconds.
    pub(crate) nsec: u32,
    /// `pose.position` \[m\].
    pub(crate) position: [f64; 3],
    /// `pose.orientation` (w, x, y, z).
    pub(crate) orientation: [f64; 4],
}

impl PoseMsg {
    fn pose(c: &mut Cursor) -> Result<([f64; 3], [f64; 4]), String> {
        let p = c.vec3("pose.position")?;
        let (x, y, z, w) = (
            c.f64("pose.orientation")?,
            c.f64("pose.orientation")?,
            c.f64("pose.orientation")?,
            c.f64("pose.orientation")?,
        );
        Ok((p, [w, x, y, z]))
    }
}

/// Decodes a `geometry_msgs/PoseStamped`.
pub(crate) fn decode_pose_stamped(buf: &[u8], wire: Wire) -> Result<PoseMsg, String> {
    let mut c = Cursor::new(buf, wire)?;
    let (sec, nsec, _) = c.header(wire)?;
    let (position, orientation) = PoseMsg::pose(&mut c)?;
    Ok(PoseMsg {
        sec,
        nsec,
        position,
        orientation,
    })
}

/// Decodes a `nav_msgs/Odometry` (its pose; the child frame, the covariances and the
/// twist are skipped).
pub(crate) fn decode_odometry(buf: &[u8], wire: Wire) -> Result<PoseMsg, String> {
    let mut c = Cursor::new(buf, wire)?;
    let (sec, nsec, _) = c.header(wire)?;
    c.string("child_frame_id", wire == Wire::Cdr)?;
    let (position, orientation) = PoseMsg::pose(&mut c)?;
    Ok(PoseMsg {
        sec,
        nsec,
        position,
        orientation,
    })
}

/// Decodes a `nav_msgs/Path`: its poses (each a `PoseStamped`).
pub(crate) fn decode_path(buf: &[u8], wire: Wire) -> Result<Vec<PoseMsg>, String> {
    let mut c = Cursor::new(buf, wire)?;
    c.header(wire)?;
    let n = c.u32("poses")? as usize;
    // each pose takes at least 7 doubles: a count beyond the bytes left is malformed
    if n > buf.len() / 56 {
        return Err(format!(
            "poses: {n} poses cannot fit in the message's {} bytes",
            buf.len()
        ));
    }
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let (sec, nsec, _) = c.header(wire)?;
        let (position, orientation) = PoseMsg::pose(&mut c)?;
        out.push(PoseMsg {
            sec,
            nsec,
            position,
            orientation,
        });
    }
    Ok(out)
}

/// A little-endian CDR writer (alignment from after the encapsulation header).
struct CdrOut {
    buf: Vec<u8>,
}

impl CdrOut {
    fn new() -> Self {
        Self {
            buf: vec![0, 1, 0, 0],
        }
    }

    fn align(&mut self, n: usize) {
        while !(self.buf.len() - 4).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
}

/// Encodes a `geometry_msgs/msg/PoseStamped` in little-endian CDR.
pub(crate) fn encode_pose_stamped(p: &PoseMsg, frame_id: &str) -> Vec<u8> {
    let mut w = CdrOut::new();
    w.u32(p.sec as i32 as u32);
    w.u32(p.nsec);
    w.string(frame_id);
    for v in p.position {
        w.f64(v);
    }
    let [qw, qx, qy, qz] = p.orientation;
    for v in [qx, qy, qz, qw] {
        w.f64(v);
    }
    w.buf
}

/// Encodes a `sensor_msgs/msg/Imu` in little-endian CDR: the stamp, `frame_id`, the
/// angular rate \[rad/s\] and the specific force \[m/s^2\]; no orientation (its
/// covariance's first element -1, as the message definition says for "no estimate"),
/// covariances 0 ("unknown").
pub(crate) fn encode_imu(m: &ImuMsg) -> Vec<u8> {
    let mut w = CdrOut::new();
    w.u32(m.sec as i32 as u32);
    w.u32(m.nsec);
    w.string(&m.frame_id);
    for v in [0.0, 0.0, 0.0, 1.0] {
        w.f64(v);
    }
    w.f64(-1.0);
    for _ in 0..8 {
        w.f64(0.0);
    }
    for v in m.gyro {
        w.f64(v);
    }
    for _ in 0..9 {
        w.f64(0.0);
    }
    for v in m.accel {
        w.f64(v);
    }
    for _ in 0..9 {
        w.f64(0.0);
    }
    w.buf
}

/// The ROS 2 message definition of `sensor_msgs/msg/Imu` (`ros2msg`, with its
/// dependencies), as rosbag2 stores it.
pub(crate) const IMU_ROS2MSG: &str = "std_msgs/Header header
geometry_msgs/Quaternion orientation
float64[9] orientation_covariance
geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance
geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance

================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id

================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec

================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1

================================================================================
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
";

/// The ROS 2 message definition of `geometry_msgs/msg/PoseStamped` (`ros2msg` schema:
/// the message, then each dependency after a line of `=`), as rosbag2 stores it.
pub(crate) const POSE_STAMPED_ROS2MSG: &str = "std_msgs/Header header
geometry_msgs/Pose pose

================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id

================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec

================================================================================
MSG: geometry_msgs/Pose
Point position
Quaternion orientation

================================================================================
MSG: geometry_msgs/Point
float64 x
float64 y
float64 z

================================================================================
MSG: geometry_msgs/Quaternion
float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

#[cfg(test)]
mod tests {
    use super::*;

    /// A CDR Imu as rosbag2 writes it, by hand: stamp, frame "imu", then the doubles.
    fn imu_cdr(little: bool) -> Vec<u8> {
        let mut b = vec![0, little as u8, 0, 0];
        let u = |b: &mut Vec<u8>, v: u32| {
            b.extend_from_slice(&if little {
                v.to_le_bytes()
            } else {
                v.to_be_bytes()
            })
        };
        u(&mut b, 7);
        u(&mut b, 500_000_000);
        u(&mut b, 4);
        b.extend_from_slice(b"imu\0");
        // 4 + 4 + 4 + 4 = 16 bytes after the header: doubles aligned already
        let mut d = |v: f64| {
            b.extend_from_slice(&if little {
                v.to_le_bytes()
            } else {
                v.to_be_bytes()
            })
        };
        for i in 0..4 {
            d(i as f64);
        }
        for _ in 0..9 {
            d(-1.0);
        }
        for v in [0.1, 0.2, 0.3] {
            d(v);
        }
        for _ in 0..9 {
            d(0.0);
        }
        for v in [1.5, -2.5, 9.81] {
            d(v);
        }
        for _ in 0..9 {
            d(0.0);
        }
        b
    }

    #[test]
    fn cdr_imu_decodes_in_both_byte_orders() {
        for little in [true, false] {
            let m = decode_imu(&imu_cdr(little), Wire::Cdr).unwrap();
            assert_eq!((m.sec, m.nsec), (7, 500_000_000));
            assert_eq!(m.frame_id, "imu");
            assert_eq!(m.gyro, [0.1, 0.2, 0.3]);
            assert_eq!(m.accel, [1.5, -2.5, 9.81]);
        }
        let b = imu_cdr(true);
        assert_eq!(
            decode_imu(&b[..b.len() - 80], Wire::Cdr).unwrap_err(),
            format!(
                "the message ends ({} bytes) before its field linear_acceleration",
                b.len() - 80
            )
        );
        let mut x = b.clone();
        x[1] = 7;
        assert!(decode_imu(&x, Wire::Cdr)
            .unwrap_err()
            .starts_with("CDR encapsulation 00 07 is not plain CDR"));
    }

    #[test]
    fn imu_encodes_as_the_hand_written_message() {
        let m = decode_imu(&imu_cdr(true), Wire::Cdr).unwrap();
        let b = encode_imu(&m);
        assert_eq!(decode_imu(&b, Wire::Cdr).unwrap(), m);
        // header 4 + stamp 8 + "imu\0" 8, then 4 + 9 + 3 + 9 + 3 + 9 doubles
        assert_eq!(b.len(), 4 + 16 + 37 * 8);
    }

    #[test]
    fn pose_stamped_round_trips_with_alignment() {
        let p = PoseMsg {
            sec: 12,
            nsec: 345,
            position: [1.0, -2.0, 0.25],
            orientation: [0.5, 0.5, -0.5, 0.5],
        };
        // frame "map": 4 + 4 + 4 + 4 bytes, then the doubles (no padding needed); a
        // 5-byte frame needs padding
        for frame in ["map", "odom1"] {
            let b = encode_pose_stamped(&p, frame);
            assert_eq!(decode_pose_stamped(&b, Wire::Cdr).unwrap(), p);
        }
        assert_eq!(encode_pose_stamped(&p, "map").len(), 4 + 16 + 56);
        assert_eq!(encode_pose_stamped(&p, "odom1").len(), 4 + 20 + 4 + 56);
    }
}
