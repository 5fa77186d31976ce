//! The simulated working cell: RV-M1 arms with their controllers, fixed
//! equipment, workpieces, conveyors and barcode readers in a Rapier world.
//!
//! Simulated time advances in steps of [`STEP`] and only when asked
//! ([`Cell::step`]): a command that takes time is submitted, then the cell
//! is stepped until it is done. Everything in a step happens in a fixed
//! order (arms in description order, then physics, collisions, completions),
//! so the same sequence of submissions always gives the same events whatever
//! the pace; [`shared::SharedCell`] adds the threads and the pace.

//!
//! The public face is what a binding needs: [`Cell`] with [`CellOptions`]
//! and [`CellError`], the typed [`description`], the [`events`], the
//! [`reader`]'s results and faults, the [`shared`] cell for threads,
//! [`WorkpieceState`], [`ArmState`], [`STEP`] and the limits. The physics,
//! the controllers, the arm models and the trajectories stay inside.

pub(crate) mod arm_model;
pub(crate) mod command;
pub(crate) mod controller;
pub mod description;
pub mod events;
pub mod reader;
pub mod shared;
pub mod shipped;
pub(crate) mod svg;
pub(crate) mod thread_watch;
pub(crate) mod trajectory;
pub(crate) mod world;

use arm_model::ArmModel;
pub use arm_model::{ModelError, JOINT_SPEED_RANGE};
pub use command::Grip;
use controller::{Action, Controller, HARDWARE_ERROR};
use description::{Description, DescriptionError, Item, WorkpieceSpec};
use events::{Event, EventKind};
use reader::{Faults, ReadResult, Reader};
use std::collections::HashMap;
use std::fmt;
use std::io::{LineWriter, Write};
use std::path::PathBuf;
use trajectory::Trajectory;
use world::World;
pub use world::{WorkpieceState, STEP};

/// A length or a time as the bindings answer it: rounded to a millionth
/// (a micrometre, a microsecond), as a float; figures beyond a billion
/// are left as they are, where rounding would overflow.
pub fn rounded(value: f64) -> f64 {
    if value.abs() < 1e9 {
        (value * 1e6).round() / 1e6 + 0.0
    } else {
        value
    }
}

/// Tool paths keep at most this many points per arm.
const MAX_PATH_POINTS: usize = 50_000;
/// A tool path records a new point after the tool moved this far (mm).
const PATH_RESOLUTION: f64 = 2.0;
/// The longest command line a controller takes (bytes); a longer one is a
/// command error, and its event keeps only [`COMMAND_SHOWN`] bytes of it.
pub const MAX_COMMAND_BYTES: usize = 255;
const COMMAND_SHOWN: usize = 40;
/// The cell keeps at least this many of the latest events by default.
pub const DEFAULT_EVENT_LOG: usize = 50_000;
/// The range of [`CellOptions::event_log`].
pub const EVENT_LOG_RANGE: (usize, usize) = (100, 10_000_000);

#[derive(Clone, Debug)]
pub struct CellOptions {
    /// Seed of the readers' fault injection.
    pub seed: u64,
    /// Write every event to this file as a JSON line.
    pub trace: Option<PathBuf>,
    /// How many of the latest events [`Cell::events`] keeps at least; the
    /// trace file has them all.
    pub event_log: usize,
}

impl Default for CellOptions {
    fn default() -> Self {
        CellOptions {
            seed: 0,
            trace: None,
            event_log: DEFAULT_EVENT_LOG,
        }
    }
}

#[derive(Debug)]
pub enum CellError {
    Description(DescriptionError),
    Model {
        arm: String,
        error: ModelError,
    },
    Trace(std::io::Error),
    /// No device of this kind has the name.
    UnknownDevice {
        kind: &'static str,
        name: String,
    },
    /// A figure outside its domain, named as in the Prolog error term.
    Domain {
        domain: &'static str,
        reason: String,
    },
}

impl fmt::Display for CellError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CellError::Description(error) => error.fmt(f),
            CellError::Model { arm, error } => write!(f, "{arm}: {error}"),
            CellError::Trace(error) => write!(f, "trace file: {error}"),
            CellError::UnknownDevice { kind, name } => write!(f, "no {kind} named {name}"),
            CellError::Domain { reason, .. } => f.write_str(reason),
        }
    }
}

