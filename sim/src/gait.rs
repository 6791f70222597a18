//! Footprints along a path and the C2 foot pose between them.
//!
//! Each stride of the instrumented foot: heel rock (rotation about the heel contact from
//! toe-up to flat), mid-stance (flat, truly still), toe rock (rotation about the toe from
//! flat to toe-down) and swing (quintic Hermite in position and pitch, matching position,
//! velocity and acceleration at both ends, plus a C2 height bump). Every piece is C2 in
//! position and attitude, so specific force and angular rate follow exactly.

use super::jet::{bump, bump4, hermite5, unit_time, Jet};
use super::{GaitParams, MotionType, PathPlan, SimError, Subject};
use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

/// Sensor height \[m\] above the floor when the foot is flat.
pub const SENSOR_HEIGHT_M: f64 = 0.08;
/// Heel contact \[m\] behind the sensor (foot frame x).
pub const HEEL_BEHIND_M: f64 = 0.14;
/// Toe (ball of the foot) contact \[m\] ahead of the sensor.
pub const TOE_AHEAD_M: f64 = 0.12;
/// Pitch rate at toe-off as a multiple of the mean rate of the toe rock.
const TOE_OFF_RATE_FACTOR: f64 = 1.0;
/// Pitch rate at heel strike as a multiple of the mean rate of the heel rock.
const HEEL_STRIKE_RATE_FACTOR: f64 = 1.0;
/// Time \[s\] in which the foot's pitch rate would reverse after toe-off (and before heel
/// strike) at the angular acceleration it has there: the real foot's sagittal rate
/// crosses zero soon after toe-off and shortly before heel strike, while the foot is
/// still slow, rather than in mid-swing.
const PITCH_REVERSAL_S: f64 = 0.05;

#[derive(Debug, Clone, Copy)]
pub(crate) struct Footprint {
    /// Sensor position at mid-stance \[m\].
    pub p: Vector3<f64>,
    pub yaw: f64,
    /// Motion of the swing arriving here (the first: of the first leg).
    pub motion: MotionType,
    pub pause_s: f64,
    pub marker: Option<footmark_core::hallway::MarkerId>,
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut x = a.rem_euclid(t);
    if x > std::f64::consts::PI {
        x -= t;
    }
    x
}

/// Heading \[rad\] of leg `i` of `plan`: its facing yaw, else its direction (0 for a
/// vertical or empty leg).
fn leg_yaw(plan: &PathPlan, i: usize) -> f64 {
    let leg = &plan.legs[i];
    leg.facing_yaw_rad.unwrap_or_else(|| {
        let d = plan.point(i + 1) - plan.point(i);
        if d.xy().norm() < 1e-9 {
            0.0
        } else {
            d.y.atan2(d.x)
        }
    })
}

/// Knots: waypoints that get a footprint exactly (the ends, markers, pauses, changes of
/// motion or facing, turns over 45 degrees). `yaws`: [`leg_yaw`] of every leg.
fn knots(plan: &PathPlan, yaws: &[f64]) -> Vec<bool> {
    let nlegs = plan.legs.len();
    let mut knot = vec![false; nlegs + 1];
    knot[0] = true;
    knot[nlegs] = true;
    #[allow(clippy::needless_range_loop)]
    for i in 1..nlegs {
        let w = &plan.waypoints[i];
        let turn = wrap(yaws[i] - yaws[i - 1]).abs();
        knot[i] = w.marker.is_some()
            || w.pause_s > 0.0
            || plan.legs[i].motion != plan.legs[i - 1].motion
            || plan.legs[i].facing_yaw_rad != plan.legs[i - 1].facing_yaw_rad
            || turn > std::f64::consts::FRAC_PI_4;
    }
    knot
}

/// Footprints along `plan` for `subject`.
pub(crate) fn footprints(plan: &PathPlan, subject: &Subject) -> Result<Vec<Footprint>, SimError> {
    plan.validate()?;
    let nlegs = plan.legs.len();
    let yaws: Vec<f64> = (0..nlegs).map(|i| leg_yaw(plan, i)).collect();
    let knot = knots(plan, &yaws);
    let w0 = &plan.waypoints[0];
    let mut out = vec![Footprint {
        p: plan.start + Vector3::new(0.0, 0.0, SENSOR_HEIGHT_M),
        yaw: yaws[0],
        motion: plan.legs[0].motion,
        pause_s: w0.pause_s,
        marker: w0.marker,
    }];
    let mut i = 0;
    while i < nlegs {
        // Section from knot i to the next knot j.
        let mut j = i + 1;
        while !knot[j] {
            j += 1;
        }
        let section = Section::new(plan, &yaws, i, j);
        section.push_footprints(subject, &mut out)?;
        i = j;
    }
    Ok(out)
}

