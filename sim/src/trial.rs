//! Running a plan: exact kinematics, then the sensor and motion-capture models.

use super::gait::{Kind, Timeline};
use super::motion::mix;
use super::sensor::SensorErrors;
use super::{MocapModel, MotionType, PathPlan, SensorModel, SimError, Subject};
use footmark_core::{ImuLog, NavState, Trajectory};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Exp, StandardNormal};

/// What to simulate besides the motion: the IMU's errors and, optionally, motion capture.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimOptions {
    /// The IMU error model (also its rate, mounting and the site's gravity).
    pub sensor: SensorModel,
    /// `Some`: `log.truth` holds motion-capture positions (noise, dropouts as NaN rows)
    /// interpolated to the IMU time stamps; `None`: exact sensor positions.
    pub mocap: Option<MocapModel>,
}

/// One simulated trial with its truth.
#[derive(Debug, Clone)]
pub struct SimTrial {
    /// IMU samples (sensor frame, with the sensor model's errors); `truth`: sensor positions
    /// \[m\] in the navigation frame at each sample (exact, or from the motion-capture model).
    pub log: ImuLog,
    /// True state at each IMU sample: `t` the true sample instants \[s\] (the log's stamps
    /// carry jitter), `p` \[m\] and `v` \[m/s\] of the sensor, `q` sensor -> navigation frame.
    pub truth: Trajectory,
    /// Per sample: the foot is truly still (mid-stance or standing).
    pub stance: Vec<bool>,
    /// Per sample: the motion being performed.
    pub motion: Vec<MotionType>,
    /// Trigger press times \[s\] (log time base): marker pass plus human delay and jitter.
    pub triggers: Vec<f64>,
    /// Marker numbers (1-based) in the order of `triggers`.
    pub marker_visits: Vec<footmark_core::hallway::MarkerId>,
    /// True times \[s\] the foot stands on each visited marker (arrival; at the start marker,
    /// shortly before leaving): the instant a perfect trigger would fire.
    pub marker_pass_s: Vec<f64>,
}

/// Standard deviation \[s\] of the handheld trigger's press time around the subject's delay.
pub const TRIGGER_JITTER_S: f64 = 0.05;

/// Simulates `subject` following `plan` with `options`; the same inputs and `seed` give the
/// same trial, bit for bit. Time starts at 0 s.
pub fn simulate(
    plan: &PathPlan,
    subject: &Subject,
    options: &SimOptions,
    seed: u64,
) -> Result<SimTrial, SimError> {
    let sensor = &options.sensor;
    sensor.validate()?;
    if let Some(m) = &options.mocap {
        m.validate()?;
    }
    let mut rng_gait = ChaCha8Rng::seed_from_u64(mix(seed, 1));
    let mut rng_err = ChaCha8Rng::seed_from_u64(mix(seed, 2));
    let mut rng_noise = ChaCha8Rng::seed_from_u64(mix(seed, 3));
    let mut rng_mocap = ChaCha8Rng::seed_from_u64(mix(seed, 4));
    let mut rng_trig = ChaCha8Rng::seed_from_u64(mix(seed, 5));

    let tl = Timeline::build(plan, subject, &mut rng_gait)?;
    let dt = 1.0 / sensor.sample_rate_hz;
    let total = tl.duration_s();
    let n = (total / dt).floor() as usize + 1;
    if n < 2 {
        return Err(SimError::Plan(format!("the motion lasts only {total} s")));
    }
    let errs = draw_errors(sensor, &mut rng_err);
    let s = sample(&tl, sensor, &errs, n, &mut rng_noise);
    let truth_pos: Vec<Vector3<f64>> = match &options.mocap {
        None => s.states.iter().map(|s| s.p).collect(),
        Some(m) => mocap_positions(&tl, m, &s.t_true, &mut rng_mocap),
    };
    let trig = triggers(&tl, subject, s.t_log[n - 1], &mut rng_trig);
    let log = ImuLog::new(s.t_log, s.accel, s.gyro, Some(truth_pos))?;
    Ok(SimTrial {
        log,
        truth: Trajectory {
            t: s.t_true,
            states: s.states,
        },
        stance: s.stance,
        motion: s.motion,
        triggers: trig.presses,
        marker_visits: trig.visits,
        marker_pass_s: trig.pass_s,
    })
}

