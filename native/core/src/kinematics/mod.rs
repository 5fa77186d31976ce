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
mod forward;
mod geometry;

pub use backward::{backward, backward_batch, Solutions, PARALLEL_BATCH_THRESHOLD};
pub use forward::forward;
pub use geometry::{Geometry, GeometryError, JointRange, JOINT_NAMES};

/// Joint angles in degrees: waist, shoulder, elbow, wrist pitch, wrist roll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joints(pub [f64; 5]);

/// Tool pose: position in mm, pitch and roll in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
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
pub fn normalize_degrees(angle: f64) -> f64 {
    if angle > -180.0 && angle <= 180.0 {
        return angle; // nearly every angle already is: spare the division
    }
    let wrapped = angle - 360.0 * ((angle + 180.0) / 360.0).floor();
    if wrapped <= -180.0 {
        wrapped + 360.0
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::normalize_degrees;

    #[test]
    fn normalize_maps_into_half_open_range() {
        assert_eq!(normalize_degrees(180.0), 180.0);
        assert_eq!(normalize_degrees(-180.0), 180.0);
        assert_eq!(normalize_degrees(190.0), -170.0);
        assert_eq!(normalize_degrees(-190.0), 170.0);
        assert_eq!(normalize_degrees(720.0 + 45.0), 45.0);
        assert_eq!(normalize_degrees(0.0), 0.0);
    }
}
