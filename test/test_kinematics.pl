:- module(test_kinematics, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(random)).
:- use_module(library(proloop/kinematics)).
:- use_module(library(proloop/kinematics_reference)).

% Tolerances: positions in mm, angles in degrees.
near(A, B) :- abs(A - B) < 1.0e-6.

near_angle(A, B) :-
    D0 is A - B,
    D is D0 - 360*round(D0/360),
    abs(D) < 1.0e-6.

near_pose(pose(X1,Y1,Z1,P1,R1), pose(X2,Y2,Z2,P2,R2)) :-
    near(X1, X2), near(Y1, Y2), near(Z1, Z2),
    near_angle(P1, P2), near_angle(R1, R2).

near_joints(J1, J2) :-
    J1 =.. [joints|A1],
    J2 =.. [joints|A2],
    maplist(near_angle, A1, A2).

random_joints(joints(W, S, E, P, R)) :-
    random_between(-150000, 150000, W0), W is W0/1000,
    random_between(-30000, 100000, S0), S is S0/1000,
    random_between(-110000, 0, E0), E is E0/1000,
    random_between(-90000, 90000, P0), P is P0/1000,
    random_between(-180000, 180000, R0), R is R0/1000.

:- begin_tests(rvm1_forward).

test(stretched_arm) :-
    rvm1_forward(joints(0, 0, 0, 0, 0), Pose),
    assertion(near_pose(Pose, pose(589, 0, 300, 0, 0))).

test(pointing_down) :-
    rvm1_forward(joints(90, 0, -90, 0, 30), Pose),
    assertion(near_pose(Pose, pose(0, 250, -39, -90, 30))).

test(integers_and_floats_mix) :-
    rvm1_forward(joints(10, 20.5, -30, 0, 0), pose(X, _, _, _, _)),
    assertion(float(X)).

test(deterministic, [true]) :-
    rvm1_forward(joints(1, 2, -3, 4, 5), _).

test(non_number, [throws(error(type_error(number, a), _))]) :-
    rvm1_forward(joints(a, 0, 0, 0, 0), _).

test(unbound_angle, [throws(error(instantiation_error, _))]) :-
    rvm1_forward(joints(0, _, 0, 0, 0), _).

test(unbound_joints, [throws(error(instantiation_error, _))]) :-
    rvm1_forward(_, _).

test(wrong_arity, [throws(error(domain_error(rvm1_joints, joints(1,2,3)), _))]) :-
    rvm1_forward(joints(1, 2, 3), _).

test(not_compound, [throws(error(domain_error(rvm1_joints, foo), _))]) :-
    rvm1_forward(foo, _).

test(pose_mismatch, [fail]) :-
    rvm1_forward(joints(0, 0, 0, 0, 0), pose(0, _, _, _, _)).

test(pl_errors_match, [throws(error(type_error(number, a), _))]) :-
    rvm1_forward_pl(joints(0, 0, 0, a, 0), _).

:- end_tests(rvm1_forward).

:- begin_tests(rvm1_backward).

test(round_trip) :-
    forall(between(1, 2000, _), round_trip_once).

round_trip_once :-
    random_joints(Joints),
    rvm1_forward(Joints, Pose),
    rvm1_backward_all(Pose, Solutions),
    assertion(Solutions \== []),
    assertion(( member(S, Solutions), near_joints(S, Joints) -> true )),
    forall(member(S, Solutions),
           ( rvm1_forward(S, P), assertion(near_pose(P, Pose)) )).

test(preferred_first) :-
    rvm1_forward(joints(10, 20, -50, -30, 40), Pose),
    rvm1_backward_all(Pose, [First|_]),
    once(rvm1_backward(Pose, Preferred)),
    assertion(First == Preferred).

test(enumerates_all, [true(Found == All)]) :-
    rvm1_forward(joints(10, 20, -50, -30, 40), Pose),
    rvm1_backward_all(Pose, All),
    findall(J, rvm1_backward(Pose, J), Found).

test(unreachable_fails, [fail]) :-
    rvm1_backward(pose(2000, 0, 300, 0, 0), _).

test(unreachable_all, [true(L == [])]) :-
    rvm1_backward_all(pose(2000, 0, 300, 0, 0), L).

test(behind_waist_limit, [true(L == [])]) :-
    rvm1_backward_all(pose(-300, 0, 200, -90, 0), L).

test(bad_pose, [throws(error(domain_error(rvm1_pose, pose(1,2)), _))]) :-
    rvm1_backward(pose(1, 2), _).

test(bad_coordinate, [throws(error(type_error(number, "1"), _))]) :-
    rvm1_backward_all(pose("1", 0, 0, 0, 0), _).

test(pl_bad_pose, [throws(error(domain_error(rvm1_pose, foo), _))]) :-
    rvm1_backward_pl(foo, _).

:- end_tests(rvm1_backward).

:- begin_tests(native_vs_prolog).