/// The legs `i..j` of a plan between two knots, walked with strides of equal length.
struct Section<'a> {
    plan: &'a PathPlan,
    /// [`leg_yaw`] of every leg of the plan.
    yaws: &'a [f64],
    i: usize,
    j: usize,
    /// Length \[m\] of each leg of the section.
    lens: Vec<f64>,
    /// Their sum \[m\].
    total: f64,
}

impl<'a> Section<'a> {
    fn new(plan: &'a PathPlan, yaws: &'a [f64], i: usize, j: usize) -> Self {
        let lens: Vec<f64> = (i..j)
            .map(|k| (plan.point(k + 1) - plan.point(k)).norm())
            .collect();
        let total: f64 = lens.iter().sum();
        Self {
            plan,
            yaws,
            i,
            j,
            lens,
            total,
        }
    }

    /// Sensor position \[m\] at arc length `target` \[m\] along the section, with the index
    /// (in the plan) of the leg holding it.
    fn at(&self, target: f64) -> (Vector3<f64>, usize) {
        // Locate the leg containing arc length `target`.
        let lens = &self.lens;
        let mut acc = 0.0;
        let mut k = 0;
        while k + 1 < lens.len() && acc + lens[k] < target - 1e-9 {
            acc += lens[k];
            k += 1;
        }
        let a = self.plan.point(self.i + k);
        let b = self.plan.point(self.i + k + 1);
        let f = ((target - acc) / lens[k]).clamp(0.0, 1.0);
        let up = Vector3::new(0.0, 0.0, SENSOR_HEIGHT_M);
        (a + (b - a) * f + up, self.i + k)
    }

    /// Appends the section's footprints to `out` (the last one carries knot `j`'s pause
    /// and marker), with turns on the spot before sharp heading reversals.
    fn push_footprints(&self, subject: &Subject, out: &mut Vec<Footprint>) -> Result<(), SimError> {
        let plan = self.plan;
        let motion = plan.legs[self.i].motion;
        let gait = subject.gait(motion)?;
        gait.validate()?;
        let n = ((self.total / gait.stride_m).round() as usize).max(1);
        for s in 1..=n {
            let target = self.total * s as f64 / n as f64;
            let (p, leg) = self.at(target);
            let yaw = self.yaws[leg];
            let (pause_s, marker) = if s == n {
                (
                    plan.waypoints[self.j].pause_s,
                    plan.waypoints[self.j].marker,
                )
            } else {
                (0.0, None)
            };
            turn_on_the_spot(out, yaw, motion);
            out.push(Footprint {
                p,
                yaw,
                motion,
                pause_s,
                marker,
            });
        }
        Ok(())
    }
}

/// Sharp heading reversals: turn on the spot first, at most 90 degrees a step, from the
/// last footprint of `out` towards `yaw` \[rad\].
fn turn_on_the_spot(out: &mut Vec<Footprint>, yaw: f64, motion: MotionType) {
    if let Some(prev) = out.last().copied() {
        let d = wrap(yaw - prev.yaw);
        let steps = (d.abs() / std::f64::consts::FRAC_PI_2 - 1e-9).ceil() as usize;
        if d.abs() > 1.75 && steps >= 2 {
            for q in 1..steps {
                out.push(Footprint {
                    yaw: prev.yaw + d * q as f64 / steps as f64,
                    motion,
                    pause_s: 0.0,
                    marker: None,
                    ..prev
                });
            }
        }
    }
}

/// A piece of the foot's motion on `[t0, t0 + dur)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Phase {
    pub t0: f64,
    pub dur: f64,
    pub kind: Kind,
    /// Motion label of samples in this phase.
    pub motion: MotionType,
}

