//! The five surveyed points of a marker.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which of a marker's five surveyed points an observation is.
///
/// The marker frame has its origin at the tag's bottom-left corner, x along the bottom
/// edge and y along the left edge (z = x cross y, up out of the floor).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// The origin corner (where the x and y edges meet).
    Origin,
    /// First point along the x edge (nearer the origin).
    X1,
    /// Second point along the x edge.
    X2,
    /// First point along the y edge (nearer the origin).
    Y1,
    /// Second point along the y edge.
    Y2,
}

impl Role {
    /// All roles, in the order of their GSI code (0..=4).
    pub const ALL: [Role; 5] = [Role::Origin, Role::X1, Role::X2, Role::Y1, Role::Y2];

    /// The name used in files: `origin`, `x1`, `x2`, `y1`, `y2`.
    pub fn name(self) -> &'static str {
        match self {
            Role::Origin => "origin",
            Role::X1 => "x1",
            Role::X2 => "x2",
            Role::Y1 => "y1",
            Role::Y2 => "y2",
        }
    }

    /// The digit that encodes the role in a GSI point id (0 origin, 1 x1, 2 x2, 3 y1, 4 y2).
    pub fn code(self) -> u32 {
        match self {
            Role::Origin => 0,
            Role::X1 => 1,
            Role::X2 => 2,
            Role::Y1 => 3,
            Role::Y2 => 4,
        }
    }

    /// The role of a GSI role digit, if it is one.
    pub fn from_code(code: u32) -> Option<Role> {
        Role::ALL.get(code as usize).copied()
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Role {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "origin" | "o" | "0" => Ok(Role::Origin),
            "x1" => Ok(Role::X1),
            "x2" => Ok(Role::X2),
            "y1" => Ok(Role::Y1),
            "y2" => Ok(Role::Y2),
            other => Err(format!(
                "unknown role '{other}' (expected origin, x1, x2, y1 or y2)"
            )),
        }
    }
}
