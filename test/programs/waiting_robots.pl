/*  Test program: methods that wait for each other through a critical
    section, and a method that tells in which order its messages ran.
*/
:- module(waiting_robots, []).
:- use_module(library(proloop)).

:- critical_section(wr_buffer, []).

class(waiting_robot, object, [last = 0]).

% Holds the buffer while its steps, which need the buffer too, run at
% the same time on the worker pool: a deadlock.
method(job) :-
    with_critical_section(wr_buffer, self :& [step, step]).
method(step) :-
    with_critical_section(wr_buffer, true).
% Previous is the number of the message that ran before this one.
method(next(N, Previous)) :-
    get_val(last, Previous),
    set_val(last, N).
method(echo(X, X)).

:- waiting_robot :: create(wr_1, none).
