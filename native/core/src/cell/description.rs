//! What a cell is made of: typed items in the order given, each checked as
//! it is added.
//!
//! [`Description::push`] is the one place a description is validated: the
//! name syntax, unique names (device names share one name space; places and
//! regions each have their own), every figure finite and within
//! ±[`MAX_MAGNITUDE`], sizes of at least [`MIN_SIZE`], masses of at least
//! [`MIN_MASS`], barcodes, conveyor lengths. A refused item is not added,
//! and the error says which item and why.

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

/// A workpiece's width, depth and height unless given (mm).
pub const DEFAULT_WORKPIECE_SIZE: [f64; 3] = [30.0, 30.0, 30.0];
/// A workpiece's mass unless given (kg).
pub const DEFAULT_WORKPIECE_MASS: f64 = 0.05;
/// The height of a conveyor's belt surface unless given (mm).
pub const DEFAULT_CONVEYOR_HEIGHT: f64 = 100.0;
/// A conveyor's width unless given (mm).
pub const DEFAULT_CONVEYOR_WIDTH: f64 = 80.0;
/// A conveyor's belt speed unless given (mm/s).
pub const DEFAULT_CONVEYOR_SPEED: f64 = 100.0;

/// A box as a description gives it: two opposite corners, in any order.
pub type Corners = [[f64; 3]; 2];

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

