//! The paper's hallway (Wagstaff et al. 2017, Fig. 4): six floor markers M1..M6 along a
//! corridor with one 90-degree right turn, walked out and back.
//!
//! Positions \[m\] in the navigation frame of marker M1 (z-up, x along the corridor);
//! marker ids are `u32` (1-based, as the survey, the triggers and the campaign name them).

use nalgebra::Vector3;

/// A marker id (1-based; M1 = 1).
pub type MarkerId = u32;

/// The six floor markers M1..M6 \[m\], navigation frame of M1 (z-up).
pub const MARKERS: [Vector3<f64>; 6] = [
    Vector3::new(0.0, 0.0, 0.0),
    Vector3::new(15.0, 0.0, 0.0),
    Vector3::new(30.0, 0.0, 0.0),
    Vector3::new(45.0, 0.0, 0.0),
    Vector3::new(50.0, -10.0, 0.0),
    Vector3::new(50.0, -20.0, 0.0),
];

/// Marker yaw \[rad\] of M1..M6 (marker x axis: +x for M1..M4, -y for M5, M6).
pub const MARKER_YAW_RAD: [f64; 6] = [
    0.0,
    0.0,
    0.0,
    0.0,
    -std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
];

/// The corner \[m\] (the 90-degree right turn between M4 and M5).
pub const CORNER: Vector3<f64> = Vector3::new(50.0, 0.0, 0.0);

/// The visit sequence out and back (11 trigger presses), marker ids.
pub const VISITS: [MarkerId; 11] = [1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1];

/// Route length \[m\] out and back through the corner.
pub const ROUTE_LENGTH_M: f64 = 140.0;

/// The position \[m\] of marker `id` (1..=6), or `None` for another id.
pub fn marker(id: MarkerId) -> Option<Vector3<f64>> {
    let i = usize::try_from(id).ok()?.checked_sub(1)?;
    MARKERS.get(i).copied()
}

/// (id, position \[m\], yaw \[rad\]) of M1..M6.
pub fn markers() -> [(MarkerId, Vector3<f64>, f64); 6] {
    std::array::from_fn(|i| (i as MarkerId + 1, MARKERS[i], MARKER_YAW_RAD[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The route length is the sum of the legs of the visit sequence through the corner.
    #[test]
    fn route_length_is_the_walked_distance() {
        let mut len = 0.0;
        for w in VISITS.windows(2) {
            let (a, b) = (marker(w[0]).unwrap(), marker(w[1]).unwrap());
            let through_corner = matches!((w[0], w[1]), (4, 5) | (5, 4));
            len += if through_corner {
                (CORNER - a).norm() + (b - CORNER).norm()
            } else {
                (b - a).norm()
            };
        }
        assert!((len - ROUTE_LENGTH_M).abs() < 1e-12, "{len}");
    }

    #[test]
    fn markers_are_numbered_from_one() {
        assert_eq!(marker(0), None);
        assert_eq!(marker(7), None);
        assert_eq!(marker(5), Some(Vector3::new(50.0, -10.0, 0.0)));
        let m = markers();
        assert_eq!(m[4].0, 5);
        assert_eq!(m[5].2, -std::f64::consts::FRAC_PI_2);
    }
}
