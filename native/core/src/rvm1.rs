//! The figures of the Mitsubishi RV-M1, in one place.
//!
//! Every layer reads the arm from here: the closed-form kinematics
//! ([`Model::SHIPPED`]'s geometry is [`Geometry::RV_M1`]), the simulated
//! controller (nest, grip time, top linear speed, speed levels) and, through
//! the foreign predicate `rvm1_model_native/1`, the Prolog library (the
//! default geometry, the timing model, the robot classes). The shipped URDF
//! (`data/rv_m1.urdf`) describes the same arm for the simulated cell; the
//! tests below check that it agrees with these figures.

use crate::kinematics::Geometry;

/// Top speed of each joint at speed level 9 (degrees per second), in the
/// order waist, shoulder, elbow, pitch, roll.
pub const JOINT_SPEEDS: [f64; 5] = [120.0, 72.0, 109.0, 100.0, 163.0];

/// Joint angles after `NT` and `OG`: upper arm up, forearm level, hand
/// pointing down, which keeps the arm clear of its neighbours.
pub const NEST_JOINTS: [f64; 5] = [0.0, 90.0, -90.0, -90.0, 0.0];

/// Seconds the gripper takes to open or close.
pub const GRIP_TIME: f64 = 0.3;

/// The wrist flange's top speed on a straight line at speed level 9 (mm/s).
pub const TOP_LINEAR_SPEED: f64 = 1000.0;

/// The lowest and highest speed level of `SP`.
pub const SPEED_LEVELS: (u8, u8) = (0, 9);

/// Speed level after power-on.
pub const DEFAULT_SPEED: u8 = 4;

/// The fraction of the top speeds at a speed level: level `l` runs at
/// `(l + 1) / 10`; levels above the highest run as the highest.
pub fn speed_factor(level: u8) -> f64 {
    let (_, highest) = SPEED_LEVELS;
    (f64::from(level.min(highest)) + 1.0) / (f64::from(highest) + 1.0)
}

/// The figures that differ from arm to arm: an arm read from a URDF has its
/// own; the controller's figures above are the same for every arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub geometry: Geometry,
    /// Top speed of each joint at speed level 9 (degrees per second).
    pub joint_speeds: [f64; 5],
}

impl Model {
    /// The RV-M1 as shipped.
    pub const SHIPPED: Model = Model {
        geometry: Geometry::RV_M1,
        joint_speeds: JOINT_SPEEDS,
    };
}

impl Default for Model {
    fn default() -> Self {
        Model::SHIPPED
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::arm_model::ArmModel;
    use crate::kinematics::{forward, Joints};

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn shipped_urdf_describes_the_shipped_model() {
        let urdf = ArmModel::rv_m1().expect("the shipped URDF is valid");
        // Exactly: the cell reads its arms with these figures, and the
        // Prolog library compares the two models with ==.
        assert_eq!(urdf.model(), Model::SHIPPED);
    }

    #[test]
    fn default_geometry_is_the_shipped_one() {
        assert_eq!(Geometry::default(), Model::SHIPPED.geometry);
        assert_eq!(Model::default(), Model::SHIPPED);
    }

    #[test]
    fn nest_lies_inside_the_joint_ranges_with_the_tool_down() {
        let geometry = Model::SHIPPED.geometry;
        assert!(geometry.within_limits(&NEST_JOINTS));
        let pose = forward(&geometry, &Joints(NEST_JOINTS));
        assert!(close(pose.x, 160.0) && close(pose.y, 0.0) && close(pose.z, 371.0));
        assert!(close(pose.pitch, -90.0));
    }

    #[test]
    fn speed_levels_scale_from_a_tenth_to_all() {
        let (lowest, highest) = SPEED_LEVELS;
        assert!(close(speed_factor(lowest), 0.1));
        assert!(close(speed_factor(highest), 1.0));
        assert!(close(speed_factor(u8::MAX), 1.0));
        assert!((lowest..=highest).contains(&DEFAULT_SPEED));
    }
}
