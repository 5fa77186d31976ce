:- module(proloop_mailbox,
          [ post/3,                     % +Receiver, +Template, :Goal
            sync/0,
            sync/1,                     % +Timeout
            sync_activation/1,          % :Goal
            activation_result/3,        % :Goal, ?Template, -Result
            close_mailbox/1,            % +Receiver
            close_mailboxes/1,          % +Receivers
            cancel_all_mailboxes/1      % +Reason
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(aggregate)).
:- use_module(deadline).
:- use_module(names, [name_entry/3, remote_name/2]).
:- use_module(dispatch, [receiver_error/3]).
:- use_module(critical, [begin_wait/1]).
:- use_module(native,
              [ mailbox_native/1,
                mailbox_request_native/2,
                mailbox_close_native/1,
                mailbox_drained_native/1,
                mailbox_serve_native/3,
                mailbox_take_native/3,
                mailbox_served_native/2,
                mailbox_request_state_native/3,
                mailbox_blocked_native/2,
                mailbox_withdraw_native/1,
                mailbox_withdrawals_native/1
              ]).

/** <module> Mailboxes: PAR_II delivery and sync

Every object that receives a posted list of messages gets a mailbox: a
message queue served by a persistent thread of its own, which runs the
lists in the order they arrive.  So the lists one sender posts to one
receiver run one after another, in order, and different receivers run
at the same time.  The thread ends and the queue goes when the object is
destroyed (close_mailbox/1).  The port of an instance, port(Instance),
is a receiver of its own (library(proloop/ports)), whose mailbox goes
with the instance.

A sender keeps the lists it posted and has not synced yet.  sync/0 waits
for them and unifies each instantiated copy with the sender's term: this
is the only way bindings flow back, so a receiver could as well live in
another process.  A sender that waits never waits for a list that nobody
is running: when the receiver's thread is busy (with another list, or
with the very activation that posted and now syncs, as when an object
sends to itself), the sender takes its own lists still queued there and
runs them itself, in order, after those the receiver already took.  A
sender that waits for a receiver that waits, through critical sections
or other waits, for the sender is a deadlock: it is found in the wait-for
graph of library(proloop/critical) and raised as proloop_deadlock(Cycle).

Method activations that post lists sync them before they return
(sync_activation/1), so a method's results are never lost; every job of
a mailbox or of the worker pool runs as an activation of its own
(activation_result/3).

Posting a list costs the same however many lists are outstanding, and a
sync costs the same for each list it settles: the bookkeeping is a
thread-local array of the outstanding lists, a table of requests per
mailbox (native, where a list is claimed in one step under the table's
lock) and a result array, never a list that each post or answer copies
or scans.
*/

:- meta_predicate
    post(+, ?, 0),
    sync_activation(0),
    activation_result(0, ?, -).

% The lists a thread has posted and not settled are numbered by that
% thread: their local numbers.  The lists of the current activation are
% those numbered from '$proloop_start' up to, not including,
% '$proloop_next' (global variables, 0 when unset).  An activation begins
% after every list of the activations around it, so each activation's
% lists are a range, the innermost one last.  '$proloop_next' is
% non-backtrackable; '$proloop_start' is set with b_setval/2, so that
% when an activation fails or raises, backtracking gives the caller's
% start back and the activation's lists join the caller's range.  When a
% sync settles a range, the next number goes back to its start.  So a
% range never has holes, and the numbers stay small.
%
% Thread-local:
%   - the global variable '$proloop_requests', a term requests(E1, ...,
%     En) whose argument Local+1 is r(Id, Queue, Receiver, Thread,
%     Mailbox, Job) for the outstanding list Local: posted as request Id
%     to the mailbox Queue of Receiver, served by Thread, whose table of
%     requests is Mailbox (library(proloop/native)), with the sender's
%     copy of its Job.  Set and cleared with nb_setarg/3, so that a post
%     and its settling cost the same however many lists are outstanding;
%     the term doubles when it is full and goes back to its first size
%     when no list is outstanding.
%   - parked_(Local, Record): the answer of list Local, received or
%     computed before the sync that settles it (by an inner activation's
%     sync, or by a sync that was interrupted).  The term Id-Result is in
%     the recorded database, which holds any term, cyclic ones too.  It
%     goes when its list is settled.
%
% Backtrackable global variable '$proloop_templates': the sender's terms
% of the innermost activation that posted, t(Local, Id, Template) in an
% open list, in the order posted, that sync/0 unifies with the results:
% q(Start, Front, Tail, Outer), where Start is the activation's start and
% Outer the templates of the activations around it (`none` if there are
% none).  An activation that posts nothing never touches them, and one
% that fails or raises loses its own by backtracking.  A template that
% backtracking took away has nobody left to receive bindings; its list is
% still waited for.  Id tells a template from that of a list settled
% before under the same number.

:- thread_local
    parked_/2.

% Shared:
%   - mailbox_(Receiver, Queue, Thread, Mailbox): the mailbox of Receiver.
%     Its requests not yet ended are in the table Mailbox: a list not yet
%     taken, whose job travels in the message request(Id, ReplyTo, Job) of
%     Queue, is run by whoever claims it first there, the mailbox thread
%     or its sender taking it back (with its own copy of the job).  Only
%     the mailbox thread ever reads its queue: a second reader of a queue
%     with a waiting reader can block in SWI-Prolog 9.0.4.
%   - awaiting_(Sender, Id, Mailbox, Receiver, Thread): Sender waits in
%     sync for request Id, and the lists it posted before to Receiver.
%   - withdrawal_(Number, Reason): the Number-th withdrawal of the queued
%     lists (cancel_all_mailboxes/1), and those after it up to the next
%     such fact, answer them with exception(Reason): a fact is added only
%     when the reason changes.

:- dynamic
    mailbox_/4,
    awaiting_/5,
    withdrawal_/2.

% The counters and flags in global variables are small integers and
% atoms, which nb_linkval/2 and b_setval/2 store as they are: nothing to
% copy.
counter(Name, Value) :-
    (   nb_current(Name, Value0)
    ->  Value = Value0
    ;   Value = 0
    ).

%!  post(+Receiver, ?Template, :Goal) is det.
%
%   Posts Goal to the mailbox of Receiver and records it as outstanding
%   for the calling sender.  The mailbox runs a copy of Template-Goal
%   once; the next sync/0 unifies Template with the instantiated copy
%   (or fails, or raises, as Goal did).  Template and Goal are copied as
%   they are posted, cyclic terms too.
%
%   @error existence_error(object, Receiver) if Receiver has gone

post(Receiver, Template, Goal) :-
    thread_self(Me),
    sig_atomic(post_request(Receiver, Me, Template-Goal, Local, Id)),
    add_template(t(Local, Id, Template)).

% Sending and recording are one step that no signal interrupts.  A post
% takes no lock against the closing of the mailbox it finds: a closed
% mailbox takes no more requests, and the thread of one that is closing
% serves those it took before it ends, their messages too that arrive
% after the close.  Only opening a mailbox takes the lock.
post_request(Receiver, Me, Job, Local, Id) :-
    counter('$proloop_next', Local),
    (   mailbox_(Receiver, Queue, Thread, Mailbox),
        mailbox_request_native(Mailbox, Id)
    ->  true
    ;   with_mutex(proloop_mailbox, open_request(Receiver, Job, Id, Queue, Thread, Mailbox))
    ),
    thread_send_message(Queue, request(Id, reply(Me, Local), Job)),
    record_request(Local, r(Id, Queue, Receiver, Thread, Mailbox, Job)),
    Next is Local + 1,
    nb_linkval('$proloop_next', Next).

requests(Requests) :-
    (   nb_current('$proloop_requests', Requests0)
    ->  Requests = Requests0
    ;   fresh_requests(Requests)
    ).

fresh_requests(Requests) :-
    functor(Fresh, requests, 16),
    nb_setval('$proloop_requests', Fresh),
    nb_getval('$proloop_requests', Requests).

record_request(Local, Request) :-
    I is Local + 1,
    requests(Requests0),
    functor(Requests0, _, Size),
    (   I =< Size
    ->  Requests = Requests0
    ;   Requests0 =.. [requests|Entries],
        length(Free, Size),
        append(Entries, Free, Doubled),
        Grown =.. [requests|Doubled],
        nb_setval('$proloop_requests', Grown),
        nb_getval('$proloop_requests', Requests)
    ),
    nb_setarg(I, Requests, Request).

add_template(Entry) :-
    counter('$proloop_start', Start),
    (   nb_current('$proloop_templates', Templates),
        Templates = q(Start0, _, _, _),
        Start0 == Start
    ->  Templates = q(_, Front, [Entry|Tail], Outer),
        b_setval('$proloop_templates', q(Start, Front, Tail, Outer))
    ;   (   nb_current('$proloop_templates', Outer0)
        ->  Outer = Outer0
        ;   Outer = none
        ),
        b_setval('$proloop_templates', q(Start, [Entry|Tail], Tail, Outer))
    ).

%   take_templates(+Start, -Front) takes the templates of the activation
%   that starts at Start, and leaves those around it.

take_templates(Start, Front) :-
    (   nb_current('$proloop_templates', q(Start0, Front0, _, Outer)),
        Start0 == Start
    ->  Front = Front0,
        b_setval('$proloop_templates', Outer)
    ;   true                            % none: Front stays an empty open list
    ).

% A mailbox is opened only for a receiver that exists: one opened after
% its object was destroyed would never be closed.  The port of an
% instance, port(Instance), lives as long as the instance.  An object a
% live peer serves gets a mailbox here too, which sends its lists there
% one after another; library(proloop/net) closes it with the session.
%
% The receiver is checked again once its mailbox is there: an object
% destroyed meanwhile either finds the mailbox when it closes its
% mailboxes (close_mailboxes/1), or is found gone here, and the mailbox
% closed again before it took a request.
open_request(Receiver, Template-_, Id, Queue, Thread, Mailbox) :-
    (   mailbox_(Receiver, Queue0, Thread0, Mailbox0),
        mailbox_request_native(Mailbox0, Id)
    ->  Queue = Queue0,
        Thread = Thread0,
        Mailbox = Mailbox0
    ;   receiver_exists(Receiver)
    ->  open_mailbox(Receiver, Queue, Thread, Mailbox),
        (   receiver_exists(Receiver)
        ->  mailbox_request_native(Mailbox, Id)
        ;   close_open_mailboxes([Receiver]),
            receiver_error(existence_error(object, Receiver), Receiver, Template)
        )
    ;   receiver_error(existence_error(object, Receiver), Receiver, Template)
    ).

receiver_exists(Receiver) :-
    receiver_object(Receiver, Object),
    (   name_entry(Object, _, _)
    ->  true
    ;   remote_name(Object, _)
    ).

receiver_object(port(Instance), Object) :-
    !,
    Object = Instance.
receiver_object(Object, Object).

open_mailbox(Receiver, Queue, Thread, Mailbox) :-
    mailbox_native(Mailbox),
    message_queue_create(Queue),
    catch(thread_create(serve(Queue, Mailbox, open), Thread, [detached(true)]),
          Error,
          ( message_queue_destroy(Queue),
            throw(Error) )),
    assertz(mailbox_(Receiver, Queue, Thread, Mailbox)).

%   The mailbox thread.  It runs a list in its table from the claim of
%   the list until the list has run, and the list ends there before it is
%   answered, so that a sender that has its answer finds the thread idle.
%   Once the message `close` has come (after the table was closed), the
%   thread ends as soon as every request the table took has ended.  A
%   cancellation (cancel_all_mailboxes/1) raises only inside run_list/3,
%   never in the loop itself.

serve(Queue, Mailbox, State) :-
    thread_get_message(Queue, Message),
    (   Message = request(Id, ReplyTo, Job)
    ->  serve_request(Mailbox, Id, ReplyTo, Job),
        State1 = State
    ;   Message == close
    ->  State1 = closing
    ;   State1 = State
    ),
    (   State1 == closing,
        mailbox_drained_native(Mailbox)
    ->  message_queue_destroy(Queue)
    ;   serve(Queue, Mailbox, State1)
    ).

serve_request(Mailbox, Id, ReplyTo, Job) :-
    mailbox_withdrawals_native(Withdrawals),
    (   mailbox_serve_native(Mailbox, Id, Outcome)
    ->  (   Outcome == run
        ->  run_list(Job, Withdrawals, Result),
            mailbox_served_native(Mailbox, Id)
        ;   withdrawn_result(Outcome, Result)
        ),
        answer(ReplyTo, Id, Result)
    ;   true                            % taken back by its sender
    ).

% The reason of a withdrawal is recorded under the lock that makes it, so
% a list claimed as withdrawn finds it there.
withdrawn_result(withdrawn(Number), exception(Reason)) :-
    with_mutex(proloop_mailbox, withdrawal_reason(Number, Reason)).

% Reasons are recorded when they change: the reason of withdrawal Number
% is that of the last record at or before it.
withdrawal_reason(Number, Reason) :-
    findall(Reason0, ( withdrawal_(At, Reason0), At =< Number ), Reasons),
    last(Reasons, Reason).

%   run_list(+Job, +Withdrawals, -Result): Withdrawals is the count of
%   withdrawals before the list was claimed.  One made between the claim
%   and the moment the list can be cancelled (job_outcome/6) did not
%   withdraw it and its signal found nothing to cancel: the list answers
%   as withdrawn by it.
run_list(Template-Goal, Withdrawals, Result) :-
    job_result(list(Withdrawals), Goal, Template, Result).

%   A sender that has gone cannot be answered; a problem it would have
%   been told about is printed instead, never dropped.

answer(reply(Sender, Local), Id, Result) :-
    (   catch(thread_send_message(Sender, '$proloop_reply'(Local, Id, Result)), _, fail)
    ->  true
    ;   Result = true(_)
    ->  true
    ;   print_message(error, proloop_mailbox(unanswered(Sender, Result)))
    ).

%!  activation_result(:Goal, ?Template, -Result) is det.
%
%   Runs Goal once as an activation of its own (sync_activation/1), as a
%   job of a mailbox or of the worker pool: Result is true(Template),
%   `failed` or exception(E).  Lists Goal posted and did not sync because
%   it failed or raised have nobody else to sync them: they are synced
%   here, and their problems printed, so that no list outlives its job.

activation_result(Goal, Template, Result) :-
    job_result(activation, Goal, Template, Result).

%   job_result(+Kind, :Goal, ?Template, -Result) runs Goal as an
%   activation, a job of Kind `activation` or a mailbox's
%   list(Withdrawals).  An exception leaves the activation by
%   backtracking, which gives the caller's start back.  The handler ends
%   the list's cancellable time before a signal can run: a cancellation
%   that comes while an earlier one is handled finds no list to cancel,
%   instead of raising outside the job.

job_result(Kind, Goal, Template, Result) :-
    counter('$proloop_start', Outer),
    counter('$proloop_next', Start),
    catch(job_outcome(Kind, Goal, Start, Outer, Template, Result0),
          Error,
          ( sig_atomic(nb_linkval('$proloop_in_list', false)),
            Result0 = exception(Error) )),
    settle_abandoned(Start, Outer),
    Result = Result0.

% A list can be cancelled while it runs, its own sync included.
job_outcome(activation, Goal, Start, Outer, Template, Result) :-
    activation_outcome(Goal, Start, Outer, Template, Result).
job_outcome(list(Withdrawals), Goal, Start, Outer, Template, Result) :-
    nb_linkval('$proloop_in_list', true),
    mailbox_withdrawals_native(Now),
    (   Now > Withdrawals
    ->  Missed is Withdrawals + 1,
        with_mutex(proloop_mailbox, withdrawal_reason(Missed, Reason)),
        cancel_running(Reason)
    ;   true
    ),
    activation_outcome(Goal, Start, Outer, Template, Result),
    nb_linkval('$proloop_in_list', false).

activation_outcome(Goal, Start, Outer, Template, Result) :-
    b_setval('$proloop_start', Start),
    (   once(Goal),
        synced(Start)
    ->  Result = true(Template)
    ;   Result = failed
    ),
    b_setval('$proloop_start', Outer).

%   synced(+Start): the lists of the activation that starts at Start are
%   synced; most post none.
synced(Start) :-
    counter('$proloop_next', Next),
    (   Next =:= Start
    ->  true
    ;   sync
    ).

settle_abandoned(Start, Outer) :-
    counter('$proloop_next', Next),
    (   Next =:= Start
    ->  true
    ;   b_setval('$proloop_start', Start),
        catch(( sync(infinite)
              ->  true
              ;   print_message(warning, proloop_mailbox(abandoned(failed)))
              ),
              Error,
              print_message(warning, proloop_mailbox(abandoned(exception(Error))))),
        b_setval('$proloop_start', Outer)
    ).

%!  sync is semidet.
%
%   Waits for every list this sender posted and has not synced yet, then
%   unifies their results into the sender's terms, in the order posted.
%   Fails if one of the lists failed, and raises the first exception if
%   one raised (after all of them have ended).  Waits at most the time
%   given by the flag `proloop_timeout`.
%
%   @error time_limit_exceeded if the flag's timeout runs out
%   @error proloop_deadlock(Cycle) if a list waited for waits, through
%   critical sections or other waits, for this sender

sync :-
    counter('$proloop_start', Start),
    counter('$proloop_next', End),
    (   Start =:= End
    ->  true
    ;   default_timeout(Timeout),
        (   Timeout == infinite
        ->  Deadline = infinite
        ;   deadline(Timeout, Deadline)
        ),
        sync_range(Start, End, Deadline)
    ).

%!  sync(+Timeout) is semidet.
%
%   As sync/0, waiting at most Timeout seconds (or `infinite`).  When the
%   time runs out, or the sync is interrupted, the lists not yet settled
%   stay outstanding, with the answers received so far, and the exception
%   is raised.

sync(Timeout) :-
    deadline(Timeout, Deadline),
    counter('$proloop_start', Start),
    counter('$proloop_next', End),
    (   Start =:= End
    ->  true
    ;   sync_range(Start, End, Deadline)
    ).

%   A sync first lists the lists of the range, with the answers parked
%   for them, and finds for each receiver the newest list posted to it:
%   in the range, and so of all this thread's lists, as the range is the
%   newest part of them.  When that list is still queued behind another
%   that the receiver's thread runs, the thread is busy (with another
%   list, or with the very activation that syncs) and this thread takes
%   its lists still queued there back (take_back/6).  Otherwise nothing
%   changes until the answers come, and an interrupted sync only parks
%   the answers it received; this is the common case, of a receiver that
%   runs the list it was just sent.

