/*  PROLoop message passing operators.
*/

:- module(proloop_messages,
          [ (::)/2,                     % +Receiver, +Messages
            (:&)/2,                     % +Receiver, +Messages
            par_i/3,                    % +Receiver, +Messages, +Timeout
            (:<<:)/2,                   % +Receiver, +Messages
            (:<<)/2,                    % +Receiver, +Messages
            (<<)/2,                     % +Receiver, +Messages
            sync/0,
            sync/1,                     % +Timeout
            async_errors/1,             % -Errors
            exclusive/2,                % +Self, :Goal
            emergency_stop/0,
            reset_emergency_stop/0,
            emergency_stopped/0,
            op(600, xfy, ::),
            op(600, xfy, :&),
            op(600, xfy, :<<:),
            op(600, xfy, :<<)
          ]).
:- use_module(library(error)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(dispatch).
:- use_module(names, [name_entry/3, remote_name/2]).
:- use_module(mailbox).
:- use_module(workers).
:- use_module(deadline).
:- use_module(locks, [with_object_lock/2]).

/** <module> PROLoop message passing

Messages are sent with four operators that give four degrees of
concurrency.  Messages is one message or a list of messages.

| operator | between objects | methods of one list | sender waits | results |
|----------|-----------------|---------------------|--------------|---------|
| `O :: Ms` (SEQ)      | no  | one after another  | yes | bindings at once |
| `O :& Ms` (PAR_I)    | no  | all at the same time | yes, for all | bindings at once |
| `O :<<: Ms` (PAR_II) | yes | one after another  | no  | bindings at sync |
| `O :<< Ms` (PAR_III) | yes | all at the same time | no | none |

These are the book's operators, but for PAR_I: the book's `:` is module
qualification in SWI-Prolog, so PAR_I is spelt `:&`.  `O << Ms` is
accepted as a second spelling of `O :<< Ms`, with the standard priority
of `<<`.

SEQ runs in the caller's thread.  PAR_I and PAR_III run on the worker
pool of library(proloop/workers); PAR_II lists go to the receiver's
mailbox (library(proloop/mailbox)).  Messages and results cross between
threads as copies: bindings come back only by the unifications the table
lists.

Every operator delivers a single message with deliver/2 (or the goal of
delivery_goal/3 when the message is known at compile time), which only
needs the receiver's name.  The operators differ in which thread runs
that delivery and when the sender waits for it; they do not differ in
how a method is found.

In a module that loads library(proloop), a SEQ send whose message (or
list of messages) is written out in the source is compiled to direct
calls of the dispatch predicates (library(proloop/method_compiler));
other sends go through the run-time path.  In a method body, `port Op
Messages` sends to the port of self with any of the operators
(library(proloop/ports)).
*/

%!  ::(+Receiver, +Messages) is nondet.
%
%   Send Messages to Receiver and run the methods one after another in
%   the calling thread.  Messages is a message or a proper list of
%   messages; the empty list does nothing.  Succeeds as often as the
%   methods do (once for deterministic methods).
%
%   @error instantiation_error if Receiver or a message is unbound.
%   @error type_error(callable, Message) for a message that is not
%   callable, type_error(list, Messages) for a partial or improper list.
%   @error existence_error(object, Receiver) if no object has that name.
%   @error existence_error(method, Name/Arity) if Receiver does not
%   understand a message.

% Every SEQ send that is not compiled comes here, so a good send does
% not pay for message_list/3; that raises the error of a bad one.
Receiver :: Messages :-
    (   is_list(Messages)
    ->  send_each(Messages, Receiver)
    ;   ( var(Messages) ; Messages = [_|_] )
    ->  message_list(Messages, _, sent_to(Receiver))
    ;   deliver(Receiver, Messages)
    ).

send_each([], _).
send_each([Message|Messages], Receiver) :-
    deliver(Receiver, Message),
    send_each(Messages, Receiver).

                 /*******************************
                 *     CONCURRENT OPERATORS     *
                 *******************************/

%!  timed_jobs(+Operator, +Jobs, -TimedJobs, -Resume) is semidet.
%!  timed_post(+Receiver, +List, +Goal, -Template, -TimedGoal) is semidet.
%
%   Hooks of a network emulator (library(proloop/network)), which fail
%   while no network is open.  timed_jobs/4 gives the jobs of a PAR_I
%   (Operator `par_i`) or PAR_III (`par_iii`) send that carry the
%   sender's virtual time to the threads that run them, and the goal
%   Resume that moves the sender's virtual time on once a PAR_I send has
%   all its answers.  timed_post/5 gives the Template and Goal that a
%   PAR_II list is posted with instead of List and Goal.

:- multifile
    timed_jobs/4,
    timed_post/5.
:- dynamic
    timed_jobs/4,
    timed_post/5.

%!  remote_detached(+Receiver, +List) is det.
%
%   Hook of library(proloop/net): starts every message of List on
%   Receiver, an object a live peer serves, without waiting; the peer
%   reports a message that fails or raises back, for async_errors/1.

:- multifile remote_detached/2.
:- dynamic remote_detached/2.

%!  :&(+Receiver, +Messages) is semidet.
%
%   PAR_I: runs every message of Messages at the same time on the worker
%   pool and waits for all of them; then their bindings are unified into
%   Messages.  If one fails or raises, the others are cancelled (their
%   cleanup handlers run) and the send fails or raises that exception.
%   Waits at most the time given by the flag `proloop_timeout`.
%
%   @error time_limit_exceeded if the timeout runs out (all are cancelled)
%   @error proloop_stopped during an emergency stop

Receiver :& Messages :-
    default_timeout(Timeout),
    par_i(Receiver, Messages, Timeout).

%!  par_i(+Receiver, +Messages, +Timeout) is semidet.
%
%   As `Receiver :& Messages`, waiting at most Timeout seconds (or
%   `infinite`).

par_i(Receiver, Messages, Timeout) :-
    must_be_timeout(Timeout),
    checked_send(Receiver, Messages, List),
    maplist(delivery_job(Receiver), List, Jobs),
    (   timed_jobs(par_i, Jobs, TimedJobs, Resume)
    ->  run_concurrently(TimedJobs, Timeout),
        call(Resume)
    ;   run_concurrently(Jobs, Timeout)
    ).

delivery_job(Receiver, Message, Message-(proloop_dispatch:deliver(Receiver, Message))).

%!  :<<:(+Receiver, +Messages) is det.
%
%   PAR_II: posts the list Messages to Receiver, which runs it in order
%   after everything this sender posted to it before, while the sender
%   goes on.  The results come back at the sender's next sync/0, which a
%   method activation does before it returns.

Receiver :<<: Messages :-
    checked_send(Receiver, Messages, List),
    Goal = proloop_messages:deliver_all(List, Receiver),
    (   timed_post(Receiver, List, Goal, TimedTemplate, TimedGoal)
    ->  post(Receiver, TimedTemplate, TimedGoal)
    ;   post(Receiver, List, Goal)
    ).

deliver_all([], _).
deliver_all([Message|Messages], Receiver) :-
    deliver(Receiver, Message),
    !,
    deliver_all(Messages, Receiver).

%!  :<<(+Receiver, +Messages) is det.
%
%   PAR_III: starts every message of Messages at the same time on the
%   worker pool and goes on; no bindings come back.  A message that
%   fails or raises is reported with print_message/2 and kept for
%   async_errors/1.  Either every message starts or, if one cannot be
%   copied (a cyclic term), none does.

Receiver :<< Messages :-
    checked_send(Receiver, Messages, List),
    (   \+ name_entry(Receiver, _, _),
        remote_name(Receiver, _)
    ->  remote_detached(Receiver, List)
    ;   maplist(detached_delivery(Receiver), List, Jobs),
        (   timed_jobs(par_iii, Jobs, TimedJobs, _)
        ->  run_detached(TimedJobs)
        ;   run_detached(Jobs)
        )
    ).

%!  <<(+Receiver, +Messages) is det.
%
%   The same as `Receiver :<< Messages`, with the operator of standard
%   priority 400.

Receiver << Messages :-
    Receiver :<< Messages.

detached_delivery(Receiver, Message,
                  async(Receiver, Message)-(proloop_dispatch:deliver(Receiver, Message))).

:- dynamic async_error_/3.              % Receiver, Message, Problem

:- multifile proloop_workers:detached_problem/2.

proloop_workers:detached_problem(async(Receiver, Message), Problem) :-
    assertz(async_error_(Receiver, Message, Problem)),
    print_message(error, proloop(async_problem(Receiver, Message, Problem))).

%!  async_errors(-Errors) is det.
%
%   Errors lists, oldest first, the PAR_III messages that failed or
%   raised since the last call, as async_error(Receiver, Message,
%   Problem) with Problem `failed` or exception(E); the list is cleared.

async_errors(Errors) :-
    with_mutex(proloop_async_errors,
               findall(async_error(R, M, P), retract(async_error_(R, M, P)), Errors)).

%   checked_send(+Receiver, +Messages, -List): the checks a send makes in
%   the sender, so that a bad send is reported to the one who made it
%   rather than in another thread.

checked_send(Receiver, Messages, List) :-
    not_stopped,
    message_list(Messages, List, sent_to(Receiver)),
    maplist(message_to(Receiver), List),
    (   var(Receiver)
    ->  receiver_error(instantiation_error, Receiver, Messages)
    ;   \+ atom(Receiver)
    ->  receiver_error(type_error(object_name, Receiver), Receiver, Messages)
    ;   name_entry(Receiver, _, _)
    ->  true
    ;   remote_name(Receiver, _)
    ->  true
    ;   receiver_error(existence_error(object, Receiver), Receiver, Messages)
    ).

message_to(Receiver, Message) :-
    must_be_message(Message, sent_to(Receiver)).

% A message or list of messages to Receiver that cannot be sent is the
% sender's error about that receiver.
sent_to(Receiver, Formal, Culprit) :-
    receiver_error(Formal, Receiver, Culprit).

%!  exclusive(+Self, :Goal) is semidet.
%
%   What `exclusive(Goal)` in a method body compiles to: runs Goal once
%   holding the reentrant lock of the object Self, so that the exclusive
%   parts of the methods of one object never run at the same time.

:- meta_predicate exclusive(+, 0).

exclusive(Self, Goal) :-
    with_object_lock(Self, Goal).


                 /*******************************
                 *        EMERGENCY STOP        *
                 *******************************/

:- dynamic stopped_/0.

%!  emergency_stop is det.
%
%   Cancels every method running on the worker pool and in mailboxes
%   (their cleanup handlers run; their senders get the exception
%   `proloop_stopped`), calls every clause of the hook
%   proloop_messages:stop_robots/0, which robot drivers define to halt
%   their hardware, and makes every new message raise `proloop_stopped`
%   until reset_emergency_stop/0.  A method running by SEQ in another
%   thread stops at its next message.

:- multifile stop_robots/0.
:- dynamic stop_robots/0.

emergency_stop :-
    with_mutex(proloop_emergency,
               (   stopped_
               ->  true
               ;   assertz(stopped_),
                   stop_dispatch
               )),
    print_message(warning, proloop(emergency_stop)),
    cancel_all_jobs(proloop_stopped),
    cancel_all_mailboxes(proloop_stopped),
    stop_every_robot.

%   Each driver's clause runs on its own: one that raises must not keep
%   the others from stopping their robots.

stop_every_robot :-
    forall(clause(stop_robots, Body),
           catch(Body, Error, print_message(error, Error))).

%!  reset_emergency_stop is det.
%
%   Ends the emergency stop: messages are delivered again.

reset_emergency_stop :-
    with_mutex(proloop_emergency,
               (   retract(stopped_)
               ->  resume_dispatch
               ;   true
               )).

%!  emergency_stopped is semidet.
%
%   True while an emergency stop is in force.

emergency_stopped :-
    stopped_.

not_stopped :-
    (   stopped_
    ->  throw(proloop_stopped)
    ;   true
    ).

:- multifile prolog:message//1.

prolog:message(proloop(async_problem(Receiver, Message, failed))) -->
    [ 'PAR_III message ~q to ~q failed'-[Message, Receiver] ].
prolog:message(proloop(async_problem(Receiver, Message, exception(E)))) -->
    [ 'PAR_III message ~q to ~q raised: '-[Message, Receiver] ],
    '$messages':translate_message(E).
prolog:message(proloop(emergency_stop)) -->
    [ 'PROLoop emergency stop: running methods cancelled, messages refused until reset_emergency_stop/0' ].
prolog:message(proloop_stopped) -->
    [ 'PROLoop is in emergency stop (see reset_emergency_stop/0)' ].
