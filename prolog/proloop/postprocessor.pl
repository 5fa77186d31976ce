:- module(proloop_postprocessor,
          [ robot_command/2,            % +Instruction, -Command
            robot_commands/2,           % +Instructions, -Commands
            reply_pose/2,               % +Reply, -Pose
            reply_error_state/2         % +Reply, -State
          ]).
:- use_module(library(error)).
:- use_module(library(apply)).
:- use_module(library(lists)).

/** <module> Postprocessor: robot instructions to RV-M1 commands

A robot program states what an arm does with instructions; the
postprocessor translates each into the string of the Mitsubishi
Movemaster command language that the RV-M1 controller (real or the one of
library(proloop/cell)) executes.  Numbers are written with one decimal, as
the controller expects; positions are register numbers 1..629 or poses
pose(X,Y,Z,Pitch,Roll) (mm, degrees, in the arm's base frame).

| Instruction                       | Command            |
|-----------------------------------|--------------------|
| move(N)                           | `MO N`             |
| move(N, open), move(N, closed)    | `MO N,O`, `MO N,C` |
| move(pose(X,Y,Z,P,R))             | `MP X,Y,Z,P,R`     |
| move_joints(W,S,E,P,R)            | `MJ W,S,E,P,R` (relative turns) |
| move_straight(N)                  | `MS N`             |
| move_straight(N, K)               | `MS N,K` (K intermediate points) |
| move_straight(N, K, Grip)         | `MS N,K,O` or `MS N,K,C` |
| move_straight_by(DX,DY,DZ)        | `DW DX,DY,DZ`      |
| grip(open), grip(closed)          | `GO`, `GC`         |
| speed(S), speed(S, high/low)      | `SP S`, `SP S,H`, `SP S,L` |
| define(N, pose(X,Y,Z,P,R))        | `PD N,X,Y,Z,P,R`   |
| here(N)                           | `HE N`             |
| nest, origin                      | `NT`, `OG`         |
| reset, where, error_state         | `RS`, `WH`, `ER`   |
| wait(Seconds)                     | `TI T` (T tenths of a second) |

The translation is pure Prolog and checks every argument, so that an
instruction either becomes a command the controller accepts or raises an
error naming what is wrong.
*/

%!  robot_command(+Instruction, -Command) is det.
%
%   Command is the RV-M1 command string for Instruction (see the table
%   above).
%
%   @error instantiation_error if Instruction or an argument is unbound
%   @error domain_error(robot_instruction, I) for an unknown instruction
%   @error type_error(number, X) for a coordinate that is not a number
%   @error domain_error(rvm1_position, N) for a register outside 1..629
%   @error domain_error(rvm1_speed, S) for a speed outside 0..9
%   @error domain_error(rvm1_grip, G) for a gripper state other than
%   open or closed
%   @error domain_error(rvm1_pose, P) for a pose that is not pose/5

robot_command(Instruction, _) :-
    var(Instruction),
    !,
    instantiation_error(Instruction).
robot_command(Instruction, Command) :-
    (   instruction(Instruction, Format, Arguments)
    ->  format(string(Command), Format, Arguments)
    ;   domain_error(robot_instruction, Instruction)
    ).

%!  robot_commands(+Instructions, -Commands) is det.
%
%   Commands are the command strings of the list Instructions, in order.

robot_commands(Instructions, Commands) :-
    must_be(list, Instructions),
    maplist(robot_command, Instructions, Commands).

instruction(nest, "NT", []).
instruction(origin, "OG", []).
instruction(reset, "RS", []).
instruction(where, "WH", []).
instruction(error_state, "ER", []).
instruction(grip(State), Format, []) :-
    grip_letter(State, Letter),
    format(string(Format), "G~w", [Letter]).
instruction(move(Target), Format, Arguments) :-
    (   compound(Target)
    ->  pose_numbers(Target, Numbers),
        Format = "MP ~w,~w,~w,~w,~w",
        Arguments = Numbers
    ;   position(Target),
        Format = "MO ~d",
        Arguments = [Target]
    ).
instruction(move(N, Grip), "MO ~d,~w", [N, Letter]) :-
    position(N),
    grip_letter(Grip, Letter).
instruction(move_joints(W, S, E, P, R), "MJ ~w,~w,~w,~w,~w", Numbers) :-
    maplist(decimal, [W, S, E, P, R], Numbers).
