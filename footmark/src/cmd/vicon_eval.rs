//! `footmark vicon-eval`: the INS on every pyshoe-vicon trial of a folder, scored the way
//! pyshoe scores it (heading alignment, ARMSE) and with the usual RMSE. The pipeline is
//! `footmark_study::vicon::evaluate`; this file turns the flags into its configuration.

use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use super::ins::EkfArgs;
use anyhow::bail;
use footmark_ins::detect::Detector;
use footmark_ins::spec::{AdaptiveSpec, InsSpec, ThresholdSpec};
use footmark_ins::tune::ClassGammaRule;
use footmark_study::vicon::{evaluate, GammaArg, Tuning, ViconEvalConfig};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --detector shoe --gamma stored --ekf pyshoe --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma fscore --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma auto --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --gamma 1e8 --json\n  footmark vicon-eval ../shared/data/pyshoe-vicon --adaptive model.json --gamma-walk 2e7 --gamma-run 2e8 --json"
)]
pub struct Args {
    /// Folder of pyshoe-vicon .mat trials
    pub dir: PathBuf,
    /// Use each trial's stored flags: `stored` = zv_shoe_opt, or a field name (zv_ared_opt, ...)
    #[arg(long, conflicts_with = "gamma", value_parser = parse_stored_flags)]
    pub zv: Option<ThresholdSpec>,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Threshold choice when recomputing the detector: a number (one gamma for every
    /// trial), auto (chosen from each recording, no truth: footmark ins's default), stored
    /// (G_<detector>_opt, an oracle), fscore (each trial's F-beta optimum vs its Vicon
    /// truth), fscore-global (one pooled gamma) or fscore-loo (tuned on the other trials);
    /// motions from DIR/labels.csv, else walking
    #[arg(long, value_parser = GammaArg::parse, conflicts_with = "adaptive")]
    pub gamma: Option<GammaArg>,
    /// Adaptive threshold: a motion classifier (`footmark train`) picks gamma per sample
    /// (with --gamma-walk and --gamma-run, as `footmark ins --adaptive`); or `loo`: a
    /// walk/run classifier trained on DIR/labels.csv's trials and each class's gamma from
    /// that class's labelled trials (--class-gamma), leaving the scored trial out
    #[arg(long, value_name = "MODEL|loo", conflicts_with = "zv", value_parser = parse_adaptive)]
    pub adaptive: Option<AdaptiveArg>,
    /// The learned zero-velocity detector (`footmark train-zv`): MODEL, or the shipped
    /// model when none is given or `shipped` (trained on these trials: in-sample here; `train-zv`
    /// reports the days held out)
    #[arg(long, value_name = "MODEL", num_args = 0..=1, default_missing_value = "shipped",
          conflicts_with_all = ["zv", "gamma", "adaptive"])]
    pub learned: Option<PathBuf>,
    /// With --adaptive loo: each class's gamma from its labelled trials, fscore (mean of
    /// their F-beta optima, the paper's Table I) or error-optimal (least mean 2D ARMSE)
    #[arg(long, value_enum, default_value = "fscore")]
    pub class_gamma: ClassGammaArg,
    #[command(flatten)]
    pub class_gammas: super::common::ClassGammas,
    #[command(flatten)]
    pub ekf: EkfArgs,
    #[command(flatten)]
    pub plausibility: super::common::Strict,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// `--class-gamma`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ClassGammaArg {
    /// Mean of the class's F-beta optima (paper Table I)
    Fscore,
    /// The gamma of least mean 2D ARMSE over the class's trials
    ErrorOptimal,
}

impl From<ClassGammaArg> for ClassGammaRule {
    fn from(a: ClassGammaArg) -> Self {
        match a {
            ClassGammaArg::Fscore => ClassGammaRule::Fscore,
            ClassGammaArg::ErrorOptimal => ClassGammaRule::ErrorOptimal,
        }
    }
}

