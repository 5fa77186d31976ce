/*  PROLoop: concurrent, object-oriented robot programming in Prolog.
*/

:- module(proloop, []).

% The facade exports what a PROLoop program calls and nothing else.  Of
% proloop_objects only the instance queries: its other exports are what
% the class compiler declares classes and methods with.  exclusive/2 is
% what exclusive/1 in a method body compiles to, begin_wait/1 serves
% deadlock detection in the mailboxes and the worker pool, and the rest
% of proloop_names and proloop_workers is the machinery of sending.
:- reexport(proloop/objects, [a_kind_of/2, instance_of/2, inst/3, instance_port/2]).
:- reexport(proloop/messages, except([exclusive/2])).
:- reexport(proloop/critical, except([begin_wait/1])).
:- reexport(proloop/workers, [set_worker_pool/1, worker_pool/1]).
:- reexport(proloop/ports).
:- reexport(proloop/names, [name_server/1, name_space/1]).

/** <module> PROLoop

Load this library in a module to write a PROLoop program there: class/3
and method declarations, static instances created by directives, and
messages sent with `Receiver :: Messages`.

    :- use_module(library(proloop)).

    class(arm, object, [pos_nr1 = 1, pos_nr2 = 2]).

    method(swap) :-
        get_val(pos_nr1, P1), get_val(pos_nr2, P2),
        set_val(pos_nr1, P2), set_val(pos_nr2, P1).

    :- arm :: create(robot_1, none).

    ?- robot_1 :: [swap, get_val(pos_nr1, P)].
    P = 2.

The concurrent operators are `:&` (PAR_I), `:<<:` (PAR_II, with sync/0)
and `:<<` (PAR_III; `<<` is accepted too); critical sections
(library(proloop/critical)) keep robots that share a workspace apart.
Instances that drive devices talk to them through the node's ports
(library(proloop/ports)): `port :: write_robot(Command)` in a method,
or the same send with any of the other three operators.

@see library(proloop/objects), library(proloop/names),
     library(proloop/messages), library(proloop/ports)
*/
