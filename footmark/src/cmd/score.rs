//! `footmark score`: one trajectory against ground truth, without a manifest: a dense
//! truth (TUM, CSV, pyshoe .mat `gt`) or a marker map with trigger presses.

use super::common::{print_json, NameFile};
use anyhow::{bail, Context};
use footmark_benchmark::dense::{score_dense, DenseAlignment, DenseOptions, TimeOffset};
use footmark_benchmark::single::{score_markers, MarkerSource, ScoreReport, TrajectorySource};
use footmark_benchmark::triggers::{read_triggers, ClockMode};
use footmark_benchmark::FrameAlignment;
use footmark_io::{read_trajectory, ExternalTrajectory, TrajFrame, TrajInFormat, TrajReadOptions};
use footmark_reports::score_track::ScoreTrackFigure;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Against a dense truth (the default alignment is planar: yaw and translation):\n  \
footmark score est.tum --truth mocap.tum\n  \
footmark score est.csv --truth ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --align pyshoe --json\n  \
footmark score est.csv --truth gt.csv --truth-rate 100 --time-offset estimate --align se3 --plot aligned.svg\n\
Against surveyed markers and trigger presses (the campaign's scores):\n  \
footmark score est.csv --map map.json --triggers presses.csv --visits 1,2,3,4,5,6,5,4,3,2,1 --clock estimate-offset\n\n\
Formats: TUM (t x y z qx qy qz qw), CSV with a header naming x,y,z (and t, else --rate),\n\
footmark's trajectory CSV, pyshoe .mat (gt at ts). Frames: z-up (default), z-down (NED:\n\
(x, y, z) -> (x, -y, -z)), pyshoe (y mirrored, the default of .mat)."
)]
pub struct Args {
    /// The trajectory to score (TUM, CSV, or a pyshoe .mat's gt)
    pub estimate: PathBuf,
    /// Layout of the estimate: tum, csv or mat (default: from the extension and content)
    #[arg(long, value_parser = parse_format)]
    pub format: Option<TrajInFormat>,
    /// Frame of the estimate: z-up, z-down (NED) or pyshoe (default: z-up; .mat: pyshoe)
    #[arg(long, value_parser = parse_frame)]
    pub frame: Option<TrajFrame>,
    /// Sample rate \[Hz\] of an estimate CSV without a time column
    #[arg(long, value_name = "HZ", value_parser = super::common::parse_positive)]
    pub rate: Option<f64>,
    /// Dense ground truth: TUM, CSV or a pyshoe .mat (gt)
    #[arg(long, conflicts_with_all = ["map", "triggers", "visits", "campaign"], required_unless_present_any = ["map", "campaign"])]
    pub truth: Option<PathBuf>,
    /// Layout of the truth: tum, csv or mat (default: from the extension and content)
    #[arg(long, value_parser = parse_format, requires = "truth")]
    pub truth_format: Option<TrajInFormat>,
    /// Frame of the truth: z-up, z-down (NED) or pyshoe (default: z-up; .mat: pyshoe)
    #[arg(long, value_parser = parse_frame, requires = "truth")]
    pub truth_frame: Option<TrajFrame>,
    /// Sample rate \[Hz\] of a truth CSV without a time column
    #[arg(long, value_name = "HZ", value_parser = super::common::parse_positive, requires = "truth")]
    pub truth_rate: Option<f64>,
    /// Marker map (footmark survey's map.json)
    #[arg(long, requires_all = ["triggers", "visits"], conflicts_with = "campaign")]
    pub map: Option<PathBuf>,
    /// Trigger presses, one time \[s\] per line (trigger clock)
    #[arg(long, requires = "map")]
    pub triggers: Option<PathBuf>,
    /// Visited marker ids in order, one per press (e.g. 1,2,3,2,1)
    #[arg(long, requires = "map", value_delimiter = ',')]
    pub visits: Vec<u32>,
    /// Markers, presses, visits, clock and route of trial --trial of a campaign manifest
    #[arg(long, requires = "trial")]
    pub campaign: Option<PathBuf>,
    /// The trial id in --campaign
    #[arg(long, requires = "campaign")]
    pub trial: Option<String>,
    /// Trigger clock against the trajectory's: same, estimate-offset or estimate-drift
    /// (default: same; with --campaign, the trial's)
    #[arg(long, value_parser = parse_clock)]
    pub clock: Option<ClockMode>,
    /// Alignment. Dense truth: none, first-pose, se3, sim3, planar (default) or pyshoe.
    /// Markers: causal (default) or umeyama-2d
    #[arg(long)]
    pub align: Option<String>,
    /// Clock offset \[s\] of the truth against the estimate (t_truth = t_estimate + offset),
    /// or `estimate` (default 0: the same clock)
    #[arg(
        long,
        value_name = "S|estimate",
        default_value = "0",
        allow_hyphen_values = true
    )]
    pub time_offset: String,
    /// Search range \[s\] of --time-offset estimate, around 0 (or around the difference of
    /// the start times when the two time spans do not overlap)
    #[arg(long, value_name = "S", default_value_t = 5.0)]
    pub max_offset: f64,
    /// Segment length \[m\] of the relative error (drift per travelled distance)
    #[arg(long, value_name = "M", default_value_t = 10.0, value_parser = super::common::parse_positive)]
    pub rpe_delta: f64,
    /// Plot of the aligned tracks, top-down: FILE.svg or FILE.pdf
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// A dense score that covers less than half of the estimate's samples is an error
    /// (else a warning, in the JSON's "warnings" too)
    #[arg(long)]
    pub strict: bool,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub(crate) fn parse_format(s: &str) -> Result<TrajInFormat, String> {
    TrajInFormat::parse(s).ok_or_else(|| format!("'{s}': expected tum, csv, mat or bag"))
}

