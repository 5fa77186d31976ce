/*  Plan and schedule: a goal becomes robot tasks, a schedule and a run.

    swipl examples/plan_and_schedule.pl                 (pack installed)
    swipl -p library=prolog examples/plan_and_schedule.pl

    Two RV-M1 arms face each other across two tables, north and south,
    that both of them reach.  On the north table lies a stack a-b-c (a at
    the bottom), on the south table the workpieces d, e, f and h side by
    side.  The goal says only what the tables should hold at the end:

        stack(north_table, [b, c])     b on the table, c on top of it
        stack(south_table, [d, e, f])  a tower of three on d
        on(h, c)                       and h on top of c

    A planning instance (library(proloop/classes/planning)) derives the
    robot tasks from the goal and the world model: which workpieces must
    move and in which order.  c lies on b, so it must make way before b
    can move, but it is to end up on b again: it goes aside first
    (task c_aside) and back when b is in place.  e goes on d before f
    goes on e, and h on c last.  The robots estimate the time of each
    task from their kinematics; the planner schedules the tasks on the
    two robots, prints the Gantt chart and the allocation, and the
    robots carry the plan out in the simulated cell, each on its own
    thread, each task waiting for its predecessors whichever robot did
    them.  Each table and the space between them are critical regions,
    so the arms never meet; the run shows what the waits for them cost.

    It writes out/plan_and_schedule_plan.svg, out/plan_and_schedule_run.svg
    (the Gantt charts), out/plan_and_schedule_cell.svg and the allocation
    out/plan_and_schedule.pro, and exits 0 when the tables hold what the
    goal says and no collision happened.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(proloop/gantt)).
:- use_module(library(lists)).
:- use_module(library(apply)).

:- initialization(main, main).

%   The workpieces, added to the shipped two-table cell
%   (cell_two_tables_description/1).
workpieces([ workpiece(a, [at(225, 160, 95)]),
             workpiece(b, [at(225, 160, 125)]),
             workpiece(c, [at(225, 160, 155)]),
             workpiece(d, [at(225, -210, 95)]),
             workpiece(e, [at(275, -210, 95)]),
             workpiece(f, [at(225, -160, 95)]),
             workpiece(h, [at(275, -160, 95)]) ]).

%   What lies on what at the start, for the world model.
lies_on(a, north_table).
lies_on(b, a).
lies_on(c, b).
lies_on(d, south_table).
lies_on(e, south_table).
lies_on(f, south_table).
lies_on(h, south_table).

goal([ stack(north_table, [b, c]),
       stack(south_table, [d, e, f]),
       on(h, c) ]).

%   Where each arm waits between its tasks: tucked in, facing the other
%   arm, out of every region.
rest(robot1, point(130, 0, 340)).
rest(robot2, point(370, 0, 340)).

main :-
    set_prolog_flag(proloop_timeout, 60),   % a stuck arm is an error, not a hang
    cell_two_tables_description(Tables),
    workpieces(Workpieces),
    append(Tables, Workpieces, Description),
    cell_open(Description, Cell, [mode(fast)]),
    connect_cell_ports(Cell, _),
    set_up_robots,
    set_up_models(Cell),
    goal(Goal),
    format("Goal: ~q~n~n", [Goal]),
    planning :: create(planner, none),
    planner :: [ set_val(robots, [robot1, robot2]),
                 set_val(aside, north_table),
                 plan(Goal, Plan) ],
    report_plan(Goal, Plan),
    planner :: execute(Plan, Run),
    planner :: run_schedule(Plan, Run, RunSchedule),
    report_run(Run, RunSchedule),
    cell_svg(Cell, 'out/plan_and_schedule_cell.svg'),
    format("Wrote out/plan_and_schedule_plan.svg, out/plan_and_schedule_run.svg, \c
            out/plan_and_schedule_cell.svg and out/plan_and_schedule.pro~n"),
    check_outcome(Cell, Right),
    cell_close(Cell),
    (   Right == true
    ->  true
    ;   halt(1)
    ).

set_up_robots :-
    rv_m1 :: create(robot1, 1),
    rv_m1 :: create(robot2, 2),
    forall(rest(Robot, Point),
           Robot :: [speed(9), set_val(rest, Point), move(Point)]).

set_up_models(Cell) :-
    forall(member(Table, [north_table, south_table]),
           ( (table) :: create(Table, none),
             Table :: from_cell(Cell, Table) )),
    forall(lies_on(W, _),
           ( workpiece :: create(W, none),
             W :: from_cell(Cell, W) )),
    forall(lies_on(W, Holder),
           Holder :: put(W)).

report_plan(Goal, Plan) :-
    Plan = plan(problem(Tasks, Precedences), Schedule, _),
    length(Tasks, Count),
    format("~d robot tasks, in the order of the plan (times in tenths of a second):~n",
           [Count]),
    planner :: tasks(Goal, Jobs, _),
    Schedule = schedule(_, _, _, Slots),
    findall(Start-Name, member(slot(Name, _, Start, _), Slots), Starts),
    keysort(Starts, InOrder),
    forall(member(_-Name, InOrder),
           ( memberchk(job(Name, Action), Jobs),
             memberchk(task(Name, Time), Tasks),
             findall(B, member(prec(B, Name), Precedences), Before),
             format("  ~w~t~10|~w~t~40|~t~d~45|  after ~w~n", [Name, Action, Time, Before]) )),
    format("~nThe plan:~n"),
    gantt(Schedule, [width(78), row_names([robot1, robot2])]),
    planner :: allocation(Plan, Allocation),
    format("Allocation: ~q~n", [Allocation]),
    gantt_svg(Schedule, 'out/plan_and_schedule_plan.svg', [row_names([robot1, robot2])]),
    write_allocation(Schedule, 'out/plan_and_schedule.pro').

report_run(run(Seconds, Done), RunSchedule) :-
    format("~nThe run in the simulated cell:~n"),
    forall(member(done(Task, Robot, Start, End), Done),
           format("  ~t~2f~8| - ~t~2f~16| s  ~w ~w~n", [Start, End, Robot, Task])),
    gantt(RunSchedule, [width(78), row_names([robot1, robot2])]),
    gantt_svg(RunSchedule, 'out/plan_and_schedule_run.svg', [row_names([robot1, robot2])]),
    format("Run took ~2f s of simulated time~n", [Seconds]),
    robot1 :: get_val(section_waits, W1),
    robot2 :: get_val(section_waits, W2),
    format("Waits for a critical section: robot1 ~d, robot2 ~d~n", [W1, W2]).

%   The cell, not the model, is the judge: every goal must hold for the
%   workpieces' real positions.
check_outcome(Cell, Right) :-
    cell_events(Cell, Events),
    include(collision, Events, Collisions),
    cell_workpieces(Cell, Positions),
    goal(Goal),
    planner :: goal_relation(Goal, Pairs),
    partition(holds(Cell, Positions), Pairs, _, Failed),
    length(Collisions, CollisionCount),
    format("Collisions: ~d; goals not met: ~q~n", [CollisionCount, Failed]),
    (   CollisionCount =:= 0, Failed == []
    ->  Right = true,
        format("The tables hold what the goal says~n")
    ;   Right = false,
        format("The goal is not reached~n")
    ).

collision(event(_, collision(_, _, _))).

holds(_Cell, Positions, W-Below) :-
    memberchk(workpiece(W, _, point(X, Y, Z), free), Positions),
    memberchk(workpiece(Below, _, point(BX, BY, BZ), free), Positions),
    !,
    abs(X - BX) < 10, abs(Y - BY) < 10,
    abs(Z - BZ - 30) < 5.
holds(Cell, Positions, W-Table) :-
    memberchk(workpiece(W, _, point(X, Y, Z), free), Positions),
    cell_description(Cell, Description),
    memberchk(table(Table, box(X1, Y1, _, X2, Y2, Top)), Description),
    X >= min(X1, X2), X =< max(X1, X2),
    Y >= min(Y1, Y2), Y =< max(Y1, Y2),
    abs(Z - Top - 15) < 5.
