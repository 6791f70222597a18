//! Errors of the report crate.

use std::path::PathBuf;

/// Everything that can go wrong while drawing figures, converting them or writing the
/// report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The data handed to a figure or table cannot be drawn (names the figure and field).
    #[error("{figure}: {message}")]
    InvalidData {
        /// Figure or table name.
        figure: String,
        /// What is wrong with which field.
        message: String,
    },
    /// plotters failed while drawing.
    #[error("{figure}: drawing failed: {message}")]
    Draw {
        /// Figure name.
        figure: String,
        /// The backend's message.
        message: String,
    },
    /// No font could be loaded, so PDF or PNG text would silently vanish.
    #[error("no fonts found in {}: install fonts-dejavu-core", dir.display())]
    NoFonts {
        /// The directory that was searched.
        dir: PathBuf,
    },
    /// usvg could not parse an SVG we produced.
    #[error("{name}: SVG parse error: {message}")]
    Svg {
        /// Figure or page name.
        name: String,
        /// The parser's message.
        message: String,
    },
    /// svg2pdf failed.
    #[error("{name}: PDF conversion failed: {message}")]
    Pdf {
        /// Figure or page name.
        name: String,
        /// The converter's message.
        message: String,
    },
    /// PNG rendering failed.
    #[error("{name}: PNG rendering failed: {message}")]
    Png {
        /// Figure name.
        name: String,
        /// The renderer's message.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A result file is of another format or format version (names the field).
    #[error("{}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// Which field is wrong, and how.
        message: String,
    },
    /// A JSON file could not be parsed (or written); the parser's error, with line and
    /// column, is the source.
    #[error("{}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
}

impl ReportError {
    /// Shorthand for [`ReportError::InvalidData`].
    pub fn invalid(figure: &str, message: impl Into<String>) -> Self {
        ReportError::InvalidData {
            figure: figure.to_string(),
            message: message.into(),
        }
    }
}
