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
:- use_module(deadline).
:- use_module(names, [name_entry/3, remote_name/2, fresh_number/2]).
:- use_module(dispatch, [receiver_error/3]).
:- use_module(critical, [begin_wait/1]).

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
sync costs the same for each list it settles: the bookkeeping is indexed
facts and a result array, never a list that each post or answer copies or
scans.
*/

:- meta_predicate
    post(+, ?, 0),
    sync_activation(0),
    activation_result(0, ?, -).

% The lists a thread has posted and not settled are numbered by that
% thread: their local numbers.  The lists of the current activation are
% those numbered from '$proloop_start' up to, not including,
% '$proloop_next' (non-backtrackable global variables, 0 when unset).
% An activation begins after every list of the activations around it, so
% each activation's lists are a range, the innermost one last.  When an
% activation fails or raises, its lists join the caller's range (the
% start goes back to the caller's); when a sync settles a range, the next
% number goes back to its start.  So a range never has holes, and the
% numbers stay small.
%
% Thread-local:
%   - request_(Local, Id, Queue, Receiver, Thread, Job): the outstanding
%     list Local, posted as request Id to the mailbox Queue of Receiver,
%     served by Thread, with the sender's copy of its Job.  Asserted
%     newest first, so that the lists to one queue come newest first;
%     indexed on the local number and on the queue, so that a post costs
%     the same however many lists are outstanding, and the lists to one
%     queue are found without going through the others.
%   - parked_(Local, Record): the answer of list Local, received or
%     computed before the sync that settles it (by an inner activation's
%     sync, or by a sync that was interrupted).  The term Id-Result is in
%     the recorded database, which holds any term, cyclic ones too.
%
% Backtrackable global variable '$proloop_templates': the sender's terms
% of the current activation, t(Local, Id, Template) in an open list
% q(Front, Tail), in the order posted, that sync/0 unifies with the
% results.  A template that backtracking took away has nobody left to
% receive bindings; its list is still waited for.  Id tells a template
% from that of a list settled before under the same number.

:- thread_local
    request_/6,
    parked_/2.

% Shared:
%   - mailbox_(Receiver, Queue, Thread): the mailbox of Receiver.
%   - queued_(Id, Queue, ReplyTo): a list not yet taken, whose job travels
%     in the message request(Id, Job) of Queue.  It is run by whoever
%     retracts it first: the mailbox thread, or its sender taking it back
%     (with its own copy of the job).  Only the mailbox thread ever reads
%     its queue: a second reader of a queue with a waiting reader can
%     block in SWI-Prolog 9.0.4.
%   - running_(Queue, Id): the thread of Queue is running request Id, or
%     about to take it.  A list is queued or running until its answer
%     goes, which is what the wait-for graph relies on.
%   - awaiting_(Sender, Id, Receiver, Thread): Sender waits in sync for
%     request Id, and the lists it posted before to Receiver.

:- dynamic
    mailbox_/3,
    queued_/3,
    running_/2,
    awaiting_/4.

% The counters and flags in global variables are small integers and
% atoms, which nb_linkval/2 stores as they are: nothing to copy.
counter(Name, Value) :-
    (   nb_current(Name, Value0)
    ->  Value = Value0
    ;   Value = 0
    ).

templates(Templates) :-
    (   nb_current('$proloop_templates', Templates0),
        Templates0 = q(_, _)
    ->  Templates = Templates0
    ;   Templates = q(Empty, Empty)
    ).

fresh_templates :-
    b_setval('$proloop_templates', q(Empty, Empty)).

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
    templates(q(Front, [t(Local, Id, Template)|Tail])),
    b_setval('$proloop_templates', q(Front, Tail)).

% Sending and recording are one step that no signal interrupts.  Looking
% the mailbox up and sending run under the lock that close_mailbox/1
% takes, so no list reaches a mailbox that is closing.
post_request(Receiver, Me, Job, Local, Id) :-
    counter('$proloop_next', Local),
    fresh_number(proloop_request, Id),
    with_mutex(proloop_mailbox, queue_request(Receiver, reply(Me, Local), Id, Job, Queue, Thread)),
    asserta(request_(Local, Id, Queue, Receiver, Thread, Job)),
    Next is Local + 1,
    nb_linkval('$proloop_next', Next).