/// `--adaptive`: a classifier model file, or `loo` (trained on the folder's other trials).
#[derive(Debug, Clone, PartialEq)]
pub enum AdaptiveArg {
    /// Leave-one-out over DIR/labels.csv.
    Loo,
    /// A `footmark train` model.
    Model(PathBuf),
}

fn parse_adaptive(s: &str) -> Result<AdaptiveArg, String> {
    Ok(match s {
        "loo" => AdaptiveArg::Loo,
        "" => return Err("expected a model file or loo".into()),
        _ => AdaptiveArg::Model(PathBuf::from(s)),
    })
}

/// `--zv`: `stored` (zv_shoe_opt) or a stored field name (zv_ared_opt, ...).
fn parse_stored_flags(s: &str) -> Result<ThresholdSpec, String> {
    match s {
        "stored" => Ok(ThresholdSpec::StoredFlags("zv_shoe_opt".into())),
        _ if s.starts_with("zv_") => Ok(ThresholdSpec::StoredFlags(s.to_string())),
        _ => Err(format!(
            "'{s}': expected stored or a stored field name (zv_shoe_opt, zv_ared_opt, ...)"
        )),
    }
}

/// The flags as the library configuration, in one place: the INS specification (pyshoe's
/// block SHOE with the detector flags over it, the threshold, the EKF flags over footmark's
/// preset) and the tuning, if any.
pub fn config(a: &Args) -> anyhow::Result<ViconEvalConfig> {
    let (threshold, tuning) = match (
        &a.adaptive,
        a.class_gammas.gamma_walk,
        a.class_gammas.gamma_run,
    ) {
        (Some(AdaptiveArg::Loo), None, None) => (
            ThresholdSpec::default(),
            Some(Tuning::Loo(a.class_gamma.into())),
        ),
        (Some(AdaptiveArg::Loo), _, _) => {
            bail!("--adaptive loo takes its gammas from the labelled trials: drop --gamma-walk and --gamma-run")
        }
        (Some(AdaptiveArg::Model(m)), Some(gw), Some(gr)) => (
            ThresholdSpec::Adaptive(AdaptiveSpec {
                model: Some(m.clone()),
                gamma_walk: Some(gw),
                gamma_run: Some(gr),
            }),
            None,
        ),
        (Some(_), _, _) => bail!("--adaptive MODEL needs --gamma-walk and --gamma-run"),
        _ => match (&a.zv, &a.gamma) {
            _ if a.learned.is_some() => (
                ThresholdSpec::Learned(super::ins::learned_spec(
                    a.learned
                        .as_deref()
                        .unwrap_or_else(|| std::path::Path::new("")),
                )),
                None,
            ),
            (Some(z), _) => (z.clone(), None),
            (None, Some(GammaArg::Spec(t))) => (t.clone(), None),
            (None, Some(GammaArg::Tuned(m))) => {
                (ThresholdSpec::default(), Some(Tuning::Fscore(*m)))
            }
            (None, None) => {
                bail!("give --zv stored, --gamma CHOICE, --adaptive MODEL or --learned [MODEL]")
            }
        },
    };
    let spec = InsSpec {
        detector: a.det.build(Detector::pyshoe(), usize::MAX)?,
        threshold,
        ekf: a.ekf.spec(Default::default()),
        smoother: a.ekf.smoother(footmark_ins::ekf::Smoother::None),
    };
    spec.ekf_config()
        .map_err(anyhow::Error::from)
        .map_err(|e| e.context("EKF options"))?;
    Ok(ViconEvalConfig {
        dir: a.dir.clone(),
        spec,
        tuning,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let config = config(&a)?;
    let inputs = ImuInput {
        plausibility: a.plausibility,
        ..ImuInput::default()
    };
    let r = evaluate(&config, &inputs)?;
    if a.json {
        print_json(&serde_json::to_value(&r)?)
    } else {
        outln!("{}", r.table_text())
    }
}
