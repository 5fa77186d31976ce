/*  PROLoop: concurrent, object-oriented robot programming in Prolog.
*/

:- module(proloop,
          [ (::)/2,                     % +Receiver, +Messages
            (:&)/2,                     % +Receiver, +Messages
            par_i/3,                    % +Receiver, +Messages, +Timeout
            (:<<:)/2,                   % +Receiver, +Messages
            (:<<)/2,                    % +Receiver, +Messages
            (<<)/2,                     % +Receiver, +Messages
            sync/0,
            sync/1,                     % +Timeout
            async_errors/1,             % -Errors
            emergency_stop/0,
            reset_emergency_stop/0,
            emergency_stopped/0,
            critical_section/2,         % +Name, +Options
            current_critical_section/2, % ?Name, ?Options
            enter/1,                    % +Name
            enter/2,                    % +Name, +Timeout
            enter/3,                    % +Name, +Timeout, :Options
            leave/1,                    % +Name
            with_critical_section/2,    % +Sections, :Goal
            with_critical_section/3,    % +Sections, :Goal, +Options
            critical_queue/3,           % +Name, -Holder, -Waiting
            set_worker_pool/1,          % +Options
            worker_pool/1,              % -Options
            a_kind_of/2,                % ?Instance, ?Class
            instance_of/2,              % ?Instance, ?Class
            inst/3,                     % ?Instance, ?Var, ?Value
            instance_port/2,            % ?Instance, ?Port
            connect_port/2,             % +Port, +Device
            disconnect_port/1,          % +Port
            port_connection/2,          % ?Port, ?Device
            connect_cell_ports/2,       % +Cell, -Connections
            instance_device/2,          % +Instance, -Device
            name_server/1,              % ?Name
            name_space/1,               % -Names
            op(600, xfy, ::),
            op(600, xfy, :&),
            op(600, xfy, :<<:),
            op(600, xfy, :<<)
          ]).
:- use_module(proloop/names, [name_server/1, name_space/1]).
:- use_module(proloop/objects).
:- use_module(proloop/messages).
:- use_module(proloop/critical).
:- use_module(proloop/workers, [set_worker_pool/1, worker_pool/1]).
:- use_module(proloop/ports).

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