pub(crate) fn parse_frame(s: &str) -> Result<TrajFrame, String> {
    TrajFrame::parse(s).ok_or_else(|| format!("'{s}': expected z-up, z-down or pyshoe"))
}

fn parse_clock(s: &str) -> Result<ClockMode, String> {
    match s {
        "same" => Ok(ClockMode::Same),
        "estimate-offset" | "offset" => Ok(ClockMode::EstimateOffset),
        "estimate-drift" | "drift" => Ok(ClockMode::EstimateDrift),
        _ => Err(format!(
            "'{s}': expected same, estimate-offset or estimate-drift"
        )),
    }
}

fn source(path: &Path, r: &ExternalTrajectory) -> TrajectorySource {
    let t = &r.traj.t;
    TrajectorySource {
        path: path.display().to_string(),
        format: r.format.name().into(),
        frame: r.frame.name().into(),
        samples: r.traj.len(),
        time_source: r.time_source.clone(),
        span_s: [t[0], t[t.len() - 1]],
    }
}

fn read(
    path: &Path,
    format: Option<TrajInFormat>,
    frame: Option<TrajFrame>,
    rate_hz: Option<f64>,
) -> anyhow::Result<ExternalTrajectory> {
    let o = TrajReadOptions {
        format,
        frame,
        rate_hz,
    };
    Ok(read_trajectory(path, &o)?) // the error names the file
}

/// The library configuration of the flags, in one place.
fn dense_options(a: &Args) -> anyhow::Result<DenseOptions> {
    let alignment = match &a.align {
        None => DenseAlignment::default(),
        Some(s) => DenseAlignment::parse(s).with_context(|| {
            format!("--align {s}: expected none, first-pose, se3, sim3, planar or pyshoe")
        })?,
    };
    let time_offset = match a.time_offset.as_str() {
        "estimate" => {
            if !(a.max_offset.is_finite() && a.max_offset >= 0.0) {
                bail!(
                    "--max-offset {}: expected a finite number >= 0",
                    a.max_offset
                );
            }
            TimeOffset::Estimate {
                max_abs_s: a.max_offset,
            }
        }
        s => match s.parse::<f64>() {
            Ok(v) if v.is_finite() => TimeOffset::Given(v),
            _ => bail!("--time-offset {s}: expected seconds or `estimate`"),
        },
    };
    Ok(DenseOptions {
        alignment,
        time_offset,
        rpe_delta_m: a.rpe_delta,
    })
}

