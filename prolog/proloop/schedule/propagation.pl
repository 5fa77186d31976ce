:- module(proloop_schedule_propagation,
          [ deadline_bound/5,           % +Context, +Bound0, +Length, +Deadline, -Bound
            new_shaving/1,              % -Shaving
            shaved_bound/6              % +Context, +Bound0, +Length, +Stop, !Shaving, -Bound
          ]).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(bounds, [forced_part/6]).

/** <module> Deadline propagation

Raises the root bound of library(proloop/schedule) before a search
starts, by refuting lengths below the best list schedule: for a length
L every task gets a window, narrowed by the precedences and by
energetic reasoning until one is too short or an interval overflows.
The search context is the ctx(...) term of
library(proloop/schedule/model).
*/

%!  deadline_bound(+Context, +Bound0, +Length, +Deadline, -Bound) is det.
%
%   Bound is the root bound Bound0 raised past every length below the
%   incumbent's Length that deadline propagation refutes, within the
%   time Deadline (`inf` for none).  A refutation costs more than a node
%   can afford, but at the root it closes the last units of gap, which
%   the search could refute only by exhausting a tree exponential in the
%   number of tasks.  Refuting L refutes every shorter length too, so
%   the lengths are tried at steps that double from the bound and then
%   bisected: the gap grows with the task times, and trying it unit by
%   unit would take time in proportion to them.  When the time limit
%   passes the bound reached so far stands.

deadline_bound(Context, Bound0, Length, Deadline, Bound) :-
    deadline_gallop(Context, Bound0, 1, Length, Deadline, Bound).

%   Every length below Low is refuted; L is Step - 1 above it.

deadline_gallop(Context, Low, Step, Length, Deadline, Bound) :-
    L is min(Low + Step - 1, Length - 1),
    (   L < Low
    ->  Bound = Low
    ;   deadline_refuted_in_time(Context, L, Deadline)
    ->  Low1 is L + 1,
        Step1 is 2 * Step,
        deadline_gallop(Context, Low1, Step1, Length, Deadline, Bound)
    ;   deadline_bisect(Context, Low, L, Deadline, Bound)
    ).

%   Every length below Low is refuted, High is not.

deadline_bisect(Context, Low, High, Deadline, Bound) :-
    (   Low >= High
    ->  Bound = Low
    ;   Mid is (Low + High) // 2,
        (   deadline_refuted_in_time(Context, Mid, Deadline)
        ->  Low1 is Mid + 1,
            deadline_bisect(Context, Low1, High, Deadline, Bound)
        ;   deadline_bisect(Context, Low, Mid, Deadline, Bound)
        )
    ).

deadline_refuted_in_time(Context, L, Deadline) :-
    before(Deadline),
    deadline_refuted(Context, L, Deadline).

%   deadline_refuted(+Context, +L, +Deadline) is semidet: no schedule
%   ends by L.  Every task must run inside its window [Release, Due],
%   at first from its head to L minus the chain after it.  Propagation
%   alternates between the precedences and energetic reasoning until the
%   windows no longer narrow; it refutes L when a window becomes shorter
%   than its task or an interval must hold more work than the processors
%   can do in it.  It fails, refuting nothing, once Deadline has passed.

deadline_refuted(Context, L, Deadline) :-
    deadline_windows(Context, L, Windows),
    windows_refuted(Windows, Deadline).

deadline_windows(Context, L, w(P, N, Times, Preds, Succs, Release, Due, Working)) :-
    Context = ctx(P, N, Times, Succs, _, After, _, _, _, Heads, Graph),
    arg(4, Graph, Preds),
    duplicate_term(Heads, Release),
    functor(Due, due, N),
    forall(between(1, N, I),
           ( arg(I, After, Q),
             F is L - Q,
             nb_setarg(I, Due, F) )),
    findall(D-I, ( between(1, N, I), arg(I, Times, D), D > 0 ), Working0),
    sort(1, @>=, Working0, Working).

windows_refuted(Windows, Deadline) :-
    precedence_windows(Windows),
    (   empty_window(Windows)
    ->  true
    ;   energetic_pass(Windows, Outcome),
        (   Outcome == overload
        ->  true
        ;   Outcome == narrowed,
            before(Deadline),
            windows_refuted(Windows, Deadline)
        )
    ).

before(inf) :-
    !.
before(Deadline) :-
    get_time(Now),
    Now < Deadline.

%   A task is released when its predecessors can have finished and due
%   when its successors must start.  The task numbers are a topological
%   order, so one sweep each way reaches the fixpoint.

precedence_windows(w(_, N, Times, Preds, Succs, Release, Due, _)) :-
    forall(between(1, N, I),
           ( arg(I, Preds, Ps),
             arg(I, Release, R0),
             foldl(release_after(Release, Times), Ps, R0, R),
             nb_setarg(I, Release, R) )),
    forall(between(1, N, J),
           ( I is N + 1 - J,
             arg(I, Succs, Ss),
             arg(I, Due, F0),
             foldl(due_before(Due, Times), Ss, F0, F),
             nb_setarg(I, Due, F) )).

