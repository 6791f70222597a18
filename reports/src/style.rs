//! Shared look of every figure: size, fonts, and one colour per INS variant throughout.
//!
//! Figures are drawn at [`WIDTH`] x [`HEIGHT`] SVG user units (1 unit = 1 pt in the PDF)
//! with fonts large enough to stay legible when scaled to a two-column paper width
//! (about 3.5 in = 252 pt: a 16-unit label then prints at about 7 pt).

use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

/// Figure width [SVG user units = pt].
pub const WIDTH: u32 = 640;
/// Figure height [SVG user units = pt].
pub const HEIGHT: u32 = 440;
/// Font family written into the SVG; the PDF/PNG pipeline maps it to DejaVu Sans.
pub const FONT: &str = "sans-serif";
/// Title font size [SVG units].
pub const TITLE_SIZE: u32 = 22;
/// Axis-description font size [SVG units].
pub const LABEL_SIZE: u32 = 19;
/// Tick-label and legend font size [SVG units].
pub const TICK_SIZE: u32 = 16;
/// Line width of data series [SVG units].
pub const LINE_WIDTH: u32 = 2;

/// Colour of ground truth (motion capture, surveyed markers).
pub const TRUTH: RGBColor = RGBColor(0, 0, 0);
/// Colour of thresholds and other reference lines.
pub const REFERENCE: RGBColor = RGBColor(120, 120, 120);

/// The three INS variants of the paper's Table II: fixed walking threshold, fixed
/// running threshold, and the classifier-driven adaptive threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InsVariant {
    /// Fixed gamma_walk.
    Walk,
    /// Fixed gamma_run.
    Run,
    /// gamma chosen per sample from the filtered motion class.
    Adaptive,
}

impl InsVariant {
    /// All variants in table order.
    pub const ALL: [InsVariant; 3] = [InsVariant::Walk, InsVariant::Run, InsVariant::Adaptive];

    /// Legend label, e.g. `INS, fixed γ_walk`.
    pub fn label(self) -> &'static str {
        match self {
            InsVariant::Walk => "INS, fixed γ_walk",
            InsVariant::Run => "INS, fixed γ_run",
            InsVariant::Adaptive => "INS, adaptive γ",
        }
    }

    /// Short name used in file names and table headers (`walk`, `run`, `adaptive`).
    pub fn name(self) -> &'static str {
        match self {
            InsVariant::Walk => "walk",
            InsVariant::Run => "run",
            InsVariant::Adaptive => "adaptive",
        }
    }

    /// The variant's colour, the same in every figure (Okabe-Ito, colour-blind safe).
    pub fn colour(self) -> RGBColor {
        match self {
            InsVariant::Walk => RGBColor(0, 114, 178),
            InsVariant::Run => RGBColor(213, 94, 0),
            InsVariant::Adaptive => RGBColor(0, 158, 115),
        }
    }
}

/// Motion of a threshold sweep: the project's one [`Motion`];
/// sweeps are of walking or running ([`SWEPT`], as in the paper's Table I), spelled `walk`
/// and `run` in the report's inputs ([`Motion::short_name`]).
pub use footmark_core::motion::Motion;

/// The motions a threshold sweep may have.
pub const SWEPT: [Motion; 2] = [Motion::Walking, Motion::Running];

/// Colour of measured, non-INS data such as the motion-capture foot speed.
pub const MEASURED: RGBColor = RGBColor(86, 180, 233);
/// Colour of highlighted samples and uncertainty ellipses.
pub const HIGHLIGHT: RGBColor = RGBColor(204, 121, 167);

/// A palette for series that are not INS variants (subjects, classifier outputs,
/// evaluation runs). It holds none of the [`InsVariant`] colours, so those stay unique.
pub fn palette(i: usize) -> RGBColor {
    const P: [RGBColor; 6] = [
        RGBColor(230, 159, 0),
        RGBColor(204, 121, 167),
        RGBColor(86, 180, 233),
        RGBColor(120, 120, 0),
        RGBColor(140, 86, 75),
        RGBColor(148, 103, 189),
    ];
    P[i % P.len()]
}
