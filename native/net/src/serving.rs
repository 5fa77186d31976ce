//! Serving: what arrives for this node goes into one bounded queue that
//! the Prolog side drains with [`Session::next_incoming`](crate::Session::next_incoming).
//!
//! zenoh runs the callbacks here on its own threads; they never call
//! Prolog. A request keeps its zenoh `Query` in a table under a number
//! until it is replied to, from any thread, or until its caller has long
//! given up (then it is dropped, which ends the caller's query).
//!
//! Payloads that are not UTF-8 or longer than `max_payload`, and requests
//! that find the queue full, are answered here and never reach Prolog:
//!
//! * a request gets the reply text `error(E)` with E
//!   `error(domain_error(net_payload,bytes(N)),_)`,
//!   `error(domain_error(net_payload,not_utf8),_)` or
//!   `error(resource_error(net_queue),_)`;
//! * a one-way message waits up to [`ONE_WAY_WAIT`] for room, then is
//!   dropped, and its sender (if its attachment names one) gets the report
//!   `async_error(Name,payload(bytes(N)),E)` with E as above: the shape of
//!   the reports of library(proloop/net), with the payload's size in place
//!   of the message list.

use crate::names::{quoted_atom, Attachment, CallerWait, Keys};
use crate::NetError;
use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, Weak};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use zenoh::bytes::ZBytes;
use zenoh::query::Query;
use zenoh::sample::Sample;
use zenoh::Wait;

/// How long a one-way message waits for room in a full queue before it is
/// dropped. The wait holds a zenoh receive thread, and with it the sender
/// (flow control), so it stays well below zenoh's 5 s limit for a blocked
/// sender.
pub const ONE_WAY_WAIT: Duration = Duration::from_millis(500);

/// How long past its caller's timeout a request is kept for a late reply.
pub const HOLD_GRACE: Duration = Duration::from_secs(1);

/// How long a request whose caller did not say its timeout is kept.
pub const HOLD_UNKNOWN: Duration = Duration::from_secs(60);

/// Something that arrived for this node.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Incoming {
    /// A request to the exported object `name`; answer it with
    /// [`Session::reply`](crate::Session::reply)`(id, text)`.
    Request {
        id: u64,
        name: String,
        payload: String,
        from: String,
    },
    /// A one-way message to the exported object `name`.
    OneWay {
        name: String,
        payload: String,
        from: String,
    },
    /// A report sent to this node, about one-way messages it sent.
    Report { from: String, payload: String },
    /// An emergency stop of the work node `from` started here.
    Stop { from: String },
}

impl Incoming {
    fn bytes(&self) -> usize {
        match self {
            Incoming::Request { payload, .. } | Incoming::OneWay { payload, .. } | Incoming::Report { payload, .. } => {
                payload.len()
            }
            Incoming::Stop { .. } => 0,
        }
    }
}

struct Queue {
    items: VecDeque<Incoming>,
    bytes: usize,
    closed: bool,
    /// When the queue last made progress: the last item was taken, or
    /// the queue went from empty to not empty.
    progress: Instant,
}

impl Default for Queue {
    fn default() -> Self {
        Queue {
            items: VecDeque::new(),
            bytes: 0,
            closed: false,
            progress: Instant::now(),
        }
    }
}

impl Queue {
    /// Since when items have been waiting with nobody taking any.
    fn stalled_since(&self) -> Option<Instant> {
        (!self.items.is_empty()).then_some(self.progress)
    }
}

/// The bounded queue of incoming messages.
pub(crate) struct Inbox {
    queue: Mutex<Queue>,
    readable: Condvar,
    writable: Condvar,
    /// Signalled when the queue goes from empty to not empty, for
    /// [`Inbox::wait_stalled`].
    filled: Condvar,
    max_items: usize,
    max_bytes: usize,
}

impl Inbox {
    pub fn new(max_items: usize, max_bytes: usize) -> Self {
        Inbox {
            queue: Mutex::new(Queue::default()),
            readable: Condvar::new(),
            writable: Condvar::new(),
            filled: Condvar::new(),
            max_items,
            max_bytes,
        }
    }

    fn lock(&self) -> MutexGuard<'_, Queue> {
        // Pushes and pops keep `bytes` in step under the lock.
        self.queue.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    fn has_room(&self, queue: &Queue, bytes: usize) -> bool {
        queue.items.len() < self.max_items && (queue.items.is_empty() || queue.bytes + bytes <= self.max_bytes)
    }

