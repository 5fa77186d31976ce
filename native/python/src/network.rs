//! `proloop.Network`: the transputer network emulator of
//! `proloop_core::network`, the discrete-event timing model of §9.
//!
//! The engine's calls take microseconds, so they hold the GIL; only the
//! pictures, which may be large, are drawn without it.

use crate::errors::{closed, network_error};
use crate::values::number;
use crate::write_or_return;
use proloop_core::network::events::DEFAULT_EVENT_LOG;
use proloop_core::network::topology::MAX_NODES;
use proloop_core::network::{
    check_time, Event, Label, Link, LinkTiming, Network as Engine, NetworkError, Topology, Transfer,
};
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict, PyList, PyString, PyTuple};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

static NEXT_NETWORK: AtomicU64 = AtomicU64::new(1);

const TOPOLOGIES: &str = "a topology is (\"pipeline\", N), (\"ring\", N), (\"mesh\", Rows, Cols), \
                          (\"torus\", Rows, Cols), (\"hypercube\", D), (\"tree\", N) or (\"wiring\", N, Links)";

fn not_topology(reason: String) -> PyErr {
    network_error(NetworkError::NotTransputerTopology(reason))
}

/// A size of a topology: nodes, rows, columns or dimensions.
fn size(value: &Bound<'_, PyAny>) -> PyResult<usize> {
    let value: i64 = value
        .extract()
        .map_err(|_| PyTypeError::new_err("the sizes of a topology are integers"))?;
    match usize::try_from(value) {
        Ok(size) if size <= MAX_NODES => Ok(size),
        _ => Err(not_topology(format!("the sizes of a topology are 0 to {MAX_NODES}"))),
    }
}

/// `(a, la, b, lb)`: node a's link la wired to node b's link lb.
fn wire(value: &Bound<'_, PyAny>) -> PyResult<Link> {
    let shape = || PyTypeError::new_err("the links of a wiring are (a, la, b, lb) tuples of integers");
    let [a, la, b, lb]: [i64; 4] = value.extract().map_err(|_| shape())?;
    let node = |value: i64| usize::try_from(value).ok();
    let number = |value: i64| u8::try_from(value).ok().filter(|&n| n < 4);
    match (node(a), number(la), node(b), number(lb)) {
        (Some(a), Some(la), Some(b), Some(lb)) => Ok(Link::new(a, la, b, lb)),
        _ => Err(not_topology(format!(
            "in ({a}, {la}, {b}, {lb}) nodes are 0 or more and links 0 to 3"
        ))),
    }
}

fn topology(name: &str, sizes: &Bound<'_, PyTuple>) -> PyResult<Topology> {
    let arity = |count: usize| {
        if sizes.len() == count {
            Ok(())
        } else {
            Err(not_topology(TOPOLOGIES.to_string()))
        }
    };
    let at = |index: usize| sizes.get_item(index).and_then(|value| size(&value));
    let built = match name {
        "pipeline" | "ring" | "tree" | "hypercube" => {
            arity(1)?;
            let n = at(0)?;
            match name {
                "pipeline" => Topology::pipeline(n),
                "ring" => Topology::ring(n),
                "tree" => Topology::tree(n),
                _ => Topology::hypercube(u32::try_from(n).unwrap_or(u32::MAX)),
            }
        }
        "mesh" | "torus" => {
            arity(2)?;
            let (rows, cols) = (at(0)?, at(1)?);
            if name == "mesh" {
                Topology::mesh(rows, cols)
            } else {
                Topology::torus(rows, cols)
            }
        }
        "wiring" => {
            arity(2)?;
            let links = sizes.get_item(1)?;
            let wires = links
                .try_iter()
                .map_err(|_| PyTypeError::new_err("the links of a wiring are a list of (a, la, b, lb)"))?
                .map(|link| wire(&link?))
                .collect::<PyResult<Vec<Link>>>()?;
            Topology::wiring(at(0)?, &wires)
        }
        _ => return Err(not_topology(TOPOLOGIES.to_string())),
    };
    built.map_err(network_error)
}

