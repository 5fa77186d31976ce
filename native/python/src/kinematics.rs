//! The RV-M1 transformations: `rvm1_forward`, `rvm1_backward`,
//! `rvm1_backward_batch` and the geometry in force.
//!
//! As in Prolog, the geometry is process-wide, as an arm's is: every
//! thread sees the figures last set by `rvm1_set_geometry`.

use crate::values::{finite, finite_numbers};
use numpy::ndarray::Ix2;
use numpy::{AllowTypeChange, PyArray2, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use proloop_core::kinematics::{
    backward, backward_batch_streamed, first_non_finite, forward, Geometry, JointRange, Joints, Pose, JOINT_NAMES,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::RwLock;

/// Starts as the shipped RV-M1 (`proloop_core::rvm1`).
static GEOMETRY: RwLock<Geometry> = RwLock::new(Geometry::RV_M1);

fn current_geometry() -> Geometry {
    // A poisoned lock only means a writer panicked between validated
    // assignments of a Copy value, so the stored geometry is still whole.
    *GEOMETRY.read().unwrap_or_else(|poisoned| poisoned.into_inner())
}

type Five = (f64, f64, f64, f64, f64);

fn five([a, b, c, d, e]: [f64; 5]) -> Five {
    (a, b, c, d, e)
}

fn pose_from([x, y, z, pitch, roll]: [f64; 5]) -> Pose {
    Pose::new(x, y, z, pitch, roll)
}

/// The tool pose `(x, y, z, pitch, roll)` of the joint angles `joints`
/// (waist, shoulder, elbow, pitch, roll; degrees), in mm and degrees.
/// Pitch and roll are normalised to (-180, 180]; the joint ranges are not
/// checked: any joint vector has a pose.
#[pyfunction]
fn rvm1_forward(joints: &Bound<'_, PyAny>) -> PyResult<Five> {
    let joints = Joints(finite_numbers::<5>(joints, "rvm1_joints")?);
    let pose = forward(&current_geometry(), &joints);
    Ok((pose.x, pose.y, pose.z, pose.pitch, pose.roll))
}

/// Every joint vector inside the joint ranges that puts the tool at
/// `pose` `(x, y, z, pitch, roll)`, preferred first: facing the target
/// before reaching over the top, elbow up before elbow down. At most four;
/// an empty list if the pose is out of reach.
#[pyfunction]
fn rvm1_backward(pose: &Bound<'_, PyAny>) -> PyResult<Vec<Five>> {
    let pose = pose_from(finite_numbers::<5>(pose, "rvm1_pose")?);
    let solutions = backward(&current_geometry(), &pose);
    Ok(solutions.as_slice().iter().map(|joints| five(joints.0)).collect())
}

/// The preferred joint vector of each pose of `poses`, an N×5 array of
/// `(x, y, z, pitch, roll)` rows (anything numpy turns into one), as an
/// N×5 float64 array; a row of NaN where the pose is out of reach.
///
/// A float64 array is read where it lies, whatever its strides; anything
/// else is converted once by numpy. The poses are read, solved (large
/// batches spread over the cores) and written with the GIL released: as
/// with numpy's own loops, no other thread may change the array meanwhile.
#[pyfunction]
fn rvm1_backward_batch<'py>(py: Python<'py>, poses: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let array = poses.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()?;
    let shape = array.shape().to_vec();
    if shape.len() != 2 || shape[1] != 5 {
        return Err(PyValueError::new_err(format!(
            "rvm1_backward_batch takes an N×5 array of poses, not one of shape {shape:?}"
        )));
    }
    let view = array
        .as_array()
        .into_dimensionality::<Ix2>()
        .map_err(|error| PyValueError::new_err(error.to_string()))?;
    let geometry = current_geometry();
    let solved = PyArray2::<f64>::zeros(py, [shape[0], 5], false);
    let mut writer = solved.readwrite();
    let out = writer
        .as_slice_mut()
        .map_err(|error| PyValueError::new_err(error.to_string()))?;
    let mut rows = view.rows().into_iter().enumerate();
    let mut out_rows = out.chunks_exact_mut(5);
    let outcome = py.detach(|| {
        backward_batch_streamed(
            &geometry,
            shape[0],
            |run| {
                for (pose, (index, row)) in run.iter_mut().zip(&mut rows) {
                    let values = [row[0], row[1], row[2], row[3], row[4]];
                    if let Some(column) = first_non_finite(&values) {
                        return Err((index, column, values[column]));
                    }
                    *pose = pose_from(values);
                }
                Ok(())
            },
            |solutions| {
                for (solution, row) in solutions.iter().zip(&mut out_rows) {
                    row.copy_from_slice(&solution.map_or([f64::NAN; 5], |joints| joints.0));
                }
                Ok(())
            },
        )
    });
    drop(writer);
    outcome.map_err(|(index, column, value)| {
        PyValueError::new_err(format!(
            "rvm1_pose: pose {index} has {value} in column {column}; poses must be finite numbers"
        ))
    })?;
    Ok(solved)
}

const LENGTHS: [&str; 5] = [
    "shoulder_height",
    "upper_arm",
    "forearm",
    "wrist_to_flange",
    "tool_length",
];

fn lengths_mut(geometry: &mut Geometry) -> [&mut f64; 5] {
    [
        &mut geometry.shoulder_height,
        &mut geometry.upper_arm,
        &mut geometry.forearm,
        &mut geometry.wrist_to_flange,
        &mut geometry.tool_length,
    ]
}

/// The geometry in force as a dict: the lengths `shoulder_height`,
/// `upper_arm`, `forearm`, `wrist_to_flange` and `tool_length` in mm, and
/// the joint ranges `waist`, `shoulder`, `elbow`, `pitch` and `roll` as
/// `(lower, upper)` in degrees; what `rvm1_set_geometry` takes.
#[pyfunction]
fn rvm1_geometry(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let mut geometry = current_geometry();
    let figures = PyDict::new(py);
    for (name, value) in LENGTHS.iter().zip(lengths_mut(&mut geometry)) {
        figures.set_item(*name, *value)?;
    }
    for (name, range) in JOINT_NAMES.iter().zip(geometry.limits) {
        figures.set_item(*name, (range.lower, range.upper))?;
    }
    Ok(figures)
}

/// Changes the geometry used by every transformation in the process.
///
/// `figures` is a dict of figures as `rvm1_geometry` returns, or the
/// string `"default"` for the shipped RV-M1; keyword arguments add to it.
/// Figures not given keep their value. The change is all or nothing: a
/// length that is not positive or a range upside down is a `ValueError`,
/// and so is an unknown name. Arms of a simulated cell keep the geometry
/// of their URDF whatever is set here.
#[pyfunction]
#[pyo3(signature = (figures=None, /, **changes))]
fn rvm1_set_geometry(figures: Option<&Bound<'_, PyAny>>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    let mut geometry = match figures {
        Some(name) if name.is_instance_of::<PyString>() => {
            if name.extract::<String>()? != "default" {
                return Err(PyValueError::new_err(
                    "rvm1_set_geometry takes a dict of figures or \"default\"",
                ));
            }
            Geometry::RV_M1
        }
        _ => current_geometry(),
    };
    let mut given = Vec::new();
    if let Some(figures) = figures.filter(|figures| !figures.is_instance_of::<PyString>()) {
        let figures = figures
            .cast::<PyDict>()
            .map_err(|_| PyTypeError::new_err("rvm1_set_geometry takes a dict of figures"))?;
        given.extend(figures.iter());
    }
    if let Some(changes) = changes {
        given.extend(changes.iter());
    }
    for (name, value) in &given {
        set_figure(&mut geometry, &name.extract::<String>()?, value)?;
    }
    geometry
        .validate()
        .map_err(|reason| PyValueError::new_err(reason.to_string()))?;
    *GEOMETRY.write().unwrap_or_else(|poisoned| poisoned.into_inner()) = geometry;
    Ok(())
}

fn set_figure(geometry: &mut Geometry, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    if let Some(index) = LENGTHS.iter().position(|length| *length == name) {
        *lengths_mut(geometry)[index] = finite(value, name)?;
    } else if let Some(index) = JOINT_NAMES.iter().position(|joint| *joint == name) {
        let [lower, upper] = finite_numbers::<2>(value, name)?;
        geometry.limits[index] = JointRange::new(lower, upper);
    } else {
        return Err(PyValueError::new_err(format!(
            "rvm1_geometry_option: no figure named {name:?}; the figures are {} and the ranges {}",
            LENGTHS.join(", "),
            JOINT_NAMES.join(", ")
        )));
    }
    Ok(())
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(rvm1_forward, module)?)?;
    module.add_function(wrap_pyfunction!(rvm1_backward, module)?)?;
    module.add_function(wrap_pyfunction!(rvm1_backward_batch, module)?)?;
    module.add_function(wrap_pyfunction!(rvm1_geometry, module)?)?;
    module.add_function(wrap_pyfunction!(rvm1_set_geometry, module)?)?;
    Ok(())
}
