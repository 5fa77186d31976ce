:- module(proloop_schedule,
          [ schedule/4,                 % +Problem, +Processors, -Schedule, +Options
            schedule_lower_bound/3,     % +Problem, +Processors, -Bound
            read_stg/2,                 % +File, -Problem
            read_schedule_in/3,         % +File, -Problem, -Processors
            read_schedule_in/4,         % +File, -Problem, -Processors, -Info
            max_processors/1,           % -Max
            motion_time/4,              % +From, +To, -Seconds, +Options
            path_time/3,                % +Joints, -Seconds, +Options
            robot_task/4                % +Name, +Joints, -Task, +Options
          ]).
:- use_module(library(aggregate)).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(heaps)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(library(ordsets)).
:- use_module(library(pairs)).
:- use_module(library(proloop/task_graph)).
:- use_module(library(proloop/robot_time)).
:- reexport(library(proloop/bestfirst), [bestfirst/0]).

/** <module> Scheduling robot tasks on identical processors

Schedules a problem(Tasks, Precedences) (see library(proloop/task_graph))
on P identical processors, minimising the schedule length (P|prec|Cmax).
Three algorithms share one model of partial schedules:

  - `list(Priority)`: list scheduling.  Whenever a processor is idle the
    ready task of highest priority starts on it.  Priority `hlfet` orders
    by the tail (longest path to the end, the task included); `cp_misf`
    breaks ties by the number of immediate successors.
  - `best_first`: the book's heuristic state-space search.  A state is a
    partial schedule at a decision time T; its successors start one more
    ready task at T or let time pass to the next completion.  The open
    states are expanded best first by f = max(g, h), where g is the
    finish time of the started tasks and h comes from the critical path
    and the remaining work (the node bound below); among equal f the
    deepest state goes first, which makes the search dive to a complete
    schedule as soon as one of the root bound's length exists.
  - `exact`: depth-first branch and bound over the same states (DF/IHS),
    the CP/MISF order choosing the branch tried first, with duplicate
    states detected in a trie.

Both searches start from the best of the two list schedules and a few
hundred list schedules with randomly disturbed priorities, and stop as
soon as the incumbent meets the lower bound, so easy instances cost no
search.  The successors of a state are pruned by the node bound against
the incumbent, by a dominance rule (never let a processor idle while a
ready task would fit into the gap before the next completion) and by a
trie of the states already visited.  When a search exhausts its space
the incumbent is proven optimal; when the time limit strikes it returns
the incumbent with status `feasible`.

The node bound of a state at time T is the maximum of

  - the finish time plus the chain after it of every running task, and
    the earliest start plus tail of every ready task;
  - for every threshold Q the tail-load bound T + Q + ⌈W(Q)/P⌉, where
    W(Q) is the remaining work of the tasks with a chain of at least Q
    after them;
  - T + ⌈(W + I)/P⌉, where W is the remaining work and I the idle time
    that the earliest starts force at the beginning and the chains after
    the tasks force at the end of the schedule;

and a state is dropped when the work that must be done by some time to
meet the incumbent exceeds the processors' capacity.  The root bound
(schedule_lower_bound/3) adds the head-load bounds and the
Fernandez–Bussell bound, iterated to a fixpoint.

When the list schedules leave a gap, deadline propagation raises the
root bound before either search starts: for a length L every task gets
the window from its head to L minus the chain after it, and the windows
narrow by the precedences and by energetic reasoning (a task cannot put
more work into an interval than the other tasks leave room for) until
one is too short or an interval overflows, which refutes L.
The last unit of gap is what a search is worst at: refuting it means
exhausting the tree, while propagation refutes it in a fraction of a
second (robot.stg on 4 processors).

This module also exports bestfirst/0 of library(proloop/bestfirst), the
one-goal entry of the book's scheduling program, which schedules a
`schedule.in` file with `best_first`.
*/