    /// Queues `item`, waiting up to `wait` for room; gives it back if
    /// there was none or the inbox is closed.
    pub fn push(&self, item: Incoming, wait: Duration) -> Result<(), Incoming> {
        let bytes = item.bytes();
        let deadline = Instant::now() + wait;
        let mut queue = self.lock();
        loop {
            if queue.closed {
                return Err(item);
            }
            if self.has_room(&queue, bytes) {
                break;
            }
            let now = Instant::now();
            if now >= deadline {
                return Err(item);
            }
            queue = match self.writable.wait_timeout(queue, deadline - now) {
                Ok((queue, _)) => queue,
                Err(poisoned) => poisoned.into_inner().0,
            };
        }
        self.enqueue(queue, item, false);
        Ok(())
    }

    fn enqueue(&self, mut queue: MutexGuard<'_, Queue>, item: Incoming, first: bool) {
        let was_empty = queue.items.is_empty();
        if was_empty {
            queue.progress = Instant::now();
        }
        queue.bytes += item.bytes();
        if first {
            queue.items.push_front(item);
        } else {
            queue.items.push_back(item);
        }
        drop(queue);
        self.readable.notify_one();
        if was_empty {
            self.filled.notify_all();
        }
    }

    /// Queues `item` first, whatever the bounds: emergency stops.
    pub fn push_urgent(&self, item: Incoming) {
        let queue = self.lock();
        if queue.closed {
            return;
        }
        self.enqueue(queue, item, true);
    }

    /// The next item, waiting up to `timeout` (`None`: without limit) in
    /// slices of at most 50 ms, between which `keep_waiting` may end the
    /// wait.
    pub fn pop(
        &self,
        timeout: Option<Duration>,
        keep_waiting: &mut dyn FnMut() -> bool,
    ) -> Result<Option<Incoming>, NetError> {
        let deadline = timeout.map(|timeout| Instant::now() + timeout);
        let mut queue = self.lock();
        loop {
            if queue.closed {
                return Err(NetError::Closed);
            }
            if let Some(item) = queue.items.pop_front() {
                queue.bytes -= item.bytes();
                queue.progress = Instant::now();
                drop(queue);
                self.writable.notify_all();
                return Ok(Some(item));
            }
            let now = Instant::now();
            let slice = match deadline {
                Some(deadline) if now >= deadline => return Ok(None),
                Some(deadline) => (deadline - now).min(SLICE),
                None => SLICE,
            };
            queue = match self.readable.wait_timeout(queue, slice) {
                Ok((queue, _)) => queue,
                Err(poisoned) => poisoned.into_inner().0,
            };
            if queue.items.is_empty() && !queue.closed {
                drop(queue);
                if !keep_waiting() {
                    return Err(NetError::Interrupted);
                }
                queue = self.lock();
            }
        }
    }

    /// Waits up to `timeout` (`None`: without limit) until items have
    /// waited for `stall` with nobody taking any: every consumer is busy.
    /// Whether they have; the wait goes in slices of at most [`SLICE`]
    /// between which `keep_waiting` may end it.
    pub fn wait_stalled(
        &self,
        stall: Duration,
        timeout: Option<Duration>,
        keep_waiting: &mut dyn FnMut() -> bool,
    ) -> Result<bool, NetError> {
        let deadline = timeout.and_then(|timeout| Instant::now().checked_add(timeout));
        let mut queue = self.lock();
        loop {
            if queue.closed {
                return Err(NetError::Closed);
            }
            let now = Instant::now();
            let stalled_at = queue.stalled_since().and_then(|since| since.checked_add(stall));
            if stalled_at.is_some_and(|at| now >= at) {
                return Ok(true);
            }
            if deadline.is_some_and(|deadline| now >= deadline) {
                return Ok(false);
            }
            let until = match (stalled_at, deadline) {
                (Some(at), Some(deadline)) => Some(at.min(deadline)),
                (at, deadline) => at.or(deadline),
            };
            let slice = until.map_or(SLICE, |until| until.saturating_duration_since(now).min(SLICE));
            // Only a filled or closed queue wakes this wait early: taking
            // items, however often, does not.
            queue = match self.filled.wait_timeout(queue, slice) {
                Ok((queue, _)) => queue,
                Err(poisoned) => poisoned.into_inner().0,
            };
            if slice == SLICE {
                drop(queue);
                if !keep_waiting() {
                    return Err(NetError::Interrupted);
                }
                queue = self.lock();
            }
        }
    }

