:- module(proloop_schedule_list,
          [ list_schedule/3,            % +Context, -Length, -Starts
            best_list_schedule/5        % :Scheduler, +Context, +Bound, +Stop, -Incumbent
          ]).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(model).

/** <module> List scheduling

List schedules over the model of library(proloop/schedule/model): the
schedule by one priority, and the best of the two priorities and of a
few hundred disturbed ones, which is where both searches of
library(proloop/schedule) start.
*/

:- meta_predicate
    best_list_schedule(3, +, +, +, -).

%!  list_schedule(+Context, -Length, -Starts) is det.
%
%   Length and Starts, a list of Task-Start, are those of the list
%   schedule by the ranks of Context.  The first successor is always the
%   highest-priority start when a processor is idle, and waiting
%   otherwise: following it is list scheduling.

list_schedule(Context, Length, Starts) :-
    initial_state(Context, S0),
    greedy(Context, S0, S),
    complete_length(S, Length),
    arg(8, S, Starts).

greedy(Context, S0, S) :-
    (   arg(9, S0, 0)
    ->  S = S0
    ;   once(successor(Context, S0, S1)),
        greedy(Context, S1, S)
    ).

%!  best_list_schedule(:Scheduler, +Context, +Bound, +Stop, -Incumbent) is det.
%
%   Incumbent is incumbent(Length, Starts), the best of the CP/MISF and
%   HLFET list schedules of call(Scheduler, Context, Length, Starts) and
%   of the disturbed ones of perturbed_list_schedules/5.  It is a
%   mutable term: the searches improve it in place.

best_list_schedule(Scheduler, Context, Bound, Stop, Incumbent) :-
    with_priority(Context, hlfet, HlfetContext),
    call(Scheduler, Context, L1, S1),
    call(Scheduler, HlfetContext, L2, S2),
    (   L2 < L1
    ->  Incumbent = incumbent(L2, S2)
    ;   Incumbent = incumbent(L1, S1)
    ),
    perturbed_list_schedules(Scheduler, Context, Bound, Stop, Incumbent).

%   perturbed_list_schedules(:Scheduler, +Context, +Bound, +Stop,
%   !Incumbent) runs call(Scheduler, Context, Length, Starts) with the
%   tails disturbed by noise of up to a few mean task times, keeping the
%   best schedule in Incumbent.  Which near-critical task goes first is
%   what a list schedule most often gets wrong, and a few hundred tries
%   cost less than a small search.  The noise comes from a fixed linear
%   congruential sequence, so results do not depend on the global random
%   state, and is a rational number, so that it stays exact for task
%   times beyond the range of floats.  It stops at the time Stop (`inf`
%   for none), after 500 runs or at the bound.

perturbed_list_schedules(Scheduler, Context, Bound, Stop, Incumbent) :-
    Context = ctx(_, N, Times, _, _, _, _, _, _, _, _),
    Times =.. [_|Ts],
    sum_list(Ts, Work),
    Mean is max(1, Work rdiv max(1, N)),
    perturbed_runs(0, Scheduler, Context, Mean, Bound, Stop, 12345, Incumbent).

perturbed_runs(Run, Scheduler, Context, Mean, Bound, Stop, Seed0, Incumbent) :-
    Incumbent = incumbent(Best, _),
    (   Best =< Bound
    ->  true
    ;   Run >= 500
    ->  true
    ;   Stop \== inf, get_time(Now), Now > Stop
    ->  true
    ;   Noise is Mean * (1 + Run mod 4),
        perturbed_context(Context, Noise, Seed0, Seed, Perturbed),
        call(Scheduler, Perturbed, Length, Starts),
        (   Length < Best
        ->  nb_setarg(1, Incumbent, Length),
            nb_setarg(2, Incumbent, Starts)
        ;   true
        ),
        Run1 is Run + 1,
        perturbed_runs(Run1, Scheduler, Context, Mean, Bound, Stop, Seed, Incumbent)
    ).

perturbed_context(Context0, Noise, Seed0, Seed, Context) :-
    Context0 = ctx(_, N, _, _, _, _, _, _, _, _, Graph),
    arg(7, Graph, Tails),
    findall(I, between(1, N, I), Tasks),
    foldl(noisy_key(Tails, Noise), Tasks, Keyed, Seed0, Seed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Order),
    with_order(Context0, Order, Context).

noisy_key(Tails, Noise, I, Key-I, Seed0, Seed) :-
    Seed is (Seed0 * 1103515245 + 12345) mod 2147483648,
    arg(I, Tails, Tail),
    Key is -(Tail + Noise * Seed rdiv 2147483648).