sync_range(Start, End, Deadline) :-
    Count is End - Start,
    functor(Slots, results, Count),
    nb_getval('$proloop_requests', Requests),
    range_lists(Start, End, Start, Requests, Slots, [], Lists, 0, Parked),
    newest_per_queue(Lists, Queues),
    (   \+ ( member(q(_, _, Id, Mailbox, _, _), Queues),
             mailbox_blocked_native(Mailbox, Id) )
    ->  Missing is Count - Parked,
        catch(await_answers(plan(Missing, [], newest(Queues), []), Start, End, Slots, Deadline),
              Error,
              ( park_received(Start, Slots),
                throw(Error) ))
    ;   setup_call_catcher_cleanup(
            take_back(Queues, Requests, Start, Slots, Count-Parked, Plan),
            settle_plan(Plan, Start, End, Slots, Deadline),
            Catcher,
            keep_unsettled(Catcher, Plan, Start, Slots))
    ),
    settle(Start, End, Slots).

settle_plan(Plan, Start, End, Slots, Deadline) :-
    await_answers(Plan, Start, End, Slots, Deadline),
    run_claimed(Plan, Start, Slots).

%   range_lists(+L, +End, +Start, +Requests, +Slots, +Qs0, -Qs, +P0, -P)
%   puts the answers parked for the range into Slots (one slot per list,
%   Id-Result, filled with nb_setarg/3 so that an interrupted sync can
%   park what it received) and lists the lists of the range, newest
%   first, as q(Queue, Local, Id, Mailbox, Receiver, Thread).  The parked
%   answers stay parked until the range is settled.

