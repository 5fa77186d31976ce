/*  Planning: the book's `planning` branch of the class hierarchy.
*/

:- module(proloop_planning, []).
:- use_module(library(proloop)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(ordsets)).
:- use_module(library(aggregate)).
:- use_module(library(proloop/cell), [must_be_cell_point/1]).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/task_graph), [problem_graph/2]).

/** <module> The planning class: from a goal to an allocation of robot tasks

A `planning` instance turns a goal into work for a group of robots.  The
goal says what the world should look like, not how to get there; the
planner reads the world model (library(proloop/classes/environment_model))
to derive the robot tasks and their precedence, asks the robots for the
time of each task, schedules the tasks over the robots as identical
processors (library(proloop/schedule)) and returns the allocation.  It
can then carry the plan out, each robot on its own thread.

Variables: `robots` (the robot instances, processor 1 first), `aside`
(a model where workpieces that are in the way go; `none` if there is
none), `algorithm` and `time_limit` (passed to schedule/4; default
best_first and 2 s) and `unit` (the length of a time unit of the
schedule in seconds, default 0.1).

A goal is a list of

  - on(Workpiece, Target): Workpiece lies on Target, a model (a table, a
    bin, another workpiece: a stack) or a place point(X, Y, Z), the
    workpiece's centre in cell coordinates;
  - at(Workpiece, point(X, Y, Z)): the same for a place;
  - stack(Base, [W1, W2, ...]): W1 on Base, W2 on W1, and so on.

A place holds one workpiece (and what is stacked on it); a workpiece
within 15 mm of a place sideways and 20 mm up or down lies at it.

Workpieces are workpiece instances whose `holder` is the model they lie
on.  The tasks are the transfers (pick, place) the goal needs, one task
per workpiece that has to move, named after the workpiece:

  - a workpiece moves when its goal does not hold yet, when the
    workpiece below it moves, or when another workpiece is to be put
    where it lies (on top of a workpiece, or at a place);
  - a workpiece that lies on another one moves first (precedence), one
    that is to be put on a workpiece moves after everything in the way
    and after that workpiece's own move;
  - a workpiece in the way that has no goal goes to `aside`; one whose
    goal can only be reached after it has made way goes aside first
    (task `W_aside`) and to its goal later.

Messages:

  - goal_relation(+Goal, -Pairs): the goal checked and as a list of
    Workpiece-Target, stacks unfolded.
  - tasks(+Goal, -Jobs, -Precedences): the tasks, job(Task, Action)
    with Action transfer(Workpiece, Target), and their prec(A, B).
  - plan(+Goal, -Plan): derives, estimates and schedules; Plan is
    plan(Problem, Schedule, Assignment) with the scheduling problem, the
    schedule of library(proloop/schedule) in time units, and Assignment
    a list Robot-Jobs in robot order, Jobs the robot's
    job(Task, Action, Predecessors) in the order it runs them.
  - allocation(+Plan, -Allocation): at(Task, Robot) for every task,
    robot by robot in run order.
  - execute(+Plan, -Run): carries Plan out.  Each robot runs its jobs on
    its own thread (PAR_II `perform/2`, library(proloop/classes/robot)),
    starting a job when its predecessors are done, whichever robot did
    them.  Run is run(Seconds, Done), the time from the first start to
    the last end, with done(Task, Robot, Start, End) for every task
    (seconds from the start, as the robots' clocks tell).  A robot's
    error stops the run: the other robots finish their current job and
    the error is raised.
  - run_schedule(+Plan, +Run, -Schedule): Run as a schedule in time
    units, for gantt/1 and gantt_svg/2 next to the plan.

The task time is the largest of the robots' estimates (`estimate/2`),
rounded up to time units: the scheduler treats the robots as identical,
so every robot must be able to do every task.  A robot that cannot
raises an error naming the robot and the task.  The critical regions a
task holds (`transfer_regions/3`) are resources of the schedule: two
tasks that need a common region are not planned at the same time, as
they could not run at the same time.
*/

class(planning, object, [ robots = [], aside = none, algorithm = best_first,
                          time_limit = 2, unit = 0.1, done = [], failures = [] ]).

method(goal_relation(Goal, Wanted)) :-
    goal_relation(Goal, Wanted).

method(tasks(Goal, Jobs, Precedences)) :-
    goal_relation(Goal, Wanted),
    findall(W-H, ( instance_of(W, workpiece), lies_on(W, Wanted, H) ), Holders),
    moving(Wanted, Holders, Moving),
    get_val(aside, Aside),
    derive(Moving, Wanted, Holders, Aside, Jobs, Precedences).

