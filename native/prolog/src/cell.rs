//! Foreign predicates of `library(proloop/cell)`.
//!
//! An open cell is a blob of type `proloop_cell` around the shared cell,
//! written `<proloop_cell>(N)` with N unique in the process and compared
//! by N. A handle cannot be forged, and a cell no term refers to any more
//! is freed by atom garbage collection (its trace flushed). A closed cell
//! stays a blob whose every use, and every thread still waiting on it,
//! raises `existence_error(cell, Cell)`. Waits poll Prolog's signals
//! between steps, so `thread_signal/2` (and with it an emergency stop)
//! interrupts a command: the arm stops there.

use crate::cell_terms::{self, Out};
use crate::terms::{raise, raise_message, read_count, read_float};
use proloop_core::cell::description::Item;
use proloop_core::cell::shared::{SharedCell, TimeMode, WaitError};
use proloop_core::cell::DEFAULT_EVENT_LOG;
use proloop_core::cell::{Cell, CellError, CellOptions};
use std::cmp::Ordering as Order;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, Weak};
use swipl::fli;
use swipl::prelude::*;

/// A cell as its blob holds it.
pub struct OpenCell {
    id: u64,
    shared: SharedCell,
}

wrapped_arc_blob!("proloop_cell", CellBlob, OpenCell);

impl WrappedArcBlobImpl for CellBlob {
    fn write(this: &OpenCell, stream: &mut PrologStream) -> std::io::Result<()> {
        write!(stream, "<proloop_cell>({})", this.id)
    }

    fn compare(this: &OpenCell, other: &OpenCell) -> Order {
        this.id.cmp(&other.id)
    }
}

/// Every cell not yet freed, for the detach of an ending thread; weak, so
/// that it keeps none of them alive.
static CELLS: Mutex<Vec<Weak<OpenCell>>> = Mutex::new(Vec::new());
static NEXT_CELL: AtomicU64 = AtomicU64::new(1);

fn registry() -> std::sync::MutexGuard<'static, Vec<Weak<OpenCell>>> {
    // Only pushes and prunes; a panic elsewhere cannot leave it half-updated.
    let mut cells = CELLS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    cells.retain(|cell| cell.strong_count() > 0);
    cells
}

/// The calling Prolog thread, the cell's name for a driver.
fn driver() -> u64 {
    unsafe { fli::PL_thread_self() as u64 }
}

/// Handles pending signals; false once one of them raised an exception.
fn keep_waiting() -> bool {
    unsafe { fli::PL_handle_signals() >= 0 }
}