%!  read_stg(+File, -Problem) is det.
%!  read_schedule_in(+File, -Problem, -Processors) is det.
%!  read_schedule_in(+File, -Problem, -Processors, -Info) is det.
%!  max_processors(-Max) is det.
%
%   The readers of the Standard Task Graph Set format and of the book's
%   `schedule.in`, and the largest processor count; exported here from
%   library(proloop/task_graph), where they are documented.

%!  motion_time(+From, +To, -Seconds, +Options) is det.
%!  path_time(+Joints, -Seconds, +Options) is det.
%!  robot_task(+Name, +Joints, -Task, +Options) is det.
%
%   Task times of the RV-M1 from its joint motions; exported here from
%   library(proloop/robot_time), where they are documented.

%!  bestfirst is det.
%
%   The book's scheduling program: schedules `schedule.in` and writes
%   `allocate.pro`; exported here from library(proloop/bestfirst), where
%   it is documented.

%!  schedule(+Problem, +Processors, -Schedule, +Options) is det.
%
%   Schedules Problem on Processors identical processors, at most
%   max_processors/1 of them.  Schedule is
%   schedule(Length, LowerBound, Status, Slots): Status is `optimal` when
%   Length is proven minimal (LowerBound then equals Length), else
%   `feasible` with LowerBound the best bound known; Slots lists
%   slot(Task, Processor, Start, End) for every task, ordered by
%   processor and start (tasks of no time that start together with a
%   predecessor first), processors numbered from 1.  Options:
%
%     - algorithm(+Algorithm): `best_first` (default), `exact` or
%       list(Priority) with Priority `cp_misf` or `hlfet`;
%     - time_limit(+Seconds): bound on the search (default 10), a
%       non-negative number; `infinite` lets the search run until it has
%       proven optimality;
%     - resources(+Uses): Uses is a list of Task-Resources, Resources a
%       list of atoms (critical sections, say); two tasks that use a
%       common resource never run at the same time.  With resources every
%       algorithm schedules by lists (the given priority for list/1,
%       else the best of the CP/MISF, HLFET and disturbed priorities
%       within the time limit); the lower bound adds the work each
%       resource must do one task after another, and the schedule is
%       `optimal` only when it meets that bound.

schedule(Problem, Processors, Schedule, Options) :-
    must_be_processors(Processors),
    must_be(list, Options),
    option(algorithm(Algorithm), Options, best_first),
    (   \+ ground(Algorithm)
    ->  instantiation_error(Algorithm)
    ;   memberchk(Algorithm, [best_first, exact, list(cp_misf), list(hlfet)])
    ->  true
    ;   domain_error(schedule_algorithm, Algorithm)
    ),
    option(time_limit(Limit), Options, 10),
    time_limit_deadline(Limit, Deadline),
    option(resources(Uses), Options, []),
    problem_graph(Problem, Graph),
    resource_masks(Graph, Uses, Masks),
    search_context(Graph, Processors, cp_misf, Context),
    root_bound(Context, Bound),
    (   Masks == none
    ->  run_algorithm(Algorithm, Context, Bound, Deadline, Length, Lower, Starts)
    ;   resource_bound(Context, Masks, Bound, ResourceBound),
        run_with_resources(Algorithm, Context, Masks, ResourceBound, Deadline,
                           Length, Starts),
        Lower = ResourceBound
    ),
    (   Lower >= Length
    ->  Status = optimal
    ;   Status = feasible
    ),
    assign_processors(Graph, Processors, Starts, Slots),
    Schedule = schedule(Length, Lower, Status, Slots).

%   A limit too large to add to the clock as a float is a deadline that
%   never comes.

time_limit_deadline(Limit, Deadline) :-
    (   Limit == infinite
    ->  Deadline = inf
    ;   must_be(number, Limit),
        (   Limit >= 0
        ->  true
        ;   domain_error(time_limit, Limit)
        ),
        get_time(Now),
        catch(Deadline is Now + Limit,
              error(evaluation_error(float_overflow), _),
              Deadline = inf)
    ).

