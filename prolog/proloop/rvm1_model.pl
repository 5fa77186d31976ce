:- module(proloop_rvm1_model,
          [ rvm1_model/1,               % -Model
            rvm1_model_figure/3,        % +Model, +Name, -Value
            rvm1_model_forward/3,       % +Model, +Joints, -Pose
            rvm1_model_nearest/4        % +Model, +Pose, +From, -Joints
          ]).
:- use_module(library(error)).
:- use_module(native).

/** <module> The RV-M1 model

The figures of the Mitsubishi RV-M1 have one source, the native core
(`native/core/src/rvm1.rs`); this module hands them to the Prolog
library.  A model is an option list:

  - geometry(G): G is an rvm1_geometry/15 term (the lengths and joint
    ranges of library(proloop/kinematics), in the order of
    rvm1_geometry/1)
  - joint_speeds(joints(W, S, E, P, R)): each joint's top speed at speed
    level 9, degrees per second
  - nest(joints(...)): the joints after `NT`
  - grip_time(Seconds): opening or closing the gripper
  - top_linear_speed(MmPerSecond): the flange's top speed on a straight
    line at speed level 9
  - speed_levels(Lowest, Highest), default_speed(Level): the levels of
    `SP` and the one after power-on

rvm1_model/1 is the shipped arm, which the process-wide geometry starts
as (rvm1_set_geometry(default) restores it) and library(proloop/robot_time)
times.  An arm of a simulated cell has the model of its URDF
(cell_arm_model/3 of library(proloop/cell)); rvm1_model_forward/3 and
rvm1_model_nearest/4 transform in a model's geometry, whatever the
process-wide geometry is.
*/

:- dynamic shipped/1.

load_shipped :-
    rvm1_model_native(Model),
    retractall(shipped(_)),
    assertz(shipped(Model)).

:- initialization(load_shipped, now).

%!  rvm1_model(-Model) is det.
%
%   Model is the shipped RV-M1 (see the module header).

rvm1_model(Model) :-
    shipped(Model).

%!  rvm1_model_figure(+Model, +Name, -Value) is det.
%
%   Value is the figure Name of Model: the argument of its option Name/1
%   (`geometry`, `joint_speeds`, `nest`, `grip_time`, `top_linear_speed`,
%   `default_speed`), or Lowest-Highest for `speed_levels`.
%
%   @error domain_error(rvm1_model, Model) if Model is no model
%   @error domain_error(rvm1_model_figure, Name) for an unknown figure

rvm1_model_figure(Model, Name, Value) :-
    must_be_model(Model),
    must_be(atom, Name),
    (   Name == speed_levels
    ->  memberchk(speed_levels(Lowest, Highest), Model),
        Value = Lowest-Highest
    ;   functor(Option, Name, 1),
        memberchk(Option, Model)
    ->  arg(1, Option, Value)
    ;   domain_error(rvm1_model_figure, Name)
    ).

%!  rvm1_model_forward(+Model, +Joints, -Pose) is det.
%
%   As rvm1_forward/2 in the geometry of Model.

rvm1_model_forward(Model, Joints, Pose) :-
    rvm1_model_figure(Model, geometry, Geometry),
    rvm1_forward_in_native(Geometry, Joints, Pose).

%!  rvm1_model_nearest(+Model, +Pose, +From, -Joints) is semidet.
%
%   Joints is the solution of Pose in the geometry of Model that needs
%   the least turn of any joint from the joint vector From, the first of
%   equals in the order of rvm1_backward/2 (the solution the controller
%   chooses), or the preferred solution if From is `none`.  Fails if Pose
%   is out of reach.  Errors as rvm1_backward/2.

rvm1_model_nearest(Model, Pose, From, Joints) :-
    rvm1_model_figure(Model, geometry, Geometry),
    must_be(nonvar, From),
    rvm1_nearest_native(Geometry, Pose, From, Joints).

must_be_model(Model) :-
    must_be(list, Model),
    (   memberchk(geometry(G), Model),
        compound(G),
        compound_name_arity(G, rvm1_geometry, 15)
    ->  true
    ;   domain_error(rvm1_model, Model)
    ).