/// Per IMU sample: the true instant and state, the measurements and the labels.
struct Samples {
    t_true: Vec<f64>,
    /// Log time stamps \[s\] (jittered, strictly increasing).
    t_log: Vec<f64>,
    accel: Vec<Vector3<f64>>,
    gyro: Vec<Vector3<f64>>,
    states: Vec<NavState>,
    stance: Vec<bool>,
    motion: Vec<MotionType>,
}

/// The `n` samples of `tl` at the sensor's rate, measured with `errs` and noise of `rng`.
fn sample<R: Rng>(
    tl: &Timeline,
    sensor: &SensorModel,
    errs: &SensorErrors,
    n: usize,
    rng: &mut R,
) -> Samples {
    let dt = 1.0 / sensor.sample_rate_hz;
    let mut out = Samples {
        t_true: Vec::with_capacity(n),
        t_log: Vec::with_capacity(n),
        accel: Vec::with_capacity(n),
        gyro: Vec::with_capacity(n),
        states: Vec::with_capacity(n),
        stance: Vec::with_capacity(n),
        motion: Vec::with_capacity(n),
    };
    let mut imu = ImuState::new(sensor, errs);
    let mount = Mount::of(sensor);
    let mut k = 0usize;
    for i in 0..n {
        let t = i as f64 * dt;
        while k + 1 < tl.phases.len() && tl.phases[k].t0 + tl.phases[k].dur <= t {
            k += 1;
        }
        let ph = &tl.phases[k];
        let (state, f_s, w_s) = mount.kinematics(tl, k, t);
        out.states.push(state);
        out.stance.push(matches!(ph.kind, Kind::Still { .. }));
        out.motion.push(ph.motion);
        let (am, wm, stamp) = imu.measure(&f_s, &w_s, t, rng);
        out.accel.push(am);
        out.gyro.push(wm);
        out.t_log.push(stamp);
        out.t_true.push(t);
    }
    out
}

/// The sensor's mounting on the foot and the site's gravity.
struct Mount {
    /// Sensor -> foot frame, as a quaternion and a matrix.
    q: UnitQuaternion<f64>,
    r: Matrix3<f64>,
    /// Gravity \[m/s^2\].
    g: f64,
}

impl Mount {
    fn of(sensor: &SensorModel) -> Self {
        let q = sensor.mounting;
        Self {
            q,
            r: q.to_rotation_matrix().into_inner(),
            g: sensor.gravity_mps2,
        }
    }

    /// The true state of the sensor at time `t` \[s\] in phase `k` of `tl`, with its
    /// specific force \[m/s^2\] and angular rate \[rad/s\] in the sensor frame (error-free).
    fn kinematics(
        &self,
        tl: &Timeline,
        k: usize,
        t: f64,
    ) -> (NavState, Vector3<f64>, Vector3<f64>) {
        let pose = tl.pose(k, t);
        let (yaw, pitch, roll) = (pose.yaw, pose.pitch, pose.roll);
        let q_foot = UnitQuaternion::from_euler_angles(roll.v, pitch.v, yaw.v);
        let (sp, cp) = pitch.v.sin_cos();
        let (sr, cr) = roll.v.sin_cos();
        // Foot-frame angular rate of Rz(yaw) Ry(pitch) Rx(roll):
        // (roll' - yaw' sin(pitch), pitch' cos(roll) + yaw' cos(pitch) sin(roll),
        //  -pitch' sin(roll) + yaw' cos(pitch) cos(roll)).
        let w_foot = Vector3::new(
            roll.d - sp * yaw.d,
            pitch.d * cr + cp * sr * yaw.d,
            -pitch.d * sr + cp * cr * yaw.d,
        );
        let w_s = self.r.transpose() * w_foot;
        let q = q_foot * self.q;
        let a_nav = Vector3::new(pose.p[0].dd, pose.p[1].dd, pose.p[2].dd + self.g);
        let f_s = q.inverse_transform_vector(&a_nav);
        let p = Vector3::new(pose.p[0].v, pose.p[1].v, pose.p[2].v);
        let v = Vector3::new(pose.p[0].d, pose.p[1].d, pose.p[2].d);
        (NavState { p, v, q }, f_s, w_s)
    }
}