#[derive(Debug, Clone, Copy)]
pub(crate) enum Kind {
    Still {
        fp: usize,
    },
    /// Rotation about a contact point: pitch from `a` to `b`.
    Rock {
        fp: usize,
        contact: Vector3<f64>,
        a: Jet,
        b: Jet,
    },
    Swing {
        path: SwingPath,
        /// Footprint the swing leaves.
        from: usize,
    },
}

/// The foot's path through a swing: quintic Hermite position and pitch between the
/// toe-off jets (`pa` \[m\], `tha` \[rad\]) and the heel-strike jets (`pb`, `thb`), yaw from
/// `yaw_a` turning by `dyaw` \[rad\], plus a height bump of `height` \[m\].
#[derive(Debug, Clone, Copy)]
pub(crate) struct SwingPath {
    pub pa: [Jet; 3],
    pub pb: [Jet; 3],
    pub tha: Jet,
    pub thb: Jet,
    pub yaw_a: f64,
    pub dyaw: f64,
    pub height: f64,
}

/// Foot pose jets: position \[m\] of the sensor, yaw, pitch and roll \[rad\] of the foot
/// (`Rz(yaw) Ry(pitch) Rx(roll)`, body -> nav).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pose {
    pub p: [Jet; 3],
    pub yaw: Jet,
    pub pitch: Jet,
    pub roll: Jet,
}

/// The residual rotation of a foot in stance: the real foot never stops rotating while it
/// is on the ground (per-stance minimum of the paper's SHOE statistic on the real Vicon
/// trials: 4e3-2e4 walking, 5e4-3e5 running, against a noise floor of ~80 when standing).
/// A sum of two sinusoids in roll and pitch about the sensor's own origin (so the sensor's
/// position, and the zero-velocity truth, stay exactly still), faded in over the heel rock
/// and out over the toe rock with C2 quintic ramps so the pose stays C2. Its envelope may
/// dip in mid-stance ([`super::GaitParams::stance_wobble_mid_share`]). The same motion,
/// faded in after toe-off and out before heel strike, is the swing wobble
/// ([`super::GaitParams::swing_wobble_rad_s`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wobble {
    /// Start and end \[s\]: of the heel rock and the toe rock (stance), or of the swing.
    pub t0: f64,
    pub t1: f64,
    /// Ramp-in and ramp-out durations \[s\].
    pub ramp_in: f64,
    pub ramp_out: f64,
    /// Per axis (roll, pitch): angle amplitude \[rad\], angular frequency \[rad/s\], phase \[rad\].
    pub axes: [(f64, f64, f64); 2],
    /// Envelope in the middle of `t0..t1` as a share of the envelope at its ends.
    pub mid_share: f64,
}

/// Quintic smoothstep `10u^3 - 15u^4 + 6u^5` of a time jet (C2, 0 -> 1).
fn smoothstep(u: Jet) -> Jet {
    let u2 = u * u;
    let u3 = u2 * u;
    u3.scale(10.0) - (u3 * u).scale(15.0) + (u3 * u2).scale(6.0)
}

impl Wobble {
    /// Roll and pitch sinusoids of rate amplitude `rms` \[rad/s\] each (angle amplitude
    /// rms / omega), frequencies drawn in `hz` \[Hz\], phases uniform.
    fn draw_axes<R: Rng>(rng: &mut R, rms: f64, hz: std::ops::Range<f64>) -> [(f64, f64, f64); 2] {
        let mut axis = || {
            let om = std::f64::consts::TAU * rng.gen_range(hz.clone());
            let ph = rng.gen_range(0.0..std::f64::consts::TAU);
            (rms / om, om, ph)
        };
        [axis(), axis()]
    }

    /// Roll and pitch offsets \[rad\] at time `t` \[s\] (zero outside `t0..t1`).
    pub fn eval(&self, t: f64) -> (Jet, Jet) {
        if !(t > self.t0 && t < self.t1) {
            return (Jet::default(), Jet::default());
        }
        let mut w = Jet::constant(1.0);
        if t < self.t0 + self.ramp_in {
            w = smoothstep(unit_time(t, self.t0, self.ramp_in));
        } else if t > self.t1 - self.ramp_out {
            w = smoothstep(
                Jet::constant(1.0) - unit_time(t, self.t1 - self.ramp_out, self.ramp_out),
            );
        }
        // Envelope over `t0..t1`: 1 at its ends, `mid_share` in its middle.
        let u = unit_time(t, self.t0, self.t1 - self.t0);
        let edge = Jet::constant(1.0) - (u * (Jet::constant(1.0) - u)).scale(4.0);
        let w = w * (Jet::constant(self.mid_share) + edge.scale(1.0 - self.mid_share));
        let axis = |(a, om, ph): (f64, f64, f64)| {
            (w * Jet::new(om * (t - self.t0) + ph, om, 0.0).sin()).scale(a)
        };
        (axis(self.axes[0]), axis(self.axes[1]))
    }
}