range_lists(L, End, Start, Requests, Slots, Qs0, Qs, P0, P) :-
    (   L =:= End
    ->  Qs = Qs0,
        P = P0
    ;   I is L + 1,
        arg(I, Requests, r(Id, Queue, Receiver, Thread, Mailbox, _)),
        (   parked_answer(L, Id, Result)
        ->  J is L - Start + 1,
            nb_setarg(J, Slots, Id-Result),
            P1 is P0 + 1
        ;   P1 = P0
        ),
        L1 is L + 1,
        range_lists(L1, End, Start, Requests, Slots,
                    [q(Queue, L, Id, Mailbox, Receiver, Thread)|Qs0], Qs, P1, P)
    ).

newest_per_queue(Lists, Queues) :-
    (   Lists = [_]
    ->  Queues = Lists
    ;   sort(0, @>=, Lists, ByQueue),
        first_of_each_queue(ByQueue, none, Queues)
    ).

first_of_each_queue([], _, []).
first_of_each_queue([List|Lists], Last, Queues) :-
    List = q(Queue, _, _, _, _, _),
    (   Queue == Last
    ->  Queues = Queues1
    ;   Queues = [List|Queues1]
    ),
    first_of_each_queue(Lists, Queue, Queues1).

%   The waits to record in the wait-for graph when nothing was taken
%   back, found when the sender has waited long enough to record them:
%   one for each receiver whose newest list has no answer yet.