/// A node number of the network's range check: one that is negative is
/// in no network.
fn node(value: i64) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| PyIndexError::new_err(format!("node numbers are 0 or more, not {value}")))
}

/// A message size: a byte count, or a `str` (its UTF-8 bytes), `bytes` or
/// `bytearray` of that length.
fn payload(value: &Bound<'_, PyAny>) -> PyResult<u64> {
    const PAYLOAD: &str = "network_payload: a payload is a byte count (an integer, 0 or more), a str or bytes";
    if let Ok(text) = value.cast::<PyString>() {
        return Ok(text.to_str()?.len() as u64);
    }
    if let Ok(bytes) = value.cast::<PyBytes>() {
        return Ok(bytes.as_bytes().len() as u64);
    }
    if let Ok(bytes) = value.cast::<PyByteArray>() {
        return Ok(bytes.len() as u64);
    }
    value.extract::<u64>().map_err(|_| PyValueError::new_err(PAYLOAD))
}

fn time(value: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    check_time(number(value, what)?).map_err(network_error)
}

/// An emulated network of T800 transputers: each node has four links,
/// wired into the topology ``topology`` with its sizes, e.g.
/// ``Network("mesh", 3, 4)``, ``Network("hypercube", 3)`` or
/// ``Network("wiring", 3, [(0, 1, 1, 3), (1, 1, 2, 3)])`` (node a's link
/// la to node b's link lb). The topologies are ``pipeline``, ``ring``,
/// ``mesh``, ``torus``, ``hypercube`` (at most 4 dimensions), ``tree``
/// and ``wiring``, with nodes 0 to N-1, at most 4096.
///
/// The figures default to an IMS T800 at 20 Mbit/s (``Network.defaults()``):
/// ``link_rate`` in bytes per second on one direction of a link,
/// ``startup`` seconds per message, ``hop`` seconds per link crossed,
/// ``transfer`` ``"store_and_forward"`` or ``("packets", p)`` for packets
/// of p bytes, ``switch`` seconds per method activation, ``event_log`` the
/// number of latest events kept.
///
/// The emulator runs nothing: told what happens (a message of n bytes
/// leaves node a for node b at time t), it says when, in virtual seconds,
/// each thing would have happened on the emulated network, with each link
/// direction and each node busy for as long as it is used, first come
/// first served in the order of the calls.
#[pyclass(frozen, module = "proloop")]
pub struct Network {
    id: u64,
    engine: Mutex<Option<Engine>>,
}

impl Network {
    fn engine(&self) -> MutexGuard<'_, Option<Engine>> {
        // Every engine operation checks before it changes anything, so a
        // panic (there should be none) cannot leave it half-updated.
        self.engine.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn with<R>(&self, f: impl FnOnce(&mut Engine) -> Result<R, NetworkError>) -> PyResult<R> {
        match self.engine().as_mut() {
            Some(engine) => f(engine).map_err(network_error),
            None => Err(closed("network")),
        }
    }

    fn picture(&self, py: Python<'_>, timeline: bool, path: Option<PathBuf>) -> PyResult<Option<String>> {
        let text = py.detach(|| {
            self.engine().as_ref().map(|engine| {
                if timeline {
                    engine.svg_timeline()
                } else {
                    engine.svg_topology()
                }
            })
        });
        write_or_return(py, text.ok_or_else(|| closed("network"))?, path)
    }
}

