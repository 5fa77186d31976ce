/*  Tests of the class library (library(proloop/classes)) against the
    default simulated cell.
*/
:- module(test_classes, []).
:- use_module(library(plunit)).
:- use_module(lib/section_waits).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).

%   with_cell(-Cell, +Objects, :Goal) runs Goal with the default cell
%   open, its devices on ports 1 (arm1), 2 (arm2) and 3 (reader), and the
%   objects Class-Name-Port created; it removes all of that afterwards.
with_cell(Cell, Objects, Goal) :-
    setup_call_cleanup(( free_ports,
                         cell_open(default, Cell, [mode(fast)]),
                         connect_cell_ports(Cell, _),
                         maplist(create_object, Objects) ),
                       Goal,
                       ( maplist(destroy_object, Objects),
                         free_ports,
                         catch(cell_close(Cell), _, true) )).

with_objects(Objects, Goal) :-
    setup_call_cleanup(maplist(create_object, Objects),
                       Goal,
                       maplist(destroy_object, Objects)).

create_object(Class-Name-Port) :-
    Class :: create(Name, Port).

destroy_object(_-Name-_) :-
    catch(Name :: destroy, _, true).

free_ports :-
    forall(between(1, 4, Port), disconnect_port(Port)).

message_text(Term, Text) :-
    phrase('$messages':translate_message(Term), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

near(point(X1, Y1, Z1), point(X2, Y2, Z2)) :-
    abs(X1 - X2) =< 1.0,
    abs(Y1 - Y2) =< 1.0,
    abs(Z1 - Z2) =< 1.0.

:- begin_tests(environment_model).

test(hierarchy) :-
    forall(member(Class, [workpiece, conveyor, table, bin, magazine]),
           with_objects([Class-tc_model-none],
                        assertion(instance_of(tc_model, environment_model)))),
    with_objects([barcode_reader-tc_sensor-none, rv_m1-tc_robot-none,
                  planning-tc_planner-none],
                 ( assertion(instance_of(tc_sensor, sensor)),
                   assertion(instance_of(tc_robot, robot)),
                   assertion(a_kind_of(tc_planner, planning)) )).

test(from_cell_unknown_device, [throws(error(existence_error(cell_device, nowhere), _))]) :-
    with_cell(Cell, [bin-tc_bin-none], tc_bin :: from_cell(Cell, nowhere)).

test(from_cell_box, [Box == box(640.0, -390.0, 0.0, 760.0, -270.0, 80.0)]) :-
    with_cell(Cell, [bin-tc_bin-none],
              tc_bin :: [from_cell(Cell, bin_a), get_val(box, Box)]).

test(put_take_contents, [Contents == [tc_w2]]) :-
    with_objects([magazine-tc_mag-none, workpiece-tc_w1-none, workpiece-tc_w2-none],
                 ( tc_mag :: [put(tc_w1), put(tc_w2), put(tc_w1)],
                   tc_w1 :: get_val(holder, Holder),
                   assertion(Holder == tc_mag),
                   tc_mag :: next(First),
                   assertion(First == tc_w1),
                   tc_mag :: [take(tc_w1), contents(Contents)] )).

test(take_absent, [throws(error(existence_error(model_content, tc_w9), _))]) :-
    with_objects([magazine-tc_mag-none], tc_mag :: take(tc_w9)).

test(empty_magazine, [fail]) :-
    with_objects([magazine-tc_mag-none], tc_mag :: next(_)).

test(table_grid, [Points == [point(150, 250, 116), point(200, 250, 116),
                             point(150, 300, 116), point(200, 300, 116)]]) :-
    with_cell(Cell, [(table)-tc_table-none],
              ( tc_table :: from_cell(Cell, table),
                findall(P, ( member(W, [a, b, c, d]),
                             tc_table :: [drop_point(P), put(W)] ),
                        Points0),
                maplist([point(X, Y, Z), point(XI, YI, ZI)]>>
                            ( XI is round(X), YI is round(Y), ZI is round(Z) ),
                        Points0, Points),
                catch(tc_table :: drop_point(_), error(resource_error(table_space), _),
                      Full = true),
                assertion(Full == true) )).

test(table_reuses_a_freed_spot, [Again == First]) :-
    with_cell(Cell, [(table)-tc_table-none, workpiece-tc_w1-none, workpiece-tc_w2-none,
                     workpiece-tc_w3-none],
              ( tc_table :: from_cell(Cell, table),
                forall(member(W, [tc_w1, tc_w2]),
                       ( tc_table :: drop_point(P), tc_table :: put(W), W :: located(P) )),
                tc_w1 :: get_val(at, First),
                tc_table :: take(tc_w1),
                tc_w1 :: located(point(0, 0, 0)),
                tc_table :: drop_point(Again),
                tc_table :: drop_point(Again2),
                assertion(Again2 == Again),
                tc_table :: reserve(tc_w3, Reserved),
                assertion(Reserved == First),
                tc_table :: [drop_point(Next), contents(Contents)],
                assertion(Next \== First),
                assertion(Contents == [tc_w2, tc_w3]),
                tc_w3 :: get_val(holder, Holder),
                assertion(Holder == tc_table) )).

test(workpiece_drop_point_on_top, [Point == point(10, 20, 146)]) :-
    with_objects([workpiece-tc_w1-none],
                 tc_w1 :: [located(point(10, 20, 115)), drop_point(Point)]).

test(workpiece_drop_point_taken, [throws(error(resource_error(workpiece_top), _))]) :-
    with_objects([workpiece-tc_w1-none, workpiece-tc_w2-none],
                 tc_w1 :: [located(point(10, 20, 115)), put(tc_w2), drop_point(_)]).

test(table_spot_between_spots_is_taken, [Point == point(150, 300, 116)]) :-
    with_cell(Cell, [(table)-tc_table-none, workpiece-tc_w1-none],
              ( tc_table :: from_cell(Cell, table),
                tc_w1 :: located(point(175, 250, 115)),
                tc_table :: [put(tc_w1), drop_point(Point0)],
                Point0 = point(X, Y, Z),
                XI is round(X), YI is round(Y), ZI is round(Z),
                Point = point(XI, YI, ZI) )).

test(sections_left_when_a_later_one_times_out) :-
    critical_section(tc_za, []),
    critical_section(tc_zb, []),
    message_queue_create(Go),
    thread_create(( enter(tc_zb), thread_get_message(Go, go), leave(tc_zb) ), Holder),
    wait_until_held(tc_zb),
    current_prolog_flag(proloop_timeout, Timeout),
    with_objects([rv_m1-tc_arm-none],
                 setup_call_cleanup(set_prolog_flag(proloop_timeout, 0.3),
                                    catch(tc_arm :: enter_sections([tc_za, tc_zb]), E, true),
                                    set_prolog_flag(proloop_timeout, Timeout))),
    thread_send_message(Go, go),
    thread_join(Holder, true),
    message_queue_destroy(Go),
    assertion(E == time_limit_exceeded),
    critical_queue(tc_za, Free, _),
    assertion(Free == none).

test(workpiece_drop_point_unknown,
     [throws(error(existence_error(workpiece_location, tc_w1), _))]) :-
    with_objects([workpiece-tc_w1-none], tc_w1 :: drop_point(_)).

test(bin_accepts) :-
    with_objects([bin-tc_bin-none],
                 ( tc_bin :: set_val(codes, ['A', 'C']),
                   assertion(tc_bin :: accepts('C')),
                   assertion(\+ tc_bin :: accepts('B')) )).

test(conveyor) :-
    with_cell(Cell, [conveyor-tc_belt-none],
              ( tc_belt :: [from_cell(Cell, conveyor), end_point(End), start_point(Start),
                            travel_time(point(-330, -300, 116), point(0, -300, 116), T)],
                assertion(near(End, point(135, -300, 115))),
                assertion(near(Start, point(-330, -300, 116))),
                assertion(abs(T - 3.3) < 1.0e-6) )).

test(workpiece_from_cell, [At == point(-200.0, 250.0, 115.0)]) :-
    with_cell(Cell, [workpiece-tc_w-none],
              tc_w :: [from_cell(Cell, w1), get_val(at, At)]).

test(workpiece_bad_point, [throws(error(domain_error(cell_point, here), _))]) :-
    with_objects([workpiece-tc_w-none], tc_w :: located(here)).

test(workpiece_identified, [Code == 'B']) :-
    with_objects([workpiece-tc_w-none], tc_w :: [identified('B'), get_val(code, Code)]).

:- end_tests(environment_model).

:- begin_tests(barcode_reader).

test(read_code, [Result == code('4711')]) :-
    with_cell(Cell, [barcode_reader-tc_reader-3],
              ( cell_set_conveyor_speed(Cell, conveyor, 0),
                cell_add_workpiece(Cell, workpiece(n1, [at(0, -300, 116), barcode('4711')])),
                cell_wait(Cell, 0.3),
                tc_reader :: read(Result) )).

test(read_nothing, [Result = read_error(1, _)]) :-
    with_cell(_, [barcode_reader-tc_reader-3], tc_reader :: read(Result)).

test(retries, [Result-Reads-Failed == code('4711')-3-2]) :-
    with_cell(Cell, [barcode_reader-tc_reader-3],
              ( cell_set_conveyor_speed(Cell, conveyor, 0),
                cell_add_workpiece(Cell, workpiece(n1, [at(0, -300, 116), barcode('4711')])),
                cell_wait(Cell, 0.3),
                cell_reader_faults(Cell, reader, script([read_error(2), system_error(1)])),
                tc_reader :: [read_retrying(5, Result, Failures), statistics(Reads, Failed)] )),
    Failures = [read_error(2, T1), system_error(1, T2)],
    assertion(string(T1)),
    assertion(string(T2)).

test(retries_exhausted) :-
    with_cell(_, [barcode_reader-tc_reader-3],
              tc_reader :: read_retrying(2, Result, Failures)),
    assertion(Result = read_error(1, _)),
    assertion(Failures = [read_error(1, _), read_error(1, _)]).

test(retries_not_positive, [throws(error(type_error(positive_integer, 0), _))]) :-
    with_cell(_, [barcode_reader-tc_reader-3], tc_reader :: read_retrying(0, _, _)).

test(reader_without_port, [throws(error(existence_error(port, tc_reader), _))]) :-
    with_objects([barcode_reader-tc_reader-none], tc_reader :: read(_)).

:- end_tests(barcode_reader).

:- begin_tests(rv_m1).

test(where_and_position, [Pose-Point == pose(160.0, 0.0, 371.0, -90.0, 0.0)-point(540.0, 0.0, 371.0)]) :-
    with_cell(_, [rv_m1-tc_arm-2], tc_arm :: [where(Pose), position(Point0)]),
    Point0 = point(X, Y, Z),
    Xr is round(X*10)/10.0, Yr is round(Y*10)/10.0 + 0.0, Zr is round(Z*10)/10.0,
    Point = point(Xr, Yr, Zr).

%   A joint-interpolated move from one side of arm1 to the other swings
%   the tool round through the buffer zone, which the straight line
%   between the two points misses.
test(joint_move_path_follows_the_arc) :-
    with_cell(Cell, [rv_m1-tc_arm-1],
              ( tc_arm :: [speed(9), move(point(0, 300, 200)),
                           motion_path(point(0, -300, 200), move(pose(0, -300, 200, -90, 0)), Path)],
                cell_regions(Cell, Regions),
                memberchk(region(buffer_zone, box(X1, Y1, Z1, X2, Y2, Z2)), Regions),
                assertion(( member(point(X, Y, Z), Path),
                            X >= X1, X =< X2, Y >= Y1, Y =< Y2, Z >= Z1, Z =< Z2 )),
                tc_arm :: motion_path(point(0, -300, 200), move_straight_by(0, -600, 0), Line),
                assertion(length(Line, 2)) )).

test(speed, [Speed == 7]) :-
    with_cell(Cell, [rv_m1-tc_arm-1],
              ( tc_arm :: [speed(7), get_val(speed, Speed)],
                cell_arm_state(Cell, arm1, State),
                assertion(memberchk(speed(7), State)) )).

test(speed_out_of_range, [throws(error(domain_error(rvm1_speed, 12), _))]) :-
    with_cell(_, [rv_m1-tc_arm-1], tc_arm :: speed(12)).

test(move_to_point) :-
    with_cell(_, [rv_m1-tc_arm-2],
              ( tc_arm :: [speed(9), move(point(400, 100, 200)), position(P)],
                assertion(near(P, point(400, 100, 200))) )).

test(define_and_move_straight) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( tc_arm :: [ speed(9), define(1, pose(250, 0, 250, -90, 0)),
                            define(2, point(250, 100, 250)), move(1), move_straight(2),
                            where(pose(X, Y, Z, _, _)) ],
                assertion(near(point(X, Y, Z), point(250, 100, 250))) )).

