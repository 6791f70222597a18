//! footmark-reports: the paper's figures (SVG, PDF, PNG) and tables (Markdown, CSV,
//! LaTeX), assembled into one report PDF and an `index.html`.
//!
//! Every figure is a value holding the plain data it draws (serde-serialisable, so a
//! results directory of JSON files can be re-rendered) with one call, `render()`, that
//! returns a [`Figure`] (SVG text plus its title, axis labels and caption). Positions are
//! in metres in the navigation frame (z up; figures show the x-y plane from above),
//! times in seconds, speeds in m/s. [`pdf`] converts SVG to PDF and PNG with the DejaVu
//! fonts mapped (so text survives as real, extractable text), and [`report`] writes the
//! whole report directory.

#![warn(missing_docs)]

pub mod armse;
pub mod campaign;
pub mod classification;
pub mod confusion;
pub mod error;
pub mod figure;
pub mod fscore;
pub mod hallway;
pub mod input_file;
pub mod mocap;
pub mod pdf;
pub mod precision_recall;
pub mod real_findings;
pub mod report;
pub mod score_track;
pub mod speed;
pub mod style;
pub mod survey_map;
pub mod tables;

pub use error::ReportError;
pub use figure::Figure;
pub use style::{InsVariant, Motion};
