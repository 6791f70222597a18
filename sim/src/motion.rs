//! Motion types, their gait parameters and seeded per-subject variation.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The motion class of a simulated leg: the project's one [`Motion`](footmark_core::Motion)
/// under the simulator's old name. A leg needs a gait (one of
/// [`MotionType::GAITS`](footmark_core::Motion::GAITS)); [`Subject::gait`] rejects
/// `run_walk`, a trial kind of alternating walking and running legs.
pub use footmark_core::motion::{Motion as MotionType, UnknownMotion};

/// Population-mean gait of `motion` (see [`GaitParams`] for units), `None` for
/// [`MotionType::RunWalk`], which is not a gait.
pub fn default_gait(motion: MotionType) -> Option<GaitParams> {
    // cadence [steps/min], stride [m], stance fraction, mid-stance [s], swing height [m],
    // toe-off pitch [deg], heel-strike pitch [deg], stance wobble [rad/s], impact [m],
    // heel-rock share, mid-stance wobble share, swing wobble [rad/s] (walking only: its
    // swing's pitch reversals at 0.5-1 m/s)
    let (
        cadence,
        stride,
        stance,
        mid,
        height,
        toe,
        heel,
        wobble,
        impact,
        heel_share,
        mid_share,
        swing_wobble,
    ) = match motion {
        MotionType::RunWalk => return None,
        MotionType::Walking => (
            100.0, 1.2, 0.54, 0.25, 0.02, 43.0, 24.0, 3.0, 0.0015, 0.65, 0.06, 1.5,
        ),
        MotionType::Jogging => (
            135.0, 1.4, 0.40, 0.12, 0.05, 38.0, 10.0, 0.8, 0.003, 0.3, 1.0, 0.0,
        ),
        MotionType::Running => (
            150.0, 1.7, 0.32, 0.08, 0.06, 46.0, 15.0, 1.3, 0.004, 0.3, 1.0, 0.0,
        ),
        MotionType::Sprinting => (
            180.0, 2.6, 0.25, 0.03, 0.10, 50.0, 5.0, 2.0, 0.006, 0.3, 1.0, 0.0,
        ),
        MotionType::CrouchWalking => (
            80.0, 0.8, 0.60, 0.35, 0.04, 30.0, 10.0, 0.3, 0.001, 0.3, 1.0, 0.0,
        ),
        MotionType::LadderClimbing => (
            70.0, 0.55, 0.62, 0.40, 0.04, 15.0, 5.0, 0.3, 0.001, 0.3, 1.0, 0.0,
        ),
    };
    Some(GaitParams {
        cadence_spm: cadence,
        stride_m: stride,
        stance_fraction: stance,
        mid_stance_s: mid,
        swing_height_m: height,
        toe_off_pitch_rad: f64::to_radians(toe),
        heel_strike_pitch_rad: f64::to_radians(heel),
        heel_rock_share: heel_share,
        stride_time_jitter: 0.02,
        stance_wobble_rad_s: wobble,
        stance_wobble_mid_share: mid_share,
        swing_wobble_rad_s: swing_wobble,
        impact_m: impact,
    })
}

/// Exponent of the speed in the stance wobble: [`Subject::gait`] multiplies
/// [`GaitParams::stance_wobble_rad_s`] by `(speed / default speed)^3`. It is fitted at two
/// speeds: the real pyshoe-vicon runs, slow in a small capture volume (1.55 m/s here: SHOE in
/// stance and the error against the threshold, docs/realism.md), and the paper's hallway
/// runs (2.2 m/s), whose stances a walking threshold misses. The five real runs alone (1.5-2.2
/// m/s) suggest a weaker growth (stance minima of SHOE ~ v^2.5, i.e. rate ~ v^1.25).
pub const WOBBLE_SPEED_EXPONENT: f64 = 3.0;