run_algorithm(list(Priority), Context0, Bound, _, Length, Bound, Starts) :-
    !,
    with_priority(Context0, Priority, Context),
    list_schedule(Context, Length, Starts).
run_algorithm(Search, Context, Bound, Deadline, Length, Lower, Starts) :-
    get_time(Now),
    (   Deadline == inf
    ->  Stop = inf
    ;   Stop is Now + (Deadline - Now) / 5
    ),
    best_list_schedule(list_schedule, Context, Bound, Stop, Incumbent),
    Incumbent = incumbent(Length0, _),
    deadline_bound(Context, Bound, Length0, Deadline, Bound1),
    (   Length0 =< Bound1
    ->  Lower = Bound1
    ;   search(Search, Context, Bound1, Deadline, Incumbent, Lower)
    ),
    Incumbent = incumbent(Length, Starts).

%   best_list_schedule(:Scheduler, +Context, +Bound, +Stop, -Incumbent):
%   Incumbent is incumbent(Length, Starts), the best of the CP/MISF and
%   HLFET list schedules of call(Scheduler, Context, Length, Starts) and
%   of the disturbed ones of perturbed_list_schedules/5.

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
    Context = ctx(_, N, Times, _, _, _, _, _, _, _),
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
    Context0 = ctx(P, N, Times, Succs, PredMasks, After, _, Tails,
                   AfterOrder, Graph),
    Context = ctx(P, N, Times, Succs, PredMasks, After, Ranks, Tails,
                  AfterOrder, Graph),
    findall(I, between(1, N, I), Tasks),
    foldl(noisy_key(Tails, Noise), Tasks, Keyed, Seed0, Seed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Order),
    functor(Ranks, ranks, N),
    foldl(set_rank(Ranks), Order, 1, _).

noisy_key(Tails, Noise, I, Key-I, Seed0, Seed) :-
    Seed is (Seed0 * 1103515245 + 12345) mod 2147483648,
    arg(I, Tails, Tail),
    Key is -(Tail + Noise * Seed rdiv 2147483648).

                 /*******************************
                 *           RESOURCES          *
                 *******************************/

%   resource_masks(+Graph, +Uses, -Masks): Masks is a term with, for
%   every task, the bit set of the resources it uses, or `none` when no
%   task uses one.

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

%   Every resource serves its tasks one after another, after the
%   earliest start of any of them and before the shortest chain after
%   any of them.

resource_bound(Context, Masks, Bound0, Bound) :-
    Context = ctx(_, N, Times, _, _, After, _, _, _, Graph),
    Graph = graph(_, _, _, _, _, Heads, _, _),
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

run_with_resources(list(Priority), Context0, Masks, _, _, Length, Starts) :-
    !,
    with_priority(Context0, Priority, Context),
    resource_list_schedule(Masks, Context, Length, Starts).
run_with_resources(_, Context, Masks, Bound, Deadline, Length, Starts) :-
    best_list_schedule(resource_list_schedule(Masks), Context, Bound, Deadline, Incumbent),
    Incumbent = incumbent(Length, Starts).

%   resource_list_schedule(+Masks, +Context, -Length, -Starts): list
%   scheduling in time order.  At each completion time the ready tasks
%   are taken in rank order, and each starts if a processor is idle and
%   none of its resources is busy.

resource_list_schedule(Masks, Context, Length, Starts) :-
    Context = ctx(P, N, _, _, PredMasks, _, Ranks, _, _, _),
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
    ->  Context = ctx(_, _, Times, _, _, _, _, _, _, _),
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
    Context = ctx(_, _, _, Succs, PredMasks, _, Ranks, _, _, _),
    findall(R-J,
            ( member(I, Done), arg(I, Succs, Js), member(J, Js),
              arg(J, PredMasks, PM), PM /\ \ Finished =:= 0,
              arg(J, Ranks, R) ),
            New0),
    sort(New0, New),
    ord_union(Ready0, New, Ready).