instruction(move_straight(N), "MS ~d", [N]) :-
    position(N).
instruction(move_straight(N, Points), "MS ~d,~d", [N, Points]) :-
    position(N),
    intermediate_points(Points).
instruction(move_straight(N, Points, Grip), "MS ~d,~d,~w", [N, Points, Letter]) :-
    position(N),
    intermediate_points(Points),
    grip_letter(Grip, Letter).
instruction(move_straight_by(DX, DY, DZ), "DW ~w,~w,~w", Numbers) :-
    maplist(decimal, [DX, DY, DZ], Numbers).
instruction(speed(S), "SP ~d", [S]) :-
    speed(S).
instruction(speed(S, Acceleration), "SP ~d,~w", [S, Letter]) :-
    speed(S),
    acceleration_letter(Acceleration, Letter).
instruction(define(N, Pose), "PD ~d,~w,~w,~w,~w,~w", [N|Numbers]) :-
    position(N),
    pose_numbers(Pose, Numbers).
instruction(here(N), "HE ~d", [N]) :-
    position(N).
instruction(wait(Seconds), "TI ~d", [Tenths]) :-
    must_be(number, Seconds),
    Tenths is round(Seconds*10),
    (   between(0, 32767, Tenths)
    ->  true
    ;   domain_error(rvm1_wait, Seconds)
    ).

position(N) :-
    must_be(integer, N),
    (   between(1, 629, N)
    ->  true
    ;   domain_error(rvm1_position, N)
    ).

intermediate_points(K) :-
    must_be(integer, K),
    (   between(0, 99, K)
    ->  true
    ;   domain_error(rvm1_intermediate_points, K)
    ).

speed(S) :-
    must_be(integer, S),
    (   between(0, 9, S)
    ->  true
    ;   domain_error(rvm1_speed, S)
    ).

grip_letter(State, _) :-
    var(State),
    !,
    instantiation_error(State).
grip_letter(open, 'O') :- !.
grip_letter(closed, 'C') :- !.
grip_letter(State, _) :-
    domain_error(rvm1_grip, State).

acceleration_letter(Acceleration, _) :-
    var(Acceleration),
    !,
    instantiation_error(Acceleration).
acceleration_letter(high, 'H') :- !.
acceleration_letter(low, 'L') :- !.
acceleration_letter(Acceleration, _) :-
    domain_error(rvm1_acceleration, Acceleration).

pose_numbers(Pose, _) :-
    var(Pose),
    !,
    instantiation_error(Pose).
pose_numbers(pose(X, Y, Z, P, R), Numbers) :-
    !,
    maplist(decimal, [X, Y, Z, P, R], Numbers).
pose_numbers(Pose, _) :-
    domain_error(rvm1_pose, Pose).

%   decimal(+Number, -Text): Number with one decimal, never "-0.0".

decimal(Number, Text) :-
    must_be(number, Number),
    Tenths is round(Number*10),
    Rounded is Tenths/10,
    format(atom(Text), "~1f", [Rounded]).

%!  reply_pose(+Reply, -Pose) is semidet.
%
%   Pose is pose(X,Y,Z,P,R) read from the reply of `WH` (five numbers
%   separated by commas, as "+250.0,-50.0,80.0,-90.0,0.0" or ".5,...").
%   Fails if Reply is no such line.

reply_pose(Reply, pose(X, Y, Z, P, R)) :-
    must_be(text, Reply),
    split_string(Reply, ",", " \r\n", Fields),
    maplist(reply_number, Fields, [X, Y, Z, P, R]).

reply_number(Field, Number) :-
    string_codes(Field, Codes),
    (   Codes = [0'+|Rest]
    ->  true
    ;   Rest = Codes
    ),
    (   Rest = [0'.|_]
    ->  Digits = [0'0|Rest]
    ;   Rest = [0'-, 0'.|Tail]
    ->  Digits = [0'-, 0'0, 0'.|Tail]
    ;   Digits = Rest
    ),
    catch(number_codes(Number, Digits), error(syntax_error(_), _), fail).

%!  reply_error_state(+Reply, -State) is semidet.
%
%   State is the error state 0, 1 or 2 answered by `ER`.

reply_error_state(Reply, State) :-
    must_be(text, Reply),
    split_string(Reply, "", " \r\n", [Text]),
    memberchk(Text-State, ["0"-0, "1"-1, "2"-2]).
