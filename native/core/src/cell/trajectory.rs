//! Arm motions as joint-space trajectories: waypoints with their times,
//! linear in between, so that the arm is exactly at the target at the end.

use crate::kinematics::{forward, largest_turn, nearest_solution, normalize_degrees, Geometry, Joints, Pose};
use crate::rvm1::TOP_LINEAR_SPEED;

/// Straight lines are sampled at least this densely (mm).
const STRAIGHT_LINE_STEP: f64 = 5.0;
/// A straight line whose next sample needs a joint to turn further than
/// this (degrees) passes a singularity or a joint limit: the real controller
/// stops there, so the whole move is refused.
const MAX_JOINT_STEP: f64 = 20.0;

#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// (seconds from the start, joint angles), times increasing, first at 0.
    waypoints: Vec<(f64, [f64; 5])>,
}

fn segment_time(from: &[f64; 5], to: &[f64; 5], speeds: &[f64; 5], factor: f64) -> f64 {
    from.iter()
        .zip(to)
        .zip(speeds)
        .map(|((a, b), speed)| (b - a).abs() / (speed * factor))
        .fold(0.0, f64::max)
}

impl Trajectory {
    /// All joints start and stop together; the slowest joint at its top speed
    /// (scaled by `factor`) sets the duration.
    pub fn joint_move(from: [f64; 5], to: [f64; 5], speeds: &[f64; 5], factor: f64) -> Trajectory {
        let duration = segment_time(&from, &to, speeds, factor);
        Trajectory {
            waypoints: vec![(0.0, from), (duration, to)],
        }
    }

    /// The tool centre point moves on the straight line from the current pose
    /// to `target`, pitch and roll turning evenly; every sample is solved with
    /// the backward transformation, choosing the solution nearest the last.
    /// `None` if any sample is out of reach.
    pub fn straight_line(
        geometry: &Geometry,
        from: [f64; 5],
        target: &Pose,
        speeds: &[f64; 5],
        factor: f64,
        min_segments: u32,
    ) -> Option<Trajectory> {
        let start = forward(geometry, &Joints(from));
        let delta = [target.x - start.x, target.y - start.y, target.z - start.z];
        let length = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
        let pitch_turn = normalize_degrees(target.pitch - start.pitch);
        let roll_turn = normalize_degrees(target.roll - start.roll);
        let segments = ((length / STRAIGHT_LINE_STEP).ceil() as u32).max(min_segments).max(1);
        let mut waypoints = vec![(0.0, from)];
        let mut time = 0.0;
        let mut previous = from;
        for index in 1..=segments {
            let s = f64::from(index) / f64::from(segments);
            let sample = Pose::new(
                start.x + s * delta[0],
                start.y + s * delta[1],
                start.z + s * delta[2],
                start.pitch + s * pitch_turn,
                start.roll + s * roll_turn,
            );
            let joints = nearest_solution(geometry, &sample, &previous)?;
            if largest_turn(&joints, &previous) > MAX_JOINT_STEP {
                return None;
            }
            let linear = length / f64::from(segments) / (TOP_LINEAR_SPEED * factor);
            time += segment_time(&previous, &joints, speeds, factor).max(linear);
            waypoints.push((time, joints));
            previous = joints;
        }
        Some(Trajectory { waypoints })
    }

    pub fn duration(&self) -> f64 {
        self.waypoints.last().map_or(0.0, |(time, _)| *time)
    }

    pub fn end(&self) -> [f64; 5] {
        self.waypoints.last().map_or([0.0; 5], |(_, joints)| *joints)
    }

