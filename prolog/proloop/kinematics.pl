:- module(proloop_kinematics,
          [ rvm1_forward/2,            % +Joints, -Pose
            rvm1_backward/2,           % +Pose, -Joints
            rvm1_backward_all/2,       % +Pose, -JointsList
            rvm1_backward_batch/2,     % +Poses, -Solutions
            rvm1_forward_pl/2,         % +Joints, -Pose
            rvm1_backward_pl/2,        % +Pose, -Joints
            rvm1_backward_all_pl/2,    % +Pose, -JointsList
            rvm1_geometry/1,           % -Options
            rvm1_set_geometry/1        % +Options
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(native).

/** <module> Kinematics of the Mitsubishi Movemaster RV-M1

The RV-M1 has five revolute joints: waist, shoulder, elbow, wrist pitch
and wrist roll.  A joint vector is a term joints(Waist, Shoulder, Elbow,
Pitch, Roll) in degrees: the waist turns about the vertical base axis,
the shoulder is measured from the horizontal (up is positive), the elbow
relative to the upper arm and the wrist pitch relative to the forearm,
the roll about the tool axis.  A pose is a term pose(X, Y, Z, P, R): the
tool centre point in mm in base coordinates, the tool pitch P (elevation
above the horizontal, facing away from the base axis; -90 points down)
and the roll R in degrees.  These are the values the Movemaster command
`MP` takes and `WH` reports.

The forward transformation computes the pose of a joint vector; the
backward transformation computes every joint vector inside the joint
ranges that reaches a pose, in closed form.  There are at most four: the
waist facing the target or turned half a turn with the arm reaching back
over the top, each with the elbow up or down; they are returned in that
order of preference (front before over the top, elbow up before down).

The native predicates run in Rust; the `_pl` variants compute the same in
pure Prolog and serve as the reference in tests and benchmarks.  Both use
the geometry set with rvm1_set_geometry/1.
*/

:- dynamic geometry_cache/2.            % Lengths, Limits of the Prolog variants

%!  rvm1_forward(+Joints, -Pose) is det.
%
%   Pose is the tool pose of the RV-M1 with joint vector Joints, a term
%   joints(J1,J2,J3,J4,J5) of numbers (degrees).  Pitch and roll of Pose
%   are normalised to (-180,180].  Joint ranges are not checked: any
%   joint vector has a pose.
%
%   @error instantiation_error if Joints is not sufficiently instantiated
%   @error type_error(number, X) if an angle is not a number
%   @error domain_error(finite_float, X) if an angle is NaN, infinite or
%   an integer too large for a float (angles of any finite float size are
%   reduced exactly: 1.0e20 degrees is -80 degrees)
%   @error domain_error(rvm1_joints, Joints) if Joints is not joints/5

rvm1_forward(Joints, Pose) :-
    rvm1_forward_native(Joints, Pose).

%!  rvm1_backward(+Pose, -Joints) is nondet.
%
%   Joints is a joint vector inside the joint ranges that puts the tool at
%   Pose, a term pose(X,Y,Z,Pitch,Roll) of numbers.  Solutions come
%   preferred first; the predicate fails if Pose is out of reach.
%
%   @error domain_error(rvm1_pose, Pose) if Pose is not pose/5; see also
%   rvm1_forward/2 for the other errors.

rvm1_backward(Pose, Joints) :-
    rvm1_backward_all_native(Pose, Solutions),
    member(Joints, Solutions).

%!  rvm1_backward_all(+Pose, -Solutions) is det.
%
%   Solutions is the list of all joint vectors of rvm1_backward/2, in
%   order of preference; `[]` if Pose is out of reach.

rvm1_backward_all(Pose, Solutions) :-
    rvm1_backward_all_native(Pose, Solutions).

%!  rvm1_backward_batch(+Poses, -Solutions) is det.
%
%   Solutions has, for each pose of the list Poses in turn, its preferred
%   joint vector or the atom `unreachable`.  The whole list crosses to
%   native code in one call, and long lists are spread over the cores, so
%   this is the way to transform a trajectory.
%
%   @error type_error(list, Poses) if Poses is not a proper list

rvm1_backward_batch(Poses, Solutions) :-
    rvm1_backward_batch_native(Poses, Solutions).

%!  rvm1_geometry(-Options) is det.
%
%   Options describes the geometry in force, as accepted by
%   rvm1_set_geometry/1: lengths in mm and joint ranges in degrees.

rvm1_geometry(Options) :-
    rvm1_geometry_native(Term),
    Term =.. [_, ShoulderHeight, UpperArm, Forearm, WristToFlange, ToolLength,
              WL, WH, SL, SH, EL, EH, PL, PH, RL, RH],
    Options = [ shoulder_height(ShoulderHeight), upper_arm(UpperArm),
                forearm(Forearm), wrist_to_flange(WristToFlange),
                tool_length(ToolLength),
                waist(WL, WH), shoulder(SL, SH), elbow(EL, EH),
                pitch(PL, PH), roll(RL, RH)
              ].

%!  rvm1_set_geometry(+Options) is det.
%
%   Changes the geometry used by every transformation in the process.
%   Options is a list of shoulder_height(Mm), upper_arm(Mm), forearm(Mm),
%   wrist_to_flange(Mm), tool_length(Mm) and joint ranges waist(Lo,Hi),
%   shoulder(Lo,Hi), elbow(Lo,Hi), pitch(Lo,Hi), roll(Lo,Hi) in degrees;
%   figures not given keep their current value.  `default` instead of a
%   list restores the shipped RV-M1 figures: upper arm 250 mm and forearm
%   160 mm, waist ±150°, shoulder -30..100°, elbow -110..0°, pitch ±90°,
%   roll ±180° (Mitsubishi's published figures), shoulder height 300 mm,
%   wrist-to-flange 72 mm and a 107 mm hand (approximate figures; measure
%   your own arm).  The change is all or nothing.
%
%   @error domain_error(rvm1_geometry_option, O) for an unknown option
%   @error domain_error(rvm1_geometry, G) with a message for figures that
%   describe no arm (a length not positive, a range upside down)

rvm1_set_geometry(default) :-
    !,
    rvm1_set_geometry(
        [ shoulder_height(300), upper_arm(250), forearm(160),
          wrist_to_flange(72), tool_length(107),
          waist(-150, 150), shoulder(-30, 100), elbow(-110, 0),
          pitch(-90, 90), roll(-180, 180)
        ]).
rvm1_set_geometry(Options) :-
    must_be(list, Options),
    with_mutex(proloop_kinematics_geometry, set_geometry(Options)).

set_geometry(Options) :-
    rvm1_geometry(Current),
    foldl(merge_geometry_option, Options, Current, New),
    maplist(geometry_value, New, Values),
    flatten(Values, Flat),
    Term =.. [rvm1_geometry|Flat],
    catch(rvm1_set_geometry_native(Term),
          error(domain_error(rvm1_geometry, _), Context),
          throw(error(domain_error(rvm1_geometry, Options), Context))),
    refresh_geometry_cache.

merge_geometry_option(Option, Current, New) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   compound(Option),
        compound_name_arity(Option, Name, Arity),
        compound_name_arity(Template, Name, Arity),
        selectchk(Template, Current, Rest)
    ->  Option =.. [_|Values],
        maplist(must_be(number), Values),
        nth0(Index, Current, Template),
        nth0(Index, New, Option, Rest)
    ;   domain_error(rvm1_geometry_option, Option)
    ).

geometry_value(Option, Values) :-
    Option =.. [_|Values].

refresh_geometry_cache :-
    rvm1_geometry_native(Term),
    Term =.. [_, ShoulderHeight, UpperArm, Forearm, WristToFlange, ToolLength | Ranges],
    Hand is WristToFlange + ToolLength,
    Limits =.. [limits|Ranges],
    retractall(geometry_cache(_, _)),
    assertz(geometry_cache(lengths(ShoulderHeight, UpperArm, Forearm, Hand), Limits)).

:- initialization(refresh_geometry_cache, now).


		 /*******************************
		 *   PURE PROLOG TRANSFORMATION *
		 *******************************/

%!  rvm1_forward_pl(+Joints, -Pose) is det.
%
%   As rvm1_forward/2, computed in Prolog.

rvm1_forward_pl(Joints, Pose) :-
    joint_values(Joints, Waist0, Shoulder0, Elbow0, Pitch0, Roll0),
    maplist(normalize_degrees, [Waist0, Shoulder0, Elbow0, Pitch0, Roll0],
            [Waist, Shoulder, Elbow, Pitch, Roll]),
    geometry_cache(lengths(ShoulderHeight, UpperArm, Forearm, Hand), _),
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
    geometry_cache(Lengths, Limits),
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
