//! Foreign predicates of `library(proloop/kinematics)`.
//!
//! The geometry in force is process-wide, as an arm's is: every thread that
//! transforms poses sees the figures last set by `rvm1_set_geometry/1`.

use crate::terms::{raise, raise_domain_message, unify_list, Fault, KnownAtom, KnownFunctor, Scratch};
use proloop_core::kinematics::{backward, backward_batch_streamed, forward, Geometry, JointRange, Joints, Pose};
use std::sync::RwLock;
use swipl::fli::{self, term_t};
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

/// Why a batch stopped: a pose that is not one, or an answer that does not
/// unify (or found no room, with the exception pending).
enum BatchError {
    Input(Fault),
    Output,
}

/// Reads the poses of a proper list, run by run.
struct PoseListReader {
    rest: term_t,
    head: term_t,
    scratch: Scratch<5>,
}

impl PoseListReader {
    /// A reader of `list`, and the length of the list.
    fn new(list: term_t) -> Result<(Self, usize), Fault> {
        let mut length = 0;
        unsafe {
            match fli::PL_skip_list(list, 0, &mut length) as u32 {
                fli::PL_LIST => {}
                fli::PL_PARTIAL_LIST => return Err(Fault::Instantiation),
                _ => return Err(Fault::NotList(list)),
            }
            let reader = PoseListReader {
                rest: fli::PL_copy_term_ref(list),
                head: fli::PL_new_term_ref(),
                scratch: Scratch::new(),
            };
            Ok((reader, length))
        }
    }

    /// Reads the next `run.len()` poses.
    fn read(&self, run: &mut [Pose]) -> Result<(), Fault> {
        for pose in run {
            if unsafe { fli::PL_get_list(self.rest, self.head, self.rest) } == 0 {
                return Err(Fault::NotList(self.rest)); // shorter than it was
            }
            *pose = pose_from(self.scratch.read_numbers(self.head, &POSE, "rvm1_pose")?);
        }
        Ok(())
    }
}

/// Builds the list of a batch's answers, run by run in order.
///
/// Each run is built back to front on the global stack, which takes fewer
/// and cheaper calls than unifying an open list element by element, and is
/// then joined to the open tail of the runs before it.
struct SolutionListWriter {
    open_tail: term_t,
    run_tail: term_t,
    list: term_t,
    head: term_t,
    angles: term_t,
}

impl SolutionListWriter {
    fn new(list: term_t) -> Self {
        unsafe {
            SolutionListWriter {
                open_tail: fli::PL_copy_term_ref(list),
                run_tail: fli::PL_new_term_ref(),
                list: fli::PL_new_term_ref(),
                head: fli::PL_new_term_ref(),
                angles: fli::PL_new_term_refs(5),
            }
        }
    }

    /// Appends a run of answers: the joints, or `unreachable`.
    fn write(&mut self, solutions: &[Option<Joints>]) -> Result<(), ()> {
        if solutions.is_empty() {
            return Ok(());
        }
        unsafe {
            if fli::PL_put_variable(self.run_tail) == 0 {
                return Err(());
            }
            let mut rest = self.run_tail;
            for solution in solutions.iter().rev() {
                match solution {
                    Some(joints) => {
                        for (index, angle) in joints.0.iter().enumerate() {
                            if fli::PL_put_float(self.angles + index, *angle) == 0 {
                                return Err(());
                            }
                        }
                        if fli::PL_cons_functor_v(self.head, JOINTS.get(), self.angles) == 0 {
                            return Err(());
                        }
                    }
                    None => {
                        if fli::PL_put_atom(self.head, UNREACHABLE.get()) == 0 {
                            return Err(());
                        }
                    }
                }
                if fli::PL_cons_list(self.list, self.head, rest) == 0 {
                    return Err(());
                }
                rest = self.list;
            }
            if fli::PL_unify(self.open_tail, self.list) == 0 || fli::PL_put_term(self.open_tail, self.run_tail) == 0 {
                return Err(());
            }
        }
        Ok(())
    }

    /// Closes the list; false if the answer does not unify.
    fn finish(&self) -> bool {
        unsafe { fli::PL_unify_nil(self.open_tail) != 0 }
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
        let (reader, count) = match PoseListReader::new(poses_term.term_ptr()) {
            Ok(started) => started,
            Err(fault) => return raise(context, fault),
        };
        let mut writer = SolutionListWriter::new(solutions_term.term_ptr());
        let solved = backward_batch_streamed(
            &current_geometry(),
            count,
            |run| reader.read(run).map_err(BatchError::Input),
            |solutions| writer.write(solutions).map_err(|()| BatchError::Output),
        );
        match solved {
            Ok(()) => unify_result(context, writer.finish()),
            Err(BatchError::Input(fault)) => raise(context, fault),
            Err(BatchError::Output) => unify_result(context, false),
        }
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