release_after(Release, Times, Pred, R0, R) :-
    arg(Pred, Release, RP),
    arg(Pred, Times, D),
    R is max(R0, RP + D).

due_before(Due, Times, Succ, F0, F) :-
    arg(Succ, Due, FS),
    arg(Succ, Times, D),
    F is min(F0, FS - D).

empty_window(w(_, N, Times, _, _, Release, Due, _)) :-
    between(1, N, I),
    arg(I, Release, R),
    arg(I, Times, D),
    arg(I, Due, F),
    R + D > F,
    !.

%   energetic_pass(+Windows, -Outcome) checks the intervals [A, B] from
%   the start or latest start of a window to the end or earliest end of
%   one.  For a fixed A the work forced into [A, B] is a sum of ramps in
%   B, so one sweep over the ends finds it for every B.  Outcome is
%   `overload` when an interval must hold more work than P*(B-A), else
%   `narrowed` when a window shrank and `stable` when none did.

energetic_pass(Windows, Outcome) :-
    Windows = w(_, _, _, _, _, Release, Due, Working),
    findall(A-B,
            ( member(D-I, Working),
              arg(I, Release, R),
              arg(I, Due, F),
              ( A = R, B = F ; A is F - D, B is R + D ) ),
            Pairs),
    pairs_keys_values(Pairs, As0, Bs0),
    sort(As0, As),
    sort(Bs0, Bs),
    interval_starts(As, Bs, Windows, stable, Outcome).

%   The starts come in ascending order, so the ends not after one start
%   are not after the next either and are dropped for good.

interval_starts([], _, _, Outcome, Outcome).
interval_starts([A|As], Bs0, Windows, Outcome0, Outcome) :-
    Windows = w(_, _, _, _, _, Release, Due, Working),
    foldl(window_ramp(Release, Due, A), Working, [], Ramps0),
    msort(Ramps0, Ramps),
    ends_after(Bs0, A, Bs),
    interval_ends(Bs, Ramps, A, A, 0, 0, Windows, Outcome0, Outcome1),
    (   Outcome1 == overload
    ->  Outcome = overload
    ;   interval_starts(As, Bs, Windows, Outcome1, Outcome)
    ).

ends_after([B|Bs0], A, Bs) :-
    B =< A,
    !,
    ends_after(Bs0, A, Bs).
ends_after(Bs, _, Bs).

window_ramp(Release, Due, A, D-I, Ramps0, Ramps) :-
    arg(I, Release, R),
    arg(I, Due, F),
    LS is F - D,
    forced_part(A, R, D, LS, S, C),
    (   C > 0
    ->  E is S + C,
        Ramps = [S-1, E-(-1)|Ramps0]
    ;   Ramps = Ramps0
    ).

interval_ends([], _, _, _, _, _, _, Outcome, Outcome).
interval_ends([B|Bs], Ramps0, A, X0, Work0, Slope0, Windows, Outcome0, Outcome) :-
    ramps_until(Ramps0, B, X0, Work0, Slope0, Ramps, X, Work1, Slope),
    Windows = w(P, _, _, _, _, Release, Due, Working),
    Slack is P * (B - A) - (Work1 + Slope * (B - X)),
    (   Slack < 0
    ->  Outcome = overload
    ;   narrow_windows(Working, A, B, Slack, Release, Due, Outcome0, Outcome1),
        interval_ends(Bs, Ramps, A, X, Work1, Slope, Windows, Outcome1, Outcome)
    ).

ramps_until([X-Delta|Ramps0], B, X0, Work0, Slope0, Ramps, X1, Work1, Slope1) :-
    X =< B,
    !,
    Work is Work0 + Slope0 * (X - X0),
    Slope is Slope0 + Delta,
    ramps_until(Ramps0, B, X, Work, Slope, Ramps, X1, Work1, Slope1).
ramps_until(Ramps, _, X, Work, Slope, Ramps, X, Work, Slope).

%   A task can put at most Slack plus its own forced work into [A, B].
%   If it would put more there when started as early as it may, it
%   starts late enough to overlap [A, B] by no more; likewise, if it
%   would put more there when started as late as it may, it ends early
%   enough.  A task no longer than Slack fits wherever it runs, and the
%   tasks come longest first.

narrow_windows([], _, _, _, _, _, Outcome, Outcome).
narrow_windows([D-I|Working], A, B, Slack, Release, Due, Outcome0, Outcome) :-
    (   D =< Slack
    ->  Outcome = Outcome0
    ;   narrow_window(I, D, A, B, Slack, Release, Due, Outcome0, Outcome1),
        narrow_windows(Working, A, B, Slack, Release, Due, Outcome1, Outcome)
    ).