    /// Empties the inbox and refuses everything from now on.
    pub fn close(&self) {
        let mut queue = self.lock();
        queue.closed = true;
        queue.items.clear();
        queue.bytes = 0;
        drop(queue);
        self.readable.notify_all();
        self.writable.notify_all();
        self.filled.notify_all();
    }

    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.lock().items.len()
    }
}

/// The longest a wait goes without looking at `keep_waiting`.
pub const SLICE: Duration = Duration::from_millis(50);

struct Held {
    query: Query,
    deadline: Option<Instant>,
}

/// Requests waiting for their reply, by number.
pub(crate) struct Pending {
    held: Mutex<HashMap<u64, Held>>,
    next: AtomicU64,
    limit: usize,
}

impl Pending {
    pub fn new(limit: usize) -> Self {
        Pending {
            held: Mutex::new(HashMap::new()),
            next: AtomicU64::new(1),
            limit,
        }
    }

    fn lock(&self) -> MutexGuard<'_, HashMap<u64, Held>> {
        self.held.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Whether the table holds as many requests as it may.
    fn is_full(&self) -> bool {
        self.lock().len() >= self.limit
    }

    /// Keeps `query` under a new number.
    fn hold(&self, query: Query, deadline: Option<Instant>) -> u64 {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        self.lock().insert(id, Held { query, deadline });
        id
    }

    fn take(&self, id: u64) -> Option<Query> {
        self.lock().remove(&id).map(|held| held.query)
    }

    /// Drops the requests whose callers have given up; dropping a query
    /// ends it at its caller.
    fn sweep(&self, now: Instant) {
        let expired: Vec<Held> = {
            let mut held = self.lock();
            let ids: Vec<u64> = held
                .iter()
                .filter(|(_, held)| held.deadline.is_some_and(|deadline| deadline <= now))
                .map(|(id, _)| *id)
                .collect();
            ids.into_iter().filter_map(|id| held.remove(&id)).collect()
        };
        drop(expired);
    }

    fn clear(&self) {
        let all: Vec<(u64, Held)> = self.lock().drain().collect();
        drop(all);
    }
}

/// What the callbacks of one session share.
pub(crate) struct Server {
    pub inbox: Inbox,
    pub pending: Pending,
    pub max_payload: usize,
    pub keys: Keys,
    pub node: String,
    /// For reports from callbacks; closed with the session.
    pub zenoh: zenoh::Session,
    pub closed: AtomicBool,
}

/// The text of a payload, or why it is refused.
fn payload_text(payload: Option<&ZBytes>, max: usize) -> Result<String, String> {
    let Some(payload) = payload else {
        return Ok(String::new());
    };
    if payload.len() > max {
        return Err(format!("error(domain_error(net_payload,bytes({})),_)", payload.len()));
    }
    match payload.try_to_string() {
        Ok(text) => Ok(text.into_owned()),
        Err(_) => Err("error(domain_error(net_payload,not_utf8),_)".into()),
    }
}

const QUEUE_FULL: &str = "error(resource_error(net_queue),_)";

fn reply_text(query: &Query, text: &str) -> Result<(), NetError> {
    query
        .reply(query.key_expr().clone(), text)
        .wait()
        .map_err(crate::error::zenoh_error)
}