test(move_straight_to_point) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( tc_arm :: [speed(9), move(point(250, 150, 250)),
                           move_straight(point(250, 150, 180)), position(P)],
                assertion(near(P, point(250, 150, 180))) )).

test(unreachable, [throws(error(rvm1_error(tc_arm, 2, "MP 900.0,0.0,100.0,-90.0,0.0"), _))]) :-
    with_cell(_, [rv_m1-tc_arm-1], tc_arm :: move(pose(900, 0, 100, -90, 0))).

test(reset_clears_error, [State == 0]) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( catch(tc_arm :: move(pose(900, 0, 100, -90, 0)), error(rvm1_error(_, 2, _), _), true),
                tc_arm :: [error_state(Before), reset, error_state(State)],
                assertion(Before == 2) )).

test(bad_target, [throws(error(domain_error(rvm1_target, somewhere), _))]) :-
    with_cell(_, [rv_m1-tc_arm-1], tc_arm :: move(somewhere)).

test(port_on_reader, [throws(error(domain_error(rvm1_device, reader(_, reader)), _))]) :-
    with_cell(_, [rv_m1-tc_arm-3], tc_arm :: position(_)).

test(nest) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( tc_arm :: [speed(9), move(point(250, 0, 200)), nest, where(Pose)],
                assertion(Pose == pose(160.0, 0.0, 371.0, -90.0, 0.0)) )).