/// Rz(yaw) Ry(pitch) as a matrix (body -> nav), pitch positive = toe down.
pub(crate) fn rot(yaw: f64, pitch: f64) -> Matrix3<f64> {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0)
        * Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp)
}

/// The whole motion: footprints and their phases in time order.
#[derive(Debug, Clone)]
pub(crate) struct Timeline {
    pub fps: Vec<Footprint>,
    pub phases: Vec<Phase>,
    /// Stance wobble per footprint (none at the first and last footprint and at pauses).
    pub wobbles: Vec<Option<Wobble>>,
    /// Swing wobble per footprint the swing leaves (none for steps on the spot).
    pub swing_wobbles: Vec<Option<Wobble>>,
    /// Heel-strike impacts: (time of heel strike \[s\], height \[m\]), in time order.
    pub impacts: Vec<(f64, f64)>,
}

/// Share of the swing over which the swing wobble fades in (after toe-off) and out
/// (before heel strike), with C2 quintic ramps.
pub const SWING_WOBBLE_RAMP: f64 = 0.15;

/// Half width \[s\] of the heel-strike impact bounce.
pub const IMPACT_HALF_WIDTH_S: f64 = 0.015;

impl Timeline {
    pub fn build<R: Rng>(
        plan: &PathPlan,
        subject: &Subject,
        rng: &mut R,
    ) -> Result<Self, SimError> {
        let fps = footprints(plan, subject)?;
        let n = fps.len();
        let mut b = TimelineBuilder {
            fps: &fps,
            subject,
            t: 0.0,
            phases: Vec::with_capacity(4 * n),
            wobbles: vec![None; n],
            swing_wobbles: vec![None; n],
            impacts: Vec::new(),
            pending_heel: None,
        };
        // Timing of every stride (jittered), drawn in order for determinism.
        for k in 0..n {
            let stance = b.push_stance(k)?;
            if k + 1 == n {
                break;
            }
            b.push_stride(k, &stance, rng)?;
        }
        let TimelineBuilder {
            phases,
            wobbles,
            swing_wobbles,
            impacts,
            ..
        } = b;
        Ok(Self {
            fps,
            phases,
            wobbles,
            swing_wobbles,
            impacts,
        })
    }

    /// Pose of phase `k` at time `t` \[s\], with the stance wobble of its footprint or the
    /// swing wobble of its swing.
    pub fn pose(&self, k: usize, t: f64) -> Pose {
        let ph = &self.phases[k];
        let mut pose = eval_phase(ph, &self.fps, t);
        let wobble = match ph.kind {
            Kind::Still { fp } | Kind::Rock { fp, .. } => self.wobbles[fp],
            Kind::Swing { from, .. } => self.swing_wobbles[from],
        };
        if let Some(w) = wobble {
            let (roll, pitch) = w.eval(t);
            pose.roll = roll;
            pose.pitch = pose.pitch + pitch;
        }
        let i = self
            .impacts
            .partition_point(|&(ths, _)| ths + IMPACT_HALF_WIDTH_S <= t);
        if let Some(&(ths, h)) = self.impacts.get(i) {
            if t > ths - IMPACT_HALF_WIDTH_S {
                let u = unit_time(t, ths - IMPACT_HALF_WIDTH_S, 2.0 * IMPACT_HALF_WIDTH_S);
                pose.p[2] = pose.p[2] + bump4(u).scale(h);
            }
        }
        pose
    }

    /// End time \[s\] of the motion.
    pub fn duration_s(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.t0 + p.dur)
    }
}

