:- module(test_robot_time, []).
:- use_module(library(plunit)).
:- use_module(library(proloop/robot_time)).

:- begin_tests(robot_time).

test(slowest_joint) :-
    motion_time(joints(0, 0, 0, 0, 0), joints(120, 36, 0, 0, 0), T, []),
    abs(T - 1.2) < 1.0e-9.

test(speed_level) :-
    motion_time(joints(0, 0, 0, 0, 0), joints(60, 0, 0, 0, 0), T, [speed(4), overhead(0)]),
    abs(T - 1.0) < 1.0e-9.

test(no_move) :-
    motion_time(joints(1, 2, 3, 4, 5), joints(1, 2, 3, 4, 5), T, []),
    T =:= 0.

test(path) :-
    path_time([joints(0, 0, 0, 0, 0), joints(120, 0, 0, 0, 0), joints(0, 0, 0, 0, 0)],
              T, [overhead(0)]),
    abs(T - 2.0) < 1.0e-9.

test(robot_task) :-
    robot_task(pick, [joints(0, 0, 0, 0, 0), joints(120, 0, 0, 0, 0)], Task,
               [extra(0.55)]),
    Task == task(pick, 18).

test(bad_joints, [error(type_error(joints, pose(1, 2, 3, 4, 5)))]) :-
    motion_time(pose(1, 2, 3, 4, 5), joints(0, 0, 0, 0, 0), _, []).

test(bad_speed, [error(type_error(between(0, 9), 12))]) :-
    motion_time(joints(0, 0, 0, 0, 0), joints(0, 0, 0, 0, 0), _, [speed(12)]).

test(nan_joint, [error(domain_error(finite_float, NaN))]) :-
    NaN is nan,
    motion_time(joints(0, 0, 0, 0, 0), joints(NaN, 0, 0, 0, 0), _, []).

test(infinite_joint, [error(domain_error(finite_float, Inf))]) :-
    Inf is inf,
    robot_task(pick, [joints(0, 0, 0, 0, 0), joints(Inf, 0, 0, 0, 0)], _, []).

%   An infinite unit would make every task take no time.
test(infinite_unit, [error(domain_error(finite_float, Inf))]) :-
    Inf is inf,
    robot_task(pick, [joints(0, 0, 0, 0, 0), joints(120, 0, 0, 0, 0)], _, [unit(Inf)]).

%   A unit so small that a float quotient would overflow.
test(tiny_unit) :-
    robot_task(pick, [joints(0, 0, 0, 0, 0), joints(120, 0, 0, 0, 0)], task(pick, Time),
               [overhead(0), unit(5.0e-324)]),
    Time > 10^323.

:- end_tests(robot_time).
