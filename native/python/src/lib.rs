//! The Python extension module `proloop._native`, re-exported by the
//! package `proloop`.
//!
//! It holds no logic of its own: each function reads its arguments into
//! `proloop-core` types, calls the core, and builds the answer as Python
//! values, turning what the core refuses into Python exceptions with the
//! core's messages (the same text as in Prolog). Every call that may take
//! long, or that waits for a lock another thread may hold while it steps
//! a cell, runs with the GIL released.

mod cell;
mod description;
mod errors;
mod kinematics;
mod network;
mod values;

use pyo3::prelude::*;
use std::path::PathBuf;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    kinematics::register(module)?;
    module.add_class::<cell::Cell>()?;
    module.add_class::<network::Network>()?;
    Ok(())
}

/// Writes `text` to `path`, or gives it back when there is no path.
pub(crate) fn write_or_return(py: Python<'_>, text: String, path: Option<PathBuf>) -> PyResult<Option<String>> {
    let Some(path) = path else {
        return Ok(Some(text));
    };
    py.detach(|| std::fs::write(&path, text))
        .map_err(|error| errors::os_error(&error, format!("{}: {error}", path.display())))?;
    Ok(None)
}
