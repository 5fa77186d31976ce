//! Link lengths, tool length and joint ranges of an RV-M1.

use std::fmt;

/// Joint names in the order of [`super::Joints`].
pub const JOINT_NAMES: [&str; 5] = ["waist", "shoulder", "elbow", "pitch", "roll"];

/// No length of an arm may be longer (mm): a kilometre is no robot arm,
/// and longer links would turn reachable poses into rounding noise.
pub const MAX_LENGTH: f64 = 1.0e6;

/// The closed interval of angles (degrees) a joint may take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointRange {
    pub lower: f64,
    pub upper: f64,
}

impl JointRange {
    pub const fn new(lower: f64, upper: f64) -> Self {
        JointRange { lower, upper }
    }

    /// True if `angle` lies in the range, allowing for rounding noise so that a
    /// pose computed from a joint exactly at its limit is still reachable.
    pub fn contains(&self, angle: f64) -> bool {
        const SLACK: f64 = 1e-9;
        angle >= self.lower - SLACK && angle <= self.upper + SLACK
    }
}

/// Geometry of one arm.
///
/// The shoulder axis is `shoulder_height` above the base plate on the waist
/// axis; the upper arm joins shoulder and elbow, the forearm elbow and wrist
/// pitch axis; the tool centre point lies `wrist_to_flange + tool_length`
/// beyond the wrist pitch axis along the tool axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub shoulder_height: f64,
    pub upper_arm: f64,
    pub forearm: f64,
    pub wrist_to_flange: f64,
    pub tool_length: f64,
    pub limits: [JointRange; 5],
}

impl Geometry {
    /// The RV-M1 as Mitsubishi publishes it: upper arm 250 mm, forearm 160 mm;
    /// waist 300° (±150°), shoulder 130° (−30°..+100° from the horizontal),
    /// elbow 110° (−110°..0° relative to the upper arm), wrist pitch ±90°,
    /// wrist roll ±180°. The shoulder height (300 mm), wrist-to-flange
    /// distance (72 mm) and standard hand length (107 mm) are the commonly
    /// quoted approximate figures; measure your arm and override them.
    ///
    /// This is the one copy of these figures: the foreign library and the
    /// Prolog library read it (see [`crate::rvm1`]).
    pub const RV_M1: Geometry = Geometry {
        shoulder_height: 300.0,
        upper_arm: 250.0,
        forearm: 160.0,
        wrist_to_flange: 72.0,
        tool_length: 107.0,
        limits: [
            JointRange::new(-150.0, 150.0),
            JointRange::new(-30.0, 100.0),
            JointRange::new(-110.0, 0.0),
            JointRange::new(-90.0, 90.0),
            JointRange::new(-180.0, 180.0),
        ],
    };
}

impl Default for Geometry {
    /// [`Geometry::RV_M1`].
    fn default() -> Self {
        Geometry::RV_M1
    }
}

/// Why a geometry was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryError {
    /// A length that must be positive (or, for the tool, not negative) is
    /// not, or it exceeds [`MAX_LENGTH`].
    BadLength { name: &'static str, value: f64 },
    /// A joint range whose lower bound exceeds its upper bound or that is not
    /// inside −360°..360°.
    BadRange {
        joint: &'static str,
        lower: f64,
        upper: f64,
    },
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::BadLength { name, value } => {
                write!(f, "{name} must be a length in mm up to {MAX_LENGTH}, got {value:?}")
            }
            GeometryError::BadRange { joint, lower, upper } => write!(
                f,
                "joint range of {joint} must satisfy -360 <= lower <= upper <= 360, got {lower}..{upper}"
            ),
        }
    }
}

impl std::error::Error for GeometryError {}

impl Geometry {
    /// Checks that the figures describe a buildable arm.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let positive = [
            ("shoulder_height", self.shoulder_height),
            ("upper_arm", self.upper_arm),
            ("forearm", self.forearm),
        ];
        for (name, value) in positive {
            if !(value > 0.0 && value <= MAX_LENGTH) {
                return Err(GeometryError::BadLength { name, value });
            }
        }
        let non_negative = [
            ("wrist_to_flange", self.wrist_to_flange),
            ("tool_length", self.tool_length),
        ];
        for (name, value) in non_negative {
            if !(value >= 0.0 && value <= MAX_LENGTH) {
                return Err(GeometryError::BadLength { name, value });
            }
        }
        for (range, joint) in self.limits.iter().zip(JOINT_NAMES) {
            let ok = range.lower.is_finite()
                && range.upper.is_finite()
                && -360.0 <= range.lower
                && range.lower <= range.upper
                && range.upper <= 360.0;
            if !ok {
                return Err(GeometryError::BadRange {
                    joint,
                    lower: range.lower,
                    upper: range.upper,
                });
            }
        }
        Ok(())
    }

    /// Distance from the wrist pitch axis to the tool centre point.
    pub fn hand_length(&self) -> f64 {
        self.wrist_to_flange + self.tool_length
    }

    /// True if every joint angle lies inside its range.
    pub fn within_limits(&self, joints: &[f64; 5]) -> bool {
        self.limits
            .iter()
            .zip(joints)
            .all(|(range, angle)| range.contains(*angle))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_geometry_is_valid() {
        assert_eq!(Geometry::default().validate(), Ok(()));
    }

    #[test]
    fn negative_length_is_refused() {
        let geometry = Geometry {
            forearm: -1.0,
            ..Geometry::default()
        };
        assert_eq!(
            geometry.validate(),
            Err(GeometryError::BadLength {
                name: "forearm",
                value: -1.0
            })
        );
    }

    #[test]
    fn kilometre_links_are_refused() {
        let geometry = Geometry {
            upper_arm: 2.0e6,
            ..Geometry::default()
        };
        assert!(matches!(
            geometry.validate(),
            Err(GeometryError::BadLength { name: "upper_arm", .. })
        ));
    }

    #[test]
    fn inverted_range_is_refused() {
        let mut geometry = Geometry::default();
        geometry.limits[2] = JointRange::new(10.0, -10.0);
        assert!(matches!(
            geometry.validate(),
            Err(GeometryError::BadRange { joint: "elbow", .. })
        ));
    }

    #[test]
    fn nan_tool_length_is_refused() {
        let geometry = Geometry {
            tool_length: f64::NAN,
            ..Geometry::default()
        };
        assert!(geometry.validate().is_err());
    }

    #[test]
    fn limits_allow_rounding_noise_only() {
        let range = JointRange::new(-90.0, 90.0);
        assert!(range.contains(90.0 + 1e-12));
        assert!(!range.contains(90.001));
    }
}