/// Heel contact relative to the sensor of a flat foot (foot frame) \[m\].
const HEEL_OFFSET: Vector3<f64> = Vector3::new(-HEEL_BEHIND_M, 0.0, -SENSOR_HEIGHT_M);
/// Toe contact relative to the sensor of a flat foot (foot frame) \[m\].
const TOE_OFFSET: Vector3<f64> = Vector3::new(TOE_AHEAD_M, 0.0, -SENSOR_HEIGHT_M);

/// [`Timeline::build`] in progress: the phases so far, ending at time `t` \[s\].
struct TimelineBuilder<'a> {
    fps: &'a [Footprint],
    subject: &'a Subject,
    /// End of the last phase \[s\].
    t: f64,
    phases: Vec<Phase>,
    wobbles: Vec<Option<Wobble>>,
    swing_wobbles: Vec<Option<Wobble>>,
    impacts: Vec<(f64, f64)>,
    /// Heel rock of the next stance: (duration \[s\], start pitch jet).
    pending_heel: Option<(f64, Jet)>,
}

/// What the stride leaving a footprint needs of its stance.
struct Stance {
    /// Start of the stance (of its heel rock) \[s\].
    start: f64,
    /// Duration of its heel rock \[s\] (0 at the first footprint).
    heel_dur: f64,
    /// Gait of the motion arriving at the footprint.
    incoming: GaitParams,
    /// Motion and gait of the stride leaving it.
    outgoing_motion: MotionType,
    out_g: GaitParams,
}

/// Durations \[s\], pitches \[rad\] and pitch rates \[rad/s\] of one stride (toe rock, swing,
/// and the heel rock at the next footprint).
struct StrideTiming {
    toe_t: f64,
    heel_t: f64,
    swing_t: f64,
    th_to: f64,
    th_hs: f64,
    w_to: f64,
    w_hs: f64,
}

impl StrideTiming {
    /// The stride of gait `g`, its time jittered by one standard normal draw of `rng`;
    /// pitches reduced for a step on the spot (`in_place`).
    fn draw<R: Rng>(g: &GaitParams, in_place: bool, rng: &mut R) -> Self {
        let jitter: f64 = rng.sample::<f64, _>(StandardNormal).clamp(-3.0, 3.0);
        let stride_t = g.stride_time_s() * (1.0 + g.stride_time_jitter * jitter);
        let stance_t = g.stance_fraction * stride_t;
        let rock_t = (stance_t - g.mid_stance_s).max(0.02);
        let heel_t = g.heel_rock_share * rock_t;
        let toe_t = rock_t - heel_t;
        let swing_t = stride_t - stance_t;
        let scale = if in_place { 0.4 } else { 1.0 };
        let th_to = g.toe_off_pitch_rad * scale;
        let th_hs = g.heel_strike_pitch_rad * scale;
        Self {
            toe_t,
            heel_t,
            swing_t,
            th_to,
            th_hs,
            w_to: TOE_OFF_RATE_FACTOR * th_to / toe_t,
            w_hs: HEEL_STRIKE_RATE_FACTOR * th_hs / heel_t,
        }
    }
}

