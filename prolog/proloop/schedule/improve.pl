:- module(proloop_schedule_improve,
          [ new_walk/3,                 % +Start, +Seed, -Walk
            improve_incumbent/5         % +Context, +Bound, +Stop, !Walk, !Incumbent
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(ordsets)).
:- use_module(library(pairs)).

/** <module> Local search for a shorter schedule

Improves the incumbent of library(proloop/schedule) in the rounds of
its searches.  A schedule is built from an activity list, a precedence order
of all tasks, by the serial schedule generation scheme: each task in
turn starts as early as its predecessors and the processors allow,
into a gap between tasks already placed if one is long enough.  The
processors are one cumulative profile of capacity P, which is exact for
identical processors (assign_processors/4 hands the tasks out).

Justification shortens a schedule without changing which task goes
first: the tasks are placed again from the end, latest finish first,
each as late as its successors allow, then again from the start in the
order of those late starts, until the length no longer drops.  The
local search moves one task to another place in the activity list
between its last predecessor and its first successor, builds and
justifies the schedule and keeps it when it is no longer and no worse
by two finer measures: the work in the last eighth of the schedule
(less of it leaves room for the next move to shorten it) and the sum
of the finish times.  Now and then it keeps a schedule of equal length
that is worse by those measures, to leave a plateau, and a walk that
has not shortened its schedule for ten moves per task starts again
from the schedule of an activity list by randomly disturbed
priorities.  The moves come
from a fixed linear congruential sequence, so that a run does not
depend on the global random state.
*/

%!  new_walk(+Start, +Seed, -Walk) is det.
%
%   Walk is a new walk of the local search for improve_incumbent/5,
%   starting from the incumbent (Start = `incumbent`) or from the
%   schedule of an activity list by randomly disturbed priorities (Start
%   = `random`), its moves from Seed, a non-negative integer.  Other seeds explore other
%   moves.  It is a mutable term, so it is made anew: nb_setarg/3 on a
%   ground term written in a clause would change the clause.

new_walk(Start, Seed, Walk) :-
    must_be(oneof([incumbent, random]), Start),
    duplicate_term(walk(Seed, Start, none), Walk).

%!  improve_incumbent(+Context, +Bound, +Stop, !Walk, !Incumbent) is det.
%
%   Runs the local search on the ctx(...) term Context of
%   library(proloop/schedule/model), replacing Incumbent =
%   incumbent(Length, Starts) (Starts a list of Task-Start) in place
%   (nb_setarg/3) whenever a shorter schedule is found.  It stops at the
%   time Stop (`inf` for none, when it stops after a number of moves
%   that grows with the tasks) or when the length reaches Bound.  Walk,
%   made by new_walk/3, keeps where a run got to, and the next run with
%   it goes on from there, whatever the other walks found meanwhile:
%   walks that all went on from the best schedule would search one
%   neighbourhood.

improve_incumbent(Context, Bound, Stop, Walk, Incumbent) :-
    Context = ctx(P, N, Times, _, _, _, _, Tails, _, _, Graph),
    arg(4, Graph, Preds0),
    reduced_arcs(N, Preds0, Preds, Succs),
    Times =.. [_|Ts],
    sum_list(Ts, Work),
    (   Work =< 50000
    ->  Profile = slots(Work)
    ;   Profile = steps
    ),
    Env = env(P, N, Times, Preds, Succs, Profile, Tails),
    Walk = walk(Seed, Term0, Key0),
    Incumbent = incumbent(Best, Starts0),
    (   compound(Term0)
    ->  Term = Term0,
        Key = Key0,
        Seed1 = Seed
    ;   Term0 == incumbent
    ->  starts_term(N, Starts0, Term1),
        justify(Env, Term1, Best, Term, Length),
        record_if_shorter(Incumbent, N, Term, Length),
        schedule_key(Env, Term, Length, Key),
        Seed1 = Seed
    ;   random_start(Env, Seed, Seed1, Term1, Length1),
        justify(Env, Term1, Length1, Term, Length),
        record_if_shorter(Incumbent, N, Term, Length),
        schedule_key(Env, Term, Length, Key)
    ),
    (   Stop == inf
    ->  Moves is 200 * N
    ;   Moves = inf
    ),
    local_search(0, Moves, Env, Bound, Stop, Term, Key, Seed1, Incumbent,
                 Term2, Key2, Seed2),
    nb_setarg(1, Walk, Seed2),
    nb_setarg(2, Walk, Term2),
    nb_setarg(3, Walk, Key2).

%   reduced_arcs(+N, +Preds0, -Preds, -Succs): the transitive reduction
%   of the precedences, which every schedule and activity list respects
%   when it respects the precedences.  The random graphs of the Standard
%   Task Graph Set list most of their arcs twice over, and placing a task
%   looks at each of its predecessors.

reduced_arcs(N, Preds0, Preds, Succs) :-
    functor(Ancestors, ancestors, N),
    functor(Preds, preds, N),
    forall(between(1, N, J),
           ( arg(J, Preds0, Ps),
             foldl(ancestor_mask(Ancestors), Ps, 0, Mask),
             nb_setarg(J, Ancestors, Mask) )),
    forall(between(1, N, J),
           ( arg(J, Preds0, Ps),
             exclude(implied_by(Ps, Ancestors), Ps, Direct),
             nb_setarg(J, Preds, Direct) )),
    findall(P-J, ( between(1, N, J), arg(J, Preds, Ps), member(P, Ps) ), Arcs0),
    msort(Arcs0, Arcs),
    group_pairs_by_key(Arcs, Grouped),
    functor(Succs, succs, N),
    forall(between(1, N, I), nb_setarg(I, Succs, [])),
    forall(member(I-Js, Grouped), nb_setarg(I, Succs, Js)).

ancestor_mask(Ancestors, P, M0, M) :-
    arg(P, Ancestors, A),
    M is M0 \/ A \/ (1 << P).

implied_by(Ps, Ancestors, P) :-
    member(Q, Ps),
    Q \== P,
    arg(Q, Ancestors, A),
    A /\ (1 << P) =\= 0,
    !.

starts_term(N, Starts, Term) :-
    functor(Term, starts, N),
    forall(member(I-S, Starts), nb_setarg(I, Term, S)).

record_if_shorter(Incumbent, N, Term, Length) :-
    Incumbent = incumbent(Best, _),
    (   Length < Best
    ->  findall(I-S, ( between(1, N, I), arg(I, Term, S) ), Starts),
        nb_setarg(1, Incumbent, Length),
        nb_setarg(2, Incumbent, Starts)
    ;   true
    ).

%   local_search(+Move, +Moves, +Env, +Bound, +Stop, +Term, +Key, +Seed,
%   !Incumbent, -TermOut, -KeyOut, -SeedOut) moves from the schedule
%   Term of Key until one of the stops of improve_incumbent/5 and yields
%   where it got to.  Since is WalkBest-Stalled: the shortest length of
%   the walk since it last started afresh, and the moves since then that
%   did not shorten it.

local_search(Move, Moves, Env, Bound, Stop, Term, Key, Seed0, Incumbent,
             TermOut, KeyOut, SeedOut) :-
    arg(1, Key, Length),
    local_search(Move, Moves, Env, Bound, Stop, Term, Key, Seed0, Length-0, Incumbent,
                 TermOut, KeyOut, SeedOut).

local_search(Move, Moves, Env, Bound, Stop, Term, Key, Seed0, Since0, Incumbent,
             TermOut, KeyOut, SeedOut) :-
    Incumbent = incumbent(Best, _),
    arg(2, Env, N),
    (   (   Best =< Bound
        ;   Moves \== inf, Move >= Moves
        ;   Move /\ 7 =:= 0, Stop \== inf, get_time(Now), Now > Stop
        )
    ->  TermOut = Term,
        KeyOut = Key,
        SeedOut = Seed0
    ;   Since0 = _-Stalled,
        Stalled >= 10 * N
    ->  random_start(Env, Seed0, Seed1, Term1, L1),
        justify(Env, Term1, L1, Term2, L2),
        record_if_shorter(Incumbent, N, Term2, L2),
        schedule_key(Env, Term2, L2, Key2),
        Move1 is Move + 1,
        local_search(Move1, Moves, Env, Bound, Stop, Term2, Key2, Seed1, L2-0, Incumbent,
                     TermOut, KeyOut, SeedOut)
    ;   activity_list(Env, Term, Order0),
        shifted(Env, Order0, Seed0, Seed1, Order),
        serial_schedule(Env, forward, Order, Term1, L1),
        justify(Env, Term1, L1, Term2, L2),
        schedule_key(Env, Term2, L2, Key2),
        next_random(Seed1, Seed2, R),
        (   (   Key2 @=< Key
            ;   arg(1, Key2, L2), arg(1, Key, L2), R mod 10 =:= 0
            )
        ->  record_if_shorter(Incumbent, N, Term2, L2),
            Term3 = Term2,
            Key3 = Key2
        ;   Term3 = Term,
            Key3 = Key
        ),
        Since0 = WalkBest-Stalled0,
        (   L2 < WalkBest
        ->  Since = L2-0
        ;   Stalled is Stalled0 + 1,
            Since = WalkBest-Stalled
        ),
        Move1 is Move + 1,
        local_search(Move1, Moves, Env, Bound, Stop, Term3, Key3, Seed2, Since, Incumbent,
                     TermOut, KeyOut, SeedOut)
    ).

%   random_start(+Env, +Seed0, -Seed, -Term, -Length): the serial schedule of a
%   random topological order that prefers the tasks with the longest
%   tails, disturbed by noise of up to a few mean task times.

random_start(Env, Seed0, Seed, Term, Length) :-
    Env = env(_, N, Times, Preds, Succs, _, Tails),
    Times =.. [_|Ts],
    sum_list(Ts, Work),
    Noise is 4 * max(1, Work // max(1, N)),
    findall(I, between(1, N, I), Tasks),
    foldl(noisy_tail(Tails, Noise), Tasks, Keys, Seed0, Seed),
    KeyTerm =.. [keys|Keys],
    functor(Waiting, waiting, N),
    forall(( between(1, N, I), arg(I, Preds, Ps), length(Ps, K) ), nb_setarg(I, Waiting, K)),
    findall(K-I, ( between(1, N, I), arg(I, Preds, []), arg(I, KeyTerm, K) ), Ready0),
    msort(Ready0, Ready),
    random_order(Ready, Succs, KeyTerm, Waiting, Order),
    serial_schedule(Env, forward, Order, Term, Length).

noisy_tail(Tails, Noise, I, Key, Seed0, Seed) :-
    next_random(Seed0, Seed, R),
    arg(I, Tails, Tail),
    Key is -(Tail + R mod (Noise + 1)).

random_order([], _, _, _, []).
random_order([_-I|Ready0], Succs, Keys, Waiting, [I|Order]) :-
    arg(I, Succs, Ss),
    foldl(release_successor(Keys, Waiting), Ss, Ready0, Ready),
    random_order(Ready, Succs, Keys, Waiting, Order).

release_successor(Keys, Waiting, S, Ready0, Ready) :-
    arg(S, Waiting, K0),
    K is K0 - 1,
    nb_setarg(S, Waiting, K),
    (   K =:= 0
    ->  arg(S, Keys, Key),
        ord_add_element(Ready0, Key-S, Ready)
    ;   Ready = Ready0
    ).

%   next_random(+Seed0, -Seed, -Random): the low bits of a linear
%   congruential sequence repeat after a few steps, so Random is the
%   high ones.

next_random(Seed0, Seed, Random) :-
    Seed is (Seed0 * 1103515245 + 12345) mod 2147483648,
    Random is Seed >> 12.

%   schedule_key(+Env, +Term, +Length, -Key): k(Length, Late, Sum),
%   compared in standard order.

schedule_key(Env, Term, Length, k(Length, Late, Sum)) :-
    Env = env(_, N, Times, _, _, _, _),
    Cut is Length - Length // 8,
    schedule_measures(N, Term, Times, Cut, 0, Late, 0, Sum).

schedule_measures(0, _, _, _, Late, Late, Sum, Sum) :-
    !.
schedule_measures(I, Term, Times, Cut, Late0, Late, Sum0, Sum) :-
    arg(I, Term, S),
    arg(I, Times, D),
    F is S + D,
    Late1 is Late0 + max(0, F - max(Cut, S)),
    Sum1 is Sum0 + F,
    I1 is I - 1,
    schedule_measures(I1, Term, Times, Cut, Late1, Late, Sum1, Sum).

%   activity_list(+Env, +Term, -Order): the tasks by start, ties by task
%   number, a topological order, so that a task of no time comes after
%   a predecessor that starts with it.

activity_list(Env, Term, Order) :-
    arg(2, Env, N),
    findall(S-I, ( between(1, N, I), arg(I, Term, S) ), Keyed0),
    msort(Keyed0, Keyed),
    pairs_values(Keyed, Order).

%   shifted(+Env, +Order0, +Seed0, -Seed, -Order) moves a random task to
%   a random place between its last predecessor and its first
%   successor in Order0.

shifted(Env, Order0, Seed0, Seed, Order) :-
    Env = env(_, N, _, Preds, Succs, _, _),
    functor(Position, position, N),
    foldl(set_position(Position), Order0, 0, _),
    next_random(Seed0, Seed1, R1),
    next_random(Seed1, Seed, R2),
    I is 1 + R1 mod N,
    arg(I, Position, At),
    arg(I, Preds, Ps),
    foldl(latest_position(Position), Ps, -1, Lo0),
    arg(I, Succs, Ss),
    foldl(earliest_position(Position), Ss, N, Hi0),
    Lo is Lo0 + 1,
    Hi is Hi0 - 1,
    To is Lo + R2 mod (Hi - Lo + 1),
    nth0(At, Order0, I, Rest),
    nth0(To, Order, I, Rest).

set_position(Position, I, K, K1) :-
    nb_setarg(I, Position, K),
    K1 is K + 1.

latest_position(Position, I, K0, K) :-
    arg(I, Position, KI),
    K is max(K0, KI).

earliest_position(Position, I, K0, K) :-
    arg(I, Position, KI),
    K is min(K0, KI).

%   justify(+Env, +Term0, +Length0, -Term, -Length) justifies the
%   schedule of length Length0 whose starts Term0 holds.  Latest finish
%   first, ties by the higher task number, is a topological order of the
%   reversed graph, and earliest start first, ties by the lower number,
%   one of the graph.

justify(Env, Term0, Length0, Term, Length) :-
    Env = env(_, N, Times, _, _, _, _),
    findall(k(NegF, NegI)-I,
            ( between(1, N, I), arg(I, Term0, S), arg(I, Times, D),
              NegF is -(S + D), NegI is -I ),
            Keyed0),
    msort(Keyed0, Keyed),
    pairs_values(Keyed, Backward),
    serial_schedule(Env, backward, Backward, Late, LateLength),
    findall(S-I,
            ( between(1, N, I), arg(I, Late, R), arg(I, Times, D),
              S is LateLength - R - D ),
            Keyed1),
    msort(Keyed1, Keyed2),
    pairs_values(Keyed2, Forward),
    serial_schedule(Env, forward, Forward, Term1, Length1),
    (   Length1 < Length0
    ->  justify(Env, Term1, Length1, Term, Length)
    ;   Length1 =:= Length0
    ->  Term = Term1,
        Length = Length1
    ;   Term = Term0,
        Length = Length0
    ).

%   serial_schedule(+Env, +Direction, +Order, -Term, -Length) places the
%   tasks of Order one by one, each at the earliest time its
%   predecessors (`forward`) or successors (`backward`, on the reversed
%   time axis) and the profile allow.  No serial schedule is longer
%   than the total work W, so when W is small the profile is a term of
%   W slots, the number of tasks running in each time unit (an unbound
%   slot holds none); otherwise it is a list of Time-Usage steps, Usage
%   tasks running from Time to the next step, the last step of usage 0
%   running for ever.

serial_schedule(Env, Direction, Order, Term, Length) :-
    Env = env(P, N, Times, Preds, Succs, Kind, _),
    (   Direction == forward
    ->  Before = Preds
    ;   Before = Succs
    ),
    functor(Term, starts, N),
    (   Kind = slots(Work)
    ->  functor(Profile0, slots, Work)
    ;   Profile0 = [0-0]
    ),
    foldl(place_task(P, Times, Before, Term), Order, Profile0-0, _-Length).

place_task(P, Times, Before, Term, I, Profile0-Length0, Profile-Length) :-
    arg(I, Before, Bs),
    foldl(finished(Term, Times), Bs, 0, Est),
    arg(I, Times, D),
    (   D =:= 0
    ->  S = Est,
        Profile = Profile0
    ;   Profile0 = [_|_]
    ->  from_step(Profile0, Est, Steps),
        fit(Steps, Est, D, P, S),
        E is S + D,
        add_usage(Profile0, S, E, Profile)
    ;   fit_slots(Profile0, Est, D, P, S),
        occupy_slots(S, D, Profile0),
        Profile = Profile0
    ),
    arg(I, Term, S),
    Length is max(Length0, S + D).

finished(Term, Times, I, T0, T) :-
    arg(I, Term, S),
    arg(I, Times, D),
    T is max(T0, S + D).

%   fit_slots(+Slots, +C, +D, +P, -S): S is the earliest start from C on
%   with fewer than P tasks in each of the slots C+1..C+D (slot K is the
%   time unit from K-1 to K).  A full slot K moves the candidate to K.

fit_slots(Slots, C, D, P, S) :-
    Last is C + D,
    (   full_slot(Last, C, Slots, P, K)
    ->  fit_slots(Slots, K, D, P, S)
    ;   S = C
    ).

full_slot(K, C, Slots, P, Full) :-
    K > C,
    arg(K, Slots, U),
    (   nonvar(U),
        U >= P
    ->  Full = K
    ;   K1 is K - 1,
        full_slot(K1, C, Slots, P, Full)
    ).

occupy_slots(S, D, Slots) :-
    (   D =:= 0
    ->  true
    ;   K is S + 1,
        arg(K, Slots, U0),
        (   var(U0)
        ->  U = 1
        ;   U is U0 + 1
        ),
        nb_setarg(K, Slots, U),
        D1 is D - 1,
        occupy_slots(K, D1, Slots)
    ).

%   from_step(+Steps, +T, -Rest): Rest starts with the step that holds T.

from_step([Step|Steps], T, Rest) :-
    (   Steps = [T1-_|_],
        T1 =< T
    ->  from_step(Steps, T, Rest)
    ;   Rest = [Step|Steps]
    ).

%   fit(+Steps, +C, +D, +P, -S): S is the earliest start from C on with
%   fewer than P tasks running throughout [S, S+D).  The first step
%   holds C; a full step moves the candidate to the next step.

fit([_-U|Steps], C, D, P, S) :-
    (   U >= P
    ->  Steps = [T1-_|_],
        fit(Steps, T1, D, P, S)
    ;   E is C + D,
        (   full_step_before(Steps, E, P, Full)
        ->  Full = [_|[T2-U2|Rest]],
            fit([T2-U2|Rest], T2, D, P, S)
        ;   S = C
        )
    ).

full_step_before([T-U|Steps], E, P, Full) :-
    T < E,
    (   U >= P
    ->  Full = [T-U|Steps]
    ;   full_step_before(Steps, E, P, Full)
    ).

%   add_usage(+Steps0, +S, +E, -Steps) counts one more task running in
%   [S, E).

add_usage([T-U|Steps0], S, E, Steps) :-
    (   Steps0 = [T1-_|_],
        T1 =< S
    ->  Steps = [T-U|Steps1],
        add_usage(Steps0, S, E, Steps1)
    ;   T =:= S
    ->  add_running([T-U|Steps0], E, Steps)
    ;   Steps = [T-U|Steps1],
        add_running([S-U|Steps0], E, Steps1)
    ).

add_running([T-U|Steps0], E, [T-U1|Steps]) :-
    U1 is U + 1,
    (   Steps0 = [T1-_|_],
        T1 < E
    ->  add_running(Steps0, E, Steps)
    ;   Steps0 = [T1-_|_],
        T1 =:= E
    ->  Steps = Steps0
    ;   Steps = [E-U|Steps0]
    ).