impl std::error::Error for CellError {}

/// What an arm is doing.
struct Activity {
    ticket: u64,
    command: String,
    start: f64,
    work: Work,
}

enum Work {
    Move {
        trajectory: Trajectory,
        grip_after: Option<Grip>,
    },
    Grip(Grip),
    Wait(f64),
}

impl Activity {
    fn end(&self) -> f64 {
        self.start
            + match &self.work {
                Work::Move { trajectory, .. } => trajectory.duration(),
                Work::Grip(_) => crate::rvm1::GRIP_TIME,
                Work::Wait(seconds) => *seconds,
            }
    }
}

struct Arm {
    name: String,
    controller: Controller,
    activity: Option<Activity>,
    path: Vec<[f64; 3]>,
}

/// An arm as its controller knows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmState {
    /// Joint angles in degrees: waist, shoulder, elbow, pitch, roll.
    pub joints: [f64; 5],
    /// The tool pose in the arm's base frame.
    pub pose: crate::kinematics::Pose,
    pub gripper: Grip,
    /// The error state: 0 none, 1 a collision, 2 a command error.
    pub error: u8,
    /// The speed level, 0..9.
    pub speed: u8,
    /// True while the arm executes a command.
    pub busy: bool,
}

/// The answer to a submitted command.
#[derive(Clone, Debug, PartialEq)]
pub enum Submission {
    /// Executed at once, with this reply.
    Done(String),
    /// Takes time: step until [`Cell::take_reply`] has the ticket's reply.
    Pending(u64),
}

pub struct Cell {
    description: Description,
    steps: u64,
    world: World,
    arms: Vec<Arm>,
    readers: Vec<Reader>,
    events: Vec<Event>,
    /// How many events were dropped from the front of `events`.
    events_dropped: u64,
    event_log: usize,
    trace: Option<LineWriter<std::fs::File>>,
    next_ticket: u64,
    replies: HashMap<u64, String>,
}

impl Cell {
    pub fn open(description: Description, options: &CellOptions) -> Result<Cell, CellError> {
        let (fewest, most) = EVENT_LOG_RANGE;
        if !(fewest..=most).contains(&options.event_log) {
            return Err(CellError::Domain {
                domain: "cell_event_log",
                reason: format!(
                    "the event log keeps {fewest} to {most} events, not {}",
                    options.event_log
                ),
            });
        }
        let mut models = Vec::new();
        for arm in description.arms() {
            let model = match &arm.urdf {
                Some(path) => ArmModel::from_urdf_file(path),
                None => ArmModel::rv_m1(),
            };
            models.push(model.map_err(|error| CellError::Model {
                arm: arm.name.clone(),
                error,
            })?);
        }
        let arms = description
            .arms()
            .zip(&models)
            .map(|(spec, model)| Arm {
                name: spec.name.clone(),
                controller: Controller::new(model.model()),
                activity: None,
                path: Vec::new(),
            })
            .collect();
        let readers = description
            .readers()
            .enumerate()
            .map(|(index, spec)| {
                Reader::new(
                    spec.name.clone(),
                    spec.field_bounds(),
                    options.seed.wrapping_add(index as u64),
                )
            })
            .collect();
        let trace = match &options.trace {
            Some(path) => Some(LineWriter::new(std::fs::File::create(path).map_err(CellError::Trace)?)),
            None => None,
        };
        let world = World::new(&description, models);
        let mut cell = Cell {
            description,
            steps: 0,
            world,
            arms,
            readers,
            events: Vec::new(),
            events_dropped: 0,
            event_log: options.event_log,
            trace,
            next_ticket: 1,
            replies: HashMap::new(),
        };
        for index in 0..cell.arms.len() {
            cell.record_path(index);
        }
        Ok(cell)
    }

    /// Simulated seconds since opening.
    pub fn time(&self) -> f64 {
        self.steps as f64 * STEP
    }

    pub fn arm_names(&self) -> Vec<&str> {
        self.arms.iter().map(|a| a.name.as_str()).collect()
    }

    pub fn arm_index(&self, name: &str) -> Result<usize, CellError> {
        self.arms
            .iter()
            .position(|a| a.name == name)
            .ok_or_else(|| CellError::UnknownDevice {
                kind: "arm",
                name: name.to_string(),
            })
    }

