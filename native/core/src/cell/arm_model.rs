//! The arm model read from a URDF file: a serial chain of five revolute
//! joints (waist, shoulder, elbow, pitch, roll) with the links' collision
//! shapes, the joints' limits and top speeds, and the tool centre point.
//!
//! The model is in the cell's units (mm, degrees); the URDF is in metres and
//! radians. Its joint origins also give the lengths of the closed-form
//! transformation, so the controller's targets and the collision bodies can
//! never disagree.

use crate::kinematics::{Geometry, JointRange, JOINT_NAMES};
use rapier3d::glamx::{EulerRot, Quat, Vec3};
use rapier3d::math::Pose;
use std::fmt;

/// The shipped RV-M1 model.
pub const RV_M1_URDF: &str = include_str!("../../data/rv_m1.urdf");

/// A collision shape in its link's frame, lengths in mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinkShape {
    Cuboid {
        half_extents: [f32; 3],
    },
    /// Axis along the shape's local z, as in URDF.
    Capsule {
        half_length: f32,
        radius: f32,
    },
    Cylinder {
        half_length: f32,
        radius: f32,
    },
    Sphere {
        radius: f32,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct LinkModel {
    pub name: String,
    pub shapes: Vec<(Pose, LinkShape)>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointModel {
    /// The joint frame relative to its parent link at angle 0 (mm).
    pub origin: Pose,
    pub axis: Vec3,
    pub range: JointRange,
    /// Top speed in degrees per second.
    pub speed: f64,
}

/// Link 0 is the base; joint `i` moves link `i + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmModel {
    pub links: Vec<LinkModel>,
    pub joints: [JointModel; 5],
    /// The tool centre point in the last link's frame (mm).
    pub tool: Pose,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ModelError(pub String);

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "arm model: {}", self.0)
    }
}

impl std::error::Error for ModelError {}

const METRE: f64 = 1000.0;

/// The largest URDF text accepted (bytes); an arm model is a few kilobytes.
pub const MAX_URDF_BYTES: usize = 1 << 20;

/// The deepest element nesting accepted: a URDF nests four levels
/// (robot, link, collision, geometry). The XML reader recurses once per
/// level, so an unbounded depth would overflow the stack.
pub const MAX_URDF_DEPTH: usize = 32;

/// No figure of the model may be larger (metres): a robot arm of ten
/// metres is no RV-M1, and the physics runs in single precision.
pub const MAX_URDF_LENGTH: f64 = 10.0;

/// Joint top speeds must lie in this range (degrees per second): a slower
/// joint would make a motion last for ever, a faster one is no arm.
pub const JOINT_SPEED_RANGE: (f64, f64) = (0.1, 10_000.0);

/// Checks size and element depth of an XML text before it is parsed, so
/// that the recursive reader never sees an input that exhausts the stack.
/// Comments, processing instructions, declarations and quoted attribute
/// values are skipped; the count errs on the deep side for malformed text.
fn check_xml_shape(text: &str) -> Result<(), ModelError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(ModelError(format!(
            "URDF of {} bytes is larger than {MAX_URDF_BYTES}",
            text.len()
        )));
    }
    let bytes = text.as_bytes();
    let skip_to = |from: usize, end: &str| text[from..].find(end).map_or(bytes.len(), |at| from + at + end.len());
    let (mut depth, mut at) = (0usize, 0usize);
    while let Some(offset) = text[at..].find('<') {
        let start = at + offset;
        let rest = &text[start..];
        if rest.starts_with("<!--") {
            at = skip_to(start, "-->");
        } else if rest.starts_with("<![CDATA[") {
            at = skip_to(start, "]]>");
        } else if rest.starts_with("<?") {
            at = skip_to(start, "?>");
        } else if rest.starts_with("<!") {
            at = skip_to(start, ">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            at = skip_to(start, ">");
        } else {
            let (end, self_closing) = tag_end(bytes, start + 1);
            if !self_closing {
                depth += 1;
                if depth > MAX_URDF_DEPTH {
                    return Err(ModelError(format!("URDF elements nest deeper than {MAX_URDF_DEPTH}")));
                }
            }
            at = end;
        }
    }
    Ok(())
}