/// Gait of one motion type for one subject.
///
/// A stride is one full cycle of the instrumented foot: stance (heel rock about the heel,
/// mid-stance flat and truly still, toe rock about the toe) then swing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaitParams {
    /// Cadence [steps/min, both feet]; the instrumented foot's stride time is 120 / cadence \[s\].
    pub cadence_spm: f64,
    /// Stride length \[m\]: distance between consecutive footprints of the same foot.
    pub stride_m: f64,
    /// Fraction of the stride time the foot is on the ground (0..1).
    pub stance_fraction: f64,
    /// Duration \[s\] of the truly still, foot-flat part of stance.
    pub mid_stance_s: f64,
    /// Extra rise \[m\] of the sensor at mid-swing above the straight toe-off to heel-strike path.
    pub swing_height_m: f64,
    /// Foot pitch at toe-off \[rad\], toe down (heel raised).
    pub toe_off_pitch_rad: f64,
    /// Foot pitch at heel strike \[rad\], toe up.
    pub heel_strike_pitch_rad: f64,
    /// Share of the non-still stance spent rocking on the heel (the rest on the toe).
    pub heel_rock_share: f64,
    /// Relative standard deviation of the stride time from stride to stride.
    pub stride_time_jitter: f64,
    /// RMS angular rate \[rad/s\] of the foot's residual rotation in stance (roll and pitch
    /// about the sensor, so the sensor's position stays still) at the ends of the stance,
    /// for the motion's default speed ([`Subject::gait`] scales it by the cube of the speed
    /// ratio, [`WOBBLE_SPEED_EXPONENT`]); 0 = a truly still stance.
    #[serde(default)]
    pub stance_wobble_rad_s: f64,
    /// Heel-strike impact \[m\]: height of a short vertical C3 bounce of the sensor centred
    /// on heel strike (30 ms wide, peak deceleration 32 h / (30 ms)^2, i.e. ~14 g for 4 mm),
    /// the shock a real shoe-mounted IMU sees at every foot strike; 0 = none.
    #[serde(default)]
    pub impact_m: f64,
    /// Stance wobble in mid-stance as a share of its rate at the ends of the stance
    /// (envelope `m + (1 - m) (1 - 4u(1-u))` over the stance, u in 0..1): 1 = constant.
    /// Walking: 0.06, a calm foot-flat phase between the settling after heel strike and the
    /// heel lift before toe-off (real walks: |omega| in stance p50 0.09-0.19 rad/s, p95
    /// 0.66-0.72 rad/s).
    #[serde(default = "one")]
    pub stance_wobble_mid_share: f64,
    /// RMS angular rate \[rad/s\] of the foot's rotation in swing besides its pitch (roll and
    /// pitch oscillations about the sensor, 3-6 Hz, faded in after toe-off and out before
    /// heel strike): the real foot's sagittal rate reverses after toe-off and before heel
    /// strike while the other axes keep turning; 0 = a planar swing.
    #[serde(default)]
    pub swing_wobble_rad_s: f64,
}

impl GaitParams {
    /// Stride time \[s\].
    pub fn stride_time_s(&self) -> f64 {
        120.0 / self.cadence_spm
    }

    /// Mean speed \[m/s\].
    pub fn speed_mps(&self) -> f64 {
        self.stride_m / self.stride_time_s()
    }

    /// Checks that the phases fit in a stride; names the offending field.
    pub fn validate(&self) -> Result<(), super::SimError> {
        let bad = |name: &'static str, value: f64| Err(super::SimError::Parameter { name, value });
        if !(self.cadence_spm.is_finite() && self.cadence_spm > 0.0) {
            return bad("cadence_spm", self.cadence_spm);
        }
        if !(self.stride_m.is_finite() && self.stride_m > 0.0) {
            return bad("stride_m", self.stride_m);
        }
        if !(self.stance_fraction > 0.05 && self.stance_fraction < 0.95) {
            return bad("stance_fraction", self.stance_fraction);
        }
        let stance = self.stance_fraction * self.stride_time_s();
        if !(self.mid_stance_s >= 0.0 && self.mid_stance_s < 0.9 * stance) {
            return bad("mid_stance_s", self.mid_stance_s);
        }
        for (name, v) in [
            ("swing_height_m", self.swing_height_m),
            ("toe_off_pitch_rad", self.toe_off_pitch_rad),
            ("heel_strike_pitch_rad", self.heel_strike_pitch_rad),
        ] {
            if !(v.is_finite() && (0.0..1.6).contains(&v)) {
                return bad(name, v);
            }
        }
        if !(self.heel_rock_share > 0.0 && self.heel_rock_share < 1.0) {
            return bad("heel_rock_share", self.heel_rock_share);
        }
        if !(self.stride_time_jitter >= 0.0 && self.stride_time_jitter < 0.2) {
            return bad("stride_time_jitter", self.stride_time_jitter);
        }
        if !(self.impact_m >= 0.0 && self.impact_m < 0.05) {
            return bad("impact_m", self.impact_m);
        }
        if !(self.stance_wobble_rad_s >= 0.0 && self.stance_wobble_rad_s < 5.0) {
            return bad("stance_wobble_rad_s", self.stance_wobble_rad_s);
        }
        if !(self.swing_wobble_rad_s >= 0.0 && self.swing_wobble_rad_s < 10.0) {
            return bad("swing_wobble_rad_s", self.swing_wobble_rad_s);
        }
        if !(0.0..=1.0).contains(&self.stance_wobble_mid_share) {
            return bad("stance_wobble_mid_share", self.stance_wobble_mid_share);
        }
        Ok(())
    }
}

