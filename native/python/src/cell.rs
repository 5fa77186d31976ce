//! `proloop.Cell`: a simulated working cell (`proloop_core::cell`) that
//! several Python threads may drive at once.
//!
//! Every call that touches the cell runs with the GIL released: a thread
//! waiting for a command steps the whole cell while it holds the cell's
//! lock, so no thread may wait for that lock while it holds the GIL.
//! Each Python thread is a driver of its own, as each Prolog thread is.

use crate::description::{self, item_dict};
use crate::errors::{cell_error, wait_error};
use crate::values::{finite, finite_numbers, number};
use crate::write_or_return;
use proloop_core::cell::events::{Event, EventKind};
use proloop_core::cell::reader::{Faults, ReadResult, ScriptedRead};
use proloop_core::cell::shared::{SharedCell, TimeMode};
use proloop_core::cell::{rounded, ArmState, Cell as CoreCell, CellError, CellOptions, Grip, DEFAULT_EVENT_LOG};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Weak};
use std::time::{Duration, Instant};

static NEXT_CELL: AtomicU64 = AtomicU64::new(1);
static NEXT_DRIVER: AtomicU64 = AtomicU64::new(1);

/// The calling thread as a driver: its number, and the cells it attached
/// to, which it leaves when it ends, as a Prolog thread does.
struct Driver {
    id: u64,
    attached: RefCell<Vec<Weak<SharedCell>>>,
}

impl Drop for Driver {
    fn drop(&mut self) {
        for cell in self.attached.borrow().iter().filter_map(Weak::upgrade) {
            cell.forget(self.id);
        }
    }
}

thread_local! {
    static DRIVER: Driver = Driver {
        id: NEXT_DRIVER.fetch_add(1, Ordering::Relaxed),
        attached: RefCell::new(Vec::new()),
    };
}

fn driver() -> u64 {
    DRIVER.with(|driver| driver.id)
}

/// How often a wait on the main thread looks for a signal (Ctrl-C).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Asked between the steps of a wait: whether to go on. On the main
/// thread it runs Python's signal handlers now and then, and keeps the
/// exception one of them raises; that stops the arm where it is.
struct Interruption {
    main_thread: bool,
    next_look: Instant,
    raised: Option<PyErr>,
}

impl Interruption {
    fn new(py: Python<'_>) -> PyResult<Self> {
        let threading = py.import("threading")?;
        let main = threading.call_method0("main_thread")?.getattr("ident")?;
        let current = threading.call_method0("get_ident")?;
        Ok(Interruption {
            main_thread: main.eq(current)?,
            next_look: Instant::now() + SIGNAL_POLL,
            raised: None,
        })
    }

    fn keep_waiting(&mut self) -> bool {
        if !self.main_thread || Instant::now() < self.next_look {
            return true;
        }
        self.next_look = Instant::now() + SIGNAL_POLL;
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => true,
            Err(raised) => {
                self.raised = Some(raised);
                false
            }
        }
    }
}

/// A simulated working cell: RV-M1 arms with their controllers, tables,
/// bins, a magazine, conveyors, barcode readers and workpieces, in a
/// Rapier physics world.
///
/// ``description`` is the name of a shipped cell (``"default"``,
/// ``"two_tables"``), a list of item dicts, or a ``pathlib.Path`` of a
/// JSON file holding such a list. ``mode`` is ``"fast"`` (as fast as the
/// machine allows) or ``"realtime"``, paced at ``factor`` simulated
/// seconds per wall second (0.001 to 10**6). ``seed`` seeds the readers'
/// fault injection (0 unless given), ``trace`` names a file that gets
/// every event as a JSON line, and ``event_log`` is how many of the
/// latest events ``events()`` keeps at least (100 to 10**7, 50,000 unless
/// given).
///
/// Simulated time advances in steps of 10 ms, only while some thread waits
/// in ``command`` or ``wait``; each waiting thread steps the whole cell, so
/// two threads that drive two arms see them move at the same time. Use the
/// cell as a context manager, or call ``close()``.
///
/// Commands go to an arm's controller as Movemaster command strings, in
/// the arm's base frame (``to_arm`` converts from the cell's). A command
/// the controller cannot execute sets its error state 2 (``"ER"``
/// answers it, ``"RS"`` clears it); it never raises.
#[pyclass(frozen, module = "proloop")]
pub struct Cell {
    id: u64,
    shared: Arc<SharedCell>,
}

