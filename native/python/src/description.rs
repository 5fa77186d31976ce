//! Cell descriptions as Python data: a list of dicts, one an item, each
//! with its `kind` and `name` and the options of the Prolog term of that
//! kind (docs/python.md lists them). A JSON file holds the same list.
//!
//! Reading checks only the shape of an item (its keys, that a figure is a
//! number); what the values may be is the core's to say, in
//! `Description::push`, whose refusals keep their message.

use crate::errors::os_error;
use crate::values::{number, numbers, type_name};
use proloop_core::cell::description::{
    ArmSpec, ConveyorSpec, Corners, Description, DescriptionError, DescriptionErrorKind, FixtureKind, FixtureSpec,
    Item, PlaceSpec, ReaderSpec, RegionSpec, WorkpieceSpec,
};
use proloop_core::cell::shipped::{shipped, SHIPPED};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use std::path::PathBuf;

/// A description given as a shipped cell's name, a path to a JSON file
/// (`os.PathLike`) or a sequence of item dicts.
pub fn read(py: Python<'_>, given: &Bound<'_, PyAny>) -> PyResult<Description> {
    if given.is_instance_of::<PyString>() {
        let name: String = given.extract()?;
        return match shipped(&name) {
            Some(built) => built.map_err(|refused| PyValueError::new_err(refused.to_string())),
            None => Err(PyValueError::new_err(format!(
                "no shipped cell is named {name:?}: the shipped cells are {}; give a file as a pathlib.Path",
                SHIPPED.join(", ")
            ))),
        };
    }
    if given.hasattr("__fspath__")? {
        let path: PathBuf = given.extract()?;
        let text = py
            .detach(|| std::fs::read_to_string(&path))
            .map_err(|error| os_error(&error, format!("cell description {}: {error}", path.display())))?;
        let items = py.import("json")?.call_method1("loads", (text,))?;
        return read_items(&items);
    }
    read_items(given)
}

fn read_items(items: &Bound<'_, PyAny>) -> PyResult<Description> {
    if items.is_instance_of::<PyDict>() || items.try_iter().is_err() {
        return Err(PyTypeError::new_err(
            "a cell description is a shipped cell's name, a pathlib.Path of a JSON file or a list of item dicts",
        ));
    }
    let mut description = Description::new();
    for item in items.try_iter()? {
        let index = description.items().len();
        let item = read_item(index, &item?)?;
        description
            .push(item)
            .map_err(|refused| PyValueError::new_err(refused.to_string()))?;
    }
    Ok(description)
}

/// The options of one item dict, each taken once; what is left over is
/// an option the kind does not have.
struct Options<'py> {
    index: usize,
    name: String,
    dict: Bound<'py, PyDict>,
}

impl<'py> Options<'py> {
    /// A `ValueError` in the core's words for an item it refused.
    fn refused(&self, reason: String) -> PyErr {
        let error = DescriptionError {
            index: self.index,
            name: self.name.clone(),
            kind: DescriptionErrorKind::Malformed,
            reason,
        };
        PyValueError::new_err(error.to_string())
    }

    fn take(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let value = self.dict.get_item(key)?;
        if value.is_some() {
            self.dict.del_item(key)?;
        }
        Ok(value)
    }

    fn figure(&self, key: &str, default: f64) -> PyResult<f64> {
        self.take(key)?.map_or(Ok(default), |value| number(&value, key))
    }

    fn figures<const N: usize>(&self, key: &str, default: Option<[f64; N]>) -> PyResult<[f64; N]> {
        match (self.take(key)?, default) {
            (Some(value), _) => numbers::<N>(&value, key),
            (None, Some(default)) => Ok(default),
            (None, None) => Err(self.refused(format!("the option {key:?} is required"))),
        }
    }

    fn corners(&self, key: &str) -> PyResult<Corners> {
        let [x1, y1, z1, x2, y2, z2] = self.figures::<6>(key, None)?;
        Ok([[x1, y1, z1], [x2, y2, z2]])
    }

    fn text(&self, key: &str) -> PyResult<Option<String>> {
        match self.take(key)? {
            None => Ok(None),
            Some(value) => value
                .extract::<String>()
                .map(Some)
                .map_err(|_| PyTypeError::new_err(format!("{key} must be a string"))),
        }
    }

    /// Refuses the options no one took.
    fn done(self) -> PyResult<()> {
        match self.dict.keys().iter().next() {
            None => Ok(()),
            Some(key) => Err(self.refused(format!("{key} is not an option of this kind of item"))),
        }
    }
}

const KINDS: &str = "arm, workpiece, conveyor, table, bin, magazine, reader, region or place";