/// One simulated person: seeded, persistent deviations from the population gait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Subject number (1-based in campaigns).
    pub id: usize,
    /// Multiplier of cadence.
    pub cadence_scale: f64,
    /// Multiplier of stride length.
    pub stride_scale: f64,
    /// Added to the stance fraction.
    pub stance_offset: f64,
    /// Multiplier of the mid-stance duration.
    pub mid_stance_scale: f64,
    /// Multiplier of the swing height.
    pub swing_height_scale: f64,
    /// Multiplier of toe-off and heel-strike pitch.
    pub pitch_scale: f64,
    /// Reaction time \[s\] of the handheld trigger after passing a marker (mean).
    pub trigger_delay_s: f64,
    /// Multiplier of the stance and swing wobble (0 = a truly still stance, a planar swing).
    #[serde(default = "one")]
    pub wobble_scale: f64,
    /// Multiplier of the heel-strike impact (0 = none).
    #[serde(default = "one")]
    pub impact_scale: f64,
}

fn one() -> f64 {
    1.0
}

impl Subject {
    /// This subject with a truly still stance, a planar swing and no heel-strike impact (the smooth
    /// kinematics of discretisation tests).
    pub fn smooth(self) -> Self {
        Self {
            wobble_scale: 0.0,
            impact_scale: 0.0,
            ..self
        }
    }

    /// The population-mean subject (no variation).
    pub fn average(id: usize) -> Self {
        Self {
            id,
            cadence_scale: 1.0,
            stride_scale: 1.0,
            stance_offset: 0.0,
            mid_stance_scale: 1.0,
            swing_height_scale: 1.0,
            pitch_scale: 1.0,
            trigger_delay_s: 0.25,
            wobble_scale: 1.0,
            impact_scale: 1.0,
        }
    }

    /// A subject drawn from `seed` and `id` (same inputs, same subject): cadence +-5 %,
    /// stride +-8 %, stance fraction +-0.02, mid-stance +-20 %, swing height +-15 %,
    /// pitch +-10 % (uniform), trigger delay 0.15..0.35 s.
    pub fn seeded(id: usize, seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(mix(seed, 0x5b_1ec7 ^ id as u64));
        let mut u = |a: f64| 1.0 + r.gen_range(-a..a);
        let cadence_scale = u(0.05);
        let stride_scale = u(0.08);
        let stance_offset = u(0.02) - 1.0;
        let mid_stance_scale = u(0.2);
        let swing_height_scale = u(0.15);
        let pitch_scale = u(0.10);
        let trigger_delay_s = 0.25 * u(0.4);
        Self {
            id,
            cadence_scale,
            stride_scale,
            stance_offset,
            mid_stance_scale,
            swing_height_scale,
            pitch_scale,
            trigger_delay_s,
            wobble_scale: 1.0,
            impact_scale: 1.0,
        }
    }

    /// This subject's gait for `motion`: the default gait scaled by this subject's factors,
    /// with the stance wobble scaled by `(speed / default speed)^`[`WOBBLE_SPEED_EXPONENT`].
    /// An error for [`MotionType::RunWalk`], which is not a gait.
    pub fn gait(&self, motion: MotionType) -> Result<GaitParams, super::SimError> {
        let Some(g) = default_gait(motion) else {
            return Err(super::SimError::NotAGait(motion));
        };
        let mut out = GaitParams {
            cadence_spm: g.cadence_spm * self.cadence_scale,
            stride_m: g.stride_m * self.stride_scale,
            stance_fraction: g.stance_fraction + self.stance_offset,
            mid_stance_s: g.mid_stance_s * self.mid_stance_scale,
            swing_height_m: g.swing_height_m * self.swing_height_scale,
            toe_off_pitch_rad: g.toe_off_pitch_rad * self.pitch_scale,
            heel_strike_pitch_rad: g.heel_strike_pitch_rad * self.pitch_scale,
            stance_wobble_rad_s: g.stance_wobble_rad_s * self.wobble_scale,
            swing_wobble_rad_s: g.swing_wobble_rad_s * self.wobble_scale,
            impact_m: g.impact_m * self.impact_scale,
            ..g
        };
        out.stance_wobble_rad_s *= (out.speed_mps() / g.speed_mps()).powf(WOBBLE_SPEED_EXPONENT);
        Ok(out)
    }
}

/// Mixes a user seed with a stream number into an independent 64-bit seed (splitmix64).
pub(crate) fn mix(seed: u64, stream: u64) -> u64 {
    let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
