//! One arm's drive unit: it executes command strings, keeps the position
//! registers, speed level, gripper and error state, and turns each motion
//! command into a trajectory that the cell plays in simulated time.
//!
//! Error states are those of the RV-M1: 0 none, 1 hardware (here: the arm
//! was stopped by a collision), 2 a command that cannot be executed (bad
//! syntax, an undefined position, a target out of reach or beyond a joint
//! limit). While an error is pending the controller answers only `ER`, `RS`
//! and `WH` and ignores everything else, as the real one does until reset.

use super::command::{parse, Command, Grip};
use super::trajectory::Trajectory;
use crate::kinematics::{forward, nearest_solution, Geometry, Joints, Pose};
use crate::rvm1::{speed_factor, Model, DEFAULT_SPEED, NEST_JOINTS as NEST};
use std::collections::BTreeMap;

pub const NO_ERROR: u8 = 0;
pub const HARDWARE_ERROR: u8 = 1;
pub const COMMAND_ERROR: u8 = 2;

/// What executing a command asks of the cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Done at once.
    None,
    /// Play the trajectory, then set the gripper if asked.
    Move {
        trajectory: Trajectory,
        grip_after: Option<Grip>,
    },
    /// Open or close the gripper (takes [`crate::rvm1::GRIP_TIME`]).
    Grip(Grip),
    /// Let the given number of seconds pass.
    Wait(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The reply line, empty for commands without one.
    pub reply: String,
    pub action: Action,
    /// Why the command set an error state or was ignored.
    pub refusal: Option<String>,
}

impl Outcome {
    fn done(reply: String) -> Self {
        Outcome {
            reply,
            action: Action::None,
            refusal: None,
        }
    }