/// The index after the `>` that ends the tag opened before `from`, and
/// whether it is `/>`; quoted attribute values may hold `>`.
fn tag_end(bytes: &[u8], from: usize) -> (usize, bool) {
    let mut quote = None;
    for (index, &byte) in bytes.iter().enumerate().skip(from) {
        match (quote, byte) {
            (None, b'"' | b'\'') => quote = Some(byte),
            (Some(open), _) if byte == open => quote = None,
            (None, b'>') => return (index + 1, index > from && bytes[index - 1] == b'/'),
            _ => {}
        }
    }
    (bytes.len(), false)
}

/// Checks that every figure is finite and at most `limit` in magnitude.
fn check_figures(what: &str, values: &[f64], limit: f64) -> Result<(), ModelError> {
    match values.iter().find(|v| !(v.abs() <= limit)) {
        Some(value) => Err(ModelError(format!(
            "{what}: {value:?} is not a finite figure of magnitude up to {limit}"
        ))),
        None => Ok(()),
    }
}

fn check_origin(what: &str, origin: &urdf_rs::Pose) -> Result<(), ModelError> {
    check_figures(&format!("{what} origin xyz"), &origin.xyz.0, MAX_URDF_LENGTH)?;
    check_figures(&format!("{what} origin rpy"), &origin.rpy.0, 4.0 * std::f64::consts::PI)
}

/// Radians (or radians per second) of a URDF in degrees, rounded to a
/// nanodegree: the URDF's decimal radians of 150° are 150.00000000000003°,
/// and the shipped model must read as the figures of [`crate::rvm1`].
fn degrees(radians: f64) -> f64 {
    let degrees = radians.to_degrees();
    let rounded = (degrees * 1e9).round() / 1e9;
    if rounded.is_finite() {
        rounded
    } else {
        degrees
    }
}

fn pose_from_urdf(origin: &urdf_rs::Pose) -> Pose {
    let [x, y, z] = origin.xyz.0.map(|v| (v * METRE) as f32);
    let [roll, pitch, yaw] = origin.rpy.0.map(|v| v as f32);
    Pose::from_parts(Vec3::new(x, y, z), Quat::from_euler(EulerRot::ZYX, yaw, pitch, roll))
}

fn shape_from_urdf(geometry: &urdf_rs::Geometry) -> Result<LinkShape, ModelError> {
    let sizes: Vec<f64> = match geometry {
        urdf_rs::Geometry::Box { size } => size.0.to_vec(),
        urdf_rs::Geometry::Capsule { radius, length } | urdf_rs::Geometry::Cylinder { radius, length } => {
            vec![*radius, *length]
        }
        urdf_rs::Geometry::Sphere { radius } => vec![*radius],
        urdf_rs::Geometry::Mesh { .. } => vec![],
    };
    if let Some(size) = sizes.iter().find(|v| !(**v > 0.0 && **v <= MAX_URDF_LENGTH)) {
        return Err(ModelError(format!(
            "collision shape size {size:?} is not a positive length up to {MAX_URDF_LENGTH} m"
        )));
    }
    let mm = |v: f64| (v * METRE) as f32;
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => LinkShape::Cuboid {
            half_extents: size.0.map(|v| mm(v) / 2.0),
        },
        urdf_rs::Geometry::Capsule { radius, length } => LinkShape::Capsule {
            half_length: mm(*length) / 2.0,
            radius: mm(*radius),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => LinkShape::Cylinder {
            half_length: mm(*length) / 2.0,
            radius: mm(*radius),
        },
        urdf_rs::Geometry::Sphere { radius } => LinkShape::Sphere { radius: mm(*radius) },
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(ModelError(format!(
                "mesh {filename:?}: only boxes, capsules, cylinders and spheres are supported"
            )))
        }
    })
}

impl ArmModel {
    /// The shipped RV-M1.
    pub fn rv_m1() -> Result<ArmModel, ModelError> {
        ArmModel::from_urdf_text(RV_M1_URDF)
    }

    pub fn from_urdf_file(path: &std::path::Path) -> Result<ArmModel, ModelError> {
        let failed = |e: std::io::Error| ModelError(format!("{}: {e}", path.display()));
        let size = std::fs::metadata(path).map_err(failed)?.len();
        if size > MAX_URDF_BYTES as u64 {
            return Err(ModelError(format!(
                "{}: {size} bytes is larger than {MAX_URDF_BYTES}",
                path.display()
            )));
        }
        let text = std::fs::read_to_string(path).map_err(failed)?;
        ArmModel::from_urdf_text(&text)
    }