method(plan(Goal, Plan)) :-
    self :: robots(Robots),
    self :: tasks(Goal, Jobs, Precedences),
    get_val(unit, Unit),
    must_be(number, Unit),
    (   Unit > 0
    ->  true
    ;   domain_error(positive_number, Unit)
    ),
    predicted_points(Jobs, Precedences, Points),
    maplist(task_time(Robots, Unit, Points), Jobs, Tasks),
    foldl(task_regions(Robots, Points), Jobs, Uses, []),
    Problem = problem(Tasks, Precedences),
    length(Robots, Count),
    get_val(algorithm, Algorithm),
    get_val(time_limit, Limit),
    schedule(Problem, Count, Schedule,
             [algorithm(Algorithm), time_limit(Limit), resources(Uses)]),
    assignment(Schedule, Robots, Jobs, Precedences, Assignment),
    Plan = plan(Problem, Schedule, Assignment).

method(robots(Robots)) :-
    get_val(robots, Robots),
    must_be(list, Robots),
    (   Robots == []
    ->  throw(error(existence_error(planning_robots, self), _))
    ;   true
    ),
    forall(member(Robot, Robots),
           (   atom(Robot), instance_of(Robot, robot)
           ->  true
           ;   type_error(robot_instance, Robot)
           )).

method(allocation(Plan, Allocation)) :-
    plan_assignment(Plan, Assignment),
    findall(at(Task, Robot),
            ( member(Robot-Jobs, Assignment), member(job(Task, _, _), Jobs) ),
            Allocation).

method(execute(Plan, Run)) :-
    plan_assignment(Plan, Assignment),
    exclusive(( set_val(done, []), set_val(failures, []) )),
    forall(member(Robot-Jobs, Assignment),
           Robot :<<: perform(Jobs, self)),
    catch(sync, SyncError, true),
    get_val(failures, Failures),
    (   last(Failures, failed(_, Error))
    ->  throw(Error)
    ;   nonvar(SyncError)
    ->  throw(SyncError)
    ;   true
    ),
    get_val(done, Done0),
    run_from_zero(Done0, Run).

method(run_schedule(Plan, run(_, Done), Schedule)) :-
    plan_assignment(Plan, Assignment),
    Plan = plan(_, schedule(_, Lower, _, _), _),
    get_val(unit, Unit),
    pairs_keys(Assignment, Robots),
    findall(slot(Task, P, S, E),
            ( member(done(Task, Robot, Start, End), Done),
              nth1(P, Robots, Robot),
              S is round(Start / Unit),
              E is max(S, round(End / Unit)) ),
            Slots0),
    predsort(by_processor_and_start, Slots0, Slots),
    foldl(latest_end, Slots, 0, Length),
    Schedule = schedule(Length, Lower, feasible, Slots).

%   The board of a run: robots report here what they have done, and ask
%   whether the predecessors of their next job are done.

method(completed(Task, Robot, Start, End)) :-
    exclusive(( get_val(done, Done),
                set_val(done, [done(Task, Robot, Start, End)|Done]) )).

method(failed(Task, Error)) :-
    exclusive(( get_val(failures, Failures),
                set_val(failures, [failed(Task, Error)|Failures]) )).

method(finished(Tasks)) :-
    get_val(done, Done),
    forall(member(Task, Tasks), memberchk(done(Task, _, _, _), Done)).

method(failure(Task)) :-
    get_val(failures, [failed(Task, _)|_]).


		 /*******************************
		 *             GOALS            *
		 *******************************/

%   goal_relation(+Goal, -Wanted): Wanted is the list W-Target of the
%   goal, checked: models only, one goal per workpiece, no stack that
%   ends on itself.

goal_relation(Goal, Wanted) :-
    must_be(list, Goal),
    foldl(goal_pairs, Goal, Wanted, []),
    pairs_keys(Wanted, Keys),
    msort(Keys, Sorted),
    (   append(_, [W, W|_], Sorted)
    ->  findall(on(W, T), member(W-T, Wanted), Conflict),
        domain_error(consistent_goal, Conflict)
    ;   select(W1-P1, Wanted, Others),
        P1 = point(_, _, _),
        member(W2-P2, Others),
        P2 = point(_, _, _),
        near(P1, P2)
    ->  domain_error(consistent_goal, [at(W1, P1), at(W2, P2)])
    ;   true
    ),
    forall(member(W-_, Wanted), goal_chain_ends(W, Wanted, [W])).

