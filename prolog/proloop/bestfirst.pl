:- module(proloop_bestfirst,
          [ bestfirst/0,
            bestfirst_schedule/4        % +Problem, +Processors, +Info, -Schedule
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(proloop/task_graph)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/gantt)).

/** <module> The book's scheduling program

The workflow of the scheduling program of the book's Appendix A: read
`schedule.in`, find a schedule by best-first search, print its Gantt
chart and write the allocation of the tasks to the processors to
`allocate.pro`.  The file's layout is read by read_schedule_in/4; this
module gives its chains, classes and time bound the meaning the listing
gives them:

  - A chain (the listing's dependent tasks) is scheduled as one task,
    whose time is the sum of its tasks' times, so that its tasks run
    back to back on one processor.  Its tasks come back apart in the
    allocation, in chain order, all on the chain's processor.
  - The search plans with class times: a task, or a chain, of time T
    counts as the ClassTime of its class (class_time/3), as the listing
    classifies the tasks after joining the chains and hands only the
    classified ones to the search.  The real times return afterwards:
    the listing puts them back into the processors' task lists it found.
  - The time bound is the longest schedule, in class times, that the
    search may return.  0 sets no bound, as a class bound of 0 takes
    every time.

The search is schedule/4 with algorithm(best_first), the listing's
heuristic search over partial schedules, run until it has proven its
schedule the shortest for the class times, as the listing's search runs
until it reaches a goal.

One thing differs from the listing on purpose.  The listing adds the
real times to the idle times it found with the class times.  When the
real times differ from the class times by different amounts on different
processors, that can start a task before its predecessor has finished.
Here the schedule is the one the allocation gives with the real times,
as check_allocation/3 computes it: each processor runs its tasks in the
order the search found, each as soon as its processor is free and its
predecessors are done.
*/

%!  bestfirst is det.
%
%   The book's one-goal entry: reads `schedule.in` from the working
%   directory with read_schedule_in/4, schedules it with
%   bestfirst_schedule/4, writes the allocation to `allocate.pro` in the
%   working directory (write_allocation/2: at(Task, Processor) facts,
%   processor by processor, the tasks of a chain one after another) and
%   prints the book's Gantt chart, gantt/2 with style(book), with a row
%   for every processor of the file.  Nothing is written when the file
%   is malformed or no schedule meets its time bound; the error says why.

bestfirst :-
    read_schedule_in('schedule.in', Problem, Processors, Info),
    bestfirst_schedule(Problem, Processors, Info, Schedule),
    write_allocation(Schedule, 'allocate.pro'),
    gantt(Schedule, [style(book), processors(Processors)]).

%!  bestfirst_schedule(+Problem, +Processors, +Info, -Schedule) is det.
%
%   Schedules Problem on Processors processors as the book's program
%   does (see the module header), with Info as read_schedule_in/4 gives
%   it: chains(Chains), lists of task names that run back to back,
%   time_bound(Bound) and classes(Classes); a missing one means no
%   chains, no bound and no classes.  Schedule is the schedule(Length,
%   LowerBound, Status, Slots) of library(proloop/schedule) that the
%   allocation found gives with the real times, its bound and status for
%   the real times too.
%
%   @error domain_error(time_bound_at_least(Shortest), Bound) when the
%   shortest schedule in class times, Shortest long, exceeds the bound.
%   @error domain_error(chain, []) for an empty chain,
%   existence_error(task, Name) for a chain member that is not a
%   task of Problem, permission_error(chain, task, Name) for a task in
%   two chains or twice in one, existence_error(class, Unit-Time) for a
%   task(Name) or chain(Names) that no class takes.

bestfirst_schedule(Problem, Processors, Info, Schedule) :-
    must_be_processors(Processors),
    must_be(list, Info),
    info(Info, chains(Chains), []),
    info(Info, time_bound(Bound), 0),
    info(Info, classes(Classes), []),
    must_be(list(list), Chains),
    must_be(nonneg, Bound),
    must_be(list, Classes),
    problem_graph(Problem, _),
    Problem = problem(Tasks, Precs),
    check_chains(Chains, Tasks),
    search_problem(Tasks, Precs, Chains, Classes, Search),
    schedule(Search, Processors, Planned,
             [algorithm(best_first), time_limit(infinite)]),
    Planned = schedule(Length, _, _, Slots),
    (   Bound =:= 0
    ->  true
    ;   Length =< Bound
    ->  true
    ;   domain_error(time_bound_at_least(Length), Bound)
    ),
    foldl(slot_facts(Chains), Slots, Allocation, []),
    check_allocation(Problem, Allocation, Schedule).

info(Info, Option, Default) :-
    (   memberchk(Option, Info)
    ->  true
    ;   arg(1, Option, Default)
    ).

check_chains(Chains, Tasks) :-
    (   memberchk([], Chains)
    ->  domain_error(chain, [])
    ;   true
    ),
    append(Chains, Members),
    forall(member(Name, Members),
           (   memberchk(task(Name, _), Tasks)
           ->  true
           ;   existence_error(task, Name)
           )),
    msort(Members, Sorted),
    (   append(_, [Name, Name|_], Sorted)
    ->  permission_error(chain, task, Name)
    ;   true
    ).

%   search_problem(+Tasks, +Precs, +Chains, +Classes, -Search): the
%   problem the search sees.  A chain becomes one task named after its
%   last task, as the listing names it, at that task's place; the
%   precedences go over to the chains, and those inside a chain vanish.

search_problem(Tasks, Precs, Chains, Classes, problem(SearchTasks, SearchPrecs)) :-
    convlist(search_task(Tasks, Chains, Classes), Tasks, SearchTasks),
    findall(prec(A, B),
            ( member(prec(A0, B0), Precs),
              unit_name(Chains, A0, A),
              unit_name(Chains, B0, B),
              A \== B ),
            SearchPrecs0),
    list_to_set(SearchPrecs0, SearchPrecs).

search_task(Tasks, Chains, Classes, task(Name, Time), task(Name, ClassTime)) :-
    (   member(Chain, Chains), memberchk(Name, Chain)
    ->  last(Chain, Name),
        foldl(add_time(Tasks), Chain, 0, Total),
        classified(Classes, chain(Chain), Total, ClassTime)
    ;   classified(Classes, task(Name), Time, ClassTime)
    ).

add_time(Tasks, Name, T0, T) :-
    memberchk(task(Name, D), Tasks),
    T is T0 + D.

classified(Classes, Unit, Time, ClassTime) :-
    (   class_time(Classes, Time, ClassTime)
    ->  true
    ;   existence_error(class, Unit-Time)
    ).

unit_name(Chains, Name, Unit) :-
    (   member(Chain, Chains), memberchk(Name, Chain)
    ->  last(Chain, Unit)
    ;   Unit = Name
    ).

%   slot_facts(+Chains, +Slot)// gives the at/2 facts of a planned slot,
%   a chain's as its tasks in chain order.  The slots of schedule/4 come
%   processor by processor in the order the processor runs them, so the
%   facts do too.

slot_facts(Chains, slot(Name, P, _, _), Facts0, Facts) :-
    (   member(Chain, Chains), last(Chain, Name)
    ->  foldl(at_fact(P), Chain, Facts0, Facts)
    ;   Facts0 = [at(Name, P)|Facts]
    ).

at_fact(P, Name, [at(Name, P)|Facts], Facts).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

:- multifile prolog:error_message//1.

prolog:error_message(domain_error(time_bound_at_least(Shortest), Bound)) -->
    [ 'No schedule meets the time bound ~w: the shortest, in class times, \c
       takes ~w'-[Bound, Shortest] ].