    pub fn from_urdf_text(text: &str) -> Result<ArmModel, ModelError> {
        check_xml_shape(text)?;
        let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError(e.to_string()))?;
        ArmModel::from_robot(&robot)
    }

    /// Follows the chain of the joints named in [`JOINT_NAMES`], each the
    /// child of the one before, and an optional fixed joint to the tool point.
    fn from_robot(robot: &urdf_rs::Robot) -> Result<ArmModel, ModelError> {
        let link = |name: &str| -> Result<LinkModel, ModelError> {
            let urdf_link = robot
                .links
                .iter()
                .find(|l| l.name == name)
                .ok_or_else(|| ModelError(format!("no link {name:?}")))?;
            let shapes = urdf_link
                .collision
                .iter()
                .map(|c| {
                    check_origin(&format!("link {name:?} collision"), &c.origin)?;
                    Ok((pose_from_urdf(&c.origin), shape_from_urdf(&c.geometry)?))
                })
                .collect::<Result<Vec<_>, ModelError>>()?;
            Ok(LinkModel {
                name: name.to_string(),
                shapes,
            })
        };
        let mut joints = Vec::with_capacity(5);
        let mut links = Vec::with_capacity(6);
        let mut parent: Option<String> = None;
        for name in JOINT_NAMES {
            let joint = robot
                .joints
                .iter()
                .find(|j| j.name == name)
                .ok_or_else(|| ModelError(format!("no joint {name:?}")))?;
            if joint.joint_type != urdf_rs::JointType::Revolute {
                return Err(ModelError(format!("joint {name:?} must be revolute")));
            }
            match &parent {
                None => links.push(link(&joint.parent.link)?),
                Some(previous) if *previous == joint.parent.link => {}
                Some(previous) => {
                    return Err(ModelError(format!("joint {name:?} must follow link {previous:?}")));
                }
            }
            check_origin(&format!("joint {name:?}"), &joint.origin)?;
            check_figures(&format!("joint {name:?} axis"), &joint.axis.xyz.0, 1.0e3)?;
            let axis = Vec3::from_array(joint.axis.xyz.0.map(|v| v as f32));
            if axis.length() < 1e-6 {
                return Err(ModelError(format!("joint {name:?} has no axis")));
            }
            let (lower, upper) = (degrees(joint.limit.lower), degrees(joint.limit.upper));
            if !(-360.0 <= lower && lower <= upper && upper <= 360.0) {
                return Err(ModelError(format!(
                    "joint {name:?} needs limits -2pi <= lower <= upper <= 2pi"
                )));
            }
            let speed = degrees(joint.limit.velocity);
            let (slowest, fastest) = JOINT_SPEED_RANGE;
            if !(slowest <= speed && speed <= fastest) {
                return Err(ModelError(format!(
                    "joint {name:?} needs a velocity of {:.6} to {:.1} rad/s, got {:?}",
                    slowest.to_radians(),
                    fastest.to_radians(),
                    joint.limit.velocity
                )));
            }
            joints.push(JointModel {
                origin: pose_from_urdf(&joint.origin),
                axis: axis.normalize(),
                range: JointRange::new(lower, upper),
                speed,
            });
            links.push(link(&joint.child.link)?);
            parent = Some(joint.child.link.clone());
        }
        let last = parent.unwrap_or_default();
        let tool = robot
            .joints
            .iter()
            .find(|j| j.parent.link == last && j.joint_type == urdf_rs::JointType::Fixed);
        if let Some(joint) = tool {
            check_origin("tool joint", &joint.origin)?;
        }
        let tool = tool.map_or(Pose::IDENTITY, |j| pose_from_urdf(&j.origin));
        let joints: [JointModel; 5] = joints.try_into().map_err(|_| ModelError("needs five joints".into()))?;
        let model = ArmModel { links, joints, tool };
        model
            .geometry()
            .validate()
            .map_err(|reason| ModelError(format!("the chain describes no RV-M1: {reason}")))?;
        Ok(model)
    }

    /// The lengths and ranges of the closed-form transformation. The joint
    /// origins of the shipped model lie on the arm plane's x axis (and the
    /// shoulder on the waist axis), which that transformation assumes.
    pub fn geometry(&self) -> Geometry {
        let length = |pose: &Pose| pose.translation.length() as f64;
        let rounded = |mm: f64| (mm * 1e6).round() / 1e6; // f32 noise of a URDF in metres
        let waist = self.joints[0].origin.translation + self.joints[1].origin.translation;
        Geometry {
            shoulder_height: rounded(waist.z as f64),
            upper_arm: rounded(length(&self.joints[2].origin)),
            forearm: rounded(length(&self.joints[3].origin)),
            wrist_to_flange: rounded(length(&self.joints[4].origin)),
            tool_length: rounded(length(&self.tool)),
            limits: self.joints.map(|j| j.range),
        }
    }

    pub fn speeds(&self) -> [f64; 5] {
        self.joints.map(|j| j.speed)
    }

    /// The figures of [`crate::rvm1::Model`] this arm has.
    pub fn model(&self) -> crate::rvm1::Model {
        crate::rvm1::Model {
            geometry: self.geometry(),
            joint_speeds: self.speeds(),
        }
    }

    /// The pose of every link (base first) and of the tool centre point for
    /// joint angles in degrees, given the pose of the base.
    pub fn link_poses(&self, base: Pose, angles: &[f64; 5]) -> (Vec<Pose>, Pose) {
        let mut poses = Vec::with_capacity(self.links.len());
        poses.push(base);
        let mut frame = base;
        for (joint, angle) in self.joints.iter().zip(angles) {
            let turn = Quat::from_axis_angle(joint.axis, angle.to_radians() as f32);
            frame = frame * joint.origin * Pose::from_rotation(turn);
            poses.push(frame);
        }
        (poses, frame * self.tool)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{forward, Joints};

    #[test]
    fn chain_tool_point_agrees_with_the_forward_transformation() {
        let model = ArmModel::rv_m1().unwrap();
        let geometry = model.geometry();
        for angles in [
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [30.0, 45.0, -60.0, -20.0, 10.0],
            [-120.0, 90.0, -110.0, -90.0, 170.0],
        ] {
            let (_, tool) = model.link_poses(Pose::IDENTITY, &angles);
            let pose = forward(&geometry, &Joints(angles));
            let t = tool.translation;
            assert!((t.x as f64 - pose.x).abs() < 0.01, "{angles:?}: {t:?} vs {pose:?}");
            assert!((t.y as f64 - pose.y).abs() < 0.01);
            assert!((t.z as f64 - pose.z).abs() < 0.01);
        }
    }

    #[test]
    fn every_moving_link_has_a_collision_shape() {
        let model = ArmModel::rv_m1().unwrap();
        assert_eq!(model.links.len(), 6);
        assert!(model.links.iter().all(|l| !l.shapes.is_empty()));
    }

    #[test]
    fn a_chain_without_the_five_joints_is_refused() {
        let text = r#"<robot name="x"><link name="a"/><link name="b"/>
            <joint name="waist" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
        assert!(ArmModel::from_urdf_text(text).is_err());
        assert!(ArmModel::from_urdf_text("<robot").is_err());
    }

    #[test]
    fn deep_nesting_is_refused_before_parsing() {
        let depth = 30_000;
        let text = format!("<robot>{}{}</robot>", "<a>".repeat(depth), "</a>".repeat(depth));
        let error = ArmModel::from_urdf_text(&text).unwrap_err();
        assert!(error.0.contains("nest deeper"), "{error}");
    }

    #[test]
    fn nesting_count_skips_comments_quotes_and_empty_elements() {
        let text = format!(
            "<?xml version=\"1.0\"?><!-- <a><a><a> --><r>{}<x note=\"a>b\"/></r>",
            "<b/>".repeat(100)
        );
        assert_eq!(check_xml_shape(&text), Ok(()));
        assert!(check_xml_shape(&"<a>".repeat(MAX_URDF_DEPTH + 1)).is_err());
        assert!(check_xml_shape(&"<a>".repeat(MAX_URDF_DEPTH)).is_ok());
    }

    #[test]
    fn non_finite_and_absurd_figures_are_refused() {
        for (from, to) in [
            (r#"xyz="0 0 0.3""#, r#"xyz="nan 0 0.3""#),
            (r#"xyz="0 0 0.3""#, r#"xyz="0 0 inf""#),
            (r#"xyz="0.25 0 0""#, r#"xyz="1e30 0 0""#),
            (r#"velocity="1.2566370614359172""#, r#"velocity="1e-300""#),
            (r#"velocity="1.2566370614359172""#, r#"velocity="NaN""#),
            (r#"upper="1.7453292519943295""#, r#"upper="1e9""#),
            (r#"radius="0.035""#, r#"radius="-1""#),
        ] {
            assert!(RV_M1_URDF.contains(from), "{from}");
            let text = RV_M1_URDF.replacen(from, to, 1);
            assert!(ArmModel::from_urdf_text(&text).is_err(), "accepted {to}");
        }
    }
}
