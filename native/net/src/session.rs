//! Opening and closing a session, and what it knows of its peers.

use crate::config::AuthFile;
use crate::directory::Directory;
use crate::error::zenoh_error;
use crate::names::{Keys, Token};
use crate::serving::{start_janitor, Inbox, Incoming, Pending, Server};
use crate::{NetConfig, NetError};
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::query::Queryable;
use zenoh::sample::{Sample, SampleKind};
use zenoh::Wait;

/// How long a liveliness query may take before what it gathered counts.
pub(crate) const LIVELINESS_QUERY: Duration = Duration::from_secs(2);

/// What an exported name holds: dropping it withdraws the name.
pub(crate) struct Export {
    pub serve: LivelinessToken,
    pub queryable: Queryable<()>,
    pub one_way: Subscriber<()>,
}

/// What a session declares once for itself.
struct Fixtures {
    node: LivelinessToken,
    tokens: Subscriber<()>,
    reports: Subscriber<()>,
    stops: Subscriber<()>,
}

/// One zenoh session of a PROLoop process; see the crate documentation.
pub struct Session {
    pub(crate) config: NetConfig,
    pub(crate) keys: Keys,
    pub(crate) zenoh: zenoh::Session,
    pub(crate) directory: Arc<Directory>,
    pub(crate) server: Arc<Server>,
    pub(crate) exports: Mutex<HashMap<String, Export>>,
    /// Names this process is claiming right now, and the signal that one
    /// of them is done.
    pub(crate) exporting: Mutex<HashSet<String>>,
    pub(crate) exported: Condvar,
    pub(crate) publishers: Mutex<HashMap<String, Publisher<'static>>>,
    fixtures: Mutex<Option<Fixtures>>,
    janitor: Mutex<Option<JoinHandle<()>>>,
    pub(crate) closed: AtomicBool,
}