plan_waits([], _, _, []).
plan_waits([q(_, L, Id, Mailbox, Receiver, Thread)|Queues], Start, Slots, Waits) :-
    (   answered(L, Start, Slots)
    ->  Waits = Waits1
    ;   Waits = [awaited(Id, Mailbox, Receiver, Thread)|Waits1]
    ),
    plan_waits(Queues, Start, Slots, Waits1).

%   take_back(+Queues, +Requests, +Start, +Slots, +Count-Parked, -Plan)
%   runs as the setup, where no signal can interrupt: at every receiver
%   that is busy, it takes back this thread's lists still queued there.
%   They are taken newest first, and per receiver only as long as taking
%   succeeds: the receiver takes from the oldest end, so what remains
%   with it is a prefix of this thread's lists (those of enclosing
%   activations too), what is taken a suffix, and the order is kept.
%
%   Plan is plan(Missing, Before, Waits, Claims): the number of slots the
%   receivers will fill, the local numbers of older lists of enclosing
%   activations that must end before a taken list may run, the waits to
%   record in the wait-for graph (or newest(Queues), to find them from
%   the newest list of each queue), and the lists taken, oldest first per
%   receiver, claim(Local, Id, Outcome, Job) with a copy of each job.

take_back(Queues, Requests, Start, Slots, Count-Parked, plan(Missing, Before, Waits, Claims)) :-
    plan_queues(Queues, Requests, Start, Slots, [], Before, [], Waits, [], Claims, 0, Taken),
    Missing is Count - Parked - Taken.