queue_request(Receiver, ReplyTo, Id, Job, Queue, Thread) :-
    mailbox(Receiver, Job, Queue, Thread),
    assertz(queued_(Id, Queue, ReplyTo)),
    thread_send_message(Queue, request(Id, Job)).

% A mailbox is opened only for a receiver that exists: one opened after
% its object was destroyed would never be closed.  The port of an
% instance, port(Instance), lives as long as the instance.  An object a
% live peer serves gets a mailbox here too, which sends its lists there
% one after another; library(proloop/net) closes it with the session.
%
% The receiver is checked again once its mailbox is there: an object
% destroyed meanwhile either finds the mailbox when it closes its
% mailboxes (close_mailboxes/1), or is found gone here, and the mailbox
% closed again.
mailbox(Receiver, Template-_, Queue, Thread) :-
    (   mailbox_(Receiver, Queue0, Thread0)
    ->  Queue = Queue0,
        Thread = Thread0
    ;   receiver_exists(Receiver)
    ->  open_mailbox(Receiver, Queue, Thread),
        (   receiver_exists(Receiver)
        ->  true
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

open_mailbox(Receiver, Queue, Thread) :-
    message_queue_create(Queue),
    catch(thread_create(serve(Queue), Thread, [detached(true)]),
          Error,
          ( message_queue_destroy(Queue),
            throw(Error) )),
    assertz(mailbox_(Receiver, Queue, Thread)).

%   The mailbox thread.  running_/2 is asserted before the list is taken
%   and retracted before it is answered.  A cancellation
%   (cancel_all_mailboxes/1) raises only inside run_list/2, never in the
%   loop itself.

serve(Queue) :-
    thread_get_message(Queue, Message),
    (   Message = request(Id, Job)
    ->  serve_request(Queue, Id, Job),
        serve(Queue)
    ;   Message == close
    ->  message_queue_destroy(Queue)
    ;   serve(Queue)
    ).

serve_request(Queue, Id, Job) :-
    assertz(running_(Queue, Id)),
    (   retract(queued_(Id, Queue, ReplyTo))
    ->  run_list(Job, Result),
        retract(running_(Queue, Id)),
        answer(ReplyTo, Id, Result)
    ;   retract(running_(Queue, Id))    % taken back by its sender
    ).

run_list(Template-Goal, Result) :-
    catch(cancellable_list(Goal, Template, Result0),
          Error,
          ( nb_linkval('$proloop_in_list', false),
            Result0 = exception(Error) )),
    Result = Result0.

cancellable_list(Goal, Template, Result) :-
    nb_linkval('$proloop_in_list', true),
    activation_result(Goal, Template, Result),
    nb_linkval('$proloop_in_list', false).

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
    begin_activation(Outer, Start, Templates),
    catch(activation_outcome(Goal, Outer, Template, Result0),
          Error,
          ( nb_linkval('$proloop_start', Outer),
            Result0 = exception(Error) )),
    b_setval('$proloop_templates', Templates),
    settle_abandoned(Start),
    Result = Result0.

activation_outcome(Goal, Outer, Template, Result) :-
    (   run_activation(Goal, Outer)
    ->  Result = true(Template)
    ;   Result = failed
    ).

settle_abandoned(Start) :-
    counter('$proloop_next', Next),
    (   Next =:= Start
    ->  true
    ;   counter('$proloop_start', Outer),
        templates(Templates),
        fresh_templates,
        setup_call_cleanup(
            nb_linkval('$proloop_start', Start),
            catch(( sync(infinite)
                  ->  true
                  ;   print_message(warning, proloop_mailbox(abandoned(failed)))
                  ),
                  Error,
                  print_message(warning, proloop_mailbox(abandoned(exception(Error))))),
            nb_linkval('$proloop_start', Outer)),
        b_setval('$proloop_templates', Templates)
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
    ->  fresh_templates
    ;   default_timeout(Timeout),
        sync(Timeout)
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
    ->  fresh_templates
    ;   Count is End - Start,
        functor(Slots, results, Count),
        setup_call_catcher_cleanup(
            take_back(Start, End, Slots, Plan),
            settle_plan(Plan, Start, End, Slots, Deadline),
            Catcher,
            keep_unsettled(Catcher, Plan, Start, Slots)),
        settle(Start, End, Slots)
    ).

settle_plan(Plan, Start, End, Slots, Deadline) :-
    await_answers(Plan, Start, End, Slots, Deadline),
    run_claimed(Plan, Start, Slots).

%   take_back(+Start, +End, +Slots, -Plan) runs as the setup, where no
%   signal can interrupt: it puts the answers parked for the range into
%   Slots (one slot per list, Id-Result, filled with nb_setarg/3 so that
%   an interrupted sync can park them again) and takes back this
%   thread's lists still queued at every receiver that is busy.  They
%   are taken newest first, and per receiver only as long as taking
%   succeeds: the receiver takes from the oldest end, so what remains
%   with it is a prefix of this thread's lists (those of enclosing
%   activations too), what is taken a suffix, and the order is kept.
%   So when the newest list at a receiver is no longer queued, there is
%   nothing to take there, which is the common case of a receiver that
%   runs the list it was just sent.
%
%   Plan is plan(Missing, Before, Waits, Claims): the number of slots the
%   receivers will fill, the local numbers of older lists of enclosing
%   activations that must end before a taken list may run, the waits to
%   record in the wait-for graph, and the lists taken, oldest first per
%   receiver.

take_back(Start, End, Slots, plan(Missing, Before, Waits, Claims)) :-
    fill_parked(Start, End, Start, Slots, [], Lists, 0, Parked),
    sort(0, @>=, Lists, NewestFirst),
    newest_per_queue(NewestFirst, none, Queues),
    foldl(plan_queue(Start, Slots), Queues, plan([], [], []), plan(Before, Waits, Claims)),
    include(in_range(Start), Claims, Own),
    length(Own, Taken),
    Missing is End - Start - Parked - Taken.

%   fill_parked/8 also lists the lists of the range, q(Queue, Local, Id,
%   Receiver, Thread); sorted, the first of each queue is the newest list
%   posted to it, in the range and so of all this thread's lists, as the
%   range is the newest part of them.

fill_parked(L, End, Start, Slots, Qs0, Qs, P0, P) :-
    (   L =:= End
    ->  Qs = Qs0,
        P = P0
    ;   request_(L, Id, Queue, Receiver, Thread, _),
        !,
        (   parked_answer(L, Id, Result)
        ->  I is L - Start + 1,
            nb_setarg(I, Slots, Id-Result),
            P1 is P0 + 1
        ;   P1 = P0
        ),
        L1 is L + 1,
        fill_parked(L1, End, Start, Slots, [q(Queue, L, Id, Receiver, Thread)|Qs0], Qs, P1, P)
    ).

newest_per_queue([], _, []).
newest_per_queue([List|Lists], Last, Queues) :-
    List = q(Queue, _, _, _, _),
    (   Queue == Last
    ->  Queues = Queues1
    ;   Queues = [List|Queues1]
    ),
    newest_per_queue(Lists, Queue, Queues1).

plan_queue(Start, Slots, q(Queue, L, Id, Receiver, Thread), plan(B0, W0, C0), plan(B, W, C)) :-
    (   queued_(Id, Queue, _),
        busy(Queue)
    ->  findall(Take, take_one(Queue, Take), Taken),
        partition(is_claim, Taken, Newest, Stops),
        reverse(Newest, Oldest)
    ;   Oldest = [],
        Stops = [stop(L, Id)]
    ),
    append(Oldest, C0, C),
    (   Stops = [stop(L0, Id0)],
        \+ answered(L0, Start, Slots)
    ->  W = [awaited(Id0, Receiver, Thread)|W0],
        (   L0 < Start,
            Oldest \== []
        ->  B = [L0|B0]
        ;   B = B0
        )
    ;   W = W0,
        B = B0
    ).

is_claim(claim(_, _, _)).

% A mailbox thread that is about to take a list is not busy yet: that
% list may be the sender's own, which the thread is about to run.
busy(Queue) :-
    running_(Queue, Id),
    \+ queued_(Id, _, _).

take_one(Queue, Take) :-
    request_(L, Id, Queue, _, _, Job),
    (   retract(queued_(Id, Queue, _))
    ->  Take = claim(L, Id, Job)
    ;   !,
        Take = stop(L, Id)
    ).

in_range(Start, claim(L, _, _)) :-
    L >= Start.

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
%   a first 10 ms in vain enters its waits in the wait-for graph, checking
%   that they close no cycle: most syncs end sooner and never pay for it.

await_answers(plan(Missing, Before, Waits, _), Start, End, Slots, Deadline) :-
    (   Missing =:= 0,
        Before == []
    ->  true
    ;   thread_self(Me),
        get_time(Now),
        Soon is Now + 0.01,
        (   Deadline == infinite
        ->  Patience = Soon
        ;   Patience is min(Soon, Deadline)
        ),
        receive_answers(Missing, Before, Me, [deadline(Patience)], Start, End, Slots,
                        Missing1, Before1),
        (   Missing1 =:= 0,
            Before1 == []
        ->  true
        ;   deadline_wait_options(Deadline, Options),
            setup_call_cleanup(
                true,
                ( begin_wait(forall(member(awaited(Id, Receiver, Thread), Waits),
                                    assertz(awaiting_(Me, Id, Receiver, Thread)))),
                  receive_answers(Missing1, Before1, Me, Options, Start, End, Slots,
                                  Missing2, Before2),
                  (   Missing2 =:= 0,
                      Before2 == []
                  ->  true
                  ;   throw(time_limit_exceeded)
                  ) ),
                forall(member(awaited(Id, Receiver, Thread), Waits),
                       retractall(awaiting_(Me, Id, Receiver, Thread))))
        )
    ).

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

%   Runs the lists taken back.  Answers of lists of enclosing activations
%   are parked for their sync.

run_claimed(plan(_, _, _, Claims), Start, Slots) :-
    run_claims(Claims, Start, Slots).

run_claims([], _, _).
run_claims([claim(L, Id, Template-Goal)|Claims], Start, Slots) :-
    activation_result(Goal, Template, Result),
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
    forall(( member(claim(L, Id, Job), Claims),
             \+ answered(L, Start, Slots) ),
           give_back(Me, L, Id, Job)),
    functor(Slots, _, Count),
    forall(( between(1, Count, I),
             arg(I, Slots, Slot),
             nonvar(Slot) ),
           ( L is Start + I - 1,
             Slot = Id-Result,
             park(L, Id, Result) )).

give_back(Me, L, Id, Job) :-
    request_(L, Id, Queue, Receiver, _, _),
    !,
    with_mutex(proloop_mailbox, requeue(Me, L, Id, Job, Queue, Receiver)).

requeue(Me, L, Id, Job, Queue, Receiver) :-
    (   mailbox_(Receiver, Queue, _)
    ->  assertz(queued_(Id, Queue, reply(Me, L))),
        thread_send_message(Queue, request(Id, Job))
    ;   Job = Template-_,
        park(L, Id, exception(error(existence_error(object, Receiver),
                                    object(Receiver, unknown, Template))))
    ).

%   Answers received before their sync are kept until it comes.  A
%   thread that ends with answers parked drops them as it ends.

park(L, Id, Result) :-
    (   nb_current('$proloop_parking', true)
    ->  true
    ;   thread_at_exit(proloop_mailbox:drop_parked),
        nb_setval('$proloop_parking', true)
    ),
    recordz('$proloop_parked', Id-Result, Record),
    assertz(parked_(L, Record)).

parked_answer(L, Id, Result) :-
    parked_(L, _),
    retract(parked_(L, Record)),
    !,
    instance(Record, Id0-Result0),
    erase(Record),
    Id0 == Id,
    Result = Result0.

drop_parked :-
    forall(retract(parked_(_, Record)), erase(Record)).

%   The range is forgotten in one step that no signal interrupts, before
%   its results are unified in the order posted: the first exception, or
%   else the first failure, decides the outcome.

settle(Start, End, Slots) :-
    sig_atomic(forget_range(Start, End)),
    templates(q(Front, _)),
    fresh_templates,
    (   arg(_, Slots, _-exception(Error))
    ->  throw(Error)
    ;   arg(_, Slots, _-failed)
    ->  fail
    ;   unify_templates(Front, Start, Slots)
    ).

forget_range(Start, End) :-
    forget_requests(Start, End),
    nb_linkval('$proloop_next', Start).

forget_requests(L, End) :-
    (   L < End
    ->  retract(request_(L, _, _, _, _, _)),
        L1 is L + 1,
        forget_requests(L1, End)
    ;   true
    ).

unify_templates(Templates, Start, Slots) :-
    (   var(Templates)
    ->  true
    ;   Templates = [t(L, Id, Template)|Rest],
        I is L - Start + 1,
        (   I >= 1,
            functor(Slots, _, Count),
            I =< Count,
            arg(I, Slots, Id-true(Copy))
        ->  Template = Copy
        ;   true
        ),
        unify_templates(Rest, Start, Slots)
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
    begin_activation(Outer, _, Templates),
    catch(run_activation(Goal, Outer), Error,
          ( nb_linkval('$proloop_start', Outer),
            throw(Error) )),
    b_setval('$proloop_templates', Templates).

%   begin_activation(-Outer, -Start, -Templates) starts an activation at
%   the next list of the thread; Outer and Templates are the caller's
%   start and templates, to be given back when it ends.

begin_activation(Outer, Start, Templates) :-
    counter('$proloop_start', Outer),
    counter('$proloop_next', Start),
    templates(Templates),
    fresh_templates,
    nb_linkval('$proloop_start', Start).

% The caller's range comes back however Goal ends; an exception or a
% signal that interrupts Goal comes back through the catch of the
% caller.
run_activation(Goal, Outer) :-
    (   once(Goal),
        sync
    ->  nb_linkval('$proloop_start', Outer)
    ;   nb_linkval('$proloop_start', Outer),
        fail
    ).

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
    (   mailbox_(Receiver, _, _)
    ->  true
    ;   has_mailbox(Receivers)
    ).

close_open_mailboxes([]).
close_open_mailboxes([Receiver|Receivers]) :-
    (   mailbox_(Receiver, _, _),
        retract(mailbox_(Receiver, Queue, _))
    ->  thread_send_message(Queue, close)
    ;   true
    ),
    close_open_mailboxes(Receivers).

%!  cancel_all_mailboxes(+Reason) is det.
%
%   Withdraws every list still queued in a mailbox, answering its sender
%   with exception(Reason), and raises Reason in every mailbox thread that
%   is running a list, whose sender is answered the same way.

cancel_all_mailboxes(Reason) :-
    forall(mailbox_(_, Queue, Thread),
           ( withdraw_requests(Queue, Reason),
             catch(thread_signal(Thread, cancel_running(Reason)), _, true) )).

withdraw_requests(Queue, Reason) :-
    forall(retract(queued_(Id, Queue, ReplyTo)),
           answer(ReplyTo, Id, exception(Reason))).

cancel_running(Reason) :-
    (   nb_current('$proloop_in_list', true)
    ->  throw(Reason)
    ;   true
    ).

%   A sender in sync waits for the thread of a receiver as long as the
%   newest list it waits for there is queued or running.

:- multifile proloop_critical:thread_wait/3.

proloop_critical:thread_wait(Sender, sync(Receiver), Thread) :-
    awaiting_(Sender, Id, Receiver, Thread),
    Thread \== Sender,
    (   queued_(Id, _, _)
    ->  true
    ;   running_(_, Id)
    ->  true
    ).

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