#[pymethods]
impl Network {
    #[new]
    // The text signature shows the T800's figures, which a test compares
    // with `defaults()`.
    #[pyo3(
        signature = (
            topology, *sizes,
            link_rate=LinkTiming::T800.rate, startup=LinkTiming::T800.startup, hop=LinkTiming::T800.hop,
            transfer=None, switch=LinkTiming::T800.switch, event_log=DEFAULT_EVENT_LOG
        ),
        text_signature = "(topology, *sizes, link_rate=1700000.0, startup=5e-06, hop=1e-06, \
                          transfer='store_and_forward', switch=1e-06, event_log=50000)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        topology: &str,
        sizes: &Bound<'_, PyTuple>,
        link_rate: f64,
        startup: f64,
        hop: f64,
        transfer: Option<&Bound<'_, PyAny>>,
        switch: f64,
        event_log: usize,
    ) -> PyResult<Self> {
        let transfer = match transfer {
            None => Transfer::StoreAndForward,
            Some(mode) if mode.extract::<String>().ok().as_deref() == Some("store_and_forward") => {
                Transfer::StoreAndForward
            }
            Some(mode) => match mode.extract::<(String, u64)>() {
                Ok((name, bytes)) if name == "packets" => Transfer::Packets(bytes),
                _ => {
                    return Err(PyValueError::new_err(
                        "transfer is \"store_and_forward\" or (\"packets\", bytes)",
                    ))
                }
            },
        };
        let timing = LinkTiming {
            rate: link_rate,
            startup,
            hop,
            transfer,
            switch,
        };
        let engine =
            Engine::with_event_log(self::topology(topology, sizes)?, timing, event_log).map_err(network_error)?;
        Ok(Network {
            id: NEXT_NETWORK.fetch_add(1, Ordering::Relaxed),
            engine: Mutex::new(Some(engine)),
        })
    }

    /// The figures a network has unless given, an IMS T800's.
    #[staticmethod]
    fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let timing = LinkTiming::T800;
        let dict = PyDict::new(py);
        dict.set_item("link_rate", timing.rate)?;
        dict.set_item("startup", timing.startup)?;
        dict.set_item("hop", timing.hop)?;
        dict.set_item("transfer", "store_and_forward")?;
        dict.set_item("switch", timing.switch)?;
        dict.set_item("event_log", DEFAULT_EVENT_LOG)?;
        Ok(dict)
    }

    /// The number of nodes.
    #[getter]
    fn nodes(&self) -> PyResult<usize> {
        self.with(|engine| Ok(engine.nodes()))
    }

    /// The wires, ``(a, la, b, lb)`` each: node a's link la to node b's
    /// link lb.
    #[getter]
    fn links(&self) -> PyResult<Vec<(usize, u8, usize, u8)>> {
        self.with(|engine| {
            Ok(engine
                .topology()
                .links()
                .iter()
                .map(|link| (link.a, link.la, link.b, link.lb))
                .collect())
        })
    }

    /// The nodes of the shortest route from ``source`` to ``destination``,
    /// both included; the same route on every run.
    fn route(&self, source: i64, destination: i64) -> PyResult<Vec<usize>> {
        let (from, to) = (node(source)?, node(destination)?);
        self.with(|engine| engine.route(from, to))
    }

    /// Seconds that ``payload`` (a byte count, a str or bytes) takes from
    /// ``source`` to ``destination`` in an idle network: over h links,
    /// store-and-forward ``startup + h·(hop + n/rate)``, packets of p bytes
    /// ``startup + h·hop + (n + (h-1)·min(p, n))/rate``; 0 to the same node.
    fn transfer_time(&self, payload: &Bound<'_, PyAny>, source: i64, destination: i64) -> PyResult<f64> {
        let bytes = self::payload(payload)?;
        let (from, to) = (node(source)?, node(destination)?);
        self.with(|engine| engine.transfer_time(bytes, from, to))
    }

    /// Sends ``payload`` from ``source`` to ``destination``, leaving at
    /// virtual time ``depart``, and returns when it arrives. Each hop waits
    /// for its link direction, which carries one message at a time in the
    /// order of the calls; a message to its own node arrives at once.
    #[pyo3(signature = (source, destination, payload, depart=None, label="message"))]
    fn send(
        &self,
        source: i64,
        destination: i64,
        payload: &Bound<'_, PyAny>,
        depart: Option<&Bound<'_, PyAny>>,
        label: &str,
    ) -> PyResult<f64> {
        let (from, to) = (node(source)?, node(destination)?);
        let bytes = self::payload(payload)?;
        let depart = depart.map_or(Ok(0.0), |depart| time(depart, "depart"))?;
        self.with(|engine| engine.send(from, to, bytes, depart, Label::from(label)))
    }

    /// A method activation on ``node`` for a message that arrived at
    /// ``at``: returns when it starts, once the node is free and has
    /// switched to the method's process.
    #[pyo3(signature = (node, at, label="method"))]
    fn activate(&self, node: i64, at: &Bound<'_, PyAny>, label: &str) -> PyResult<f64> {
        let node = self::node(node)?;
        let at = time(at, "at")?;
        self.with(|engine| engine.activate(node, at, Label::from(label)))
    }

    /// ``seconds`` of computation on ``node``, from ``at`` or as soon as the
    /// node is free; returns when it ends.
    fn work(&self, node: i64, at: &Bound<'_, PyAny>, seconds: &Bound<'_, PyAny>) -> PyResult<f64> {
        let node = self::node(node)?;
        let (at, seconds) = (time(at, "at")?, time(seconds, "seconds")?);
        self.with(|engine| engine.work(node, at, seconds))
    }

    /// The latest virtual time anything ended at: an arrival, the start of
    /// an activation, the end of some work.
    #[getter]
    fn time(&self) -> PyResult<f64> {
        self.with(|engine| Ok(engine.time()))
    }

    /// What the network carried: ``time``; ``messages`` and ``bytes``
    /// between different nodes; ``local_messages``; ``links``, a dict per
    /// link direction (``source``, ``source_link``, ``destination``,
    /// ``destination_link``, ``messages``, ``bytes``, ``busy`` seconds), both
    /// directions of each wire in the order of ``links``; ``nodes``, a dict
    /// per node (``node``, ``activations``, ``busy``).
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let stats = self.with(|engine| Ok(engine.stats()))?;
        let links = PyList::empty(py);
        for link in &stats.links {
            let dict = PyDict::new(py);
            dict.set_item("source", link.from)?;
            dict.set_item("source_link", link.from_link)?;
            dict.set_item("destination", link.to)?;
            dict.set_item("destination_link", link.to_link)?;
            dict.set_item("messages", link.load.messages)?;
            dict.set_item("bytes", link.load.bytes)?;
            dict.set_item("busy", link.load.busy)?;
            links.append(dict)?;
        }
        let nodes = PyList::empty(py);
        for node in &stats.nodes {
            let dict = PyDict::new(py);
            dict.set_item("node", node.node)?;
            dict.set_item("activations", node.load.activations)?;
            dict.set_item("busy", node.load.busy)?;
            nodes.append(dict)?;
        }
        let dict = PyDict::new(py);
        dict.set_item("time", stats.time)?;
        dict.set_item("messages", stats.messages)?;
        dict.set_item("bytes", stats.bytes)?;
        dict.set_item("local_messages", stats.local_messages)?;
        dict.set_item("links", links)?;
        dict.set_item("nodes", nodes)?;
        Ok(dict)
    }

    /// The events from the ``start``-th on (counting from 0 over the
    /// network's life), in the order of the calls, each a dict with its
    /// ``time`` (when it began) and ``event``: ``message`` (``source``,
    /// ``destination``, ``bytes``, ``depart``, ``arrive``, ``label``),
    /// ``transfer`` (one link direction: ``source``, ``source_link``,
    /// ``destination``, ``destination_link``, ``begin``, ``end``),
    /// ``activation`` (``node``, ``start``, ``label``) or ``work``
    /// (``node``, ``start``, ``end``). When the log no longer keeps some of
    /// those asked for, the list starts with ``{"event": "discarded",
    /// "count": N}``.
    #[pyo3(signature = (start=0))]
    fn events<'py>(&self, py: Python<'py>, start: u64) -> PyResult<Bound<'py, PyList>> {
        let (gone, events, now) = self.with(|engine| {
            let (gone, events) = engine.events().since(start);
            Ok((gone, events.cloned().collect::<Vec<Event>>(), engine.time()))
        })?;
        let list = PyList::empty(py);
        if gone > 0 {
            let marker = PyDict::new(py);
            marker.set_item("time", events.first().map_or(now, Event::time))?;
            marker.set_item("event", "discarded")?;
            marker.set_item("count", gone)?;
            list.append(marker)?;
        }
        for event in &events {
            list.append(event_dict(py, event)?)?;
        }
        Ok(list)
    }

    /// The topology as SVG, each wire's width and colour its load: written
    /// to ``path``, or returned as a string when no path is given.
    #[pyo3(signature = (path=None))]
    fn svg(&self, py: Python<'_>, path: Option<PathBuf>) -> PyResult<Option<String>> {
        self.picture(py, false, path)
    }

    /// A timeline as SVG, a row per node and per busy link direction:
    /// written to ``path``, or returned as a string when no path is given.
    #[pyo3(signature = (path=None))]
    fn timeline_svg(&self, py: Python<'_>, path: Option<PathBuf>) -> PyResult<Option<String>> {
        self.picture(py, true, path)
    }

    /// Closes the network; closing a closed one does nothing, every other
    /// use of it raises ``ValueError``.
    fn close(&self) {
        self.engine().take();
    }

    /// True once the network is closed.
    #[getter]
    fn closed(&self) -> bool {
        self.engine().is_none()
    }

    /// The network itself, closed when the ``with`` block ends.
    fn __enter__(this: Bound<'_, Self>) -> Bound<'_, Self> {
        this
    }

    /// Closes the network; an exception of the block goes on.
    #[pyo3(signature = (*_exception))]
    fn __exit__(&self, _exception: &Bound<'_, PyTuple>) -> bool {
        self.close();
        false
    }

    fn __repr__(&self) -> String {
        match self.engine().as_ref() {
            Some(engine) => format!("<proloop.Network {} of {} nodes>", self.id, engine.nodes()),
            None => format!("<proloop.Network {} closed>", self.id),
        }
    }
}