/// Reads one item dict; `index` counts from 0, as the core's errors do.
pub fn read_item(index: usize, given: &Bound<'_, PyAny>) -> PyResult<Item> {
    let dict = given.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err(format!(
            "cell description item {}: a dict with a kind and a name, not {}",
            index + 1,
            type_name(given)
        ))
    })?;
    // A copy, so that taking the options leaves the caller's dict alone.
    let options = Options {
        index,
        name: String::new(),
        dict: dict.copy()?,
    };
    let kind = options.text("kind")?;
    let name = options.text("name")?;
    let (Some(kind), Some(name)) = (kind, name) else {
        return Err(options.refused("an item has a kind and a name".into()));
    };
    let options = Options {
        name: name.clone(),
        ..options
    };
    let item = match kind.as_str() {
        "arm" => {
            let urdf = options.text("urdf")?.map(PathBuf::from);
            let urdf = match urdf {
                Some(path) => Some(
                    std::path::absolute(&path)
                        .map_err(|error| os_error(&error, format!("urdf {}: {error}", path.display())))?,
                ),
                None => None,
            };
            Item::Arm(ArmSpec {
                base: options.figures::<3>("base", Some([0.0; 3]))?,
                yaw: options.figure("yaw", 0.0)?,
                urdf,
                ..ArmSpec::new(name)
            })
        }
        "workpiece" => {
            let defaults = WorkpieceSpec::new(name, [0.0; 3]);
            Item::Workpiece(WorkpieceSpec {
                at: options.figures::<3>("at", None)?,
                size: options.figures::<3>("size", Some(defaults.size))?,
                mass: options.figure("mass", defaults.mass)?,
                barcode: options.text("barcode")?.unwrap_or_else(|| defaults.barcode.clone()),
                ..defaults
            })
        }
        "conveyor" => {
            let from = options.figures::<2>("from", None)?;
            let to = options.figures::<2>("to", None)?;
            let defaults = ConveyorSpec::new(name, from, to);
            Item::Conveyor(ConveyorSpec {
                height: options.figure("height", defaults.height)?,
                width: options.figure("width", defaults.width)?,
                speed: options.figure("speed", defaults.speed)?,
                ..defaults
            })
        }
        "table" | "bin" | "magazine" => {
            let kind = match kind.as_str() {
                "table" => FixtureKind::Table,
                "bin" => FixtureKind::Bin,
                _ => FixtureKind::Magazine,
            };
            Item::Fixture(FixtureSpec {
                corners: options.corners("box")?,
                name,
                kind,
            })
        }
        "reader" => Item::Reader(ReaderSpec {
            field: options.corners("field")?,
            name,
        }),
        "region" => Item::Region(RegionSpec {
            corners: options.corners("box")?,
            name,
        }),
        "place" => Item::Place(PlaceSpec {
            at: options.figures::<3>("at", None)?,
            name,
        }),
        _ => return Err(options.refused(format!("the kind {kind:?} is none of {KINDS}"))),
    };
    options.done()?;
    Ok(item)
}

/// The dict of an item, every option given with its value.
pub fn item_dict<'py>(py: Python<'py>, item: &Item) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let kind = match item {
        Item::Arm(_) => "arm",
        Item::Workpiece(_) => "workpiece",
        Item::Conveyor(_) => "conveyor",
        Item::Fixture(spec) => spec.kind.name(),
        Item::Reader(_) => "reader",
        Item::Region(_) => "region",
        Item::Place(_) => "place",
    };
    dict.set_item("kind", kind)?;
    dict.set_item("name", item.name())?;
    let corners = |[a, b]: &Corners| (a[0], a[1], a[2], b[0], b[1], b[2]);
    let figures = |values: &[f64]| PyTuple::new(py, values);
    match item {
        Item::Arm(spec) => {
            dict.set_item("base", figures(&spec.base)?)?;
            dict.set_item("yaw", spec.yaw)?;
            if let Some(path) = &spec.urdf {
                dict.set_item("urdf", path.to_string_lossy())?;
            }
        }
        Item::Workpiece(spec) => {
            dict.set_item("at", figures(&spec.at)?)?;
            dict.set_item("size", figures(&spec.size)?)?;
            dict.set_item("mass", spec.mass)?;
            dict.set_item("barcode", &spec.barcode)?;
        }
        Item::Conveyor(spec) => {
            dict.set_item("from", figures(&spec.from)?)?;
            dict.set_item("to", figures(&spec.to)?)?;
            dict.set_item("height", spec.height)?;
            dict.set_item("width", spec.width)?;
            dict.set_item("speed", spec.speed)?;
        }
        Item::Fixture(FixtureSpec { corners: c, .. }) | Item::Region(RegionSpec { corners: c, .. }) => {
            dict.set_item("box", corners(c))?;
        }
        Item::Reader(spec) => dict.set_item("field", corners(&spec.field))?,
        Item::Place(spec) => dict.set_item("at", figures(&spec.at)?)?,
    }
    Ok(dict)
}
