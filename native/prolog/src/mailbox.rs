//! Claims of the PAR_II mailboxes (`library(proloop/mailbox)`).
//!
//! A list posted to a mailbox is run by whoever claims it first: the
//! mailbox thread, or the sender taking it back. Each mailbox keeps its
//! requests not yet ended in a table of its own, a blob written
//! `<proloop_mailbox>(N)`, so that a claim is one step under the table's
//! lock: no dynamic fact is asserted or retracted for a list, and no atom
//! is made for it. A request is named by an integer unique in the
//! process, so that its answer cannot be taken for another's.
//!
//! The table also tells whether a request waits behind another that the
//! mailbox thread is running (a sender takes its lists back only from a
//! busy thread), and whether a request is still queued or running, which
//! the wait-for graph of `library(proloop/critical)` asks. A mailbox that
//! is closed takes no more requests, and its thread ends once those it
//! took have ended: so a post needs no lock against the closing of the
//! mailbox it found.
//!
//! An emergency stop withdraws every request queued at that moment:
//! withdrawals are counted, and each request remembers how many there
//! were when it was made, so that withdrawing costs nothing per request
//! and a request claimed later learns which withdrawal caught it.

use crate::terms::{raise, read_count, Fault, KnownAtom, KnownFunctor};
use std::cmp::Ordering as Order;
use std::collections::HashMap;
use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use swipl::fli;
use swipl::prelude::*;

/// Where a request not yet ended is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// In the queue, made when `withdrawals` withdrawals had been made.
    Queued { withdrawals: u64 },
    /// Claimed by the mailbox thread, which runs it.
    Running,
}

/// What the claimant of a request is to do with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Run,
    /// Answer it as withdrawn by withdrawal number N (counted from 1).
    Withdrawn(u64),
}

/// Who claims a request.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claimant {
    /// The mailbox thread, which is busy while it runs the request.
    Server,
    /// The sender, taking its request back.
    Sender,
}

/// The requests of one mailbox that have not ended.
#[derive(Debug, Default)]
pub struct Requests {
    requests: HashMap<u64, State>,
    running: Option<u64>,
    closed: bool,
}

impl Requests {
    /// Records request `id` as queued; false once the mailbox is closed.
    pub fn queue(&mut self, id: u64, withdrawals: u64) -> bool {
        if self.closed {
            return false;
        }
        self.requests.insert(id, State::Queued { withdrawals });
        true
    }

    /// Takes no more requests; those queued before still run.
    pub fn close(&mut self) {
        self.closed = true;
    }

    /// Closed, and every request queued before has ended.
    pub fn drained(&self) -> bool {
        self.closed && self.requests.is_empty()
    }

    /// Claims request `id` if it is still queued; `withdrawals` is the
    /// number made so far. A withdrawn request ends as it is claimed; a
    /// request the sender takes back ends too, as the mailbox no longer
    /// has it; one the server claims to run is running until served.
    pub fn claim(&mut self, id: u64, claimant: Claimant, withdrawals: u64) -> Option<Outcome> {
        let made = match self.requests.get(&id) {
            Some(&State::Queued { withdrawals }) => withdrawals,
            _ => return None,
        };
        if withdrawals > made {
            self.requests.remove(&id);
            return Some(Outcome::Withdrawn(made + 1));
        }
        match claimant {
            Claimant::Server => {
                self.requests.insert(id, State::Running);
                self.running = Some(id);
            }
            Claimant::Sender => {
                self.requests.remove(&id);
            }
        }
        Some(Outcome::Run)
    }

    /// Ends request `id`, which the server ran.
    pub fn served(&mut self, id: u64) {
        self.requests.remove(&id);
        if self.running == Some(id) {
            self.running = None;
        }
    }

    pub fn state(&self, id: u64) -> Option<State> {
        self.requests.get(&id).copied()
    }

    /// Request `id` is queued while the mailbox thread runs another.
    pub fn blocked(&self, id: u64) -> bool {
        self.running.is_some() && matches!(self.requests.get(&id), Some(State::Queued { .. }))
    }
}

/// A mailbox's table, as its blob holds it.
pub struct Mailbox {
    id: u64,
    requests: Mutex<Requests>,
}

impl Mailbox {
    fn lock(&self) -> MutexGuard<'_, Requests> {
        // Every update of the table is a single insertion or removal; a
        // poisoned lock still guards a whole table.
        self.requests.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

wrapped_arc_blob!("proloop_mailbox", MailboxBlob, Mailbox);

impl WrappedArcBlobImpl for MailboxBlob {
    fn write(this: &Mailbox, stream: &mut PrologStream) -> std::io::Result<()> {
        write!(stream, "<proloop_mailbox>({})", this.id)
    }