%!  schedule_lower_bound(+Problem, +Processors, -Bound) is det.
%
%   Bound is a lower bound on the length of every schedule of Problem on
%   Processors processors (at most max_processors/1): the maximum of the
%   critical path, ⌈work/P⌉, the head-load and tail-load bounds (the
%   tasks that can start no earlier than H, or must end at least Q
%   before the end, need their work divided over P processors on top of
%   H or Q), and the Fernandez–Bussell bound (work that must fall inside
%   a time interval whatever the schedule), the latter iterated with the
%   deadline raised to the bound found until it no longer grows.

schedule_lower_bound(Problem, Processors, Bound) :-
    must_be_processors(Processors),
    problem_graph(Problem, Graph),
    search_context(Graph, Processors, cp_misf, Context),
    root_bound(Context, Bound).


                 /*******************************
                 *        SEARCH CONTEXT        *
                 *******************************/

%   ctx(P, N, Times, Succs, PredMasks, After, Ranks, Tails, AfterOrder,
%       Graph): arrays over task numbers plus the order the
%   tail-load bound scans.  After is the tail minus the task's own
%   time, i.e. the length of the longest chain that must follow it.

search_context(Graph, P, Priority, Context) :-
    Graph = graph(N, _Names, Times, Preds, Succs, _Heads, Tails, _Index),
    functor(PredMasks, masks, N),
    functor(After, after, N),
    forall(between(1, N, I),
           ( arg(I, Preds, Ps),
             foldl(add_bit, Ps, 0, Mask),
             nb_setarg(I, PredMasks, Mask),
             arg(I, Tails, T), arg(I, Times, D),
             Q is T - D,
             nb_setarg(I, After, Q) )),
    findall(Q-I, (between(1, N, I), arg(I, After, Q)), AfterPairs),
    sort(1, @>=, AfterPairs, AfterOrder0),
    findall(q(Q, I, D, Bit),
            ( member(Q-I, AfterOrder0), arg(I, Times, D), Bit is 1 << I ),
            AfterOrder),
    Context0 = ctx(P, N, Times, Succs, PredMasks, After, _, Tails,
                   AfterOrder, Graph),
    with_priority(Context0, Priority, Context).

add_bit(I, M0, M) :-
    M is M0 \/ (1 << I).

%   Ranks number the tasks in priority order; a search tries the tasks of
%   lower rank first and a list schedule always picks the lowest rank.

with_priority(Context0, Priority, Context) :-
    Context0 = ctx(P, N, Times, Succs, PredMasks, After, _, Tails,
                   AfterOrder, Graph),
    Context = ctx(P, N, Times, Succs, PredMasks, After, Ranks, Tails,
                  AfterOrder, Graph),
    Graph = graph(_, _, _, _, _, _, Tails, _),
    findall(Key-I,
            ( between(1, N, I),
              priority_key(Priority, Tails, Succs, I, Key) ),
            Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Order),
    functor(Ranks, ranks, N),
    foldl(set_rank(Ranks), Order, 1, _).

priority_key(hlfet, Tails, _, I, k(NegTail, I)) :-
    arg(I, Tails, T),
    NegTail is -T.
priority_key(cp_misf, Tails, Succs, I, k(NegTail, NegSuccs, I)) :-
    arg(I, Tails, T),
    NegTail is -T,
    arg(I, Succs, Ss),
    length(Ss, NS),
    NegSuccs is -NS.

set_rank(Ranks, I, R, R1) :-
    nb_setarg(I, Ranks, R),
    R1 is R + 1.


                 /*******************************
                 *        PARTIAL SCHEDULES     *
                 *******************************/

