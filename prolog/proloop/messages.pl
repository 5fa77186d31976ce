/*  PROLoop message passing operators.
*/

:- module(proloop_messages,
          [ (::)/2,                     % +Receiver, +Messages
            op(600, xfy, ::),
            op(600, xfy, :&),
            op(600, xfy, :<<:)
          ]).
:- use_module(library(error)).
:- use_module(library(apply)).
:- use_module(dispatch).

/** <module> PROLoop message passing

`Receiver :: Messages` is the SEQ operator: Messages, one message or a
list of messages, run one after another in the caller's thread; the send
fails when a method fails and exceptions reach the caller.

Every operator delivers a single message with deliver/2 (or the goal of
delivery_goal/3 when the message is known at compile time), which only
needs the receiver's name.  The operators differ in which thread runs
that delivery and when the sender waits for it; they do not differ in
how a method is found.

In a module that loads library(proloop), a send whose message (or list
of messages) is written out in the source is compiled to direct calls of
the dispatch predicates; other sends go through the run-time path.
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

Receiver :: Messages :-
    (   var(Messages)
    ->  receiver_error(instantiation_error, Receiver, Messages)
    ;   is_list(Messages)
    ->  send_each(Messages, Receiver)
    ;   Messages = [_|_]
    ->  receiver_error(type_error(list, Messages), Receiver, Messages)
    ;   deliver(Receiver, Messages)
    ).

send_each([], _).
send_each([Message|Messages], Receiver) :-
    deliver(Receiver, Message),
    send_each(Messages, Receiver).

% The message text is known here, so the dispatch predicate is too: the
% send becomes one direct, first-argument indexed call.
compiled_send(Receiver, Messages, Goal) :-
    nonvar(Messages),
    (   is_list(Messages)
    ->  maplist(compiled_message(Receiver), Messages, Goals),
        conjunction(Goals, Goal)
    ;   compiled_message(Receiver, Messages, Goal)
    ).

compiled_message(Receiver, Message, Goal) :-
    callable(Message),
    Message \= [_|_],
    delivery_goal(Receiver, Message, Goal).

conjunction([], true).
conjunction([Goal], Goal) :-
    !.
conjunction([Goal|Goals], (Goal, Conjunction)) :-
    conjunction(Goals, Conjunction).

:- multifile user:goal_expansion/2.
:- dynamic user:goal_expansion/2.

user:goal_expansion(Receiver :: Messages, Goal) :-
    prolog_load_context(module, Module),
    proloop_objects:program_module(Module),
    compiled_send(Receiver, Messages, Goal).
