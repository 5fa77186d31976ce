:- module(proloop_schedule,
          [ schedule/4,                 % +Problem, +Processors, -Schedule, +Options
            schedule_lower_bound/3,     % +Problem, +Processors, -Bound
            read_stg/2,                 % +File, -Problem
            read_schedule_in/3,         % +File, -Problem, -Processors
            read_schedule_in/4,         % +File, -Problem, -Processors, -Info
            max_processors/1            % -Max
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(library(proloop/task_graph)).
:- use_module(library(proloop/deadline), [must_be_timeout/1]).
:- use_module(schedule/model, [search_context/4, chain_context/4, with_priority/3]).
:- use_module(schedule/list).
:- use_module(schedule/improve).
:- use_module(schedule/search).
:- use_module(schedule/bounds, [root_bound/2, path_load_bound/2]).
:- use_module(schedule/propagation).
:- use_module(schedule/resources).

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

A search is good at some gaps and poor at others, so it runs in rounds
with two other parts: a local search over activity lists (serial
schedule generation and justification, see
library(proloop/schedule/improve)), which finds the schedules a list
scheduler misses by one or two units, and shaving (below), which
raises the bound by the unit propagation leaves open.  Each round gives
the local search, shaving and the search a share of the time limit,
the search and the local search twice the share of the round before;
the local search and shaving go on where they stopped and the search
starts anew, so that what a round repeats costs at most what it adds.
The local search runs three walks, since whether a walk reaches the
optimum depends on its moves as much as on its time.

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
Fernandez–Bussell bound, iterated to a fixpoint.  Heads and chains after
the tasks are those strengthened by the load of their ancestors and
descendants (library(proloop/schedule/heads)): a task after a layer of
more tasks than processors cannot start before the processors have
done the layer.

When the list schedules leave a gap, deadline propagation raises the
root bound before either search starts: for a length L every task gets
the window from its head to L minus the chain after it, and the windows
narrow by the precedences and by energetic reasoning (a task cannot put
more work into an interval than the other tasks leave room for) until
one is too short or an interval overflows, which refutes L.
The last unit of gap is what a search is worst at: refuting it means
exhausting the tree, while propagation refutes it in a fraction of a
second (robot.stg on 4 processors).  Where propagation alone does not,
shaving does: it tries each task at the very start and the very end of
its window, and when propagation refutes that, the window loses it.

The scheduler is split by concern into the modules below
library(proloop/schedule/...): `model` (search contexts and partial
schedules), `heads` (heads and tails strengthened by the load), `list`
(list scheduling), `improve` (the local search), `search` (the
best-first and exact searches), `bounds` (the root and node bounds),
`propagation` (deadline propagation and shaving) and `resources`.  This module is the entry: it checks the
options, runs the algorithm and assigns the processors.
*/

%!  read_stg(+File, -Problem) is det.
%!  read_schedule_in(+File, -Problem, -Processors) is det.
%!  read_schedule_in(+File, -Problem, -Processors, -Info) is det.
%!  max_processors(-Max) is det.
%
%   The readers of the Standard Task Graph Set format and of the book's
%   `schedule.in`, and the largest processor count; exported here from
%   library(proloop/task_graph), where they are documented.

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
    (   Masks == none
    ->  run_algorithm(Algorithm, Graph, Processors, Deadline, Length, Lower, Starts)
    ;   search_context(Graph, Processors, cp_misf, Context),
        root_bound(Context, Bound),
        resource_bound(Context, Masks, Bound, ResourceBound),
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
    ;   must_be_timeout(Limit),
        get_time(Now),
        catch(Deadline is Now + Limit,
              error(evaluation_error(float_overflow), _),
              Deadline = inf)
    ).

%   run_algorithm(+Algorithm, +Graph, +P, +Deadline, -Length, -Lower,
%   -Starts): a list schedule with the bound of list_lower_bound/5, or
%   the rounds of search_rounds/8 from the best list schedule, which it
%   skips when that meets the root bound raised by deadline propagation.
%   The list schedules get a twentieth of the time; the first round
%   gives the local search a fifth, shared by three walks (two from the
%   best list schedule, one from a random activity list), shaving a
%   tenth and the search a twentieth.

run_algorithm(list(Priority), Graph, P, _, Length, Lower, Starts) :-
    !,
    chain_context(Graph, P, Priority, Context),
    list_schedule(Context, Length, Starts),
    list_lower_bound(Context, Graph, P, Length, Lower).
run_algorithm(Search, Graph, P, Deadline, Length, Lower, Starts) :-
    search_context(Graph, P, cp_misf, Context),
    root_bound(Context, Bound),
    get_time(Now),
    share_of_time(Now, Deadline, 0.05, ListStop),
    best_list_schedule(list_schedule, Context, Bound, ListStop, Incumbent),
    Incumbent = incumbent(Length0, _),
    deadline_bound(Context, Bound, Length0, Deadline, Bound1),
    (   Deadline == inf
    ->  Slices = slices(inf, inf, inf)
    ;   Slice is (Deadline - Now) / 10,
        Improve is 2 * Slice,
        SearchSlice is Slice / 2,
        Slices = slices(Improve, Slice, SearchSlice)
    ),
    new_walk(incumbent, 1, Walk1),
    new_walk(incumbent, 2, Walk2),
    new_walk(random, 3, Walk3),
    new_shaving(Shaving),
    search_rounds(Search, Context, Bound1, Deadline, Slices, [Walk1, Walk2, Walk3]-Shaving,
                  Incumbent, Lower),
    Incumbent = incumbent(Length, Starts).

%   list_lower_bound(+ChainContext, +Graph, +P, +Length, -Lower): Lower
%   is the root bound for a list schedule of Length.  The schedule reads
%   no bound, and the load-aware heads of the root bound cost several
%   times the schedule, so they are built only when the path and load
%   bounds on the plain chains of ChainContext (chain_context/4) fall
%   short of Length.  Those never exceed the root bound, nor the root
%   bound the length of a schedule, so when they reach Length the root
%   bound is Length too.

list_lower_bound(ChainContext, Graph, P, Length, Lower) :-
    path_load_bound(ChainContext, Bound),
    (   Bound >= Length
    ->  Lower = Bound
    ;   search_context(Graph, P, cp_misf, Context),
        root_bound(Context, Lower)
    ).

%   search_rounds(+Search, +Context, +Bound0, +Deadline, +Slices,
%   !States, !Incumbent, -Lower) runs rounds of three parts until the
%   incumbent meets the bound or the time Deadline passes: the local
%   search for a shorter schedule, shaving for a higher bound and the
%   search, which can do either and proves optimality when it exhausts
%   its space.  Each part ends different gaps: on some instances only
%   the local search reaches the optimum, on others only the search, and
%   on others the bound is a unit too low until shaving raises it.
%   Slices is slices(Improve, Shave, Search), the seconds each part gets
%   in the round.  The local search and shaving go on where they
%   stopped, from States = Walks-Shaving (improve_incumbent/5,
%   shaved_bound/6); the search starts anew.  The local search and the
%   search get twice as long every round, so that what the search
%   repeats costs at most what it adds; shaving gets no more rounds
%   (Shave = `over`) once it failed to refute a length.  Without a time limit each part runs
%   once, to its end.

search_rounds(Search, Context, Bound0, Deadline, Slices, States, Incumbent, Lower) :-
    States = Walks-Shaving,
    Incumbent = incumbent(Length0, _),
    get_time(Now),
    (   Length0 =< Bound0
    ->  Lower = Bound0
    ;   Now >= Deadline
    ->  Lower = Bound0
    ;   Slices = slices(Improve, Shave, SearchSeconds),
        improve_walks(Walks, Context, Bound0, Now, Improve, Deadline, Incumbent),
        Incumbent = incumbent(Length1, _),
        (   Shave == over
        ->  Bound1 = Bound0,
            Shave1 = over
        ;   get_time(Then),
            stop_after(Then, Shave, Deadline, ShaveStop),
            shaved_bound(Context, Bound0, Length1, ShaveStop, Shaving, Bound1),
            get_time(After),
            (   After >= ShaveStop
            ->  Shave1 = Shave
            ;   Shave1 = over
            )
        ),
        (   Length1 =< Bound1
        ->  Lower = Bound1
        ;   get_time(Start),
            stop_after(Start, SearchSeconds, Deadline, SearchStop),
            search(Search, Context, Bound1, SearchStop, Incumbent, Lower1),
            Incumbent = incumbent(Length2, _),
            Bound2 is max(Bound1, Lower1),
            (   (   Bound2 >= Length2
                ;   SearchStop == Deadline
                )
            ->  Lower = Bound2
            ;   Improve1 is 2 * Improve,
                Search1 is 2 * SearchSeconds,
                search_rounds(Search, Context, Bound2, Deadline,
                              slices(Improve1, Shave1, Search1), States, Incumbent, Lower)
            )
        )
    ).

%   improve_walks(+Walks, +Context, +Bound, +Now, +Seconds, +Deadline,
%   !Incumbent) gives each walk of the local search its share of
%   Seconds in turn.  Whether a walk finds the optimum depends on its
%   moves as much as on its time, so two walks with half the time each
%   fail together less often than one with all of it.

improve_walks(Walks, Context, Bound, Now, Seconds, Deadline, Incumbent) :-
    length(Walks, K),
    (   Seconds == inf
    ->  Share = inf
    ;   Share is Seconds / K
    ),
    foldl(improve_walk(Context, Bound, Share, Deadline, Incumbent), Walks, Now, _).

improve_walk(Context, Bound, Share, Deadline, Incumbent, Walk, Start, Next) :-
    stop_after(Start, Share, Deadline, Stop),
    improve_incumbent(Context, Bound, Stop, Walk, Incumbent),
    get_time(Next).

stop_after(Start, Seconds, Deadline, Stop) :-
    (   Seconds == inf
    ->  Stop = Deadline
    ;   Stop0 is Start + Seconds,
        (   Deadline == inf
        ->  Stop = Stop0
        ;   Stop is min(Stop0, Deadline)
        )
    ).

share_of_time(Now, Deadline, Share, Stop) :-
    (   Deadline == inf
    ->  Stop = inf
    ;   Stop is Now + (Deadline - Now) * Share
    ).

%   run_with_resources(+Algorithm, +Context, +Masks, +Bound, +Deadline,
%   -Length, -Starts): with resources the searches do not apply, so
%   either algorithm is the best of the list schedules.

run_with_resources(list(Priority), Context0, Masks, _, _, Length, Starts) :-
    !,
    with_priority(Context0, Priority, Context),
    resource_list_schedule(Masks, Context, Length, Starts).
run_with_resources(_, Context, Masks, Bound, Deadline, Length, Starts) :-
    best_list_schedule(resource_list_schedule(Masks), Context, Bound, Deadline, Incumbent),
    Incumbent = incumbent(Length, Starts).

%!  schedule_lower_bound(+Problem, +Processors, -Bound) is det.
%
%   Bound is a lower bound on the length of every schedule of Problem on
%   Processors processors (at most max_processors/1): the maximum of the
%   critical path, ⌈work/P⌉, the head-load and tail-load bounds (the
%   tasks that can start no earlier than H, or must end at least Q
%   before the end, need their work divided over P processors on top of
%   H or Q), and the Fernandez–Bussell bound (work that must fall inside
%   a time interval whatever the schedule), the latter iterated with the
%   deadline raised to the bound found until it no longer grows.  The
%   heads and tails these start from count the load of each task's
%   ancestors and descendants: a task after a layer of more tasks than
%   processors waits for the processors to do the layer.

schedule_lower_bound(Problem, Processors, Bound) :-
    must_be_processors(Processors),
    problem_graph(Problem, Graph),
    search_context(Graph, Processors, cp_misf, Context),
    root_bound(Context, Bound).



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