goal_pairs(Part, Pairs, Rest) :-
    (   var(Part)
    ->  instantiation_error(Part)
    ;   Part = on(W, T)
    ->  goal_objects(W, T),
        Pairs = [W-T|Rest]
    ;   Part = at(W, T)
    ->  must_be_cell_point(T),
        goal_objects(W, T),
        Pairs = [W-T|Rest]
    ;   Part = stack(Base, Workpieces)
    ->  must_be(list, Workpieces),
        stack_pairs(Workpieces, Base, Pairs, Rest)
    ;   domain_error(planning_goal, Part)
    ).

stack_pairs([], _, Pairs, Pairs).
stack_pairs([W|Ws], Below, [W-Below|Pairs], Rest) :-
    goal_objects(W, Below),
    stack_pairs(Ws, W, Pairs, Rest).

goal_objects(W, T) :-
    must_be(atom, W),
    (   instance_of(W, workpiece)
    ->  true
    ;   existence_error(workpiece, W)
    ),
    (   T = point(_, _, _)
    ->  must_be_cell_point(T)
    ;   must_be(atom, T),
        (   instance_of(T, environment_model)
        ->  true
        ;   existence_error(environment_model, T)
        )
    ).

goal_chain_ends(W, Wanted, Seen) :-
    (   memberchk(W-T, Wanted)
    ->  (   memberchk(T, Seen)
        ->  reverse([T|Seen], Cycle),
            domain_error(acyclic_goal, Cycle)
        ;   goal_chain_ends(T, Wanted, [T|Seen])
        )
    ;   true
    ).


		 /*******************************
		 *             TASKS            *
		 *******************************/

%   lies_on(+W, +Wanted, -Holder): what W lies on as far as the goal is
%   concerned: its holder, or the place of the goal it lies at.
lies_on(W, Wanted, Holder) :-
    W :: [get_val(holder, Holder0), get_val(at, At)],
    (   \+ instance_of(Holder0, workpiece),
        At = point(_, _, _),
        member(_-Place, Wanted),
        Place = point(_, _, _),
        near(At, Place)
    ->  Holder = Place
    ;   Holder = Holder0
    ).

%   A workpiece within 15 mm of a place, sideways, and 20 mm, up or down,
%   is at that place.
near(point(X1, Y1, Z1), point(X2, Y2, Z2)) :-
    abs(X1 - X2) < 15,
    abs(Y1 - Y2) < 15,
    abs(Z1 - Z2) < 20.

%   A workpiece and a place hold one workpiece on top.
holds_one(Target) :-
    (   Target = point(_, _, _)
    ->  true
    ;   instance_of(Target, workpiece)
    ).

%   moving(+Wanted, +Holders, -Moving): the workpieces that must move, as
%   a fixpoint of the rules in the module header.

moving(Wanted, Holders, Moving) :-
    findall(W, ( member(W-T, Wanted), \+ memberchk(W-T, Holders) ), Start),
    sort(Start, Moving0),
    moving_fixpoint(Moving0, Wanted, Holders, Moving).

moving_fixpoint(Moving0, Wanted, Holders, Moving) :-
    findall(X, ( member(X-V, Holders), \+ memberchk(X, Moving0),
                 must_make_way(X, V, Moving0, Wanted) ),
            New0),
    sort(New0, New),
    (   New == []
    ->  Moving = Moving0
    ;   ord_union(Moving0, New, Moving1),
        moving_fixpoint(Moving1, Wanted, Holders, Moving)
    ).

%   X lies on V and must make way: V is a workpiece that moves, or
%   another workpiece is to be put on the workpiece or at the place V.
must_make_way(_X, V, Moving, _Wanted) :-
    memberchk(V, Moving),
    !.
must_make_way(X, V, _Moving, Wanted) :-
    member(W-V, Wanted),
    W \== X,
    holds_one(V),
    !.

%   derive(+Moving, +Wanted, +Holders, +Aside, -Jobs, -Precedences) makes
%   a task per moving workpiece and splits one into `W_aside` and `W`
%   while the precedence graph has a cycle.

derive(Moving, Wanted, Holders, Aside, Jobs, Precedences) :-
    derive_split(Moving, Wanted, Holders, Aside, [], Jobs, Precedences).

derive_split(Moving, Wanted, Holders, Aside, Split, Jobs, Precedences) :-
    maplist(workpiece_jobs(Wanted, Aside, Split), Moving, JobLists),
    append(JobLists, Jobs0),
    findall(Edge, edge(Moving, Wanted, Holders, Split, Edge), Edges0),
    sort(Edges0, Edges),
    findall(prec(A, B), member(edge(_, A, B), Edges), Precs0),
    sort(Precs0, Precs),
    findall(task(Name, 0), member(job(Name, _), Jobs0), Tasks),
    catch(( problem_graph(problem(Tasks, Precs), _), Cycle = none ),
          error(domain_error(acyclic_precedence, Cycle0), _),
          Cycle = Cycle0),
    (   Cycle == none
    ->  Jobs = Jobs0,
        Precedences = Precs
    ;   cycle_breaker(Cycle, Edges, Wanted, Split, W)
    ->  require_aside(Aside, W),
        derive_split(Moving, Wanted, Holders, Aside, [W|Split], Jobs, Precedences)
    ;   domain_error(acyclic_precedence, Cycle)
    ).

