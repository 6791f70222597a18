//! Total-station observations: stations, each with the surveyed points of the markers it
//! sees, in the station frame \[m\]. The data model only: the observation CSV is read and
//! written by [`crate::formats::csv`], GSI by [`crate::gsi`] and [`crate::points`] (which
//! also reads LandXML and the other instrument formats, [`crate::formats`]).

use crate::role::Role;
use nalgebra::{Point3, Vector3};
use serde::Serialize;

/// One surveyed point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Marker id.
    pub marker: u32,
    /// Which of the marker's points.
    pub role: Role,
    /// Measured coordinates in the station frame \[m\] (x = easting, y = northing, z = height).
    pub p_station: Point3<f64>,
    /// The raw polar observation the coordinates were reduced from, when the file had one
    /// (the Monte Carlo then perturbs it instead of the coordinates).
    pub polar: Option<Polar>,
}

/// The distance part of a polar observation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PolarDistance {
    /// Slope distance \[m\] and zenith angle \[rad\].
    Slope {
        /// Slope distance \[m\].
        sd_m: f64,
        /// Zenith angle \[rad\] (face II: above pi).
        v_rad: f64,
    },
    /// Horizontal distance \[m\] and height difference from the instrument's tilting axis
    /// to the reflector \[m\].
    Horizontal {
        /// Horizontal distance \[m\].
        hd_m: f64,
        /// Height difference \[m\].
        dh_m: f64,
    },
}

/// A polar observation from an instrument: horizontal direction (clockwise from the
/// instrument's zero direction, which is the station frame's +y = north) and a distance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Polar {
    /// Horizontal direction \[rad\].
    pub hz_rad: f64,
    /// The distance and its vertical part.
    pub distance: PolarDistance,
    /// Number of shots this observation is the mean of (>= 1).
    pub shots: u32,
}

impl Polar {
    /// The reflector's offset from the instrument's tilting axis, station frame
    /// (easting, northing, height) \[m\].
    pub fn offset(&self) -> Vector3<f64> {
        let (s, c) = self.hz_rad.sin_cos();
        match self.distance {
            PolarDistance::Slope { sd_m, v_rad } => {
                let h = sd_m * v_rad.sin();
                Vector3::new(h * s, h * c, sd_m * v_rad.cos())
            }
            PolarDistance::Horizontal { hd_m, dh_m } => Vector3::new(hd_m * s, hd_m * c, dh_m),
        }
    }

    /// The same observation in face I (zenith angle in [0, pi], direction turned by pi
    /// when it was face II); the offset is unchanged.
    pub fn face_one(&self) -> Polar {
        use std::f64::consts::{PI, TAU};
        let mut p = *self;
        if let PolarDistance::Slope { sd_m, v_rad } = p.distance {
            let v = v_rad.rem_euclid(TAU);
            if v > PI {
                p.distance = PolarDistance::Slope {
                    sd_m,
                    v_rad: TAU - v,
                };
                p.hz_rad += PI;
            }
        }
        p.hz_rad = p.hz_rad.rem_euclid(TAU);
        p
    }

    /// The mean of observations of one point (in face I; directions averaged on the
    /// circle); `None` when they are empty or mix slope and horizontal distances.
    pub fn mean<'a>(obs: impl Iterator<Item = &'a Polar>) -> Option<Polar> {
        let v: Vec<Polar> = obs.map(Polar::face_one).collect();
        let first = v.first()?;
        let n = v.len() as f64;
        let (s, c) = v.iter().fold((0.0, 0.0), |a, p| {
            (a.0 + p.hz_rad.sin(), a.1 + p.hz_rad.cos())
        });
        let hz = s.atan2(c).rem_euclid(std::f64::consts::TAU);
        let distance = match first.distance {
            PolarDistance::Slope { .. } => {
                let mut sd = 0.0;
                let mut vz = 0.0;
                for p in &v {
                    let PolarDistance::Slope { sd_m, v_rad } = p.distance else {
                        return None;
                    };
                    sd += sd_m;
                    vz += v_rad;
                }
                PolarDistance::Slope {
                    sd_m: sd / n,
                    v_rad: vz / n,
                }
            }
            PolarDistance::Horizontal { .. } => {
                let mut hd = 0.0;
                let mut dh = 0.0;
                for p in &v {
                    let PolarDistance::Horizontal { hd_m, dh_m } = p.distance else {
                        return None;
                    };
                    hd += hd_m;
                    dh += dh_m;
                }
                PolarDistance::Horizontal {
                    hd_m: hd / n,
                    dh_m: dh / n,
                }
            }
        };
        Some(Polar {
            hz_rad: hz,
            distance,
            shots: v.iter().map(|p| p.shots).sum(),
        })
    }
}

/// One instrument set-up and everything measured from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Station name (unique within a survey).
    pub name: String,
    /// The points, in file order.
    pub points: Vec<Observation>,
}

impl Station {
    /// Ids of the markers this station measured, ascending, without duplicates.
    pub fn markers(&self) -> Vec<u32> {
        let mut ids: Vec<u32> = self.points.iter().map(|p| p.marker).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// The points of one marker, in file order.
    pub fn points_of(&self, marker: u32) -> Vec<Observation> {
        self.points
            .iter()
            .filter(|p| p.marker == marker)
            .copied()
            .collect()
    }
}

/// A survey pass (e.g. forward or backward): stations in the order they were set up.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Survey {
    /// The stations, in order of first appearance in the file.
    pub stations: Vec<Station>,
}

impl Survey {
    pub(crate) fn push(&mut self, station: &str, obs: Observation) {
        match self.stations.iter_mut().find(|s| s.name == station) {
            Some(s) => s.points.push(obs),
            None => self.stations.push(Station {
                name: station.to_string(),
                points: vec![obs],
            }),
        }
    }

    /// Total number of points.
    pub fn len(&self) -> usize {
        self.stations.iter().map(|s| s.points.len()).sum()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks that every station measured at least two markers (a station with one
    /// marker links nothing and would be dropped silently); the message names the
    /// station and the marker.
    pub fn check_links(&self) -> std::result::Result<(), String> {
        for s in &self.stations {
            if let [only] = s.markers()[..] {
                return Err(format!(
                    "station {} measured only marker {only}: a station must measure at least two markers to link them",
                    s.name
                ));
            }
        }
        Ok(())
    }
}