fn event_dict<'py>(py: Python<'py>, event: &Event) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("time", event.time())?;
    match event {
        Event::Message {
            from,
            to,
            bytes,
            depart,
            arrive,
            label,
        } => {
            dict.set_item("event", "message")?;
            dict.set_item("source", from)?;
            dict.set_item("destination", to)?;
            dict.set_item("bytes", bytes)?;
            dict.set_item("depart", depart)?;
            dict.set_item("arrive", arrive)?;
            dict.set_item("label", &**label)?;
        }
        Event::Transfer {
            from,
            from_link,
            to,
            to_link,
            begin,
            end,
            ..
        } => {
            dict.set_item("event", "transfer")?;
            dict.set_item("source", from)?;
            dict.set_item("source_link", from_link)?;
            dict.set_item("destination", to)?;
            dict.set_item("destination_link", to_link)?;
            dict.set_item("begin", begin)?;
            dict.set_item("end", end)?;
        }
        Event::Activation { node, start, label, .. } => {
            dict.set_item("event", "activation")?;
            dict.set_item("node", node)?;
            dict.set_item("start", start)?;
            dict.set_item("label", &**label)?;
        }
        Event::Work { node, start, end } => {
            dict.set_item("event", "work")?;
            dict.set_item("node", node)?;
            dict.set_item("start", start)?;
            dict.set_item("end", end)?;
        }
    }
    Ok(dict)
}