impl TimelineBuilder<'_> {
    /// The stance at footprint `k`: the heel rock (not at the first footprint) and the
    /// mid-stance (plus any pause), split at its middle between the two motions.
    fn push_stance(&mut self, k: usize) -> Result<Stance, SimError> {
        let (fps, n) = (self.fps, self.fps.len());
        let start = self.t;
        let heel_dur = self.pending_heel.map_or(0.0, |(d, _)| d);
        let fp = fps[k];
        let incoming = self.subject.gait(fp.motion)?;
        let outgoing_motion = if k + 1 < n {
            fps[k + 1].motion
        } else {
            fp.motion
        };
        let out_g = self.subject.gait(outgoing_motion)?;
        if let Some((dur, start_pitch)) = self.pending_heel.take() {
            self.phases.push(Phase {
                t0: self.t,
                dur,
                kind: Kind::Rock {
                    fp: k,
                    contact: fp.p + rot(fp.yaw, 0.0) * HEEL_OFFSET,
                    a: start_pitch,
                    b: Jet::constant(0.0),
                },
                motion: fp.motion,
            });
            self.t += dur;
        }
        let mid = if k == 0 || k + 1 == n {
            0.5 * (incoming.mid_stance_s + out_g.mid_stance_s).max(0.2)
        } else {
            0.5 * (incoming.mid_stance_s + out_g.mid_stance_s)
        } + fp.pause_s;
        let mid = mid.max(1e-3);
        let t = self.t;
        for (t0, motion) in [(t, fp.motion), (t + 0.5 * mid, outgoing_motion)] {
            self.phases.push(Phase {
                t0,
                dur: 0.5 * mid,
                kind: Kind::Still { fp: k },
                motion,
            });
        }
        self.t += mid;
        Ok(Stance {
            start,
            heel_dur,
            incoming,
            outgoing_motion,
            out_g,
        })
    }

    /// The stride from footprint `k` to `k + 1`: toe rock (with the stance wobble of `k`
    /// drawn once it ends), swing (with its wobble) and the impact at heel strike; leaves
    /// the heel rock pending for the next stance.
    fn push_stride<R: Rng>(
        &mut self,
        k: usize,
        stance: &Stance,
        rng: &mut R,
    ) -> Result<(), SimError> {
        let (fp, next) = (self.fps[k], self.fps[k + 1]);
        let g = stance.out_g;
        let in_place = (next.p - fp.p).norm() < 1e-6;
        let st = StrideTiming::draw(&g, in_place, rng);
        // Toe rock.
        let toe_start = self.t;
        let toe_end_pitch = Jet::new(st.th_to, st.w_to, -st.w_to / PITCH_REVERSAL_S);
        let toe_phase = Phase {
            t0: toe_start,
            dur: st.toe_t,
            kind: Kind::Rock {
                fp: k,
                contact: fp.p + rot(fp.yaw, 0.0) * TOE_OFFSET,
                a: Jet::constant(0.0),
                b: toe_end_pitch,
            },
            motion: stance.outgoing_motion,
        };
        self.phases.push(toe_phase);
        self.t += st.toe_t;
        let inc = &stance.incoming;
        if k > 0 && fp.pause_s == 0.0 && inc.stance_wobble_rad_s > 0.0 {
            let axes = Wobble::draw_axes(rng, inc.stance_wobble_rad_s, 3.0..8.0);
            self.wobbles[k] = Some(Wobble {
                t0: stance.start,
                t1: self.t,
                ramp_in: stance.heel_dur.max(1e-3),
                ramp_out: st.toe_t,
                axes,
                mid_share: inc.stance_wobble_mid_share,
            });
        }
        let pa = eval_phase(&toe_phase, self.fps, toe_start + st.toe_t).p;
        self.push_swing(k, &g, &st, pa, toe_end_pitch, rng)?;
        Ok(())
    }

    /// Pitch and position jets of the heel strike at footprint `k` (the start of its
    /// heel rock).
    fn heel_strike(&self, k: usize, st: &StrideTiming) -> (Jet, [Jet; 3]) {
        let fp = self.fps[k];
        let heel_start_pitch = Jet::new(-st.th_hs, st.w_hs, st.w_hs / PITCH_REVERSAL_S);
        let heel_phase = Phase {
            t0: 0.0,
            dur: st.heel_t,
            kind: Kind::Rock {
                fp: k,
                contact: fp.p + rot(fp.yaw, 0.0) * HEEL_OFFSET,
                a: heel_start_pitch,
                b: Jet::constant(0.0),
            },
            motion: fp.motion,
        };
        (heel_start_pitch, eval_phase(&heel_phase, self.fps, 0.0).p)
    }

    /// The swing from footprint `k` (leaving at position jets `pa` and pitch `tha`) to
    /// the heel strike at `k + 1`, its wobble and impact; the heel rock left pending.
    fn push_swing<R: Rng>(
        &mut self,
        k: usize,
        g: &GaitParams,
        st: &StrideTiming,
        pa: [Jet; 3],
        tha: Jet,
        rng: &mut R,
    ) -> Result<(), SimError> {
        let (fp, next) = (self.fps[k], self.fps[k + 1]);
        let in_place = (next.p - fp.p).norm() < 1e-6;
        let (heel_start_pitch, pb) = self.heel_strike(k + 1, st);
        let height = g.swing_height_m * if in_place { 0.3 } else { 1.0 };
        let (t, swing_t) = (self.t, st.swing_t);
        if !in_place && g.swing_wobble_rad_s > 0.0 {
            let axes = Wobble::draw_axes(rng, g.swing_wobble_rad_s, 3.0..6.0);
            self.swing_wobbles[k] = Some(Wobble {
                t0: t,
                t1: t + swing_t,
                ramp_in: SWING_WOBBLE_RAMP * swing_t,
                ramp_out: SWING_WOBBLE_RAMP * swing_t,
                axes,
                mid_share: 1.0,
            });
        }
        self.phases.push(Phase {
            t0: t,
            dur: swing_t,
            kind: Kind::Swing {
                path: SwingPath {
                    pa,
                    pb,
                    tha,
                    thb: heel_start_pitch,
                    yaw_a: fp.yaw,
                    dyaw: wrap(next.yaw - fp.yaw),
                    height,
                },
                from: k,
            },
            motion: next.motion,
        });
        self.t += swing_t;
        let next_impact_m = self.subject.gait(next.motion)?.impact_m;
        if !in_place && next_impact_m > 0.0 {
            self.impacts.push((self.t, next_impact_m));
        }
        self.pending_heel = Some((st.heel_t, heel_start_pitch));
        Ok(())
    }
}

