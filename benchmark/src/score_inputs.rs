//! What `footmark score` reads for marker scoring without a manifest, or for one trial of
//! a campaign manifest (the trial lookup), and the source record of a trajectory file.

use crate::error::BenchError;
use crate::single::{MarkerSource, TrajectorySource};
use crate::triggers::ClockMode;
use nalgebra::Vector3;

impl TrajectorySource {
    /// The source record of the trajectory `r` read from `path`.
    pub fn of(path: &std::path::Path, r: &footmark_io::ExternalTrajectory) -> Self {
        let t = &r.traj.t;
        Self {
            path: path.display().to_string(),
            format: r.format.name().into(),
            frame: r.frame.name().into(),
            samples: r.traj.len(),
            time_source: r.time_source.clone(),
            span_s: [t[0], t[t.len() - 1]],
        }
    }
}

/// What marker scoring needs: the visited markers \[m\] (map frame) with their presses
/// \[s\] (trigger clock), the route, the clock relation and where they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerInputs {
    /// The files and visits, for the report.
    pub source: MarkerSource,
    /// Trigger presses \[s\], one per visit.
    pub presses: Vec<f64>,
    /// Visited marker ids and positions \[m\], map frame.
    pub visited: Vec<(u32, Vector3<f64>)>,
    /// The route polyline \[m\], map frame xy (a campaign's).
    pub route: Option<Vec<[f64; 2]>>,
    /// The trigger clock against the trajectory's.
    pub clock: ClockMode,
}

impl MarkerInputs {
    /// The markers, presses, visits, route and clock of trial `id` of the campaign at
    /// `campaign`.
    pub fn from_campaign(campaign: &std::path::Path, id: &str) -> Result<Self, BenchError> {
        let c = crate::Campaign::load(campaign)?; // names the file
        let t = c.trials.iter().find(|t| t.id == id).ok_or_else(|| {
            let ids: Vec<&str> = c.trials.iter().map(|t| t.id.as_str()).collect();
            BenchError::Input(format!(
                "{}: no trial '{id}' (trials: {})",
                campaign.display(),
                ids.join(", ")
            ))
        })?;
        let trig = t.triggers.clone().ok_or_else(|| {
            BenchError::Input(format!(
                "{}: trial '{id}' has no trigger file",
                campaign.display()
            ))
        })?;
        let name = format!("{} (trial {id})", campaign.display());
        Self::new(&c.markers, &trig, &t.visits, c.route.clone(), t.clock, name)
    }

    /// The markers of the map at `map` (footmark survey's map.json), the presses of
    /// `triggers` and the `visits` in order, on the same clock.
    pub fn from_map(
        map: &std::path::Path,
        triggers: &std::path::Path,
        visits: &[u32],
    ) -> Result<Self, BenchError> {
        let markers = crate::campaign::read_map_json(map)?; // names the file
        let name = map.display().to_string();
        Self::new(&markers, triggers, visits, None, ClockMode::Same, name)
    }

    fn new(
        markers: &std::collections::BTreeMap<u32, Vector3<f64>>,
        triggers: &std::path::Path,
        visits: &[u32],
        route: Option<Vec<[f64; 2]>>,
        clock: ClockMode,
        map_name: String,
    ) -> Result<Self, BenchError> {
        let presses = crate::triggers::read_triggers(triggers)?; // names the file
        let visited = visits
            .iter()
            .map(|id| {
                markers.get(id).map(|p| (*id, *p)).ok_or_else(|| {
                    let known: Vec<String> = markers.keys().map(|k| k.to_string()).collect();
                    BenchError::Input(format!(
                        "visits: marker {id} is not in {map_name} (markers {})",
                        known.join(", ")
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            source: MarkerSource {
                map: map_name,
                triggers: triggers.display().to_string(),
                visits: visits.to_vec(),
            },
            presses,
            visited,
            route,
            clock,
        })
    }
}
