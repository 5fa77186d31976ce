//! The core's errors as Python exceptions.
//!
//! The message is the core's, the text that Prolog carries in the context
//! of its error term; the class is the one a Python programmer expects for
//! the ISO formal term that Prolog raises (docs/errors.md): a domain error
//! is a `ValueError`, a type error a `TypeError`, a device that does not
//! exist a `KeyError`, a node outside the network an `IndexError`, a file
//! that cannot be written an `OSError`.

use proloop_core::cell::shared::WaitError;
use proloop_core::cell::CellError;
use proloop_core::network::NetworkError;
use pyo3::exceptions::{PyIndexError, PyKeyError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// What a closed cell or network says to every use but `close`.
pub fn closed(what: &str) -> PyErr {
    PyValueError::new_err(format!("the {what} is closed"))
}

/// `OSError(errno, message)`, which Python turns into the subclass of
/// the errno (`FileNotFoundError`, `PermissionError`, ...).
pub fn os_error(error: &std::io::Error, message: String) -> PyErr {
    match error.raw_os_error() {
        Some(errno) => PyOSError::new_err((errno, message)),
        None => PyOSError::new_err(message),
    }
}

pub fn cell_error(error: CellError) -> PyErr {
    let message = error.to_string();
    match error {
        CellError::UnknownDevice { .. } => PyKeyError::new_err(message),
        CellError::Trace(io) => os_error(&io, message),
        CellError::Description(_) | CellError::Model { .. } | CellError::Domain { .. } => {
            PyValueError::new_err(message)
        }
    }
}

/// `interrupt` is the exception a signal handler raised while the call
/// waited, the cause of an `Interrupted`.
pub fn wait_error(error: WaitError, interrupt: Option<PyErr>) -> PyErr {
    match error {
        WaitError::Closed => closed("cell"),
        WaitError::Interrupted => interrupt.unwrap_or_else(|| PyRuntimeError::new_err("the wait was interrupted")),
        WaitError::Cell(error) => cell_error(error),
    }
}

pub fn network_error(error: NetworkError) -> PyErr {
    let message = error.to_string();
    match error {
        NetworkError::UnknownNode { .. } => PyIndexError::new_err(message),
        NetworkError::NotTransputerTopology(_)
        | NetworkError::NotConnected(_)
        | NetworkError::BadFigure { .. }
        | NetworkError::BadTime { .. }
        | NetworkError::TimeOverflow { .. } => PyValueError::new_err(message),
    }
}
