/*  A tour of the RV-M1 kinematics.

    swipl examples/kinematics_tour.pl                      (pack installed)
    swipl -p library=prolog examples/kinematics_tour.pl    (from a checkout)

    Prints the forward transformation of a few joint vectors, the
    backward transformation of their poses, what happens to a pose out of
    reach, and how long the native and the pure-Prolog backward
    transformation take per pose.
*/

:- use_module(library(proloop/kinematics)).
:- use_module(library(proloop/kinematics_reference)).
:- use_module(library(apply)).
:- use_module(library(lists)).

:- initialization(main, main).

main :-
    format("RV-M1 kinematics tour~n~n"),
    rvm1_geometry(Geometry),
    format("Geometry: ~w~n~n", [Geometry]),
    format("Forward transformation (joints in degrees -> pose in mm and degrees)~n"),
    table_header,
    forall(tour_joints(Joints), forward_row(Joints)),
    nl,
    format("Backward transformation (every solution inside the joint ranges, preferred first)~n"),
    forall(tour_pose(Pose), backward_rows(Pose)),
    nl,
    timing_line.

tour_joints(joints(0, 0, 0, 0, 0)).
tour_joints(joints(0, 30, -90, -30, 0)).
tour_joints(joints(45, 20, -60, -50, 90)).
tour_joints(joints(-120, 60, -100, -40, -45)).
tour_joints(joints(90, -20, -30, 40, 180)).

tour_pose(pose(300, 0, 50, -90, 0)).
tour_pose(pose(250, 250, 200, -45, 30)).
tour_pose(pose(0, 400, 350, 0, 0)).
tour_pose(pose(900, 0, 300, 0, 0)).

table_header :-
    format("  ~w~t~42|~w~n", ['joints(J1,J2,J3,J4,J5)', 'pose(X,Y,Z,P,R)']).

forward_row(Joints) :-
    rvm1_forward(Joints, Pose),
    format_term(Joints, JText),
    format_term(Pose, PText),
    format("  ~w~t~42|~w~n", [JText, PText]).

backward_rows(Pose) :-
    format_term(Pose, PText),
    rvm1_backward_all(Pose, Solutions),
    length(Solutions, N),
    plural(N, Suffix),
    format("  ~w: ~D solution~a~n", [PText, N, Suffix]),
    (   Solutions == []
    ->  format("      out of reach (rvm1_backward/2 fails)~n")
    ;   forall(member(S, Solutions),
               ( rvm1_forward(S, Check),
                 format_term(S, SText),
                 pose_error(Pose, Check, Error),
                 format("      ~w  (forward error ~2e mm)~n", [SText, Error])
               ))
    ).

plural(1, '') :- !.
plural(_, s).

pose_error(pose(X1,Y1,Z1,_,_), pose(X2,Y2,Z2,_,_), Error) :-
    Error is sqrt((X1-X2)**2 + (Y1-Y2)**2 + (Z1-Z2)**2).

format_term(Term, Text) :-
    Term =.. [Name|Args],
    maplist([A, S]>>format(string(S), "~1f", [A]), Args, Strings),
    atomic_list_concat(Strings, ',', Inner),
    format(atom(Text), "~w(~w)", [Name, Inner]).

%   A trajectory of reachable poses, transformed by each implementation.
timing_line :-
    Count = 20000,
    numlist(1, Count, Is),
    maplist(trajectory_pose(Count), Is, Poses),
    time_per_pose(rvm1_backward_batch(Poses, _), Count, Batch),
    time_per_pose(forall(member(P, Poses), rvm1_backward_all(P, _)), Count, Single),
    time_per_pose(forall(member(P, Poses), rvm1_backward_all_pl(P, _)), Count, Prolog),
    Ratio is Prolog / Batch,
    format("Backward transformation of a ~D-pose trajectory, per pose:~n", [Count]),
    format("  native batch ~0f ns, native single calls ~0f ns, pure Prolog ~0f ns (batch ~1fx faster)~n",
           [Batch, Single, Prolog, Ratio]).

trajectory_pose(Count, I, pose(X, Y, 120, -90, 0)) :-
    Angle is 2*pi*I/Count,
    X is 300 + 80*cos(Angle),
    Y is 80*sin(Angle).

time_per_pose(Goal, Count, Nanoseconds) :-
    get_time(T0),
    call(Goal),
    get_time(T1),
    Nanoseconds is (T1 - T0) * 1.0e9 / Count.
