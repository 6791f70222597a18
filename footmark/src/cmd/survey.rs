//! `footmark survey`: a marker map from total-station observations (forward and
//! optionally backward pass), with loop closure, residuals, optional SDP relaxation and
//! Monte Carlo uncertainty.

use super::common::print_json;
use super::common::NameFile;
use anyhow::Context;
use footmark_survey::chain::MarkerFitter;
use footmark_survey::instrument::{InstrumentSpec, ARC_SECOND_RAD};
use footmark_survey::layout::{Layout, MarkerLayout};
use footmark_survey::obs::Survey;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::points::{load_survey, AssembleOptions};
use footmark_survey::summary::{RepeatedPoint, SurveySummary, TruthErrors, UnmatchedPoint};
use footmark_survey::survey_text::survey_text;
use footmark_survey::uncertainty::MonteCarlo;
use footmark_survey::MarkerMap;
use std::path::PathBuf;

const MS50: InstrumentSpec = InstrumentSpec::MS50;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark simulate --scenario survey --seed 1 --out sim/\n  footmark survey sim/forward.csv --backward sim/backward.csv --layout sim/layout.json --relax --out map.json --truth sim/truth.json --json"
)]
pub struct Args {
    /// Forward-pass observations: CSV (station,marker,role,x_m,y_m,z_m), Leica GSI-8 or
    /// GSI-16 (coordinates or polar observations), LandXML, Sokkia SDR33/SDR2x, Carlson
    /// RW5, Nikon RAW, Topcon GTS-7 text or GTS-2xx raw data, Trimble JobXML or Leica
    /// IDEX (each from the content)
    pub forward: PathBuf,
    /// Backward-pass observations (same formats); enables the loop closure
    #[arg(long)]
    pub backward: Option<PathBuf>,
    /// Further redundant passes, used by --relax only (repeatable)
    #[arg(long, value_name = "FILE")]
    pub extra: Vec<PathBuf>,
    /// Layout JSON of the nominal marker points (default: 28 cm tag, see docs/survey.md)
    #[arg(long)]
    pub layout: Option<PathBuf>,
    /// Tag side \[m\] of the default layout when no --layout is given
    #[arg(long, default_value_t = footmark_survey::layout::PAPER_TAG_SIZE_M, value_name = "M")]
    pub tag_size_m: f64,
    /// Combine all measurements by SDP pose-graph relaxation (else: forward chain)
    #[arg(long)]
    pub relax: bool,
    /// Fit markers with Sim(3) (estimate a scale) instead of SE(3)
    #[arg(long)]
    pub sim3: bool,
    /// Marker whose frame is the navigation frame
    #[arg(long, default_value_t = 1)]
    pub origin: u32,
    /// Residual tolerance \[mm\] above which a point is flagged
    #[arg(long, default_value_t = footmark_survey::chain::DEFAULT_TOLERANCE_M * 1e3, value_name = "MM")]
    pub tolerance_mm: f64,
    /// Route length out and back \[m\] for the loop-closure percentage (default: twice the
    /// polyline through the forward chain's markers)
    #[arg(long, value_name = "M")]
    pub path_length_m: Option<f64>,
    /// Monte Carlo samples for marker covariances (0: none, else at least 2)
    #[arg(long, default_value_t = 200)]
    pub mc_samples: usize,
    /// Seed of the Monte Carlo generator
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Instrument angle accuracy [arc seconds] (Leica MS50: 1)
    #[arg(long, default_value_t = MS50.sigma_angle_rad / ARC_SECOND_RAD, value_name = "ARCSEC")]
    pub sigma_angle_arcsec: f64,
    /// Instrument distance accuracy, constant part \[mm\] (MS50: 1)
    #[arg(long, default_value_t = MS50.sigma_distance_m * 1e3, value_name = "MM")]
    pub sigma_distance_mm: f64,
    /// Instrument distance accuracy, proportional part [ppm] (MS50: 1.5)
    #[arg(long, default_value_t = MS50.sigma_distance_ppm, value_name = "PPM")]
    pub sigma_ppm: f64,
    /// True map (JSON) to report position errors of the map and of the forward chain
    #[arg(long)]
    pub truth: Option<PathBuf>,
    /// Output map JSON
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the markers as CSV
    #[arg(long)]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub naming: super::points::Naming,
    /// List points that match no naming scheme and go on without them (else an error)
    #[arg(long)]
    pub skip_unmatched: bool,
    /// Spread \[mm\] of repeated shots of one point above which they are flagged
    /// (default: --tolerance-mm)
    #[arg(long, value_name = "MM")]
    pub repeat_tolerance_mm: Option<f64>,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// One pass read: the survey, with its repeats and unmatched points labelled by pass.
fn load(
    path: &std::path::Path,
    pass: &str,
    opt: &AssembleOptions,
    repeats: &mut Vec<RepeatedPoint>,
    unmatched: &mut Vec<UnmatchedPoint>,
) -> anyhow::Result<Survey> {
    let a = load_survey(path, opt)?;
    for w in &a.warnings {
        errln!("warning: {}: {w}", path.display());
    }
    a.survey
        .check_links()
        .map_err(|m| anyhow::anyhow!("{}: {m}", path.display()))?;
    repeats.extend(a.repeats.into_iter().map(|repeat| RepeatedPoint {
        pass: pass.to_string(),
        repeat,
    }));
    unmatched.extend(a.unmatched.into_iter().map(|point| UnmatchedPoint {
        pass: pass.to_string(),
        file: path.display().to_string(),
        point,
    }));
    Ok(a.survey)
}

fn check_nonneg(name: &str, v: f64) -> anyhow::Result<()> {
    anyhow::ensure!(
        v.is_finite() && v >= 0.0,
        "--{name} must be a finite number >= 0, got {v}"
    );
    Ok(())
}

/// The flags' numbers, checked.
fn check_args(a: &Args) -> anyhow::Result<()> {
    check_nonneg("tolerance-mm", a.tolerance_mm)?;
    check_nonneg("sigma-angle-arcsec", a.sigma_angle_arcsec)?;
    check_nonneg("sigma-distance-mm", a.sigma_distance_mm)?;
    check_nonneg("sigma-ppm", a.sigma_ppm)?;
    anyhow::ensure!(
        a.tag_size_m.is_finite() && a.tag_size_m > 0.0,
        "--tag-size-m must be > 0, got {}",
        a.tag_size_m
    );
    if let Some(l) = a.path_length_m {
        anyhow::ensure!(
            l.is_finite() && l > 0.0,
            "--path-length-m must be > 0, got {l}"
        );
    }
    if let Some(t) = a.repeat_tolerance_mm {
        check_nonneg("repeat-tolerance-mm", t)?;
    }
    Ok(())
}

/// Every pass read, with the repeated and unmatched points labelled by pass.
struct Passes {
    forward: Survey,
    backward: Option<Survey>,
    extra: Vec<Survey>,
    repeats: Vec<RepeatedPoint>,
    unmatched: Vec<UnmatchedPoint>,
}

fn load_passes(a: &Args) -> anyhow::Result<Passes> {
    let opt = AssembleOptions {
        scheme: a.naming.scheme()?,
        allow_unmatched: a.skip_unmatched,
        repeat_tolerance_m: a.repeat_tolerance_mm.unwrap_or(a.tolerance_mm) * 1e-3,
    };
    let mut repeats = Vec::new();
    let mut unmatched = Vec::new();
    let forward = load(&a.forward, "forward", &opt, &mut repeats, &mut unmatched)?;
    let backward = match &a.backward {
        Some(p) => Some(load(p, "backward", &opt, &mut repeats, &mut unmatched)?),
        None => None,
    };
    let mut extra = Vec::with_capacity(a.extra.len());
    for (k, p) in a.extra.iter().enumerate() {
        let pass = format!("extra{}", k + 1);
        extra.push(load(p, &pass, &opt, &mut repeats, &mut unmatched)?);
    }
    Ok(Passes {
        forward,
        backward,
        extra,
        repeats,
        unmatched,
    })
}

/// The flags turned into the library's surveyor (the one place they meet).
fn surveyor(a: &Args) -> anyhow::Result<Surveyor> {
    let layout = match &a.layout {
        Some(p) => Layout::load(p)?,
        None => Layout {
            default: MarkerLayout::square_tag(a.tag_size_m),
            markers: Default::default(),
        },
    };
    let mut fitter = MarkerFitter::new(layout);
    fitter.umeyama.with_scale = a.sim3;
    fitter.tolerance_m = a.tolerance_mm * 1e-3;
    let mut surveyor = Surveyor::new(fitter);
    surveyor.origin = a.origin;
    surveyor.relax = a.relax;
    surveyor.path_length_m = a.path_length_m;
    if a.mc_samples > 0 {
        surveyor.monte_carlo = Some(MonteCarlo {
            spec: InstrumentSpec {
                sigma_angle_rad: a.sigma_angle_arcsec * ARC_SECOND_RAD,
                sigma_distance_m: a.sigma_distance_mm * 1e-3,
                sigma_distance_ppm: a.sigma_ppm,
            },
            samples: a.mc_samples,
            seed: a.seed,
            progress: true,
        });
    }
    Ok(surveyor)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    check_args(&a)?;
    let passes = load_passes(&a)?;
    let result = surveyor(&a)?
        .run_all(&passes.forward, passes.backward.as_ref(), &passes.extra)
        .context("computing the survey")?;
    let map = &result.map;
    map.save(&a.out).name_file(&a.out)?;
    if let Some(c) = &a.csv {
        map.save_csv(c).name_file(c)?;
    }
    let truth_errors = match &a.truth {
        Some(p) => Some(
            TruthErrors::compare(map, &result.forward_map, &MarkerMap::load(p)?)
                .with_context(|| format!("comparing with the truth {}", p.display()))?,
        ),
        None => None,
    };
    if a.json {
        let s = SurveySummary::new(
            a.out.display().to_string(),
            map,
            passes.repeats,
            passes.unmatched,
            truth_errors,
        );
        return print_json(&serde_json::to_value(&s)?);
    }
    let out = a.out.display().to_string();
    let (r, u) = (&passes.repeats, &passes.unmatched);
    outln!("{}", survey_text(&out, map, r, u, truth_errors.as_ref()))
}