impl Server {
    /// A request to the exported `name`.
    pub fn on_query(&self, name: &str, query: Query) {
        if self.closed.load(Ordering::Acquire) {
            return;
        }
        let attachment = Attachment::decode(query.attachment().map(|a| a.to_bytes()).as_deref());
        let payload = match payload_text(query.payload(), self.max_payload) {
            Ok(payload) => payload,
            Err(error) => {
                let _ = reply_text(&query, &format!("error({error})"));
                return;
            }
        };
        let deadline = match attachment.timeout {
            CallerWait::Within(timeout) => Instant::now().checked_add(timeout + HOLD_GRACE),
            CallerWait::Infinite => None,
            CallerWait::Unknown => Instant::now().checked_add(HOLD_UNKNOWN),
        };
        // Checked apart from the insert: queries arriving at once on
        // zenoh's few receive threads pass the limit by a few at most.
        if self.pending.is_full() {
            let _ = reply_text(&query, &format!("error({QUEUE_FULL})"));
            return;
        }
        let id = self.pending.hold(query, deadline);
        let item = Incoming::Request {
            id,
            name: name.into(),
            payload,
            from: attachment.node,
        };
        if self.inbox.push(item, Duration::ZERO).is_err() {
            if let Some(query) = self.pending.take(id) {
                let _ = reply_text(&query, &format!("error({QUEUE_FULL})"));
            }
        }
    }

    /// A one-way message to the exported `name`.
    pub fn on_one_way(&self, name: &str, sample: Sample) {
        if self.closed.load(Ordering::Acquire) {
            return;
        }
        let attachment = Attachment::decode(sample.attachment().map(|a| a.to_bytes()).as_deref());
        let size = sample.payload().len();
        let refused = match payload_text(Some(sample.payload()), self.max_payload) {
            Ok(payload) => {
                let item = Incoming::OneWay {
                    name: name.into(),
                    payload,
                    from: attachment.node.clone(),
                };
                match self.inbox.push(item, ONE_WAY_WAIT) {
                    Ok(()) => return,
                    Err(_) => QUEUE_FULL.to_string(),
                }
            }
            Err(error) => error,
        };
        if !attachment.node.is_empty() && !self.closed.load(Ordering::Acquire) {
            let report = format!("async_error({},payload(bytes({size})),{refused})", quoted_atom(name));
            let _ = self
                .zenoh
                .put(self.keys.report(&attachment.node), report)
                .attachment(
                    Attachment {
                        node: self.node.clone(),
                        ..Attachment::default()
                    }
                    .encode(),
                )
                .wait();
        }
    }

    /// A report sent to this node.
    pub fn on_report(&self, sample: Sample) {
        let attachment = Attachment::decode(sample.attachment().map(|a| a.to_bytes()).as_deref());
        if let Ok(payload) = payload_text(Some(sample.payload()), self.max_payload) {
            let item = Incoming::Report {
                from: attachment.node,
                payload,
            };
            let _ = self.inbox.push(item, ONE_WAY_WAIT);
        }
    }

    /// An emergency stop sent to this node; its payload names the sender.
    pub fn on_stop(&self, sample: Sample) {
        let attachment = Attachment::decode(sample.attachment().map(|a| a.to_bytes()).as_deref());
        let from = if attachment.node.is_empty() {
            payload_text(Some(sample.payload()), 1024)
                .ok()
                .filter(|node| crate::names::chunk_fault(node).is_none())
                .unwrap_or_default()
        } else {
            attachment.node
        };
        self.inbox.push_urgent(Incoming::Stop { from });
    }

    /// Replies to request `id`; false if it is no longer waiting (its
    /// caller gave up, or it was answered already).
    pub fn reply(&self, id: u64, text: &str) -> Result<bool, NetError> {
        if text.len() > self.max_payload {
            return Err(NetError::TooLarge {
                size: text.len(),
                max: self.max_payload,
            });
        }
        match self.pending.take(id) {
            Some(query) => reply_text(&query, text).map(|()| true),
            None => Ok(false),
        }
    }

    pub fn close(&self) {
        self.closed.store(true, Ordering::Release);
        self.inbox.close();
        self.pending.clear();
    }
}

