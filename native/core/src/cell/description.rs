//! What a cell is made of, read from its canonical text form.
//!
//! The Prolog side checks the user's description terms and hands them over
//! as one line per device, fields separated by blanks, lengths in mm:
//!
//! ```text
//! arm NAME X Y Z YAW [URDF-FILE]
//! workpiece NAME WIDTH DEPTH HEIGHT MASS-KG X Y Z BARCODE
//! conveyor NAME X1 Y1 X2 Y2 HEIGHT WIDTH SPEED
//! table|bin|magazine NAME X1 Y1 Z1 X2 Y2 Z2
//! reader NAME X1 Y1 Z1 X2 Y2 Z2
//! ```
//!
//! The last field of `arm` and `workpiece` is the rest of the line, so a
//! file name or a barcode may contain blanks.

use std::fmt;
use std::path::PathBuf;

/// No figure of a description may be larger: the physics runs in single
/// precision, and a cell of a kilometre is larger than any robot cell.
pub const MAX_MAGNITUDE: f64 = 1.0e6;

/// No size of a body may be smaller (mm): the physics runs in single
/// precision, where a thinner body has no extent and no inertia.
pub const MIN_SIZE: f64 = 0.1;

/// No workpiece may be lighter (kg): a milligram.
pub const MIN_MASS: f64 = 1.0e-6;

/// An axis-aligned box in cell coordinates (mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

impl Bounds {
    /// The box spanned by two opposite corners in any order.
    pub fn from_corners(a: [f64; 3], b: [f64; 3]) -> Self {
        let mut min = [0.0; 3];
        let mut max = [0.0; 3];
        for axis in 0..3 {
            min[axis] = a[axis].min(b[axis]);
            max[axis] = a[axis].max(b[axis]);
        }
        Bounds { min, max }
    }

    pub fn contains(&self, point: [f64; 3]) -> bool {
        (0..3).all(|axis| point[axis] >= self.min[axis] && point[axis] <= self.max[axis])
    }

    pub fn centre(&self) -> [f64; 3] {
        [0, 1, 2].map(|axis| (self.min[axis] + self.max[axis]) / 2.0)
    }