impl From<Corners> for Bounds {
    fn from([a, b]: Corners) -> Self {
        Bounds::from_corners(a, b)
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

impl ArmSpec {
    /// The shipped RV-M1 at the origin, facing along x.
    pub fn new(name: impl Into<String>) -> Self {
        ArmSpec {
            name: name.into(),
            base: [0.0; 3],
            yaw: 0.0,
            urdf: None,
        }
    }

    /// A point in cell coordinates in the arm's base frame, the frame of
    /// its `MP` and `PD` commands and `WH` replies: the base is its
    /// origin, turned by the yaw about the vertical axis.
    pub fn to_arm(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let [bx, by, bz] = self.base;
        let [ax, ay] = turned(-self.yaw, [x - bx, y - by]);
        [ax, ay, z - bz]
    }

    /// A point in the arm's base frame in cell coordinates: the inverse
    /// of [`ArmSpec::to_arm`].
    pub fn to_cell(&self, [x, y, z]: [f64; 3]) -> [f64; 3] {
        let [bx, by, bz] = self.base;
        let [dx, dy] = turned(self.yaw, [x, y]);
        [bx + dx, by + dy, bz + z]
    }
}

/// `(x, y)` turned about the origin by `degrees`, counter-clockwise seen
/// from above.
fn turned(degrees: f64, [x, y]: [f64; 2]) -> [f64; 2] {
    let (sin, cos) = degrees.to_radians().sin_cos();
    [x * cos - y * sin, x * sin + y * cos]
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

impl WorkpieceSpec {
    /// A workpiece of the default size and mass whose barcode is its name.
    pub fn new(name: impl Into<String>, at: [f64; 3]) -> Self {
        let name = name.into();
        WorkpieceSpec {
            barcode: name.clone(),
            name,
            size: DEFAULT_WORKPIECE_SIZE,
            mass: DEFAULT_WORKPIECE_MASS,
            at,
        }
    }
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

impl ConveyorSpec {
    /// A belt of the default height, width and speed.
    pub fn new(name: impl Into<String>, from: [f64; 2], to: [f64; 2]) -> Self {
        ConveyorSpec {
            name: name.into(),
            from,
            to,
            height: DEFAULT_CONVEYOR_HEIGHT,
            width: DEFAULT_CONVEYOR_WIDTH,
            speed: DEFAULT_CONVEYOR_SPEED,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixtureKind {
    Table,
    Bin,
    Magazine,
}

impl FixtureKind {
    /// The name of the description term: `table`, `bin` or `magazine`.
    pub fn name(self) -> &'static str {
        match self {
            FixtureKind::Table => "table",
            FixtureKind::Bin => "bin",
            FixtureKind::Magazine => "magazine",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct FixtureSpec {
    pub name: String,
    pub kind: FixtureKind,
    pub corners: Corners,
}

impl FixtureSpec {
    pub fn bounds(&self) -> Bounds {
        self.corners.into()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ReaderSpec {
    pub name: String,
    /// The region in which a workpiece's centre must lie to be read.
    pub field: Corners,
}

impl ReaderSpec {
    pub fn field_bounds(&self) -> Bounds {
        self.field.into()
    }
}

/// A region for critical sections; no physics.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionSpec {
    pub name: String,
    pub corners: Corners,
}

/// A named place; no physics.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaceSpec {
    pub name: String,
    pub at: [f64; 3],
}

/// One term of a description.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Arm(ArmSpec),
    Workpiece(WorkpieceSpec),
    Conveyor(ConveyorSpec),
    Fixture(FixtureSpec),
    Reader(ReaderSpec),
    Region(RegionSpec),
    Place(PlaceSpec),
}

/// The name spaces of a description: a place and a region may share a
/// device's name (the place where workpieces go into bin `bin_a` may be
/// called `bin_a`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameSpace {
    Device,
    Region,
    Place,
}

impl Item {
    pub fn name(&self) -> &str {
        match self {
            Item::Arm(spec) => &spec.name,
            Item::Workpiece(spec) => &spec.name,
            Item::Conveyor(spec) => &spec.name,
            Item::Fixture(spec) => &spec.name,
            Item::Reader(spec) => &spec.name,
            Item::Region(spec) => &spec.name,
            Item::Place(spec) => &spec.name,
        }
    }

    pub fn name_space(&self) -> NameSpace {
        match self {
            Item::Region(_) => NameSpace::Region,
            Item::Place(_) => NameSpace::Place,
            _ => NameSpace::Device,
        }
    }

    /// Every figure of the item, named for an error message.
    fn figures(&self) -> Vec<(&'static str, f64)> {
        let named = |names: [&'static str; 3], values: [f64; 3]| names.into_iter().zip(values);
        let corners = |[a, b]: &Corners| {
            named(["x1", "y1", "z1"], *a)
                .chain(named(["x2", "y2", "z2"], *b))
                .collect::<Vec<_>>()
        };
        match self {
            Item::Arm(spec) => named(["base x", "base y", "base z"], spec.base)
                .chain([("yaw", spec.yaw)])
                .collect(),
            Item::Workpiece(spec) => named(["x", "y", "z"], spec.at)
                .chain(named(["width", "depth", "height"], spec.size))
                .chain([("mass", spec.mass)])
                .collect(),
            Item::Conveyor(spec) => vec![
                ("from x", spec.from[0]),
                ("from y", spec.from[1]),
                ("to x", spec.to[0]),
                ("to y", spec.to[1]),
                ("height", spec.height),
                ("width", spec.width),
                ("speed", spec.speed),
            ],
            Item::Fixture(FixtureSpec { corners: c, .. })
            | Item::Reader(ReaderSpec { field: c, .. })
            | Item::Region(RegionSpec { corners: c, .. }) => corners(c),
            Item::Place(spec) => named(["x", "y", "z"], spec.at).collect(),
        }
    }

    /// The checks of the item's figures beyond their range.
    fn check_shape(&self) -> Result<(), (DescriptionErrorKind, String)> {
        use DescriptionErrorKind::{Malformed, OutOfRange};
        // Not positive is no size at all; positive but thinner than the
        // physics can hold is out of its range.
        let size = |what: &str, value: f64, least: f64, unit: &str| {
            if value <= 0.0 {
                Err((Malformed, format!("the {what} must be positive")))
            } else if value < least {
                Err((OutOfRange, format!("the {what} must be at least {least} {unit}")))
            } else {
                Ok(())
            }
        };
        let extents = |[a, b]: &Corners| {
            ["x", "y", "z"].into_iter().enumerate().try_for_each(|(axis, name)| {
                size(
                    &format!("box's extent along {name}"),
                    (a[axis] - b[axis]).abs(),
                    MIN_SIZE,
                    "mm",
                )
            })
        };
        match self {
            Item::Workpiece(spec) => {
                for (what, value) in ["width", "depth", "height"].into_iter().zip(spec.size) {
                    size(what, value, MIN_SIZE, "mm")?;
                }
                size("mass", spec.mass, MIN_MASS, "kg")?;
                if spec.barcode.is_empty() || spec.barcode.contains('\n') {
                    return Err((Malformed, "a barcode is a non-empty line of text".into()));
                }
                Ok(())
            }
            Item::Conveyor(spec) => {
                size("width", spec.width, MIN_SIZE, "mm")?;
                let length = (spec.from[0] - spec.to[0]).hypot(spec.from[1] - spec.to[1]);
                if length < MIN_SIZE {
                    return Err((OutOfRange, format!("the belt must be at least {MIN_SIZE} mm long")));
                }
                Ok(())
            }
            Item::Fixture(FixtureSpec { corners: c, .. })
            | Item::Reader(ReaderSpec { field: c, .. })
            | Item::Region(RegionSpec { corners: c, .. }) => extents(c),
            Item::Arm(_) | Item::Place(_) => Ok(()),
        }
    }
}

/// Checks that a name is a lower-case letter followed by ASCII letters,
/// digits and underscores; the reason if it is not.
pub fn check_name(name: &str) -> Result<(), String> {
    let mut chars = name.chars();
    if chars.next().is_some_and(char::is_lowercase) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(format!(
            "{name:?} is not a lower-case letter followed by letters, digits and underscores"
        ))
    }
}

/// The items of a cell in the order given.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Description {
    items: Vec<Item>,
}

/// What is wrong with a refused item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DescriptionErrorKind {
    /// The name does not follow the syntax of [`check_name`].
    BadName,
    /// Another item of the same name space has the name.
    NameTaken,
    /// The item describes nothing: a size or mass that is not positive, a
    /// flat box, a barcode that is not a line of text.
    Malformed,
    /// A figure the cell cannot hold: not finite, beyond ±[`MAX_MAGNITUDE`],
    /// or a size, mass or length below the physics' least.
    OutOfRange,
}

/// An item [`Description::push`] refused.
#[derive(Clone, Debug, PartialEq)]
pub struct DescriptionError {
    /// Where the item would have gone, from 0.
    pub index: usize,
    /// The item's name.
    pub name: String,
    pub kind: DescriptionErrorKind,
    pub reason: String,
}

impl fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cell description item {} ({}): {}",
            self.index + 1,
            self.name,
            self.reason
        )
    }
}

impl std::error::Error for DescriptionError {}

/// For each kind of item, a method that gives the items of that kind in
/// the order given.
macro_rules! kinds {
    ($($method:ident: $variant:ident => $spec:ty),* $(,)?) => {
        $(
            #[doc = concat!("The `", stringify!($variant), "` items in the order given.")]
            pub fn $method(&self) -> impl Iterator<Item = &$spec> {
                self.items.iter().filter_map(|item| match item {
                    Item::$variant(spec) => Some(spec),
                    _ => None,
                })
            }
        )*
    };
}

impl Description {
    pub fn new() -> Self {
        Description::default()
    }

    /// Adds `item` after the others if it is valid and its name is free in
    /// its name space.
    /// The description of `items` in order, or the first refusal.
    pub fn from_items(items: impl IntoIterator<Item = Item>) -> Result<Self, DescriptionError> {
        let mut description = Description::new();
        for item in items {
            description.push(item)?;
        }
        Ok(description)
    }

    pub fn push(&mut self, item: Item) -> Result<(), DescriptionError> {
        self.check(&item).map_err(|(kind, reason)| DescriptionError {
            index: self.items.len(),
            name: item.name().to_string(),
            kind,
            reason,
        })?;
        self.items.push(item);
        Ok(())
    }

    fn check(&self, item: &Item) -> Result<(), (DescriptionErrorKind, String)> {
        let name = item.name();
        check_name(name).map_err(|reason| (DescriptionErrorKind::BadName, reason))?;
        let beyond = |value: f64| !value.is_finite() || value.abs() > MAX_MAGNITUDE;
        if let Some((what, value)) = item.figures().into_iter().find(|(_, value)| beyond(*value)) {
            return Err((
                DescriptionErrorKind::OutOfRange,
                format!("{what} {value} is not a number within ±{MAX_MAGNITUDE}"),
            ));
        }
        item.check_shape()?;
        let space = item.name_space();
        if self
            .items
            .iter()
            .any(|other| other.name_space() == space && other.name() == name)
        {
            return Err((
                DescriptionErrorKind::NameTaken,
                format!("the name {name} is used twice"),
            ));
        }
        Ok(())
    }

    /// Every item in the order given.
    pub fn items(&self) -> &[Item] {
        &self.items
    }

    kinds! {
        arms: Arm => ArmSpec,
        workpieces: Workpiece => WorkpieceSpec,
        conveyors: Conveyor => ConveyorSpec,
        fixtures: Fixture => FixtureSpec,
        readers: Reader => ReaderSpec,
        regions: Region => RegionSpec,
        places: Place => PlaceSpec,
    }
}

/// Descriptions one call an item: the shipped cells and the tests.
pub(crate) mod build {
    use super::*;

    pub fn arm(name: &str, base: [f64; 3], yaw: f64) -> Item {
        Item::Arm(ArmSpec {
            base,
            yaw,
            ..ArmSpec::new(name)
        })
    }

    pub fn workpiece(name: &str, at: [f64; 3], barcode: &str) -> Item {
        Item::Workpiece(WorkpieceSpec {
            barcode: barcode.into(),
            ..WorkpieceSpec::new(name, at)
        })
    }

    pub fn conveyor(name: &str, from: [f64; 2], to: [f64; 2], speed: f64) -> Item {
        Item::Conveyor(ConveyorSpec {
            speed,
            ..ConveyorSpec::new(name, from, to)
        })
    }

    fn corners([x1, y1, z1, x2, y2, z2]: [f64; 6]) -> Corners {
        [[x1, y1, z1], [x2, y2, z2]]
    }

    pub fn fixture(kind: FixtureKind, name: &str, box_: [f64; 6]) -> Item {
        Item::Fixture(FixtureSpec {
            name: name.into(),
            kind,
            corners: corners(box_),
        })
    }

    pub fn table(name: &str, box_: [f64; 6]) -> Item {
        fixture(FixtureKind::Table, name, box_)
    }

    pub fn reader(name: &str, field: [f64; 6]) -> Item {
        Item::Reader(ReaderSpec {
            name: name.into(),
            field: corners(field),
        })
    }

    pub fn region(name: &str, box_: [f64; 6]) -> Item {
        Item::Region(RegionSpec {
            name: name.into(),
            corners: corners(box_),
        })
    }

    pub fn place(name: &str, at: [f64; 3]) -> Item {
        Item::Place(PlaceSpec { name: name.into(), at })
    }

    /// The description of `items`, each of which must be accepted.
    #[cfg(test)]
    pub fn description(items: impl IntoIterator<Item = Item>) -> Description {
        Description::from_items(items).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::build::*;
    use super::*;

    fn refusal(items: Vec<Item>) -> DescriptionError {
        let mut description = Description::new();
        for item in items {
            if let Err(error) = description.push(item) {
                return error;
            }
        }
        panic!("every item was accepted");
    }

    #[test]
    fn keeps_every_kind_in_the_order_given() {
        let d = description([
            place("pick", [0.0, 0.0, 100.0]),
            arm("arm1", [0.0; 3], 90.0),
            workpiece("w1", [100.0, 0.0, 115.0], "code 42"),
            conveyor("belt", [-300.0, -300.0], [150.0, -300.0], 100.0),
            fixture(FixtureKind::Bin, "bin_a", [10.0, 10.0, 0.0, 0.0, 0.0, 80.0]),
            reader("r1", [-30.0, -340.0, 100.0, 30.0, -260.0, 160.0]),
            region("zone", [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        ]);
        let names: Vec<&str> = d.items().iter().map(Item::name).collect();
        assert_eq!(names, ["pick", "arm1", "w1", "belt", "bin_a", "r1", "zone"]);
        assert_eq!(d.arms().next().unwrap().yaw, 90.0);
        assert_eq!(d.workpieces().next().unwrap().barcode, "code 42");
        let bin = d.fixtures().next().unwrap();
        assert_eq!(bin.bounds().min, [0.0, 0.0, 0.0]);
        assert_eq!(bin.corners[0], [10.0, 10.0, 0.0], "the corners as given");
        assert_eq!(d.readers().count(), 1);
        assert_eq!(d.places().count() + d.regions().count(), 2);
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let w = WorkpieceSpec::new("w", [0.0; 3]);
        assert_eq!((w.size, w.mass, w.barcode.as_str()), ([30.0; 3], 0.05, "w"));
        let c = ConveyorSpec::new("c", [0.0, 0.0], [1.0, 0.0]);
        assert_eq!((c.height, c.width, c.speed), (100.0, 80.0, 100.0));
        let a = ArmSpec::new("a");
        assert_eq!((a.base, a.yaw, a.urdf), ([0.0; 3], 0.0, None));
    }

    #[test]
    fn errors_name_the_item_and_the_kind() {
        let error = refusal(vec![
            arm("a", [0.0; 3], 0.0),
            table("t", [0.0, 0.0, 0.0, f64::NAN, 1.0, 1.0]),
        ]);
        assert_eq!((error.index, error.name.as_str()), (1, "t"));
        assert_eq!(error.kind, DescriptionErrorKind::OutOfRange);
        assert!(
            error.to_string().starts_with("cell description item 2 (t): x2 NaN"),
            "{error}"
        );
    }

    #[test]
    fn names_are_checked_and_unique_in_their_space() {
        let taken = refusal(vec![
            arm("a", [0.0; 3], 0.0),
            table("a", [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        ]);
        assert_eq!(taken.kind, DescriptionErrorKind::NameTaken);
        for bad in ["Arm", "", "_a", "a-b", "a b", "1a", "aé"] {
            assert_eq!(
                refusal(vec![arm(bad, [0.0; 3], 0.0)]).kind,
                DescriptionErrorKind::BadName,
                "{bad:?}"
            );
        }
        description([
            fixture(FixtureKind::Bin, "bin_a", [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            place("bin_a", [0.0; 3]),
            region("bin_a", [0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
        ]);
        assert_eq!(
            refusal(vec![place("p", [0.0; 3]), place("p", [1.0; 3])]).kind,
            DescriptionErrorKind::NameTaken
        );
    }

    #[test]
    fn figures_sizes_and_barcodes_are_checked() {
        use DescriptionErrorKind::{Malformed, OutOfRange};
        let kind = |item: Item| refusal(vec![item]).kind;
        assert_eq!(kind(arm("a", [1.0e7, 0.0, 0.0], 0.0)), OutOfRange);
        assert_eq!(kind(arm("a", [0.0, 0.0, 0.0], f64::INFINITY)), OutOfRange);
        assert_eq!(kind(place("p", [0.0, f64::NEG_INFINITY, 0.0])), OutOfRange);
        assert_eq!(kind(table("t", [0.0, 0.0, 0.0, 1.0, 1.0, 0.0])), Malformed, "flat");
        assert_eq!(kind(region("r", [0.0, 0.0, 0.0, 1.0, 1.0, 0.05])), OutOfRange, "thin");
        let sized = |size: [f64; 3], mass: f64| {
            Item::Workpiece(WorkpieceSpec {
                size,
                mass,
                ..WorkpieceSpec::new("w", [0.0; 3])
            })
        };
        assert_eq!(kind(sized([0.0, 30.0, 30.0], 0.05)), Malformed);
        assert_eq!(kind(sized([0.01, 30.0, 30.0], 0.05)), OutOfRange);
        assert_eq!(kind(sized([30.0; 3], -1.0)), Malformed);
        assert_eq!(kind(sized([30.0; 3], 1.0e-9)), OutOfRange);
        assert_eq!(kind(workpiece("w", [0.0; 3], "")), Malformed);
        assert_eq!(kind(workpiece("w", [0.0; 3], "two\nlines")), Malformed);
        assert_eq!(kind(conveyor("c", [0.0, 0.0], [0.0, 0.05], 10.0)), OutOfRange, "short");
        let narrow = Item::Conveyor(ConveyorSpec {
            width: 0.0,
            ..ConveyorSpec::new("c", [0.0, 0.0], [100.0, 0.0])
        });
        assert_eq!(kind(narrow), Malformed);
    }

    #[test]
    fn arm_frames_turn_and_shift_both_ways() {
        let Item::Arm(facing_back) = arm("arm2", [700.0, 0.0, 10.0], 180.0) else {
            unreachable!()
        };
        let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|i| (a[i] - b[i]).abs() < 1e-9);
        assert!(close(facing_back.to_arm([350.0, 0.0, 115.0]), [350.0, 0.0, 105.0]));
        assert!(close(facing_back.to_arm([700.0, -330.0, 110.0]), [0.0, 330.0, 100.0]));
        let Item::Arm(turned) = arm("a", [10.0, 20.0, 0.0], 37.0) else {
            unreachable!()
        };
        let point = [123.0, -45.0, 67.0];
        assert!(close(turned.to_cell(turned.to_arm(point)), point));
    }

    #[test]
    fn a_refused_item_is_not_added() {
        let mut d = description([arm("a", [0.0; 3], 0.0)]);
        assert!(d.push(arm("b", [f64::NAN; 3], 0.0)).is_err());
        assert!(d.push(arm("b", [0.0; 3], 0.0)).is_ok());
        assert_eq!(d.items().len(), 2);
    }
}
