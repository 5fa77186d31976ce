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
(sync_activation/1), so a method's results are never lost.
*/

:- meta_predicate
    post(+, ?, 0),
    sync_activation(0).

:- dynamic
    mailbox_/4.                         % Receiver, Queue, Thread, BusyFlag

% What a sender has posted and not synced is kept in two thread-local
% global variables:
%
%   - '$proloop_pending' (non-backtrackable): the requests of the current
%     activation, request(Id, Queue, Busy), newest first.  Posts made
%     inside forall/2, findall/3 or a failed branch are still waited for.
%   - '$proloop_templates' (backtrackable): Id-Template pairs, the
%     sender's terms, variables and all, that sync/0 unifies with the
%     results.  A template that backtracking took away has no one left to
%     receive bindings; its request is still waited for and checked.

pending(Requests) :-
    (   nb_current('$proloop_pending', Requests0)
    ->  Requests = Requests0
    ;   Requests = []
    ).

templates(Templates) :-
    (   nb_current('$proloop_templates', Templates0)
    ->  Templates = Templates0
    ;   Templates = []
    ).

%!  post(+Receiver, ?Template, :Goal) is det.
%
%   Posts Goal to the mailbox of Receiver and records it as outstanding
%   for the calling sender.  The mailbox runs a copy of Template-Goal
%   once; the next sync/0 unifies Template with the instantiated copy
%   (or fails, or raises, as Goal did).

post(Receiver, Template, Goal) :-
    mailbox(Receiver, Queue, Busy),
    flag(proloop_request, Id, Id + 1),
    thread_self(Me),
    pending(Requests),
    nb_setval('$proloop_pending', [request(Id, Queue, Busy)|Requests]),
    thread_send_message(Queue, request(Id, Me, Template-Goal)),
    templates(Templates),
    b_setval('$proloop_templates', [Id-Template|Templates]).

%   A flag/3 key must be an atom to be a flag of its own: each mailbox
%   gets one, to tell whether its thread is running a list.

mailbox(Receiver, Queue, Busy) :-
    (   mailbox_(Receiver, Queue0, _, Busy0)
    ->  Queue = Queue0,
        Busy = Busy0
    ;   with_mutex(proloop_mailbox, open_mailbox(Receiver, Queue, Busy))
    ).

open_mailbox(Receiver, Queue, Busy) :-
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

%   The mailbox thread: the flag proloop_busy(Queue) tells senders
%   whether it is in the middle of a list, in which case they run their
%   own queued lists themselves rather than wait behind it.  The flag is
%   1 only inside the catch/3 that runs the list, so that cancellation
%   (cancel_all_mailboxes/1) can never hit the loop itself.