impl Cell {
    /// Runs `f` on the open cell, with the GIL released.
    fn with<R: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut CoreCell) -> Result<R, CellError> + Send,
    ) -> PyResult<R> {
        match py.detach(|| self.shared.with(f)) {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(error)) => Err(cell_error(error)),
            Err(error) => Err(wait_error(error, None)),
        }
    }

    fn arm_index(&self, py: Python<'_>, arm: &str) -> PyResult<usize> {
        self.with(py, |cell| cell.arm_index(arm))
    }

    fn svg_text(&self, py: Python<'_>, timeline: bool, path: Option<PathBuf>) -> PyResult<Option<String>> {
        let text = self.with(py, |cell| {
            Ok(if timeline {
                cell.timeline_svg()
            } else {
                cell.views_svg()
            })
        })?;
        write_or_return(py, text, path)
    }
}

fn mode_of(mode: &str, factor: f64) -> PyResult<TimeMode> {
    match mode {
        "fast" => Ok(TimeMode::Fast),
        "realtime" => TimeMode::realtime(factor).map_err(cell_error),
        _ => Err(PyValueError::new_err(format!(
            "cell_mode: a mode is \"fast\" or \"realtime\", not {mode:?}"
        ))),
    }
}

fn point(values: [f64; 3]) -> (f64, f64, f64) {
    let [x, y, z] = values.map(rounded);
    (x, y, z)
}

