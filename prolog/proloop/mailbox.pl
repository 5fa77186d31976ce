:- module(proloop_mailbox,
          [ post/3,                     % +Receiver, +Template, :Goal
            sync/0,
            sync/1,                     % +Timeout
            sync_activation/1,          % :Goal
            close_mailbox/1,            % +Receiver
            cancel_all_mailboxes/1      % +Reason
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(deadline).

/** <module> Mailboxes: PAR_II delivery and sync

Every object that receives a posted list of messages gets a mailbox: a
message queue served by a persistent thread of its own, which runs the
lists in the order they arrive.  So the lists one sender posts to one
receiver run one after another, in order, and different receivers run
at the same time.

A sender keeps the lists it posted and has not synced yet.  sync/0 waits
for them and unifies each instantiated copy with the sender's term: this
is the only way bindings flow back, so a receiver could as well live in
another process.  A sender that waits never waits for a list that nobody
is running: when the receiver's thread is busy (with another list, or
with the very activation that posted and now syncs, as when an object
sends to itself), the sender takes its own lists still queued there and
runs them itself, in order, after those the receiver already took.

Method activations that post lists sync them before they return
(sync_activation/1), so a method's results are never lost; every job of
a mailbox or of the worker pool runs as an activation of its own.
*/

:- meta_predicate
    post(+, ?, 0),
    sync_activation(0).

:- dynamic
    mailbox_/4,                         % Receiver, Queue, Thread, BusyFlag
    queued_/4.                          % Id, Queue, Sender, Job

% A request is run by whoever first retracts its queued_/4 fact: the
% mailbox thread when it takes the message, or the sender that takes it
% back in sync/0.  Only the mailbox thread ever reads its queue: a second
% reader of a queue with a waiting reader can block in SWI-Prolog 9.0.4.

% What a sender has posted and not synced is kept in thread-local global
% variables:
%
%   - '$proloop_pending' (non-backtrackable): the requests of the current
%     activation, request(Id, Queue, Busy), newest first.  Posts made
%     inside forall/2, findall/3 or a failed branch are still waited for.
%   - '$proloop_enclosing' (non-backtrackable): the pending requests of
%     the enclosing activations of this thread, innermost first.  A sync
%     that runs its own lists must first let the older lists of the same
%     thread to the same receiver run.
%   - '$proloop_templates' (backtrackable): Id-Template pairs, the
%     sender's terms, variables and all, that sync/0 unifies with the
%     results.  A template that backtracking took away has no one left to
%     receive bindings; its request is still waited for and checked.
%   - '$proloop_answered' (non-backtrackable): Id-Result of requests that
%     an inner sync or a sync that timed out already received.

global(Name, Value) :-
    (   nb_current(Name, Value0)
    ->  Value = Value0
    ;   Value = []
    ).

pending(Requests) :-
    global('$proloop_pending', Requests).

%!  post(+Receiver, ?Template, :Goal) is det.
%
%   Posts Goal to the mailbox of Receiver and records it as outstanding
%   for the calling sender.  The mailbox runs a copy of Template-Goal
%   once; the next sync/0 unifies Template with the instantiated copy
%   (or fails, or raises, as Goal did).

post(Receiver, Template, Goal) :-
    flag(proloop_request, Id, Id + 1),
    thread_self(Me),
    pending(Requests),
    % Looking the mailbox up and sending run under the lock that
    % close_mailbox/1 takes, so no list reaches a mailbox that is closing.
    with_mutex(proloop_mailbox,
               ( mailbox(Receiver, Queue, Busy),
                 assertz(queued_(Id, Queue, Me, Template-Goal)),
                 thread_send_message(Queue, request(Id)) )),
    nb_setval('$proloop_pending', [request(Id, Queue, Busy)|Requests]),
    global('$proloop_templates', Templates),
    b_setval('$proloop_templates', [Id-Template|Templates]).

%   A flag/3 key must be an atom to be a flag of its own: each mailbox
%   gets one, to tell whether its thread is running a list.

mailbox(Receiver, Queue, Busy) :-
    (   mailbox_(Receiver, Queue0, _, Busy0)
    ->  Queue = Queue0,
        Busy = Busy0
    ;   message_queue_create(Queue),
        flag(proloop_mailbox, N, N + 1),
        atom_concat(proloop_mailbox_busy_, N, Busy),
        flag(Busy, _, 0),
        thread_create(serve(Queue, Busy), Thread, [detached(true)]),
        assertz(mailbox_(Receiver, Queue, Thread, Busy))
    ).

%   The mailbox thread: the flag Busy tells senders whether it is in the
%   middle of a list, in which case they run their own queued lists
%   themselves rather than wait behind it.  The flag is 1 only inside the
%   catch/3 that runs the list, so that cancellation
%   (cancel_all_mailboxes/1) can never hit the loop itself.

serve(Queue, Busy) :-
    thread_get_message(Queue, Message),
    (   Message = request(Id)
    ->  (   retract(queued_(Id, Queue, Sender, Job))
        ->  run_request(Busy, Job, Result),
            answer(Sender, Id, Result)
        ;   true                        % taken back by its sender
        ),
        serve(Queue, Busy)
    ;   Message == close
    ->  message_queue_destroy(Queue)
    ;   serve(Queue, Busy)
    ).

run_request(Busy, Template-Goal, Result) :-
    catch(( flag(Busy, _, 1),
            goal_result(Goal, Template, Result),
            flag(Busy, _, 0)
          ),
          Error,
          ( flag(Busy, _, 0),
            Result = exception(Error) )).

goal_result(Goal, Template, Result) :-
    (   sync_activation(Goal)
    ->  Result = true(Template)
    ;   Result = failed
    ).

run_job(Template-Goal, Result) :-
    catch(goal_result(Goal, Template, Result), Error, Result = exception(Error)).

%   A sender that has gone cannot be answered; a problem it would have
%   been told about is printed instead, never dropped.

answer(Sender, Id, Result) :-
    (   catch(thread_send_message(Sender, '$proloop_reply'(Id, Result)), _, fail)
    ->  true
    ;   Result = true(_)
    ->  true
    ;   print_message(error, proloop_mailbox(unanswered(Sender, Result)))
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

sync :-
    default_timeout(Timeout),
    sync(Timeout).

%!  sync(+Timeout) is semidet.
%
%   As sync/0, waiting at most Timeout seconds (or `infinite`).  When the
%   time runs out, the lists not yet answered stay outstanding and
%   `time_limit_exceeded` is raised.

sync(Timeout) :-
    deadline(Timeout, Deadline),
    pending(Newest),
    global('$proloop_enclosing', Enclosing),
    append([Newest|Enclosing], Known),
    setup_call_catcher_cleanup(
        take_queued(Newest, Known, Claimed),
        await_taken(Newest, Known, Claimed, Deadline, TheirResults),
        Catcher,
        return_claimed(Catcher, Claimed)),
    nb_setval('$proloop_pending', []),
    run_claimed(Newest, Claimed, MyResults),
    append(TheirResults, MyResults, Results),
    reverse(Newest, Requests),
    settle(Requests, Results).

%   take_queued(+Newest, +Known, -Claimed): for each receiver of the
%   current lists whose thread is busy, take this thread's lists still
%   queued there (its own and those of enclosing activations).  They are
%   taken newest first and, per receiver, only as long as taking succeeds:
%   the receiver takes from the oldest end, so what remains with it is a
%   prefix of this thread's lists, what is taken a suffix, and the order
%   is kept.  Runs as a setup: no signal comes between taking a list and
%   recording it.

take_queued(Newest, Known, Claimed) :-
    findall(Q, member(request(_, Q, _), Newest), Queues0),
    sort(Queues0, Queues),
    foldl(take_from_queue(Known), Queues, [], Claimed).

take_from_queue(Known, Queue, Claimed0, Claimed) :-
    findall(Id-Busy, member(request(Id, Queue, Busy), Known), Chain0),
    sort(0, @>=, Chain0, Chain),
    take_chain(Chain, Queue, Claimed0, Claimed).

take_chain([], _, Claimed, Claimed).
take_chain([Id-Busy|Chain], Queue, Claimed0, Claimed) :-
    (   flag(Busy, Running, Running),
        Running == 1,
        retract(queued_(Id, Queue, _, Job))
    ->  take_chain(Chain, Queue, [claimed(Id, Queue, Job)|Claimed0], Claimed)
    ;   Claimed = Claimed0
    ).

%   Lists taken back and never run go back to their receivers if the sync
%   does not go on to run them.

return_claimed(exit, _) :- !.
return_claimed(_, Claimed) :-
    thread_self(Me),
    sort(Claimed, Oldest),
    forall(member(claimed(Id, Queue, Job), Oldest),
           ( assertz(queued_(Id, Queue, Me, Job)),
             catch(thread_send_message(Queue, request(Id)), _, true) )).

%   Waits for the answers of the current lists the receivers took, and of
%   the older lists of enclosing activations that must end before a
%   claimed list may run.  Answers for enclosing activations are kept for
%   their own sync.

await_taken(Newest, Known, Claimed, Deadline, Results) :-
    exclude(claimed_request(Claimed), Newest, Theirs),
    older_enclosing(Newest, Known, Claimed, Before),
    thread_self(Me),
    deadline_wait_options(Deadline, Options),
    forall(member(request(Id, _, _), Before),
           (   received(Me, Options, Id, _)
           ->  true
           ;   throw(time_limit_exceeded)
           )),
    reverse(Theirs, InOrder),
    (   foldl(await_reply(Me, Options), InOrder, Results, [])
    ->  true
    ;   throw(time_limit_exceeded)
    ).

claimed_request(Claimed, request(Id, _, _)) :-
    memberchk(claimed(Id, _, _), Claimed).

older_enclosing(Newest, Known, Claimed, Before) :-
    include(must_end_before_claimed(Newest, Claimed), Known, Before).

must_end_before_claimed(Newest, Claimed, request(Id, Queue, _)) :-
    \+ memberchk(request(Id, _, _), Newest),
    \+ memberchk(claimed(Id, _, _), Claimed),
    member(claimed(Later, Queue, _), Claimed),
    Later > Id,
    !.

await_reply(Me, Options, request(Id, _, _), [Id-Result|Results], Results) :-
    received(Me, Options, Id, Result).

%   Each answer is received by its own id: answers to requests of an
%   enclosing activation, in the same thread, stay in the queue for it.
%   An answer, once received, is remembered until its sync settles it.

received(Me, Options, Id, Result) :-
    global('$proloop_answered', Answered),
    (   memberchk(Id-Result0, Answered)
    ->  Result = Result0
    ;   thread_get_message(Me, '$proloop_reply'(Id, Result), Options),
        remember_answer(Id, Result)
    ).

remember_answer(Id, Result) :-
    global('$proloop_answered', Answered),
    nb_setval('$proloop_answered', [Id-Result|Answered]).

%   Runs the claimed lists, oldest first.  Results of lists of enclosing
%   activations are remembered for their sync.

run_claimed(Newest, Claimed, Results) :-
    sort(Claimed, Oldest),
    foldl(run_one_claimed(Newest), Oldest, Results, []).

run_one_claimed(Newest, claimed(Id, _, Job), Results0, Results) :-
    run_job(Job, Result),
    (   memberchk(request(Id, _, _), Newest)
    ->  Results0 = [Id-Result|Results]
    ;   remember_answer(Id, Result),
        Results0 = Results
    ).

%   The results are unified in the order posted; the first exception, or
%   else the first failure, decides the outcome.  Settled requests are
%   forgotten.

settle(Requests, Results) :-
    forget_settled(Requests, Templates),
    (   member(request(Id, _, _), Requests),
        memberchk(Id-exception(Error), Results)
    ->  throw(Error)
    ;   member(request(Id, _, _), Requests),
        memberchk(Id-failed, Results)
    ->  fail
    ;   maplist(unify_template(Results, Templates), Requests)
    ).

forget_settled(Requests, Templates) :-
    global('$proloop_answered', Answered),
    exclude(keyed_by_request(Requests), Answered, Unsettled),
    nb_setval('$proloop_answered', Unsettled),
    global('$proloop_templates', Templates),
    exclude(keyed_by_request(Requests), Templates, Kept),
    b_setval('$proloop_templates', Kept).

keyed_by_request(Requests, Id-_) :-
    memberchk(request(Id, _, _), Requests).

unify_template(Results, Templates, request(Id, _, _)) :-
    memberchk(Id-true(Copy), Results),
    (   memberchk(Id-Template, Templates)
    ->  Template = Copy
    ;   true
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
    pending(Outer),
    global('$proloop_enclosing', Enclosing),
    setup_call_catcher_cleanup(
        ( nb_setval('$proloop_enclosing', [Outer|Enclosing]),
          nb_setval('$proloop_pending', []) ),
        ( once(Goal),
          sync
        ),
        Catcher,
        end_activation(Catcher, Outer, Enclosing)).

end_activation(Catcher, Outer, Enclosing) :-
    (   Catcher == exit
    ->  Pending = Outer
    ;   pending(Mine),
        append(Mine, Outer, Pending)
    ),
    nb_setval('$proloop_pending', Pending),
    nb_setval('$proloop_enclosing', Enclosing).

%!  close_mailbox(+Receiver) is det.
%
%   Ends the mailbox thread of Receiver after the lists already posted to
%   it, which still run and are answered; called when the object is
%   destroyed.

close_mailbox(Receiver) :-
    with_mutex(proloop_mailbox,
               (   retract(mailbox_(Receiver, Queue, _, _))
               ->  thread_send_message(Queue, close)
               ;   true
               )).

%!  cancel_all_mailboxes(+Reason) is det.
%
%   Withdraws every list still queued in a mailbox, answering its sender
%   with exception(Reason), and raises Reason in every mailbox thread that
%   is running a list, whose sender is answered the same way.

cancel_all_mailboxes(Reason) :-
    forall(mailbox_(_, Queue, Thread, Busy),
           ( withdraw_requests(Queue, Reason),
             catch(thread_signal(Thread, cancel_if_busy(Busy, Reason)), _, true) )).

withdraw_requests(Queue, Reason) :-
    forall(retract(queued_(Id, Queue, Sender, _)),
           answer(Sender, Id, exception(Reason))).

cancel_if_busy(Busy, Reason) :-
    (   flag(Busy, Running, Running),
        Running == 1
    ->  throw(Reason)
    ;   true
    ).

:- multifile prolog:message//1.

prolog:message(proloop_mailbox(unanswered(Sender, failed))) -->
    [ 'A list of messages posted by ~p failed after its sender ended'-[Sender] ].
prolog:message(proloop_mailbox(unanswered(Sender, exception(E)))) -->
    [ 'A list of messages posted by ~p raised after its sender ended: '-[Sender] ],
    '$messages':translate_message(E).
