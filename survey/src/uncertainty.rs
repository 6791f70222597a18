//! Monte Carlo propagation of the instrument specification to marker positions.

use crate::error::{Result, SurveyError};
use crate::instrument::InstrumentSpec;
use crate::map::MarkerMap;
use crate::obs::Survey;
use nalgebra::{Matrix2, Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

/// Monte Carlo propagation: re-measure every point `samples` times with the
/// instrument noise (about the measured value; from the raw angles and distances where
/// the file had them, see [`InstrumentSpec::perturb_observation`]), rerun the pipeline,
/// and take the sample covariance of every marker position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarlo {
    /// Instrument accuracy.
    pub spec: InstrumentSpec,
    /// Number of samples (>= 2).
    pub samples: usize,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// Show a progress bar on stderr (hidden anyway when stderr is not a terminal).
    pub progress: bool,
}

/// A 1-sigma horizontal error ellipse (nav x-y plane).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ellipse {
    /// Semi-major axis \[m\].
    pub semi_major_m: f64,
    /// Semi-minor axis \[m\].
    pub semi_minor_m: f64,
    /// Direction of the major axis, counter-clockwise from nav +x \[deg\], in (-90, 90].
    pub orientation_deg: f64,
}

impl Ellipse {
    /// The 1-sigma ellipse of the x-y block of a position covariance \[m^2\].
    pub fn from_covariance(c: &Matrix3<f64>) -> Ellipse {
        let m = Matrix2::new(c[(0, 0)], c[(0, 1)], c[(1, 0)], c[(1, 1)]);
        let e = m.symmetric_eigen();
        let (imax, imin) = if e.eigenvalues[0] >= e.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let v = e.eigenvectors.column(imax);
        let mut ang = v[1].atan2(v[0]).to_degrees();
        if ang <= -90.0 {
            ang += 180.0;
        } else if ang > 90.0 {
            ang -= 180.0;
        }
        Ellipse {
            semi_major_m: e.eigenvalues[imax].max(0.0).sqrt(),
            semi_minor_m: e.eigenvalues[imin].max(0.0).sqrt(),
            orientation_deg: ang,
        }
    }
}

impl MonteCarlo {
    /// Propagates: `pipeline` maps perturbed copies of `passes` to a map; returns the
    /// position covariance \[m^2\] (nav frame) of every marker of the maps.
    pub fn propagate<F>(
        &self,
        passes: &[Survey],
        pipeline: F,
    ) -> Result<BTreeMap<u32, Matrix3<f64>>>
    where
        F: Fn(&[Survey]) -> Result<MarkerMap>,
    {
        if self.samples < 2 {
            return Err(SurveyError::Parameter {
                name: "samples",
                reason: format!("{} Monte Carlo samples, at least 2 needed", self.samples),
            });
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut draws: BTreeMap<u32, Vec<Vector3<f64>>> = BTreeMap::new();
        let bar = footmark_core::progress::bar_if(self.progress, Some(self.samples));
        for _ in 0..self.samples {
            bar.inc(1);
            let perturbed: Vec<Survey> = passes
                .iter()
                .map(|s| {
                    let mut s = s.clone();
                    for st in &mut s.stations {
                        for p in &mut st.points {
                            p.p_station = self.spec.perturb_observation(p, &mut rng);
                        }
                    }
                    s
                })
                .collect();
            let map = pipeline(&perturbed)?;
            for m in &map.markers {
                draws
                    .entry(m.id)
                    .or_default()
                    .push(m.t_nav_marker.translation.vector);
            }
        }
        bar.finish_and_clear();
        Ok(draws
            .into_iter()
            .map(|(id, v)| {
                let n = v.len() as f64;
                let mean = v.iter().sum::<Vector3<f64>>() / n;
                let cov = v
                    .iter()
                    .map(|x| (x - mean) * (x - mean).transpose())
                    .sum::<Matrix3<f64>>()
                    / (n - 1.0).max(1.0);
                (id, cov)
            })
            .collect())
    }
}