    pub fn half_extents(&self) -> [f64; 3] {
        [0, 1, 2].map(|axis| (self.max[axis] - self.min[axis]) / 2.0)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ArmSpec {
    pub name: String,
    /// Base position in mm.
    pub base: [f64; 3],
    /// Rotation of the base about the vertical axis, degrees.
    pub yaw: f64,
    /// A URDF file replacing the shipped RV-M1 model.
    pub urdf: Option<PathBuf>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct WorkpieceSpec {
    pub name: String,
    /// Width, depth and height in mm.
    pub size: [f64; 3],
    pub mass: f64,
    /// Centre in mm.
    pub at: [f64; 3],
    pub barcode: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ConveyorSpec {
    pub name: String,
    pub from: [f64; 2],
    pub to: [f64; 2],
    /// Height of the belt surface.
    pub height: f64,
    pub width: f64,
    /// Belt speed in mm/s from `from` towards `to`.
    pub speed: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixtureKind {
    Table,
    Bin,
    Magazine,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FixtureSpec {
    pub name: String,
    pub kind: FixtureKind,
    pub bounds: Bounds,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ReaderSpec {
    pub name: String,
    /// The region in which a workpiece's centre must lie to be read.
    pub field: Bounds,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Description {
    pub arms: Vec<ArmSpec>,
    pub workpieces: Vec<WorkpieceSpec>,
    pub conveyors: Vec<ConveyorSpec>,
    pub fixtures: Vec<FixtureSpec>,
    pub readers: Vec<ReaderSpec>,
}

/// A line that describes no device, with its number (from 1).
#[derive(Clone, Debug, PartialEq)]
pub struct DescriptionError {
    pub line: usize,
    pub reason: String,
}

impl fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cell description line {}: {}", self.line, self.reason)
    }
}

impl std::error::Error for DescriptionError {}

impl Description {
    /// Reads the canonical text form; device names must be unique.
    pub fn parse(text: &str) -> Result<Description, DescriptionError> {
        let mut description = Description::default();
        for (index, line) in text.lines().enumerate() {
            let fail = |reason: String| DescriptionError {
                line: index + 1,
                reason,
            };
            if line.trim().is_empty() {
                continue;
            }
            description.add_line(line).map_err(fail)?;
            description.check_unique_names().map_err(fail)?;
        }
        Ok(description)
    }

    /// Reads one device line, as `parse` does, and adds it.
    pub fn add_line(&mut self, line: &str) -> Result<(), String> {
        let mut fields = Fields::new(line);
        let kind = fields.word("device kind")?;
        let name = fields.word("device name")?.to_string();
        match kind {
            "arm" => {
                let [x, y, z, yaw] = fields.numbers()?;
                let urdf = fields.rest().map(PathBuf::from);
                self.arms.push(ArmSpec {
                    name,
                    base: [x, y, z],
                    yaw,
                    urdf,
                });
            }
            "workpiece" => {
                let [width, depth, height, mass, x, y, z] = fields.numbers()?;
                if width < MIN_SIZE || depth < MIN_SIZE || height < MIN_SIZE || mass < MIN_MASS {
                    return Err(format!(
                        "workpiece {name}: sizes must be at least {MIN_SIZE} mm and the mass at least {MIN_MASS} kg"
                    ));
                }
                let barcode = fields.rest().unwrap_or_default().to_string();
                self.workpieces.push(WorkpieceSpec {
                    name,
                    size: [width, depth, height],
                    mass,
                    at: [x, y, z],
                    barcode,
                });
            }
            "conveyor" => {
                let [x1, y1, x2, y2, height, width, speed] = fields.numbers()?;
                if width < MIN_SIZE || (x1 - x2).hypot(y1 - y2) < MIN_SIZE {
                    return Err(format!(
                        "conveyor {name}: needs a width and a length of at least {MIN_SIZE} mm"
                    ));
                }
                self.conveyors.push(ConveyorSpec {
                    name,
                    from: [x1, y1],
                    to: [x2, y2],
                    height,
                    width,
                    speed,
                });
                fields.end()?;
            }
            "table" | "bin" | "magazine" => {
                let kind = match kind {
                    "table" => FixtureKind::Table,
                    "bin" => FixtureKind::Bin,
                    _ => FixtureKind::Magazine,
                };
                let bounds = fields.bounds(&name)?;
                self.fixtures.push(FixtureSpec { name, kind, bounds });
                fields.end()?;
            }
            "reader" => {
                let field = fields.bounds(&name)?;
                self.readers.push(ReaderSpec { name, field });
                fields.end()?;
            }
            other => return Err(format!("unknown device kind {other:?}")),
        }
        Ok(())
    }

    /// Every device name in the order of the lines' kinds.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.arms
            .iter()
            .map(|d| d.name.as_str())
            .chain(self.workpieces.iter().map(|d| d.name.as_str()))
            .chain(self.conveyors.iter().map(|d| d.name.as_str()))
            .chain(self.fixtures.iter().map(|d| d.name.as_str()))
            .chain(self.readers.iter().map(|d| d.name.as_str()))
    }

    fn check_unique_names(&self) -> Result<(), String> {
        let mut seen = std::collections::HashSet::new();
        for name in self.names() {
            if !seen.insert(name) {
                return Err(format!("device name {name} is used twice"));
            }
        }
        Ok(())
    }
}

/// The blank-separated fields of one line.
struct Fields<'a> {
    rest: &'a str,
}

impl<'a> Fields<'a> {
    fn new(line: &'a str) -> Self {
        Fields { rest: line.trim() }
    }

    fn word(&mut self, what: &str) -> Result<&'a str, String> {
        let rest = self.rest.trim_start();
        if rest.is_empty() {
            return Err(format!("missing {what}"));
        }
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        self.rest = &rest[end..];
        Ok(&rest[..end])
    }

    fn numbers<const N: usize>(&mut self) -> Result<[f64; N], String> {
        let mut values = [0.0; N];
        for value in values.iter_mut() {
            let word = self.word("number")?;
            *value = word
                .parse::<f64>()
                .ok()
                .filter(|v| v.abs() <= MAX_MAGNITUDE)
                .ok_or_else(|| format!("{word:?} is not a number within ±{MAX_MAGNITUDE}"))?;
        }
        Ok(values)
    }

    fn bounds(&mut self, name: &str) -> Result<Bounds, String> {
        let [x1, y1, z1, x2, y2, z2] = self.numbers()?;
        let bounds = Bounds::from_corners([x1, y1, z1], [x2, y2, z2]);
        if (0..3).any(|axis| bounds.max[axis] - bounds.min[axis] < MIN_SIZE) {
            return Err(format!("{name}: the box must be at least {MIN_SIZE} mm on every axis"));
        }
        Ok(bounds)
    }

    fn rest(&mut self) -> Option<&'a str> {
        let rest = self.rest.trim();
        self.rest = "";
        (!rest.is_empty()).then_some(rest)
    }

    fn end(&self) -> Result<(), String> {
        if self.rest.trim().is_empty() {
            Ok(())
        } else {
            Err(format!("unexpected {:?} at the end of the line", self.rest.trim()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_every_device_kind() {
        let text = "arm arm1 0 0 0 90\n\
                    workpiece w1 30 30 30 0.05 100 0 115 code 42\n\
                    conveyor belt -300 -300 150 -300 100 80 100\n\
                    bin bin_a 10 10 0 0 0 80\n\
                    reader r1 -30 -340 100 30 -260 160\n";
        let description = Description::parse(text).unwrap();
        assert_eq!(description.arms[0].yaw, 90.0);
        assert_eq!(description.arms[0].urdf, None);
        assert_eq!(description.workpieces[0].barcode, "code 42");
        assert_eq!(description.conveyors[0].speed, 100.0);
        assert_eq!(description.fixtures[0].bounds.min, [0.0, 0.0, 0.0]);
        assert_eq!(description.fixtures[0].kind, FixtureKind::Bin);
        assert_eq!(description.readers[0].name, "r1");
    }

    #[test]
    fn arm_may_name_its_urdf_file() {
        let description = Description::parse("arm a 0 0 0 0 /tmp/my arm.urdf").unwrap();
        assert_eq!(description.arms[0].urdf, Some(PathBuf::from("/tmp/my arm.urdf")));
    }

    #[test]
    fn errors_name_the_line() {
        let error = Description::parse("arm a 0 0 0 0\ntable t 0 0 0 x 1 1").unwrap_err();
        assert_eq!(error.line, 2);
        assert!(error.reason.contains("\"x\""));
    }

    #[test]
    fn duplicate_names_are_refused() {
        let error = Description::parse("arm a 0 0 0 0\ntable a 0 0 0 1 1 1").unwrap_err();
        assert!(error.reason.contains("twice"));
    }

    #[test]
    fn flat_boxes_and_unknown_kinds_are_refused() {
        assert!(Description::parse("table t 0 0 0 1 1 0").is_err());
        assert!(Description::parse("robot r 0 0 0 0").is_err());
        assert!(Description::parse("workpiece w 0 30 30 1 0 0 0").is_err());
        assert!(Description::parse("reader r 0 0 0 1 1 1 extra").is_err());
        assert!(Description::parse("arm a 1e7 0 0 0").is_err());
        assert!(Description::parse("arm a inf 0 0 0").is_err());
    }
}