test(pick_and_place) :-
    with_cell(Cell, [rv_m1-tc_arm-1, workpiece-tc_w1-none, magazine-tc_mag-none,
                     (table)-tc_table-none],
              ( tc_w1 :: from_cell(Cell, w1),
                tc_mag :: [from_cell(Cell, magazine), put(tc_w1)],
                tc_table :: from_cell(Cell, table),
                tc_arm :: [speed(9), pick(tc_w1), holding(Held)],
                assertion(Held == tc_w1),
                tc_w1 :: get_val(holder, Holder),
                assertion(Holder == tc_arm),
                tc_mag :: contents(InMagazine),
                assertion(InMagazine == []),
                tc_arm :: [place(tc_table), holding(After)],
                assertion(After == none),
                tc_table :: contents(OnTable),
                assertion(OnTable == [tc_w1]),
                cell_wait(Cell, 0.5),
                cell_workpieces(Cell, Positions),
                memberchk(workpiece(w1, _, point(X, Y, _), free), Positions),
                tc_w1 :: get_val(at, point(MX, MY, _)),
                assertion(near(point(X, Y, 0), point(MX, MY, 0))) )).

test(place_at_cell_place) :-
    with_cell(Cell, [rv_m1-tc_arm-1, workpiece-tc_w1-none],
              ( tc_w1 :: from_cell(Cell, w1),
                tc_arm :: [speed(9), pick(tc_w1), place(table)],
                cell_wait(Cell, 0.5),
                cell_workpieces(Cell, Positions),
                memberchk(workpiece(w1, _, point(X, Y, _), free), Positions),
                assertion(near(point(X, Y, 0), point(175, 275, 0))) )).

