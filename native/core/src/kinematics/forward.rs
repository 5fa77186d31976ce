//! Forward transformation: joint angles to tool pose.

use super::{normalize_degrees, Geometry, Joints, Pose};

/// The tool pose of the arm with the given joint angles.
///
/// When the arm leans back over the waist axis (the tool centre point lies
/// behind the arm plane's origin), pitch is still measured facing away from
/// the base axis, so the same physical tool direction has one pose whichever
/// way the arm reaches it; the roll then turns by 180°.
pub fn forward(geometry: &Geometry, joints: &Joints) -> Pose {
    // Reducing first keeps huge angles exact: 1e20° in radians has lost
    // every digit that says where on the circle it is.
    let angles = joints.0.map(normalize_degrees);
    let [waist, shoulder, elbow, pitch, _] = angles.map(f64::to_radians);
    let roll = angles[4];
    let forearm_angle = shoulder + elbow;
    let tool_angle = forearm_angle + pitch;
    let hand = geometry.hand_length();
    let reach = geometry.upper_arm * shoulder.cos() + geometry.forearm * forearm_angle.cos() + hand * tool_angle.cos();
    let height = geometry.shoulder_height
        + geometry.upper_arm * shoulder.sin()
        + geometry.forearm * forearm_angle.sin()
        + hand * tool_angle.sin();
    let (sin_waist, cos_waist) = waist.sin_cos();
    let plane_pitch = tool_angle.to_degrees();
    let (pose_pitch, pose_roll) = if reach >= 0.0 {
        (plane_pitch, roll)
    } else {
        (180.0 - plane_pitch, roll + 180.0)
    };
    Pose {
        x: reach * cos_waist,
        y: reach * sin_waist,
        z: height,
        pitch: normalize_degrees(pose_pitch),
        roll: normalize_degrees(pose_roll),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn stretched_horizontal_arm_reaches_full_length() {
        let geometry = Geometry::default();
        let pose = forward(&geometry, &Joints([0.0; 5]));
        assert!(close(pose.x, 250.0 + 160.0 + 72.0 + 107.0));
        assert!(close(pose.y, 0.0));
        assert!(close(pose.z, 300.0));
        assert!(close(pose.pitch, 0.0));
        assert!(close(pose.roll, 0.0));
    }

    #[test]
    fn waist_turns_the_arm_plane() {
        let geometry = Geometry::default();
        let pose = forward(&geometry, &Joints([90.0, 0.0, 0.0, 0.0, 0.0]));
        assert!(close(pose.x, 0.0));
        assert!(close(pose.y, 589.0));
    }

    #[test]
    fn pointing_down_gives_pitch_minus_ninety() {
        let geometry = Geometry::default();
        let pose = forward(&geometry, &Joints([0.0, 0.0, -90.0, 0.0, 30.0]));
        assert!(close(pose.x, 250.0));
        assert!(close(pose.z, 300.0 - 160.0 - 179.0));
        assert!(close(pose.pitch, -90.0));
        assert!(close(pose.roll, 30.0));
    }

    #[test]
    fn huge_angles_turn_as_their_remainder() {
        let geometry = Geometry::default();
        let huge = forward(&geometry, &Joints([0.0, 0.0, 0.0, 0.0, 1.0e20]));
        assert!(close(huge.roll, -80.0));
        let wound = forward(&geometry, &Joints([360.0e12 + 30.0, 0.0, -90.0, 0.0, 0.0]));
        let plain = forward(&geometry, &Joints([30.0, 0.0, -90.0, 0.0, 0.0]));
        assert!(close(wound.x, plain.x) && close(wound.y, plain.y));
    }
}