test(forward_agrees) :-
    forall(between(1, 1000, _), forward_agrees_once).

forward_agrees_once :-
    random_joints(Joints),
    rvm1_forward(Joints, Native),
    rvm1_forward_pl(Joints, Prolog),
    assertion(near_pose(Native, Prolog)).

test(backward_agrees) :-
    forall(between(1, 1000, _), backward_agrees_once).

backward_agrees_once :-
    random_joints(Joints),
    rvm1_forward(Joints, Pose),
    rvm1_backward_all(Pose, Native),
    rvm1_backward_all_pl(Pose, Prolog),
    assertion(length(Native, N)),
    assertion(length(Prolog, N)),
    assertion(maplist(near_joints, Native, Prolog)).

test(unreachable_agrees) :-
    rvm1_backward_all_pl(pose(0, 0, 2000, 90, 0), L),
    assertion(L == []).

:- end_tests(native_vs_prolog).

:- begin_tests(rvm1_backward_batch).

test(matches_single_calls) :-
    findall(P, ( between(1, 200, I),
                 (   I mod 5 =:= 0
                 ->  P = pose(3000, 0, 0, 0, 0)
                 ;   random_joints(J), rvm1_forward(J, P)
                 )),
            Poses),
    rvm1_backward_batch(Poses, Batch),
    maplist(single_solution, Poses, Single),
    assertion(Batch == Single).

test(parallel_batch_matches) :-
    numlist(1, 10000, Is),
    maplist([I, pose(X, 100, 50, -90, 0)]>>(X is 150 + (I mod 300)), Is, Poses),
    rvm1_backward_batch(Poses, Batch),
    length(Batch, 10000),
    maplist(single_solution, Poses, Single),
    assertion(Batch == Single).

test(empty, [true(S == [])]) :-
    rvm1_backward_batch([], S).

test(not_a_list, [throws(error(type_error(list, foo), _))]) :-
    rvm1_backward_batch(foo, _).

test(partial_list, [throws(error(instantiation_error, _))]) :-
    rvm1_backward_batch([pose(1, 2, 3, 4, 5)|_], _).

test(bad_element, [throws(error(domain_error(rvm1_pose, joints(1,2,3,4,5)), _))]) :-
    rvm1_backward_batch([pose(300, 0, 100, -90, 0), joints(1, 2, 3, 4, 5)], _).

%   A batch long enough to be split over the cores, of a length that is
%   no multiple of the runs it is split into, with unreachable poses mixed
%   in.

long_batch(Poses) :-
    numlist(1, 9999, Is),
    maplist(long_batch_pose, Is, Poses).

long_batch_pose(I, Pose) :-
    (   I mod 7 =:= 0
    ->  Pose = pose(3000, 0, 0, 0, 0)
    ;   X is 150 + (I mod 300),
        Roll is I mod 360 - 180,
        Pose = pose(X, 100, 50, -90, Roll)
    ).

test(long_batch_matches) :-
    long_batch(Poses),
    rvm1_backward_batch(Poses, Batch),
    maplist(single_solution, Poses, Single),
    assertion(Batch == Single),
    assertion(memberchk(unreachable, Batch)).

test(long_batch_answer_checked_to_the_end, [fail]) :-
    long_batch(Poses),
    length(Poses, N),
    Before is N - 1,
    length(Prefix, Before),
    append(Prefix, [unreachable], Solutions),
    rvm1_backward_batch(Poses, Solutions).

test(long_batch_answer_given) :-
    long_batch(Poses),
    rvm1_backward_batch(Poses, Solutions),
    rvm1_backward_batch(Poses, Solutions).

test(bad_element_late_in_a_long_batch,
     [throws(error(domain_error(rvm1_pose, foo), _))]) :-
    long_batch(Poses0),
    append(Front, [_|Back], Poses0),
    length(Front, 9000),
    !,
    append(Front, [foo|Back], Poses),
    rvm1_backward_batch(Poses, _).

test(nan_late_in_a_long_batch, [error(domain_error(finite_float, _))]) :-
    long_batch(Poses0),
    X is nan,
    append(Poses0, [pose(300, X, 200, -90, 0)], Poses),
    rvm1_backward_batch(Poses, _).

test(cyclic_list, [throws(error(type_error(list, _), _))]) :-
    Poses = [pose(300, 0, 100, -90, 0)|Poses],
    rvm1_backward_batch(Poses, _).

single_solution(Pose, Solution) :-
    (   rvm1_backward_all(Pose, [Solution|_])
    ->  true
    ;   Solution = unreachable
    ).

:- end_tests(rvm1_backward_batch).

:- begin_tests(rvm1_geometry, [cleanup(rvm1_set_geometry(default))]).

test(default_figures) :-
    rvm1_set_geometry(default),
    rvm1_geometry(G),
    assertion(memberchk(upper_arm(250.0), G)),
    assertion(memberchk(forearm(160.0), G)),
    assertion(memberchk(waist(-150.0, 150.0), G)).

