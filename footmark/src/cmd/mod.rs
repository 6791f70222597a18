//! One module per subcommand. Shared helpers for argument types and JSON output.

pub mod common;
pub mod info;
