//! Reading Python values into the core's figures.
//!
//! A figure is anything Python can turn into a float (`int`, `float`,
//! numpy scalars); a vector of figures is any sequence of them of the
//! right length (list, tuple, numpy array). What is not a number or not a
//! sequence is a `TypeError`, a wrong length or a value that is not
//! finite a `ValueError`, each naming what was being read.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;

/// `value` as a float.
pub fn number(value: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    if value.is_instance_of::<PyString>() {
        return Err(not_number(value, what));
    }
    value.extract::<f64>().map_err(|_| not_number(value, what))
}

fn not_number(value: &Bound<'_, PyAny>, what: &str) -> PyErr {
    PyTypeError::new_err(format!("{what} must be a number, not {}", type_name(value)))
}

/// The name of `value`'s type, for a message.
pub fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "object".to_string(), |name| name.to_string())
}

/// `value` as a float that is neither NaN nor infinite.
pub fn finite(value: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let number = number(value, what)?;
    if number.is_finite() {
        Ok(number)
    } else {
        Err(PyValueError::new_err(format!(
            "{what} must be a finite number, not {number}"
        )))
    }
}

/// `value` as `N` floats, which the caller checks further.
pub fn numbers<const N: usize>(value: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let message = format!("{what} must be a sequence of {N} numbers");
    let wrong_length = || PyValueError::new_err(message.clone());
    let items = match value.try_iter() {
        Ok(items) if !value.is_instance_of::<PyString>() => items,
        _ => return Err(PyTypeError::new_err(message.clone())),
    };
    let mut figures = [0.0; N];
    let mut count = 0;
    for item in items {
        let item = item?;
        if count == N {
            return Err(wrong_length());
        }
        figures[count] = number(&item, what)?;
        count += 1;
    }
    if count == N {
        Ok(figures)
    } else {
        Err(wrong_length())
    }
}

/// `value` as `N` finite floats.
pub fn finite_numbers<const N: usize>(value: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let figures = numbers::<N>(value, what)?;
    match proloop_core::kinematics::first_non_finite(&figures) {
        None => Ok(figures),
        Some(index) => Err(PyValueError::new_err(format!(
            "{what} must be finite numbers, not {}",
            figures[index]
        ))),
    }
}