/// Locks a mutex whose data stays consistent across a panic (maps of
/// declarations that are inserted or removed whole).
pub(crate) fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Session {
    /// Opens a session: connects to the configured peers, declares the
    /// node's liveliness token `NS/node/<node>` and starts listening for
    /// reports and stops. Fails with [`NetError::NodeTaken`] when a live
    /// session already has the node name.
    pub fn open(config: NetConfig) -> Result<Session, NetError> {
        config.validate()?;
        let auth_file = match &config.auth {
            Some((user, password)) => Some(AuthFile::write(user, password)?),
            None => None,
        };
        let zenoh_config = config.zenoh_config(auth_file.as_ref())?;
        let opened = zenoh::open(zenoh_config).wait();
        // zenoh has read the dictionary while opening.
        drop(auth_file);
        let zenoh = opened.map_err(|error| NetError::Open(crate::error::zenoh_text(error)))?;
        match Session::start(config, zenoh.clone()) {
            Ok(session) => Ok(session),
            Err(error) => {
                let _ = zenoh.close().wait();
                Err(error)
            }
        }
    }

    fn start(config: NetConfig, zenoh: zenoh::Session) -> Result<Session, NetError> {
        let keys = Keys::new(&config.namespace);
        let me = config.node.clone();
        let directory = Arc::new(Directory::default());
        let tokens = {
            let directory = Arc::clone(&directory);
            let keys = keys.clone();
            zenoh
                .liveliness()
                .declare_subscriber(keys.all_tokens())
                .history(true)
                .callback(move |sample| {
                    if let Some(token) = keys.token(sample.key_expr().as_str()) {
                        directory.apply(token, sample.kind() == SampleKind::Put);
                    }
                })
                .wait()
                .map_err(zenoh_error)?
        };
        let taken = live_tokens(&zenoh, &keys, &keys.node(&me))?
            .into_iter()
            .any(|token| token == Token::Node(me.clone()));
        if taken {
            return Err(NetError::NodeTaken(me));
        }
        let node = zenoh
            .liveliness()
            .declare_token(keys.node(&me))
            .wait()
            .map_err(zenoh_error)?;
        let server = Arc::new(Server {
            inbox: Inbox::new(config.queue_items, config.queue_bytes),
            pending: Pending::new(config.queue_items.saturating_mul(4)),
            max_payload: config.max_payload,
            keys: keys.clone(),
            node: me.clone(),
            zenoh: zenoh.clone(),
            closed: AtomicBool::new(false),
        });
        let reports = subscribe(&zenoh, keys.report(&me), &server, Server::on_report)?;
        let stops = subscribe(&zenoh, keys.stop(&me), &server, Server::on_stop)?;
        let janitor = start_janitor(&server).map_err(|error| NetError::Open(error.to_string()))?;
        Ok(Session {
            config,
            keys,
            zenoh,
            directory,
            server,
            exports: Mutex::new(HashMap::new()),
            exporting: Mutex::new(HashSet::new()),
            exported: Condvar::new(),
            publishers: Mutex::new(HashMap::new()),
            fixtures: Mutex::new(Some(Fixtures {
                node,
                tokens,
                reports,
                stops,
            })),
            janitor: Mutex::new(Some(janitor)),
            closed: AtomicBool::new(false),
        })
    }

    /// This session's node name.
    pub fn node(&self) -> &str {
        &self.config.node
    }

    /// The configuration the session was opened with.
    pub fn config(&self) -> &NetConfig {
        &self.config
    }

    pub fn is_closed(&self) -> bool {
        self.closed.load(Ordering::Acquire)
    }

    pub(crate) fn check_open(&self) -> Result<(), NetError> {
        if self.is_closed() {
            Err(NetError::Closed)
        } else {
            Ok(())
        }
    }

    /// The other live nodes of the namespace, sorted.
    pub fn peers(&self) -> Result<Vec<String>, NetError> {
        self.check_open()?;
        let tables = self.directory.lock();
        Ok(tables
            .nodes
            .iter()
            .filter(|node| **node != self.config.node)
            .cloned()
            .collect())
    }

    /// The names live peers serve, with the node serving each, sorted.
    pub fn remote_names(&self) -> Result<Vec<(String, String)>, NetError> {
        self.check_open()?;
        let tables = self.directory.lock();
        Ok(tables
            .serves
            .iter()
            .flat_map(|(name, nodes)| nodes.iter().map(move |node| (name, node)))
            .filter(|(_, node)| **node != self.config.node)
            .map(|(name, node)| (name.clone(), node.clone()))
            .collect())
    }

    /// The node serving `name`: this one if it exports it, else the live
    /// peer that does; `None` if nobody does.
    pub fn owner(&self, name: &str) -> Result<Option<String>, NetError> {
        self.check_open()?;
        if lock(&self.exports).contains_key(name) {
            return Ok(Some(self.config.node.clone()));
        }
        let tables = self.directory.lock();
        let remote = tables
            .serves
            .get(name)
            .and_then(|nodes| nodes.iter().find(|node| **node != self.config.node));
        Ok(remote.cloned())
    }

    /// The names this session exports, sorted.
    pub fn exported(&self) -> Vec<String> {
        let mut names: Vec<String> = lock(&self.exports).keys().cloned().collect();
        names.sort();
        names
    }

    /// Waits up to `timeout` until `node` is a live peer; whether it is.
    pub fn wait_for_peer(&self, node: &str, timeout: Duration) -> bool {
        self.directory.wait_until(timeout, |tables| tables.nodes.contains(node))
    }

    /// Waits up to `timeout` until `name` is served by `node` (`Some`) or
    /// by nobody (`None`) as far as this session sees; whether it is.
    pub fn wait_for_owner(&self, name: &str, node: Option<&str>, timeout: Duration) -> bool {
        self.directory.wait_until(timeout, |tables| match node {
            Some(node) => tables.serves(name, node),
            None => !tables.serves.contains_key(name),
        })
    }

    /// The next incoming message, waiting up to `timeout` (`None`: without
    /// limit) in slices of 50 ms between which `keep_waiting` may end the
    /// wait with [`NetError::Interrupted`]; `Ok(None)` when nothing came.
    pub fn next_incoming(
        &self,
        timeout: Option<Duration>,
        keep_waiting: &mut dyn FnMut() -> bool,
    ) -> Result<Option<Incoming>, NetError> {
        self.check_open()?;
        self.server.inbox.pop(timeout, keep_waiting)
    }

    /// Waits up to `timeout` until what arrived has waited for `stall`
    /// with no consumer of [`Session::next_incoming`] taking any: all of
    /// them are busy, and one more would help. Whether that happened.
    pub fn wait_stalled(
        &self,
        stall: Duration,
        timeout: Option<Duration>,
        keep_waiting: &mut dyn FnMut() -> bool,
    ) -> Result<bool, NetError> {
        self.check_open()?;
        self.server.inbox.wait_stalled(stall, timeout, keep_waiting)
    }

    /// Answers request `id` with `text`, from any thread. `Ok(false)` when
    /// the request is no longer waiting: answered already, or dropped
    /// because its caller gave up.
    pub fn reply(&self, id: u64, text: &str) -> Result<bool, NetError> {
        self.check_open()?;
        self.server.reply(id, text)
    }

    /// Withdraws every name and closes the zenoh session; waits and calls
    /// in other threads end with [`NetError::Closed`]. Closing twice is
    /// harmless.
    pub fn close(&self) -> Result<(), NetError> {
        if self.closed.swap(true, Ordering::AcqRel) {
            return Ok(());
        }
        self.server.close();
        let exports: Vec<Export> = lock(&self.exports).drain().map(|(_, export)| export).collect();
        for export in exports {
            undeclare(export);
        }
        lock(&self.publishers).clear();
        if let Some(fixtures) = lock(&self.fixtures).take() {
            let _ = fixtures.node.undeclare().wait();
            let _ = fixtures.reports.undeclare().wait();
            let _ = fixtures.stops.undeclare().wait();
            let _ = fixtures.tokens.undeclare().wait();
        }
        let closed = self.zenoh.close().wait().map_err(zenoh_error);
        self.directory.wake();
        self.exported.notify_all();
        if let Some(janitor) = lock(&self.janitor).take() {
            let _ = janitor.join();
        }
        closed
    }
}