test(place_holding_nothing, [throws(error(existence_error(held_workpiece, tc_arm), _))]) :-
    with_cell(_, [rv_m1-tc_arm-1], tc_arm :: place(table)).

test(pick_unknown_location, [throws(error(existence_error(workpiece_location, tc_w), _))]) :-
    with_cell(_, [rv_m1-tc_arm-1, workpiece-tc_w-none], tc_arm :: pick(tc_w)).

test(region_entered_and_left) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( thread_self(Me),
                tc_arm :: [speed(9), move(point(350, 0, 200))],
                critical_queue(buffer_zone, Inside, _),
                assertion(Inside == Me),
                tc_arm :: get_val(sections, Held),
                assertion(Held == [buffer_zone]),
                tc_arm :: move_straight(point(350, 0, 150)),
                critical_queue(buffer_zone, Still, _),
                assertion(Still == Me),
                tc_arm :: move(point(250, 150, 250)),
                critical_queue(buffer_zone, Outside, _),
                assertion(Outside == none) )).

test(region_passed_through) :-
    with_cell(_, [rv_m1-tc_arm-2],
              ( tc_arm :: [speed(9), move(point(400, -150, 200))],
                % from y = -150 to y = 150 the path crosses the buffer zone
                tc_arm :: move(point(400, 150, 200)),
                critical_queue(buffer_zone, Holder, _),
                assertion(Holder == none),
                tc_arm :: get_val(sections, Held),
                assertion(Held == []) )).

