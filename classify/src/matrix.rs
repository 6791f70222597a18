//! `FeatureMatrix`: feature vectors of windows, one row per window (row-major).

use serde::{Deserialize, Serialize};

/// Rows of equal length `dim` stored contiguously (row-major). Units: those of the
/// features that fill it (see [`super::FeatureKind`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FeatureMatrix {
    dim: usize,
    data: Vec<f64>,
}

impl FeatureMatrix {
    /// An empty matrix whose rows will have `dim` values.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            data: Vec::new(),
        }
    }

    /// Builds a matrix from row-major data; `None` when `data.len()` is not a multiple of
    /// `dim` (or `dim` is 0 with data).
    pub fn from_data(dim: usize, data: Vec<f64>) -> Option<Self> {
        if (dim == 0 && !data.is_empty()) || (dim > 0 && !data.len().is_multiple_of(dim)) {
            None
        } else {
            Some(Self { dim, data })
        }
    }

    /// Appends a row; returns false (and appends nothing) when its length is not `dim`.
    pub fn push(&mut self, row: &[f64]) -> bool {
        if row.len() != self.dim {
            return false;
        }
        self.data.extend_from_slice(row);
        true
    }

    /// Appends all rows of `other` (same `dim`); false (nothing appended) otherwise.
    pub fn append(&mut self, other: &FeatureMatrix) -> bool {
        if other.dim != self.dim {
            return false;
        }
        self.data.extend_from_slice(&other.data);
        true
    }

    /// Number of values per row.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.data.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Row `r` (panics when `r >= rows()`, an internal indexing contract).
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.dim..(r + 1) * self.dim]
    }

    /// Mutable row `r`.
    pub fn row_mut(&mut self, r: usize) -> &mut [f64] {
        &mut self.data[r * self.dim..(r + 1) * self.dim]
    }

    /// The selected rows, in the given order.
    pub fn select(&self, rows: &[usize]) -> Self {
        let mut m = Self::new(self.dim);
        m.data.reserve(rows.len() * self.dim);
        for &r in rows {
            m.data.extend_from_slice(self.row(r));
        }
        m
    }

    /// All values, row-major.
    pub fn data(&self) -> &[f64] {
        &self.data
    }
}