    /// Mailboxes sort in the order they were made.
    fn compare(this: &Mailbox, other: &Mailbox) -> Order {
        this.id.cmp(&other.id)
    }
}

static NEXT_MAILBOX: AtomicU64 = AtomicU64::new(1);
static NEXT_REQUEST: AtomicU64 = AtomicU64::new(1);
static WITHDRAWALS: AtomicU64 = AtomicU64::new(0);

static RUN: KnownAtom = KnownAtom::new("run");
static QUEUED: KnownAtom = KnownAtom::new("queued");
static RUNNING: KnownAtom = KnownAtom::new("running");
static WITHDRAWN: KnownFunctor = KnownFunctor::new("withdrawn", 1);

/// The mailbox of `term`: an instantiation error for a variable and a
/// type error for anything but a mailbox.
fn read_mailbox<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<Arc<Mailbox>> {
    if term.is_var() {
        return raise(context, Fault::Instantiation);
    }
    match <MailboxBlob as TermGetable>::get(term) {
        Some(blob) => Ok(blob.0),
        None => {
            let error = term! {context: error(type_error(mailbox, #term), _)}?;
            context.raise_exception(&error)
        }
    }
}

/// A request id: a positive integer.
fn read_request<C: QueryableContextType>(context: &Context<C>, term: &Term) -> PrologResult<u64> {
    if term.is_var() {
        return raise(context, Fault::Instantiation);
    }
    if unsafe { fli::PL_is_integer(term.term_ptr()) } == 0 {
        return raise(context, Fault::NotInteger(term.term_ptr()));
    }
    match read_count(term.term_ptr(), "mailbox_request") {
        Ok(id) if id > 0 => Ok(id),
        _ => raise(
            context,
            Fault::Malformed {
                domain: "mailbox_request",
                culprit: term.term_ptr(),
            },
        ),
    }
}

/// Claims request `id_term` of `mailbox_term` for `claimant`, unifying
/// `outcome_term` with `run` or `withdrawn(N)`; fails if it is not queued.
fn claim<C: QueryableContextType>(
    context: &Context<C>,
    mailbox_term: &Term,
    id_term: &Term,
    claimant: Claimant,
    outcome_term: &Term,
) -> PrologResult<()> {
    let mailbox = read_mailbox(context, mailbox_term)?;
    let id = read_request(context, id_term)?;
    let withdrawals = WITHDRAWALS.load(Ordering::SeqCst);
    let claimed = mailbox.lock().claim(id, claimant, withdrawals);
    let unified = match claimed {
        None => false,
        Some(Outcome::Run) => unsafe { fli::PL_unify_atom(outcome_term.term_ptr(), RUN.get()) != 0 },
        Some(Outcome::Withdrawn(number)) => unsafe {
            let outcome = outcome_term.term_ptr();
            let argument = fli::PL_new_term_ref();
            fli::PL_unify_functor(outcome, WITHDRAWN.get()) != 0
                && fli::PL_get_arg(1, outcome, argument) != 0
                && fli::PL_unify_uint64(argument, number) != 0
        },
    };
    into_prolog_result(unified)
}

predicates! {
    /// mailbox_native(-Mailbox): the table of a new mailbox.
    semidet fn mailbox_native(_context, mailbox_term) {
        let mailbox = Mailbox {
            id: NEXT_MAILBOX.fetch_add(1, Ordering::Relaxed),
            requests: Mutex::new(Requests::default()),
        };
        mailbox_term.unify(MailboxBlob(Arc::new(mailbox)))
    }

    /// mailbox_request_native(+Mailbox, ?Id): queues request Id at
    /// Mailbox; a new request when Id is unbound, else one its sender took
    /// back and gives back under the same name. Fails once Mailbox is
    /// closed.
    semidet fn mailbox_request_native(context, mailbox_term, id_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        let id = if id_term.is_var() {
            NEXT_REQUEST.fetch_add(1, Ordering::Relaxed)
        } else {
            read_request(context, id_term)?
        };
        if !mailbox.lock().queue(id, WITHDRAWALS.load(Ordering::SeqCst)) {
            return Err(PrologError::Failure);
        }
        id_term.unify(id)
    }

    /// mailbox_close_native(+Mailbox): Mailbox takes no more requests.
    semidet fn mailbox_close_native(context, mailbox_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        mailbox.lock().close();
        Ok(())
    }

    /// mailbox_drained_native(+Mailbox): Mailbox is closed and every
    /// request it took has ended.
    semidet fn mailbox_drained_native(context, mailbox_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        let drained = mailbox.lock().drained();
        into_prolog_result(drained)
    }

    /// mailbox_serve_native(+Mailbox, +Id, -Outcome): the mailbox thread
    /// claims request Id; fails if it was taken back.
    semidet fn mailbox_serve_native(context, mailbox_term, id_term, outcome_term) {
        claim(context, mailbox_term, id_term, Claimant::Server, outcome_term)
    }

    /// mailbox_take_native(+Mailbox, +Id, -Outcome): the sender takes
    /// request Id back; fails if the mailbox thread has it.
    semidet fn mailbox_take_native(context, mailbox_term, id_term, outcome_term) {
        claim(context, mailbox_term, id_term, Claimant::Sender, outcome_term)
    }

    /// mailbox_served_native(+Mailbox, +Id): the mailbox thread has run
    /// request Id.
    semidet fn mailbox_served_native(context, mailbox_term, id_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        let id = read_request(context, id_term)?;
        mailbox.lock().served(id);
        Ok(())
    }

    /// mailbox_request_state_native(+Mailbox, +Id, -State): State is
    /// `queued` or `running`; fails once request Id has ended.
    semidet fn mailbox_request_state_native(context, mailbox_term, id_term, state_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        let id = read_request(context, id_term)?;
        let state = mailbox.lock().state(id);
        let unified = match state {
            None => false,
            Some(State::Queued { .. }) => unsafe { fli::PL_unify_atom(state_term.term_ptr(), QUEUED.get()) != 0 },
            Some(State::Running) => unsafe { fli::PL_unify_atom(state_term.term_ptr(), RUNNING.get()) != 0 },
        };
        into_prolog_result(unified)
    }

    /// mailbox_blocked_native(+Mailbox, +Id): request Id is queued while
    /// the mailbox thread runs another.
    semidet fn mailbox_blocked_native(context, mailbox_term, id_term) {
        let mailbox = read_mailbox(context, mailbox_term)?;
        let id = read_request(context, id_term)?;
        let blocked = mailbox.lock().blocked(id);
        into_prolog_result(blocked)
    }

    /// mailbox_withdraw_native(-Number): withdraws every request queued
    /// now, in every mailbox; Number counts the withdrawals, from 1.
    semidet fn mailbox_withdraw_native(_context, number_term) {
        let number = WITHDRAWALS.fetch_add(1, Ordering::SeqCst) + 1;
        number_term.unify(number)
    }

    /// mailbox_withdrawals_native(-Count): the withdrawals made so far.
    semidet fn mailbox_withdrawals_native(_context, count_term) {
        count_term.unify(WITHDRAWALS.load(Ordering::SeqCst))
    }
}

pub fn register() {
    register_mailbox_native();
    register_mailbox_request_native();
    register_mailbox_close_native();
    register_mailbox_drained_native();
    register_mailbox_serve_native();
    register_mailbox_take_native();
    register_mailbox_served_native();
    register_mailbox_request_state_native();
    register_mailbox_blocked_native();
    register_mailbox_withdraw_native();
    register_mailbox_withdrawals_native();
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table holding each request of `requests`, (id, withdrawals made).
    fn queued(requests: &[(u64, u64)]) -> Requests {
        let mut table = Requests::default();
        for &(id, withdrawals) in requests {
            assert!(table.queue(id, withdrawals));
        }
        table
    }

    #[test]
    fn a_closed_mailbox_drains() {
        let mut requests = queued(&[(1, 0)]);
        requests.close();
        assert!(!requests.queue(2, 0));
        assert!(!requests.drained());
        assert_eq!(requests.claim(1, Claimant::Server, 0), Some(Outcome::Run));
        assert!(!requests.drained());
        requests.served(1);
        assert!(requests.drained());
    }

    #[test]
    fn the_first_claim_wins() {
        let mut requests = queued(&[(1, 0)]);
        assert_eq!(requests.claim(1, Claimant::Sender, 0), Some(Outcome::Run));
        assert_eq!(requests.claim(1, Claimant::Server, 0), None);
        assert_eq!(requests.state(1), None);
    }

    #[test]
    fn queued_requests_are_blocked_until_served() {
        let mut requests = queued(&[(1, 0), (2, 0), (3, 0)]);
        assert!(!requests.blocked(2));
        assert_eq!(requests.claim(1, Claimant::Server, 0), Some(Outcome::Run));
        assert!(!requests.blocked(1));
        assert!(requests.blocked(2));
        assert_eq!(requests.state(1), Some(State::Running));
        assert_eq!(requests.claim(1, Claimant::Sender, 0), None);
        assert_eq!(requests.claim(2, Claimant::Sender, 0), Some(Outcome::Run));
        assert!(!requests.blocked(2));
        assert!(requests.blocked(3));
        requests.served(1);
        assert!(!requests.blocked(3));
        assert_eq!(requests.state(1), None);
    }

    #[test]
    fn a_withdrawal_catches_what_is_queued_then() {
        let mut requests = queued(&[(1, 0), (2, 0), (3, 1)]);
        assert_eq!(requests.claim(1, Claimant::Server, 1), Some(Outcome::Withdrawn(1)));
        assert!(!requests.blocked(3));
        assert_eq!(requests.claim(2, Claimant::Sender, 2), Some(Outcome::Withdrawn(1)));
        assert_eq!(requests.claim(3, Claimant::Server, 1), Some(Outcome::Run));
        assert_eq!(requests.state(2), None);
    }

    #[test]
    fn a_running_request_is_not_withdrawn() {
        let mut requests = queued(&[(1, 0)]);
        assert_eq!(requests.claim(1, Claimant::Server, 0), Some(Outcome::Run));
        assert_eq!(requests.claim(1, Claimant::Server, 1), None);
        assert_eq!(requests.state(1), Some(State::Running));
    }

    #[test]
    fn serving_an_unknown_request_leaves_the_running_one() {
        let mut requests = queued(&[(1, 0)]);
        requests.claim(1, Claimant::Server, 0);
        assert!(requests.queue(2, 0));
        requests.served(7);
        assert!(requests.blocked(2));
    }
}
