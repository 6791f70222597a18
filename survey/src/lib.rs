//! footmark-survey: ground-truth maps of floor markers from total-station observations
//! (Wagstaff et al. 2017, section IV-C-1).
//!
//! Flow: observations per station ([`obs`]) -> Umeyama fit of each marker's nominal
//! points ([`layout`], `footmark_core::geometry::Umeyama`) -> marker-to-marker transforms chained into the
//! frame of marker 1, forward and backward, with the loop closure ([`chain`]) ->
//! optional pose-graph relaxation with a global-optimality certificate ([`relax`]) ->
//! [`map::MarkerMap`] (JSON/CSV), with Monte Carlo uncertainty ([`uncertainty`]).
//! [`pipeline::Surveyor`] runs it all; [`sim`] simulates the paper's hallway campaign.
//!
//! Frames: every station has its own frame (instrument at its origin, z up, metres);
//! every marker has a frame with origin at the tag's bottom-left corner, x and y along
//! its edges, z up; the navigation frame is the frame of the origin marker.

#![warn(missing_docs)]

pub mod chain;
pub mod error;
pub mod formats;
pub mod gsi;
pub mod instrument;
pub mod landxml;
pub mod layout;
pub mod map;
pub mod obs;
pub mod pipeline;
pub mod point_report;
pub mod points;
pub mod records;
pub mod relax;
pub mod role;
pub mod sim;
pub mod summary;
pub mod survey_text;
pub mod uncertainty;

pub use error::{Result, SurveyError};
pub use map::{Marker, MarkerMap};
pub use role::Role;
