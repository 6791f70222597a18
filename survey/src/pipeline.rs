//! The whole survey computation as one value: fit, chain, loop closure, optional
//! relaxation and Monte Carlo uncertainty.

use crate::chain::{self, MarkerFitter};
use crate::error::{Result, SurveyError};
use crate::map::{MapMethod, MarkerMap};
use crate::obs::Survey;
use crate::relax::PoseGraphRelaxation;
use crate::uncertainty::MonteCarlo;

/// Survey processing parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Surveyor {
    /// Marker fits (layout, SE(3)/Sim(3), residual tolerance).
    pub fitter: MarkerFitter,
    /// Marker whose frame is the navigation frame (marker 1 by default).
    pub origin: u32,
    /// Combine all measurements by SDP pose-graph relaxation instead of using the
    /// forward chain.
    pub relax: bool,
    /// Route length out and back for the loop-closure percentage \[m\]; `None`: twice the
    /// polyline through the forward chain's markers.
    pub path_length_m: Option<f64>,
    /// Monte Carlo uncertainty of marker positions; `None`: zero covariances.
    pub monte_carlo: Option<MonteCarlo>,
}

/// Everything a survey run produces.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyResult {
    /// The final map (forward chain, or relaxed), with loop closure, residuals and
    /// covariances.
    pub map: MarkerMap,
    /// The forward-only chain map (no covariances).
    pub forward_map: MarkerMap,
}

impl Surveyor {
    /// Default processing with `fitter`: origin marker 1, forward chain, no Monte Carlo.
    pub fn new(fitter: MarkerFitter) -> Self {
        Surveyor {
            fitter,
            origin: 1,
            relax: false,
            path_length_m: None,
            monte_carlo: None,
        }
    }

    /// The map only (no loop closure, residuals or covariances), from the forward pass
    /// and optionally a backward pass: used for each Monte Carlo sample.
    fn poses(&self, forward: &Survey, others: &[Survey]) -> Result<MarkerMap> {
        let mut edges = chain::edges(&self.fitter.fit_survey(forward)?);
        let fwd = chain::compound(&edges, self.origin)?;
        if self.relax {
            for b in others {
                edges.extend(chain::edges(&self.fitter.fit_survey(b)?));
            }
            PoseGraphRelaxation::new(self.origin).relax(&edges)
        } else {
            Ok(chain::chain_to_map(&fwd, MapMethod::Forward))
        }
    }

    /// Runs the survey computation on a forward pass and an optional backward pass.
    pub fn run(&self, forward: &Survey, backward: Option<&Survey>) -> Result<SurveyResult> {
        self.run_all(forward, backward, &[])
    }

    /// As [`Surveyor::run`], with further redundant passes `extra` that only the
    /// relaxation uses (their residuals are reported with pass names `extra1`, ...).
    pub fn run_all(
        &self,
        forward: &Survey,
        backward: Option<&Survey>,
        extra: &[Survey],
    ) -> Result<SurveyResult> {
        let names = ["forward".to_string(), "backward".to_string()];
        let passes = std::iter::once((&names[0], forward))
            .chain(backward.map(|b| (&names[1], b)))
            .map(|(n, s)| (n.clone(), s))
            .chain(
                extra
                    .iter()
                    .enumerate()
                    .map(|(k, s)| (format!("extra{}", k + 1), s)),
            );
        for (name, s) in passes {
            s.check_links()
                .map_err(|m| SurveyError::Graph(format!("{name} pass: {m}")))?;
        }
        let ffits = self.fitter.fit_survey(forward)?;
        let fedges = chain::edges(&ffits);
        let fchain = chain::compound(&fedges, self.origin)?;
        let forward_map = chain::chain_to_map(&fchain, MapMethod::Forward);
        let mut residuals = self.fitter.residuals(&ffits, "forward");
        let mut all_edges = fedges.clone();
        let mut loop_closure = None;
        if let Some(b) = backward {
            let bfits = self.fitter.fit_survey(b)?;
            residuals.extend(self.fitter.residuals(&bfits, "backward"));
            let bedges = chain::edges(&bfits);
            let far = *fchain.order.last().unwrap_or(&self.origin);
            let bchain = chain::compound(&bedges, far)?;
            loop_closure = Some(chain::loop_closure(&fchain, &bchain, self.path_length_m)?);
            all_edges.extend(bedges);
        }
        for (k, x) in extra.iter().enumerate() {
            let xfits = self.fitter.fit_survey(x)?;
            residuals.extend(self.fitter.residuals(&xfits, &format!("extra{}", k + 1)));
            all_edges.extend(chain::edges(&xfits));
        }
        let mut map = if self.relax {
            PoseGraphRelaxation::new(self.origin).relax(&all_edges)?
        } else {
            forward_map.clone()
        };
        map.loop_closure = loop_closure;
        map.residuals = residuals;
        if let Some(mc) = &self.monte_carlo {
            let passes: Vec<Survey> = std::iter::once(forward.clone())
                .chain(backward.cloned())
                .chain(extra.iter().cloned())
                .collect();
            let cov = mc.propagate(&passes, |p| self.poses(&p[0], &p[1..]))?;
            for m in &mut map.markers {
                if let Some(c) = cov.get(&m.id) {
                    m.covariance = *c;
                }
            }
        }
        Ok(SurveyResult { map, forward_map })
    }
}