    pub fn is_busy(&self, arm: usize) -> bool {
        self.arms.get(arm).is_some_and(|a| a.activity.is_some())
    }

    pub(crate) fn controller(&self, arm: usize) -> Option<&Controller> {
        self.arms.get(arm).map(|a| &a.controller)
    }

    /// What an arm's controller knows about it now.
    pub fn arm_state(&self, arm: usize) -> Option<ArmState> {
        let controller = self.controller(arm)?;
        Some(ArmState {
            joints: controller.joints(),
            pose: controller.pose(),
            gripper: controller.gripper(),
            error: controller.error(),
            speed: controller.speed(),
            busy: self.is_busy(arm),
        })
    }

    /// The description the cell was opened with, and the workpieces added
    /// since, in that order.
    pub fn description(&self) -> &Description {
        &self.description
    }

    /// The geometry and joint speeds of an arm, from its URDF.
    pub fn arm_model(&self, arm: usize) -> Option<crate::rvm1::Model> {
        self.controller(arm).map(Controller::model)
    }

    /// The latest events, oldest first: at least the last
    /// [`CellOptions::event_log`] of them, fewer only if fewer happened.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// How many events happened before the first one [`Cell::events`] has.
    pub fn events_dropped(&self) -> u64 {
        self.events_dropped
    }

    /// The events from number `from` on, counting every event the cell
    /// recorded from 0, and, when the log no longer keeps some of those,
    /// how many are gone with the time of the first event it keeps (the
    /// cell's time when it keeps none).
    pub fn events_from(&self, from: u64) -> (&[Event], Option<(f64, u64)>) {
        let dropped = self.events_dropped;
        let kept = self.events.len();
        let start = usize::try_from(from.saturating_sub(dropped)).map_or(kept, |start| start.min(kept));
        let discarded = (from < dropped).then(|| {
            let time = self.events.first().map_or(self.time(), |event| event.time);
            (time, dropped - from)
        });
        (&self.events[start..], discarded)
    }

    fn record(&mut self, kind: EventKind) {
        let event = Event {
            time: self.time(),
            kind,
        };
        if let Some(trace) = &mut self.trace {
            // A failing trace file must not stop the cell; the events stay
            // available from `events`.
            let _ = writeln!(trace, "{}", event.json_line());
        }
        // Dropping half a window at a time keeps the log contiguous and the
        // cost per event constant, however long the cell runs.
        if self.events.len() >= 2 * self.event_log {
            let excess = self.events.len() - self.event_log;
            self.events.drain(..excess);
            self.events_dropped += excess as u64;
        }
        self.events.push(event);
    }

    /// Hands a command string to an idle arm's controller. A busy or
    /// unknown arm executes nothing and gives `Done("")`: callers wait until
    /// [`Cell::is_busy`] is false.
    pub fn submit(&mut self, arm: usize, text: &str) -> Submission {
        if self.is_busy(arm) || arm >= self.arms.len() {
            return Submission::Done(String::new());
        }
        let name = self.arms[arm].name.clone();
        let outcome = if text.len() > MAX_COMMAND_BYTES {
            self.arms[arm].controller.refuse(format!(
                "command of {} bytes is longer than {MAX_COMMAND_BYTES}",
                text.len()
            ))
        } else {
            self.arms[arm].controller.execute(text)
        };
        if let Some(reason) = outcome.refusal {
            let code = self.arms[arm].controller.error();
            self.record(EventKind::Refused {
                arm: name,
                command: shown_command(text),
                code,
                reason,
            });
            return Submission::Done(outcome.reply);
        }
        let work = match outcome.action {
            Action::None => {
                self.record(EventKind::Finished {
                    arm: name,
                    command: text.to_string(),
                    reply: outcome.reply.clone(),
                });
                return Submission::Done(outcome.reply);
            }
            Action::Move { trajectory, grip_after } => Work::Move { trajectory, grip_after },
            Action::Grip(grip) => Work::Grip(grip),
            Action::Wait(seconds) => Work::Wait(seconds),
        };
        let ticket = self.next_ticket;
        self.next_ticket += 1;
        self.arms[arm].activity = Some(Activity {
            ticket,
            command: text.to_string(),
            start: self.time(),
            work,
        });
        self.record(EventKind::Started {
            arm: name,
            command: text.to_string(),
        });
        Submission::Pending(ticket)
    }