/// Pose jets of `phase` at time `t` \[s\] (clamped into the phase).
pub(crate) fn eval_phase(phase: &Phase, fps: &[Footprint], t: f64) -> Pose {
    let tt = t.clamp(phase.t0, phase.t0 + phase.dur);
    match phase.kind {
        Kind::Still { fp } => {
            let f = &fps[fp];
            Pose {
                p: [
                    Jet::constant(f.p.x),
                    Jet::constant(f.p.y),
                    Jet::constant(f.p.z),
                ],
                yaw: Jet::constant(f.yaw),
                pitch: Jet::constant(0.0),
                roll: Jet::default(),
            }
        }
        Kind::Rock { fp, contact, a, b } => {
            let u = unit_time(tt, phase.t0, phase.dur);
            rock_pose(&fps[fp], &contact, hermite5(a, b, u, phase.dur))
        }
        Kind::Swing { path, .. } => swing_pose(&path, phase, tt),
    }
}

/// Pose of footprint `f`'s foot rotated by pitch `th` about the contact point `contact`
/// \[m\].
fn rock_pose(f: &Footprint, contact: &Vector3<f64>, th: Jet) -> Pose {
    // Sensor relative to the contact, foot frame, flat foot.
    let r = f.p - contact;
    let rz = rot(f.yaw, 0.0);
    let r_flat = rz.transpose() * r;
    let (s, c) = (th.sin(), th.cos());
    // Ry(th) * r_flat (r_flat.y is 0 up to rounding; kept).
    let bx = c.scale(r_flat.x) + s.scale(r_flat.z);
    let by = Jet::constant(r_flat.y);
    let bz = c.scale(r_flat.z) - s.scale(r_flat.x);
    let p = [
        Jet::constant(contact.x) + bx.scale(rz[(0, 0)]) + by.scale(rz[(0, 1)]),
        Jet::constant(contact.y) + bx.scale(rz[(1, 0)]) + by.scale(rz[(1, 1)]),
        Jet::constant(contact.z) + bz,
    ];
    Pose {
        p,
        yaw: Jet::constant(f.yaw),
        pitch: th,
        roll: Jet::default(),
    }
}

/// Pose on the swing `path` of `phase` at time `tt` \[s\] (inside the phase).
fn swing_pose(path: &SwingPath, phase: &Phase, tt: f64) -> Pose {
    let SwingPath {
        pa,
        pb,
        tha,
        thb,
        yaw_a,
        dyaw,
        height,
    } = *path;
    let u = unit_time(tt, phase.t0, phase.dur);
    let d = phase.dur;
    let mut p = [
        hermite5(pa[0], pb[0], u, d),
        hermite5(pa[1], pb[1], u, d),
        hermite5(pa[2], pb[2], u, d),
    ];
    p[2] = p[2] + bump(u).scale(height);
    let s = hermite5(Jet::constant(0.0), Jet::constant(1.0), u, d);
    Pose {
        p,
        yaw: Jet::constant(yaw_a) + s.scale(dyaw),
        pitch: hermite5(tha, thb, u, d),
        roll: Jet::default(),
    }
}