/// Undeclares what an export declared, the serve token first, so that
/// callers stop sending before the queryable goes.
pub(crate) fn undeclare(export: Export) {
    let _ = export.serve.undeclare().wait();
    let _ = export.queryable.undeclare().wait();
    let _ = export.one_way.undeclare().wait();
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.close();
    }
}

/// A subscriber on `key` whose samples go to `take` of the server.
fn subscribe(
    zenoh: &zenoh::Session,
    key: String,
    server: &Arc<Server>,
    take: fn(&Server, Sample),
) -> Result<Subscriber<()>, NetError> {
    let server = Arc::clone(server);
    zenoh
        .declare_subscriber(key)
        .callback(move |sample| take(&server, sample))
        .wait()
        .map_err(zenoh_error)
}

/// The live tokens matching `key`, as a liveliness query gathers them.
pub(crate) fn live_tokens(zenoh: &zenoh::Session, keys: &Keys, key: &str) -> Result<Vec<Token>, NetError> {
    let replies = zenoh
        .liveliness()
        .get(key)
        .timeout(LIVELINESS_QUERY)
        .wait()
        .map_err(zenoh_error)?;
    let mut tokens = Vec::new();
    while let Ok(reply) = replies.recv() {
        // An error reply is zenoh's timeout: what came before counts.
        if let Ok(sample) = reply.result() {
            if let Some(token) = keys.token(sample.key_expr().as_str()) {
                tokens.push(token);
            }
        }
    }
    Ok(tokens)
}