    /// True once a ticket's command is done and its reply not yet taken.
    pub fn has_reply(&self, ticket: u64) -> bool {
        self.replies.contains_key(&ticket)
    }

    /// The reply of a finished ticket (once).
    pub fn take_reply(&mut self, ticket: u64) -> Option<String> {
        self.replies.remove(&ticket)
    }

    /// Stops what an arm is doing where it is; its waiting command replies "".
    pub fn stop(&mut self, arm: usize) {
        let Some(activity) = self.arms.get_mut(arm).and_then(|a| a.activity.take()) else {
            return;
        };
        self.replies.insert(activity.ticket, String::new());
        let name = self.arms[arm].name.clone();
        self.record(EventKind::Stopped {
            arm: name,
            command: activity.command,
        });
    }

    /// Forgets a ticket's reply nobody will take.
    pub fn drop_ticket(&mut self, ticket: u64) {
        self.replies.remove(&ticket);
    }

    /// Advances simulated time by one step.
    pub fn step(&mut self) {
        self.steps += 1;
        let now = self.time();
        for index in 0..self.arms.len() {
            let arm = &mut self.arms[index];
            if let Some(Activity {
                start,
                work: Work::Move { trajectory, .. },
                ..
            }) = &arm.activity
            {
                let joints = trajectory.at(now - start);
                arm.controller.set_joints(joints);
                self.world.set_arm(index, &joints);
            }
        }
        for contact in self.world.step() {
            self.record(EventKind::Collision {
                first: contact.first,
                second: contact.second,
                at: contact.at,
            });
            for arm in contact.arms {
                self.arms[arm].controller.set_error(HARDWARE_ERROR);
                self.stop(arm);
            }
        }
        for index in 0..self.arms.len() {
            let done = self.arms[index]
                .activity
                .as_ref()
                .is_some_and(|a| a.end() <= now + 1e-9);
            if done {
                self.finish(index);
            }
            self.record_path(index);
        }
    }

    fn finish(&mut self, arm: usize) {
        let Some(activity) = self.arms[arm].activity.take() else {
            return;
        };
        let grip = match activity.work {
            Work::Move { grip_after, .. } => grip_after,
            Work::Grip(grip) => Some(grip),
            Work::Wait(_) => None,
        };
        if let Some(grip) = grip {
            self.set_gripper(arm, grip);
        }
        self.replies.insert(activity.ticket, String::new());
        let name = self.arms[arm].name.clone();
        self.record(EventKind::Finished {
            arm: name,
            command: activity.command,
            reply: String::new(),
        });
    }

    fn set_gripper(&mut self, arm: usize, grip: Grip) {
        self.arms[arm].controller.set_gripper(grip);
        let taken = match grip {
            Grip::Closed => self.world.grip(arm).map(|w| (w, true)),
            Grip::Open => self.world.release(arm).map(|w| (w, false)),
        };
        if let Some((workpiece, gripped)) = taken {
            let arm = self.arms[arm].name.clone();
            let workpiece = self.world.workpiece_name(workpiece).to_string();
            self.record(if gripped {
                EventKind::Gripped { arm, workpiece }
            } else {
                EventKind::Released { arm, workpiece }
            });
        }
    }

    fn record_path(&mut self, arm: usize) {
        let point = self.world.tool_point(arm);
        let path = &mut self.arms[arm].path;
        let moved = path.last().is_none_or(|last| {
            (0..3).map(|axis| (last[axis] - point[axis]).powi(2)).sum::<f64>() >= PATH_RESOLUTION * PATH_RESOLUTION
        });
        if moved && path.len() < MAX_PATH_POINTS {
            path.push(point);
        }
    }

    /// Executes a command to its end, stepping as needed; the reply.
    pub fn run_command(&mut self, arm: usize, text: &str) -> String {
        while self.is_busy(arm) {
            self.step();
        }
        match self.submit(arm, text) {
            Submission::Done(reply) => reply,
            Submission::Pending(ticket) => loop {
                if let Some(reply) = self.take_reply(ticket) {
                    break reply;
                }
                self.step();
            },
        }
    }

