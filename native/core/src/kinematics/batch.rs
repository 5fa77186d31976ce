//! Batches of backward transformations, spread over the cores.
//!
//! A batch that comes from another language is often read and written
//! through an interface that serves only the calling thread (SWI-Prolog's,
//! say), and converting a pose there costs about as much as solving it. So
//! the calling thread converts: it reads the poses run by run and hands each
//! run to the other cores as soon as it is read, then writes the solutions
//! back in order as they come, solving a run itself only when it would
//! otherwise wait. Conversion and solving then overlap instead of adding
//! up.

use super::{preferred_solution, Geometry, Joints, Pose};
use std::convert::Infallible;
use std::num::NonZeroUsize;
use std::sync::{mpsc, Mutex, OnceLock};

/// Poses per run handed to another core: long enough that passing it on
/// costs nothing in comparison, short enough that the other cores start
/// soon after the first pose is read.
const RUN_LENGTH: usize = 1024;

/// Below this many poses a batch is solved on the calling thread: starting
/// a thread costs more than it saves.
pub const PARALLEL_BATCH_THRESHOLD: usize = 4096;

/// The preferred solution of each pose, or `None` where it is unreachable.
///
/// Large batches are split over the available cores; the result is the same
/// as solving the poses one by one.
pub fn backward_batch(geometry: &Geometry, poses: &[Pose]) -> Vec<Option<Joints>> {
    let mut solutions = Vec::with_capacity(poses.len());
    let mut unread = poses;
    let copied: Result<(), Infallible> = backward_batch_streamed(
        geometry,
        poses.len(),
        |run| {
            let (head, rest) = unread.split_at(run.len());
            run.copy_from_slice(head);
            unread = rest;
            Ok(())
        },
        |solved| {
            solutions.extend_from_slice(solved);
            Ok(())
        },
    );
    match copied {
        Ok(()) => solutions,
        Err(never) => match never {},
    }
}

/// Solves a batch of `count` poses that the caller reads and whose
/// solutions it writes, both on the calling thread, while the other cores
/// solve the poses already read (see the module documentation).
///
/// `read` fills consecutive runs of the batch, `write` receives the
/// preferred solution (or `None`) of consecutive runs; the lengths of the
/// runs add up to `count` and every pose is read before the first solution
/// is written. The first error of either stops the batch and is returned:
/// after a read error nothing is written. The solutions are those of
/// [`backward_batch`].
pub fn backward_batch_streamed<E>(
    geometry: &Geometry,
    count: usize,
    read: impl FnMut(&mut [Pose]) -> Result<(), E>,
    write: impl FnMut(&[Option<Joints>]) -> Result<(), E>,
) -> Result<(), E> {
    let helpers = if count < PARALLEL_BATCH_THRESHOLD {
        0
    } else {
        available_cores() - 1
    };
    streamed_with_helpers(geometry, count, helpers, read, write)
}

/// The number of cores this process may use, asked once: asking costs a
/// few system calls.
fn available_cores() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, NonZeroUsize::get))
}

fn solve_run(geometry: &Geometry, poses: &[Pose]) -> Vec<Option<Joints>> {
    poses.iter().map(|pose| preferred_solution(geometry, pose)).collect()
}

/// A run of poses read, with its place in the batch.
type Job<'a> = (usize, &'a [Pose]);

/// The next run nobody has taken yet, without waiting for one to be read.
fn take_waiting<'a>(jobs: &Mutex<mpsc::Receiver<Job<'a>>>) -> Option<Job<'a>> {
    // A helper that panicked held the lock only around a receive, which
    // leaves the queue whole.
    let jobs = jobs.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    jobs.try_recv().ok()
}

/// Takes the runs nobody has started, so that the helpers stop soon.
fn abandon(jobs: &Mutex<mpsc::Receiver<Job<'_>>>) {
    while take_waiting(jobs).is_some() {}
}

