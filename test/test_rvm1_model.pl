/*  Tests that every layer reads the one RV-M1 model: the kinematics'
    defaults, the timing model, the cell's arms (their URDF) and the
    robot classes agree, and a cell arm keeps its own model whatever the
    process-wide geometry is.
*/
:- module(test_rvm1_model, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(proloop/kinematics)).
:- use_module(library(proloop/robot_time)).
:- use_module(library(proloop/rvm1_model)).

with_cell(Cell, Goal) :-
    setup_call_cleanup(cell_open(default, Cell, [mode(fast)]),
                       Goal,
                       cell_close(Cell)).

%   with_robot(-Cell, +Name, :Goal): Goal with an rv_m1 robot Name on
%   arm1 of the default cell.
with_robot(Cell, Name, Goal) :-
    setup_call_cleanup(( forall(between(1, 4, P), disconnect_port(P)),
                         cell_open(default, Cell, [mode(fast)]),
                         connect_cell_ports(Cell, _),
                         rv_m1 :: create(Name, 1) ),
                       Goal,
                       ( catch(Name :: destroy, _, true),
                         forall(between(1, 4, P), disconnect_port(P)),
                         catch(cell_close(Cell), _, true) )).

close_to(A, B) :-
    abs(A - B) < 1.0e-9.

reply_numbers(Reply, Numbers) :-
    split_string(Reply, ",", " ", Parts),
    maplist(number_string, Numbers, Parts).

:- begin_tests(rvm1_model, [cleanup(rvm1_set_geometry(default))]).

test(shipped_model_is_the_cell_arms_model) :-
    rvm1_model(Shipped),
    with_cell(C, ( cell_arms(C, Arms),
                   forall(member(Arm, Arms),
                          ( cell_arm_model(C, Arm, Model),
                            assertion(Model == Shipped) )) )).

test(kinematics_default_is_the_urdf_geometry) :-
    rvm1_set_geometry([tool_length(10), forearm(200)]),
    rvm1_set_geometry(default),
    rvm1_geometry(Options),
    with_cell(C, cell_arm_model(C, arm1, Model)),
    rvm1_model_figure(Model, geometry, Geometry),
    Geometry =.. [_|Figures],
    maplist([Option, Values]>>(Option =.. [_|Values]), Options, Nested),
    append(Nested, Default),
    assertion(Default == Figures).

test(robot_time_speeds_are_the_controllers) :-
    findall(V, rvm1_joint_speed(_, V), Speeds),
    with_cell(C, cell_arm_model(C, arm1, Model)),
    rvm1_model_figure(Model, joint_speeds, ControllerSpeeds),
    ControllerSpeeds =.. [_|Expected],
    assertion(Speeds == Expected).

