//! Simulated survey of the paper's hallway (the canonical hallway shared with the IMU
//! simulator and the benchmark): six floor markers, a station between each consecutive
//! pair, forward (1 -> 6) and backward (6 -> 1) passes, noise from the instrument
//! specification.

use crate::error::{Result, SurveyError};
use crate::formats::csv::write_csv;
use crate::gsi::encode_point_id;
use crate::gsi::{write_polar, GsiFormat, PolarSetup, PolarShot};
use crate::instrument::InstrumentSpec;
use crate::layout::Layout;
use crate::map::{MapMethod, Marker, MarkerMap};
use crate::obs::{Observation, Station, Survey};
use crate::role::Role;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Nominal marker positions of the canonical hallway, nav frame of marker 1 \[m\]:
/// (id, position, yaw \[rad\]) ([`footmark_core::hallway::markers`]).
pub use footmark_core::hallway::markers as hallway_markers;

/// Route length of the canonical hallway out and back through the corner (50, 0, 0) \[m\]
/// ([`footmark_core::hallway::ROUTE_LENGTH_M`]).
pub use footmark_core::hallway::ROUTE_LENGTH_M as HALLWAY_ROUTE_LENGTH_M;

/// A simulated campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveySim {
    /// Forward pass: stations S1..S5 between markers (1,2) .. (5,6).
    pub forward: Survey,
    /// Backward pass: stations S6..S10 between markers (6,5) .. (2,1).
    pub backward: Survey,
    /// The nominal point layout used (the default 28 cm tag).
    pub layout: Layout,
    /// The true markers (method `truth`, frame of marker 1).
    pub truth: MarkerMap,
    /// True pose of every station frame in the nav frame, by station name.
    pub stations: Vec<(String, Isometry3<f64>)>,
    /// Route length out and back \[m\].
    pub route_length_m: f64,
}

/// Simulates the canonical hallway survey with `spec` noise and seed `seed`: marker
/// truth perturbed from nominal by up to 2 deg yaw and 5 mm (marker 1 exact, it defines
/// the frame), stations ~1 m beside the midpoint of each pair, instrument 1.5 m high,
/// random heading of each station frame.
pub fn simulate_hallway_survey(seed: u64, spec: &InstrumentSpec) -> SurveySim {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let markers = perturbed_markers(&mut rng);
    let mut passes = PassSim {
        markers: &markers,
        layout: Layout::default(),
        spec,
        stations: Vec::new(),
    };
    let fwd_pairs: Vec<(usize, usize)> = (0..5).map(|i| (i, i + 1)).collect();
    let bwd_pairs: Vec<(usize, usize)> = (0..5).rev().map(|i| (i + 1, i)).collect();
    let forward = passes.pass(&fwd_pairs, 1, 1.0, &mut rng);
    let backward = passes.pass(&bwd_pairs, 6, -1.0, &mut rng);
    let PassSim {
        layout, stations, ..
    } = passes;
    SurveySim {
        forward,
        backward,
        layout,
        truth: MarkerMap {
            origin: 1,
            method: MapMethod::Truth,
            markers,
            loop_closure: None,
            residuals: Vec::new(),
            certificate: None,
        },
        stations,
        route_length_m: HALLWAY_ROUTE_LENGTH_M,
    }
}

/// The hallway's markers, perturbed from nominal by up to 3.5 mm in x and y and 2 deg
/// of yaw (marker 1 exact: it defines the frame).
fn perturbed_markers(rng: &mut ChaCha8Rng) -> Vec<Marker> {
    let mut markers = Vec::new();
    for (id, p, yaw) in hallway_markers() {
        let (dp, dyaw) = if id == 1 {
            (Vector3::zeros(), 0.0)
        } else {
            (
                Vector3::new(
                    rng.gen_range(-0.0035..0.0035),
                    rng.gen_range(-0.0035..0.0035),
                    0.0,
                ),
                rng.gen_range(-2.0f64..2.0).to_radians(),
            )
        };
        markers.push(Marker {
            id,
            t_nav_marker: Isometry3::from_parts(
                Translation3::from(p + dp),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw + dyaw),
            ),
            covariance: Matrix3::zeros(),
        });
    }
    markers
}

/// What the survey passes share: the true markers, the point layout, the instrument and
/// the true station poses so far (by name, in survey order).
struct PassSim<'a> {
    markers: &'a [Marker],
    layout: Layout,
    spec: &'a InstrumentSpec,
    stations: Vec<(String, Isometry3<f64>)>,
}