/// Drops expired requests every 100 ms until the server goes away or
/// closes.
pub(crate) fn start_janitor(server: &Arc<Server>) -> std::io::Result<JoinHandle<()>> {
    let weak: Weak<Server> = Arc::downgrade(server);
    std::thread::Builder::new()
        .name("proloop-net-janitor".into())
        .spawn(move || loop {
            std::thread::sleep(Duration::from_millis(100));
            match weak.upgrade() {
                Some(server) if !server.closed.load(Ordering::Acquire) => server.pending.sweep(Instant::now()),
                _ => return,
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_way(payload: &str) -> Incoming {
        Incoming::OneWay {
            name: "x".into(),
            payload: payload.into(),
            from: String::new(),
        }
    }

    #[test]
    fn inbox_is_bounded_by_items_and_bytes() {
        let inbox = Inbox::new(2, 10);
        assert!(
            inbox.push(one_way("0123456789ab"), Duration::ZERO).is_ok(),
            "one large item fits an empty queue"
        );
        assert!(inbox.push(one_way("a"), Duration::ZERO).is_err(), "bytes bound");
        let mut go_on = || true;
        assert_eq!(
            inbox.pop(Some(Duration::ZERO), &mut go_on).ok().flatten(),
            Some(one_way("0123456789ab"))
        );
        assert!(inbox.push(one_way("a"), Duration::ZERO).is_ok());
        assert!(inbox.push(one_way("b"), Duration::ZERO).is_ok());
        assert!(
            inbox.push(one_way("c"), Duration::from_millis(20)).is_err(),
            "items bound"
        );
        inbox.push_urgent(Incoming::Stop { from: "n".into() });
        assert_eq!(inbox.len(), 3);
        assert_eq!(
            inbox.pop(None, &mut go_on).ok().flatten(),
            Some(Incoming::Stop { from: "n".into() })
        );
    }

    #[test]
    fn inbox_pop_waits_and_is_interrupted() {
        let inbox = Inbox::new(4, 100);
        let mut go_on = || true;
        let started = Instant::now();
        assert_eq!(inbox.pop(Some(Duration::from_millis(120)), &mut go_on), Ok(None));
        assert!(started.elapsed() >= Duration::from_millis(120));
        let mut calls = 0;
        let mut stop_at_second = || {
            calls += 1;
            calls < 2
        };
        let started = Instant::now();
        assert_eq!(inbox.pop(None, &mut stop_at_second), Err(NetError::Interrupted));
        assert!(started.elapsed() < Duration::from_millis(500));
        inbox.close();
        assert_eq!(inbox.pop(None, &mut go_on), Err(NetError::Closed));
        assert!(inbox.push(one_way("a"), Duration::ZERO).is_err());
    }

    #[test]
    fn a_blocked_push_goes_on_when_room_is_made() {
        let inbox = Arc::new(Inbox::new(1, 100));
        assert!(inbox.push(one_way("a"), Duration::ZERO).is_ok());
        let popper = {
            let inbox = Arc::clone(&inbox);
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(50));
                inbox.pop(Some(Duration::ZERO), &mut || true)
            })
        };
        assert!(inbox.push(one_way("b"), Duration::from_secs(5)).is_ok());
        assert_eq!(popper.join().ok().and_then(|r| r.ok()).flatten(), Some(one_way("a")));
    }

    #[test]
    fn a_queue_nobody_takes_from_is_stalled() {
        let inbox = Inbox::new(4, 100);
        let stall = Duration::from_millis(30);
        let mut go_on = || true;
        assert_eq!(
            inbox.wait_stalled(stall, Some(Duration::from_millis(60)), &mut go_on),
            Ok(false),
            "an empty queue is not stalled"
        );
        assert!(inbox.push(one_way("a"), Duration::ZERO).is_ok());
        assert_eq!(inbox.wait_stalled(stall, Some(Duration::from_secs(5)), &mut go_on), Ok(true));
        assert!(inbox.push(one_way("b"), Duration::ZERO).is_ok());
        assert!(inbox.pop(Some(Duration::ZERO), &mut go_on).is_ok());
        assert_eq!(
            inbox.wait_stalled(stall, Some(Duration::ZERO), &mut go_on),
            Ok(false),
            "an item was just taken"
        );
        inbox.close();
        assert_eq!(inbox.wait_stalled(stall, Some(Duration::ZERO), &mut go_on), Err(NetError::Closed));
    }

    #[test]
    fn refused_payloads() {
        let big = ZBytes::from(vec![b'a'; 11]);
        assert_eq!(
            payload_text(Some(&big), 10),
            Err("error(domain_error(net_payload,bytes(11)),_)".into())
        );
        let bad = ZBytes::from(vec![0xff, 0xfe]);
        assert_eq!(
            payload_text(Some(&bad), 10),
            Err("error(domain_error(net_payload,not_utf8),_)".into())
        );
        assert_eq!(payload_text(None, 10), Ok(String::new()));
        assert_eq!(payload_text(Some(&ZBytes::from("é")), 10), Ok("é".into()));
    }
}