#[pymethods]
impl Cell {
    #[new]
    #[pyo3(
        signature = (description=None, mode="fast", *, factor=1.0, seed=None, trace=None, event_log=None),
        text_signature = "(description='default', mode='fast', *, factor=1.0, seed=None, trace=None, event_log=None)"
    )]
    fn new(
        py: Python<'_>,
        description: Option<&Bound<'_, PyAny>>,
        mode: &str,
        factor: f64,
        seed: Option<u64>,
        trace: Option<PathBuf>,
        event_log: Option<usize>,
    ) -> PyResult<Self> {
        let mode = mode_of(mode, factor)?;
        let description = match description {
            Some(given) => description::read(py, given)?,
            None => description::read(py, PyString::new(py, "default").as_any())?,
        };
        let options = CellOptions {
            seed: seed.unwrap_or(0),
            trace,
            event_log: event_log.unwrap_or(DEFAULT_EVENT_LOG),
        };
        let cell = py
            .detach(|| CoreCell::open(description, &options))
            .map_err(cell_error)?;
        Ok(Cell {
            id: NEXT_CELL.fetch_add(1, Ordering::Relaxed),
            shared: Arc::new(SharedCell::new(cell, mode)),
        })
    }

    /// The arm names in description order.
    #[getter]
    fn arms(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.with(py, |cell| Ok(cell.arm_names().into_iter().map(String::from).collect()))
    }

    /// Simulated seconds since the cell was opened.
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |cell| Ok(rounded(cell.time())))
    }

    /// True once the cell is closed.
    #[getter]
    fn closed(&self, py: Python<'_>) -> bool {
        py.detach(|| self.shared.with(|_| ()).is_err())
    }

    /// Sends the Movemaster command string ``command`` to ``arm``'s
    /// controller and returns its reply line once it has been executed in
    /// simulated time: ``"X,Y,Z,P,R"`` with one decimal for ``"WH"``,
    /// ``"0"``, ``"1"`` or ``"2"`` for ``"ER"``, ``""`` for the others. If
    /// another thread's command keeps the arm busy, this one waits its
    /// turn. Ctrl-C stops the arm where it is and raises
    /// ``KeyboardInterrupt``.
    fn command(&self, py: Python<'_>, arm: &str, command: &str) -> PyResult<String> {
        let index = self.arm_index(py, arm)?;
        let mut interruption = Interruption::new(py)?;
        let me = driver();
        let result = py.detach(|| {
            self.shared
                .command(me, index, command, &mut || interruption.keep_waiting())
        });
        result.map_err(|error| wait_error(error, interruption.raised.take()))
    }

    /// Lets ``seconds`` of simulated time pass (0 to 10**6): the conveyors
    /// run, workpieces fall and the other arms go on with their commands.
    fn wait(&self, py: Python<'_>, seconds: &Bound<'_, PyAny>) -> PyResult<()> {
        let seconds = number(seconds, "seconds")?;
        let mut interruption = Interruption::new(py)?;
        let me = driver();
        let result = py.detach(|| self.shared.wait(me, seconds, &mut || interruption.keep_waiting()));
        result.map_err(|error| wait_error(error, interruption.raised.take()))
    }

    /// Makes the calling thread a driver that the fast clock waits for
    /// whenever it is between two of its commands, however long it
    /// computes, until ``detach()`` or the thread's end. A program with
    /// one attached thread per arm repeats its events at the same
    /// simulated times whatever the load of the machine. A thread that is
    /// not attached holds the clock back after each of its commands only
    /// while it computes.
    fn attach(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| self.shared.attach(driver()))
            .map_err(|error| wait_error(error, None))?;
        DRIVER.with(|me| me.attached.borrow_mut().push(Arc::downgrade(&self.shared)));
        Ok(())
    }

    /// Ends ``attach()``.
    fn detach(&self, py: Python<'_>) {
        let me = driver();
        py.detach(|| self.shared.detach(me));
        DRIVER.with(|me| {
            me.attached
                .borrow_mut()
                .retain(|cell| cell.upgrade().is_some_and(|cell| !Arc::ptr_eq(&cell, &self.shared)))
        });
    }

    /// The events from the ``start``-th on (counting from 0), oldest
    /// first, each a dict with its ``time`` and ``event`` (``started``,
    /// ``finished``, ``refused``, ``stopped``, ``collision``, ``gripped``,
    /// ``released``, ``read``, ``added``) and the fields of that event, as
    /// in the trace file. When the log no longer keeps some of those asked
    /// for, the list starts with ``{"event": "discarded", "count": N}``.
    #[pyo3(signature = (start=0))]
    fn events<'py>(&self, py: Python<'py>, start: u64) -> PyResult<Bound<'py, PyList>> {
        let (events, discarded) = self.with(py, |cell| {
            let (events, discarded) = cell.events_from(start);
            Ok((events.to_vec(), discarded))
        })?;
        let list = PyList::empty(py);
        if let Some((time, count)) = discarded {
            let marker = PyDict::new(py);
            marker.set_item("time", rounded(time))?;
            marker.set_item("event", "discarded")?;
            marker.set_item("count", count)?;
            list.append(marker)?;
        }
        for event in &events {
            list.append(event_dict(py, event)?)?;
        }
        Ok(list)
    }

    /// What ``arm``'s controller knows now: ``joints`` (degrees), ``pose``
    /// ``(x, y, z, pitch, roll)`` in the arm's base frame, ``gripper``
    /// (``"open"`` or ``"closed"``), ``error`` (0 none, 1 a collision, 2
    /// a command error), ``speed`` (0 to 9) and ``busy``.
    fn arm_state<'py>(&self, py: Python<'py>, arm: &str) -> PyResult<Bound<'py, PyDict>> {
        let state = self.with(py, |cell| {
            let index = cell.arm_index(arm)?;
            cell.arm_state(index).ok_or_else(|| CellError::UnknownDevice {
                kind: "arm",
                name: arm.to_string(),
            })
        })?;
        arm_state_dict(py, &state)
    }

    /// Reads the workpiece in ``reader``'s field of view: ``{"barcode":
    /// code}``, or ``{"error": kind, "code": n, "message": text}`` with
    /// kind ``"read_error"`` (1 no label in the field, 2 not decodable, 3
    /// check digit wrong) or ``"system_error"`` (1 no answer, 2 not ready,
    /// 3 transmission error). Faults set with ``set_reader_faults`` apply.
    fn read_barcode<'py>(&self, py: Python<'py>, reader: &str) -> PyResult<Bound<'py, PyDict>> {
        let result = self.with(py, |cell| cell.read_barcode(reader))?;
        read_result_dict(py, &result)
    }

    /// Injects faults into ``reader``'s next reads: ``None`` for none, a
    /// dict ``{"read_error": p, "system_error": q}`` of probabilities
    /// (repeatable for the cell's seed), or a list of ``"normal"``,
    /// ``("read_error", n)`` and ``("system_error", n)`` that the next
    /// reads follow in order.
    fn set_reader_faults(&self, py: Python<'_>, reader: &str, faults: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let faults = read_faults(faults)?;
        self.with(py, |cell| cell.set_reader_faults(reader, faults))
    }

    /// Every workpiece: ``name``, ``barcode``, its centre ``at`` now and
    /// ``carried_by``, the arm holding it or ``None``.
    fn workpieces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let (workpieces, arms) = self.with(py, |cell| {
            let arms: Vec<String> = cell.arm_names().into_iter().map(String::from).collect();
            Ok((cell.workpieces(), arms))
        })?;
        let list = PyList::empty(py);
        for workpiece in &workpieces {
            let dict = PyDict::new(py);
            dict.set_item("name", &workpiece.name)?;
            dict.set_item("barcode", &workpiece.barcode)?;
            dict.set_item("at", point(workpiece.at))?;
            dict.set_item("carried_by", workpiece.carried_by.and_then(|arm| arms.get(arm)))?;
            list.append(dict)?;
        }
        Ok(list)
    }

    /// Puts a new workpiece into the cell, e.g. at the start of a
    /// conveyor: ``at`` is its centre; ``size``, ``mass`` and ``barcode``
    /// are optional, as in a description item.
    #[pyo3(signature = (name, **options))]
    fn add_workpiece(&self, py: Python<'_>, name: &str, options: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let item = PyDict::new(py);
        if let Some(options) = options {
            item.update(options.as_mapping())?;
        }
        item.set_item("kind", "workpiece")?;
        item.set_item("name", name)?;
        let index = self.with(py, |cell| Ok(cell.description().items().len()))?;
        let spec = match description::read_item(index, item.as_any())? {
            proloop_core::cell::description::Item::Workpiece(spec) => spec,
            _ => return Err(PyValueError::new_err("add_workpiece adds workpieces")),
        };
        self.with(py, |cell| cell.add_workpiece(spec))
    }

    /// A conveyor's belt speed in mm/s.
    fn conveyor_speed(&self, py: Python<'_>, conveyor: &str) -> PyResult<f64> {
        self.with(py, |cell| cell.conveyor_speed(conveyor))
    }

    /// Sets a conveyor's belt speed in mm/s (0 stops it; at most 10**6
    /// either way).
    fn set_conveyor_speed(&self, py: Python<'_>, conveyor: &str, speed: &Bound<'_, PyAny>) -> PyResult<()> {
        let speed = number(speed, "speed")?;
        self.with(py, |cell| cell.set_conveyor_speed(conveyor, speed))
    }

    /// The items the cell was opened with, in the order given, followed by
    /// the workpieces added since, each a dict with every option filled in.
    fn description<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items = self.with(py, |cell| Ok(cell.description().items().to_vec()))?;
        let list = PyList::empty(py);
        for item in &items {
            list.append(item_dict(py, item)?)?;
        }
        Ok(list)
    }

    /// ``point`` ``(x, y, z)`` in cell coordinates, in ``arm``'s base
    /// frame: the frame of its ``MP`` and ``PD`` commands and ``WH``
    /// replies, whose origin is the arm's base, turned by its yaw.
    fn to_arm(&self, py: Python<'_>, arm: &str, point: &Bound<'_, PyAny>) -> PyResult<(f64, f64, f64)> {
        let point = finite_numbers::<3>(point, "point")?;
        Ok(self::point(
            self.with(py, |cell| Ok(arm_spec(cell, arm)?.to_arm(point)))?,
        ))
    }

    /// ``point`` in ``arm``'s base frame, in cell coordinates: the inverse
    /// of ``to_arm``.
    fn to_cell(&self, py: Python<'_>, arm: &str, point: &Bound<'_, PyAny>) -> PyResult<(f64, f64, f64)> {
        let point = finite_numbers::<3>(point, "point")?;
        Ok(self::point(
            self.with(py, |cell| Ok(arm_spec(cell, arm)?.to_cell(point)))?,
        ))
    }

    /// The cell from above and from the side as SVG, with each arm's tool
    /// path so far and a red cross at each collision: written to ``path``,
    /// or returned as a string when no path is given.
    #[pyo3(signature = (path=None))]
    fn svg(&self, py: Python<'_>, path: Option<PathBuf>) -> PyResult<Option<String>> {
        self.svg_text(py, false, path)
    }

    /// A timeline of the cell as SVG, a row per arm with a bar per command
    /// that took time, collisions as red lines: written to ``path``, or
    /// returned as a string when no path is given.
    #[pyo3(signature = (path=None))]
    fn timeline_svg(&self, py: Python<'_>, path: Option<PathBuf>) -> PyResult<Option<String>> {
        self.svg_text(py, true, path)
    }

    /// Closes the cell: moving arms stop, threads waiting on it get a
    /// ``ValueError``, the trace file is flushed. Closing a closed cell
    /// does nothing; every other use of it raises ``ValueError``.
    fn close(&self, py: Python<'_>) {
        py.detach(|| self.shared.close());
    }

    /// The cell itself, closed when the ``with`` block ends.
    fn __enter__(this: Bound<'_, Self>) -> Bound<'_, Self> {
        this
    }

    /// Closes the cell; an exception of the block goes on.
    #[pyo3(signature = (*_exception))]
    fn __exit__(&self, py: Python<'_>, _exception: &Bound<'_, PyTuple>) -> bool {
        self.close(py);
        false
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        match py.detach(|| self.shared.with(|cell| cell.arm_names().join(", "))) {
            Ok(arms) => format!("<proloop.Cell {} with {arms}>", self.id),
            Err(_) => format!("<proloop.Cell {} closed>", self.id),
        }
    }
}

