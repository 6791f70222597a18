//! Total-station measurement model: polar measurement (slope distance, horizontal
//! direction, zenith angle) from the instrument at the station-frame origin.

use crate::obs::{Observation, Polar, PolarDistance};
use nalgebra::Point3;
use rand::Rng;
use rand_distr::StandardNormal;

/// One arc second \[rad\].
pub const ARC_SECOND_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// The instrument's accuracy specification (1 sigma).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InstrumentSpec {
    /// Angle accuracy, horizontal direction and zenith angle \[rad\].
    pub sigma_angle_rad: f64,
    /// Constant part of the distance accuracy \[m\].
    pub sigma_distance_m: f64,
    /// Distance-proportional part of the distance accuracy [parts per million].
    pub sigma_distance_ppm: f64,
}

impl InstrumentSpec {
    /// Leica Nova MS50: 1 arc second, 1 mm + 1.5 ppm (prism mode).
    pub const MS50: InstrumentSpec = InstrumentSpec {
        sigma_angle_rad: ARC_SECOND_RAD,
        sigma_distance_m: 0.001,
        sigma_distance_ppm: 1.5,
    };

    /// Leica Nova MS50: [`Self::MS50`].
    pub fn ms50() -> Self {
        Self::MS50
    }

    /// A perfect instrument (no noise).
    pub fn perfect() -> Self {
        InstrumentSpec {
            sigma_angle_rad: 0.0,
            sigma_distance_m: 0.0,
            sigma_distance_ppm: 0.0,
        }
    }

    /// Distance accuracy at range `d_m` \[m\].
    pub fn sigma_distance_at(&self, d_m: f64) -> f64 {
        self.sigma_distance_m + self.sigma_distance_ppm * 1e-6 * d_m
    }

    /// A noisy measurement of the point `p` (station frame, instrument at the origin)
    /// \[m\]: distance, direction and zenith angle each perturbed by their sigma.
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

    /// A noisy copy of a raw polar observation: direction and zenith angle perturbed by
    /// the angle sigma, distances by the distance sigma, each divided by the square root
    /// of the number of shots averaged.
    pub fn perturb_polar<R: Rng>(&self, p: &Polar, rng: &mut R) -> Polar {
        let k = 1.0 / (p.shots.max(1) as f64).sqrt();
        let mut n = || -> f64 { rng.sample::<f64, _>(StandardNormal) * k };
        let mut q = *p;
        q.hz_rad += self.sigma_angle_rad * n();
        q.distance = match p.distance {
            PolarDistance::Slope { sd_m, v_rad } => PolarDistance::Slope {
                sd_m: sd_m + self.sigma_distance_at(sd_m) * n(),
                v_rad: v_rad + self.sigma_angle_rad * n(),
            },
            PolarDistance::Horizontal { hd_m, dh_m } => PolarDistance::Horizontal {
                hd_m: hd_m + self.sigma_distance_at(hd_m) * n(),
                dh_m: dh_m + self.sigma_distance_at(dh_m.abs()) * n(),
            },
        };
        q
    }

    /// A noisy copy of an observed point \[m\], station frame: from its raw polar
    /// observation when it has one (the instrument wherever the file put it, e.g. on a
    /// known point), else by [`InstrumentSpec::measure`] about the station-frame origin.
    pub fn perturb_observation<R: Rng>(&self, o: &Observation, rng: &mut R) -> Point3<f64> {
        match &o.polar {
            Some(p) => o.p_station + (self.perturb_polar(p, rng).offset() - p.offset()),
            None => self.measure(&o.p_station, rng),
        }
    }
}