plan_queues([], _, _, _, B, B, W, W, C, C, T, T).
plan_queues([q(Queue, L, Id, Mailbox, Receiver, Thread)|Queues], Requests, Start, Slots,
            B0, B, W0, W, C0, C, T0, T) :-
    (   mailbox_blocked_native(Mailbox, Id)
    ->  take_lists(L, Queue, Requests, C0, C1, Stop),
        own_claims(C1, C0, Start, T0, T1)
    ;   C1 = C0,
        T1 = T0,
        Stop = stop(L, Id)
    ),
    (   Stop = stop(L0, Id0),
        \+ answered(L0, Start, Slots)
    ->  W1 = [awaited(Id0, Mailbox, Receiver, Thread)|W0],
        (   L0 < Start,
            C1 \== C0
        ->  B1 = [L0|B0]
        ;   B1 = B0
        )
    ;   W1 = W0,
        B1 = B0
    ),
    plan_queues(Queues, Requests, Start, Slots, B1, B, W1, W, C1, C, T1, T).

%   take_lists(+L, +Queue, +Requests, +Claims0, -Claims, -Stop) takes
%   the lists to Queue from L down, each claim put in front, so that the
%   oldest comes first; Stop is stop(Local, Id) for the first list that
%   cannot be taken, or `none`.

