/*  PROLoop: concurrent, object-oriented robot programming in Prolog.
*/

:- module(proloop,
          [ (::)/2,                     % +Receiver, +Messages
            a_kind_of/2,                % ?Instance, ?Class
            instance_of/2,              % ?Instance, ?Class
            inst/3,                     % ?Instance, ?Var, ?Value
            instance_port/2,            % ?Instance, ?Port
            name_server/1,              % ?Name
            name_space/1,               % -Names
            op(600, xfy, ::),
            op(600, xfy, :&),
            op(600, xfy, :<<:)
          ]).
:- use_module(proloop/names, [name_server/1, name_space/1]).
:- use_module(proloop/objects).
:- use_module(proloop/messages).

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

The operators :& (PAR_I) and :<<: (PAR_II) are declared so that programs
using them read; `<<` (PAR_III) keeps its standard priority.

@see library(proloop/objects), library(proloop/names),
     library(proloop/messages)
*/
