/*  Benchmark of the planning class: plans against runs, one robot against two.

    make bench        or        swipl -O -p library=prolog bench/planning.pl

    Three jobs in the shipped two-table cell (cell_two_tables_description/1,
    the cell of examples/plan_and_schedule.pl):

      - example:  the example's goal (two stacks built, one moved aside and
                  back, one workpiece across), 6 tasks;
      - reverse:  four towers of two turned upside down, each on its own
                  table, 8 tasks that keep to one table;
      - across:   two towers of two turned upside down onto the other table,
                  4 tasks that all cross between the tables.

    Each job is planned for one robot and for two, and then run in the
    simulated cell (fast mode).  Reported per job and robot count: the
    number of tasks, the planned length, the simulated run time and its
    ratio to the plan, the waits for critical sections, and the wall time
    of planning (deriving, estimating and scheduling; best of three);
    then the speed-up of two robots over one, planned and run.
    Prints a table and writes out/bench/planning.txt and
    out/bench/planning.svg.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(aggregate)).
:- use_module(lib/bench_report).

:- initialization(main, main).

%   job(Name, Towers, Goal): Towers are Table-Spot-[Bottom, ..., Top],
%   Spot the index of a grid spot of the table (0..3).
job(example, [ north_table-0-[a, b, c], south_table-0-[d], south_table-1-[e], south_table-2-[f], south_table-3-[h] ],
             [ stack(north_table, [b, c]), stack(south_table, [d, e, f]), on(h, c) ]).
job(reverse, [ north_table-0-[a, b], north_table-1-[c, d], south_table-0-[e, f],
               south_table-1-[g, h] ],
             [ stack(north_table, [b, a]), stack(north_table, [d, c]),
               stack(south_table, [f, e]), stack(south_table, [h, g]) ]).
job(across,  [ north_table-0-[a, b], south_table-0-[e, f] ],
             [ stack(south_table, [b, a]), stack(north_table, [f, e]) ]).

rest(robot1, point(130, 0, 340)).
rest(robot2, point(370, 0, 340)).

main :-
    set_prolog_flag(proloop_timeout, 60),
    format(user_error, "planning benchmark~n", []),
    findall(Row, ( job(Job, _, _), member(Count, [1, 2]), measure(Job, Count, Row) ), Rows),
    print_report('out/bench/planning.txt', report(Rows)),
    chart(Rows),
    format("~nWrote out/bench/planning.txt and out/bench/planning.svg~n").

%   measure(+Job, +Robots, -Row): in a cell set up for Job, times the
%   planning alone for the first Robots robots, then runs the plan once.
measure(Job, Count, row(Job, Count, Tasks, Length, Seconds, Waits, PlanWall)) :-
    format(user_error, "  ~w, ~d robot(s)~n", [Job, Count]),
    setup_call_cleanup(set_up(Job, Count, Cell),
                       plan_and_run(Job, Tasks, Length, Seconds, Waits, PlanWall),
                       tear_down(Cell)).

plan_and_run(Job, Tasks, Length, Seconds, Waits, PlanWall) :-
    job(Job, _, Goal),
    best_time(planner :: plan(Goal, _), 3, PlanWall),
    planner :: [plan(Goal, Plan), execute(Plan, run(Seconds, _))],
    Plan = plan(problem(TaskList, _), schedule(Length, _, _, _), _),
    length(TaskList, Tasks),
    aggregate_all(sum(W), ( rest(Robot, _), Robot :: get_val(section_waits, W) ), Waits).

set_up(Job, Count, Cell) :-
    forall(between(1, 4, Port), disconnect_port(Port)),
    job(Job, Towers, _),
    cell_two_tables_description(Layout),
    foldl(tower_items, Towers, Items, []),
    append(Layout, Items, Description),
    cell_open(Description, Cell, [mode(fast)]),
    connect_cell_ports(Cell, _),
    rv_m1 :: create(robot1, 1),
    rv_m1 :: create(robot2, 2),
    forall(rest(Robot, Point), Robot :: [speed(9), set_val(rest, Point), move(Point)]),
    forall(member(Table, [north_table, south_table]),
           ( (table) :: create(Table, none), Table :: from_cell(Cell, Table) )),
    forall(member(Table-_-Tower, Towers), model_tower(Cell, Table, Tower)),
    length(Robots, Count),
    append(Robots, _, [robot1, robot2]),
    planning :: create(planner, none),
    planner :: [set_val(robots, Robots), set_val(aside, north_table)].

tear_down(Cell) :-
    forall(( instance_of(Object, Class),
             memberchk(Class, [workpiece, table, planning, rv_m1]) ),
           catch(Object :: destroy, _, true)),
    forall(between(1, 4, Port), disconnect_port(Port)),
    cell_close(Cell).

%   The spots of the tables' 50 mm grids (2 x 2), as table/1 lays them.
spot(north_table, 0, 225, 160).
spot(north_table, 1, 275, 160).
spot(north_table, 2, 225, 210).
spot(north_table, 3, 275, 210).
spot(south_table, 0, 225, -210).
spot(south_table, 1, 275, -210).
spot(south_table, 2, 225, -160).
spot(south_table, 3, 275, -160).

tower_items(Table-Spot-Tower, Items, Rest) :-
    spot(Table, Spot, X, Y),
    foldl(level_item(X, Y), Tower, Items-95, Rest-_).

level_item(X, Y, W, [workpiece(W, [at(X, Y, Z)])|Items]-Z, Items-Z1) :-
    Z1 is Z + 30.

model_tower(Cell, Table, Tower) :-
    foldl(model_level(Cell), Tower, Table, _).

model_level(Cell, W, Below, W) :-
    workpiece :: create(W, none),
    W :: from_cell(Cell, W),
    Below :: put(W).

report(Rows) :-
    format("Planning: plans and runs in the two-table cell (fast mode)~n~n"),
    format("~w~t~10|~w~t~18|~w~t~25|~w~t~37|~w~t~48|~w~t~57|~w~t~64|~w~n",
           [job, robots, tasks, 'plan (s)', 'run (s)', 'run/plan', waits, 'planning (ms)']),
    forall(member(row(Job, Count, Tasks, Length, Seconds, Waits, Wall), Rows),
           ( Plan is Length / 10,
             Ratio is Seconds / Plan,
             Ms is Wall * 1000,
             format("~w~t~10|~d~t~18|~d~t~25|~1f~t~37|~2f~t~48|~2f~t~57|~d~t~64|~1f~n",
                    [Job, Count, Tasks, Plan, Seconds, Ratio, Waits, Ms]) )),
    format("~nTwo robots against one:~n"),
    forall(job(Job, _, _),
           ( memberchk(row(Job, 1, _, L1, S1, _, _), Rows),
             memberchk(row(Job, 2, _, L2, S2, _, _), Rows),
             PlanGain is L1 / L2,
             RunGain is S1 / S2,
             format("  ~w~t~12|plan ~2fx, run ~2fx faster~n", [Job, PlanGain, RunGain]) )).

chart(Rows) :-
    findall(Bar,
            ( member(row(Job, Count, _, Length, Seconds, _, _), Rows),
              member(Kind-Value, [plan-Length, run-Seconds]),
              bar_value(Kind, Value, V),
              format(atom(Label), "~w, ~d robot(s), ~w", [Job, Count, Kind]),
              bar_colour(Kind, Colour),
              Bar = bar(Label, V, s, Colour) ),
            Bars),
    svg_bar_chart('out/bench/planning.svg', 'Plan and run length (s)', Bars, linear).

bar_colour(plan, '#4c78a8').
bar_colour(run, '#f58518').

bar_value(plan, Units, Seconds) :- Seconds is Units / 10.
bar_value(run, Seconds, Seconds).
