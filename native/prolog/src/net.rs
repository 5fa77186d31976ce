//! Foreign predicates of `library(proloop/net)`: the zenoh session of
//! `proloop_net`, one per process.
//!
//! The session lives in a process-wide slot; a predicate takes its own
//! reference and lets go of the slot before it waits, so that a call
//! waiting for a reply never holds up another thread, and closing the
//! session ends every wait. Waits poll Prolog's signals every 50 ms at
//! most: a signal that raises (an emergency stop, `call_with_time_limit/2`)
//! ends the wait with its exception.
//!
//! With no session open, every predicate but `net_open_native/8` and
//! `net_close_native/0` raises `existence_error(net_session, proloop)`.

// The predicates' arities are the Prolog interface's.
#![allow(clippy::too_many_arguments)]

use crate::kinematics::unify_result;
use crate::terms::{raise, raise_domain_message, raise_message, read_float, read_integer, read_list, Fault};
use proloop_net::{check_credentials, names, Incoming, NetConfig, NetError, Session};
use std::os::raw::{c_char, c_int, c_uint, c_void};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;
use swipl::fli::{self, term_t};
use swipl::prelude::*;

/// How long what arrived may wait, with every serving thread busy, before
/// library(proloop/net) starts another serving thread.
const SERVERS_STALL: Duration = Duration::from_millis(10);

static SESSION: Mutex<Option<Arc<Session>>> = Mutex::new(None);

fn slot() -> MutexGuard<'static, Option<Arc<Session>>> {
    // The slot is replaced whole: a panic cannot leave it half-written.
    SESSION.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Handles pending signals; false once one of them raised an exception.
fn keep_waiting() -> bool {
    unsafe { fli::PL_handle_signals() >= 0 }
}

fn no_session<C: QueryableContextType, R>(context: &Context<C>) -> PrologResult<R> {
    let formal = term! {context: existence_error(net_session, proloop)}?;
    raise_message(context, &formal, "no network session is open (net_open/1)")
}

/// The open session.
fn session<C: QueryableContextType>(context: &Context<C>) -> PrologResult<Arc<Session>> {
    let session = slot().clone();
    match session {
        Some(session) if !session.is_closed() => Ok(session),
        _ => no_session(context),
    }
}