narrow_window(I, D, A, B, Slack, Release, Due, Outcome0, Outcome) :-
    arg(I, Release, R),
    arg(I, Due, F),
    LS is F - D,
    forced_part(A, R, D, LS, S, C),
    Room is Slack + max(0, min(B - S, C)),
    (   min(B, R + D) - max(A, R) > Room,
        B - Room > R
    ->  R1 is B - Room,
        nb_setarg(I, Release, R1),
        Outcome1 = narrowed
    ;   Outcome1 = Outcome0
    ),
    (   min(B, F) - max(A, LS) > Room,
        A + Room < F
    ->  F1 is A + Room,
        nb_setarg(I, Due, F1),
        Outcome = narrowed
    ;   Outcome = Outcome1
    ).


                 /*******************************
                 *            SHAVING           *
                 *******************************/

%!  new_shaving(-Shaving) is det.
%
%   Shaving is the state of shaved_bound/6 between calls, made anew for
%   every problem: it is changed in place.

new_shaving(Shaving) :-
    duplicate_term(shaving(none, none), Shaving).

%!  shaved_bound(+Context, +Bound0, +Length, +Stop, !Shaving, -Bound) is det.
%
%   Bound is Bound0 raised past every length below Length that shaving
%   refutes, one length after the other, until the time Stop (`inf` for
%   none).  Shaving tries each task at the very start and at the very
%   end of its window: when propagation refutes the task starting
%   there, the window loses that end.  A refutation costs a propagation
%   for each task and end, more than deadline_bound/5 can spend on the
%   lengths it gallops over, but it closes the last unit or two of gap
%   that propagation alone leaves open.  When the time runs out the
%   windows narrowed so far stay in Shaving (from new_shaving/1), and
%   the next call for the same length goes on with them.

shaved_bound(Context, Bound0, Length, Stop, Shaving, Bound) :-
    (   Bound0 < Length,
        before(Stop),
        (   Shaving = shaving(Bound0, Windows0),
            Windows0 \== none
        ->  Windows = Windows0
        ;   deadline_windows(Context, Bound0, Windows)
        ),
        (   windows_refuted(Windows, Stop)
        ->  true
        ;   shaving_refutes(Windows, Stop)
        ->  true
        ;   before(Stop)
        ->  fail
        ;   nb_setarg(1, Shaving, Bound0),
            nb_setarg(2, Shaving, Windows),
            fail
        )
    ->  Bound1 is Bound0 + 1,
        shaved_bound(Context, Bound1, Length, Stop, Shaving, Bound)
    ;   Bound = Bound0
    ).

%   shaving_refutes(+Windows, +Stop) is semidet: shaving every window
%   until none narrows refutes the length of Windows.  The longest
%   tasks go first: they narrow their neighbours most.

shaving_refutes(Windows, Stop) :-
    Windows = w(_, _, _, _, _, _, _, Working),
    foldl(shave_task(Windows, Stop), Working, stable, Outcome),
    (   Outcome == refuted
    ->  true
    ;   Outcome == narrowed,
        shaving_refutes(Windows, Stop)
    ).

shave_task(_, _, _, refuted, refuted) :-
    !.
shave_task(Windows, Stop, D-I, Outcome0, Outcome) :-
    (   before(Stop)
    ->  shave_end(start, Windows, Stop, D, I, 0, Outcome0, Outcome1),
        shave_end(finish, Windows, Stop, D, I, 0, Outcome1, Outcome)
    ;   Outcome = Outcome0
    ).

%   shave_end(+End, +Windows, +Stop, +D, +I, +K, +Outcome0, -Outcome)
%   probes task I starting within K of its release (End = start) or
%   finishing within K of its due time (End = finish).  A refuted probe
%   cuts those K+1 units off the window and the next probe takes twice
%   as many, so a long stretch goes in few probes.

shave_end(_, _, _, _, _, _, refuted, refuted) :-
    !.
shave_end(End, Windows, Stop, D, I, K, Outcome0, Outcome) :-
    Windows = w(P, N, Times, Preds, Succs, Release, Due, Working),
    arg(I, Release, R),
    arg(I, Due, F),
    (   R + D + K < F,
        duplicate_term(Release-Due, Release1-Due1),
        (   End == start
        ->  F1 is R + D + K,
            nb_setarg(I, Due1, F1)
        ;   R1 is F - D - K,
            nb_setarg(I, Release1, R1)
        ),
        windows_refuted(w(P, N, Times, Preds, Succs, Release1, Due1, Working), Stop)
    ->  (   End == start
        ->  R2 is R + K + 1,
            nb_setarg(I, Release, R2)
        ;   F2 is F - K - 1,
            nb_setarg(I, Due, F2)
        ),
        (   windows_refuted(Windows, Stop)
        ->  Outcome = refuted
        ;   K1 is 2 * K + 1,
            shave_end(End, Windows, Stop, D, I, K1, narrowed, Outcome)
        )
    ;   Outcome = Outcome0
    ).
