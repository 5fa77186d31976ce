//! Foreign predicates over the RV-M1 model of `proloop_core::rvm1`: its
//! figures as a term, and the kinematics in a geometry given as a term
//! (a cell arm's, say) rather than the process-wide one.

use crate::kinematics::{pose_from, pose_values, read_geometry, unify_result, GEOMETRY_TERM, JOINTS, POSE};
use crate::terms::{raise, unify_five_floats, KnownAtom, Scratch};
use proloop_core::kinematics::{forward, nearest_solution, preferred_solution, Joints};
use proloop_core::rvm1::{Model, DEFAULT_SPEED, GRIP_TIME, NEST_JOINTS, SPEED_LEVELS, TOP_LINEAR_SPEED};
use swipl::fli;
use swipl::prelude::*;

static NONE: KnownAtom = KnownAtom::new("none");

/// Unifies `term` with the model's option list:
/// `[geometry(rvm1_geometry(...)), joint_speeds(joints(...)), nest(joints(...)),
/// grip_time(S), top_linear_speed(V), speed_levels(Lo, Hi), default_speed(L)]`.
pub(crate) fn unify_model<C: QueryableContextType>(
    context: &Context<C>,
    term: &Term,
    model: &Model,
) -> PrologResult<()> {
    let [geometry, speeds, nest] = context.new_term_refs::<3>();
    let built = Scratch::<15>::new().unify_floats(
        geometry.term_ptr(),
        &GEOMETRY_TERM,
        &crate::kinematics::geometry_values(&model.geometry),
    ) && unify_five_floats(speeds.term_ptr(), &JOINTS, &model.joint_speeds)
        && unify_five_floats(nest.term_ptr(), &JOINTS, &NEST_JOINTS);
    unify_result(context, built)?;
    let (lowest, highest) = (u64::from(SPEED_LEVELS.0), u64::from(SPEED_LEVELS.1));
    let default_speed = u64::from(DEFAULT_SPEED);
    let options = term! {context: [
        geometry(#&geometry),
        joint_speeds(#&speeds),
        nest(#&nest),
        grip_time(#GRIP_TIME),
        top_linear_speed(#TOP_LINEAR_SPEED),
        speed_levels(#lowest, #highest),
        default_speed(#default_speed)
    ]}?;
    term.unify(&options)
}

fn is_atom(term: &Term, atom: &KnownAtom) -> bool {
    let mut found = 0;
    unsafe { fli::PL_get_atom(term.term_ptr(), &mut found) != 0 && found == atom.get() }
}

predicates! {
    /// rvm1_model_native(-Model): the shipped RV-M1.
    semidet fn rvm1_model_native(context, model_term) {
        unify_model(context, model_term, &Model::SHIPPED)
    }

    /// rvm1_forward_in_native(+Geometry, +Joints, -Pose).
    semidet fn rvm1_forward_in_native(context, geometry_term, joints_term, pose_term) {
        let geometry = read_geometry(context, geometry_term)?;
        let scratch = Scratch::<5>::new();
        let joints = match scratch.read_numbers(joints_term.term_ptr(), &JOINTS, "rvm1_joints") {
            Ok(values) => Joints(values),
            Err(fault) => return raise(context, fault),
        };
        let pose = forward(&geometry, &joints);
        unify_result(context, scratch.unify_floats(pose_term.term_ptr(), &POSE, &pose_values(&pose)))
    }

    /// rvm1_nearest_native(+Geometry, +Pose, +From, -Joints): the solution
    /// the controller chooses from joints From, or the preferred one for
    /// From = none; fails if Pose is out of reach.
    semidet fn rvm1_nearest_native(context, geometry_term, pose_term, from_term, best_term) {
        let geometry = read_geometry(context, geometry_term)?;
        let scratch = Scratch::<5>::new();
        let pose = match scratch.read_numbers(pose_term.term_ptr(), &POSE, "rvm1_pose") {
            Ok(values) => pose_from(values),
            Err(fault) => return raise(context, fault),
        };
        let best = if is_atom(from_term, &NONE) {
            preferred_solution(&geometry, &pose).map(|joints| joints.0)
        } else {
            let from = match scratch.read_numbers(from_term.term_ptr(), &JOINTS, "rvm1_joints") {
                Ok(values) => values,
                Err(fault) => return raise(context, fault),
            };
            nearest_solution(&geometry, &pose, &from)
        };
        match best {
            Some(joints) => unify_result(context, unify_five_floats(best_term.term_ptr(), &JOINTS, &joints)),
            None => Err(PrologError::Failure),
        }
    }
}

pub fn register() {
    register_rvm1_model_native();
    register_rvm1_forward_in_native();
    register_rvm1_nearest_native();
}