    /// The joint angles `time` seconds after the start.
    pub fn at(&self, time: f64) -> [f64; 5] {
        let after = self.waypoints.partition_point(|(t, _)| *t <= time);
        if after == 0 {
            return self.waypoints.first().map_or([0.0; 5], |(_, j)| *j);
        }
        if after >= self.waypoints.len() {
            return self.end();
        }
        let (t0, a) = self.waypoints[after - 1];
        let (t1, b) = self.waypoints[after];
        let s = if t1 > t0 { (time - t0) / (t1 - t0) } else { 1.0 };
        let mut joints = [0.0; 5];
        for (i, joint) in joints.iter_mut().enumerate() {
            *joint = a[i] + s * (b[i] - a[i]);
        }
        joints
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rvm1::{speed_factor, JOINT_SPEEDS as SPEEDS};

    fn distance(a: &Pose, b: &Pose) -> f64 {
        ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
    }

    #[test]
    fn joint_move_lasts_as_long_as_its_slowest_joint() {
        let trajectory = Trajectory::joint_move([0.0; 5], [60.0, 36.0, 0.0, 0.0, 0.0], &SPEEDS, 1.0);
        assert!((trajectory.duration() - 0.5).abs() < 1e-12);
        assert_eq!(trajectory.at(0.25), [30.0, 18.0, 0.0, 0.0, 0.0]);
        assert_eq!(trajectory.at(9.0), [60.0, 36.0, 0.0, 0.0, 0.0]);
        let slow = Trajectory::joint_move([0.0; 5], [60.0, 36.0, 0.0, 0.0, 0.0], &SPEEDS, speed_factor(0));
        assert!((slow.duration() - 5.0).abs() < 1e-12);
    }

    #[test]
    fn straight_line_ends_within_half_a_millimetre_and_stays_on_the_line() {
        let geometry = Geometry::default();
        let from = nearest_solution(&geometry, &Pose::new(250.0, -100.0, 100.0, -90.0, 0.0), &[0.0; 5]).unwrap();
        let target = Pose::new(300.0, 150.0, 40.0, -90.0, 0.0);
        let trajectory = Trajectory::straight_line(&geometry, from, &target, &SPEEDS, 0.5, 0).unwrap();
        let end = forward(&geometry, &Joints(trajectory.end()));
        assert!(distance(&end, &target) < 0.5);
        let start = forward(&geometry, &Joints(from));
        let direction = [target.x - start.x, target.y - start.y, target.z - start.z];
        let length = (direction.iter().map(|d| d * d).sum::<f64>()).sqrt();
        for step in 0..=100 {
            let pose = forward(
                &geometry,
                &Joints(trajectory.at(trajectory.duration() * f64::from(step) / 100.0)),
            );
            let offset = [pose.x - start.x, pose.y - start.y, pose.z - start.z];
            let along = offset.iter().zip(&direction).map(|(o, d)| o * d).sum::<f64>() / length;
            let off_line = (offset.iter().map(|o| o * o).sum::<f64>() - along * along)
                .max(0.0)
                .sqrt();
            assert!(off_line < 1.0, "step {step}: {off_line} mm off the line");
        }
    }

    #[test]
    fn straight_line_out_of_reach_is_refused() {
        let geometry = Geometry::default();
        let from = nearest_solution(&geometry, &Pose::new(250.0, 0.0, 100.0, -90.0, 0.0), &[0.0; 5]).unwrap();
        let target = Pose::new(900.0, 0.0, 100.0, -90.0, 0.0);
        assert!(Trajectory::straight_line(&geometry, from, &target, &SPEEDS, 1.0, 0).is_none());
    }

    #[test]
    fn more_intermediate_points_make_more_waypoints() {
        let geometry = Geometry::default();
        let from = nearest_solution(&geometry, &Pose::new(250.0, 0.0, 100.0, -90.0, 0.0), &[0.0; 5]).unwrap();
        let target = Pose::new(260.0, 0.0, 100.0, -90.0, 0.0);
        let coarse = Trajectory::straight_line(&geometry, from, &target, &SPEEDS, 1.0, 0).unwrap();
        let fine = Trajectory::straight_line(&geometry, from, &target, &SPEEDS, 1.0, 50).unwrap();
        assert_eq!(coarse.waypoints.len(), 3);
        assert_eq!(fine.waypoints.len(), 51);
    }
}