test(region_waits_for_other_arm) :-
    with_cell(_, [rv_m1-tc_arm1-1, rv_m1-tc_arm2-2],
              ( tc_arm1 :: [speed(9), move(point(350, 0, 200))],
                thread_self(Me),
                thread_create(tc_arm2 :: [speed(9), move(point(350, 0, 250)),
                                          move(point(450, 150, 250))],
                              Other, []),
                wait_until_waiters(buffer_zone, 1),
                critical_queue(buffer_zone, Holder, Waiting),
                assertion(Holder == Me),
                assertion(Waiting == [Other]),
                tc_arm1 :: move(point(250, 150, 250)),
                thread_join(Other, Status),
                assertion(Status == true),
                tc_arm2 :: get_val(section_waits, Waits),
                assertion(Waits == 1) )).

test(sections_off) :-
    with_cell(_, [rv_m1-tc_arm-1],
              ( tc_arm :: [set_val(critical_sections, off), speed(9), move(point(350, 0, 200))],
                critical_queue(buffer_zone, Holder, _),
                assertion(Holder == none),
                tc_arm :: move(point(250, 150, 250)) )).

test(collision_raises, [throws(error(rvm1_error(_, 1, _), _))]) :-
    with_cell(_, [rv_m1-tc_arm1-1, rv_m1-tc_arm2-2],
              ( tc_arm1 :: set_val(critical_sections, off),
                tc_arm2 :: set_val(critical_sections, off),
                tc_arm1 :: [speed(9), move(point(380, 0, 200))],
                tc_arm2 :: [speed(9), move(point(320, 0, 200))] )).