%   A partial schedule is
%
%     s(T, Started, Finished, Running, Ready, LastRank, Idle, Starts,
%       NotStarted, Work)
%
%   at decision time T: Started and Finished are bit sets of tasks,
%   Running the ordered list of Finish-Task of the started tasks that
%   have not finished by T, Ready the ordered list of Rank-Task of the
%   unstarted tasks whose predecessors have finished, Idle the number of
%   idle processors, Starts the Task-Start pairs so far, NotStarted the
%   number of tasks left and Work their total time.  LastRank is the
%   rank of the last task started at T: tasks started at one time are
%   started in rank order, so that each set of tasks is tried once.

initial_state(Context, s(0, 0, 0, [], Ready, 0, P, [], N, Work)) :-
    Context = ctx(P, N, Times, _, PredMasks, _, Ranks, _, _, _),
    findall(R-I,
            ( between(1, N, I), arg(I, PredMasks, 0), arg(I, Ranks, R) ),
            Ready0),
    sort(Ready0, Ready),
    Times =.. [_|Ts],
    sum_list(Ts, Work).

%   successor(+Context, +State, -Next) enumerates the successors in the
%   order the searches try them: starting a ready task, lowest rank
%   first, then waiting for the next completion.

successor(Context, S0, S) :-
    S0 = s(T, Started0, Finished, Running0, Ready0, LastRank, Idle0, Starts0,
           Left0, Work0),
    Idle0 > 0,
    select(R-I, Ready0, Ready),
    R > LastRank,
    Context = ctx(_, _, Times, _, _, _, _, _, _, _),
    arg(I, Times, D),
    F is T + D,
    ord_add_element(Running0, F-I, Running),
    Started is Started0 \/ (1 << I),
    Idle is Idle0 - 1,
    Left is Left0 - 1,
    Work is Work0 - D,
    S = s(T, Started, Finished, Running, Ready, R, Idle, [I-T|Starts0],
          Left, Work).
successor(Context, S0, S) :-
    S0 = s(T, Started, Finished0, [F-I|Running0], Ready0, _, Idle0, Starts,
           Left, Work),
    Context = ctx(_, _, Times, Succs, PredMasks, _, Ranks, _, _, _),
    \+ ( Idle0 > 0,
         member(_-U, Ready0),
         arg(U, Times, D),
         T + D =< F
       ),
    finishing(Running0, F, [I], Done, Running),
    foldl(add_bit, Done, Finished0, Finished),
    released(Done, Succs, PredMasks, Ranks, Finished, New),
    ord_union(Ready0, New, Ready),
    length(Done, ND),
    Idle is Idle0 + ND,
    S = s(F, Started, Finished, Running, Ready, 0, Idle, Starts, Left, Work).

finishing([F1-I|Running0], F, Done0, Done, Running) :-
    F1 =:= F,
    !,
    finishing(Running0, F, [I|Done0], Done, Running).
finishing(Running, _, Done, Done, Running).

released(Done, Succs, PredMasks, Ranks, Finished, New) :-
    findall(R-S,
            ( member(I, Done),
              arg(I, Succs, Ss),
              member(S, Ss),
              arg(S, PredMasks, M),
              M /\ Finished =:= M,
              arg(S, Ranks, R) ),
            New0),
    sort(New0, New).

%   state_bound(+Context, +State, +Cutoff, -Bound): a lower bound on
%   the length of every completion of State (see the module header).
%   The cheaper parts come first; once the bound reaches Cutoff the
%   state is pruned anyway and the rest is skipped.

state_bound(Context, S, Cutoff, Bound) :-
    S = s(T, Started, Finished, Running, Ready, LastRank, Idle, _, _, _),
    Context = ctx(P, _, _, _, _, After, _, Tails, AfterOrder, _),
    foldl(running_bound(After), Running, T, B1),
    earliest_starts(Running, T, Idle, Base, Next),
    foldl(ready_bound(LastRank, Base, Next, Tails), Ready, B1, B2),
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
%   next completion.  An unstarted task that is not ready waits for a
%   running predecessor, whose bound covers its tail.