workpiece_jobs(Wanted, Aside, Split, W, Jobs) :-
    (   memberchk(W-T, Wanted)
    ->  (   memberchk(W, Split)
        ->  aside_task(W, Name),
            Jobs = [job(Name, transfer(W, Aside)), job(W, transfer(W, T))]
        ;   Jobs = [job(W, transfer(W, T))]
        )
    ;   require_aside(Aside, W),
        Jobs = [job(W, transfer(W, Aside))]
    ).

require_aside(Aside, W) :-
    (   Aside == none
    ->  throw(error(existence_error(aside_model, W), _))
    ;   true
    ).

aside_task(W, Name) :-
    atom_concat(W, '_aside', Name).

%   lift_task(+W, +Split, -Task): the task that takes W from where it lies
%   now; put_task/2 the task that puts it where its goal wants it.
lift_task(W, Split, Task) :-
    (   memberchk(W, Split)
    ->  aside_task(W, Task)
    ;   Task = W
    ).

put_task(W, W).

%   edge(+Moving, +Wanted, +Holders, +Split, -Edge): Edge is
%   edge(Kind, A, B) with the task A before B; `clear` edges are those a
%   workpiece's lift makes, which an aside task can take over.
edge(Moving, _Wanted, Holders, Split, edge(clear(X), XT, VT)) :-
    member(X-V, Holders),                   % X lies on V, both move: X first
    memberchk(X, Moving),
    memberchk(V, Moving),
    lift_task(X, Split, XT),
    lift_task(V, Split, VT).
edge(Moving, Wanted, Holders, Split, edge(clear(X), XT, WT)) :-
    member(W-T, Wanted),                    % X lies where W is to go
    member(X-T, Holders),
    X \== W,
    holds_one(T),
    memberchk(X, Moving),
    memberchk(W, Moving),
    lift_task(X, Split, XT),
    put_task(W, WT).
edge(Moving, Wanted, _Holders, _Split, edge(base, TT, WT)) :-
    member(W-T, Wanted),                    % the base moves before the top
    memberchk(T, Moving),
    memberchk(W, Moving),
    put_task(T, TT),
    put_task(W, WT).
edge(Moving, Wanted, _Holders, Split, edge(aside, AT, W)) :-
    member(W, Split),
    memberchk(W, Moving),
    memberchk(W-_, Wanted),
    aside_task(W, AT).

%   A cycle is broken by sending one of its workpieces aside first: one
%   that has a goal, is not split yet and makes way for the next task on
%   the cycle.
cycle_breaker(Cycle, Edges, Wanted, Split, W) :-
    append(_, [A, B|_], Cycle),
    (   memberchk(edge(clear(W), A, B), Edges)
    ;   memberchk(edge(clear(W), B, A), Edges)
    ),
    memberchk(W-_, Wanted),
    \+ memberchk(W, Split),
    !.


		 /*******************************
		 *             TIMES            *
		 *******************************/

%   predicted_points(+Jobs, +Precedences, -Points): for every task
%   Task-from_to(From, To), where the workpiece is when the task starts
%   and where it is put, from the model and the tasks before it.  Targets
%   are models, asked for their drop point now; a workpiece target's
%   point is on top of where that workpiece will be (what lies on it now
%   is moved away first).

predicted_points(Jobs, Precedences, Points) :-
    topological_jobs(Jobs, Precedences, Ordered),
    foldl(predict_job, Ordered, []-[], _-Points).

topological_jobs(Jobs, Precedences, Ordered) :-
    (   select(job(Name, Action), Jobs, Rest),
        \+ ( member(prec(Before, Name), Precedences),
             memberchk(job(Before, _), Rest) )
    ->  Ordered = [job(Name, Action)|Ordered1],
        topological_jobs(Rest, Precedences, Ordered1)
    ;   Ordered = []
    ).

%   The state is Where-Points: Where the predicted position W-Point of
%   the workpieces moved so far.
predict_job(job(Name, transfer(W, Target)), Where0-Points0, Where-Points) :-
    (   memberchk(W-From0, Where0)
    ->  From = From0
    ;   W :: get_val(at, From),
        (   From = point(_, _, _)
        ->  true
        ;   throw(error(existence_error(workpiece_location, W), _))
        )
    ),
    target_point(Target, Where0, To),
    Where = [W-To|Where0],
    Points = [Name-from_to(From, To)|Points0].