%   The controller takes as long for a joint move as robot_time says (to
%   the cell's step of 10 ms).
test(motion_time_is_the_controllers_time) :-
    with_cell(C, ( cell_command(C, arm1, "SP 4", _),
                   cell_arm_state(C, arm1, State0),
                   memberchk(joints(A, B, E, P, R), State0),
                   cell_time(C, T0),
                   cell_command(C, arm1, "MJ 40,-20,10,0,30", _),
                   cell_time(C, T1) )),
    A1 is A + 40, B1 is B - 20, E1 is E + 10, R1 is R + 30,
    motion_time(joints(A, B, E, P, R), joints(A1, B1, E1, P, R1), Seconds,
                [speed(4), overhead(0)]),
    assertion(abs((T1 - T0) - Seconds) =< 0.011).

test(nest_is_where_the_controller_nests) :-
    rvm1_model(Model),
    rvm1_model_figure(Model, nest, Nest),
    rvm1_model_forward(Model, Nest, pose(X, Y, Z, _, _)),
    with_cell(C, ( cell_command(C, arm1, "MP 300,0,200,-90,0", _),
                   cell_command(C, arm1, "NT", _),
                   cell_arm_state(C, arm1, State),
                   cell_command(C, arm1, "WH", Reply) )),
    assertion(memberchk(Nest, State)),
    reply_numbers(Reply, [WX, WY, WZ, _, _]),
    assertion(abs(WX - X) + abs(WY - Y) + abs(WZ - Z) < 0.2).

%   The solution the Prolog library expects is the one the controller
%   turns to, from where the arm is.
test(nearest_solution_is_the_controllers_choice) :-
    rvm1_model(Model),
    with_cell(C, ( cell_command(C, arm1, "MP 250,100,150,-90,0", _),
                   cell_arm_state(C, arm1, State0),
                   memberchk(joints(J1, J2, J3, J4, J5), State0),
                   cell_command(C, arm1, "MP 250,-100,200,-80,20", _),
                   cell_arm_state(C, arm1, State1),
                   memberchk(Joints1, State1), Joints1 = joints(_, _, _, _, _) )),
    rvm1_model_nearest(Model, pose(250, -100, 200, -80, 20), joints(J1, J2, J3, J4, J5), Expected),
    Expected =.. [_|E], Joints1 =.. [_|G],
    assertion(maplist([X, Y]>>(abs(X - Y) < 1.0e-5), E, G)).

test(nearest_of_unreachable_pose_fails, [fail]) :-
    rvm1_model(Model),
    rvm1_model_nearest(Model, pose(2000, 0, 0, 0, 0), none, _).

test(nearest_preferred_is_the_first_backward_solution) :-
    rvm1_model(Model),
    rvm1_model_nearest(Model, pose(300, 50, 120, -90, 0), none, Joints),
    rvm1_backward_all(pose(300, 50, 120, -90, 0), [First|_]),
    assertion(Joints == First).

test(frames_are_inverse) :-
    with_cell(C, forall(( member(Arm, [arm1, arm2]),
                          member(P, [point(0, 0, 0), point(700, -330, 110), point(-5, 12.5, 300)]) ),
                        ( cell_to_arm(C, Arm, P, A),
                          arm_to_cell(C, Arm, A, point(X, Y, Z)),
                          P = point(X0, Y0, Z0),
                          assertion(abs(X - X0) + abs(Y - Y0) + abs(Z - Z0) < 1.0e-9) ))).

%   The robot's position (WH turned into the cell frame) is where
%   cell_to_arm/4 sends a cell point.
test(robot_position_uses_the_cell_frame) :-
    with_robot(_, tm_arm,
               ( tm_arm :: [speed(9), move(point(250, 120, 160)), position(point(X, Y, Z))],
                 assertion(abs(X - 250) + abs(Y - 120) + abs(Z - 160) < 1.0) )).

test(estimate_keeps_the_cell_arms_model,
     [cleanup(rvm1_set_geometry(default))]) :-
    with_robot(_, tm_arm,
               ( tm_arm :: set_val(rest, point(200, 0, 300)),
                 Transfer = transfer(point(250, 150, 100), point(250, -150, 100)),
                 tm_arm :: estimate(Transfer, Before),
                 rvm1_set_geometry([forearm(220), tool_length(60), elbow(-100, 0)]),
                 tm_arm :: estimate(Transfer, After),
                 assertion(close_to(Before, After)) )).

test(model_errors) :-
    rvm1_model(Model),
    NaN is nan,
    catch(rvm1_model_nearest(Model, pose(NaN, 0, 0, 0, 0), none, _), E1, true),
    assertion(subsumes_term(error(domain_error(finite_float, _), _), E1)),
    catch(rvm1_model_nearest(Model, pose(1, 2, 3), none, _), E2, true),
    assertion(subsumes_term(error(domain_error(rvm1_pose, _), _), E2)),
    catch(rvm1_model_nearest(Model, pose(1, 2, 3, 4, 5), joints(a, 0, 0, 0, 0), _), E3, true),
    assertion(subsumes_term(error(type_error(number, a), _), E3)),
    catch(rvm1_model_nearest(Model, pose(1, 2, 3, 4, 5), _, _), E4, true),
    assertion(subsumes_term(error(instantiation_error, _), E4)),
    catch(rvm1_model_forward([geometry(rvm1_geometry(1, 1, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0))],
                             joints(0, 0, 0, 0, 0), _), E5, true),
    assertion(subsumes_term(error(domain_error(rvm1_geometry, _), _), E5)),
    catch(rvm1_model_forward([speed(1)], joints(0, 0, 0, 0, 0), _), E6, true),
    assertion(subsumes_term(error(domain_error(rvm1_model, _), _), E6)),
    catch(rvm1_model_figure(Model, colour, _), E7, true),
    assertion(subsumes_term(error(domain_error(rvm1_model_figure, colour), _), E7)),
    with_cell(C, ( catch(cell_arm_model(C, arm9, _), E8, true),
                   catch(cell_arm_model(C, 42, _), E9, true) )),
    assertion(subsumes_term(error(existence_error(arm, arm9), _), E8)),
    assertion(subsumes_term(error(type_error(atom, 42), _), E9)),
    catch(motion_time(joints(0, 0, 0, 0, 0), joints(1, 0, 0, 0, 0), _,
                      [joint_speeds(joints(1, 0, 1, 1, 1))]), E10, true),
    assertion(subsumes_term(error(domain_error(joint_speeds, _), _), E10)).

test(estimate_with_other_joint_speeds) :-
    motion_time(joints(0, 0, 0, 0, 0), joints(60, 0, 0, 0, 0), Shipped, [overhead(0)]),
    motion_time(joints(0, 0, 0, 0, 0), joints(60, 0, 0, 0, 0), Slow,
                [overhead(0), joint_speeds(joints(60, 72, 109, 100, 163))]),
    assertion(close_to(Shipped, 0.5)),
    assertion(close_to(Slow, 1.0)).

:- end_tests(rvm1_model).
