//! Foreign predicates of `library(proloop/cell)`.
//!
//! Open cells live in a process-wide registry under an integer; Prolog
//! holds the term `cell(N)`. A closed cell is gone from the registry, so
//! any later use raises `existence_error(cell, cell(N))` instead of touching
//! freed memory, and a thread still waiting on it wakes with that error.
//! Waits poll Prolog's signals between steps, so `thread_signal/2` (and
//! with it an emergency stop) interrupts a command: the arm stops there.

use crate::cell_text;
use crate::terms::{raise, read_count, read_float};
use proloop_core::cell::description::Description;
use proloop_core::cell::reader::Faults;
use proloop_core::cell::shared::{SharedCell, TimeMode, WaitError};
use proloop_core::cell::DEFAULT_EVENT_LOG;
use proloop_core::cell::{Cell, CellError, CellOptions};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use swipl::fli;
use swipl::prelude::*;

static CELLS: Mutex<BTreeMap<u64, Arc<SharedCell>>> = Mutex::new(BTreeMap::new());
static NEXT_CELL: AtomicU64 = AtomicU64::new(1);

fn registry() -> std::sync::MutexGuard<'static, BTreeMap<u64, Arc<SharedCell>>> {
    // The map is only inserted into and removed from; a panic elsewhere
    // cannot leave it half-updated.
    CELLS.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The calling Prolog thread, the cell's name for a driver.
fn driver() -> u64 {
    unsafe { fli::PL_thread_self() as u64 }
}

/// Handles pending signals; false once one of them raised an exception.
fn keep_waiting() -> bool {
    unsafe { fli::PL_handle_signals() >= 0 }
}