/// The sensor model's state along a trial: biases (random walk), vibration level and
/// the last time stamp.
struct ImuState<'a> {
    sensor: &'a SensorModel,
    errs: &'a SensorErrors,
    dt: f64,
    /// Bias random-walk steps per sample (accelerometer \[m/s^2\], gyroscope \[rad/s\]).
    walk_a: f64,
    walk_w: f64,
    b_a: Vector3<f64>,
    b_w: Vector3<f64>,
    vib: f64,
    prev_stamp: f64,
}

impl<'a> ImuState<'a> {
    fn new(sensor: &'a SensorModel, errs: &'a SensorErrors) -> Self {
        let dt = 1.0 / sensor.sample_rate_hz;
        Self {
            sensor,
            errs,
            dt,
            walk_a: sensor.accel_bias_walk * dt.sqrt(),
            walk_w: sensor.gyro_bias_walk * dt.sqrt(),
            b_a: errs.b_accel,
            b_w: errs.b_gyro,
            vib: 0.0,
            prev_stamp: f64::NEG_INFINITY,
        }
    }

    /// Measures true specific force `f_s` and rate `w_s` at true time `t` \[s\]: the
    /// accelerometer and gyroscope readings (clamped to their ranges) and the log stamp.
    fn measure<R: Rng>(
        &mut self,
        f_s: &Vector3<f64>,
        w_s: &Vector3<f64>,
        t: f64,
        rng: &mut R,
    ) -> (Vector3<f64>, Vector3<f64>, f64) {
        let (sensor, errs, dt) = (self.sensor, self.errs, self.dt);
        let g = sensor.gravity_mps2;
        let na = gauss3(rng);
        let nw = gauss3(rng);
        let ra = gauss3(rng);
        let rw = gauss3(rng);
        let jitter: f64 = rng.sample(StandardNormal);
        let x = (((f_s.norm() - g) / g).abs() - sensor.vibration_knee_g)
            .max(0.0)
            .powi(2);
        self.vib += (x - self.vib) * (dt / VRE_TIME_CONSTANT_S).min(1.0);
        let b_vre = errs.u_vre * (sensor.vibration_rectification * self.vib);
        let am = errs.m_accel * f_s + self.b_a + b_vre + na * sensor.sigma_a;
        let wm = errs.m_gyro * w_s + self.b_w + nw * sensor.sigma_w;
        self.b_a += ra * self.walk_a;
        self.b_w += rw * self.walk_w;
        let j = (jitter * sensor.time_jitter_s).clamp(-0.4 * dt, 0.4 * dt);
        let stamp = (t + j).max(self.prev_stamp + 0.1 * dt);
        self.prev_stamp = stamp;
        (
            am.map(|x| x.clamp(-sensor.accel_range, sensor.accel_range)),
            wm.map(|x| x.clamp(-sensor.gyro_range, sensor.gyro_range)),
            stamp,
        )
    }
}

/// Trigger presses at the marker footprints, in time order.
struct Triggers {
    /// Press times \[s\] (log time base).
    presses: Vec<f64>,
    /// The marker of each press.
    visits: Vec<footmark_core::hallway::MarkerId>,
    /// True pass time \[s\] of each press's marker.
    pass_s: Vec<f64>,
}

