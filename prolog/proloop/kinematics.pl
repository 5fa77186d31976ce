:- module(proloop_kinematics,
          [ rvm1_forward/2,            % +Joints, -Pose
            rvm1_backward/2,           % +Pose, -Joints
            rvm1_backward_all/2,       % +Pose, -JointsList
            rvm1_backward_batch/2,     % +Poses, -Solutions
            rvm1_geometry/1,           % -Options
            rvm1_set_geometry/1        % +Options
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(native).
:- use_module(rvm1_model, [rvm1_model/1, rvm1_model_figure/3]).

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

The transformations run in Rust; library(proloop/kinematics_reference)
computes the same in pure Prolog, the reference of the tests and
benchmarks.  Both use the geometry set with rvm1_set_geometry/1.
*/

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
    geometry_options(Term, Options).

%   geometry_options(+Term, -Options): the options of an rvm1_geometry/15
%   term.

geometry_options(Term, Options) :-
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
%   list restores the shipped RV-M1 figures, those of rvm1_model/1 of
%   library(proloop/rvm1_model) and of the cell's URDF: upper arm 250 mm
%   and forearm 160 mm, waist ±150°, shoulder -30..100°, elbow -110..0°,
%   pitch ±90°, roll ±180° (Mitsubishi's published figures), shoulder
%   height 300 mm, wrist-to-flange 72 mm and a 107 mm hand (approximate
%   figures; measure your own arm).  The change is all or nothing.  Arms
%   of a simulated cell keep the geometry of their URDF whatever is set
%   here.
%
%   @error domain_error(rvm1_geometry_option, O) for an unknown option
%   @error domain_error(rvm1_geometry, G) with a message for figures that
%   describe no arm (a length not positive, a range upside down)

rvm1_set_geometry(default) :-
    !,
    rvm1_model(Model),
    rvm1_model_figure(Model, geometry, Shipped),
    geometry_options(Shipped, Options),
    rvm1_set_geometry(Options).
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
          throw(error(domain_error(rvm1_geometry, Options), Context))).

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