take_lists(L, Queue, Requests, Claims0, Claims, Stop) :-
    (   L < 0
    ->  Claims = Claims0,
        Stop = none
    ;   I is L + 1,
        arg(I, Requests, r(Id, Queue0, _, _, Mailbox, Job)),
        L1 is L - 1,
        (   Queue0 \== Queue
        ->  take_lists(L1, Queue, Requests, Claims0, Claims, Stop)
        ;   mailbox_take_native(Mailbox, Id, Outcome)
        ->  copy_term(Job, Own),
            take_lists(L1, Queue, Requests, [claim(L, Id, Outcome, Own)|Claims0], Claims, Stop)
        ;   Claims = Claims0,
            Stop = stop(L, Id)
        )
    ).

%   The claims in front of Tail that are lists of the range.
own_claims(Claims, Tail, Start, T0, T) :-
    (   Claims == Tail
    ->  T = T0
    ;   Claims = [claim(L, _, _, _)|Claims1],
        (   L >= Start
        ->  T1 is T0 + 1
        ;   T1 = T0
        ),
        own_claims(Claims1, Tail, Start, T1, T)
    ).

answered(L, Start, Slots) :-
    (   L >= Start
    ->  I is L - Start + 1,
        arg(I, Slots, Slot),
        nonvar(Slot)
    ;   parked_(L, _)
    ).

%   Waits for the answers the receivers owe: every list of the range not
%   taken back and not answered yet, and the older lists of enclosing
%   activations that must end first.  Answers to other lists of enclosing
%   activations are parked for their own sync.  A sender that has waited
%   10 ms in vain for an answer enters its waits in the wait-for graph,
%   checking that they close no cycle: most syncs end sooner and never
%   pay for it.

await_answers(plan(Missing, Before, Planned, _), Start, End, Slots, Deadline) :-
    (   Missing =:= 0,
        Before == []
    ->  true
    ;   thread_self(Me),
        patience(Deadline, Patience),
        receive_answers(Missing, Before, Me, Patience, Start, End, Slots,
                        Missing1, Before1),
        (   Missing1 =:= 0,
            Before1 == []
        ->  true
        ;   deadline_wait_options(Deadline, Options),
            (   Planned = newest(Queues)
            ->  plan_waits(Queues, Start, Slots, Waits)
            ;   Waits = Planned
            ),
            setup_call_cleanup(
                true,
                ( begin_wait(forall(member(awaited(Id, Mailbox, Receiver, Thread), Waits),
                                    assertz(awaiting_(Me, Id, Mailbox, Receiver, Thread)))),
                  receive_answers(Missing1, Before1, Me, Options, Start, End, Slots,
                                  Missing2, Before2),
                  (   Missing2 =:= 0,
                      Before2 == []
                  ->  true
                  ;   throw(time_limit_exceeded)
                  ) ),
                forall(member(awaited(Id, Mailbox, Receiver, Thread), Waits),
                       retractall(awaiting_(Me, Id, Mailbox, Receiver, Thread))))
        )
    ).

patience(infinite, [timeout(0.01)]) :-
    !.
patience(Deadline, [deadline(Patience)]) :-
    get_time(Now),
    Patience is min(Now + 0.01, Deadline).

%   receive_answers(+Missing, +Before, +Me, +Options, +Start, +End, +Slots,
%   -MissingLeft, -BeforeLeft) receives answers until none is owed or the
%   wait of Options runs out.

receive_answers(Missing, Before, Me, Options, Start, End, Slots, MissingLeft, BeforeLeft) :-
    (   Missing =:= 0,
        Before == []
    ->  MissingLeft = 0,
        BeforeLeft = []
    ;   thread_get_message(Me, '$proloop_reply'(L, Id, Result), Options)
    ->  (   L >= Start,
            L < End
        ->  I is L - Start + 1,
            nb_setarg(I, Slots, Id-Result),
            Missing1 is Missing - 1,
            Before1 = Before
        ;   park(L, Id, Result),
            Missing1 = Missing,
            (   selectchk(L, Before, Before1)
            ->  true
            ;   Before1 = Before
            )
        ),
        receive_answers(Missing1, Before1, Me, Options, Start, End, Slots,
                        MissingLeft, BeforeLeft)
    ;   MissingLeft = Missing,
        BeforeLeft = Before
    ).

%   Runs the lists taken back; a list withdrawn while queued is answered
%   as withdrawn instead.  Answers of lists of enclosing activations are
%   parked for their sync.

run_claimed(plan(_, _, _, Claims), Start, Slots) :-
    run_claims(Claims, Start, Slots).

