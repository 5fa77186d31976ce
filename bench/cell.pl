/*  Benchmark of the simulated working cell.

    make bench        or        swipl -O -p library=prolog bench/cell.pl

    1. Cost of one simulation step (10 ms of simulated time) against the
       number of moving arms (1, 2, 4) and of workpieces riding conveyors
       (0, 10, 100), with each arm driven by its own thread.
    2. Round trip of cell_command/4 from Prolog for commands that take no
       simulated time, against a plain predicate call and cell_time/2.
    3. Simulated seconds per wall second of a two-arm pick-and-place loop,
       each arm driven by plain cell_command/4 calls from its own thread
       (attached with cell_attach/1).

    All runs are in fast mode; wall-clock figures, best of three runs.
    Prints a table and writes out/bench/cell.txt and out/bench/cell.svg.
*/

:- use_module(library(proloop/cell)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(lib/bench_report).

:- initialization(main, main).

step_seconds(10).               % simulated seconds per step measurement
round_trips(20000).
pick_and_place_cycles(30).
repetitions(3).

main :-
    format(user_error, "cell benchmark (fast mode)~n", []),
    findall(step(Arms, Pieces, Us),
            ( member(Arms-Pieces, [1-0, 1-10, 1-100, 2-0, 2-10, 2-100, 4-0, 4-10, 4-100]),
              step_cost(Arms, Pieces, Us) ),
            Steps),
    round_trip_costs(Trips),
    pick_and_place(Loop),
    print_report('out/bench/cell.txt', report(Steps, Trips, Loop)),
    chart('out/bench/cell.svg', Steps, Trips),
    format("~nWrote out/bench/cell.txt and out/bench/cell.svg~n").


		 /*******************************
		 *          STEP COST           *
		 *******************************/

%   Arms 1500 mm apart so that they never meet; workpieces in rows on
%   belts, 60 mm apart, all riding while the arms turn.

step_description(Arms, Pieces, Description) :-
    numlist(1, Arms, As),
    maplist([I, arm(Name, [base(X, 0, 0)])]>>( format(atom(Name), "arm~d", [I]),
                                               X is (I - 1)*1500 ),
            As, ArmItems),
    Belts = [ conveyor(belt1, [from(-500, 800), to(6000, 800), speed(100)]),
              conveyor(belt2, [from(-500, 1000), to(6000, 1000), speed(100)]) ],
    (   Pieces =:= 0
    ->  PieceItems = []
    ;   numlist(1, Pieces, Ps),
        maplist(belt_piece, Ps, PieceItems)
    ),
    append([ArmItems, Belts, PieceItems], Description).

belt_piece(I, workpiece(Name, [at(X, Y, 116)])) :-
    format(atom(Name), "p~d", [I]),
    Row is I mod 2,
    Y is 800 + 200*Row,
    X is -400 + 60*(I // 2).

step_cost(Arms, Pieces, Microseconds) :-
    step_description(Arms, Pieces, Description),
    step_seconds(Seconds),
    repetitions(N),
    findall(Wall1, ( between(1, N, _), timed_turns(Description, Seconds, Wall1) ), Walls),
    min_list(Walls, Wall),
    Microseconds is Wall / (Seconds / 0.01) * 1.0e6,
    format(user_error, "  step: ~d arms, ~d workpieces: ~1f us~n", [Arms, Pieces, Microseconds]).

%   Each arm's thread turns its waist slowly (12 degrees/s) for longer than
%   the measurement; the main thread lets the simulated time pass.
timed_turns(Description, Seconds, Wall) :-
    setup_call_cleanup(
        cell_open(Description, Cell, []),
        turns(Cell, Seconds, Wall),
        catch(cell_close(Cell), error(existence_error(cell, _), _), true)).

turns(Cell, Seconds, Wall) :-
    cell_arms(Cell, Arms),
    cell_wait(Cell, 0.2),          % let the workpieces settle on the belts
    thread_self(Me),
    maplist(start_turn(Cell, Me), Arms, Threads),
    forall(member(_, Arms), thread_get_message(ready)),
    best_time(cell_wait(Cell, Seconds), 1, Wall),
    cell_close(Cell),
    maplist(thread_join, Threads).


start_turn(Cell, Main, Arm, Thread) :-
    thread_create(turn(Cell, Main, Arm), Thread, []).

turn(Cell, Main, Arm) :-
    cell_command(Cell, Arm, "SP 0", _),
    thread_send_message(Main, ready),
    catch(cell_command(Cell, Arm, "MJ 120,0,0,0,0", _), error(existence_error(cell, _), _), true).


		 /*******************************
		 *          ROUND TRIP          *
		 *******************************/

round_trip_costs([ trip('plain predicate call', Plain),
                   trip('cell_time/2', Time),
                   trip('cell_command/4 "WH"', Where),
                   trip('cell_command/4 "SP 5"', Speed),
                   trip('cell_command/4 "ER"', Error) ]) :-
    round_trips(N),
    setup_call_cleanup(
        cell_open(default, Cell, []),
        ( per_call(N, plain_call(Cell), Plain),
          per_call(N, cell_time(Cell, _), Time),
          per_call(N, cell_command(Cell, arm1, "WH", _), Where),
          per_call(N, cell_command(Cell, arm1, "SP 5", _), Speed),
          per_call(N, cell_command(Cell, arm1, "ER", _), Error) ),
        cell_close(Cell)).

plain_call(_).

per_call(N, Goal, Microseconds) :-
    repetitions(Runs),
    best_time(forall(between(1, N, _), Goal), Runs, Wall),
    Microseconds is Wall / N * 1.0e6,
    format(user_error, "  round trip: ~q: ~2f us~n", [Goal, Microseconds]).


		 /*******************************
		 *        PICK AND PLACE        *
		 *******************************/

%   The default cell with a second pair of tables for arm2; arm1 shuttles
%   w1 between the magazine and its table, arm2 shuttles w9 between its
%   two tables, both at top speed.
pick_and_place_description(Description) :-
    cell_default_description(Default),
    append(Default,
           [ table(t2a, box(450, -250, 0, 550, -150, 100)),
             table(t2b, box(450, 150, 0, 550, 250, 100)),
             workpiece(w9, [at(500, -200, 115)])
           ],
           Description).

shuttle(arm1, point(-200, 250, 115), point(175, 275, 115)).
shuttle(arm2, point(500, -200, 115), point(500, 200, 115)).

pick_and_place(loop(Simulated, Wall, Commands, Grips, Collisions)) :-
    pick_and_place_description(Description),
    pick_and_place_cycles(Cycles),
    setup_call_cleanup(
        cell_open(Description, Cell, []),
        ( best_time(run_shuttles(Cell, Cycles), 1, Wall),
          cell_time(Cell, Simulated),
          cell_events(Cell, Events) ),
        cell_close(Cell)),
    include([event(_, finished(_, _, _))]>>true, Events, Finished),
    length(Finished, Commands),
    include([event(_, gripped(_, _))]>>true, Events, Gripped),
    length(Gripped, Grips),
    include([event(_, collision(_, _, _))]>>true, Events, Hits),
    length(Hits, Collisions),
    format(user_error, "  pick and place: ~2f simulated s in ~3f wall s~n", [Simulated, Wall]).

%   Both threads attach before either moves, so that neither arm's motions
%   run ahead in simulated time while the other thread computes.
run_shuttles(Cell, Cycles) :-
    thread_self(Me),
    message_queue_create(Go),
    maplist(start_shuttle(Cell, Cycles, Me, Go), [arm1, arm2], Threads),
    thread_get_message(attached),
    thread_get_message(attached),
    thread_send_message(Go, go),
    thread_send_message(Go, go),
    maplist([Id]>>( thread_join(Id, Status), must_be(oneof([true]), Status) ), Threads),
    message_queue_destroy(Go).

start_shuttle(Cell, Cycles, Main, Go, Arm, Thread) :-
    thread_create(shuttle_arm(Cell, Arm, Cycles, Main, Go), Thread, []).

shuttle_arm(Cell, Arm, Cycles, Main, Go) :-
    cell_attach(Cell),
    thread_send_message(Main, attached),
    thread_get_message(Go, go),
    shuttle(Arm, A, B),
    define(Cell, Arm, 1, A, 45),
    define(Cell, Arm, 2, A, 0),
    define(Cell, Arm, 3, B, 45),
    define(Cell, Arm, 4, B, 1),
    define(Cell, Arm, 5, B, 0),
    define(Cell, Arm, 6, A, 1),
    commands(Cell, Arm, ["SP 9", "GO"]),
    forall(between(1, Cycles, _),
           commands(Cell, Arm, [ "MO 1", "MS 2", "GC", "MS 1", "MO 3", "MS 4", "GO", "MS 3",
                                 "MS 5", "GC", "MS 3", "MO 1", "MS 6", "GO", "MS 1" ])),
    cell_command(Cell, Arm, "ER", State),
    cell_detach(Cell),
    must_be(oneof(["0"]), State).

define(Cell, Arm, N, Point, Lift) :-
    cell_to_arm(Cell, Arm, Point, point(X, Y, Z0)),
    Z is Z0 + Lift,
    format(string(Command), "PD ~d,~1f,~1f,~1f,-90,0", [N, X, Y, Z]),
    cell_command(Cell, Arm, Command, _).

commands(Cell, Arm, Commands) :-
    forall(member(Command, Commands), cell_command(Cell, Arm, Command, _)).


		 /*******************************
		 *            REPORT            *
		 *******************************/

report(Steps, Trips, loop(Simulated, Wall, Commands, Grips, Collisions)) :-
    memberchk(step(1, 0, Base), Steps),
    format("Simulation step (10 ms simulated), wall-clock us per step~n"),
    format("~w~t~8|~w~t~22|~t~w~34|~t~w~52|~n", [arms, workpieces, 'us/step', 'vs 1 arm, none']),
    format("~`-t~52|~n"),
    forall(member(step(A, P, Us), Steps),
           ( Ratio is Us / Base,
             format("~d~t~8|~d~t~22|~t~1f~34|~t~2fx~52|~n", [A, P, Us, Ratio]) )),
    format("~nRound trip from Prolog, us per call~n"),
    memberchk(trip(_, Plain), Trips),
    format("~w~t~34|~t~w~46|~t~w~58|~n", [call, 'us/call', 'vs plain']),
    format("~`-t~58|~n"),
    forall(member(trip(Label, Us), Trips),
           ( Ratio is Us / Plain,
             format("~w~t~34|~t~2f~46|~t~0fx~58|~n", [Label, Us, Ratio]) )),
    Speed is Simulated / Wall,
    format("~nTwo-arm pick and place, one thread per arm, plain cell_command/4~n"),
    format("simulated ~2f s in ~3f s wall: ~0fx real time~n", [Simulated, Wall, Speed]),
    format("~d commands executed, ~d workpieces gripped, ~d collisions~n", [Commands, Grips, Collisions]),
    (   Speed >= 100
    ->  Verdict = met
    ;   Verdict = 'not met'
    ),
    format("target: >= 100x real time: ~0fx (~w)~n", [Speed, Verdict]).

%   Bars of the step cost per case, then the round trips, on a linear
%   axis, which shows what a call costs against a step.
chart(File, Steps, Trips) :-
    maplist([step(A, P, Us), bar(Label, Us, us, '#2b7bb9')]>>
                format(atom(Label), "step, ~d arms, ~d workpieces", [A, P]),
            Steps, StepBars),
    maplist([trip(L, Us), bar(L, Us, us, '#c0504d')]>>true, Trips, TripBars),
    append(StepBars, TripBars, Bars),
    svg_bar_chart(File, 'Cell: wall-clock microseconds per simulation step and per call',
                  Bars, linear).