    /// Lets `seconds` of simulated time pass.
    pub fn advance(&mut self, seconds: f64) {
        for _ in 0..(seconds / STEP).round().max(0.0) as u64 {
            self.step();
        }
    }

    fn reader_index(&self, name: &str) -> Result<usize, CellError> {
        self.readers
            .iter()
            .position(|r| r.name == name)
            .ok_or_else(|| CellError::UnknownDevice {
                kind: "reader",
                name: name.to_string(),
            })
    }

    pub fn read_barcode(&mut self, reader: &str) -> Result<ReadResult, CellError> {
        let index = self.reader_index(reader)?;
        let label = self.world.label_in(&self.readers[index].field);
        let result = self.readers[index].read(label.as_deref());
        self.record(EventKind::Read {
            reader: reader.to_string(),
            result: result.clone(),
        });
        Ok(result)
    }

    pub fn set_reader_faults(&mut self, reader: &str, faults: Faults) -> Result<(), CellError> {
        let index = self.reader_index(reader)?;
        self.readers[index].set_faults(faults);
        Ok(())
    }

    pub fn workpieces(&self) -> Vec<WorkpieceState> {
        self.world.workpieces()
    }

    /// Adds a workpiece, checked as [`Description::push`] checks an item.
    pub fn add_workpiece(&mut self, spec: WorkpieceSpec) -> Result<(), CellError> {
        self.description
            .push(Item::Workpiece(spec.clone()))
            .map_err(CellError::Description)?;
        self.world.add_workpiece(&spec);
        self.record(EventKind::Added { workpiece: spec.name });
        Ok(())
    }

    pub fn set_conveyor_speed(&mut self, name: &str, speed: f64) -> Result<(), CellError> {
        if !(speed.abs() <= description::MAX_MAGNITUDE) {
            return Err(CellError::Domain {
                domain: "conveyor_speed",
                reason: format!(
                    "a belt speed is a finite number of mm/s within ±{}",
                    description::MAX_MAGNITUDE
                ),
            });
        }
        if self.world.set_conveyor_speed(name, speed) {
            Ok(())
        } else {
            Err(CellError::UnknownDevice {
                kind: "conveyor",
                name: name.to_string(),
            })
        }
    }

    pub fn conveyor_speed(&self, name: &str) -> Result<f64, CellError> {
        self.world.conveyor_speed(name).ok_or_else(|| CellError::UnknownDevice {
            kind: "conveyor",
            name: name.to_string(),
        })
    }

    /// The cell from above and from the side, with tool paths and collisions.
    pub fn views_svg(&self) -> String {
        let paths: Vec<(&str, &[[f64; 3]])> = self.arms.iter().map(|a| (a.name.as_str(), a.path.as_slice())).collect();
        svg::cell_views(&self.description, &paths, &self.events)
    }

    /// What each arm did over time.
    pub fn timeline_svg(&self) -> String {
        svg::timeline(&self.arm_names(), &self.events, self.time())
    }
}

/// A command as an event keeps it: whole if it is a command line at all,
/// else its start, cut at a character boundary.
fn shown_command(text: &str) -> String {
    if text.len() <= MAX_COMMAND_BYTES {
        return text.to_string();
    }
    let mut end = COMMAND_SHOWN;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}...", &text[..end])
}