earliest_starts([], T, _, T, T).
earliest_starts([F-_|_], T, Idle, Base, F) :-
    (   Idle =:= 0
    ->  Base = F
    ;   Base = T
    ).

ready_bound(LastRank, Base, Next, Tails, R-I, B0, B) :-
    arg(I, Tails, Tail),
    (   R < LastRank
    ->  B is max(B0, Next + Tail)
    ;   B is max(B0, Base + Tail)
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
    Context = ctx(P, N, Times, _, PredMasks, After, _, Tails, AfterOrder, Graph),
    arg(4, Graph, Preds),
    functor(Est, est, N),
    forall(( member(R-I, Ready), R < LastRank ), nb_setarg(I, Est, Next)),
    foldl(running_ramp(T), Running, []-0, Early0-RunWork),
    (   Cutoff == inf
    ->  Latest = none
    ;   Latest is Cutoff - 1
    ),
    unstarted_ramps(1, N, Base, s(Started, Finished, Running), Times, Tails,
                    Preds-PredMasks, Est, Latest, Early0-Early0, Early1-Late1, 0,
                    Path),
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

unstarted_ramps(I, N, Base, s(Started, Finished, Running), Times, Tails,
                Preds-PredMasks, Est, Latest, Early0-Late0, Ramps, Path0, Path) :-
    (   I > N
    ->  Ramps = Early0-Late0,
        Path = Path0
    ;   (   Started /\ (1 << I) =:= 0
        ->  arg(I, Preds, Ps),
            arg(I, Est, Skipped),
            (   var(Skipped)
            ->  S0 = Base
            ;   S0 = Skipped
            ),
            arg(I, PredMasks, Mask),
            (   Mask /\ Finished =:= Mask
            ->  S = S0
            ;   foldl(pred_finish(Started, Finished, Running, Times, Est), Ps,
                      S0, S)
            ),
            nb_setarg(I, Est, S),
            arg(I, Times, D),
            arg(I, Tails, Tail),
            Path1 is max(Path0, S + Tail),
            (   D > 0
            ->  F is S + D,
                Early1 = [S-1, F-(-1)|Early0],
                (   Latest == none
                ->  Late1 = Late0
                ;   LS is Latest - Tail,
                    LF is LS + D,
                    Late1 = [LS-1, LF-(-1)|Late0]
                )
            ;   Early1 = Early0,
                Late1 = Late0
            )
        ;   Early1 = Early0,
            Late1 = Late0,
            Path1 = Path0
        ),
        I1 is I + 1,
        unstarted_ramps(I1, N, Base, s(Started, Finished, Running), Times,
                        Tails, Preds-PredMasks, Est, Latest, Early1-Late1, Ramps,
                        Path1, Path)
    ).

pred_finish(Started, Finished, Running, Times, Est, Pred, S0, S) :-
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

complete_length(s(T, _, _, Running, _, _, _, _, 0, _), Length) :-
    (   last(Running, F-_)
    ->  Length is max(T, F)
    ;   Length = T
    ).


                 /*******************************
                 *        LIST SCHEDULING       *
                 *******************************/

%   The first successor is always the highest-priority start when a
%   processor is idle, and waiting otherwise: following it is list
%   scheduling.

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


                 /*******************************
                 *            SEARCH            *
                 *******************************/

%   search(+Algorithm, +Context, +RootBound, +Deadline, !Incumbent,
%          -Lower) improves Incumbent = incumbent(Length, Starts) in place
%   (nb_setarg/3) and yields the lower bound proven when it stops.

search(Algorithm, Context, Bound, Deadline, Incumbent, Lower) :-
    trie_new(Seen),
    Search = search(Context, Bound, Deadline, Incumbent, Seen, 0),
    initial_state(Context, S0),
    catch(search_algorithm(Algorithm, Search, S0, Lower0),
          search_stop(Reason),
          stop_lower(Reason, Bound, Lower0)),
    trie_destroy(Seen),
    Incumbent = incumbent(Length, _),
    Lower is min(Length, Lower0).

stop_lower(optimal, Bound, Bound).
stop_lower(time_limit(Lower), _, Lower).

search_algorithm(exact, Search, S0, Lower) :-
    depth_first(Search, S0),
    arg(4, Search, incumbent(Lower, _)).
search_algorithm(best_first, Search, S0, Lower) :-
    Search = search(Context, _, _, _, _, _),
    state_bound(Context, S0, inf, F0),
    Search = search(_, Root, _, _, _, _),
    F1 is max(F0, Root),
    singleton_heap(Heap, k(F1, 0, 0, 0), 0-S0),
    best_first(Heap, Search, 1, Lower).

%   Every visited state passes through visit/3: it counts the states,
%   checks the time limit now and then, and drops states seen before.
%   A state is identified by T, the started set, the running tasks and
%   LastRank; Finished, Ready and the idle count follow from those.

visit(Search, S, LowerIfStopped) :-
    arg(6, Search, Count0),
    Count is Count0 + 1,
    nb_setarg(6, Search, Count),
    (   Count /\ 255 =:= 0
    ->  arg(3, Search, Deadline),
        get_time(Now),
        (   Now > Deadline
        ->  throw(search_stop(time_limit(LowerIfStopped)))
        ;   true
        )
    ;   true
    ),
    S = s(T, Started, _, Running, _, LastRank, _, _, _, _),
    arg(5, Search, Seen),
    trie_insert(Seen, k(T, Started, Running, LastRank)).

improve(Search, S) :-
    complete_length(S, Length),
    arg(4, Search, Incumbent),
    Incumbent = incumbent(Best, _),
    (   Length < Best
    ->  arg(8, S, Starts),
        nb_setarg(1, Incumbent, Length),
        nb_setarg(2, Incumbent, Starts),
        arg(2, Search, Bound),
        (   Length =< Bound
        ->  throw(search_stop(optimal))
        ;   true
        )
    ;   true
    ).

depth_first(Search, S0) :-
    (   arg(9, S0, 0)
    ->  improve(Search, S0)
    ;   arg(1, Search, Context),
        arg(2, Search, Root),
        (   successor(Context, S0, S),
            arg(4, Search, incumbent(Best, _)),
            state_bound(Context, S, Best, Bound),
            Bound < Best,
            visit(Search, S, Root),
            depth_first(Search, S),
            fail
        ;   true
        )
    ).

%   Keys are k(F, Left, Discrepancy, Order): least f first, then the
%   state with fewest tasks left, then the one that strays least from the
%   priority order (the n-th successor of a state adds n-1), then the
%   order of generation.  The least f on the heap is a lower bound of the
%   whole remaining search.

best_first(Heap0, Search, Order0, Lower) :-
    arg(4, Search, incumbent(Best, _)),
    (   get_from_heap(Heap0, k(F, _, _, _), Disc-S0, Heap1),
        F < Best
    ->  arg(1, Search, Context),
        findall(S-Bound,
                ( successor(Context, S0, S),
                  state_bound(Context, S, Best, Bound0),
                  Bound is max(F, Bound0),
                  Bound < Best ),
                Successors),
        foldl(expand(Search, F), Successors, Heap1-Order0-Disc, Heap-Order-_),
        best_first(Heap, Search, Order, Lower)
    ;   Lower = Best
    ).

expand(Search, F, S-Bound, Heap0-Order0-Disc, Heap-Order-Disc1) :-
    Disc1 is Disc + 1,
    arg(4, Search, incumbent(Best, _)),
    (   Bound >= Best
    ->  Heap = Heap0, Order = Order0
    ;   arg(9, S, 0)
    ->  improve(Search, S),
        Heap = Heap0, Order = Order0
    ;   visit(Search, S, F)
    ->  arg(9, S, Left),
        add_to_heap(Heap0, k(Bound, Left, Disc, Order0), Disc-S, Heap),
        Order is Order0 + 1
    ;   Heap = Heap0, Order = Order0
    ).


                 /*******************************
                 *          ROOT BOUND          *
                 *******************************/

root_bound(Context, Bound) :-
    Context = ctx(P, N, Times, _, _, After, _, _, _, Graph),
    Graph = graph(_, _, _, _, _, Heads, Tails, _),
    findall(t(H, D, Q),
            ( between(1, N, I),
              arg(I, Heads, H), arg(I, Times, D), arg(I, After, Q) ),
            Tasks),
    critical_path(N, Heads, Tails, CP),
    load_bound(Tasks, P, head, HeadLoad),
    load_bound(Tasks, P, after, TailLoad),
    Bound0 is max(CP, max(HeadLoad, TailLoad)),
    include(positive_time, Tasks, Working),
    fernandez_bussell(Working, P, Bound0, Bound).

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

%   forced_part(+A, +H, +D, +LS, -S, -C): a task of time D that starts
%   between H and LS works min(B - S, C) inside [A, B] for B >= S,
%   wherever it starts; nothing when C =< 0.

forced_part(A, H, D, LS, S, C) :-
    S is max(A, LS),
    C is min(H + D - max(A, H), LS + D - S).

sweep([], _, _, _, _, _, E, E).
sweep([X-Delta|Events], A, P, X0, Work0, Slope0, E0, E) :-
    Work is Work0 + Slope0 * (X - X0),
    E1 is max(E0, Work - P * (X - A)),
    Slope is Slope0 + Delta,
    sweep(Events, A, P, X, Work, Slope, E1, E).


                 /*******************************
                 *     DEADLINE PROPAGATION     *
                 *******************************/

%   deadline_bound(+Context, +Bound0, +Length, +Deadline, -Bound) raises
%   the root bound past every length below the incumbent's Length that
%   deadline propagation refutes.  A refutation costs more than a node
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
    Context = ctx(P, N, Times, Succs, _, After, _, _, _, Graph),
    Graph = graph(_, _, _, Preds, _, Heads, _, _),
    duplicate_term(Heads, Release),
    functor(Due, due, N),
    forall(between(1, N, I),
           ( arg(I, After, Q),
             F is L - Q,
             nb_setarg(I, Due, F) )),
    findall(D-I, ( between(1, N, I), arg(I, Times, D), D > 0 ), Working0),
    sort(1, @>=, Working0, Working),
    windows_refuted(w(P, N, Times, Preds, Succs, Release, Due, Working),
                    Deadline).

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
                 *          PROCESSORS          *
                 *******************************/

%   At most P tasks run at any time, so handing the tasks in start order
%   to the lowest-numbered processor free by then always succeeds.  On a
%   processor, tasks of no time share their start with others; ordered
%   by end and then by task number, a topological order, the slots list
%   a predecessor first, so that the allocation written from them runs.

assign_processors(Graph, P, Starts, Slots) :-
    Graph = graph(_, Names, Times, _, _, _, _, _),
    findall(s(Start, End, I),
            ( member(I-Start, Starts), arg(I, Times, D), End is Start + D ),
            Intervals0),
    msort(Intervals0, Intervals),
    length(Free0, P),
    maplist(=(0), Free0),
    foldl(assign_interval(Names), Intervals, Free0-Slots0, _-[]),
    sort(0, @=<, Slots0, Slots1),
    maplist(slot_by_processor, Slots1, Slots).

assign_interval(Names, s(Start, End, I),
                Free0-[p(Proc, Start, End, I, Name)|Slots], Free-Slots) :-
    nth1(Proc, Free0, F),
    F =< Start,
    !,
    arg(I, Names, Name),
    nth1(Proc, Free0, _, Rest),
    nth1(Proc, Free, End, Rest).

slot_by_processor(p(Proc, Start, End, _, Name), slot(Name, Proc, Start, End)).
