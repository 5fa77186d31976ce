:- module(proloop_workers,
          [ run_concurrently/2,         % +Jobs, +Timeout
            run_detached/1,             % +Jobs
            set_worker_pool/1,          % +Options
            worker_pool/1,              % -Options
            cancel_all_jobs/1           % +Reason
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(deadline).
:- use_module(mailbox, [activation_result/3]).
:- use_module(critical, [begin_wait/1]).

/** <module> The worker pool of PROLoop

Methods that run "at the same time" (the PAR_I and PAR_III operators) run
on a pool of persistent worker threads: no thread is created per message.
The pool keeps at least `min` workers (by default the number of cores)
and grows, up to `max`, while every worker is busy and jobs wait.  Robot
methods often wait (for an arm, a sensor, a critical section) rather than
compute, and a waiting method must never keep another one from starting:
that is what the growth is for.  Workers beyond `min` end after some idle
seconds.

A job is a goal with a template: the worker runs the goal once and sends
back the instantiated template, `failed`, or the exception.  Jobs can be
cancelled: a queued job is withdrawn, a running one receives an exception
in its worker, so that its cleanup handlers run.

A client waiting for its jobs waits for the workers that run them: these
waits are edges of the wait-for graph of library(proloop/critical), so a
job that needs a critical section its client holds raises
proloop_deadlock(Cycle) instead of waiting forever.
*/

:- dynamic
    worker_/1,                          % Thread
    queued_job_/3,                      % JobId, Client, Job
    cancelled_/2,                       % JobId, Reason
    running_job_/2,                     % JobId, Thread
    awaited_jobs_/3,                    % FirstJobId, Client, JobId-Template list
    pool_setting_/2.                    % Name, Value

% The flags proloop_workers and proloop_busy count the workers alive and
% those running a job; each worker keeps the id of its job in the global
% variable '$proloop_job', which is what cancellation checks.

pool_setting_(min, Cores) :-
    current_prolog_flag(cpu_count, Cores0),
    Cores is max(1, Cores0).
pool_setting_(max, 256).
pool_setting_(idle, 10).

setting(Name, Value) :-
    once(pool_setting_(Name, Value)).

%!  set_worker_pool(+Options) is det.
%
%   Configures the pool: min(N) workers kept alive (default: the number of
%   cores), max(N) workers at most (default 256), idle(Seconds) before a
%   worker beyond `min` ends (default 10).  Running workers are not
%   stopped; a smaller `max` applies to the workers started from now on.
%
%   @error domain_error(worker_pool_option, O) for an unknown option
%   @error domain_error(worker_pool, Options) if min exceeds max

set_worker_pool(Options) :-
    must_be(list, Options),
    maplist(check_pool_option, Options),
    setting(min, Min0), setting(max, Max0), setting(idle, Idle0),
    option(min(Min), Options, Min0),
    option(max(Max), Options, Max0),
    option(idle(Idle), Options, Idle0),
    (   Min =< Max
    ->  true
    ;   domain_error(worker_pool, Options)
    ),
    with_mutex(proloop_workers,
               ( retractall(pool_setting_(_, _)),
                 assertz(pool_setting_(min, Min)),
                 assertz(pool_setting_(max, Max)),
                 assertz(pool_setting_(idle, Idle)) )).

check_pool_option(Option) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   Option = min(N)
    ->  must_be(positive_integer, N)
    ;   Option = max(N)
    ->  must_be(positive_integer, N)
    ;   Option = idle(S)
    ->  must_be(number, S),
        (   S > 0
        ->  true
        ;   domain_error(positive_number, S)
        )
    ;   domain_error(worker_pool_option, Option)
    ).

%!  worker_pool(-Options) is det.
%
%   Options describes the pool: min/1, max/1, idle/1 and workers(N), the
%   number of workers alive now.

worker_pool([min(Min), max(Max), idle(Idle), workers(N)]) :-
    setting(min, Min),
    setting(max, Max),
    setting(idle, Idle),
    flag(proloop_workers, N, N).

job_queue(Queue) :-
    (   catch(message_queue_property(Queue, alias(proloop_jobs)), _, fail)
    ->  true
    ;   with_mutex(proloop_workers,
                   (   catch(message_queue_property(Queue, alias(proloop_jobs)), _, fail)
                   ->  true
                   ;   message_queue_create(Queue, [alias(proloop_jobs)])
                   ))
    ).

%   Called before a job is queued: start a worker unless enough of them
%   are idle for the jobs already waiting.  The common case, an idle
%   worker at hand, takes no lock.

ensure_worker(Queue) :-
    (   enough_workers(Queue)
    ->  true
    ;   with_mutex(proloop_workers,
                   (   enough_workers(Queue)
                   ->  true
                   ;   start_worker(Queue)
                   ))
    ).

enough_workers(Queue) :-
    flag(proloop_workers, Workers, Workers),
    setting(min, Min),
    (   Workers < Min
    ->  fail
    ;   setting(max, Max),
        Workers >= Max
    ->  true
    ;   flag(proloop_busy, Busy, Busy),
        message_queue_property(Queue, size(Waiting)),
        Busy + Waiting < Workers
    ).

start_worker(Queue) :-
    flag(proloop_workers, N, N + 1),
    thread_create(worker_loop(Queue), Thread, [detached(true)]),
    assertz(worker_(Thread)).

worker_loop(Queue) :-
    nb_setval('$proloop_job', none),
    setting(idle, Idle),
    (   thread_get_message(Queue, job(Id), [timeout(Idle)])
    ->  (   retract(queued_job_(Id, Client, Job))
        ->  run_job(Id, Client, Job)
        ;   true                        % withdrawn, or run by its client
        ),
        worker_loop(Queue)
    ;   retire_or_continue(Queue)
    ).

retire_or_continue(Queue) :-
    thread_self(Me),
    with_mutex(proloop_workers,
               (   flag(proloop_workers, Workers, Workers),
                   setting(min, Min),
                   Workers > Min
               ->  flag(proloop_workers, _, Workers - 1),
                   retract(worker_(Me)),
                   Retire = true
               ;   Retire = false
               )),
    (   Retire == true
    ->  true
    ;   worker_loop(Queue)
    ).

%   The job runs as an activation of its own (activation_result/3), so
%   that nothing it does ends the worker and no PAR_II list it posts is
%   left behind for the next job.  The reply goes to the client last,
%   after the worker has cleared its job: a cancellation that arrives
%   later finds nothing to cancel, and the wait-for graph no edge to it.

run_job(Id, Client, Template-Goal) :-
    thread_self(Me),
    setup_call_cleanup(
        ( flag(proloop_busy, B, B + 1),
          assertz(running_job_(Id, Me)),
          nb_setval('$proloop_job', Id) ),
        (   retract(cancelled_(Id, Reason))
        ->  Result = exception(Reason)
        ;   activation_result(Goal, Template, Result)
        ),
        ( nb_setval('$proloop_job', none),
          retractall(cancelled_(Id, _)),
          retractall(running_job_(Id, _)),
          flag(proloop_busy, B1, B1 - 1) )),
    reply(Client, Id, Result).

reply(none, _, _) :- !.
reply(Client, Id, Result) :-
    catch(thread_send_message(Client, '$proloop_done'(Id, Result)), _, true).

%!  run_concurrently(+Jobs, +Timeout) is semidet.
%
%   Runs every job of Jobs, a list of Template-Goal, at the same time on
%   the pool and waits for all of them.  Each goal runs once, on a copy;
%   when all succeed, each Template is unified with its instantiated copy.
%   When one fails or raises, the others are cancelled (their cleanup runs
%   before this predicate returns) and the call fails or raises the first
%   exception.  Timeout is `infinite` or seconds; when it runs out every
%   job is cancelled and `time_limit_exceeded` is raised.

run_concurrently(Jobs, Timeout) :-
    job_queue(Queue),
    thread_self(Me),
    deadline(Timeout, Deadline),
    queue_jobs(Jobs, Me, Ids),
    maplist(awaited, Ids, Jobs, Awaited),
    Wait = wait(Awaited, unrecorded),
    setup_call_catcher_cleanup(
        true,
        ( maplist(start_job(Queue), Ids),
          collect(Ids, Queue, Wait, Deadline, [], Results) ),
        Catcher,
        end_jobs(Catcher, Wait, Ids)),
    forget_cancellations(Results),
    outcome(Jobs, Ids, Results).

awaited(Id, Template-_, Id-Template).

%   The jobs of a call are all recorded, or none: a job that cannot be
%   (a cyclic term) must not leave the others to run for a caller that
%   raised.  A recorded job runs only once its message is sent.

queue_jobs(Jobs, Client, Ids) :-
    maplist(new_job_id, Jobs, Ids),
    catch(maplist(record_job(Client), Ids, Jobs),
          Error,
          ( forall(member(Id, Ids), retractall(queued_job_(Id, _, _))),
            throw(Error) )).

new_job_id(_, Id) :-
    flag(proloop_job, Id, Id + 1).

record_job(Client, Id, Job) :-
    assertz(queued_job_(Id, Client, Job)).

start_job(Queue, Id) :-
    ensure_worker(Queue),
    thread_send_message(Queue, job(Id)).

%   A client that has waited a first interval in vain enters its waits in
%   the wait-for graph, checking that they close no cycle: most calls end
%   sooner and never pay for that.  Wait is wait(Awaited, State), Awaited
%   the JobId-Template pairs and State, set with nb_setarg/3, telling
%   whether they were recorded.

record_wait(Wait) :-
    (   arg(2, Wait, recorded)
    ->  true
    ;   arg(1, Wait, Awaited),
        Awaited = [Key-_|_],
        thread_self(Me),
        nb_setarg(2, Wait, recorded),
        begin_wait(assertz(awaited_jobs_(Key, Me, Awaited)))
    ).

end_jobs(Catcher, wait(Awaited, _), Ids) :-
    (   Awaited = [Key-_|_]
    ->  retractall(awaited_jobs_(Key, _, _))
    ;   true
    ),
    cancel_unfinished(Catcher, Ids).

%   A cancellation can be recorded for a job that has just ended: once
%   its reply is in, nothing will read it.

forget_cancellations(Results) :-
    forall(member(Id-_, Results), retractall(cancelled_(Id, _))).

%   collect(+Pending, +Queue, +Wait, +Deadline, +Results0, -Results):
%   waits for the replies of Pending; at the first failure or exception
%   the others are cancelled and their replies awaited for a grace period
%   at most.

collect([], _, _, _, Results, Results) :- !.
collect(Pending, Queue, Wait, Deadline, Results0, Results) :-
    (   receive_done(Pending, Queue, Wait, Deadline, Id, Result)
    ->  settled(Id, Pending, Pending1),
        Results1 = [Id-Result|Results0],
        (   Result = true(_)
        ->  collect(Pending1, Queue, Wait, Deadline, Results1, Results)
        ;   cancel_jobs(Pending1, proloop_cancelled),
            grace_deadline(Grace),
            collect_cancelled(Pending1, Queue, Wait, Grace, Results1, Results)
        )
    ;   cancel_jobs(Pending, time_limit_exceeded),
        grace_deadline(Grace),
        collect_cancelled(Pending, Queue, Wait, Grace,
                          [timeout-exception(time_limit_exceeded)|Results0], Results)
    ).

settled(Id, Pending, Pending1) :-
    (   selectchk(Id, Pending, Pending2)
    ->  Pending1 = Pending2
    ;   Pending1 = Pending
    ).

%   Cancelled jobs are given a grace period to run their cleanup; one that
%   ignores its cancellation does not keep the caller beyond it.

grace_deadline(Deadline) :-
    deadline(2, Deadline).

collect_cancelled([], _, _, _, Results, Results) :- !.
collect_cancelled(Pending, Queue, Wait, Grace, Results0, Results) :-
    (   receive_done(Pending, Queue, Wait, Grace, Id, Result)
    ->  settled(Id, Pending, Pending1),
        collect_cancelled(Pending1, Queue, Wait, Grace, [Id-Result|Results0], Results)
    ;   Results = Results0
    ).

%   receive_done(+Pending, +Queue, +Wait, +Deadline, -Id, -Result) waits
%   for the reply of one pending job.  While it waits, the caller runs its
%   own jobs that no worker has taken yet: a pool whose workers all wait
%   (for each other, or for a job queued behind them) still makes
%   progress.  A reply for a job not pending is a late answer to a call
%   that was cancelled and has gone: it is dropped.  A deadlock found when
%   the caller enters its waits in the graph is its problem as a job's
%   would be, Id `deadlock`: the jobs are cancelled and their cleanup
%   runs before the call raises it.

receive_done(Pending, Queue, Wait, Deadline, Id, Result) :-
    thread_self(Me),
    help_interval(Deadline, Options, Final),
    (   thread_get_message(Me, '$proloop_done'(Id0, Result0), Options)
    ->  (   memberchk(Id0, Pending)
        ->  Id = Id0,
            Result = Result0
        ;   receive_done(Pending, Queue, Wait, Deadline, Id, Result)
        )
    ;   Final == false,
        catch(record_wait(Wait), proloop_deadlock(Cycle), true),
        (   nonvar(Cycle)
        ->  Id = deadlock,
            Result = exception(proloop_deadlock(Cycle))
        ;   (   member(Own, Pending),
                retract(queued_job_(Own, Me, Job))
            ->  run_job(Own, Me, Job)
            ;   true
            ),
            receive_done(Pending, Queue, Wait, Deadline, Id, Result)
        )
    ).

%   The caller looks for work of its own every 20 ms, short of the
%   deadline.

help_interval(Deadline, [deadline(Wake)], Final) :-
    get_time(Now),
    Wake0 is Now + 0.02,
    (   Deadline == infinite
    ->  Wake = Wake0,
        Final = false
    ;   Wake0 < Deadline
    ->  Wake = Wake0,
        Final = false
    ;   Wake = Deadline,
        Final = true
    ).

%   Cancelling: a job still queued is withdrawn, and answered here as
%   cancelled; a running job gets the exception in its worker.

cancel_jobs(Ids, Reason) :-
    thread_self(Me),
    forall(member(Id, Ids),
           (   retract(queued_job_(Id, _, _))
           ->  thread_send_message(Me, '$proloop_done'(Id, exception(Reason)))
           ;   assertz(cancelled_(Id, Reason)),
               signal_workers(cancel_if_running(Id, Reason))
           )).

%   All workers are asked: the worker of a job that has just started may
%   not have recorded itself yet; cancellation is rare and the pool small.

signal_workers(Goal) :-
    forall(worker_(Worker),
           catch(thread_signal(Worker, Goal), _, true)).

cancel_if_running(Id, Reason) :-
    (   nb_current('$proloop_job', Id)
    ->  throw(Reason)
    ;   true
    ).

%   When the caller itself is interrupted while it waits, its jobs are
%   cancelled and their replies drained, so nothing keeps running for a
%   caller that is gone.

cancel_unfinished(exit, _) :- !.
cancel_unfinished(_, Ids) :-
    cancel_jobs(Ids, proloop_cancelled),
    thread_self(Me),
    forall(member(Id, Ids),
           (   thread_get_message(Me, '$proloop_done'(Id, _), [timeout(0)])
           ->  retractall(cancelled_(Id, _))
           ;   true
           )).

outcome(Jobs, Ids, Results) :-
    (   first_problem(Ids, Results, Problem)
    ->  (   Problem = exception(Error)
        ->  throw(Error)
        ;   fail
        )
    ;   maplist(unify_result(Results), Jobs, Ids)
    ).

%   The first problem in time is the one reported: failures and exceptions
%   of the jobs cancelled because of it are consequences.

first_problem(_, Results, Problem) :-
    reverse(Results, InOrder),
    member(_-Result, InOrder),
    Result \= true(_),
    !,
    Problem = Result.

unify_result(Results, Template-_, Id) :-
    memberchk(Id-true(Copy), Results),
    Template = Copy.

%!  run_detached(+Jobs) is det.
%
%   Runs each goal of Jobs, a list of Description-Goal with Goal module
%   qualified, once on the pool without waiting for it.  Either all of
%   them start or, if one cannot be recorded (a cyclic term), none does.
%   If a Goal fails or raises, the hook
%   proloop_workers:detached_problem(Description, Problem) is called in
%   the worker, with Problem `failed` or exception(E).

run_detached(Jobs) :-
    must_be(list, Jobs),
    job_queue(Queue),
    maplist(detached_job, Jobs, Detached),
    queue_jobs(Detached, none, Ids),
    maplist(start_job(Queue), Ids).

detached_job(Description-Goal, Description-detached(Description, Goal)).

:- multifile detached_problem/2.

detached(Description, Goal) :-
    catch(( call(Goal) -> true ; report_detached(Description, failed) ),
          Error,
          report_detached(Description, exception(Error))).

report_detached(Description, Problem) :-
    (   catch(detached_problem(Description, Problem), _, fail)
    ->  true
    ;   print_message(error, proloop_workers(detached_problem(Description, Problem)))
    ).

%!  cancel_all_jobs(+Reason) is det.
%
%   Withdraws every queued job (its client receives exception(Reason)) and
%   raises Reason in every running job.

cancel_all_jobs(Reason) :-
    withdraw_jobs(Reason),
    signal_workers(cancel_running(Reason)).

withdraw_jobs(Reason) :-
    forall(retract(queued_job_(Id, Client, _)),
           reply(Client, Id, exception(Reason))).

cancel_running(Reason) :-
    (   nb_current('$proloop_job', Id),
        Id \== none
    ->  throw(Reason)
    ;   true
    ).

%   A client waits for the worker of each of its jobs that is running;
%   a job it runs itself is no wait.

:- multifile proloop_critical:thread_wait/3.

proloop_critical:thread_wait(Client, job(Template), Worker) :-
    awaited_jobs_(_, Client, Awaited),
    member(Id-Template, Awaited),
    running_job_(Id, Worker),
    Worker \== Client.

:- multifile prolog:message//1.

prolog:message(proloop_workers(detached_problem(Description, failed))) -->
    [ 'Detached job ~p failed'-[Description] ].
prolog:message(proloop_workers(detached_problem(Description, exception(E)))) -->
    [ 'Detached job ~p raised: '-[Description] ],
    '$messages':translate_message(E).
