:- module(proloop_kinematics_reference,
          [ rvm1_forward_pl/2,         % +Joints, -Pose
            rvm1_backward_pl/2,        % +Pose, -Joints
            rvm1_backward_all_pl/2     % +Pose, -JointsList
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(native, [rvm1_geometry_native/1]).

/** <module> Reference kinematics of the RV-M1 in pure Prolog

The transformations of library(proloop/kinematics) computed in Prolog,
with the same joint vectors, poses, errors and order of solutions: the
reference that the tests and benchmarks compare the native code with.
They use the geometry in force, as set with rvm1_set_geometry/1.
*/

:- dynamic geometry_cache/3.            % NativeGeometry, Lengths, Limits

%   geometry(-Lengths, -Limits): the figures of the geometry in force.
%   The native code holds the one geometry, which any thread may change
%   at any time; reading it costs a fraction of a transformation, and
%   the cache keyed by it spares deriving the figures again.

geometry(Lengths, Limits) :-
    rvm1_geometry_native(Geometry),
    (   geometry_cache(Geometry, Lengths0, Limits0)
    ->  Lengths = Lengths0,
        Limits = Limits0
    ;   with_mutex(proloop_kinematics_reference,
                   cache_geometry(Geometry, Lengths, Limits))
    ).

cache_geometry(Geometry, lengths(ShoulderHeight, UpperArm, Forearm, Hand), Limits) :-
    Geometry =.. [_, ShoulderHeight, UpperArm, Forearm, WristToFlange, ToolLength
                 | Ranges],
    Hand is WristToFlange + ToolLength,
    Limits =.. [limits|Ranges],
    retractall(geometry_cache(_, _, _)),
    assertz(geometry_cache(Geometry, lengths(ShoulderHeight, UpperArm, Forearm,
                                             Hand), Limits)).

%!  rvm1_forward_pl(+Joints, -Pose) is det.
%
%   As rvm1_forward/2, computed in Prolog.

rvm1_forward_pl(Joints, Pose) :-
    joint_values(Joints, Waist0, Shoulder0, Elbow0, Pitch0, Roll0),
    maplist(normalize_degrees, [Waist0, Shoulder0, Elbow0, Pitch0, Roll0],
            [Waist, Shoulder, Elbow, Pitch, Roll]),
    geometry(lengths(ShoulderHeight, UpperArm, Forearm, Hand), _),
    S is Shoulder*pi/180,
    F is S + Elbow*pi/180,
    T is F + Pitch*pi/180,
    Reach is UpperArm*cos(S) + Forearm*cos(F) + Hand*cos(T),
    Z is ShoulderHeight + UpperArm*sin(S) + Forearm*sin(F) + Hand*sin(T),
    W is Waist*pi/180,
    X is Reach*cos(W),
    Y is Reach*sin(W),
    PlanePitch is T*180/pi,
    (   Reach >= 0
    ->  P0 = PlanePitch, R0 = Roll
    ;   P0 is 180 - PlanePitch, R0 is Roll + 180
    ),
    normalize_degrees(P0, P),
    normalize_degrees(R0, R),
    Pose = pose(X, Y, Z, P, R).

%!  rvm1_backward_pl(+Pose, -Joints) is nondet.
%
%   As rvm1_backward/2, computed in Prolog: the same solutions in the same
%   order.

rvm1_backward_pl(Pose, Joints) :-
    rvm1_backward_all_pl(Pose, Solutions),
    member(Joints, Solutions).

%!  rvm1_backward_all_pl(+Pose, -Solutions) is det.
%
%   As rvm1_backward_all/2, computed in Prolog.

rvm1_backward_all_pl(Pose, Solutions) :-
    pose_values(Pose, X, Y, Z, P0, R0),
    normalize_degrees(P0, P),
    normalize_degrees(R0, R),
    geometry(Lengths, Limits),
    Azimuth is atan2(Y, X)*180/pi,
    Radial is sqrt(X*X + Y*Y),
    PitchRad is P*pi/180,
    SinP is sin(PitchRad),
    CosP is cos(PitchRad),
    FlipWaist is Azimuth + 180,
    FlipReach is -Radial,
    FlipPitch is 180 - P,
    FlipCos is -CosP,
    FlipRoll is R - 180,
    facing_solutions(Lengths, Limits, Azimuth, R,
                     plane(Radial, Z, P, SinP, CosP), Front, []),
    facing_solutions(Lengths, Limits, FlipWaist, FlipRoll,
                     plane(FlipReach, Z, FlipPitch, SinP, FlipCos), Flipped0, []),
    exclude_found(Flipped0, Front, Flipped),
    append(Front, Flipped, Solutions).

%   facing_solutions(+Lengths, +Limits, +Waist, +Roll, +PlaneTarget,
%                    -Solutions, ?Tail)
%
%   The solutions with the waist at Waist, elbow up before elbow down, as
%   a difference list.  Waist and roll are checked first: they do not
%   depend on the arm plane.

facing_solutions(Lengths, Limits, Waist0, Roll0, Target, Solutions, Tail) :-
    normalize_degrees(Waist0, Waist),
    normalize_degrees(Roll0, Roll),
    Limits = limits(WL, WH, SL, SH, EL, EH, PL, PH, RL, RH),
    (   in_range(Waist, WL, WH),
        in_range(Roll, RL, RH),
        plane_elbow(Lengths, Target, CosE, SinMagnitude, ElbowMagnitude, Wrist)
    ->  Ranges = ranges(SL, SH, EL, EH, PL, PH),
        Solved = solved(Lengths, Target, CosE, ElbowMagnitude, Wrist, Ranges, Waist, Roll),
        elbow_solution(Solved, -1, SinMagnitude, Solutions, Down),
        (   SinMagnitude =:= 0
        ->  Down = Tail
        ;   elbow_solution(Solved, 1, SinMagnitude, Down, Tail)
        )
    ;   Solutions = Tail
    ).

plane_elbow(lengths(ShoulderHeight, Upper, Fore, Hand),
            plane(Reach, Height, _, SinP, CosP),
            CosE, SinMagnitude, ElbowMagnitude, Wrist) :-
    WR is Reach - Hand*CosP,
    WZ is Height - ShoulderHeight - Hand*SinP,
    C0 is (WR*WR + WZ*WZ - Upper*Upper - Fore*Fore) / (2*Upper*Fore),
    abs(C0) =< 1 + 1.0e-12,
    CosE is max(-1.0, min(1.0, C0)),
    SinMagnitude is sqrt(1 - CosE*CosE),
    ElbowMagnitude is atan2(SinMagnitude, CosE),
    Wrist = WR-WZ.

elbow_solution(solved(lengths(_, Upper, Fore, _), plane(_, _, Pitch, _, _),
                      CosE, ElbowMagnitude, WR-WZ,
                      ranges(SL, SH, EL, EH, PL, PH), Waist, Roll),
               Sign, SinMagnitude, Solutions, Tail) :-
    Elbow is Sign*ElbowMagnitude*180/pi,
    Along is Upper + Fore*CosE,
    Across is Fore*Sign*SinMagnitude,
    Shoulder0 is atan2(Along*WZ - Across*WR, Along*WR + Across*WZ)*180/pi,
    normalize_degrees(Shoulder0, Shoulder),
    WristPitch0 is Pitch - Shoulder - Elbow,
    normalize_degrees(WristPitch0, WristPitch),
    (   in_range(Elbow, EL, EH),
        in_range(Shoulder, SL, SH),
        in_range(WristPitch, PL, PH)
    ->  Solutions = [joints(Waist, Shoulder, Elbow, WristPitch, Roll)|Tail]
    ;   Solutions = Tail
    ).

exclude_found([], _, []).
exclude_found([J|Js], Found, Rest) :-
    (   memberchk(J, Found)
    ->  Rest = Rest1
    ;   Rest = [J|Rest1]
    ),
    exclude_found(Js, Found, Rest1).

in_range(Angle, Low, High) :-
    Angle >= Low - 1.0e-9,
    Angle =< High + 1.0e-9.

%   normalize_degrees(+Angle, -Normalized): Normalized is Angle mapped
%   into (-180, 180], as the native code does.  The integral part is
%   reduced in integer arithmetic and the fractional part of a float is
%   exact, so huge angles lose nothing.

normalize_degrees(Angle, Normalized) :-
    (   Angle > -180, Angle =< 180
    ->  Normalized is float(Angle)
    ;   Whole is truncate(Angle),
        Wrapped is Whole mod 360 + (Angle - Whole),
        (   Wrapped > 180
        ->  Normalized is Wrapped - 360.0
        ;   Normalized is float(Wrapped)
        )
    ).

joint_values(Joints, J1, J2, J3, J4, J5) :-
    numeric_compound(Joints, joints, rvm1_joints),
    Joints = joints(J1, J2, J3, J4, J5).

pose_values(Pose, X, Y, Z, P, R) :-
    numeric_compound(Pose, pose, rvm1_pose),
    Pose = pose(X, Y, Z, P, R).

numeric_compound(Term, Name, Domain) :-
    (   var(Term)
    ->  instantiation_error(Term)
    ;   compound(Term), compound_name_arity(Term, Name, 5)
    ->  Term =.. [_|Values],
        maplist(must_be_finite_float, Values)
    ;   domain_error(Domain, Term)
    ).

%   must_be_finite_float(@Value): Value is a number that a float holds,
%   neither NaN nor infinite, as the native transformation demands.

must_be_finite_float(Value) :-
    (   float(Value)
    ->  (   abs(Value) =< 1.7976931348623157e308    % false for NaN too
        ->  true
        ;   domain_error(finite_float, Value)
        )
    ;   integer(Value),
        abs(Value) < 1 << 1023
    ->  true
    ;   must_be(number, Value),
        (   catch(Float is float(Value), error(evaluation_error(_), _), fail),
            abs(Float) =< 1.7976931348623157e308
        ->  true
        ;   domain_error(finite_float, Value)
        )
    ).