fn marker_alignment(a: &Args) -> anyhow::Result<FrameAlignment> {
    match &a.align {
        None => Ok(FrameAlignment::default()),
        Some(s) => FrameAlignment::parse(s).with_context(|| {
            format!("--align {s}: against markers, expected causal or umeyama-2d")
        }),
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let est = read(&a.estimate, a.format, a.frame, a.rate)?;
    let mut report = ScoreReport::new(source(&a.estimate, &est));
    let figure = match &a.truth {
        Some(tp) => score_against_truth(&a, tp, &est, &mut report)?,
        None => score_at_markers(&a, &est, &mut report)?,
    };
    if let Some(p) = &a.plot {
        write_plot(p, &figure)?;
        report.plot = Some(p.display().to_string());
    }
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    print_text(&report)
}

/// Scores `est` against the dense truth at `tp`; returns the plot.
fn score_against_truth(
    a: &Args,
    tp: &Path,
    est: &ExternalTrajectory,
    report: &mut ScoreReport,
) -> anyhow::Result<ScoreTrackFigure> {
    let opts = dense_options(a)?;
    let truth = read(tp, a.truth_format, a.truth_frame, a.truth_rate)?;
    let s = score_dense(
        &est.traj,
        est.has_attitude,
        &truth.traj,
        truth.has_attitude,
        &opts,
    )
    .with_context(|| format!("scoring {} against {}", a.estimate.display(), tp.display()))?;
    if let Some(w) = s.coverage_warning() {
        let w = format!("{} against {}: {w}", a.estimate.display(), tp.display());
        if a.strict {
            bail!("{w} (an error under --strict)");
        }
        crate::json_out::warn(w);
    }
    let fig = ScoreTrackFigure {
        title: file_name(&a.estimate),
        alignment: s.alignment.name().into(),
        truth: s.truth.clone(),
        estimate: s.estimate.clone(),
        markers: Vec::new(),
    };
    report.set_dense(source(tp, &truth), s);
    Ok(fig)
}

/// Scores `est` at the markers of the flags (map and triggers, or a campaign's trial);
/// returns the plot.
fn score_at_markers(
    a: &Args,
    est: &ExternalTrajectory,
    report: &mut ScoreReport,
) -> anyhow::Result<ScoreTrackFigure> {
    let alignment = marker_alignment(a)?;
    let m = marker_inputs(a)?;
    let s = score_markers(
        &est.traj,
        &m.presses,
        &m.visited,
        m.route.as_deref(),
        m.clock,
        alignment,
    )
    .with_context(|| format!("scoring {} at {}", a.estimate.display(), m.source.triggers))?;
    let tr = s.score.transform;
    report.set_markers(m.source, s, &est.traj, &m.visited, m.route.as_deref());
    let fig = ScoreTrackFigure {
        title: file_name(&a.estimate),
        alignment: alignment.label().into(),
        truth: Vec::new(),
        estimate: est.traj.states.iter().map(|st| tr.apply(&st.p)).collect(),
        markers: m.visited,
    };
    Ok(fig)
}

/// What marker scoring needs, from the flags or from a campaign's trial.
struct MarkerInputs {
    source: MarkerSource,
    presses: Vec<f64>,
    visited: Vec<(u32, nalgebra::Vector3<f64>)>,
    route: Option<Vec<[f64; 2]>>,
    clock: ClockMode,
}

/// The markers, trigger file, visits, route, clock and map name of trial `id` of the
/// campaign at `cp`.
/// Markers \[m\] by id, trigger file, visits, route, clock and the map's name.
type MarkerPlan = (
    std::collections::BTreeMap<u32, nalgebra::Vector3<f64>>,
    PathBuf,
    Vec<u32>,
    Option<Vec<[f64; 2]>>,
    ClockMode,
    String,
);

fn campaign_markers(cp: &Path, id: &str) -> anyhow::Result<MarkerPlan> {
    let c = footmark_benchmark::Campaign::load(cp)?; // names the file
    let t = c.trials.iter().find(|t| t.id == id).with_context(|| {
        let ids: Vec<&str> = c.trials.iter().map(|t| t.id.as_str()).collect();
        format!(
            "{}: no trial '{id}' (trials: {})",
            cp.display(),
            ids.join(", ")
        )
    })?;
    let trig = t
        .triggers
        .clone()
        .with_context(|| format!("{}: trial '{id}' has no trigger file", cp.display()))?;
    let map_name = format!("{} (trial {id})", cp.display());
    Ok((
        c.markers.clone(),
        trig,
        t.visits.clone(),
        c.route.clone(),
        t.clock,
        map_name,
    ))
}

fn marker_inputs(a: &Args) -> anyhow::Result<MarkerInputs> {
    let (markers, trig, visits, route, clock, map_name) = match (&a.campaign, &a.trial) {
        (Some(cp), Some(id)) => campaign_markers(cp, id)?,
        _ => {
            let (Some(map), Some(trig)) = (&a.map, &a.triggers) else {
                bail!("give --truth FILE, --map with --triggers and --visits, or --campaign with --trial");
            };
            let markers = footmark_benchmark::campaign::read_map_json(map)?; // names the file
            let name = map.display().to_string();
            (
                markers,
                trig.clone(),
                a.visits.clone(),
                None,
                ClockMode::Same,
                name,
            )
        }
    };
    let presses = read_triggers(&trig)?; // names the file
    let visited = visits
        .iter()
        .map(|id| {
            markers.get(id).map(|p| (*id, *p)).with_context(|| {
                let known: Vec<String> = markers.keys().map(|k| k.to_string()).collect();
                format!(
                    "visits: marker {id} is not in {map_name} (markers {})",
                    known.join(", ")
                )
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(MarkerInputs {
        source: MarkerSource {
            map: map_name,
            triggers: trig.display().to_string(),
            visits,
        },
        presses,
        visited,
        route,
        clock: a.clock.unwrap_or(clock),
    })
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}

/// Writes the figure as SVG or PDF (by extension), atomically.
fn write_plot(path: &Path, fig: &ScoreTrackFigure) -> anyhow::Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let f = fig.render().context("drawing the plot")?;
    let bytes = match ext.as_deref() {
        Some("svg") => f.svg.into_bytes(),
        Some("pdf") => footmark_reports::pdf::Renderer::new()
            .and_then(|r| r.svg_to_pdf(&f.name, &f.svg))
            .context("converting the plot to PDF")?,
        _ => bail!("--plot {}: expected a .svg or .pdf file", path.display()),
    };
    footmark_core::atomic::write_atomic(path, |w| w.write_all(&bytes)).name_file(path)
}

fn print_text(r: &ScoreReport) -> anyhow::Result<()> {
    outln!(
        "estimate: {} ({}, {} frame, {} samples)",
        r.estimate.path,
        r.estimate.format,
        r.estimate.frame,
        r.estimate.samples
    )?;
    if let (Some(t), Some(s)) = (&r.truth, &r.dense) {
        print_dense(t, s)?;
    }
    if let Some(m) = &r.marker_score {
        print_markers(m)?;
    }
    if let Some(p) = &r.plot {
        outln!("plot:     {p}")?;
    }
    Ok(())
}

/// The dense score against the truth `t`, as text.
fn print_dense(
    t: &TrajectorySource,
    s: &footmark_benchmark::dense::DenseScore,
) -> anyhow::Result<()> {
    outln!(
        "truth:    {} ({}, {} frame, {} samples)",
        t.path,
        t.format,
        t.frame,
        t.samples
    )?;
    outln!(
        "time:     offset {:.4} s ({}), {} samples associated, {} outside the truth, {} truth dropouts ({:.1} % of the estimate scored)",
        s.time.offset_s,
        if s.time.estimated { "estimated" } else { "given" },
        s.time.associated,
        s.time.outside,
        s.time.truth_dropouts,
        100.0 * s.time.coverage
    )?;
    outln!("align:    {}", s.alignment_label)?;
    outln!(
        "          yaw {:.3} deg, translation ({:.3}, {:.3}, {:.3}) m, scale {:.6}",
        s.transform.yaw_deg,
        s.transform.translation_m.x,
        s.transform.translation_m.y,
        s.transform.translation_m.z,
        s.transform.scale
    )?;
    outln!(
        "{:<10} {:>9} {:>9} {:>9} {:>9}",
        "APE [m]",
        "rmse",
        "mean",
        "median",
        "max"
    )?;
    for (name, e) in [("3D", &s.ape_3d), ("2D", &s.ape_2d)] {
        outln!(
            "{name:<10} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
            e.rmse_m,
            e.mean_m,
            e.median_m,
            e.max_m
        )?;
    }
    outln!(
        "ARMSE (pyshoe's definition) [m]: 2D {:.4}, 3D {:.4}",
        s.armse_2d_m,
        s.armse_3d_m
    )?;
    match &s.rpe {
        Some(r) => outln!(
            "drift per {} m: mean {:.4} m ({:.2} %), median {:.4} m, max {:.4} m, {} segments",
            r.delta_m,
            r.stats.mean_m,
            r.drift_pct,
            r.stats.median_m,
            r.stats.max_m,
            r.stats.n
        )?,
        None => outln!(
            "drift: the truth travels {:.2} m, less than one segment",
            s.truth_path_length_m
        )?,
    }
    outln!(
        "path length: truth {:.3} m, estimate {:.3} m",
        s.truth_path_length_m,
        s.estimate_path_length_m
    )?;
    Ok(())
}

/// The marker score, as text.
fn print_markers(m: &footmark_benchmark::single::MarkerScore) -> anyhow::Result<()> {
    let s = &m.score;
    outln!(
        "clock:    offset {:.3} s, drift {:.2e} ({:?})",
        m.clock.offset_s,
        m.clock.drift,
        m.clock_mode
    )?;
    outln!("align:    {}", s.alignment.label())?;
    outln!(
        "furthest-point error {:.3} m (marker {}), rmse {:.3} m, mean {:.3} m, max {:.3} m",
        s.furthest_point_error_m,
        s.furthest_marker,
        s.rmse_m,
        s.mean_error_m,
        s.max_error_m
    )?;
    outln!(
        "loop closure {:.3} m ({:.2} % of {:.1} m)",
        s.loop_closure_m,
        s.loop_closure_pct,
        s.path_length_m
    )?;
    Ok(())
}