fn streamed_with_helpers<E>(
    geometry: &Geometry,
    count: usize,
    helpers: usize,
    mut read: impl FnMut(&mut [Pose]) -> Result<(), E>,
    mut write: impl FnMut(&[Option<Joints>]) -> Result<(), E>,
) -> Result<(), E> {
    let mut poses = vec![Pose::default(); count];
    let runs = count.div_ceil(RUN_LENGTH);
    let helpers = helpers.min(runs.saturating_sub(1));
    if helpers == 0 {
        read(&mut poses)?;
        return write(&solve_run(geometry, &poses));
    }
    let (job_sender, job_receiver) = mpsc::channel::<Job<'_>>();
    let job_receiver = Mutex::new(job_receiver);
    let (solved_sender, solved_receiver) = mpsc::channel::<(usize, Vec<Option<Joints>>)>();
    std::thread::scope(|scope| {
        for _ in 0..helpers {
            let solved_sender = solved_sender.clone();
            let job_receiver = &job_receiver;
            let helper = move || loop {
                let job = job_receiver
                    .lock()
                    .unwrap_or_else(|poisoned| poisoned.into_inner())
                    .recv();
                let Ok((index, run)) = job else { break };
                if solved_sender.send((index, solve_run(geometry, run))).is_err() {
                    break;
                }
            };
            // Without a thread (the system may refuse one) the runs wait
            // for the calling thread, which solves them below.
            if std::thread::Builder::new().spawn_scoped(scope, helper).is_err() {
                break;
            }
        }
        drop(solved_sender);
        // Every run stays at hand here, so that one lost with a helper that
        // panicked is solved again rather than waited for.
        let mut read_runs: Vec<&[Pose]> = Vec::with_capacity(runs);
        let mut reading = Ok(());
        for (index, run) in poses.chunks_mut(RUN_LENGTH).enumerate() {
            reading = read(run);
            if reading.is_err() {
                break;
            }
            let run: &[Pose] = run;
            read_runs.push(run);
            // Fails only when every helper is gone; the run is solved below.
            let _ = job_sender.send((index, run));
        }
        // From here on a helper waiting for a run learns that none is coming.
        drop(job_sender);
        if let Err(error) = reading {
            abandon(&job_receiver);
            return Err(error);
        }
        let mut solved: Vec<Option<Vec<Option<Joints>>>> = vec![None; runs];
        for (index, run) in read_runs.iter().enumerate() {
            let solutions = loop {
                if let Some(solutions) = solved[index].take() {
                    break solutions;
                }
                // Solutions that are ready come first; a run is solved here
                // only when this thread would otherwise wait.
                if let Ok((finished, solutions)) = solved_receiver.try_recv() {
                    solved[finished] = Some(solutions);
                    continue;
                }
                if let Some((taken, waiting)) = take_waiting(&job_receiver) {
                    solved[taken] = Some(solve_run(geometry, waiting));
                    continue;
                }
                match solved_receiver.recv() {
                    Ok((finished, solutions)) => solved[finished] = Some(solutions),
                    // Every helper has stopped without handing this run
                    // back: the one that took it panicked.
                    Err(mpsc::RecvError) => break solve_run(geometry, run),
                }
            };
            if let Err(error) = write(&solutions) {
                abandon(&job_receiver);
                return Err(error);
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::{backward, forward, JointRange};
    use super::*;

    fn mixed_poses(count: usize) -> Vec<Pose> {
        let geometry = Geometry::default();
        (0..count)
            .map(|i| {
                if i % 7 == 0 {
                    Pose::new(5000.0, 0.0, 0.0, 0.0, 0.0)
                } else {
                    let t = i as f64 / count as f64;
                    forward(
                        &geometry,
                        &Joints([-140.0 + 280.0 * t, 80.0 * t, -100.0 * t, -45.0, 170.0 * t]),
                    )
                }
            })
            .collect()
    }

    fn one_by_one(geometry: &Geometry, poses: &[Pose]) -> Vec<Option<Joints>> {
        poses.iter().map(|pose| backward(geometry, pose).preferred()).collect()
    }

    /// Runs a batch with `helpers` helpers, recording the lengths of the
    /// runs read and written; the reader fails at pose `fail_read_at`, the
    /// writer once `fail_write_at` solutions are written.
    fn streamed(
        poses: &[Pose],
        helpers: usize,
        fail_read_at: Option<usize>,
        fail_write_at: Option<usize>,
    ) -> (Result<(), &'static str>, Vec<usize>, Vec<Option<Joints>>) {
        let geometry = Geometry::default();
        let mut read_lengths = Vec::new();
        let mut written = Vec::new();
        let mut unread = poses;
        let outcome = streamed_with_helpers(
            &geometry,
            poses.len(),
            helpers,
            |run| {
                let at = poses.len() - unread.len();
                if fail_read_at.is_some_and(|fail| (at..at + run.len()).contains(&fail)) {
                    return Err("read");
                }
                let (head, rest) = unread.split_at(run.len());
                run.copy_from_slice(head);
                unread = rest;
                read_lengths.push(run.len());
                Ok(())
            },
            |solved| {
                if fail_write_at.is_some_and(|fail| written.len() + solved.len() > fail) {
                    return Err("write");
                }
                written.extend_from_slice(solved);
                Ok(())
            },
        );
        (outcome, read_lengths, written)
    }

    #[test]
    fn batch_agrees_with_single_calls_serial_and_parallel() {
        let geometry = Geometry::default();
        for count in [0, 10, PARALLEL_BATCH_THRESHOLD * 2 + 3] {
            let poses = mixed_poses(count);
            assert_eq!(backward_batch(&geometry, &poses), one_by_one(&geometry, &poses));
        }
    }

    #[test]
    fn every_number_of_helpers_gives_the_same_solutions() {
        let poses = mixed_poses(RUN_LENGTH * 5 + 17);
        let expected = one_by_one(&Geometry::default(), &poses);
        for helpers in [0, 1, 3, 16] {
            let (outcome, read_lengths, written) = streamed(&poses, helpers, None, None);
            assert_eq!(outcome, Ok(()));
            assert_eq!(read_lengths.iter().sum::<usize>(), poses.len());
            assert_eq!(written, expected, "{helpers} helpers");
        }
    }

    #[test]
    fn a_read_error_stops_the_batch_before_anything_is_written() {
        let poses = mixed_poses(RUN_LENGTH * 4);
        for helpers in [0, 1, 3] {
            let (outcome, _, written) = streamed(&poses, helpers, Some(RUN_LENGTH * 2 + 5), None);
            assert_eq!(outcome, Err("read"));
            assert!(written.is_empty());
        }
    }

    #[test]
    fn a_write_error_stops_the_batch() {
        let poses = mixed_poses(RUN_LENGTH * 4);
        for helpers in [0, 1, 3] {
            let (outcome, _, written) = streamed(&poses, helpers, None, Some(RUN_LENGTH + 1));
            assert_eq!(outcome, Err("write"));
            assert!(written.len() <= RUN_LENGTH + 1);
        }
    }

    #[test]
    fn the_geometry_given_is_the_one_used() {
        let mut geometry = Geometry::default();
        geometry.limits[0] = JointRange::new(-10.0, 10.0);
        let poses = mixed_poses(PARALLEL_BATCH_THRESHOLD + 1);
        let narrow = backward_batch(&geometry, &poses);
        assert_eq!(narrow, one_by_one(&geometry, &poses));
        assert_ne!(narrow, backward_batch(&Geometry::default(), &poses));
    }
}
