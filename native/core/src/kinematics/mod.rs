//! Kinematics of the Mitsubishi Movemaster EX RV-M1.
//!
//! The arm has five revolute axes: waist (about the vertical base axis),
//! shoulder, elbow and wrist pitch (three parallel horizontal axes in the
//! vertical arm plane) and wrist roll (about the tool axis). Angles are in
//! degrees, lengths in millimetres, as in the Movemaster command language.
//!
//! A pose is the tool centre point `(x, y, z)` in base coordinates plus the
//! tool's pitch (its elevation above the horizontal, measured facing away from
//! the base axis) and roll. This is the pose `MP` takes and `WH` reports.

mod backward;
mod batch;
mod forward;
mod geometry;

pub use backward::{backward, largest_turn, nearest_solution, preferred_solution, Solutions};
pub use batch::{backward_batch, backward_batch_streamed, PARALLEL_BATCH_THRESHOLD};
pub use forward::forward;
pub use geometry::{Geometry, GeometryError, JointRange, JOINT_NAMES, MAX_LENGTH};

/// Joint angles in degrees: waist, shoulder, elbow, wrist pitch, wrist roll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joints(pub [f64; 5]);

/// Tool pose: position in mm, pitch and roll in degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub pitch: f64,
    pub roll: f64,
}

impl Pose {
    pub fn new(x: f64, y: f64, z: f64, pitch: f64, roll: f64) -> Self {
        Pose { x, y, z, pitch, roll }
    }
}

/// Maps an angle in degrees into (-180, 180].
///
/// The reduction is exact for every finite angle: the floating-point
/// remainder rounds nothing, and the one shift by 360 that may follow is
/// exact too (both operands lie within a factor of two of each other). So
/// 10^20 degrees is exactly -80 degrees, as it is in integer arithmetic.
pub fn normalize_degrees(angle: f64) -> f64 {
    if angle > -180.0 && angle <= 180.0 {
        return angle; // nearly every angle already is: spare the division
    }
    // Short of -360 and up to 540 one shift gives what the remainder below
    // does, bit for bit (angle and 360 lie within a factor of two), and the
    // sum of two reduced angles, a turned waist say, always lies there.
    // (At -360 the remainder keeps the sign of its zero: -0.)
    if angle > 180.0 && angle <= 540.0 {
        return angle - 360.0;
    }
    if angle > -360.0 && angle <= -180.0 {
        return angle + 360.0;
    }
    reduce_by_remainder(angle)
}

/// [`normalize_degrees`] for any angle, through the remainder of a division.
fn reduce_by_remainder(angle: f64) -> f64 {
    let wrapped = angle % 360.0;
    if wrapped > 180.0 {
        wrapped - 360.0
    } else if wrapped <= -180.0 {
        wrapped + 360.0
    } else {
        wrapped
    }
}

/// The index of the first value that is NaN or infinite, if any: such a
/// value describes no angle or position, and would make every result NaN.
pub fn first_non_finite(values: &[f64]) -> Option<usize> {
    values.iter().position(|value| !value.is_finite())
}

#[cfg(test)]
mod tests {
    use super::{normalize_degrees, reduce_by_remainder};

    #[test]
    fn normalize_maps_into_half_open_range() {
        assert_eq!(normalize_degrees(180.0), 180.0);
        assert_eq!(normalize_degrees(-180.0), 180.0);
        assert_eq!(normalize_degrees(190.0), -170.0);
        assert_eq!(normalize_degrees(-190.0), 170.0);
        assert_eq!(normalize_degrees(720.0 + 45.0), 45.0);
        assert_eq!(normalize_degrees(0.0), 0.0);
    }

    #[test]
    fn one_shift_agrees_with_the_remainder() {
        let edges = [180.0, 360.0, 540.0, -180.0, -360.0, -540.0];
        let nearby = edges
            .iter()
            .flat_map(|&edge: &f64| [edge.next_down(), edge, edge.next_up()]);
        let spread = (0..=200_000).map(|step| -600.0 + 1200.0 * f64::from(step) / 200_000.0 + 1e-7);
        for angle in nearby.chain(spread) {
            assert_eq!(
                normalize_degrees(angle).to_bits(),
                reduce_by_remainder(angle).to_bits(),
                "{angle}"
            );
        }
    }

    #[test]
    fn normalize_reduces_huge_angles_exactly() {
        // 10^20 = 2^20 * 5^20 is a float exactly; 10^20 mod 360 = 280.
        assert_eq!(normalize_degrees(1.0e20), -80.0);
        assert_eq!(normalize_degrees(-1.0e20), 80.0);
        // 10^17 mod 360 = 280 as well (10^n mod 45 = 10, mod 8 = 0).
        assert_eq!(normalize_degrees(1.0e17), -80.0);
        assert_eq!(normalize_degrees(f64::MAX), normalize_degrees(f64::MAX % 360.0));
        assert_eq!(normalize_degrees(540.0), 180.0);
        assert_eq!(normalize_degrees(-540.0), 180.0);
    }

    #[test]
    fn non_finite_values_are_found() {
        assert_eq!(super::first_non_finite(&[0.0, 1.0e308]), None);
        assert_eq!(super::first_non_finite(&[0.0, f64::NAN]), Some(1));
        assert_eq!(super::first_non_finite(&[f64::NEG_INFINITY]), Some(0));
    }
}