/// Raises `error` of an operation on `culprit` (the name, node or
/// payload argument the error is about).
fn raise_net<C: QueryableContextType, R>(context: &Context<C>, error: NetError, culprit: &Term) -> PrologResult<R> {
    let message = error.to_string();
    match error {
        NetError::Closed => no_session(context),
        NetError::Interrupted => Err(PrologError::Exception),
        NetError::Timeout => {
            let ball = term! {context: time_limit_exceeded}?;
            context.raise_exception(&ball)
        }
        NetError::InvalidNode { .. } => raise_domain_message(context, "net_node", culprit, &message),
        NetError::InvalidNamespace { .. } => raise_domain_message(context, "net_namespace", culprit, &message),
        NetError::InvalidName { .. } => raise_domain_message(context, "net_name", culprit, &message),
        NetError::InvalidEndpoint { endpoint, .. } => {
            let endpoint = Atom::new(&endpoint);
            let culprit = term! {context: #&endpoint}?;
            raise_domain_message(context, "net_endpoint", &culprit, &message)
        }
        NetError::InvalidAuth { .. } => raise_domain_message(context, "net_user", culprit, &message),
        NetError::InvalidConfig { .. } => raise_domain_message(context, "net_lease", culprit, &message),
        NetError::NodeTaken(_) => {
            let formal = term! {context: permission_error(create, net_node, #culprit)}?;
            raise_message(context, &formal, &message)
        }
        NetError::Taken { .. } => {
            let formal = term! {context: permission_error(create, object, #culprit)}?;
            raise_message(context, &formal, &message)
        }
        NetError::NoSuchObject(_) => {
            let formal = term! {context: existence_error(object, #culprit)}?;
            raise_message(context, &formal, &message)
        }
        NetError::TooLarge { size, .. } => {
            let size = size as u64;
            let culprit = term! {context: #size}?;
            raise_domain_message(context, "net_payload", &culprit, &message)
        }
        NetError::Protocol(_) => raise_domain_message(context, "net_reply", culprit, &message),
        NetError::Open(_) | NetError::Zenoh(_) => {
            let formal = term! {context: resource_error(net_session)}?;
            raise_message(context, &formal, &message)
        }
    }
}

/// The UTF-8 text of an atom or string; `None` for anything else.
fn text_of(term: term_t, flags: u32) -> Option<String> {
    let mut length = 0usize;
    let mut chars: *mut c_char = std::ptr::null_mut();
    let flags = (flags | fli::REP_UTF8 | fli::BUF_DISCARDABLE) as c_uint;
    if unsafe { fli::PL_get_nchars(term, &mut length, &mut chars, flags) } == 0 {
        return None;
    }
    let bytes = unsafe { std::slice::from_raw_parts(chars as *const u8, length) };
    std::str::from_utf8(bytes).ok().map(str::to_string)
}

fn raise_type<C: QueryableContextType, R>(context: &Context<C>, term: &Term, atom_only: bool) -> PrologResult<R> {
    if term.is_var() {
        return raise(context, Fault::Instantiation);
    }
    let error = if atom_only {
        term! {context: error(type_error(atom, #term), _)}?
    } else {
        term! {context: error(type_error(text, #term), _)}?
    };
    context.raise_exception(&error)
}

/// An atom's name: a node or object name.
fn atom_text<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<String> {
    match text_of(term.term_ptr(), fli::CVT_ATOM) {
        Some(text) => Ok(text),
        None => raise_type(context, term, true),
    }
}

/// A payload: a string or an atom.
fn payload_text<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<String> {
    match text_of(term.term_ptr(), fli::CVT_ATOM | fli::CVT_STRING) {
        Some(text) => Ok(text),
        None => raise_type(context, term, false),
    }
}

/// A list of endpoints, atoms or strings.
fn endpoints<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<Vec<String>> {
    let read = read_list(term.term_ptr(), |item| {
        if unsafe { fli::PL_is_variable(item) } != 0 {
            return Err(Fault::Instantiation);
        }
        // Copied: the reader reuses `item` for the next element.
        text_of(item, fli::CVT_ATOM | fli::CVT_STRING).ok_or_else(|| Fault::Malformed {
            domain: "net_endpoint",
            culprit: unsafe { fli::PL_copy_term_ref(item) },
        })
    });
    read.or_else(|fault| raise(context, fault))
}

/// A timeout: seconds, 0 or more, or `infinite` (`None`).
fn timeout<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<Option<Duration>> {
    if text_of(term.term_ptr(), fli::CVT_ATOM).as_deref() == Some("infinite") {
        return Ok(None);
    }
    let seconds = match read_float(term.term_ptr()) {
        Ok(seconds) => seconds,
        Err(Fault::Instantiation) => return raise(context, Fault::Instantiation),
        Err(Fault::NotFinite(_)) if unsafe { fli::PL_is_number(term.term_ptr()) } != 0 => f64::INFINITY,
        Err(_) => {
            let error = term! {context: error(type_error(timeout, #term), _)}?;
            return context.raise_exception(&error);
        }
    };
    if seconds.is_nan() || seconds < 0.0 {
        let error = term! {context: error(domain_error(timeout, #term), _)}?;
        return context.raise_exception(&error);
    }
    // Beyond what a Duration holds is as good as infinite.
    Ok(Duration::try_from_secs_f64(seconds).ok())
}

fn unify_text(term: term_t, kind: u32, text: &str) -> bool {
    let flags = (kind | fli::REP_UTF8) as c_int;
    unsafe { fli::PL_unify_chars(term, flags, text.len(), text.as_ptr() as *const c_char) != 0 }
}

fn put_text(term: term_t, kind: u32, text: &str) -> bool {
    let flags = (kind | fli::REP_UTF8) as c_int;
    unsafe { fli::PL_put_chars(term, flags, text.len(), text.as_ptr() as *const c_char) != 0 }
}

/// Unifies `term` with `Name(Args)`, each argument an atom (`PL_ATOM`),
/// a string (`PL_STRING`) or, for `PL_INTEGER`, the decimal text of an id.
fn unify_compound(term: term_t, name: &str, arguments: &[(u32, &str)]) -> bool {
    unsafe {
        let refs = fli::PL_new_term_refs(arguments.len() as c_int);
        for (index, (kind, text)) in arguments.iter().enumerate() {
            let argument = refs + index;
            let put = if *kind == fli::PL_INTEGER {
                text.parse::<i64>().is_ok_and(|id| fli::PL_put_int64(argument, id) != 0)
            } else {
                put_text(argument, *kind, text)
            };
            if !put {
                return false;
            }
        }
        let functor = fli::PL_new_functor(
            fli::PL_new_atom_nchars(name.len(), name.as_ptr() as *const c_char),
            arguments.len() as _,
        );
        let compound = fli::PL_new_term_ref();
        fli::PL_cons_functor_v(compound, functor, refs) != 0 && fli::PL_unify(term, compound) != 0
    }
}

fn unify_incoming(term: term_t, incoming: &Incoming) -> bool {
    const ATOM: u32 = fli::PL_ATOM;
    const STRING: u32 = fli::PL_STRING;
    match incoming {
        Incoming::Request {
            id,
            name,
            payload,
            from,
        } => {
            let id = id.to_string();
            unify_compound(
                term,
                "request",
                &[(fli::PL_INTEGER, &id), (ATOM, name), (STRING, payload), (ATOM, from)],
            )
        }
        Incoming::OneWay { name, payload, from } => {
            unify_compound(term, "one_way", &[(ATOM, name), (STRING, payload), (ATOM, from)])
        }
        Incoming::Report { from, payload } => unify_compound(term, "report", &[(ATOM, from), (STRING, payload)]),
        Incoming::Stop { from } => unify_compound(term, "stop", &[(ATOM, from)]),
    }
}

/// The argument of net_open_native/8 an error of `Session::open` is about
/// (an endpoint error names its endpoint itself).
#[derive(Debug, PartialEq, Eq)]
enum OpenArgument {
    Node,
    Namespace,
    Lease,
    User,
}

fn blamed(error: &NetError) -> OpenArgument {
    match error {
        NetError::InvalidNamespace { .. } => OpenArgument::Namespace,
        // The lease is the only figure of the configuration the
        // predicate passes.
        NetError::InvalidConfig { .. } => OpenArgument::Lease,
        NetError::InvalidAuth { .. } => OpenArgument::User,
        _ => OpenArgument::Node,
    }
}

/// Closes the session when Prolog halts, before the process exits: zenoh
/// must not be shut down from `atexit`.
unsafe extern "C" fn close_at_halt(_status: c_int, _closure: *mut c_void) -> c_int {
    let session = slot().take();
    if let Some(session) = session {
        let _ = session.close();
    }
    0
}

predicates! {
    /// net_open_native(+Node, +Namespace, +Listen, +Connect, +Multicast,
    /// +User, +Password, +Lease): User '' is no authentication; Lease in
    /// seconds.
    semidet fn net_open_native(
        context, node_term, namespace_term, listen_term, connect_term, multicast_term, user_term, password_term,
        lease_term
    ) {
        let node = atom_text(context, node_term)?;
        let namespace = atom_text(context, namespace_term)?;
        let listen = endpoints(context, listen_term)?;
        let connect = endpoints(context, connect_term)?;
        let multicast = match text_of(multicast_term.term_ptr(), fli::CVT_ATOM).as_deref() {
            Some("true") => true,
            Some("false") => false,
            _ if multicast_term.is_var() => return raise(context, Fault::Instantiation),
            _ => {
                let error = term! {context: error(type_error(bool, #multicast_term), _)}?;
                return context.raise_exception(&error);
            }
        };
        let user = payload_text(context, user_term)?;
        let password = payload_text(context, password_term)?;
        let lease = read_float(lease_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        let mut config = NetConfig::new(&node);
        config.namespace = namespace;
        config.listen = listen;
        config.connect = connect;
        config.multicast = multicast;
        if !user.is_empty() {
            if let Err(error) = check_credentials(&user, "password") {
                return raise_domain_message(context, "net_user", user_term, &error.to_string());
            }
            if let Err(error) = check_credentials("user", &password) {
                let hidden = term! {context: hidden}?;
                return raise_domain_message(context, "net_password", &hidden, &error.to_string());
            }
            config.auth = Some((user, password));
        }
        let lease_range = "the lease is 0.1 to 3600 seconds";
        match Duration::try_from_secs_f64(lease) {
            Ok(lease) => config.lease = lease,
            Err(_) => return raise_domain_message(context, "net_lease", lease_term, lease_range),
        }
        let mut slot = slot();
        if slot.as_ref().is_some_and(|session| !session.is_closed()) {
            let formal = term! {context: permission_error(open, net_session, #node_term)}?;
            return raise_message(context, &formal, "a network session is open already (net_close/0 first)");
        }
        match Session::open(config) {
            Ok(session) => {
                *slot = Some(Arc::new(session));
                Ok(())
            }
            Err(error) => {
                drop(slot);
                let culprit = match blamed(&error) {
                    OpenArgument::Namespace => namespace_term,
                    OpenArgument::Lease => lease_term,
                    OpenArgument::User => user_term,
                    OpenArgument::Node => node_term,
                };
                raise_net(context, error, culprit)
            }
        }
    }

    /// net_close_native: closes the session, if one is open.
    semidet fn net_close_native(context) {
        let session = slot().take();
        match session.map(|session| session.close()) {
            Some(Err(error)) => {
                let formal = term! {context: resource_error(net_session)}?;
                raise_message(context, &formal, &error.to_string())
            }
            _ => Ok(()),
        }
    }

    semidet fn net_node_native(context, node_term) {
        let session = session(context)?;
        unify_result(context, unify_text(node_term.term_ptr(), fli::PL_ATOM, session.node()))
    }

    /// net_peers_native(-Nodes): the other live nodes, sorted.
    semidet fn net_peers_native(context, nodes_term) {
        let session = session(context)?;
        let peers = session.peers().or_else(|error| raise_net(context, error, nodes_term))?;
        let ok = crate::terms::unify_list(nodes_term.term_ptr(), &peers, |head, node| {
            unify_text(head, fli::PL_ATOM, node)
        });
        unify_result(context, ok)
    }

    /// net_export_native(+Name): serve Name to the network.
    semidet fn net_export_native(context, name_term) {
        let session = session(context)?;
        let name = atom_text(context, name_term)?;
        session.export(&name).or_else(|error| raise_net(context, error, name_term))
    }

    semidet fn net_unexport_native(context, name_term) {
        let session = session(context)?;
        let name = atom_text(context, name_term)?;
        session.unexport(&name).or_else(|error| raise_net(context, error, name_term))
    }

    /// net_remote_names_native(-Pairs): Name-Node for every name a live
    /// peer serves, sorted.
    semidet fn net_remote_names_native(context, pairs_term) {
        let session = session(context)?;
        let pairs = session.remote_names().or_else(|error| raise_net(context, error, pairs_term))?;
        let ok = crate::terms::unify_list(pairs_term.term_ptr(), &pairs, |head, (name, node)| {
            unify_compound(head, "-", &[(fli::PL_ATOM, name), (fli::PL_ATOM, node)])
        });
        unify_result(context, ok)
    }

    /// net_owner_native(+Name, -Node): the node serving Name, this one
    /// included; fails if none does.
    semidet fn net_owner_native(context, name_term, node_term) {
        let session = session(context)?;
        let name = atom_text(context, name_term)?;
        if let Some(fault) = names::chunk_fault(&name) {
            return raise_domain_message(context, "net_name", name_term, &fault);
        }
        match session.owner(&name).or_else(|error| raise_net(context, error, name_term))? {
            Some(node) => unify_result(context, unify_text(node_term.term_ptr(), fli::PL_ATOM, &node)),
            None => Err(PrologError::Failure),
        }
    }

    /// net_call_native(+Name, +Payload, +Timeout, -Reply): Timeout in
    /// seconds or `infinite`; Reply a string.
    semidet fn net_call_native(context, name_term, payload_term, timeout_term, reply_term) {
        let session = session(context)?;
        let name = atom_text(context, name_term)?;
        let payload = payload_text(context, payload_term)?;
        let timeout = timeout(context, timeout_term)?;
        match session.call(&name, &payload, timeout, &mut keep_waiting) {
            Ok(reply) => unify_result(context, unify_text(reply_term.term_ptr(), fli::PL_STRING, &reply)),
            Err(error) => raise_net(context, error, name_term),
        }
    }

    semidet fn net_post_native(context, name_term, payload_term) {
        let session = session(context)?;
        let name = atom_text(context, name_term)?;
        let payload = payload_text(context, payload_term)?;
        session.post(&name, &payload).or_else(|error| raise_net(context, error, name_term))
    }

    semidet fn net_report_native(context, node_term, payload_term) {
        let session = session(context)?;
        let node = atom_text(context, node_term)?;
        let payload = payload_text(context, payload_term)?;
        session.report(&node, &payload).or_else(|error| raise_net(context, error, node_term))
    }

    semidet fn net_stop_native(context, node_term) {
        let session = session(context)?;
        let node = atom_text(context, node_term)?;
        session.stop(&node).or_else(|error| raise_net(context, error, node_term))
    }

    /// net_next_incoming_native(+Timeout, -Incoming): fails when nothing
    /// came within Timeout (seconds or `infinite`).
    semidet fn net_next_incoming_native(context, timeout_term, incoming_term) {
        let session = session(context)?;
        let timeout = timeout(context, timeout_term)?;
        match session.next_incoming(timeout, &mut keep_waiting) {
            Ok(Some(incoming)) => unify_result(context, unify_incoming(incoming_term.term_ptr(), &incoming)),
            Ok(None) => Err(PrologError::Failure),
            Err(error) => raise_net(context, error, timeout_term),
        }
    }

    /// net_wait_stalled_native(+Timeout): succeeds when what arrived has
    /// waited SERVERS_STALL with no serving thread taking any; fails when
    /// that did not happen within Timeout (seconds or `infinite`).
    semidet fn net_wait_stalled_native(context, timeout_term) {
        let session = session(context)?;
        let timeout = timeout(context, timeout_term)?;
        match session.wait_stalled(SERVERS_STALL, timeout, &mut keep_waiting) {
            Ok(true) => Ok(()),
            Ok(false) => Err(PrologError::Failure),
            Err(error) => raise_net(context, error, timeout_term),
        }
    }

    /// net_reply_native(+Id, +Text): answers request Id; a request no
    /// longer waiting (its caller gave up) is ignored.
    semidet fn net_reply_native(context, id_term, text_term) {
        let session = session(context)?;
        let id = read_integer(id_term.term_ptr()).or_else(|fault| raise(context, fault))?;
        let text = payload_text(context, text_term)?;
        let Ok(id) = u64::try_from(id) else {
            return Ok(());
        };
        match session.reply(id, &text) {
            Ok(_) => Ok(()),
            Err(error) => raise_net(context, error, text_term),
        }
    }
}

pub fn register() {
    register_net_open_native();
    register_net_wait_stalled_native();
    register_net_close_native();
    register_net_node_native();
    register_net_peers_native();
    register_net_export_native();
    register_net_unexport_native();
    register_net_remote_names_native();
    register_net_owner_native();
    register_net_call_native();
    register_net_post_native();
    register_net_report_native();
    register_net_stop_native();
    register_net_next_incoming_native();
    register_net_reply_native();
    unsafe {
        fli::PL_exit_hook(Some(close_at_halt), std::ptr::null_mut());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_errors_blame_their_argument() {
        let config = |change: fn(&mut NetConfig)| {
            let mut config = NetConfig::new("n");
            change(&mut config);
            config.validate().err().map(|error| blamed(&error))
        };
        assert_eq!(config(|_| {}), None);
        assert_eq!(config(|c| c.node = "a b".into()), Some(OpenArgument::Node));
        assert_eq!(config(|c| c.namespace = "a/b".into()), Some(OpenArgument::Namespace));
        assert_eq!(config(|c| c.lease = Duration::ZERO), Some(OpenArgument::Lease));
        assert_eq!(
            config(|c| c.auth = Some(("u:".into(), "p".into()))),
            Some(OpenArgument::User)
        );
        assert_eq!(blamed(&NetError::NodeTaken("n".into())), OpenArgument::Node);
    }
}