fn no_cell<C: QueryableContextType, R>(context: &Context<C>, id: u64) -> PrologResult<R> {
    let error = term! {context: error(existence_error(cell, cell(#id)), _)}?;
    context.raise_exception(&error)
}

fn raise_message<C: QueryableContextType, R>(context: &Context<C>, formal: Term, message: &str) -> PrologResult<R> {
    let error = term! {context: error(#&formal, context(_, #message))}?;
    context.raise_exception(&error)
}

fn raise_cell_error<C: QueryableContextType, R>(
    context: &Context<C>,
    error: CellError,
    culprit: &Term,
) -> PrologResult<R> {
    let message = error.to_string();
    let formal = match &error {
        CellError::UnknownDevice { kind, name } => {
            let kind = Atom::new(kind);
            let name = Atom::new(name);
            term! {context: existence_error(#&kind, #&name)}?
        }
        CellError::Trace(_) => term! {context: permission_error(open, source_sink, #culprit)}?,
        CellError::Description(_) | CellError::Model { .. } | CellError::BadDevice(_) => {
            term! {context: domain_error(cell_description, #culprit)}?
        }
        CellError::Domain { domain, .. } => {
            let domain = Atom::new(domain);
            term! {context: domain_error(#&domain, #culprit)}?
        }
    };
    raise_message(context, formal, &message)
}

fn raise_wait_error<C: QueryableContextType, R>(
    context: &Context<C>,
    error: WaitError,
    id: u64,
    culprit: &Term,
) -> PrologResult<R> {
    match error {
        WaitError::Closed => no_cell(context, id),
        // The signal handler's exception is pending already.
        WaitError::Interrupted => Err(PrologError::Exception),
        WaitError::Cell(error) => raise_cell_error(context, error, culprit),
    }
}

fn lookup<C: QueryableContextType>(context: &Context<C>, id_term: &Term) -> PrologResult<(u64, Arc<SharedCell>)> {
    let id: u64 = id_term.get_ex()?;
    let found = registry().get(&id).cloned();
    match found {
        Some(cell) => Ok((id, cell)),
        None => no_cell(context, id),
    }
}

/// Runs `f` on an open cell.
fn with_cell<C: QueryableContextType, R>(
    context: &Context<C>,
    id_term: &Term,
    culprit: &Term,
    f: impl FnOnce(&mut Cell) -> Result<R, CellError>,
) -> PrologResult<R> {
    let (id, cell) = lookup(context, id_term)?;
    match cell.with(f) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => raise_cell_error(context, error, culprit),
        Err(error) => raise_wait_error(context, error, id, culprit),
    }
}

fn text(term: &Term) -> PrologResult<String> {
    term.get_ex::<PrologText>().map(|t| t.to_string())
}

fn atom_name(term: &Term) -> PrologResult<String> {
    term.get_ex::<Atom>().map(|a| a.name())
}

predicates! {
    /// cell_open_native(+Lines, +Factor, +Seed, +TraceFile, +EventLog, -Id):
    /// Factor 0 is fast mode; TraceFile '' writes no trace; EventLog 0 keeps
    /// the default number of events.
    semidet fn cell_open_native(context, lines_term, factor_term, seed_term, trace_term, log_term, id_term) {
        let lines = text(lines_term)?;
        let factor = read_float(factor_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        let seed = read_count(seed_term.term_ptr(), "cell_seed").or_else(|fault| raise(context, fault))?;
        let trace = text(trace_term)?;
        let event_log = match read_count(log_term.term_ptr(), "cell_event_log").or_else(|fault| raise(context, fault))? {
            0 => DEFAULT_EVENT_LOG,
            // Beyond usize the check in `Cell::open` refuses it as too large.
            n => usize::try_from(n).unwrap_or(usize::MAX),
        };
        let mode = if factor == 0.0 {
            TimeMode::Fast
        } else {
            match TimeMode::realtime(factor) {
                Ok(mode) => mode,
                Err(error) => return raise_cell_error(context, error, factor_term),
            }
        };
        let description = match Description::parse(&lines) {
            Ok(description) => description,
            Err(error) => return raise_cell_error(context, CellError::Description(error), lines_term),
        };
        let options = CellOptions { seed, trace: (!trace.is_empty()).then(|| PathBuf::from(&trace)), event_log };
        let cell = match Cell::open(description, &options) {
            Ok(cell) => cell,
            Err(error @ CellError::Trace(_)) => return raise_cell_error(context, error, trace_term),
            Err(error @ CellError::Domain { .. }) => return raise_cell_error(context, error, log_term),
            Err(error) => return raise_cell_error(context, error, lines_term),
        };
        let id = NEXT_CELL.fetch_add(1, Ordering::Relaxed);
        registry().insert(id, Arc::new(SharedCell::new(cell, mode)));
        id_term.unify(id)
    }

    semidet fn cell_close_native(context, id_term) {
        let id: u64 = id_term.get_ex()?;
        let cell = registry().remove(&id);
        match cell {
            Some(cell) => {
                cell.close();
                Ok(())
            }
            None => no_cell(context, id),
        }
    }

    semidet fn cell_arms_native(context, id_term, arms_term) {
        let names = with_cell(context, id_term, id_term, |cell| {
            Ok(cell_text::list(&cell.arm_names(), |name| cell_text::atom(name)))
        })?;
        arms_term.unify(names.as_str())
    }

    semidet fn cell_command_native(context, id_term, arm_term, command_term, reply_term) {
        let (id, cell) = lookup(context, id_term)?;
        let arm = atom_name(arm_term)?;
        let command = text(command_term)?;
        let index = match cell.with(|c| c.arm_index(&arm)) {
            Ok(Ok(index)) => index,
            Ok(Err(error)) => return raise_cell_error(context, error, arm_term),
            Err(error) => return raise_wait_error(context, error, id, arm_term),
        };
        match cell.command(driver(), index, &command, &mut keep_waiting) {
            Ok(reply) => reply_term.unify(reply.as_str()),
            Err(error) => raise_wait_error(context, error, id, arm_term),
        }
    }

    semidet fn cell_attach_native(context, id_term) {
        let (id, cell) = lookup(context, id_term)?;
        match cell.attach(driver()) {
            Ok(()) => Ok(()),
            Err(error) => raise_wait_error(context, error, id, id_term),
        }
    }

    semidet fn cell_detach_native(context, id_term) {
        let (_, cell) = lookup(context, id_term)?;
        cell.detach(driver());
        Ok(())
    }

    /// cell_detach_everywhere_native: the calling thread drives no cell any
    /// more; run once as the thread ends, whatever it attached to.
    semidet fn cell_detach_everywhere_native(_context) {
        let cells: Vec<Arc<SharedCell>> = registry().values().cloned().collect();
        let me = driver();
        for cell in cells {
            cell.forget(me);
        }
        Ok(())
    }

    semidet fn cell_time_native(context, id_term, time_term) {
        let time = with_cell(context, id_term, id_term, |cell| Ok(cell.time()))?;
        time_term.unify((time * 1e6).round() / 1e6)
    }

    semidet fn cell_wait_native(context, id_term, seconds_term) {
        let (id, cell) = lookup(context, id_term)?;
        let seconds = read_float(seconds_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        match cell.wait(driver(), seconds, &mut keep_waiting) {
            Ok(()) => Ok(()),
            Err(error) => raise_wait_error(context, error, id, seconds_term),
        }
    }

    /// cell_events_native(+Id, +From, -Text): the events from index From
    /// on, led by `discarded(N)` for the N of them the log no longer keeps.
    semidet fn cell_events_native(context, id_term, from_term, text_term) {
        let from = read_count(from_term.term_ptr(), "cell_event_index").or_else(|fault| raise(context, fault))?;
        let events = with_cell(context, id_term, id_term, |cell| {
            let events = cell.events();
            let dropped = cell.events_dropped();
            let start = usize::try_from(from.saturating_sub(dropped)).map_or(events.len(), |s| s.min(events.len()));
            let mut text = cell_text::list(&events[start..], cell_text::event);
            if from < dropped {
                let time = events.first().map_or(cell.time(), |e| e.time);
                let marker = cell_text::discarded(time, dropped - from);
                text = if start < events.len() {
                    format!("[{marker},{}", &text[1..])
                } else {
                    format!("[{marker}]")
                };
            }
            Ok(text)
        })?;
        text_term.unify(events.as_str())
    }

    semidet fn cell_read_barcode_native(context, id_term, reader_term, text_term) {
        let reader = atom_name(reader_term)?;
        let result = with_cell(context, id_term, reader_term, |cell| cell.read_barcode(&reader))?;
        text_term.unify(cell_text::read_result(&result).as_str())
    }

    semidet fn cell_reader_faults_native(context, id_term, reader_term, faults_term) {
        let reader = atom_name(reader_term)?;
        let setting = text(faults_term)?;
        let faults = match Faults::parse(&setting) {
            Ok(faults) => faults,
            Err(reason) => {
                let formal = term! {context: domain_error(reader_faults, #faults_term)}?;
                return raise_message(context, formal, &reason);
            }
        };
        with_cell(context, id_term, reader_term, |cell| cell.set_reader_faults(&reader, faults))
    }

    semidet fn cell_workpieces_native(context, id_term, text_term) {
        let text = with_cell(context, id_term, id_term, |cell| {
            let arms = cell.arm_names();
            Ok(cell_text::list(&cell.workpieces(), |w| cell_text::workpiece(w, &arms)))
        })?;
        text_term.unify(text.as_str())
    }

    semidet fn cell_add_workpiece_native(context, id_term, line_term) {
        let line = text(line_term)?;
        with_cell(context, id_term, line_term, |cell| cell.add_workpiece(&line))
    }

    semidet fn cell_set_conveyor_native(context, id_term, name_term, speed_term) {
        let name = atom_name(name_term)?;
        let speed = read_float(speed_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        with_cell(context, id_term, name_term, |cell| cell.set_conveyor_speed(&name, speed))
    }

    semidet fn cell_conveyor_native(context, id_term, name_term, speed_term) {
        let name = atom_name(name_term)?;
        let speed = with_cell(context, id_term, name_term, |cell| cell.conveyor_speed(&name))?;
        speed_term.unify(speed)
    }

    /// cell_svg_native(+Id, +Kind, -Text): Kind is `views` or `timeline`.
    semidet fn cell_svg_native(context, id_term, kind_term, text_term) {
        let kind = atom_name(kind_term)?;
        let svg = with_cell(context, id_term, kind_term, |cell| {
            Ok(if kind == "timeline" { cell.timeline_svg() } else { cell.views_svg() })
        })?;
        text_term.unify(svg.as_str())
    }

    /// cell_arm_state_native(+Id, +Arm, -Text): joints, pose, gripper,
    /// error state, speed level and whether a command is executing.
    semidet fn cell_arm_state_native(context, id_term, arm_term, text_term) {
        let arm = atom_name(arm_term)?;
        let state = with_cell(context, id_term, arm_term, |cell| {
            let index = cell.arm_index(&arm)?;
            let busy = cell.is_busy(index);
            let Some(controller) = cell.controller(index) else {
                return Err(CellError::UnknownDevice { kind: "arm", name: arm.clone() });
            };
            let joints = controller.joints().map(cell_text::number).join(",");
            let pose = controller.pose();
            let pose = [pose.x, pose.y, pose.z, pose.pitch, pose.roll].map(cell_text::number).join(",");
            let gripper = match controller.gripper() {
                proloop_core::cell::command::Grip::Open => "open",
                proloop_core::cell::command::Grip::Closed => "closed",
            };
            Ok(format!(
                "[joints({joints}),pose({pose}),gripper({gripper}),error({}),speed({}),busy({busy})]",
                controller.error(),
                controller.speed()
            ))
        })?;
        text_term.unify(state.as_str())
    }

    /// cell_arm_model_native(+Id, +Arm, -Model): the RV-M1 model of an arm,
    /// its geometry and joint speeds from its URDF, as rvm1_model_native/1.
    semidet fn cell_arm_model_native(context, id_term, arm_term, model_term) {
        let arm = atom_name(arm_term)?;
        let model = with_cell(context, id_term, arm_term, |cell| {
            let index = cell.arm_index(&arm)?;
            cell.arm_model(index).ok_or_else(|| CellError::UnknownDevice { kind: "arm", name: arm.clone() })
        })?;
        crate::rvm1::unify_model(context, model_term, &model)
    }
}

pub fn register() {
    register_cell_open_native();
    register_cell_close_native();
    register_cell_arms_native();
    register_cell_command_native();
    register_cell_attach_native();
    register_cell_detach_native();
    register_cell_detach_everywhere_native();
    register_cell_time_native();
    register_cell_wait_native();
    register_cell_events_native();
    register_cell_read_barcode_native();
    register_cell_reader_faults_native();
    register_cell_workpieces_native();
    register_cell_add_workpiece_native();
    register_cell_set_conveyor_native();
    register_cell_conveyor_native();
    register_cell_svg_native();
    register_cell_arm_state_native();
    register_cell_arm_model_native();
}