fn arm_spec<'a>(cell: &'a CoreCell, arm: &str) -> Result<&'a proloop_core::cell::description::ArmSpec, CellError> {
    cell.description()
        .arms()
        .find(|spec| spec.name == arm)
        .ok_or_else(|| CellError::UnknownDevice {
            kind: "arm",
            name: arm.to_string(),
        })
}

fn read_faults(faults: Option<&Bound<'_, PyAny>>) -> PyResult<Faults> {
    let refused = |reason: String| PyValueError::new_err(reason);
    let Some(faults) = faults else {
        return Ok(Faults::none());
    };
    if let Ok(probabilities) = faults.cast::<PyDict>() {
        let mut read_error = 0.0;
        let mut system_error = 0.0;
        for (key, value) in probabilities.iter() {
            match key.extract::<String>().ok().as_deref() {
                Some("read_error") => read_error = finite(&value, "read_error")?,
                Some("system_error") => system_error = finite(&value, "system_error")?,
                _ => {
                    return Err(refused(format!(
                        "reader_faults: the probabilities are read_error and system_error, not {key}"
                    )))
                }
            }
        }
        return Faults::probability(read_error, system_error).map_err(refused);
    }
    let shape = || {
        PyTypeError::new_err(
            "reader faults are None, a dict of probabilities or a list of \"normal\", (\"read_error\", n) and (\"system_error\", n)",
        )
    };
    if faults.is_instance_of::<PyString>() {
        return Err(shape());
    }
    let mut script = Vec::new();
    for read in faults.try_iter().map_err(|_| shape())? {
        let read = read?;
        if read.extract::<String>().ok().as_deref() == Some("normal") {
            script.push(ScriptedRead::Normal);
            continue;
        }
        let (kind, code) = read.extract::<(String, i64)>().map_err(|_| shape())?;
        // A code beyond a byte is no known code: the core says so.
        let code = u8::try_from(code).unwrap_or(0);
        script.push(match kind.as_str() {
            "read_error" => ScriptedRead::ReadError(code),
            "system_error" => ScriptedRead::SystemError(code),
            _ => return Err(shape()),
        });
    }
    Faults::script(script).map_err(refused)
}

