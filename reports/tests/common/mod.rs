//! Synthetic inputs with known closed forms, shared by the report tests.
#![allow(dead_code)]

use footmark_core::table2::{Table2, Table2Block, Table2Metric, Table2Row};
use footmark_reports::classification::ClassificationFigure;
use footmark_reports::confusion::ConfusionFigure;
use footmark_reports::fscore::ThresholdSweep;
use footmark_reports::hallway::{HallwayFigure, MapMarker, TrackVariant, VariantTrack};
use footmark_reports::mocap::MocapFigure;
use footmark_reports::report::ReportInput;
use footmark_reports::speed::SpeedFigure;
use footmark_reports::survey_map::{SurveyMapFigure, SurveyMarker};
use footmark_reports::tables::{ViconEvalRow, ViconEvalSet};
use footmark_reports::{InsVariant, Motion};
use nalgebra::{Matrix2, Vector3};

/// An L-shaped out-and-back hallway: 50 m along x, then 20 m along -y.
pub fn hallway_path(n: usize, scale: f64) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|k| {
            let s = 140.0 * k as f64 / (n - 1) as f64;
            let s = if s > 70.0 { 140.0 - s } else { s } * scale;
            if s <= 50.0 {
                Vector3::new(s, 0.0, 0.0)
            } else {
                Vector3::new(50.0, -(s - 50.0), 0.0)
            }
        })
        .collect()
}

pub fn markers() -> Vec<MapMarker> {
    footmark_core::hallway::MARKERS
        .iter()
        .enumerate()
        .map(|(i, p)| MapMarker {
            id: i as u32,
            p_nav: *p,
        })
        .collect()
}

/// A sweep whose F_beta peaks exactly at `g_star` (a grid point): a Gaussian in log gamma.
pub fn sweep(subject: &str, motion: Motion, g_star: f64) -> ThresholdSweep {
    let gamma: Vec<f64> = (-20..=20)
        .map(|k| g_star * 10f64.powf(k as f64 / 10.0))
        .collect();
    let f: Vec<f64> = gamma
        .iter()
        .map(|g| 0.95 * (-(g / g_star).log10().powi(2)).exp())
        .collect();
    let recall: Vec<f64> = gamma.iter().map(|g| 1.0 - (-g / g_star).exp()).collect();
    let precision: Vec<f64> = gamma.iter().map(|g| (-(g / g_star) / 4.0).exp()).collect();
    ThresholdSweep {
        subject: subject.into(),
        motion,
        beta2: 0.16,
        gamma,
        precision,
        recall,
        f_beta: f,
    }
}

pub fn survey() -> SurveyMapFigure {
    SurveyMapFigure {
        campaign: "synthetic hallway".into(),
        markers: markers()
            .into_iter()
            .map(|m| SurveyMarker {
                id: m.id,
                p_nav: m.p_nav,
                cov_xy: Matrix2::new(1e-4 * (1.0 + m.id as f64), 0.0, 0.0, 4e-4),
            })
            .collect(),
        backward: markers()
            .iter()
            .map(|m| m.p_nav + Vector3::new(0.05, 0.02, 0.0))
            .collect(),
        loop_closure_error_m: 0.31,
        path_length_m: 130.6,
    }
}

