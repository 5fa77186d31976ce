//! The cells that ship with PROLoop, by name: what a binding opens for
//! `default` and `two_tables`. docs/cell.md describes them.

use super::description::build::{arm, conveyor, fixture, place, reader, region, table, workpiece};
use super::description::{Description, DescriptionError, FixtureKind};

/// The names of the shipped cells.
pub const SHIPPED: [&str; 2] = ["default", "two_tables"];

/// The shipped cell of that name. Its items are fixed data, which a unit
/// test opens; a refusal would be a defect of this file, reported rather
/// than raised as a panic.
pub fn shipped(name: &str) -> Option<Result<Description, DescriptionError>> {
    match name {
        "default" => Some(default()),
        "two_tables" => Some(two_tables()),
        _ => None,
    }
}

/// arm1 at the origin and arm2 700 mm away facing it, sharing the buffer
/// table between them (critical region `buffer_zone`). A conveyor brings
/// workpieces past the barcode reader to its end at arm1's side (place
/// `pick`); arm1 also reaches the magazine with three workpieces and a
/// table; arm2 reaches three bins.
fn default() -> Result<Description, DescriptionError> {
    Description::from_items([
        arm("arm1", [0.0, 0.0, 0.0], 0.0),
        arm("arm2", [700.0, 0.0, 0.0], 180.0),
        conveyor("conveyor", [-350.0, -300.0], [150.0, -300.0], 100.0),
        reader("reader", [-40.0, -340.0, 100.0, 40.0, -260.0, 160.0]),
        table("buffer", [300.0, -50.0, 0.0, 400.0, 50.0, 100.0]),
        fixture(
            FixtureKind::Magazine,
            "magazine",
            [-230.0, 200.0, 0.0, -70.0, 300.0, 100.0],
        ),
        table("table", [100.0, 200.0, 0.0, 250.0, 350.0, 100.0]),
        fixture(FixtureKind::Bin, "bin_a", [640.0, -390.0, 0.0, 760.0, -270.0, 80.0]),
        fixture(FixtureKind::Bin, "bin_b", [640.0, 270.0, 0.0, 760.0, 390.0, 80.0]),
        fixture(FixtureKind::Bin, "bin_c", [870.0, -290.0, 0.0, 990.0, -170.0, 80.0]),
        workpiece("w1", [-200.0, 250.0, 115.0], "A"),
        workpiece("w2", [-150.0, 250.0, 115.0], "B"),
        workpiece("w3", [-100.0, 250.0, 115.0], "C"),
        region("buffer_zone", [250.0, -100.0, 0.0, 450.0, 100.0, 500.0]),
        place("pick", [135.0, -300.0, 115.0]),
        place("buffer", [350.0, 0.0, 115.0]),
        place("table", [175.0, 275.0, 115.0]),
        place("bin_a", [700.0, -330.0, 110.0]),
        place("bin_b", [700.0, 330.0, 110.0]),
        place("bin_c", [930.0, -230.0, 110.0]),
    ])
}

/// A cell for planning: arm1 at the origin and arm2 500 mm away facing
/// it, with two tables between them that both arms reach, each a critical
/// region, and the space between them a third. No workpieces.
fn two_tables() -> Result<Description, DescriptionError> {
    Description::from_items([
        arm("arm1", [0.0, 0.0, 0.0], 0.0),
        arm("arm2", [500.0, 0.0, 0.0], 180.0),
        table("north_table", [195.0, 130.0, 0.0, 305.0, 240.0, 80.0]),
        table("south_table", [195.0, -240.0, 0.0, 305.0, -130.0, 80.0]),
        region("north_zone", [150.0, 100.0, 0.0, 350.0, 400.0, 600.0]),
        region("south_zone", [150.0, -400.0, 0.0, 350.0, -100.0, 600.0]),
        region("between", [150.0, -100.0, 0.0, 350.0, 100.0, 600.0]),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::{Cell, CellOptions};

    #[test]
    fn every_shipped_cell_opens() {
        for name in SHIPPED {
            let description = shipped(name).unwrap().unwrap();
            assert!(Cell::open(description, &CellOptions::default()).is_ok(), "{name}");
        }
        assert!(shipped("nothing").is_none());
    }

    #[test]
    fn the_default_cell_has_two_arms_and_three_workpieces() {
        let description = shipped("default").unwrap().unwrap();
        assert_eq!(description.arms().count(), 2);
        let barcodes: Vec<&str> = description.workpieces().map(|w| w.barcode.as_str()).collect();
        assert_eq!(barcodes, ["A", "B", "C"]);
    }
}
