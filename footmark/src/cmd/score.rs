//! `footmark score`: one trajectory against ground truth, without a manifest: a dense
//! truth (TUM, CSV, pyshoe .mat `gt`) or a marker map with trigger presses.

use super::common::{print_json, NameFile};
use anyhow::{bail, Context};
use footmark_benchmark::dense::{score_dense, DenseAlignment, DenseOptions, TimeOffset};
use footmark_benchmark::score_inputs::MarkerInputs;
use footmark_benchmark::single::{score_markers, ScoreReport, TrajectorySource};
use footmark_benchmark::triggers::ClockMode;
use footmark_benchmark::FrameAlignment;
use footmark_io::{
    read_trajectory_topic, ExternalTrajectory, TrajFrame, TrajInFormat, TrajReadOptions,
};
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
    /// The trajectory topic of an estimate bag (PoseStamped, Odometry or Path; default:
    /// the bag's only one)
    #[arg(long, value_name = "NAME")]
    pub topic: Option<String>,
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
    /// The trajectory topic of a truth bag (default: the bag's only one)
    #[arg(long, value_name = "NAME", requires = "truth")]
    pub truth_topic: Option<String>,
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
    #[arg(long, value_parser = AlignArg::parse)]
    pub align: Option<AlignArg>,
    /// Clock offset \[s\] of the truth against the estimate (t_truth = t_estimate + offset),
    /// or `estimate` (default 0: the same clock)
    #[arg(
        long,
        value_name = "S|estimate",
        default_value = "0",
        allow_hyphen_values = true,
        value_parser = parse_offset
    )]
    pub time_offset: OffsetArg,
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

/// `--align`: the alignment against a dense truth, against markers, or both (`umeyama`
/// names one of each).
#[derive(Debug, Clone, PartialEq)]
pub struct AlignArg {
    text: String,
    dense: Option<DenseAlignment>,
    markers: Option<FrameAlignment>,
}

impl AlignArg {
    fn parse(s: &str) -> Result<Self, String> {
        let a = Self {
            text: s.to_string(),
            dense: DenseAlignment::parse(s),
            markers: FrameAlignment::parse(s),
        };
        if a.dense.is_none() && a.markers.is_none() {
            return Err(format!(
                "'{s}': expected none, first-pose, se3, sim3, planar or pyshoe (dense truth), causal or umeyama-2d (markers)"
            ));
        }
        Ok(a)
    }
}

/// `--time-offset`: seconds, or `estimate`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OffsetArg {
    /// t_truth = t_estimate + this \[s\].
    Given(f64),
    /// Estimated within --max-offset.
    Estimate,
}

fn parse_offset(s: &str) -> Result<OffsetArg, String> {
    match s {
        "estimate" => Ok(OffsetArg::Estimate),
        _ => match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(OffsetArg::Given(v)),
            _ => Err(format!("'{s}': expected seconds or `estimate`")),
        },
    }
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

fn read(
    path: &Path,
    format: Option<TrajInFormat>,
    frame: Option<TrajFrame>,
    rate_hz: Option<f64>,
    topic: Option<&str>,
) -> anyhow::Result<ExternalTrajectory> {
    let o = TrajReadOptions {
        format,
        frame,
        rate_hz,
    };
    Ok(read_trajectory_topic(path, &o, topic)?) // the error names the file
}

/// The library configuration of the flags, in one place.
fn dense_options(a: &Args) -> anyhow::Result<DenseOptions> {
    let alignment = match &a.align {
        None => DenseAlignment::default(),
        Some(AlignArg { dense: Some(d), .. }) => *d,
        Some(x) => bail!(
            "--align {}: against a dense truth, expected none, first-pose, se3, sim3, planar or pyshoe",
            x.text
        ),
    };
    let time_offset = match a.time_offset {
        OffsetArg::Estimate => {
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
        OffsetArg::Given(v) => TimeOffset::Given(v),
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
        Some(AlignArg {
            markers: Some(m), ..
        }) => Ok(*m),
        Some(x) => bail!(
            "--align {}: against markers, expected causal or umeyama-2d",
            x.text
        ),
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let est = read(&a.estimate, a.format, a.frame, a.rate, a.topic.as_deref())?;
    let mut report = ScoreReport::new(TrajectorySource::of(&a.estimate, &est));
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
    let truth = read(
        tp,
        a.truth_format,
        a.truth_frame,
        a.truth_rate,
        a.truth_topic.as_deref(),
    )?;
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
    report.set_dense(TrajectorySource::of(tp, &truth), s);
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

/// The markers of the flags: a campaign's trial, or a map with triggers and visits.
fn marker_inputs(a: &Args) -> anyhow::Result<MarkerInputs> {
    let mut m = match (&a.campaign, &a.trial, &a.map, &a.triggers) {
        (Some(cp), Some(id), _, _) => MarkerInputs::from_campaign(cp, id)?,
        (_, _, Some(map), Some(trig)) => MarkerInputs::from_map(map, trig, &a.visits)?,
        _ => bail!(
            "give --truth FILE, --map with --triggers and --visits, or --campaign with --trial"
        ),
    };
    m.clock = a.clock.unwrap_or(m.clock);
    Ok(m)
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
    outln!("{}", r.text())
}