test(messages) :-
    message_text(error(rvm1_error(r1, 1, "MP 1,2,3"), _), T1),
    assertion(sub_string(T1, _, _, _, "error state 1 (collision)")),
    message_text(error(existence_error(held_workpiece, r1), place(table)), T2),
    assertion(sub_string(T2, _, _, _, "holds no workpiece")),
    message_text(error(existence_error(workpiece_location, w), _), T3),
    assertion(sub_string(T3, _, _, _, "does not know where")).

%   A robot that computes between the commands of a pick holds the cell's
%   clock: its pick takes as much simulated time, from its first command
%   to the end of its last, as one that does not, though another thread
%   lets time pass all the while.
test(pick_holds_the_clock_while_it_computes) :-
    pick_duration(rv_m1, Plain),
    pick_duration(tc_pondering_arm, Pondering),
    assertion(abs(Plain - Pondering) < 0.015).

%   Two robots, each in its own thread driving the cell, computing between
%   their motions: the cell's timeline is the same whether or not two more
%   threads keep the processors busy.
test(timeline_does_not_depend_on_load) :-
    two_robot_timeline(Quiet),
    setup_call_cleanup(start_burners(2, Burners),
                       two_robot_timeline(Loaded),
                       stop_burners(Burners)),
    assertion(Quiet == Loaded).

:- end_tests(rv_m1).

two_robot_timeline(Events) :-
    thread_self(Main),
    with_cell(Cell, [rv_m1-tc_left-1, rv_m1-tc_right-2],
              ( thread_create(moves(Cell, Main, tc_left, [point(200, 200, 200), point(150, 250, 250),
                                                          point(250, 150, 200)]), Left, []),
                thread_create(moves(Cell, Main, tc_right, [point(450, -150, 200), point(430, -100, 220),
                                                           point(480, -200, 200)]), Right, []),
                thread_get_message(attached(_)),
                thread_get_message(attached(_)),
                thread_send_message(Left, go),
                thread_send_message(Right, go),
                thread_join(Left, LeftStatus),
                thread_join(Right, RightStatus),
                assertion(LeftStatus-RightStatus == true-true),
                cell_events(Cell, Events0),
                msort(Events0, Events) )).

%   Each robot's thread drives the cell from before its first command to
%   its end, and starts only when both do: however late the machine runs
%   a thread, no motion of the other passes simulated time meanwhile.
moves(Cell, Main, Robot, Points) :-
    cell_attach(Cell),
    thread_send_message(Main, attached(Robot)),
    thread_get_message(go),
    Robot :: speed(9),
    forall(member(Point, Points),
           ( compute,
             Robot :: move(Point) )).

compute :-
    \+ ( between(1, 200000, _), fail ).

start_burners(N, Burners) :-
    length(Burners, N),
    maplist([Id]>>thread_create(burn, Id, []), Burners).

stop_burners(Burners) :-
    forall(member(Id, Burners), thread_send_message(Id, stop)),
    maplist(thread_join, Burners).

burn :-
    thread_peek_message(stop),
    !.
burn :-
    compute,
    burn.

class(tc_pondering_arm, rv_m1, []).

method(grip(State)) :-
    sleep(0.05),
    super :: grip(State).

pick_duration(Class, Seconds) :-
    with_cell(Cell, [Class-tc_arm-1, workpiece-tc_w1-none, magazine-tc_mag-none],
              ( tc_w1 :: from_cell(Cell, w1),
                tc_mag :: [from_cell(Cell, magazine), put(tc_w1)],
                tc_arm :: speed(9),
                thread_create(catch(cell_wait(Cell, 100000), stop_waiting, true), Waiter, []),
                sleep(0.01),
                cell_events(Cell, Before),
                length(Before, From),
                tc_arm :: pick(tc_w1),
                cell_events(Cell, From, During),
                thread_signal(Waiter, throw(stop_waiting)),
                thread_join(Waiter, Status),
                assertion(Status == true),
                findall(T, member(event(T, finished(arm1, _, _)), During), Times),
                During = [event(Start, _)|_],
                last(Times, End),
                Seconds is End - Start )).
