//! Backward transformation (inverse kinematics) in closed form.
//!
//! The waist angle follows from the target's azimuth, either facing it
//! ("front") or turned by 180° with the arm reaching back over the waist axis
//! ("over the top"). In the arm plane the wrist pitch axis is found by stepping
//! back along the tool axis, and the shoulder–elbow triangle gives the elbow
//! "up" or "down". That makes at most four candidates; those inside the joint
//! ranges are the solutions, in the order front before over the top and
//! elbow up before elbow down.

use super::{normalize_degrees, Geometry, Joints, Pose};
use std::convert::Infallible;
use std::ops::ControlFlow;

/// The solutions of one pose, preferred first (at most four, no allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solutions {
    count: usize,
    items: [Joints; 4],
}

impl Solutions {
    fn empty() -> Self {
        Solutions {
            count: 0,
            items: [Joints([0.0; 5]); 4],
        }
    }

    fn push(&mut self, joints: Joints) {
        self.items[self.count] = joints;
        self.count += 1;
    }

    pub fn as_slice(&self) -> &[Joints] {
        &self.items[..self.count]
    }

    pub fn preferred(&self) -> Option<Joints> {
        self.as_slice().first().copied()
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    pub fn len(&self) -> usize {
        self.count
    }
}

/// Every joint vector inside the limits that puts the tool at `pose`.
pub fn backward(geometry: &Geometry, pose: &Pose) -> Solutions {
    let mut solutions = Solutions::empty();
    let ControlFlow::Continue(()) = each_solution(geometry, pose, |candidate| {
        if !solutions.as_slice().contains(&candidate) {
            solutions.push(candidate);
        }
        ControlFlow::<Infallible>::Continue(())
    });
    solutions
}

/// The first of the solutions of [`backward`], found without looking for
/// the others; `None` if the pose is out of reach.
pub fn preferred_solution(geometry: &Geometry, pose: &Pose) -> Option<Joints> {
    match each_solution(geometry, pose, ControlFlow::Break) {
        ControlFlow::Break(joints) => Some(joints),
        ControlFlow::Continue(()) => None,
    }
}

/// Calls `found` with each candidate inside the limits, preferred first,
/// until it breaks.
fn each_solution<B>(
    geometry: &Geometry,
    pose: &Pose,
    mut found: impl FnMut(Joints) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let azimuth = pose.y.atan2(pose.x).to_degrees();
    let radial = (pose.x * pose.x + pose.y * pose.y).sqrt();
    // Pitch and roll are reduced first so that huge angles stay exact.
    let (pitch, roll) = (normalize_degrees(pose.pitch), normalize_degrees(pose.roll));
    let (sin_pitch, cos_pitch) = pitch.to_radians().sin_cos();
    // Facing the target, the plane pitch is the pose pitch; reaching over the
    // top the tool direction is mirrored in the arm plane (same sine, negated
    // cosine) and the hand rolls half a turn (see `forward`).
    let facings = [
        (azimuth, radial, pitch, cos_pitch, roll),
        (azimuth + 180.0, -radial, 180.0 - pitch, -cos_pitch, roll - 180.0),
    ];
    for (waist, reach, plane_pitch, cos_plane_pitch, roll) in facings {
        let waist = normalize_degrees(waist);
        let roll = normalize_degrees(roll);
        // Waist and roll do not depend on the arm plane: rejecting them first
        // spares the plane solution for most over-the-top candidates.
        if !geometry.limits[0].contains(waist) || !geometry.limits[4].contains(roll) {
            continue;
        }
        let target = PlaneTarget {
            reach,
            height: pose.z,
            pitch: plane_pitch,
            sin_pitch,
            cos_pitch: cos_plane_pitch,
        };
        solve_plane(geometry, &target, |shoulder, elbow, wrist_pitch| {
            found(Joints([waist, shoulder, elbow, wrist_pitch, roll]))
        })?;
    }
    ControlFlow::Continue(())
}

/// Where the tool centre point must be in the arm plane, and how the tool
/// points there (degrees, with the sine and cosine already at hand).
struct PlaneTarget {
    reach: f64,
    height: f64,
    pitch: f64,
    sin_pitch: f64,
    cos_pitch: f64,
}

/// Calls `found(shoulder, elbow, wrist_pitch)` for the elbow-up and then the
/// elbow-down solution of the arm plane, each only if its angles lie inside
/// their ranges, until it breaks.
fn solve_plane<B>(
    geometry: &Geometry,
    target: &PlaneTarget,
    mut found: impl FnMut(f64, f64, f64) -> ControlFlow<B>,
) -> ControlFlow<B> {
    const COSINE_SLACK: f64 = 1e-12;
    let hand = geometry.hand_length();
    let wrist_reach = target.reach - hand * target.cos_pitch;
    let wrist_height = target.height - geometry.shoulder_height - hand * target.sin_pitch;
    let (upper, fore) = (geometry.upper_arm, geometry.forearm);
    let cos_elbow =
        (wrist_reach * wrist_reach + wrist_height * wrist_height - upper * upper - fore * fore) / (2.0 * upper * fore);
    if !cos_elbow.is_finite() || cos_elbow.abs() > 1.0 + COSINE_SLACK {
        return ControlFlow::Continue(());
    }
    let cos_elbow = cos_elbow.clamp(-1.0, 1.0);
    let sin_elbow_magnitude = (1.0 - cos_elbow * cos_elbow).sqrt();
    let elbow_magnitude = sin_elbow_magnitude.atan2(cos_elbow);
    let [_, shoulder_range, elbow_range, pitch_range, _] = geometry.limits;
    for sign in [-1.0, 1.0] {
        if sign > 0.0 && sin_elbow_magnitude == 0.0 {
            break; // a stretched or folded arm has one elbow solution, not two
        }
        let elbow = (sign * elbow_magnitude).to_degrees();
        if !elbow_range.contains(elbow) {
            continue;
        }
        // The shoulder angle is the direction of the wrist minus that of the
        // wrist seen from the upper arm: one atan2 of the cross and dot
        // products of the two vectors instead of two atan2 calls.
        let (along, across) = (upper + fore * cos_elbow, fore * sign * sin_elbow_magnitude);
        let shoulder = (along * wrist_height - across * wrist_reach).atan2(along * wrist_reach + across * wrist_height);
        let shoulder = normalize_degrees(shoulder.to_degrees());
        if !shoulder_range.contains(shoulder) {
            continue;
        }
        let wrist_pitch = normalize_degrees(target.pitch - shoulder - elbow);
        if pitch_range.contains(wrist_pitch) {
            found(shoulder, elbow, wrist_pitch)?;
        }
    }
    ControlFlow::Continue(())
}

/// The largest turn of any one joint between two joint vectors (degrees).
pub fn largest_turn(a: &[f64; 5], b: &[f64; 5]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The solution of `pose` that needs the least turn of any joint from
/// `from` ([`largest_turn`]), the first of equals in the order of
/// [`backward`]: the one the controller chooses. `None` if unreachable.
pub fn nearest_solution(geometry: &Geometry, pose: &Pose, from: &[f64; 5]) -> Option<[f64; 5]> {
    backward(geometry, pose)
        .as_slice()
        .iter()
        .map(|joints| joints.0)
        .min_by(|a, b| largest_turn(a, from).total_cmp(&largest_turn(b, from)))
}

#[cfg(test)]
mod tests {
    use super::super::forward;
    use super::*;

    /// A small deterministic generator so the property tests need no crate.
    struct SplitMix(u64);

    impl SplitMix {
        fn next_unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }

        fn joints_within(&mut self, geometry: &Geometry) -> Joints {
            let mut angles = [0.0; 5];
            for (angle, range) in angles.iter_mut().zip(&geometry.limits) {
                *angle = range.lower + (range.upper - range.lower) * self.next_unit();
            }
            Joints(angles)
        }
    }

    fn angle_gap(a: f64, b: f64) -> f64 {
        normalize_degrees(a - b).abs()
    }

    fn pose_gap(a: &Pose, b: &Pose) -> f64 {
        let position = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt();
        position.max(angle_gap(a.pitch, b.pitch)).max(angle_gap(a.roll, b.roll))
    }

    fn joints_gap(a: &Joints, b: &Joints) -> f64 {
        a.0.iter().zip(&b.0).map(|(x, y)| angle_gap(*x, *y)).fold(0.0, f64::max)
    }

    #[test]
    fn round_trip_over_random_joint_vectors() {
        let geometry = Geometry::default();
        let mut random = SplitMix(1997);
        let mut checked = 0;
        for _ in 0..20_000 {
            let joints = random.joints_within(&geometry);
            let pose = forward(&geometry, &joints);
            if pose.x.hypot(pose.y) < 1e-3 {
                continue; // on the waist axis the azimuth is undefined
            }
            let solutions = backward(&geometry, &pose);
            assert!(!solutions.is_empty(), "no solution for {pose:?} from {joints:?}");
            for solution in solutions.as_slice() {
                assert!(geometry.within_limits(&solution.0));
                let gap = pose_gap(&forward(&geometry, solution), &pose);
                assert!(gap < 1e-6, "solution {solution:?} misses {pose:?} by {gap}");
            }
            let nearest = solutions
                .as_slice()
                .iter()
                .map(|s| joints_gap(s, &joints))
                .fold(f64::MAX, f64::min);
            assert!(nearest < 1e-6, "{joints:?} not among {solutions:?}");
            checked += 1;
        }
        assert!(checked > 19_000);
    }

    #[test]
    fn huge_pitch_and_roll_reach_the_pose_of_their_remainder() {
        let geometry = Geometry::default();
        let plain = Pose::new(300.0, 50.0, 200.0, -80.0, 10.0);
        let huge = Pose::new(300.0, 50.0, 200.0, 1.0e17, 360.0e12 + 10.0);
        let solutions = backward(&geometry, &huge);
        assert_eq!(solutions, backward(&geometry, &plain));
        for solution in solutions.as_slice() {
            assert!(pose_gap(&forward(&geometry, solution), &plain) < 1e-6);
        }
        assert!(!solutions.is_empty());
    }

    #[test]
    fn unreachable_pose_has_no_solution() {
        let geometry = Geometry::default();
        assert!(backward(&geometry, &Pose::new(2000.0, 0.0, 300.0, 0.0, 0.0)).is_empty());
    }

    #[test]
    fn pose_outside_joint_limits_has_no_solution() {
        let geometry = Geometry::default();
        // Directly behind the base: waist would need 180°, outside ±150°.
        assert!(backward(&geometry, &Pose::new(-300.0, 0.0, 200.0, -90.0, 0.0)).is_empty());
    }

    #[test]
    fn elbow_down_appears_once_its_range_allows_it() {
        let mut geometry = Geometry::default();
        geometry.limits[2].upper = 110.0;
        geometry.limits[3] = super::super::JointRange::new(-180.0, 180.0);
        let pose = forward(&geometry, &Joints([10.0, 30.0, -60.0, -20.0, 0.0]));
        let solutions = backward(&geometry, &pose);
        assert_eq!(solutions.len(), 2);
        assert!(solutions.as_slice()[0].0[2] < 0.0, "elbow up is preferred");
        assert!(solutions.as_slice()[1].0[2] > 0.0);
    }

    #[test]
    fn over_the_top_solution_follows_the_front_one() {
        let mut geometry = Geometry::default();
        geometry.limits[0] = super::super::JointRange::new(-180.0, 180.0);
        geometry.limits[1] = super::super::JointRange::new(-30.0, 180.0);
        geometry.limits[3] = super::super::JointRange::new(-180.0, 180.0);
        let pose = forward(&geometry, &Joints([20.0, 60.0, -60.0, -60.0, 10.0]));
        let solutions = backward(&geometry, &pose);
        let waists: Vec<f64> = solutions.as_slice().iter().map(|s| s.0[0]).collect();
        assert!(waists.len() >= 2, "{solutions:?}");
        assert!((waists[0] - 20.0).abs() < 1e-9);
        assert!((waists.last().copied().unwrap_or_default() + 160.0).abs() < 1e-9);
        for solution in solutions.as_slice() {
            assert!(pose_gap(&forward(&geometry, solution), &pose) < 1e-6);
        }
    }

    #[test]
    fn preferred_solution_is_the_first_of_all() {
        let mut wide = Geometry::default();
        wide.limits[0] = super::super::JointRange::new(-180.0, 180.0);
        wide.limits[2].upper = 110.0;
        wide.limits[3] = super::super::JointRange::new(-180.0, 180.0);
        let mut random = SplitMix(7);
        for geometry in [Geometry::default(), wide] {
            for index in 0..5000 {
                let pose = if index % 10 == 0 {
                    Pose::new(5000.0, 0.0, 0.0, 0.0, 0.0)
                } else {
                    forward(&geometry, &random.joints_within(&geometry))
                };
                assert_eq!(
                    preferred_solution(&geometry, &pose),
                    backward(&geometry, &pose).preferred()
                );
            }
        }
    }

    #[test]
    fn nearest_solution_is_the_least_turn_away_and_first_of_equals() {
        let mut geometry = Geometry::default();
        geometry.limits[2].upper = 110.0;
        geometry.limits[3] = super::super::JointRange::new(-180.0, 180.0);
        let pose = forward(&geometry, &Joints([10.0, 30.0, -60.0, -20.0, 0.0]));
        let solutions = backward(&geometry, &pose);
        let [up, down] = [solutions.as_slice()[0].0, solutions.as_slice()[1].0];
        assert_eq!(nearest_solution(&geometry, &pose, &up), Some(up));
        assert_eq!(nearest_solution(&geometry, &pose, &down), Some(down));
        let between = [0.0, 0.0, 0.0, 0.0, 1000.0]; // the roll decides: a tie
        assert_eq!(nearest_solution(&geometry, &pose, &between), Some(up));
        let unreachable = Pose::new(5000.0, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(nearest_solution(&geometry, &unreachable, &up), None);
    }
}
