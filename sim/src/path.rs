//! Paths: polylines on the floor with a motion type per leg, markers and pauses.

use super::{MotionType, SimError};
use footmark_core::hallway::{self, MarkerId};
use nalgebra::Vector3;
use serde::Serialize;

/// One leg of a [`PathPlan`]: a straight line from the previous waypoint to `to`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Leg {
    /// End point \[m\], navigation frame (z-up), on the floor (or a ladder rung).
    pub to: Vector3<f64>,
    /// Motion performed along this leg.
    pub motion: MotionType,
    /// Foot yaw \[rad\] (x forward, counter-clockwise about +z) held along the leg, for
    /// motions that do not face the way they go (ladder climbing: facing the ladder);
    /// `None`: the leg's horizontal direction.
    pub facing_yaw_rad: Option<f64>,
}

/// What happens at a waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Waypoint {
    /// Marker number (1-based) whose trigger is pressed when the foot is on this waypoint.
    pub marker: Option<MarkerId>,
    /// Time \[s\] standing still on this waypoint (at least one mid-stance otherwise).
    pub pause_s: f64,
}

/// A walking route: a start point and legs, each with its motion; waypoints (the start
/// and every leg end) may carry a marker and a pause. Marker waypoints, motion changes,
/// pauses and turns sharper than 45 degrees get a footprint exactly on the waypoint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathPlan {
    /// Start point \[m\], navigation frame.
    pub start: Vector3<f64>,
    /// Legs in order.
    pub legs: Vec<Leg>,
    /// One per point: `waypoints[0]` is the start, `waypoints[i + 1]` the end of `legs[i]`.
    pub waypoints: Vec<Waypoint>,
}

impl PathPlan {
    /// A route starting at `start` \[m\] with no legs yet.
    pub fn new(start: Vector3<f64>) -> Self {
        Self {
            start,
            legs: Vec::new(),
            waypoints: vec![Waypoint::default()],
        }
    }

    /// Adds a straight leg to `to` \[m\] performed with `motion`.
    pub fn to(mut self, to: Vector3<f64>, motion: MotionType) -> Self {
        self.legs.push(Leg {
            to,
            motion,
            facing_yaw_rad: None,
        });
        self.waypoints.push(Waypoint::default());
        self
    }

    /// Adds a leg to `to` \[m\] with the foot held at yaw `facing_yaw_rad` \[rad\].
    pub fn to_facing(mut self, to: Vector3<f64>, motion: MotionType, facing_yaw_rad: f64) -> Self {
        self.legs.push(Leg {
            to,
            motion,
            facing_yaw_rad: Some(facing_yaw_rad),
        });
        self.waypoints.push(Waypoint::default());
        self
    }

    /// Marks the last waypoint with marker number `id` (a trigger press there).
    pub fn marker(mut self, id: MarkerId) -> Self {
        if let Some(w) = self.waypoints.last_mut() {
            w.marker = Some(id);
        }
        self
    }

    /// Makes the subject stand still for `seconds` \[s\] on the last waypoint.
    pub fn pause(mut self, seconds: f64) -> Self {
        if let Some(w) = self.waypoints.last_mut() {
            w.pause_s = seconds;
        }
        self
    }

    /// Point `i` \[m\]: 0 is the start, `i` the end of leg `i - 1`.
    pub fn point(&self, i: usize) -> Vector3<f64> {
        if i == 0 {
            self.start
        } else {
            self.legs[i - 1].to
        }
    }

    /// Length \[m\] of the route along its legs.
    pub fn length_m(&self) -> f64 {
        (0..self.legs.len())
            .map(|i| (self.point(i + 1) - self.point(i)).norm())
            .sum()
    }

    /// Marker numbers in visiting order.
    pub fn marker_visits(&self) -> Vec<MarkerId> {
        self.waypoints.iter().filter_map(|w| w.marker).collect()
    }

    /// Checks finiteness and non-degenerate legs.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.legs.is_empty() {
            return Err(SimError::EmptyPlan);
        }
        if self.waypoints.len() != self.legs.len() + 1 {
            return Err(SimError::Plan(format!(
                "{} waypoints for {} legs (expected legs + 1)",
                self.waypoints.len(),
                self.legs.len()
            )));
        }
        for i in 0..=self.legs.len() {
            let p = self.point(i);
            if !p.iter().all(|c| c.is_finite()) {
                return Err(SimError::Plan(format!("point {i} is not finite: {p:?}")));
            }
            let w = &self.waypoints[i];
            if !(w.pause_s.is_finite() && w.pause_s >= 0.0) {
                return Err(SimError::Plan(format!(
                    "waypoint {i}: pause {} s is not a non-negative number",
                    w.pause_s
                )));
            }
            if i > 0 && (p - self.point(i - 1)).norm() < 1e-6 {
                return Err(SimError::Plan(format!("leg {} has zero length", i - 1)));
            }
        }
        Ok(())
    }

    /// The paper's hallway (see [`footmark_core::hallway`]): out along +x to the corner, right to
    /// M6, back the same way; `motions[k]` is the motion between the k-th and (k+1)-th
    /// marker visit (10 segments), `pause_s` standing at M1 at both ends and at M6.
    pub fn hallway(motions: &[MotionType; 10], end_pause_s: f64, turn_pause_s: f64) -> Self {
        let m = hallway::MARKERS;
        let visits = hallway::VISITS;
        let corner = hallway::CORNER;
        let mut plan = PathPlan::new(m[0]).marker(1).pause(end_pause_s);
        for k in 0..visits.len() - 1 {
            let (a, b) = (visits[k], visits[k + 1]);
            let motion = motions[k];
            // M4 <-> M5 passes the corner.
            if (a == 4 && b == 5) || (a == 5 && b == 4) {
                plan = plan.to(corner, motion);
            }
            plan = plan.to(m[b as usize - 1], motion).marker(b);
            if b == 6 {
                plan = plan.pause(turn_pause_s);
            }
        }
        plan.pause(end_pause_s)
    }

    /// A circle of `radius_m` \[m\] about `center`, counter-clockwise, `laps` times,
    /// approximated by 72 chords per lap, starting and ending at the east point with
    /// `pause_s` \[s\] standing there.
    pub fn circle(
        center: Vector3<f64>,
        radius_m: f64,
        laps: usize,
        motion: MotionType,
        pause_s: f64,
    ) -> Self {
        const N: usize = 72;
        let at = |k: usize| {
            let a = std::f64::consts::TAU * (k % N) as f64 / N as f64;
            center + Vector3::new(radius_m * a.cos(), radius_m * a.sin(), 0.0)
        };
        let mut plan = PathPlan::new(at(0)).pause(pause_s);
        for k in 1..=laps * N {
            plan = plan.to(at(k), motion);
        }
        plan.pause(pause_s)
    }

    /// Climbing a step ladder at `base` \[m\] facing +x: up `height_m` \[m\] (0.3 m forward over
    /// the climb) and down again, `times` times, pausing `pause_s` \[s\] at the start and end.
    pub fn ladder(base: Vector3<f64>, height_m: f64, times: usize, pause_s: f64) -> Self {
        let top = base + Vector3::new(0.3, 0.0, height_m);
        let mut plan = PathPlan::new(base).pause(pause_s);
        for _ in 0..times {
            plan = plan
                .to_facing(top, MotionType::LadderClimbing, 0.0)
                .pause(0.5)
                .to_facing(base, MotionType::LadderClimbing, 0.0)
                .pause(0.5);
        }
        plan.pause(pause_s)
    }
}
