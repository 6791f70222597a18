//! The one format tag of the project's files: every result file and every `--json` object
//! carries `format` (a name such as `footmark-vicon-eval`) and `version`, and its type
//! says both through [`Format`].

/// A file format of the project: the `format` and `version` fields its JSON carries.
pub trait Format {
    /// The value of the `format` field.
    const FORMAT: &'static str;
    /// The value of the `version` field this library writes (and the newest it reads).
    const VERSION: u32;
}