run_claims([], _, _).
run_claims([claim(L, Id, Outcome, Template-Goal)|Claims], Start, Slots) :-
    (   Outcome == run
    ->  activation_result(Goal, Template, Result)
    ;   withdrawn_result(Outcome, Result)
    ),
    (   L >= Start
    ->  I is L - Start + 1,
        nb_setarg(I, Slots, Id-Result)
    ;   park(L, Id, Result)
    ),
    run_claims(Claims, Start, Slots).

%   A sync that does not go to its end keeps what it got: lists taken
%   back and not run go back to their receivers, answers are parked.

keep_unsettled(exit, _, _, _) :-
    !.
keep_unsettled(_, plan(_, _, _, Claims), Start, Slots) :-
    thread_self(Me),
    forall(( member(claim(L, Id, Outcome, Job), Claims),
             \+ answered(L, Start, Slots) ),
           give_back(Me, L, Id, Outcome, Job)),
    park_received(Start, Slots).

%   Parks the answers in Slots that are not parked already.
park_received(Start, Slots) :-
    functor(Slots, _, Count),
    forall(( between(1, Count, I),
             arg(I, Slots, Slot),
             nonvar(Slot),
             L is Start + I - 1,
             \+ parked_(L, _) ),
           ( Slot = Id-Result,
             park(L, Id, Result) )).

give_back(Me, L, Id, Outcome, Job) :-
    (   Outcome == run
    ->  nb_getval('$proloop_requests', Requests),
        I is L + 1,
        arg(I, Requests, r(Id, Queue, Receiver, _, _, _)),
        requeue(Me, L, Id, Job, Queue, Receiver)
    ;   withdrawn_result(Outcome, Result),
        park(L, Id, Result)
    ).

requeue(Me, L, Id, Job, Queue, Receiver) :-
    (   mailbox_(Receiver, Queue, _, Mailbox),
        mailbox_request_native(Mailbox, Id)
    ->  thread_send_message(Queue, request(Id, reply(Me, L), Job))
    ;   Job = Template-_,
        park(L, Id, exception(error(existence_error(object, Receiver),
                                    object(Receiver, unknown, Template))))
    ).

%   Answers received before their sync are kept until it comes.  A
%   thread that ends with answers parked drops them as it ends.

%   The global variable '$proloop_parked' counts them, so that a sync
%   of a thread that has none does not look for them.

park(L, Id, Result) :-
    (   nb_current('$proloop_parked', Count)
    ->  true
    ;   thread_at_exit(proloop_mailbox:drop_parked),
        Count = 0
    ),
    recordz('$proloop_parked', Id-Result, Record),
    assertz(parked_(L, Record)),
    Count1 is Count + 1,
    nb_linkval('$proloop_parked', Count1).

parked_answer(L, Id, Result) :-
    counter('$proloop_parked', Count),
    Count > 0,
    parked_(L, Record),
    instance(Record, Id0-Result0),
    Id0 == Id,
    !,
    Result = Result0.

drop_parked :-
    forall(retract(parked_(_, Record)), erase(Record)).

%   The range is forgotten in one step that no signal interrupts, before
%   its results are unified in the order posted: the first exception, or
%   else the first failure, decides the outcome.

settle(Start, End, Slots) :-
    sig_atomic(forget_range(Start, End)),
    take_templates(Start, Templates),
    Count is End - Start,
    outcome(1, Count, Slots, true, Outcome),
    (   Outcome = exception(Error)
    ->  throw(Error)
    ;   Outcome == true
    ->  unify_templates(Templates, Start, Count, Slots)
    ).

outcome(I, Count, Slots, Outcome0, Outcome) :-
    (   I > Count
    ->  Outcome = Outcome0
    ;   arg(I, Slots, _-Result),
        (   Result = exception(_)
        ->  Outcome = Result
        ;   I1 is I + 1,
            (   Result == failed
            ->  outcome(I1, Count, Slots, failed, Outcome)
            ;   outcome(I1, Count, Slots, Outcome0, Outcome)
            )
        )
    ).

forget_range(Start, End) :-
    counter('$proloop_parked', Count),
    (   Count > 0
    ->  Last is End - 1,
        aggregate_all(count,
                      ( between(Start, Last, L),
                        retract(parked_(L, Record)),
                        erase(Record) ),
                      Forgotten),
        Count1 is Count - Forgotten,
        nb_linkval('$proloop_parked', Count1)
    ;   true
    ),
    nb_getval('$proloop_requests', Requests),
    functor(Requests, _, Size),
    (   Start =:= 0,
        Size > 16
    ->  fresh_requests(_)
    ;   forget_requests(Start, End, Requests)
    ),
    nb_linkval('$proloop_next', Start).

forget_requests(L, End, Requests) :-
    (   L < End
    ->  I is L + 1,
        nb_setarg(I, Requests, free),
        L1 is L + 1,
        forget_requests(L1, End, Requests)
    ;   true
    ).

