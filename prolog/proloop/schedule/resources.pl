:- module(proloop_schedule_resources,
          [ resource_masks/3,           % +Graph, +Uses, -Masks
            resource_bound/4,           % +Context, +Masks, +Bound0, -Bound
            resource_list_schedule/4    % +Masks, +Context, -Length, -Starts
          ]).
:- use_module(library(aggregate)).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(ordsets)).
:- use_module(library(proloop/task_graph)).

/** <module> Resources of a schedule

Tasks that share a resource (a critical section, say) never run at the
same time: the option resources/1 of schedule/4.  A task's resources
are a bit set; the searches of library(proloop/schedule) do not model
them, so with resources the scheduler schedules by lists only, and its
lower bound adds the work each resource must do one task after another.
The search context is the ctx(...) term of
library(proloop/schedule/model).
*/

%!  resource_masks(+Graph, +Uses, -Masks) is det.
%
%   Masks is a term with, for every task of the graph(...) term Graph,
%   the bit set of the resources it uses, or `none` when no task uses
%   one.  Uses is the list of Task-Resources of the option resources/1
%   of schedule/4.
%
%   @error type_error(resource_use, Use) for an element that is no
%   Task-Resources pair, existence_error(task, Task) for a task that is
%   not in Graph.

resource_masks(Graph, Uses, Masks) :-
    must_be(list, Uses),
    maplist(must_be_use(Graph), Uses),
    findall(R, ( member(_-Rs, Uses), member(R, Rs) ), Resources0),
    sort(Resources0, Resources),
    (   Resources == []
    ->  Masks = none
    ;   Graph = graph(N, _, _, _, _, _, _, _),
        functor(Masks, masks, N),
        forall(between(1, N, I), nb_setarg(I, Masks, 0)),
        forall(( member(Task-Rs, Uses), graph_task(Graph, I, Task, _) ),
               ( foldl(resource_bit(Resources), Rs, 0, Mask0),
                 arg(I, Masks, Mask1),
                 Mask is Mask0 \/ Mask1,
                 nb_setarg(I, Masks, Mask) ))
    ).

must_be_use(Graph, Use) :-
    (   Use = Task-Resources
    ->  must_be(ground, Task),
        must_be(list(atom), Resources),
        (   graph_task(Graph, _, Task, _)
        ->  true
        ;   existence_error(task, Task)
        )
    ;   type_error(resource_use, Use)
    ).

resource_bit(Resources, R, M0, M) :-
    nth0(B, Resources, R),
    !,
    M is M0 \/ (1 << B).

%!  resource_bound(+Context, +Masks, +Bound0, -Bound) is det.
%
%   Bound is the larger of Bound0 and what every resource needs: it
%   serves its tasks one after another, after the earliest start of any
%   of them and before the shortest chain after any of them.

resource_bound(Context, Masks, Bound0, Bound) :-
    Context = ctx(_, N, Times, _, _, After, _, _, _, Heads, _),
    findall(M, ( between(1, N, I), arg(I, Masks, M), M =\= 0 ), Ms),
    foldl(bit_union, Ms, 0, All),
    Top is msb(All),
    findall(B,
            ( between(0, Top, Bit),
              All /\ (1 << Bit) =\= 0,
              findall(t(H, D, Q),
                      ( between(1, N, I), arg(I, Masks, M), M /\ (1 << Bit) =\= 0,
                        arg(I, Heads, H), arg(I, Times, D), arg(I, After, Q) ),
                      Users),
              aggregate_all(min(H), member(t(H, _, _), Users), Head),
              aggregate_all(sum(D), member(t(_, D, _), Users), Work),
              aggregate_all(min(Q), member(t(_, _, Q), Users), Tail),
              B is Head + Work + Tail ),
            Bs),
    max_list([Bound0|Bs], Bound).

bit_union(M, U0, U) :-
    U is U0 \/ M.

%!  resource_list_schedule(+Masks, +Context, -Length, -Starts) is det.
%
%   Length and Starts, a list of Task-Start, are those of the list
%   schedule in time order that respects the resources of Masks.  At
%   each completion time the ready tasks are taken in rank order, and
%   each starts if a processor is idle and none of its resources is
%   busy.

resource_list_schedule(Masks, Context, Length, Starts) :-
    Context = ctx(P, N, _, _, PredMasks, _, Ranks, _, _, _, _),
    findall(R-I, ( between(1, N, I), arg(I, PredMasks, 0), arg(I, Ranks, R) ), Ready0),
    sort(Ready0, Ready),
    resource_steps(r(0, Ready, [], 0, 0, P, []), Masks, Context, Length, Starts).

%   r(T, Ready, Running, Finished, Busy, Idle, Starts)
resource_steps(r(T, Ready0, Running0, Finished, Busy0, Idle0, Starts0),
               Masks, Context, Length, Starts) :-
    start_ready(Ready0, Masks, Context, T, Busy0-Idle0-Running0-Starts0,
                Ready1, Busy1-Idle1-Running1-Starts1),
    (   Running1 == []
    ->  Length = T,
        Starts = Starts1
    ;   Running1 = [F-_|_],
        complete_at(F, Running1, Running2, Done),
        foldl(finish_task(Masks), Done, Finished-Busy1-Idle1, Finished2-Busy2-Idle2),
        newly_ready(Done, Context, Finished2, Ready1, Ready2),
        resource_steps(r(F, Ready2, Running2, Finished2, Busy2, Idle2, Starts1),
                       Masks, Context, Length, Starts)
    ).

start_ready([], _, _, _, State, [], State).
start_ready([R-I|Ready0], Masks, Context, T, Busy0-Idle0-Running0-Starts0, Ready, State) :-
    arg(I, Masks, M),
    (   Idle0 > 0,
        M /\ Busy0 =:= 0
    ->  Context = ctx(_, _, Times, _, _, _, _, _, _, _, _),
        arg(I, Times, D),
        F is T + D,
        Busy1 is Busy0 \/ M,
        Idle1 is Idle0 - 1,
        ord_add_element(Running0, F-I, Running1),
        start_ready(Ready0, Masks, Context, T,
                    Busy1-Idle1-Running1-[I-T|Starts0], Ready, State)
    ;   Ready = [R-I|Ready1],
        start_ready(Ready0, Masks, Context, T, Busy0-Idle0-Running0-Starts0, Ready1, State)
    ).

complete_at(F, [F1-I|Running0], Running, [I|Done]) :-
    F1 =:= F,
    !,
    complete_at(F, Running0, Running, Done).
complete_at(_, Running, Running, []).

finish_task(Masks, I, Finished0-Busy0-Idle0, Finished-Busy-Idle) :-
    arg(I, Masks, M),
    Finished is Finished0 \/ (1 << I),
    Busy is Busy0 /\ \ M,
    Idle is Idle0 + 1.

newly_ready(Done, Context, Finished, Ready0, Ready) :-
    Context = ctx(_, _, _, Succs, PredMasks, _, Ranks, _, _, _, _),
    findall(R-J,
            ( member(I, Done), arg(I, Succs, Js), member(J, Js),
              arg(J, PredMasks, PM), PM /\ \ Finished =:= 0,
              arg(J, Ranks, R) ),
            New0),
    sort(New0, New),
    ord_union(Ready0, New, Ready).