target_point(point(X, Y, Z), _, point(X, Y, Z)) :-
    !.
target_point(Target, Where, point(X, Y, Z)) :-
    instance_of(Target, workpiece),
    !,
    (   memberchk(Target-point(X, Y, Z0), Where)
    ->  true
    ;   Target :: get_val(at, point(X, Y, Z0))
    ->  true
    ;   throw(error(existence_error(workpiece_location, Target), _))
    ),
    Target :: get_val(height, Height),
    Z is Z0 + Height + 1.
target_point(Target, _, Point) :-
    Target :: drop_point(Point).

task_time(Robots, Unit, Points, job(Name, Action), task(Name, Time)) :-
    memberchk(Name-from_to(From, To), Points),
    foldl(robot_estimate(Name, Action, From, To), Robots, 0, Seconds),
    Time is max(1, ceiling(Seconds / Unit - 1.0e-9)).

robot_estimate(Name, Action, From, To, Robot, S0, S) :-
    (   catch(Robot :: estimate(transfer(From, To), Seconds),
              error(domain_error(reachable_point, _), _), fail)
    ->  S is max(S0, Seconds)
    ;   throw(error(permission_error(perform, task(Name, Action), Robot),
                    context(_, 'the robot cannot reach the task\'s points')))
    ).


%   The regions a task holds are those any of the robots would hold for
%   it: two tasks that need one region cannot run at the same time.
task_regions(Robots, Points, job(Name, _), Uses, Rest) :-
    memberchk(Name-from_to(From, To), Points),
    findall(Region,
            ( member(Robot, Robots),
              Robot :: transfer_regions(From, To, Regions),
              member(Region, Regions) ),
            Regions0),
    sort(Regions0, Regions),
    (   Regions == []
    ->  Uses = Rest
    ;   Uses = [Name-Regions|Rest]
    ).


		 /*******************************
		 *          ASSIGNMENT          *
		 *******************************/

assignment(schedule(_, _, _, Slots), Robots, Jobs, Precedences, Assignment) :-
    findall(Robot-RobotJobs,
            ( nth1(P, Robots, Robot),
              findall(job(Task, Action, Before),
                      ( member(slot(Task, P, _, _), Slots),
                        memberchk(job(Task, Action), Jobs),
                        findall(B, member(prec(B, Task), Precedences), Before) ),
                      RobotJobs) ),
            Assignment).

plan_assignment(Plan, Assignment) :-
    (   nonvar(Plan),
        Plan = plan(_, _, Assignment),
        is_list(Assignment)
    ->  true
    ;   type_error(plan, Plan)
    ).

run_from_zero([], run(0, [])) :- !.
run_from_zero(Done0, run(Seconds, Done)) :-
    aggregate_all(min(S), member(done(_, _, S, _), Done0), Start),
    aggregate_all(max(E), member(done(_, _, _, E), Done0), End),
    Seconds is End - Start,
    findall(done(T, R, S1, E1),
            ( member(done(T, R, S0, E0), Done0),
              S1 is S0 - Start,
              E1 is E0 - Start ),
            Done1),
    sort(3, @=<, Done1, Done).

by_processor_and_start(Order, slot(T1, P1, S1, _), slot(T2, P2, S2, _)) :-
    compare(Order, P1-S1-T1, P2-S2-T2).

latest_end(slot(_, _, _, E), L0, L) :-
    L is max(L0, E).


:- multifile prolog:message//1.

% The formal terms name what only the planner has; an unbound formal of
% somebody else's must not be taken for one of them.
prolog:message(error(Formal, _)) -->
    { nonvar(Formal) },
    planning_problem(Formal).

planning_problem(existence_error(planning_robots, Planner)) -->
    [ 'planner ~q has no robots (set its `robots`)'-[Planner] ].
planning_problem(existence_error(aside_model, W)) -->
    [ '~q must make way, but the planner has no `aside` model to put it on'-[W] ].
planning_problem(domain_error(acyclic_goal, Cycle)) -->
    [ 'the goal stacks workpieces in a circle: ~q'-[Cycle] ].
planning_problem(domain_error(consistent_goal, Conflict)) -->
    [ 'the goal wants a workpiece in two places: ~q'-[Conflict] ].
planning_problem(permission_error(perform, task(Name, Action), Robot)) -->
    [ '~q cannot do task ~q (~q): a point is out of its reach'-[Robot, Name, Action] ].
