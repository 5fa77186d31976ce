:- module(proloop_schedule_bounds,
          [ root_bound/2,               % +Context, -Bound
            path_load_bound/2,          % +Context, -Bound
            state_bound/4,              % +Context, +State, +Cutoff, -Bound
            forced_part/6               % +A, +H, +D, +LS, -S, -C
          ]).
:- use_module(library(apply)).
:- use_module(library(lists)).

/** <module> Lower bounds of schedules

The lower bounds of library(proloop/schedule), where they are described:
the root bound of a problem, which schedule_lower_bound/3 returns, and
the node bound of a partial schedule, which prunes the searches.  They
read the ctx(...) and s(...) terms of library(proloop/schedule/model).
*/

%!  state_bound(+Context, +State, +Cutoff, -Bound) is det.
%
%   Bound is a lower bound on the length of every completion of State,
%   the node bound of library(proloop/schedule).  The cheaper parts come
%   first; once the bound reaches Cutoff the
%   state is pruned anyway and the rest is skipped.

state_bound(Context, S, Cutoff, Bound) :-
    S = s(T, Started, Finished, Running, Ready, LastRank, Idle, _, _, _),
    Context = ctx(P, _, _, _, _, After, _, Tails, AfterOrder, Heads, _),
    foldl(running_bound(After), Running, T, B1),
    earliest_starts(Running, T, Idle, Base, Next),
    foldl(ready_bound(LastRank, Base, Next, Heads, Tails), Ready, B1, B2),
    (   B2 >= Cutoff
    ->  Bound = B2
    ;   tail_load(AfterOrder, T, Started, Finished, Running, P, 0, B2, B3),
        (   B3 >= Cutoff
        ->  Bound = B3
        ;   window_bound(Context, S, Base, Next, Cutoff, B4),
            Bound is max(B3, B4)
        )
    ).

%   No unstarted task starts before Base; a ready task of lower rank than
%   the last one started at T was passed over and waits for Next, the
%   next completion; none starts before its head.  An unstarted task
%   that is not ready waits for a running predecessor, whose bound
%   covers its tail.

earliest_starts([], T, _, T, T).
earliest_starts([F-_|_], T, Idle, Base, F) :-
    (   Idle =:= 0
    ->  Base = F
    ;   Base = T
    ).

ready_bound(LastRank, Base, Next, Heads, Tails, R-I, B0, B) :-
    arg(I, Tails, Tail),
    arg(I, Heads, Head),
    (   R < LastRank
    ->  B is max(B0, max(Next, Head) + Tail)
    ;   B is max(B0, max(Base, Head) + Tail)
    ).

running_bound(After, F-I, B0, B) :-
    arg(I, After, Q),
    B is max(B0, F + Q).

