//! What the operating system says of a driver thread: whether it can run
//! at all, and how much processor time it has used.
//!
//! A thread between two commands holds the fast clock back while it is
//! runnable, for as long as it has used less than a grace of processor
//! time, and lets go once it has been blocked for more than a moment (on a
//! message queue, a sleep; a lock held briefly by another thread is only a
//! moment). Processor time does not pass while the machine is busy with
//! other work, so a loaded machine slows a program down without changing
//! its simulated timeline.

use std::time::Duration;

/// One thread of this process, as seen from any other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ThreadWatch {
    tid: i32,
    clock: libc::clockid_t,
}

impl ThreadWatch {
    /// The calling thread, where the system can tell about it.
    #[cfg(target_os = "linux")]
    pub fn current() -> Option<ThreadWatch> {
        let mut clock: libc::clockid_t = 0;
        // Both calls only read the calling thread's own identity.
        let found = unsafe { libc::pthread_getcpuclockid(libc::pthread_self(), &mut clock) } == 0;
        found.then(|| ThreadWatch {
            tid: current_tid(),
            clock,
        })
    }

    #[cfg(not(target_os = "linux"))]
    pub fn current() -> Option<ThreadWatch> {
        None
    }

    /// True if this watch is of the calling thread.
    pub fn is_current(&self) -> bool {
        current_tid() == self.tid
    }

    /// The system's number of the thread.
    pub fn tid(&self) -> i32 {
        self.tid
    }

    /// The processor time the thread has used; `None` once it has ended.
    pub fn cpu_time(&self) -> Option<Duration> {
        let mut time = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        let read = unsafe { libc::clock_gettime(self.clock, &mut time) } == 0;
        (read && time.tv_sec >= 0 && (0..1_000_000_000).contains(&time.tv_nsec))
            .then(|| Duration::new(time.tv_sec as u64, time.tv_nsec as u32))
    }

    /// True while the thread is running or ready to run; `None` once it
    /// has ended or where the system does not say.
    pub fn is_runnable(&self) -> Option<bool> {
        let stat = std::fs::read_to_string(format!("/proc/self/task/{}/stat", self.tid)).ok()?;
        // The state follows the command name, which is in parentheses and
        // may itself hold blanks and parentheses.
        let (_, after_name) = stat.rsplit_once(')')?;
        let state = after_name.trim_start().chars().next()?;
        Some(state == 'R')
    }
}

/// The system's number of the calling thread (0 where there is none).
pub fn current_tid() -> i32 {
    #[cfg(target_os = "linux")]
    {
        // Reads the calling thread's own identity only.
        unsafe { libc::gettid() }
    }
    #[cfg(not(target_os = "linux"))]
    {
        0
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    #[test]
    fn a_computing_thread_is_runnable_and_a_sleeping_one_is_not() {
        let me = ThreadWatch::current().expect("Linux tells about threads");
        assert!(me.is_current());
        assert_eq!(me.is_runnable(), Some(true));
        let (tx, rx) = std::sync::mpsc::channel();
        let sleeper = std::thread::spawn(move || {
            tx.send(ThreadWatch::current()).ok();
            std::thread::sleep(Duration::from_millis(300));
        });
        let watch = rx.recv().ok().flatten().expect("the sleeper's watch");
        assert!(!watch.is_current());
        let mut seen_blocked = false;
        for _ in 0..100 {
            if watch.is_runnable() == Some(false) {
                seen_blocked = true;
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        assert!(seen_blocked);
        sleeper.join().ok();
        assert_eq!(watch.is_runnable(), None, "an ended thread has no state");
    }

    #[test]
    fn processor_time_grows_with_work_only() {
        let me = ThreadWatch::current().expect("Linux tells about threads");
        let before = me.cpu_time().expect("own processor time");
        let mut x = 0u64;
        for i in 0..5_000_000u64 {
            x = x.wrapping_mul(31).wrapping_add(i);
        }
        std::hint::black_box(x);
        let after = me.cpu_time().expect("own processor time");
        assert!(after > before);
    }
}
