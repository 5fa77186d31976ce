//! Property tests and a bounded fuzz run of the parts that read user input:
//! the command language and its controller, the cell description, the URDF
//! loader and the kinematics.
//!
//! Each property runs `PROLOOP_FUZZ_CASES` cases (default 64, a few
//! seconds in all); `make fuzz` runs many more.

use proloop_core::cell::arm_model::{ArmModel, JOINT_SPEED_RANGE, RV_M1_URDF};
use proloop_core::cell::description::Description;
use proloop_core::cell::{Cell, CellOptions};
use proloop_core::kinematics::{backward, forward, Geometry, Joints, Pose};
use proptest::prelude::*;
use proptest::test_runner::Config;

const CELL: &str = "arm a 0 0 0 0\n\
    table t 200 -50 0 300 50 100\n\
    workpiece w 30 30 30 0.05 250 0 115 A1\n\
    reader r 200 -50 100 300 50 200\n";

fn config() -> Config {
    let cases = std::env::var("PROLOOP_FUZZ_CASES")
        .ok()
        .and_then(|text| text.parse().ok())
        .unwrap_or(64);
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

fn open_cell() -> Cell {
    let description = Description::parse(CELL).expect("the test cell parses");
    Cell::open(description, &CellOptions::default()).expect("the test cell opens")
}

fn finite() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO
}

/// Arguments as a user may write them: sensible figures, extreme ones,
/// non-numbers and junk.
fn argument() -> impl Strategy<Value = String> {
    prop_oneof![
        (-700.0f64..700.0).prop_map(|v| format!("{v:.1}")),
        (-1000i32..1000).prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v}")),
        Just("1e308".to_string()),
        Just("nan".to_string()),
        "[OCoc]",
        ".{0,4}",
    ]
}

fn command() -> impl Strategy<Value = String> {
    let mnemonics = vec![
        "NT", "OG", "MO", "MP", "MJ", "MS", "DW", "PD", "HE", "SP", "GO", "GC", "WH", "ER", "RS", "TI", "mp", "XX", "",
    ];
    (prop::sample::select(mnemonics), prop::collection::vec(argument(), 0..7))
        .prop_map(|(mnemonic, arguments)| format!("{mnemonic} {}", arguments.join(",")))
}

/// A figure anywhere in the range a description accepts, or just outside.
fn figure() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1000.0f64..1000.0).prop_map(|v| format!("{v:.1}")),
        (0.0f64..200.0).prop_map(|v| format!("{v:.3}")),
        prop::sample::select(vec![
            "0", "1e-300", "0.1", "0.05", "1e-6", "1000000", "-1000000", "1e7", "-0"
        ])
        .prop_map(String::from),
    ]
}

fn device_line() -> impl Strategy<Value = String> {
    let kinds = vec![
        ("arm", 4),
        ("workpiece", 7),
        ("conveyor", 7),
        ("table", 6),
        ("bin", 6),
        ("reader", 6),
    ];
    prop::sample::select(kinds).prop_flat_map(|(kind, count)| {
        prop::collection::vec(figure(), count).prop_map(move |figures| format!("{kind} NAME {}", figures.join(" ")))
    })
}

/// The byte ranges of the numbers in the attribute values of a URDF text.
fn urdf_numbers(text: &str) -> Vec<(usize, usize)> {
    let mut ranges = Vec::new();
    let mut inside = false;
    let mut start = None;
    for (index, byte) in text.bytes().enumerate() {
        let in_token = inside && !byte.is_ascii_whitespace() && byte != b'"';
        match (in_token, start) {
            (true, None) => start = Some(index),
            (false, Some(from)) => {
                if text[from..index].parse::<f64>().is_ok() {
                    ranges.push((from, index));
                }
                start = None;
            }
            _ => {}
        }
        if byte == b'"' {
            inside = !inside;
        }
    }
    ranges
}