serve(Queue, Busy) :-
    thread_get_message(Queue, Message),
    (   Message = request(Id, Sender, Job)
    ->  run_request(Busy, Job, Result),
        answer(Sender, Id, Result),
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
    (   call(Goal)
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
    reverse(Newest, Requests),
    take_queued(Newest, Claimed),
    await_taken(Requests, Claimed, Deadline, TheirResults),
    nb_setval('$proloop_pending', []),
    run_claimed(Requests, Claimed, MyResults),
    append(TheirResults, MyResults, Results),
    settle(Requests, Results).

%   take_queued(+Newest, -Claimed): for each receiver whose thread is
%   busy, take this sender's lists still queued there.  They are taken
%   newest first and, per receiver, only as long as taking succeeds: the
%   receiver takes from the oldest end, so what remains with it is a
%   prefix of this sender's lists, what is taken a suffix, and the order
%   of the sender's lists is kept.

take_queued(Newest, Claimed) :-
    foldl(take_if_busy, Newest, []-[], Claimed-_).

take_if_busy(request(Id, Queue, Busy), Claimed0-Stopped0, Claimed-Stopped) :-
    (   memberchk(Queue, Stopped0)
    ->  Claimed = Claimed0,
        Stopped = Stopped0
    ;   flag(Busy, Running, Running),
        Running == 1,
        thread_get_message(Queue, request(Id, _, Job), [timeout(0)])
    ->  Claimed = [Id-Job|Claimed0],
        Stopped = Stopped0
    ;   Claimed = Claimed0,
        Stopped = [Queue|Stopped0]
    ).

%   Waits for the answers of the lists the receivers took.  If the time
%   runs out, the lists taken back are posted again behind those the
%   receivers hold, and the requests stay pending for a later sync.

await_taken(Requests, Claimed, Deadline, Results) :-
    exclude([request(Id, _, _)]>>memberchk(Id-_, Claimed), Requests, Theirs),
    thread_self(Me),
    deadline_wait_options(Deadline, Options),
    (   foldl(await_reply(Me, Options), Theirs, Results0, [])
    ->  Results = Results0
    ;   forall(( member(request(Id, Queue, _), Requests),
                 memberchk(Id-Job, Claimed) ),
               thread_send_message(Queue, request(Id, Me, Job))),
        throw(time_limit_exceeded)
    ).

%   Each answer is received by its own id: answers to requests of an
%   enclosing activation, in the same thread, stay in the queue for it.
%   An answer that arrived stays received even if a later one times out.

await_reply(Me, Options, request(Id, _, _), [Id-Result|Results], Results) :-
    (   nb_current('$proloop_answered', Answered),
        memberchk(Id-Result0, Answered)
    ->  Result = Result0
    ;   thread_get_message(Me, '$proloop_reply'(Id, Result), Options),
        remember_answer(Id, Result)
    ).

remember_answer(Id, Result) :-
    (   nb_current('$proloop_answered', Answered)
    ->  true
    ;   Answered = []
    ),
    nb_setval('$proloop_answered', [Id-Result|Answered]).

run_claimed(Requests, Claimed, Results) :-
    forget_answers(Requests),
    foldl(run_if_claimed(Claimed), Requests, Results, []).

forget_answers(Requests) :-
    (   nb_current('$proloop_answered', Answered)
    ->  exclude([Id-_]>>memberchk(request(Id, _, _), Requests), Answered, Kept),
        nb_setval('$proloop_answered', Kept)
    ;   true
    ).

run_if_claimed(Claimed, request(Id, _, _), Results0, Results) :-
    (   memberchk(Id-Job, Claimed)
    ->  run_job(Job, Result),
        Results0 = [Id-Result|Results]
    ;   Results0 = Results
    ).

%   The results are unified in the order posted; the first exception, or
%   else the first failure, decides the outcome.

settle(Requests, Results) :-
    templates(Templates),
    (   member(request(Id, _, _), Requests),
        memberchk(Id-exception(Error), Results)
    ->  throw(Error)
    ;   member(request(Id, _, _), Requests),
        memberchk(Id-failed, Results)
    ->  fail
    ;   maplist(unify_template(Results, Templates), Requests)
    ).

unify_template(Results, Templates, request(Id, _, _)) :-
    memberchk(Id-true(Copy), Results),
    (   memberchk(Id-Template, Templates)
    ->  Template = Copy
    ;   true
    ).

%!  sync_activation(:Goal) is nondet.
%
%   Runs Goal, a method body, as an activation of its own: lists it posts
%   are synced when it succeeds, before its bindings reach the caller;
%   lists the caller posted earlier stay the caller's.  When Goal fails
%   or raises, the lists it posted become the caller's, so that the
%   caller's next sync still waits for them and reports their problems.

sync_activation(Goal) :-
    pending(Outer),
    nb_setval('$proloop_pending', []),
    setup_call_catcher_cleanup(
        true,
        ( call(Goal),
          sync,
          nb_setval('$proloop_pending', Outer)
        ),
        Catcher,
        end_activation(Catcher, Outer)).

end_activation(exit, _) :- !.
end_activation(!, _) :- !.
end_activation(external_exception(_), _) :- !.
end_activation(_, Outer) :-
    pending(Mine),
    append(Mine, Outer, Pending),
    nb_setval('$proloop_pending', Pending).

%!  close_mailbox(+Receiver) is det.
%
%   Ends the mailbox thread of Receiver after the lists already posted to
%   it; called when the object is destroyed.

close_mailbox(Receiver) :-
    with_mutex(proloop_mailbox,
               (   retract(mailbox_(Receiver, Queue, _, _))
               ->  thread_send_message(Queue, close)
               ;   true
               )).

%!  cancel_all_mailboxes(+Reason) is det.
%
%   Raises Reason in every mailbox thread that is running a list; each
%   sender is answered with the exception.

cancel_all_mailboxes(Reason) :-
    forall(mailbox_(_, _, Thread, Busy),
           catch(thread_signal(Thread, cancel_if_busy(Busy, Reason)), _, true)).

cancel_if_busy(Busy, Reason) :-
    (   flag(Busy, 1, 1)
    ->  throw(Reason)
    ;   true
    ).

:- multifile prolog:message//1.

prolog:message(proloop_mailbox(unanswered(Sender, failed))) -->
    [ 'A list of messages posted by ~p failed after its sender ended'-[Sender] ].
prolog:message(proloop_mailbox(unanswered(Sender, exception(E)))) -->
    [ 'A list of messages posted by ~p raised after its sender ended: '-[Sender] ],
    '$messages':translate_message(E).
