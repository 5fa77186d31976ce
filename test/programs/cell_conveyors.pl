/*  Test program: a second module with classes of its own, one of them
    inheriting from a class of cell_robots.
*/
:- module(cell_conveyors, []).
:- use_module(library(proloop)).
:- use_module(cell_robots).

class(cc_conveyor, object, [speed = 0, items = []]).

method(start(Speed)) :-
    set_val(speed, Speed).
method(put(Item)) :-
    get_val(items, Items),
    set_val(items, [Item|Items]).
method(where(Module)) :-
    context(Module).

context(cell_conveyors).

class(cc_mobile_arm, cr_arm, [base = 0]).

method(kind(mobile_arm)).
method(where(Module)) :-
    context(Module).

:- cc_conveyor :: create(cc_belt_1, 3).