impl PassSim<'_> {
    /// One pass: a station beside each pair of `pairs` (marker indices), named from
    /// `S<first>`, `side` 1 on the left of the pair's direction, -1 on its right.
    fn pass(
        &mut self,
        pairs: &[(usize, usize)],
        first: usize,
        side: f64,
        rng: &mut ChaCha8Rng,
    ) -> Survey {
        let mut survey = Survey::default();
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let t_nav_station = self.station_pose(a, b, side, rng);
            let name = format!("S{}", first + k);
            let inv = t_nav_station.inverse();
            let mut points = Vec::new();
            for m in [a, b] {
                self.observe(m, &inv, rng, &mut points);
            }
            survey.stations.push(Station {
                name: name.clone(),
                points,
            });
            self.stations.push((name, t_nav_station));
        }
        survey
    }

    /// A station about 1 m to the `side` of the midpoint of markers `a` and `b`,
    /// instrument 1.5 m high, random heading (station frame -> navigation frame).
    fn station_pose(&self, a: usize, b: usize, side: f64, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
        let pa = self.markers[a].t_nav_marker.translation.vector;
        let pb = self.markers[b].t_nav_marker.translation.vector;
        let along = (pb - pa).normalize();
        let left = Vector3::new(-along.y, along.x, 0.0);
        let pos = (pa + pb) / 2.0
            + left * side * rng.gen_range(0.7..1.3)
            + along * rng.gen_range(-0.5..0.5)
            + Vector3::new(0.0, 0.0, 1.5 + rng.gen_range(-0.1..0.1));
        let heading = rng.gen_range(0.0..std::f64::consts::TAU);
        Isometry3::from_parts(
            Translation3::from(pos),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading),
        )
    }

    /// Measures every role's point of marker `m` from the station `inv` (navigation ->
    /// station frame) into `points`.
    fn observe(
        &self,
        m: usize,
        inv: &Isometry3<f64>,
        rng: &mut ChaCha8Rng,
        points: &mut Vec<Observation>,
    ) {
        let marker = &self.markers[m];
        for role in Role::ALL {
            let nominal = self
                .layout
                .nominal(marker.id, role)
                .unwrap_or_else(Point3::origin);
            let p_station = inv * (marker.t_nav_marker * nominal);
            points.push(Observation {
                marker: marker.id,
                role,
                p_station: self.spec.measure(&p_station, rng),
                polar: None,
            });
        }
    }
}

/// Writes `forward.csv`, `backward.csv`, `layout.json` and `truth.json` into `dir`
/// (created if missing), each atomically.
pub fn write_survey_sim(sim: &SurveySim, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| SurveyError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    write_csv(&sim.forward, &dir.join("forward.csv"))?;
    write_csv(&sim.backward, &dir.join("backward.csv"))?;
    sim.layout.save(&dir.join("layout.json"))?;
    sim.truth.save(&dir.join("truth.json"))
}

/// The polar observations of a pass as GSI set-ups: per station a set-up block (name,
/// station point at E, N, H = 0 on the floor below the instrument, instrument height
/// from the simulated station pose) and one face-I shot per point (numeric point ids,
/// see [`encode_point_id`]; reflector height 0). With `both_faces`, every point is
/// also shot in face II (direction + 180 degrees, zenith angle 360 degrees - V).
pub fn polar_setups(sim: &SurveySim, pass: &Survey, both_faces: bool) -> Result<Vec<PolarSetup>> {
    use std::f64::consts::{PI, TAU};
    let mut out = Vec::new();
    for (k, st) in pass.stations.iter().enumerate() {
        let hi = sim
            .stations
            .iter()
            .find(|s| s.0 == st.name)
            .map_or(0.0, |s| s.1.translation.vector.z);
        let number: u32 = st
            .name
            .trim_start_matches('S')
            .parse()
            .unwrap_or(k as u32 + 1);
        let mut shots = Vec::new();
        for p in &st.points {
            let id = encode_point_id(number, p.marker, p.role).ok_or_else(|| {
                SurveyError::Parameter {
                    name: "marker",
                    reason: format!("marker id {} does not fit the numeric convention", p.marker),
                }
            })?;
            let q = p.p_station.coords;
            let sd = q.norm();
            let hz = q.x.atan2(q.y).rem_euclid(TAU);
            let v = (q.z / sd).clamp(-1.0, 1.0).acos();
            shots.push(PolarShot {
                id: id.to_string(),
                hz_rad: hz,
                v_rad: v,
                sd_m: sd,
                target_height_m: 0.0,
            });
            if both_faces {
                shots.push(PolarShot {
                    id: id.to_string(),
                    hz_rad: (hz + PI).rem_euclid(TAU),
                    v_rad: TAU - v,
                    sd_m: sd,
                    target_height_m: 0.0,
                });
            }
        }
        out.push(PolarSetup {
            name: st.name.clone(),
            enh_m: [0.0; 3],
            instrument_height_m: hi,
            shots,
        });
    }
    Ok(out)
}

/// Writes `forward.gsi` and `backward.gsi` into `dir`: the passes as GSI-16 polar
/// observations with the instrument's rounding (0.1 mgon, 0.1 mm), face I, atomically.
pub fn write_survey_gsi(sim: &SurveySim, dir: &Path) -> Result<()> {
    for (pass, name) in [
        (&sim.forward, "forward.gsi"),
        (&sim.backward, "backward.gsi"),
    ] {
        write_polar(
            &polar_setups(sim, pass, false)?,
            GsiFormat::Gsi16,
            &dir.join(name),
        )?;
    }
    Ok(())
}
