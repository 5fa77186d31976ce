:- module(test_postprocessor, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop/postprocessor)).
:- use_module(library(proloop/cell)).

:- begin_tests(postprocessor).

test(every_instruction,
     [ forall(member(I-C,
                     [ nest-"NT", origin-"OG", reset-"RS", where-"WH", error_state-"ER",
                       grip(open)-"GO", grip(closed)-"GC",
                       move(12)-"MO 12", move(3, closed)-"MO 3,C", move(3, open)-"MO 3,O",
                       move(pose(300, -50.25, 80, -90, 0))-"MP 300.0,-50.3,80.0,-90.0,0.0",
                       move_joints(10, 0, -5.5, 0, 1)-"MJ 10.0,0.0,-5.5,0.0,1.0",
                       move_straight(4)-"MS 4", move_straight(4, 9)-"MS 4,9",
                       move_straight(4, 9, open)-"MS 4,9,O",
                       move_straight_by(0, 0, -20)-"DW 0.0,0.0,-20.0",
                       speed(9)-"SP 9", speed(3, low)-"SP 3,L", speed(0, high)-"SP 0,H",
                       define(629, pose(1, 2, 3, 4, 5))-"PD 629,1.0,2.0,3.0,4.0,5.0",
                       here(2)-"HE 2", wait(1.5)-"TI 15"
                     ])) ]) :-
    robot_command(I, Command),
    assertion(Command == C).

test(no_negative_zero) :-
    robot_command(move(pose(-0.04, 0, 0, 0, 0)), C),
    assertion(C == "MP 0.0,0.0,0.0,0.0,0.0").

test(list) :-
    robot_commands([nest, speed(5), grip(open)], Cs),
    assertion(Cs == ["NT", "SP 5", "GO"]).

test(unbound, [error(instantiation_error)]) :-
    robot_command(_, _).
test(unknown, [error(domain_error(robot_instruction, jump))]) :-
    robot_command(jump, _).
test(position_range, [error(domain_error(rvm1_position, 630))]) :-
    robot_command(move(630), _).
test(position_not_integer, [error(type_error(integer, a))]) :-
    robot_command(here(a), _).
test(speed_range, [error(domain_error(rvm1_speed, 10))]) :-
    robot_command(speed(10), _).
test(bad_acceleration, [error(domain_error(rvm1_acceleration, fast))]) :-
    robot_command(speed(1, fast), _).
test(bad_grip, [error(domain_error(rvm1_grip, half))]) :-
    robot_command(grip(half), _).
test(unbound_grip, [error(instantiation_error)]) :-
    robot_command(move(1, _), _).
test(bad_pose, [error(domain_error(rvm1_pose, pose(1, 2)))]) :-
    robot_command(move(pose(1, 2)), _).
test(coordinate_not_number, [error(type_error(number, x))]) :-
    robot_command(define(1, pose(x, 0, 0, 0, 0)), _).
test(points_range, [error(domain_error(rvm1_intermediate_points, 100))]) :-
    robot_command(move_straight(1, 100), _).
test(wait_range, [error(domain_error(rvm1_wait, -1))]) :-
    robot_command(wait(-1), _).
test(not_a_list, [error(type_error(list, nest))]) :-
    robot_commands(nest, _).

test(reply_pose) :-
    reply_pose("+250.0,-50.0,.5,-.5,0.0\r\n", Pose),
    assertion(Pose == pose(250.0, -50.0, 0.5, -0.5, 0.0)).
test(reply_pose_refuses_other_lines, [fail]) :-
    reply_pose("1,2,x,4,5", _).
test(reply_error_state) :-
    reply_error_state("2\r\n", S),
    assertion(S == 2).
test(reply_error_state_refuses_others, [fail]) :-
    reply_error_state("3", _).

test(commands_run_on_the_cell) :-
    robot_commands([ speed(9), define(1, pose(250, -50, 100, -90, 0)), move(1),
                     move_straight_by(0, 0, -30), here(2), nest, move(1),
                     move_straight(2, 3, closed), where, error_state ],
                   Commands),
    setup_call_cleanup(
        cell_open(default, Cell, []),
        maplist(cell_command(Cell, arm1), Commands, Replies),
        cell_close(Cell)),
    reverse(Replies, [ErrorState, Where|_]),
    assertion(Where == "250.0,-50.0,70.0,-90.0,0.0"),
    assertion(ErrorState == "0").

test(where_reply_reads_back) :-
    robot_commands([define(1, pose(250, -50, 100, -90, 0)), move(1)], Commands),
    setup_call_cleanup(
        cell_open(default, Cell, []),
        ( forall(member(C, Commands), cell_command(Cell, arm1, C, _)),
          robot_command(where, Where),
          cell_command(Cell, arm1, Where, Reply),
          robot_command(error_state, Er),
          cell_command(Cell, arm1, Er, ErReply) ),
        cell_close(Cell)),
    reply_pose(Reply, Pose),
    reply_error_state(ErReply, State),
    assertion(Pose == pose(250.0, -50.0, 100.0, -90.0, 0.0)),
    assertion(State == 0).

:- end_tests(postprocessor).