/// The presses of `subject` at the marker footprints of `tl` (press = pass + delay +
/// jitter from `rng`, within `0..=t_end` \[s\]).
fn triggers<R: Rng>(tl: &Timeline, subject: &Subject, t_end: f64, rng: &mut R) -> Triggers {
    let mut out = Triggers {
        presses: Vec::new(),
        visits: Vec::new(),
        pass_s: Vec::new(),
    };
    for (fi, fp) in tl.fps.iter().enumerate() {
        let Some(id) = fp.marker else { continue };
        let still: Vec<_> = tl
            .phases
            .iter()
            .filter(|p| matches!(p.kind, Kind::Still { fp } if fp == fi))
            .collect();
        let (Some(first), Some(last)) = (still.first(), still.last()) else {
            continue;
        };
        let start = first.t0;
        let end = last.t0 + last.dur;
        let pass = if fi == 0 {
            end - (0.5 * (end - start)).min(0.15)
        } else {
            start + 0.5 * (end - start).min(0.3)
        };
        let jit: f64 = rng.sample(StandardNormal);
        let press = (pass + subject.trigger_delay_s + TRIGGER_JITTER_S * jit.clamp(-3.0, 3.0))
            .clamp(0.0, t_end);
        out.pass_s.push(pass);
        out.presses.push(press);
        out.visits.push(id);
    }
    out
}

/// Time constant \[s\] of the vibration level behind the rectification bias.
const VRE_TIME_CONSTANT_S: f64 = 0.5;

fn gauss3<R: Rng>(r: &mut R) -> Vector3<f64> {
    Vector3::new(
        r.sample(StandardNormal),
        r.sample(StandardNormal),
        r.sample(StandardNormal),
    )
}

fn draw_errors<R: Rng>(s: &SensorModel, r: &mut R) -> SensorErrors {
    let m = |scale: f64, mis: f64, r: &mut R| {
        let d = gauss3(r) * scale;
        let o1 = gauss3(r) * mis;
        let o2 = gauss3(r) * mis;
        Matrix3::new(
            1.0 + d.x,
            o1.x,
            o1.y,
            o1.z,
            1.0 + d.y,
            o2.x,
            o2.y,
            o2.z,
            1.0 + d.z,
        )
    };
    let m_accel = m(s.scale_factor, s.misalignment_rad, r);
    let m_gyro = m(s.scale_factor, s.misalignment_rad, r);
    SensorErrors {
        m_accel,
        m_gyro,
        b_accel: gauss3(r) * s.accel_bias,
        b_gyro: gauss3(r) * s.gyro_bias,
        u_vre: {
            let u = gauss3(r);
            u / u.norm().max(1e-12)
        },
    }
}

/// Motion-capture positions at the true IMU instants `t`: frames at the capture rate with
/// noise and dropouts, linearly interpolated; NaN where a neighbouring frame is missing.
fn mocap_positions<R: Rng>(
    tl: &Timeline,
    m: &MocapModel,
    t: &[f64],
    rng: &mut R,
) -> Vec<Vector3<f64>> {
    let end = t.last().copied().unwrap_or(0.0);
    let frames = (end * m.rate_hz).ceil() as usize + 2;
    let exp = Exp::new(1.0 / m.dropout_mean_s).ok();
    let mut pos: Vec<Option<Vector3<f64>>> = Vec::with_capacity(frames);
    let mut k = 0usize;
    let mut dropout_until = f64::NEG_INFINITY;
    for f in 0..frames {
        let tf = f as f64 / m.rate_hz;
        while k + 1 < tl.phases.len() && tl.phases[k].t0 + tl.phases[k].dur <= tf {
            k += 1;
        }
        let pose = tl.pose(k, tf);
        let noise = gauss3(rng) * m.noise_std_m;
        let u: f64 = rng.gen();
        if tf >= dropout_until && u < m.dropout_prob {
            if let Some(e) = &exp {
                dropout_until = tf + rng.sample(e);
            }
        }
        if tf < dropout_until {
            pos.push(None);
        } else {
            pos.push(Some(
                Vector3::new(pose.p[0].v, pose.p[1].v, pose.p[2].v) + noise,
            ));
        }
    }
    t.iter()
        .map(|&ti| {
            let x = ti * m.rate_hz;
            let f = (x.floor() as usize).min(frames - 2);
            let a = x - f as f64;
            match (pos[f], pos[f + 1]) {
                (Some(p0), Some(p1)) => p0 + (p1 - p0) * a,
                _ => Vector3::repeat(f64::NAN),
            }
        })
        .collect()
}
