:- module(proloop_robot_time,
          [ rvm1_joint_speed/2,         % ?Joint, ?DegreesPerSecond
            motion_time/4,              % +From, +To, -Seconds, +Options
            path_time/3,                % +Joints, -Seconds, +Options
            robot_task/4                % +Name, +Joints, -Task, +Options
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(yall)).
:- use_module(library(option)).
:- use_module(rvm1_model, [rvm1_model/1, rvm1_model_figure/3]).

/** <module> Robot task times for scheduling

Estimates how long a Movemaster RV-M1 takes for a motion, so that robot
tasks can become task(Name, Time) terms of a scheduling problem (the
book's Table 6.1 gives measured average motion times by distance; this
is the model behind such a table).

The model.  A joint-interpolated move (`MO`, `MP`, `MJ`) starts and stops
all five joints together, so the slowest joint governs it: at speed level
9 joint i turns at most v_i degrees per second (those of the RV-M1 model,
library(proloop/rvm1_model): waist 120, shoulder 72, elbow 109, wrist
pitch 100, wrist roll 163, the figures the simulated controller moves
with), and the move takes

    t = overhead + max_i |Δq_i| / (v_i * (Level + 1) / 10)

seconds, with the controller's speed levels 0..9 (`SP`) scaling the
joint speeds linearly and `overhead` (default 0.2 s) covering
acceleration, deceleration and settling.  Joint vectors are
joints(J1, J2, J3, J4, J5) in degrees, the form the kinematics returns.
*/

%!  rvm1_joint_speed(?Joint, ?DegreesPerSecond) is nondet.
%
%   The highest speed of each RV-M1 joint (speed level 9), in degrees
%   per second, from the shipped model (rvm1_model/1).  Joint is `waist`,
%   `shoulder`, `elbow`, `pitch` or `roll`, in the order of the joints/5
%   arguments.

rvm1_joint_speed(Joint, Speed) :-
    rvm1_model(Model),
    rvm1_model_figure(Model, joint_speeds, Speeds),
    nth1(Index, [waist, shoulder, elbow, pitch, roll], Joint),
    arg(Index, Speeds, Speed).

%!  motion_time(+From, +To, -Seconds, +Options) is det.
%
%   Seconds is the estimated time of a joint-interpolated move from joint
%   vector From to To (see the module header for the model).  Options
%   are speed(Level) with Level in 0..9 (default 9), overhead(Seconds)
%   (default 0.2) and joint_speeds(joints(V1,...,V5)), the top speeds of
%   another arm (default those of rvm1_joint_speed/2; an arm of a cell
%   has those of cell_arm_model/3).  A move that changes no joint takes
%   no time.  Joint angles and the overhead are finite numbers: NaN or
%   an infinity raises domain_error(finite_float, Value).

motion_time(From, To, Seconds, Options) :-
    joint_list(From, Fs),
    joint_list(To, Ts),
    must_be(list, Options),
    rvm1_model(Model),
    rvm1_model_figure(Model, speed_levels, Lowest-Highest),
    option(speed(Level), Options, Highest),
    must_be(between(Lowest, Highest), Level),
    option(overhead(Overhead), Options, 0.2),
    nonneg_number(Overhead),
    Scale is (Level + 1) / (Highest + 1),
    (   option(joint_speeds(SpeedTerm), Options)
    ->  joint_speeds(SpeedTerm)
    ;   rvm1_model_figure(Model, joint_speeds, SpeedTerm)
    ),
    SpeedTerm =.. [_|Speeds],
    foldl(joint_time(Scale), Fs, Ts, Speeds, 0.0, Slowest),
    (   Slowest =:= 0
    ->  Seconds = 0.0
    ;   Seconds is Overhead + Slowest
    ).

joint_time(Scale, F, T, V, M0, M) :-
    M is max(M0, abs(T - F) / (V * Scale)).

joint_speeds(Speeds) :-
    joint_list(Speeds, List),
    (   maplist([V]>>(V > 0), List)
    ->  true
    ;   domain_error(joint_speeds, Speeds)
    ).

joint_list(Joints, List) :-
    must_be(nonvar, Joints),
    (   Joints = joints(_, _, _, _, _)
    ->  Joints =.. [_|List],
        maplist(must_be_finite, List)
    ;   type_error(joints, Joints)
    ).

%!  path_time(+Joints, -Seconds, +Options) is det.
%
%   Seconds is the time of the moves through the list of joint vectors
%   Joints, one after another (motion_time/4 for each leg, Options as
%   there).  A list of fewer than two vectors takes no time.

path_time(Joints, Seconds, Options) :-
    must_be(list, Joints),
    (   Joints = [First|Rest]
    ->  foldl(leg_time(Options), Rest, First-0.0, _-Seconds)
    ;   Seconds = 0.0
    ).

leg_time(Options, To, From-S0, To-S) :-
    motion_time(From, To, T, Options),
    S is S0 + T.

%!  robot_task(+Name, +Joints, -Task, +Options) is det.
%
%   Task is task(Name, Time) for a robot task that moves through the
%   joint vectors Joints: path_time/3 rounded up to whole time units.
%   Options are those of motion_time/4 plus unit(Seconds), the length of
%   a time unit (default 0.1, so times are in tenths of a second), and
%   extra(Seconds), time the task spends beyond moving (gripping,
%   reading a barcode; default 0), both finite.  The division by the
%   unit is exact, so that a tiny unit gives a large time, not a float
%   overflow.

robot_task(Name, Joints, task(Name, Time), Options) :-
    must_be(ground, Name),
    path_time(Joints, Move, Options),
    option(unit(Unit), Options, 0.1),
    must_be_finite(Unit),
    (   Unit > 0
    ->  true
    ;   domain_error(positive_number, Unit)
    ),
    option(extra(Extra), Options, 0),
    nonneg_number(Extra),
    Units is (rational(Move) + rational(Extra)) / rational(Unit),
    Time is ceiling(Units - 1 rdiv 1_000_000_000).

nonneg_number(X) :-
    must_be_finite(X),
    (   X >= 0
    ->  true
    ;   domain_error(nonneg_number, X)
    ).

%   must_be_finite(@X): X is a number that a float holds, neither NaN nor
%   infinite.

must_be_finite(X) :-
    must_be(number, X),
    (   catch(F is float(X), error(evaluation_error(_), _), fail),
        F =:= F,
        abs(F) =< 1.7976931348623157e308
    ->  true
    ;   domain_error(finite_float, X)
    ).