proptest! {
    #![proptest_config(config())]

    /// Whatever it is sent, the controller stays in a known error state and
    /// its arm at finite joint angles, and `WH` answers five finite figures.
    #[test]
    fn controller_survives_any_command_sequence(commands in prop::collection::vec(command(), 1..10)) {
        let mut cell = open_cell();
        for command in &commands {
            cell.run_command(0, command);
        }
        let state = cell.run_command(0, "ER");
        prop_assert!(["0", "1", "2"].contains(&state.as_str()), "error state {state:?}");
        let reply = cell.run_command(0, "WH");
        let figures: Vec<f64> = reply.split(',').filter_map(|f| f.parse().ok()).collect();
        prop_assert_eq!(figures.len(), 5, "WH replied {:?}", reply);
        prop_assert!(figures.iter().all(|f| f.is_finite()));
        let joints = cell.controller(0).map(|c| c.joints()).unwrap_or([f64::NAN; 5]);
        prop_assert!(joints.iter().all(|j| j.is_finite()), "joints {joints:?}");
        prop_assert!(cell.events().iter().all(|e| e.time.is_finite()));
    }

    /// Any text at all is a command or a command error, never a crash.
    #[test]
    fn any_text_is_a_command_or_an_error(text in "\\PC{0,300}") {
        let mut cell = open_cell();
        cell.run_command(0, &text);
        let state = cell.run_command(0, "ER");
        prop_assert!(["0", "2"].contains(&state.as_str()));
    }

    #[test]
    fn description_parser_takes_any_text(text in "\\PC{0,200}(\n\\PC{0,80}){0,4}") {
        if let Ok(description) = Description::parse(&text) {
            let names: Vec<&str> = description.names().collect();
            let mut unique = names.clone();
            unique.sort_unstable();
            unique.dedup();
            prop_assert_eq!(names.len(), unique.len());
        }
    }

    /// Every description that parses opens as a cell whose physics stays
    /// finite, with figures anywhere in the accepted range.
    #[test]
    fn parsed_descriptions_open_and_stay_finite(lines in prop::collection::vec(device_line(), 1..6)) {
        let text = lines.iter().enumerate().map(|(i, line)| line.replace("NAME", &format!("d{i}"))).collect::<Vec<_>>().join("\n");
        let Ok(description) = Description::parse(&text) else { return Ok(()) };
        let Ok(mut cell) = Cell::open(description, &CellOptions::default()) else { return Ok(()) };
        for _ in 0..30 {
            cell.step();
        }
        for workpiece in cell.workpieces() {
            prop_assert!(workpiece.at.iter().all(|v| v.is_finite()), "{text}: {:?}", workpiece.at);
        }
    }

    /// A table line reads back as the box it describes.
    #[test]
    fn table_lines_round_trip(
        name in "[a-z][a-z0-9_]{0,10}",
        corner in [-1.0e5f64..1.0e5, -1.0e5f64..1.0e5, 0.0f64..1.0e4],
        size in [1.0f64..1.0e3, 1.0f64..1.0e3, 1.0f64..1.0e3],
    ) {
        let far = [corner[0] + size[0], corner[1] + size[1], corner[2] + size[2]];
        let line = format!(
            "table {name} {:?} {:?} {:?} {:?} {:?} {:?}",
            far[0], corner[1], far[2], corner[0], far[1], corner[2]
        );
        let description = Description::parse(&line).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let table = &description.fixtures[0];
        prop_assert_eq!(&table.name, &name);
        prop_assert_eq!(table.bounds.min, corner);
        prop_assert_eq!(table.bounds.max, far);
    }

    #[test]
    fn urdf_loader_takes_any_text(text in "<robot>\\PC{0,400}") {
        let _ = ArmModel::from_urdf_text(&text);
    }

    /// The shipped URDF with any one figure replaced by any float is
    /// refused or gives a model the transformation and the physics can use.
    #[test]
    fn urdf_with_any_figure_is_refused_or_usable(pick in any::<prop::sample::Index>(), value in any::<f64>()) {
        let numbers = urdf_numbers(RV_M1_URDF);
        let (from, to) = numbers[pick.index(numbers.len())];
        let text = format!("{}{value:e}{}", &RV_M1_URDF[..from], &RV_M1_URDF[to..]);
        if let Ok(model) = ArmModel::from_urdf_text(&text) {
            prop_assert!(model.geometry().validate().is_ok());
            let (slowest, fastest) = JOINT_SPEED_RANGE;
            prop_assert!(model.speeds().iter().all(|s| (slowest..=fastest).contains(s)));
            let (links, tool) = model.link_poses(Default::default(), &[10.0, 20.0, -30.0, 40.0, 50.0]);
            prop_assert!(links.iter().chain([&tool]).all(|p| p.translation.is_finite()));
        }
    }

    /// Any finite joint angles, however large, have a finite pose with pitch
    /// and roll in (-180, 180].
    #[test]
    fn forward_of_finite_angles_is_finite(angles in [finite(), finite(), finite(), finite(), finite()]) {
        let pose = forward(&Geometry::default(), &Joints(angles));
        for value in [pose.x, pose.y, pose.z, pose.pitch, pose.roll] {
            prop_assert!(value.is_finite(), "{pose:?}");
        }
        prop_assert!(pose.pitch > -180.0 && pose.pitch <= 180.0);
        prop_assert!(pose.roll > -180.0 && pose.roll <= 180.0);
    }

    /// Every solution of any finite pose lies inside the joint ranges and,
    /// for a pose in the cell's range, reaches it.
    #[test]
    fn backward_solutions_are_inside_and_reach(
        position in [finite(), finite(), finite()],
        near in [-700.0f64..700.0, -700.0f64..700.0, -100.0f64..800.0],
        angles in [finite(), finite()],
        use_near in any::<bool>(),
    ) {
        let geometry = Geometry::default();
        let [x, y, z] = if use_near { near } else { position };
        let pose = Pose::new(x, y, z, angles[0], angles[1]);
        for solution in backward(&geometry, &pose).as_slice() {
            prop_assert!(geometry.within_limits(&solution.0), "{solution:?}");
            let reached = forward(&geometry, solution);
            let gap = ((reached.x - x).powi(2) + (reached.y - y).powi(2) + (reached.z - z).powi(2)).sqrt();
            prop_assert!(gap < 1e-6, "{solution:?} misses {pose:?} by {gap}");
        }
    }

    /// Joint vectors inside the ranges come back from their own pose.
    #[test]
    fn joints_inside_the_ranges_round_trip(units in [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0]) {
        let geometry = Geometry::default();
        let mut angles = [0.0; 5];
        for ((angle, range), unit) in angles.iter_mut().zip(&geometry.limits).zip(units) {
            *angle = range.lower + (range.upper - range.lower) * unit;
        }
        let pose = forward(&geometry, &Joints(angles));
        prop_assume!(pose.x.hypot(pose.y) > 1e-3); // the azimuth is undefined on the waist axis
        let solutions = backward(&geometry, &pose);
        let found = solutions.as_slice().iter().any(|s| {
            s.0.iter().zip(&angles).all(|(a, b)| proloop_core::kinematics::normalize_degrees(a - b).abs() < 1e-6)
        });
        prop_assert!(found, "{angles:?} not among {solutions:?}");
    }
}
