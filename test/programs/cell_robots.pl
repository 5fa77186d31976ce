/*  Test program: a class hierarchy three levels below object.
*/
:- module(cell_robots, [robot_log/1]).
:- use_module(library(proloop)).

:- dynamic logged/1.

robot_log(Entries) :-
    findall(Entry, logged(Entry), Entries).

log(Entry) :-
    assertz(logged(Entry)).

class(cr_robot, object, [pos_nr1 = 1, gripstat = "0", speed]).

method(reset, [set_val(pos_nr1, 1), set_val(gripstat, "0")]).
method(describe(Text)) :-
    get_val(pos_nr1, Pos),
    format(atom(Text), "robot at ~w", [Pos]).
method(kind(robot)).
method(log(Entry)) :-
    log(Entry).
method(choose(X)) :-
    member(X, [a, b, c]).
method(refuse) :-
    fail.
method(explode) :-
    throw(exploded).
method(me(Me)) :-
    Me = self.
method(count_down(0)) :- !.
method(count_down(N)) :-
    N1 is N - 1,
    set_val(pos_nr1, N1),
    self :: count_down(N1).

class(cr_arm, cr_robot, [pos_nr1 = 10, pos_nr2 = 2]).

method(describe(Text)) :-
    super :: describe(Inner),
    atom_concat('arm: ', Inner, Text).
method(kind(arm)).
method(move_to(Var)) :-
    get_val(Var, Pos),
    set_val(pos_nr1, Pos),
    self :: log(moved(Pos)).
method(vars(Pairs)) :-
    findall(V-X, inst(self, V, X), Pairs0),
    msort(Pairs0, Pairs).
method(both_kinds(Mine, Fathers)) :-
    self :: kind(Mine),
    super :: kind(Fathers).
method(parent_twice(A, B)) :-
    super :: [describe(A), kind(B)].

class(cr_small_arm, cr_arm, [pos_nr2 = 20, tool = gripper]).

method(kind(small_arm)).
method(describe(Text)) :-
    super :: describe(Inner),
    atom_concat('small ', Inner, Text).

:- cr_arm :: create(cr_robot_1, 2).
:- cr_small_arm :: create(cr_small_1, none).