unify_templates(Templates, Start, Count, Slots) :-
    (   var(Templates)
    ->  true
    ;   Templates = [t(L, Id, Template)|Rest],
        I is L - Start + 1,
        (   I >= 1,
            I =< Count,
            arg(I, Slots, Id-true(Copy))
        ->  Template = Copy
        ;   true
        ),
        unify_templates(Rest, Start, Count, Slots)
    ).

%!  sync_activation(:Goal) is semidet.
%
%   Runs Goal once, as an activation of its own: lists it posts are
%   synced when it succeeds, before its bindings reach the caller; lists
%   the caller posted earlier stay the caller's.  When Goal fails or
%   raises, the lists it posted become the caller's, so that the caller's
%   next sync still waits for them and reports their problems.  A method
%   that posts lists is therefore deterministic.

sync_activation(Goal) :-
    counter('$proloop_start', Outer),
    counter('$proloop_next', Start),
    b_setval('$proloop_start', Start),
    once(Goal),
    synced(Start),
    b_setval('$proloop_start', Outer).

%!  close_mailbox(+Receiver) is det.
%
%   Ends the mailbox thread of Receiver after the lists already posted to
%   it, which still run and are answered; called when the object is
%   destroyed.

close_mailbox(Receiver) :-
    with_mutex(proloop_mailbox, close_open_mailboxes([Receiver])).

%!  close_mailboxes(+Receivers) is det.
%
%   Closes the mailbox of each of Receivers, as close_mailbox/1, for
%   receivers that have left the name server already: no mailbox can be
%   opened for them any more, but by a post that finds them gone once it
%   has opened it, and closes it itself.  So when none of them has a
%   mailbox, this costs no lock.

close_mailboxes(Receivers) :-
    (   has_mailbox(Receivers)
    ->  with_mutex(proloop_mailbox, close_open_mailboxes(Receivers))
    ;   true
    ).

has_mailbox([Receiver|Receivers]) :-
    (   mailbox_(Receiver, _, _, _)
    ->  true
    ;   has_mailbox(Receivers)
    ).

close_open_mailboxes([]).
close_open_mailboxes([Receiver|Receivers]) :-
    (   mailbox_(Receiver, _, _, _),
        retract(mailbox_(Receiver, Queue, _, Mailbox))
    ->  mailbox_close_native(Mailbox),
        thread_send_message(Queue, close)
    ;   true
    ),
    close_open_mailboxes(Receivers).

%!  cancel_all_mailboxes(+Reason) is det.
%
%   Withdraws every list still queued in a mailbox: whoever claims it
%   next, its mailbox thread or its sender, answers it with
%   exception(Reason) instead of running it.  Raises Reason in every
%   mailbox thread that is running a list, whose sender is answered the
%   same way.

cancel_all_mailboxes(Reason) :-
    must_be(nonvar, Reason),
    must_be(acyclic, Reason),
    with_mutex(proloop_mailbox, withdraw_all(Reason)),
    forall(mailbox_(_, _, Thread, _),
           catch(thread_signal(Thread, cancel_running(Reason)), _, true)).

% The reason is recorded before the withdrawal that claims read, and only
% when it differs from the last one: a stop costs no fact when its reason
% is that of the stop before.
withdraw_all(Reason) :-
    (   findall(Last, withdrawal_(_, Last), Reasons),
        last(Reasons, Previous),
        Previous =@= Reason
    ->  true
    ;   mailbox_withdrawals_native(Count),
        Number is Count + 1,
        assertz(withdrawal_(Number, Reason))
    ),
    mailbox_withdraw_native(_).

% A list is cancelled once: the raise ends its cancellable time.
cancel_running(Reason) :-
    (   nb_current('$proloop_in_list', true)
    ->  nb_linkval('$proloop_in_list', false),
        throw(Reason)
    ;   true
    ).

%   A sender in sync waits for the thread of a receiver as long as the
%   newest list it waits for there is queued or running.

:- multifile proloop_critical:thread_wait/3.

proloop_critical:thread_wait(Sender, sync(Receiver), Thread) :-
    awaiting_(Sender, Id, Mailbox, Receiver, Thread),
    Thread \== Sender,
    mailbox_request_state_native(Mailbox, Id, _).

:- multifile prolog:message//1.

prolog:message(proloop_mailbox(unanswered(Sender, failed))) -->
    [ 'A list of messages posted by ~p failed after its sender ended'-[Sender] ].
prolog:message(proloop_mailbox(unanswered(Sender, exception(E)))) -->
    [ 'A list of messages posted by ~p raised after its sender ended: '-[Sender] ],
    '$messages':translate_message(E).
prolog:message(proloop_mailbox(abandoned(failed))) -->
    [ 'A list of messages posted by a job that did not succeed failed' ].
prolog:message(proloop_mailbox(abandoned(exception(E)))) -->
    [ 'A list of messages posted by a job that did not succeed raised: ' ],
    '$messages':translate_message(E).
