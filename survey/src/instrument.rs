//! Total-station measurement model: polar measurement (slope distance, horizontal
//! direction, zenith angle) from the instrument at the station-frame origin.

use nalgebra::Point3;
use rand::Rng;
use rand_distr::StandardNormal;

/// One arc second [rad].
pub const ARC_SECOND_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// The instrument's accuracy specification (1 sigma).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InstrumentSpec {
    /// Angle accuracy, horizontal direction and zenith angle [rad].
    pub sigma_angle_rad: f64,
    /// Constant part of the distance accuracy [m].
    pub sigma_distance_m: f64,
    /// Distance-proportional part of the distance accuracy [parts per million].
    pub sigma_distance_ppm: f64,
}

impl InstrumentSpec {
    /// Leica Nova MS50: 1 arc second, 1 mm + 1.5 ppm (prism mode).
    pub fn ms50() -> Self {
        InstrumentSpec {
            sigma_angle_rad: ARC_SECOND_RAD,
            sigma_distance_m: 0.001,
            sigma_distance_ppm: 1.5,
        }
    }

    /// A perfect instrument (no noise).
    pub fn perfect() -> Self {
        InstrumentSpec {
            sigma_angle_rad: 0.0,
            sigma_distance_m: 0.0,
            sigma_distance_ppm: 0.0,
        }
    }

    /// Distance accuracy at range `d_m` [m].
    pub fn sigma_distance_at(&self, d_m: f64) -> f64 {
        self.sigma_distance_m + self.sigma_distance_ppm * 1e-6 * d_m
    }

    /// A noisy measurement of the point `p` (station frame, instrument at the origin)
    /// [m]: distance, direction and zenith angle each perturbed by their sigma.
    pub fn measure<R: Rng>(&self, p: &Point3<f64>, rng: &mut R) -> Point3<f64> {
        let d = p.coords.norm();
        if d == 0.0 {
            return *p;
        }
        let hz = p.y.atan2(p.x);
        let zen = (p.z / d).clamp(-1.0, 1.0).acos();
        let n = |rng: &mut R| -> f64 { rng.sample(StandardNormal) };
        let d2 = d + self.sigma_distance_at(d) * n(rng);
        let hz2 = hz + self.sigma_angle_rad * n(rng);
        let zen2 = zen + self.sigma_angle_rad * n(rng);
        Point3::new(
            d2 * zen2.sin() * hz2.cos(),
            d2 * zen2.sin() * hz2.sin(),
            d2 * zen2.cos(),
        )
    }
}