pub fn input() -> ReportInput {
    let truth: Vec<Vector3<f64>> = (0..600)
        .map(|k| {
            let a = k as f64 * 0.02;
            Vector3::new(1.2 * a.cos(), 1.2 * a.sin(), 0.0)
        })
        .collect();
    let estimate: Vec<Vector3<f64>> = truth.iter().map(|p| p * 1.05).collect();
    let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.005).collect();
    let speed: Vec<f64> = t
        .iter()
        .map(|t| 1.5 * (std::f64::consts::PI * t).sin().powi(2))
        .collect();
    let tw: Vec<f64> = (0..120).map(|k| k as f64).collect();
    let truth_c: Vec<usize> = tw.iter().map(|t| usize::from(*t >= 60.0)).collect();
    let unf: Vec<usize> = truth_c
        .iter()
        .enumerate()
        .map(|(i, c)| if i % 7 == 3 { 1 - c } else { *c })
        .collect();
    ReportInput {
        title: "footmark synthetic report".into(),
        version: "0.1.0".into(),
        inputs: vec!["synthetic test input".into()],
        seeds: [("simulation".to_string(), 7u64)].into_iter().collect(),
        notes: vec![],
        table1: vec![],
        vicon_eval: vicon_sets(),
        campaigns: Vec::new(),
        hallway: Some(HallwayFigure {
            trial: "subject 1, run/walk".into(),
            markers: markers(),
            tracks: InsVariant::ALL
                .iter()
                .enumerate()
                .map(|(i, v)| VariantTrack {
                    variant: TrackVariant::Paper(*v),
                    positions: hallway_path(500, 1.0 - 0.02 * i as f64),
                })
                .collect(),
        }),
        mocap: Some(MocapFigure {
            trial: "2017-11-22-11-22-03".into(),
            truth,
            estimate,
            variant: InsVariant::Walk,
        }),
        speed: Some(SpeedFigure {
            trial: "subject 5, walk".into(),
            t,
            speed_mps: speed,
            speed_threshold_mps: 0.1,
        }),
        sweeps: vec![
            sweep("1", Motion::Walking, 0.9e5),
            sweep("1", Motion::Running, 5.96e5),
            sweep("2", Motion::Walking, 1.2e5),
            sweep("2", Motion::Running, 6.55e5),
        ],
        confusion: Some(ConfusionFigure {
            classes: vec!["walk".into(), "run".into(), "stairs".into()],
            counts: vec![vec![90, 10, 0], vec![5, 95, 0], vec![0, 20, 80]],
        }),
        classification: Some(ClassificationFigure {
            trial: "subject 1, run/walk".into(),
            classes: vec!["walk".into(), "run".into()],
            t: tw,
            filtered: truth_c.clone(),
            unfiltered: unf,
            truth: truth_c,
        }),
        survey: Some(survey()),
        table2: vec![table2()],
    }
}

/// Two evaluation runs of five trials; pyshoe's ARMSE is known for every trial, and in
/// the second run the third trial is missing.
pub fn vicon_sets() -> Vec<ViconEvalSet> {
    let row = |i: usize, scale: f64| ViconEvalRow {
        name: format!("trial-{i}"),
        armse_2d: scale * (0.05 + 0.01 * i as f64),
        armse_3d: scale * (0.06 + 0.01 * i as f64),
        rmse_2d: scale * 0.07,
        rmse_3d: scale * 0.08,
        pyshoe_armse_2d: Some(0.2 - 0.03 * i as f64),
        motion: None,
    };
    vec![
        ViconEvalSet {
            label: "stored zv_shoe_opt".into(),
            trials: (0..5).map(|i| row(i, 1.0)).collect(),
            threshold_source: None,
            oracle: false,
        },
        ViconEvalSet {
            label: "shoe, γ fscore".into(),
            trials: (0..5).filter(|i| *i != 2).map(|i| row(i, 3.0)).collect(),
            threshold_source: None,
            oracle: false,
        },
    ]
}

/// Table II of two subjects (the paper's numbers for walking; running for subject 1 only;
/// no run/walk trial) with the paper's three variants.
pub fn table2() -> Table2 {
    let row = |s: &str, acc: f64, e: [f64; 3]| Table2Row {
        subject: s.into(),
        trials: 3,
        svm_accuracy: Some(acc),
        errors_m: e.iter().map(|x| Some(*x)).collect(),
    };
    Table2 {
        alignment: "causal (first marker, first-segment heading)".into(),
        metric: Table2Metric::FurthestPoint,
        variants: vec![
            "gamma_walk".into(),
            "gamma_run".into(),
            "gamma_adapt".into(),
        ],
        walking: Table2Block::from_rows(
            vec![
                row("1", 99.01, [2.17, 3.68, 2.24]),
                row("2", 97.93, [1.33, 2.32, 1.26]),
            ],
            3,
        ),
        running: Table2Block::from_rows(vec![row("1", 95.56, [18.37, 3.93, 3.541_234_567])], 3),
        run_walk: Table2Block::from_rows(Vec::new(), 3),
    }
}

/// The text of a PDF as a reader extracts it (pdf-extract, a dev-dependency): the check
/// that the fonts were mapped, since svg2pdf drops unmapped text without an error.
pub fn pdf_text(name: &str, pdf: &[u8]) -> String {
    pdf_extract::extract_text_from_mem(pdf)
        .unwrap_or_else(|e| panic!("{name}: PDF text extraction failed: {e}"))
}