fn read_result_dict<'py>(py: Python<'py>, result: &ReadResult) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    match result {
        ReadResult::Code(code) => dict.set_item("barcode", code)?,
        ReadResult::ReadError { code, message } | ReadResult::SystemError { code, message } => {
            dict.set_item("error", result.kind_name())?;
            dict.set_item("code", code)?;
            dict.set_item("message", message)?;
        }
    }
    Ok(dict)
}

fn arm_state_dict<'py>(py: Python<'py>, state: &ArmState) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let [j1, j2, j3, j4, j5] = state.joints.map(rounded);
    let pose = state.pose;
    let [x, y, z, pitch, roll] = [pose.x, pose.y, pose.z, pose.pitch, pose.roll].map(rounded);
    dict.set_item("joints", (j1, j2, j3, j4, j5))?;
    dict.set_item("pose", (x, y, z, pitch, roll))?;
    dict.set_item(
        "gripper",
        match state.gripper {
            Grip::Open => "open",
            Grip::Closed => "closed",
        },
    )?;
    dict.set_item("error", state.error)?;
    dict.set_item("speed", state.speed)?;
    dict.set_item("busy", state.busy)?;
    Ok(dict)
}

fn event_dict<'py>(py: Python<'py>, event: &Event) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("time", rounded(event.time))?;
    dict.set_item("event", event.kind.name())?;
    match &event.kind {
        EventKind::Started { arm, command } | EventKind::Stopped { arm, command } => {
            dict.set_item("arm", arm)?;
            dict.set_item("command", command)?;
        }
        EventKind::Finished { arm, command, reply } => {
            dict.set_item("arm", arm)?;
            dict.set_item("command", command)?;
            dict.set_item("reply", reply)?;
        }
        EventKind::Refused {
            arm,
            command,
            code,
            reason,
        } => {
            dict.set_item("arm", arm)?;
            dict.set_item("command", command)?;
            dict.set_item("code", code)?;
            dict.set_item("reason", reason)?;
        }
        EventKind::Collision { first, second, at } => {
            dict.set_item("first", first)?;
            dict.set_item("second", second)?;
            dict.set_item("at", point(*at))?;
        }
        EventKind::Gripped { arm, workpiece } | EventKind::Released { arm, workpiece } => {
            dict.set_item("arm", arm)?;
            dict.set_item("workpiece", workpiece)?;
        }
        EventKind::Read { reader, result } => {
            dict.set_item("reader", reader)?;
            dict.set_item("result", read_result_dict(py, result)?)?;
        }
        EventKind::Added { workpiece } => dict.set_item("workpiece", workpiece)?,
    }
    Ok(dict)
}