tail_load([], _, _, _, _, _, _, B, B).
tail_load([q(Q, I, D, Bit)|Order], T, Started, Finished, Running, P, W0,
          B0, B) :-
    (   Started /\ Bit =:= 0
    ->  W is W0 + D,
        B1 is max(B0, T + Q + (W + P - 1) // P)
    ;   Finished /\ Bit =\= 0
    ->  W = W0,
        B1 = B0
    ;   memberchk(F-I, Running),
        W is W0 + F - T,
        B1 is max(B0, T + Q + (W + P - 1) // P)
    ),
    tail_load(Order, T, Started, Finished, Running, P, W, B1, B).

%   window_bound(+Context, +State, +Base, +Next, +Cutoff, -Bound) gives
%   every unstarted task its window: from its earliest start given the
%   running tasks to its latest start for a schedule shorter than Cutoff.
%
%     - Ignoring the processors, the work available by time X is at most
%       a sum of unit-slope ramps from the earliest starts.  When it
%       falls short of P*(X-T) the shortfall is idle time before X: the
%       remaining work plus that idle time must fit in [T, C], unless
%       C < X.
%     - The work that must be done by X, ramps from the latest starts,
%       must fit in P*(X-T); else no schedule is shorter than Cutoff.

window_bound(Context, S, Base, Next, Cutoff, Bound) :-
    S = s(T, Started, Finished, Running, Ready, LastRank, _, _, _, Work),
    Context = ctx(P, N, Times, _, PredMasks, After, _, Tails, AfterOrder, Heads, Graph),
    arg(4, Graph, Preds),
    functor(Est, est, N),
    forall(( member(R-I, Ready), R < LastRank ), nb_setarg(I, Est, Next)),
    foldl(running_ramp(T), Running, []-0, Early0-RunWork),
    (   Cutoff == inf
    ->  Latest = none
    ;   Latest is Cutoff - 1
    ),
    unstarted_ramps(1, u(N, Base, Started, Finished, Running, Times, Tails,
                         Preds, PredMasks, Est, Latest, Heads),
                    ramps(Early0, Early0, 0), ramps(Early1, Late1, Path)),
    (   Path >= Cutoff
    ->  Bound = Path
    ;   msort(Early1, Early),
        Left is Work + RunWork,
        idle_sweep(Early, T, P, Left, T, 0, 0, 0-0, EarlyIdle-EarlyWork),
        end_ramps(AfterOrder, Started, Ends0),
        foldl(running_end_ramp(T, After), Running, Ends0, Ends1),
        msort(Ends1, Ends),
        idle_sweep(Ends, 0, P, Left, 0, 0, 0, 0-0, EndIdle-EndWork),
        %   when not all work fits into both stretches they cannot overlap
        (   EarlyWork + EndWork < Left
        ->  Idle = EarlyIdle + EndIdle
        ;   Idle = max(EarlyIdle, EndIdle)
        ),
        Bound0 is max(Path, T + (Left + Idle + P - 1) // P),
        (   Latest == none
        ->  Bound = Bound0
        ;   msort(Late1, Late),
            (   overloaded(Late, T, P, T, 0, 0)
            ->  Bound = Cutoff
            ;   Bound = Bound0
            )
        )
    ).

running_ramp(T, F-_, Events0-W0, Events-W) :-
    (   F > T
    ->  Events = [T-1, F-(-1)|Events0],
        W is W0 + F - T
    ;   Events = Events0,
        W = W0
    ).

%   unstarted_ramps(+Task, +Env, +Ramps0, -Ramps) adds the earliest
%   and latest ramps of the unstarted tasks from Task on to Ramps0 =
%   ramps(Early, Late, Path), Path the longest head plus tail among
%   them, recording each earliest start in Est.  The task numbers are a
%   topological order, so the earliest starts of a task's predecessors
%   are known when it comes.  Env is
%
%     u(N, Base, Started, Finished, Running, Times, Tails, Preds,
%       PredMasks, Est, Latest, Heads)

unstarted_ramps(I, Env, Ramps0, Ramps) :-
    arg(1, Env, N),
    (   I > N
    ->  Ramps = Ramps0
    ;   unstarted_ramp(I, Env, Ramps0, Ramps1),
        I1 is I + 1,
        unstarted_ramps(I1, Env, Ramps1, Ramps)
    ).

unstarted_ramp(I, Env, Ramps0, Ramps) :-
    Env = u(_, Base, Started, Finished, _, Times, Tails, Preds, PredMasks, Est,
            Latest, Heads),
    (   Started /\ (1 << I) =:= 0
    ->  arg(I, Est, Skipped),
        arg(I, Heads, Head),
        (   var(Skipped)
        ->  S0 is max(Base, Head)
        ;   S0 is max(Skipped, Head)
        ),
        arg(I, PredMasks, Mask),
        (   Mask /\ Finished =:= Mask
        ->  S = S0
        ;   arg(I, Preds, Ps),
            foldl(pred_finish(Env), Ps, S0, S)
        ),
        nb_setarg(I, Est, S),
        arg(I, Times, D),
        arg(I, Tails, Tail),
        Ramps0 = ramps(Early0, Late0, Path0),
        Path is max(Path0, S + Tail),
        (   D > 0
        ->  F is S + D,
            Early = [S-1, F-(-1)|Early0],
            (   Latest == none
            ->  Late = Late0
            ;   LS is Latest - Tail,
                LF is LS + D,
                Late = [LS-1, LF-(-1)|Late0]
            )
        ;   Early = Early0,
            Late = Late0
        ),
        Ramps = ramps(Early, Late, Path)
    ;   Ramps = Ramps0
    ).

pred_finish(Env, Pred, S0, S) :-
    Env = u(_, _, Started, Finished, Running, Times, _, _, _, Est, _, _),
    Bit is 1 << Pred,
    (   Started /\ Bit =:= 0
    ->  arg(Pred, Est, E),
        arg(Pred, Times, D),
        S is max(S0, E + D)
    ;   Finished /\ Bit =\= 0
    ->  S = S0
    ;   memberchk(F-Pred, Running)
    ->  S is max(S0, F)
    ;   S = S0
    ).

%   Seen from the end of the schedule, a task with a chain of Q after it
%   can work no later than Q before the end: the work possible in the
%   last Y time units is a sum of ramps from the Q's.

end_ramps([], _, []).
end_ramps([q(Q, _, D, Bit)|Order], Started, Ramps) :-
    (   Started /\ Bit =:= 0, D > 0
    ->  E is Q + D,
        Ramps = [Q-1, E-(-1)|Ramps1]
    ;   Ramps = Ramps1
    ),
    end_ramps(Order, Started, Ramps1).

running_end_ramp(T, After, F-I, Ramps, [Q-1, E-(-1)|Ramps]) :-
    F > T,
    !,
    arg(I, After, Q),
    E is Q + F - T.
running_end_ramp(_, _, _, Ramps, Ramps).

%   idle_sweep(+Ramps, +Origin, +P, +Left, ...) walks a sum of ramps
%   measured from Origin and finds the largest shortfall P*X - Work(X)
%   at an X where Work(X) < Left: there the remaining work cannot be
%   done within X, so the schedule is longer and the shortfall is idle
%   time inside it.  It yields Idle-Work at that X.

idle_sweep([], _, _, _, _, _, _, Max, Max).
idle_sweep([X-Delta|Events], Origin, P, Left, X0, Work0, Slope0, Max0, Max) :-
    Work is Work0 + Slope0 * (X - X0),
    (   Work >= Left
    ->  Max = Max0
    ;   Idle is P * (X - Origin) - Work,
        Max0 = Idle0-_,
        (   Idle > Idle0
        ->  Max1 = Idle-Work
        ;   Max1 = Max0
        ),
        Slope is Slope0 + Delta,
        idle_sweep(Events, Origin, P, Left, X, Work, Slope, Max1, Max)
    ).

overloaded([X-Delta|Events], T, P, X0, Forced0, Slope0) :-
    Forced is Forced0 + Slope0 * (X - X0),
    (   Forced > P * (X - T)
    ->  true
    ;   Slope is Slope0 + Delta,
        overloaded(Events, T, P, X, Forced, Slope)
    ).


%!  root_bound(+Context, -Bound) is det.
%
%   Bound is the root bound of library(proloop/schedule), what
%   schedule_lower_bound/3 gives: the critical path, the head-load and
%   tail-load bounds and the Fernandez–Bussell bound.

root_bound(Context, Bound) :-
    arg(1, Context, P),
    path_load_tasks(Context, Tasks, Bound0),
    include(positive_time, Tasks, Working),
    fernandez_bussell(Working, P, Bound0, Bound).

%!  path_load_bound(+Context, -Bound) is det.
%
%   Bound is the part of root_bound/2 before Fernandez–Bussell: the
%   critical path and the head-load and tail-load bounds, the most that
%   a sort of the tasks gives.

path_load_bound(Context, Bound) :-
    path_load_tasks(Context, _, Bound).

path_load_tasks(Context, Tasks, Bound) :-
    Context = ctx(P, N, Times, _, _, After, _, Tails, _, Heads, _),
    findall(t(H, D, Q),
            ( between(1, N, I),
              arg(I, Heads, H), arg(I, Times, D), arg(I, After, Q) ),
            Tasks),
    critical_path(N, Heads, Tails, CP),
    load_bound(Tasks, P, head, HeadLoad),
    load_bound(Tasks, P, after, TailLoad),
    Bound is max(CP, max(HeadLoad, TailLoad)).

critical_path(N, Heads, Tails, CP) :-
    aggregate_max(N, Heads, Tails, 0, CP).

aggregate_max(0, _, _, CP, CP) :-
    !.
aggregate_max(I, Heads, Tails, CP0, CP) :-
    arg(I, Heads, H),
    arg(I, Tails, T),
    CP1 is max(CP0, H + T),
    I1 is I - 1,
    aggregate_max(I1, Heads, Tails, CP1, CP).

%   The tasks that start no earlier than H (resp. need at least Q after
%   them) must all run after H (before the end minus Q): H + ⌈W/P⌉.
%   Threshold 0 gives the plain ⌈work/P⌉.

load_bound(Tasks, P, Side, Bound) :-
    findall(K-D,
            ( member(t(H, D, Q), Tasks),
              ( Side == head -> K = H ; K = Q ) ),
            Pairs),
    sort(1, @>=, Pairs, Sorted),
    foldl(load_step(P), Sorted, 0-0, _-Bound).

load_step(P, K-D, W0-B0, W-B) :-
    W is W0 + D,
    B is max(B0, K + (W + P - 1) // P).

positive_time(t(_, D, _)) :-
    D > 0.

%   Fernandez–Bussell with deadline L: each task lies somewhere between
%   its earliest window [H, H+D] and its latest [L-Q-D, L-Q].  The work
%   that falls inside [A, B] in both is forced there; if it exceeds
%   P*(B-A), every schedule is longer than L by at least the excess over
%   P.  For a fixed A the forced work is a sum of unit-slope ramps in B,
%   so one sweep over the ramp ends finds the worst B.

fernandez_bussell(Tasks, P, L0, L) :-
    findall(A, ( member(t(H, D, Q), Tasks),
                 ( A = H ; A is L0 - Q - D ) ), As0),
    sort(As0, As),
    foldl(worst_excess(Tasks, P, L0), As, 0, Excess),
    (   Excess > 0
    ->  L1 is L0 + (Excess + P - 1) // P,
        fernandez_bussell(Tasks, P, L1, L)
    ;   L = L0
    ).

worst_excess(Tasks, P, L, A, E0, E) :-
    foldl(forced_ramp(L, A), Tasks, [], Events0),
    msort(Events0, Events),
    sweep(Events, A, P, A, 0, 0, E0, E).

forced_ramp(L, A, t(H, D, Q), Events0, Events) :-
    LS is L - Q - D,
    forced_part(A, H, D, LS, S, C),
    (   C > 0
    ->  E is S + C,
        Events = [S-1, E-(-1)|Events0]
    ;   Events = Events0
    ).

%!  forced_part(+A, +H, +D, +LS, -S, -C) is det.
%
%   A task of time D that starts between H and LS works min(B - S, C)
%   inside [A, B] for B >= S, wherever it starts; nothing when C =< 0.
%   Energetic reasoning at the root and in deadline propagation rests on
%   it.

forced_part(A, H, D, LS, S, C) :-
    S is max(A, LS),
    C is min(H + D - max(A, H), LS + D - S).

sweep([], _, _, _, _, _, E, E).
sweep([X-Delta|Events], A, P, X0, Work0, Slope0, E0, E) :-
    Work is Work0 + Slope0 * (X - X0),
    E1 is max(E0, Work - P * (X - A)),
    Slope is Slope0 + Delta,
    sweep(Events, A, P, X, Work, Slope, E1, E).