    fn act(action: Action) -> Self {
        Outcome {
            reply: String::new(),
            action,
            refusal: None,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Controller {
    geometry: Geometry,
    speeds: [f64; 5],
    joints: [f64; 5],
    registers: BTreeMap<u16, Pose>,
    speed: u8,
    gripper: Grip,
    error: u8,
}

/// Formats a pose as `WH` replies it: five numbers with one decimal.
pub fn where_reply(pose: &Pose) -> String {
    let tidy = |value: f64| (value * 10.0).round() / 10.0 + 0.0; // no "-0.0"
    format!(
        "{:.1},{:.1},{:.1},{:.1},{:.1}",
        tidy(pose.x),
        tidy(pose.y),
        tidy(pose.z),
        tidy(pose.pitch),
        tidy(pose.roll)
    )
}

impl Controller {
    /// A nested arm of the given model with the gripper open and no
    /// positions defined.
    pub fn new(model: Model) -> Self {
        Controller {
            geometry: model.geometry,
            speeds: model.joint_speeds,
            joints: NEST,
            registers: BTreeMap::new(),
            speed: DEFAULT_SPEED,
            gripper: Grip::Open,
            error: NO_ERROR,
        }
    }

    pub fn joints(&self) -> [f64; 5] {
        self.joints
    }

    /// The arm's geometry and joint speeds, as its URDF gave them.
    pub fn model(&self) -> Model {
        Model {
            geometry: self.geometry,
            joint_speeds: self.speeds,
        }
    }

    /// Where the cell has driven the arm so far.
    pub fn set_joints(&mut self, joints: [f64; 5]) {
        self.joints = joints;
    }

    pub fn pose(&self) -> Pose {
        forward(&self.geometry, &Joints(self.joints))
    }

    pub fn gripper(&self) -> Grip {
        self.gripper
    }

    pub fn set_gripper(&mut self, grip: Grip) {
        self.gripper = grip;
    }

    pub fn error(&self) -> u8 {
        self.error
    }

    pub fn set_error(&mut self, code: u8) {
        self.error = code;
    }

    pub fn speed(&self) -> u8 {
        self.speed
    }

    /// Parses and executes one command string.
    pub fn execute(&mut self, text: &str) -> Outcome {
        let command = match parse(text) {
            Ok(command) => command,
            Err(reason) => return self.refuse(reason.0),
        };
        if self.error != NO_ERROR && !matches!(command, Command::ErrorRead | Command::Reset | Command::Where) {
            return Outcome {
                reply: String::new(),
                action: Action::None,
                refusal: Some(format!("ignored in error state {}", self.error)),
            };
        }
        match command {
            Command::Nest | Command::Origin => self.joint_move(NEST, None),
            Command::MoveTo { position, grip } => match self.registers.get(&position).copied() {
                Some(pose) => self.move_to_pose(&pose, grip),
                None => self.refuse(format!("position {position} is not defined")),
            },
            Command::MovePose(pose) => self.move_to_pose(&pose, None),
            Command::MoveJoints(turns) => {
                let mut target = self.joints;
                for (joint, turn) in target.iter_mut().zip(turns) {
                    *joint += turn;
                }
                if self.geometry.within_limits(&target) {
                    self.joint_move(target, None)
                } else {
                    self.refuse(format!("MJ beyond a joint limit: {target:?}"))
                }
            }
            Command::MoveStraight { position, points, grip } => match self.registers.get(&position).copied() {
                Some(pose) => self.straight_line(&pose, points, grip),
                None => self.refuse(format!("position {position} is not defined")),
            },
            Command::Draw([dx, dy, dz]) => {
                let here = self.pose();
                let target = Pose::new(here.x + dx, here.y + dy, here.z + dz, here.pitch, here.roll);
                self.straight_line(&target, 0, None)
            }
            Command::Define { position, pose } => {
                self.registers.insert(position, pose);
                Outcome::done(String::new())
            }
            Command::Here(position) => {
                self.registers.insert(position, self.pose());
                Outcome::done(String::new())
            }
            Command::Speed(level) => {
                self.speed = level;
                Outcome::done(String::new())
            }
            Command::Gripper(grip) => Outcome::act(Action::Grip(grip)),
            Command::Where => Outcome::done(where_reply(&self.pose())),
            Command::ErrorRead => Outcome::done(self.error.to_string()),
            Command::Reset => {
                self.error = NO_ERROR;
                Outcome::done(String::new())
            }
            Command::Timer(tenths) => Outcome::act(Action::Wait(f64::from(tenths) / 10.0)),
        }
    }

    /// Sets the command error state and says why.
    pub fn refuse(&mut self, reason: String) -> Outcome {
        self.error = COMMAND_ERROR;
        Outcome {
            reply: String::new(),
            action: Action::None,
            refusal: Some(reason),
        }
    }

    fn joint_move(&mut self, target: [f64; 5], grip_after: Option<Grip>) -> Outcome {
        let trajectory = Trajectory::joint_move(self.joints, target, &self.speeds, speed_factor(self.speed));
        Outcome::act(Action::Move { trajectory, grip_after })
    }

    fn move_to_pose(&mut self, pose: &Pose, grip_after: Option<Grip>) -> Outcome {
        match nearest_solution(&self.geometry, pose, &self.joints) {
            Some(target) => self.joint_move(target, grip_after),
            None => self.refuse(format!("pose out of reach: {pose:?}")),
        }
    }

    fn straight_line(&mut self, pose: &Pose, points: u32, grip_after: Option<Grip>) -> Outcome {
        let factor = speed_factor(self.speed);
        match Trajectory::straight_line(&self.geometry, self.joints, pose, &self.speeds, factor, points + 1) {
            Some(trajectory) => Outcome::act(Action::Move { trajectory, grip_after }),
            None => self.refuse(format!("straight line to {pose:?} leaves the reach")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> Controller {
        Controller::new(Model::SHIPPED)
    }

    /// Executes `text` and plays its motion to the end at once.
    fn run(controller: &mut Controller, text: &str) -> Outcome {
        let outcome = controller.execute(text);
        if let Action::Move { trajectory, .. } = &outcome.action {
            controller.set_joints(trajectory.end());
        }
        outcome
    }

    #[test]
    fn where_replies_one_decimal() {
        let mut c = controller();
        assert_eq!(run(&mut c, "WH").reply, "160.0,0.0,371.0,-90.0,0.0");
        assert_eq!(
            where_reply(&Pose::new(-0.04, 1.25, 2.0, 0.0, 0.0)),
            "0.0,1.3,2.0,0.0,0.0"
        );
    }

    #[test]
    fn move_position_then_where_reports_the_target() {
        let mut c = controller();
        assert_eq!(run(&mut c, "MP 300,100,50,-90,0").refusal, None);
        assert_eq!(run(&mut c, "WH").reply, "300.0,100.0,50.0,-90.0,0.0");
        assert_eq!(run(&mut c, "ER").reply, "0");
    }

    #[test]
    fn registers_define_here_and_move() {
        let mut c = controller();
        run(&mut c, "PD 1,250,-50,80,-90,0");
        run(&mut c, "MO 1");
        assert_eq!(run(&mut c, "WH").reply, "250.0,-50.0,80.0,-90.0,0.0");
        run(&mut c, "DW 0,0,-30");
        run(&mut c, "HE 2");
        run(&mut c, "MO 1");
        run(&mut c, "MS 2");
        assert_eq!(run(&mut c, "WH").reply, "250.0,-50.0,50.0,-90.0,0.0");
    }

    #[test]
    fn speed_level_scales_the_duration() {
        let mut c = controller();
        let duration = |c: &mut Controller| match c.execute("MJ 30,0,0,0,0").action {
            Action::Move { trajectory, .. } => trajectory.duration(),
            other => panic!("{other:?}"),
        };
        run(&mut c, "SP 9");
        let fast = duration(&mut c);
        run(&mut c, "SP 0");
        let slow = duration(&mut c);
        assert!((fast - 0.25).abs() < 1e-9 && (slow - 2.5).abs() < 1e-9);
    }

    #[test]
    fn errors_are_set_read_and_reset() {
        let mut c = controller();
        assert!(run(&mut c, "MP 900,0,0,0,0").refusal.is_some());
        assert_eq!(run(&mut c, "ER").reply, "2");
        let ignored = run(&mut c, "MP 300,0,50,-90,0");
        assert_eq!(ignored.action, Action::None);
        assert!(ignored.refusal.unwrap().contains("ignored"));
        run(&mut c, "RS");
        assert_eq!(run(&mut c, "ER").reply, "0");
        for bad in ["MO 7", "MJ 200,0,0,0,0", "garbage", "MP 1,2", "SP 12", "DW 0,0,900"] {
            run(&mut c, "RS");
            run(&mut c, bad);
            assert_eq!(c.error(), COMMAND_ERROR, "{bad}");
        }
    }

    #[test]
    fn gripper_and_timer_ask_the_cell_to_act() {
        let mut c = controller();
        assert_eq!(c.execute("GC").action, Action::Grip(Grip::Closed));
        assert_eq!(c.execute("TI 15").action, Action::Wait(1.5));
        match c.execute("MO 1,C").action {
            Action::None => assert_eq!(c.error(), COMMAND_ERROR),
            other => panic!("{other:?}"),
        }
    }
}