impl Drop for Cell {
    fn drop(&mut self) {
        if let Some(trace) = &mut self.trace {
            let _ = trace.flush();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use description::build::{arm, conveyor, description, reader, table, workpiece};

    fn two_arms() -> Description {
        description([
            arm("arm1", [0.0; 3], 0.0),
            arm("arm2", [700.0, 0.0, 0.0], 180.0),
            table("buffer", [300.0, -50.0, 0.0, 400.0, 50.0, 100.0]),
            workpiece("w1", [350.0, 0.0, 115.0], "A1"),
            reader("r1", [300.0, -50.0, 100.0, 400.0, 50.0, 200.0]),
        ])
    }

    fn cell(description: Description) -> Cell {
        Cell::open(description, &CellOptions::default()).unwrap()
    }

    #[test]
    fn figures_are_rounded_to_a_millionth() {
        assert_eq!(rounded(0.30000000000000004), 0.3);
        assert_eq!(rounded(2.0), 2.0);
        assert_eq!(rounded(249.99998474121094), 249.999985);
        assert_eq!(rounded(-0.0000001).to_bits(), 0.0f64.to_bits(), "no negative zero");
        assert_eq!(rounded(1.0e300), 1.0e300);
    }

    fn kinds(cell: &Cell) -> Vec<&'static str> {
        cell.events().iter().map(|e| e.kind.name()).collect()
    }

    #[test]
    fn commands_take_simulated_time() {
        let mut c = cell(two_arms());
        assert_eq!(c.run_command(0, "SP 9"), "");
        assert_eq!(c.time(), 0.0);
        c.run_command(0, "MJ 30,0,0,0,0");
        assert!((c.time() - 0.25).abs() < STEP + 1e-9, "{}", c.time());
        c.run_command(0, "TI 10");
        assert!((c.time() - 1.25).abs() < 2.0 * STEP + 1e-9);
        assert_eq!(
            c.run_command(0, "WH"),
            controller::where_reply(&c.arm_state(0).unwrap().pose)
        );
    }

    #[test]
    fn pick_and_place_moves_the_workpiece() {
        let mut c = cell(two_arms());
        c.advance(0.5);
        for command in [
            "SP 9",
            "MP 350,0,160,-90,0",
            "GO",
            "PD 1,350,0,115,-90,0",
            "MS 1",
            "GC",
            "DW 0,0,60",
            "MP 250,-150,40,-90,0",
            "GO",
        ] {
            c.run_command(0, command);
            assert_eq!(c.arm_state(0).unwrap().error, 0, "{command}");
        }
        c.advance(1.0);
        let at = c.workpieces()[0].at;
        assert!(
            (at[0] - 250.0).abs() < 1.0 && (at[1] + 150.0).abs() < 1.0 && (at[2] - 15.0).abs() < 1.5,
            "{at:?}"
        );
        assert!(kinds(&c).contains(&"gripped") && kinds(&c).contains(&"released"));
        assert_eq!(c.run_command(0, "ER"), "0");
    }

    #[test]
    fn collision_stops_both_arms_with_error_one() {
        let mut c = cell(two_arms());
        c.run_command(0, "SP 9");
        c.run_command(1, "SP 9");
        // arm1 reaches over the buffer towards arm2, then arm2 towards arm1.
        let first = c.submit(0, "MJ 0,-80,70,0,0");
        let second = c.submit(1, "MJ 0,-80,70,0,0");
        assert!(matches!(first, Submission::Pending(_)) && matches!(second, Submission::Pending(_)));
        while c.is_busy(0) || c.is_busy(1) {
            c.step();
        }
        let collisions: Vec<_> = c
            .events()
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Collision { .. }))
            .collect();
        assert!(!collisions.is_empty(), "{:?}", c.events());
        assert!(
            collisions.iter().all(|e| e.time == collisions[0].time),
            "both arms stop at the first contact"
        );
        assert_eq!(c.run_command(0, "ER"), "1");
        assert_eq!(c.run_command(1, "ER"), "1");
        assert_eq!(c.run_command(0, "MJ 0,10,0,0,0"), "");
        assert_eq!(kinds(&c).last(), Some(&"refused"));
        c.run_command(0, "RS");
        assert_eq!(c.run_command(0, "ER"), "0");
    }

    #[test]
    fn same_submissions_give_the_same_events() {
        let run = || {
            let mut c = cell(two_arms());
            c.submit(0, "MP 350,0,200,-90,0");
            c.advance(0.3);
            c.submit(1, "MP 350,0,200,-90,0");
            c.advance(5.0);
            c.events().to_vec()
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn reader_sees_the_workpiece_in_its_field() {
        let mut c = cell(two_arms());
        c.advance(0.5);
        assert_eq!(c.read_barcode("r1").unwrap(), ReadResult::Code("A1".into()));
        c.set_reader_faults("r1", Faults::script([reader::ScriptedRead::SystemError(1)]).unwrap())
            .unwrap();
        assert!(matches!(
            c.read_barcode("r1").unwrap(),
            ReadResult::SystemError { code: 1, .. }
        ));
        assert!(c.read_barcode("nothing").is_err());
    }

    #[test]
    fn workpieces_can_be_added_once() {
        let mut c = cell(two_arms());
        let w2 = || WorkpieceSpec::new("w2", [350.0, 0.0, 300.0]);
        c.add_workpiece(w2()).unwrap();
        assert!(matches!(c.add_workpiece(w2()), Err(CellError::Description(_))));
        let buffer = WorkpieceSpec::new("buffer", [0.0, 0.0, 300.0]);
        assert!(c.add_workpiece(buffer).is_err(), "a device's name");
        let flat = WorkpieceSpec {
            size: [30.0, 30.0, 0.0],
            ..WorkpieceSpec::new("w3", [0.0; 3])
        };
        assert!(c.add_workpiece(flat).is_err());
        assert_eq!(c.workpieces().len(), 2);
        assert_eq!(c.description().items().last().map(Item::name), Some("w2"));
        assert_eq!(kinds(&c).last(), Some(&"added"));
    }

    #[test]
    fn arm_state_is_the_controllers() {
        let mut c = cell(two_arms());
        c.run_command(1, "SP 7");
        c.run_command(1, "GC");
        let state = c.arm_state(1).unwrap();
        assert_eq!(state.joints, [0.0, 90.0, -90.0, -90.0, 0.0]);
        assert_eq!(
            (state.gripper, state.error, state.speed, state.busy),
            (Grip::Closed, 0, 7, false)
        );
        assert!((state.pose.x - 160.0).abs() < 1e-6 && (state.pose.z - 371.0).abs() < 1e-6);
        assert!(c.arm_state(2).is_none());
    }

    #[test]
    fn overlong_commands_are_a_command_error_kept_short() {
        let mut c = cell(two_arms());
        let long = format!("MP 100,0,300{}", " ".repeat(1_000_000));
        assert_eq!(c.run_command(0, &long), "");
        assert_eq!(c.run_command(0, "ER"), "2");
        let refused = c.events().iter().find_map(|e| match &e.kind {
            EventKind::Refused { command, .. } => Some(command.clone()),
            _ => None,
        });
        assert!(refused.is_some_and(|command| command.len() <= COMMAND_SHOWN + 3));
    }

    #[test]
    fn the_event_log_stays_bounded_and_counts_what_it_dropped() {
        let options = CellOptions {
            event_log: 100,
            ..CellOptions::default()
        };
        let mut c = Cell::open(two_arms(), &options).unwrap();
        for _ in 0..1_000 {
            c.run_command(0, "WH");
        }
        assert!(c.events().len() >= 100 && c.events().len() <= 200);
        assert_eq!(c.events_dropped() + c.events().len() as u64, 1_000);
        let (latest, none_gone) = c.events_from(999);
        assert_eq!((latest.len(), none_gone), (1, None));
        let (all_kept, gone) = c.events_from(0);
        assert_eq!(all_kept.len(), c.events().len());
        assert_eq!(gone, Some((all_kept[0].time, c.events_dropped())));
        assert!(c.events_from(u64::MAX).0.is_empty());
        let too_small = CellOptions {
            event_log: 1,
            ..CellOptions::default()
        };
        assert!(Cell::open(two_arms(), &too_small).is_err());
    }

    #[test]
    fn conveyor_speeds_must_be_finite_and_bounded() {
        let mut c = cell(description([conveyor("belt", [0.0, 0.0], [1000.0, 0.0], 50.0)]));
        assert!(c.set_conveyor_speed("belt", f64::NAN).is_err());
        assert!(c.set_conveyor_speed("belt", 1.0e300).is_err());
        assert!(c.set_conveyor_speed("belt", -20.0).is_ok());
        assert_eq!(c.conveyor_speed("belt").unwrap(), -20.0);
    }

    #[test]
    fn trace_has_one_json_line_per_event() {
        let path = std::env::temp_dir().join(format!("proloop-trace-{}.jsonl", std::process::id()));
        let options = CellOptions {
            trace: Some(path.clone()),
            ..CellOptions::default()
        };
        let mut c = Cell::open(two_arms(), &options).unwrap();
        c.run_command(0, "MJ 10,0,0,0,0");
        c.run_command(0, "WH");
        let count = c.events().len();
        drop(c);
        let text = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert_eq!(text.lines().count(), count);
        assert!(text.lines().all(|l| l.starts_with("{\"time\":") && l.ends_with('}')));
    }
}