test(tool_length_moves_the_tool, [cleanup(rvm1_set_geometry(default))]) :-
    rvm1_set_geometry([tool_length(0)]),
    rvm1_forward(joints(0, 0, 0, 0, 0), pose(X, _, _, _, _)),
    rvm1_forward_pl(joints(0, 0, 0, 0, 0), pose(XP, _, _, _, _)),
    assertion(near(X, 482)),
    assertion(near(XP, 482)).

test(limits_change_solutions, [cleanup(rvm1_set_geometry(default))]) :-
    Pose = pose(300, 0, 100, -90, 0),
    rvm1_backward_all(Pose, [_]),
    rvm1_set_geometry([shoulder(-180, 180), elbow(-110, 110), pitch(-180, 180)]),
    rvm1_backward_all(Pose, Both),
    rvm1_backward_all_pl(Pose, BothPl),
    assertion(length(Both, 2)),
    assertion(maplist(near_joints, Both, BothPl)).

test(unknown_option, [throws(error(domain_error(rvm1_geometry_option, colour(red)), _))]) :-
    rvm1_set_geometry([colour(red)]).

test(bad_length, [ throws(error(domain_error(rvm1_geometry, [forearm(-5)]), _)),
                   cleanup(rvm1_set_geometry(default)) ]) :-
    rvm1_set_geometry([forearm(-5)]).

test(failed_change_keeps_geometry, [cleanup(rvm1_set_geometry(default))]) :-
    rvm1_geometry(Before),
    catch(rvm1_set_geometry([tool_length(10), elbow(5, -5)]), _, true),
    rvm1_geometry(After),
    assertion(Before == After).

test(not_a_list, [throws(error(type_error(list, tool), _))]) :-
    rvm1_set_geometry(tool).

test(non_number, [throws(error(type_error(number, x), _))]) :-
    rvm1_set_geometry([tool_length(x)]).

:- end_tests(rvm1_geometry).


		 /*******************************
		 *   NUMBERS AT THE EDGE         *
		 *******************************/

:- begin_tests(rvm1_numbers, [cleanup(rvm1_set_geometry(default))]).

%   10^20 = 2^20 * 5^20 is a float exactly, and 10^20 mod 360 = 280.
test(huge_roll_is_reduced_exactly, [R =:= -80]) :-
    rvm1_forward(joints(0, 0, 0, 0, 1.0e20), pose(_, _, _, _, R)).
test(huge_roll_in_prolog_too, [R =:= -80]) :-
    rvm1_forward_pl(joints(0, 0, 0, 0, 1.0e20), pose(_, _, _, _, R)).
test(integer_angles_are_reduced_exactly, [P == Q]) :-
    rvm1_forward(joints(30, 10, -40, 5, 0), P),
    W is 30 + 360*10^12,
    rvm1_forward(joints(W, 10, -40, 5, 0), Q).

%   A pitch of 10^17 degrees is -80 degrees: the joints found reach the
%   pose with pitch -80 exactly, not 34 mm away.
test(huge_pitch_reaches_its_remainder) :-
    rvm1_backward_all(pose(300, 50, 200, 1.0e17, 0), Huge),
    rvm1_backward_all(pose(300, 50, 200, -80, 0), Plain),
    assertion(Huge == Plain),
    assertion(Huge \== []).

test(nan_angle, [error(domain_error(finite_float, _))]) :-
    X is nan,
    rvm1_forward(joints(0, 0, 0, 0, X), _).
test(infinite_coordinate, [error(domain_error(finite_float, _))]) :-
    X is inf,
    rvm1_backward_all(pose(X, 0, 300, 0, 0), _).
test(integer_beyond_float, [error(domain_error(finite_float, X))]) :-
    X is 10^400,
    rvm1_forward(joints(0, 0, 0, 0, X), _).
test(nan_in_a_batch, [error(domain_error(finite_float, _))]) :-
    X is nan,
    rvm1_backward_batch([pose(300, 0, 200, -90, 0), pose(300, X, 200, -90, 0)], _).
test(pl_nan_angle, [error(domain_error(finite_float, _))]) :-
    X is nan,
    rvm1_forward_pl(joints(0, 0, 0, 0, X), _).
test(pl_integer_beyond_float, [error(domain_error(finite_float, X))]) :-
    X is 10^400,
    rvm1_backward_all_pl(pose(X, 0, 0, 0, 0), _).
test(nan_geometry, [error(domain_error(finite_float, _))]) :-
    X is nan,
    rvm1_set_geometry([forearm(X)]).
test(kilometre_forearm, [error(domain_error(rvm1_geometry, _), _)]) :-
    rvm1_set_geometry([forearm(1.0e7)]).
test(huge_far_pose_is_unreachable, [fail]) :-
    rvm1_backward(pose(1.0e300, 1.0e300, 0, 0, 0), _).

:- end_tests(rvm1_numbers).
