//! Foreign predicates of `library(proloop/kinematics)`.
//!
//! The geometry in force is process-wide, as an arm's is: every thread that
//! transforms poses sees the figures last set by `rvm1_set_geometry/1`.

use crate::terms::{
    raise, raise_domain_message, read_list, unify_atom, unify_five_floats, unify_list, KnownAtom, KnownFunctor, Scratch,
};
use proloop_core::kinematics::{backward, backward_batch, forward, Geometry, JointRange, Joints, Pose};
use std::sync::RwLock;
use swipl::prelude::*;

/// Starts as the shipped RV-M1 (`proloop_core::rvm1`).
static GEOMETRY: RwLock<Geometry> = RwLock::new(Geometry::RV_M1);

pub(crate) static JOINTS: KnownFunctor = KnownFunctor::new("joints", 5);
pub(crate) static POSE: KnownFunctor = KnownFunctor::new("pose", 5);
pub(crate) static GEOMETRY_TERM: KnownFunctor = KnownFunctor::new("rvm1_geometry", 15);
static UNREACHABLE: KnownAtom = KnownAtom::new("unreachable");

fn current_geometry() -> Geometry {
    // A poisoned lock only means a writer panicked between validated
    // assignments of a Copy value, so the stored geometry is still whole.
    *GEOMETRY.read().unwrap_or_else(|poisoned| poisoned.into_inner())
}

pub(crate) fn pose_from(values: [f64; 5]) -> Pose {
    let [x, y, z, pitch, roll] = values;
    Pose::new(x, y, z, pitch, roll)
}

pub(crate) fn pose_values(pose: &Pose) -> [f64; 5] {
    [pose.x, pose.y, pose.z, pose.pitch, pose.roll]
}

pub(crate) fn geometry_values(geometry: &Geometry) -> [f64; 15] {
    let mut values = [0.0; 15];
    values[..5].copy_from_slice(&[
        geometry.shoulder_height,
        geometry.upper_arm,
        geometry.forearm,
        geometry.wrist_to_flange,
        geometry.tool_length,
    ]);
    for (index, range) in geometry.limits.iter().enumerate() {
        values[5 + 2 * index] = range.lower;
        values[6 + 2 * index] = range.upper;
    }
    values
}

/// Reads and validates an `rvm1_geometry/15` term.
pub(crate) fn read_geometry<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<Geometry> {
    let scratch = Scratch::<15>::new();
    let geometry = match scratch.read_numbers(term.term_ptr(), &GEOMETRY_TERM, "rvm1_geometry") {
        Ok(values) => geometry_from(values),
        Err(fault) => return raise(context, fault),
    };
    match geometry.validate() {
        Ok(()) => Ok(geometry),
        Err(reason) => raise_domain_message(context, "rvm1_geometry", term, &reason.to_string()),
    }
}

fn geometry_from(values: [f64; 15]) -> Geometry {
    let mut limits = [JointRange::new(0.0, 0.0); 5];
    for (index, range) in limits.iter_mut().enumerate() {
        *range = JointRange::new(values[5 + 2 * index], values[6 + 2 * index]);
    }
    Geometry {
        shoulder_height: values[0],
        upper_arm: values[1],
        forearm: values[2],
        wrist_to_flange: values[3],
        tool_length: values[4],
        limits,
    }
}

pub(crate) fn unify_result<C: QueryableContextType>(context: &Context<C>, ok: bool) -> PrologResult<()> {
    if ok {
        Ok(())
    } else if context.has_exception() {
        Err(PrologError::Exception)
    } else {
        Err(PrologError::Failure)
    }
}

predicates! {
    semidet fn rvm1_forward_native(context, joints_term, pose_term) {
        let scratch = Scratch::<5>::new();
        let joints = match scratch.read_numbers(joints_term.term_ptr(), &JOINTS, "rvm1_joints") {
            Ok(values) => Joints(values),
            Err(fault) => return raise(context, fault),
        };
        let pose = forward(&current_geometry(), &joints);
        unify_result(context, scratch.unify_floats(pose_term.term_ptr(), &POSE, &pose_values(&pose)))
    }

    semidet fn rvm1_backward_all_native(context, pose_term, solutions_term) {
        let scratch = Scratch::<5>::new();
        let pose = match scratch.read_numbers(pose_term.term_ptr(), &POSE, "rvm1_pose") {
            Ok(values) => pose_from(values),
            Err(fault) => return raise(context, fault),
        };
        let solutions = backward(&current_geometry(), &pose);
        let ok = unify_list(solutions_term.term_ptr(), solutions.as_slice(), |head, joints| {
            scratch.unify_floats(head, &JOINTS, &joints.0)
        });
        unify_result(context, ok)
    }

    semidet fn rvm1_backward_batch_native(context, poses_term, solutions_term) {
        let scratch = Scratch::<5>::new();
        let poses = read_list(poses_term.term_ptr(), |element| {
            scratch.read_numbers(element, &POSE, "rvm1_pose").map(pose_from)
        });
        let poses = match poses {
            Ok(poses) => poses,
            Err(fault) => return raise(context, fault),
        };
        let solutions = backward_batch(&current_geometry(), &poses);
        let ok = unify_list(solutions_term.term_ptr(), &solutions, |head, solution| match solution {
            Some(joints) => unify_five_floats(head, &JOINTS, &joints.0),
            None => unify_atom(head, &UNREACHABLE),
        });
        unify_result(context, ok)
    }

    semidet fn rvm1_geometry_native(context, geometry_term) {
        let scratch = Scratch::<15>::new();
        let values = geometry_values(&current_geometry());
        unify_result(context, scratch.unify_floats(geometry_term.term_ptr(), &GEOMETRY_TERM, &values))
    }

    semidet fn rvm1_set_geometry_native(context, geometry_term) {
        let geometry = read_geometry(context, geometry_term)?;
        *GEOMETRY.write().unwrap_or_else(|poisoned| poisoned.into_inner()) = geometry;
        Ok(())
    }
}

pub fn register() {
    register_rvm1_forward_native();
    register_rvm1_backward_all_native();
    register_rvm1_backward_batch_native();
    register_rvm1_geometry_native();
    register_rvm1_set_geometry_native();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_survives_the_flat_term_layout() {
        let geometry = Geometry {
            tool_length: 55.5,
            ..Geometry::default()
        };
        assert_eq!(geometry_from(geometry_values(&geometry)), geometry);
    }
}