fn no_cell<C: QueryableContextType, R>(context: &Context<C>, cell: &Term) -> PrologResult<R> {
    let error = term! {context: error(existence_error(cell, #cell), _)}?;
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
        CellError::Description(refused) => return cell_terms::raise_refused(context, refused, culprit.term_ptr()),
        CellError::Model { .. } => term! {context: domain_error(cell_description, #culprit)}?,
        CellError::Domain { domain, .. } => {
            let domain = Atom::new(domain);
            term! {context: domain_error(#&domain, #culprit)}?
        }
    };
    raise_message(context, &formal, &message)
}

fn raise_wait_error<C: QueryableContextType, R>(
    context: &Context<C>,
    error: WaitError,
    cell: &Term,
    culprit: &Term,
) -> PrologResult<R> {
    match error {
        WaitError::Closed => no_cell(context, cell),
        // The signal handler's exception is pending already.
        WaitError::Interrupted => Err(PrologError::Exception),
        WaitError::Cell(error) => raise_cell_error(context, error, culprit),
    }
}

/// The cell of a handle: an instantiation error for a variable and a type
/// error for anything but a `proloop_cell` blob.
fn lookup<C: QueryableContextType>(context: &Context<C>, cell: &Term) -> PrologResult<Arc<OpenCell>> {
    if cell.is_var() {
        return raise(context, crate::terms::Fault::Instantiation);
    }
    match <CellBlob as TermGetable>::get(cell) {
        Some(blob) => Ok(blob.0),
        None => {
            let error = term! {context: error(type_error(cell, #cell), _)}?;
            context.raise_exception(&error)
        }
    }
}

/// Runs `f` on an open cell.
fn with_cell<C: QueryableContextType, R>(
    context: &Context<C>,
    cell_term: &Term,
    culprit: &Term,
    f: impl FnOnce(&mut Cell) -> Result<R, CellError>,
) -> PrologResult<R> {
    let cell = lookup(context, cell_term)?;
    match cell.shared.with(f) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => raise_cell_error(context, error, culprit),
        Err(error) => raise_wait_error(context, error, cell_term, culprit),
    }
}

fn text(term: &Term) -> PrologResult<String> {
    term.get_ex::<PrologText>().map(|t| t.to_string())
}

fn atom_name(term: &Term) -> PrologResult<String> {
    term.get_ex::<Atom>().map(|a| a.name())
}

predicates! {
    /// cell_open_native(+Items, +Factor, +Seed, +TraceFile, +EventLog, -Cell):
    /// Items is a list of description terms; Factor 0 is fast mode;
    /// TraceFile '' writes no trace; EventLog 0 keeps the default number of
    /// events.
    semidet fn cell_open_native(context, items_term, factor_term, seed_term, trace_term, log_term, cell_term) {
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
        let (description, item_terms) = cell_terms::read_description(context, items_term.term_ptr())?;
        // The term of each arm, the culprit if its model is refused.
        let arm_terms: Vec<(String, fli::term_t)> = description
            .items()
            .iter()
            .zip(&item_terms)
            .filter_map(|(item, term)| match item {
                Item::Arm(arm) => Some((arm.name.clone(), *term)),
                _ => None,
            })
            .collect();
        let options = CellOptions { seed, trace: (!trace.is_empty()).then(|| PathBuf::from(&trace)), event_log };
        let cell = match Cell::open(description, &options) {
            Ok(cell) => cell,
            Err(error @ CellError::Trace(_)) => return raise_cell_error(context, error, trace_term),
            Err(error @ CellError::Domain { .. }) => return raise_cell_error(context, error, log_term),
            Err(error) => {
                let arm = match &error {
                    CellError::Model { arm, .. } => arm_terms.iter().find(|(name, _)| name == arm).map(|(_, term)| *term),
                    _ => None,
                };
                let culprit = match arm {
                    Some(term) => unsafe { context.wrap_term_ref(term) },
                    None => items_term.clone(),
                };
                return raise_cell_error(context, error, &culprit);
            }
        };
        let id = NEXT_CELL.fetch_add(1, Ordering::Relaxed);
        let open = Arc::new(OpenCell { id, shared: SharedCell::new(cell, mode) });
        registry().push(Arc::downgrade(&open));
        cell_term.unify(CellBlob(open))
    }

    /// cell_close_native(+Cell): closes an open cell.
    semidet fn cell_close_native(context, cell_term) {
        let cell = lookup(context, cell_term)?;
        if cell.shared.close() {
            Ok(())
        } else {
            no_cell(context, cell_term)
        }
    }

    semidet fn cell_arms_native(context, cell_term, arms_term) {
        let names: Vec<String> = with_cell(context, cell_term, cell_term, |cell| {
            Ok(cell.arm_names().into_iter().map(String::from).collect())
        })?;
        cell_terms::unify_list(context, arms_term, names.iter(), |name| Out::Atom(name))
    }

    semidet fn cell_command_native(context, cell_term, arm_term, command_term, reply_term) {
        let cell = lookup(context, cell_term)?;
        let arm = atom_name(arm_term)?;
        let command = text(command_term)?;
        let index = match cell.shared.with(|c| c.arm_index(&arm)) {
            Ok(Ok(index)) => index,
            Ok(Err(error)) => return raise_cell_error(context, error, arm_term),
            Err(error) => return raise_wait_error(context, error, cell_term, arm_term),
        };
        match cell.shared.command(driver(), index, &command, &mut keep_waiting) {
            Ok(reply) => reply_term.unify(reply.as_str()),
            Err(error) => raise_wait_error(context, error, cell_term, arm_term),
        }
    }

    semidet fn cell_attach_native(context, cell_term) {
        let cell = lookup(context, cell_term)?;
        match cell.shared.attach(driver()) {
            Ok(()) => Ok(()),
            Err(error) => raise_wait_error(context, error, cell_term, cell_term),
        }
    }

    semidet fn cell_detach_native(context, cell_term) {
        let cell = lookup(context, cell_term)?;
        cell.shared.detach(driver());
        Ok(())
    }

    /// cell_detach_everywhere_native: the calling thread drives no cell any
    /// more; run once as the thread ends, whatever it attached to.
    semidet fn cell_detach_everywhere_native(_context) {
        let cells: Vec<Arc<OpenCell>> = registry().iter().filter_map(Weak::upgrade).collect();
        let me = driver();
        for cell in cells {
            cell.shared.forget(me);
        }
        Ok(())
    }

    semidet fn cell_time_native(context, cell_term, time_term) {
        let time = with_cell(context, cell_term, cell_term, |cell| Ok(cell.time()))?;
        time_term.unify(cell_terms::rounded(time))
    }

    semidet fn cell_wait_native(context, cell_term, seconds_term) {
        let cell = lookup(context, cell_term)?;
        let seconds = read_float(seconds_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        match cell.shared.wait(driver(), seconds, &mut keep_waiting) {
            Ok(()) => Ok(()),
            Err(error) => raise_wait_error(context, error, cell_term, seconds_term),
        }
    }

    /// cell_events_native(+Cell, +From, -Events): the events from index
    /// From on, led by `discarded(N)` for the N of them the log no longer
    /// keeps.
    semidet fn cell_events_native(context, cell_term, from_term, events_term) {
        let from = read_count(from_term.term_ptr(), "cell_event_index").or_else(|fault| raise(context, fault))?;
        let (events, discarded) = with_cell(context, cell_term, cell_term, |cell| {
            let (events, discarded) = cell.events_from(from);
            Ok((events.to_vec(), discarded))
        })?;
        let marker = discarded.map(|(time, count)| cell_terms::discarded(time, count));
        let listed: Vec<Out> = marker.into_iter().chain(events.iter().map(cell_terms::event)).collect();
        cell_terms::unify_list(context, events_term, listed.into_iter(), |event| event)
    }

    semidet fn cell_read_barcode_native(context, cell_term, reader_term, result_term) {
        let reader = atom_name(reader_term)?;
        let result = with_cell(context, cell_term, reader_term, |cell| cell.read_barcode(&reader))?;
        cell_terms::unify(context, result_term, &cell_terms::read_result(&result))
    }

    /// cell_reader_faults_native(+Cell, +Reader, +Faults): Faults is `none`,
    /// probability(ReadError, SystemError) or script(Reads).
    semidet fn cell_reader_faults_native(context, cell_term, reader_term, faults_term) {
        let reader = atom_name(reader_term)?;
        let faults = cell_terms::read_faults(context, faults_term.term_ptr())?;
        with_cell(context, cell_term, reader_term, |cell| cell.set_reader_faults(&reader, faults))
    }

    semidet fn cell_workpieces_native(context, cell_term, workpieces_term) {
        let (workpieces, arms) = with_cell(context, cell_term, cell_term, |cell| {
            let arms: Vec<String> = cell.arm_names().into_iter().map(String::from).collect();
            Ok((cell.workpieces(), arms))
        })?;
        let arms: Vec<&str> = arms.iter().map(String::as_str).collect();
        cell_terms::unify_list(context, workpieces_term, workpieces.iter(), |w| cell_terms::workpiece(w, &arms))
    }

    /// cell_add_workpiece_native(+Cell, +Workpiece): Workpiece is a
    /// workpiece(Name, Options) term of a description.
    semidet fn cell_add_workpiece_native(context, cell_term, workpiece_term) {
        lookup(context, cell_term)?;
        let spec = match cell_terms::read_item(context, workpiece_term.term_ptr())? {
            Item::Workpiece(spec) => spec,
            _ => return raise(context, crate::terms::Fault::Malformed { domain: "cell_item", culprit: workpiece_term.term_ptr() }),
        };
        with_cell(context, cell_term, workpiece_term, |cell| cell.add_workpiece(spec))
    }

    /// cell_description_native(+Cell, -Description): the description terms
    /// of the cell's items in the order given, with every option.
    semidet fn cell_description_native(context, cell_term, description_term) {
        let items: Vec<Item> = with_cell(context, cell_term, cell_term, |cell| Ok(cell.description().items().to_vec()))?;
        cell_terms::unify_list(context, description_term, items.iter(), cell_terms::item)
    }

    semidet fn cell_set_conveyor_native(context, cell_term, name_term, speed_term) {
        let name = atom_name(name_term)?;
        let speed = read_float(speed_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        with_cell(context, cell_term, name_term, |cell| cell.set_conveyor_speed(&name, speed))
    }

    semidet fn cell_conveyor_native(context, cell_term, name_term, speed_term) {
        let name = atom_name(name_term)?;
        let speed = with_cell(context, cell_term, name_term, |cell| cell.conveyor_speed(&name))?;
        speed_term.unify(speed)
    }

    /// cell_svg_native(+Cell, +Kind, -Text): Kind is `views` or `timeline`.
    semidet fn cell_svg_native(context, cell_term, kind_term, text_term) {
        let kind = atom_name(kind_term)?;
        let svg = with_cell(context, cell_term, kind_term, |cell| {
            Ok(if kind == "timeline" { cell.timeline_svg() } else { cell.views_svg() })
        })?;
        text_term.unify(svg.as_str())
    }

    /// cell_arm_state_native(+Cell, +Arm, -State): joints, pose, gripper,
    /// error state, speed level and whether a command is executing.
    semidet fn cell_arm_state_native(context, cell_term, arm_term, state_term) {
        let arm = atom_name(arm_term)?;
        let state = with_cell(context, cell_term, arm_term, |cell| {
            let index = cell.arm_index(&arm)?;
            cell.arm_state(index).ok_or_else(|| CellError::UnknownDevice { kind: "arm", name: arm.clone() })
        })?;
        cell_terms::unify(context, state_term, &cell_terms::arm_state(&state))
    }

    /// cell_arm_model_native(+Cell, +Arm, -Model): the RV-M1 model of an
    /// arm, its geometry and joint speeds from its URDF, as
    /// rvm1_model_native/1.
    semidet fn cell_arm_model_native(context, cell_term, arm_term, model_term) {
        let arm = atom_name(arm_term)?;
        let model = with_cell(context, cell_term, arm_term, |cell| {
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
    register_cell_description_native();
    register_cell_set_conveyor_native();
    register_cell_conveyor_native();
    register_cell_svg_native();
    register_cell_arm_state_native();
    register_cell_arm_model_native();
}
