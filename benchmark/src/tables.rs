//! The paper's Table II: SVM accuracy and the error of each of the campaign's variants
//! (one column per variant, in manifest order, labelled by the variant's name), per
//! subject for walking, running and run/walk, with means; written as JSON, CSV, Markdown
//! and LaTeX. The type is the project's one Table II, [`footmark_core::table2`], which
//! the report reads as well.

pub use footmark_core::table2::{Table2, Table2Block, Table2Metric, Table2Row};
