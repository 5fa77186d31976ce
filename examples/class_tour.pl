/*  A tour of PROLoop's classes, instances and SEQ messages: the robot
    arm of Examples 4.2-4.8 of Pollmann's book, run as written there.

    swipl examples/class_tour.pl                       (pack installed)
    swipl -p library=prolog examples/class_tour.pl     (from a checkout)

    Declares class `robot` and its subclass `arm`, creates the instance
    robot_1 statically, reads and writes its instance variables, sends
    it messages one at a time and as a list, creates and destroys an
    instance dynamically, and shows what an unknown method does.
*/

:- module(class_tour, []).
:- use_module(library(proloop)).
:- use_module(library(apply)).

:- initialization(main, main).

%   The robot class.  A real robot sends Movemaster commands through the
%   port of its instance (`port :: [write_robot("RS")]` in the book);
%   here write_robot/1 prints the command and counts it, so the tour runs
%   without a working cell.

class(robot, object, [commands = 0]).

method(write_robot(Command)) :-
    get_val(commands, N0),
    N is N0 + 1,
    set_val(commands, N),
    format("    ~w <- ~s~n", [self, Command]).

%   Example 4.2: the class arm, a robot with two stored positions and
%   the state of its gripper.

class(arm, robot, [pos_nr1 = 1, pos_nr2 = 2, gripstat = "0"]).

%   Example 4.3: methods.  reset is written with a list of subgoals,
%   move_to/1 and grip/0 as clauses.  `self` is the receiver.

method(reset, [self :: write_robot("RS"), set_val(gripstat, "0")]).

method(move_to(Var)) :-
    get_val(Var, Position),
    format(string(Command), "MO ~w", [Position]),
    self :: write_robot(Command).

method(grip) :-
    self :: write_robot("GC"),
    set_val(gripstat, "1").

%   Example 4.4: the static instance robot_1 on port 2, created when
%   this file is loaded.

:- arm :: create(robot_1, 2).

main :-
    format("PROLoop class tour~n~n"),
    a_kind_of(robot_1, Class),
    format("robot_1 is a kind of ~w~n", [Class]),
    findall(C, instance_of(robot_1, C), Ancestors),
    format("robot_1 is an instance of each of ~w (nearest first)~n", [Ancestors]),
    instance_port(robot_1, Port),
    format("robot_1 drives port ~w~n~n", [Port]),
    show_variables(robot_1),

    format("~nExample 4.5: robot_1 :: get_val(pos_nr1, V)~n"),
    robot_1 :: get_val(pos_nr1, V),
    format("    V = ~w~n", [V]),

    format("~nExample 4.6: robot_1 :: set_val(pos_nr2, 20)~n"),
    robot_1 :: set_val(pos_nr2, 20),
    robot_1 :: get_val(pos_nr2, P2),
    format("    pos_nr2 is now ~w~n", [P2]),

    format("~nExample 4.7: robot_1 :: reset~n"),
    robot_1 :: reset,

    format("~nExample 4.8: a list of messages runs in order (SEQ)~n"),
    format("    robot_1 :: [move_to(pos_nr1), grip, move_to(pos_nr2)]~n"),
    robot_1 :: [move_to(pos_nr1), grip, move_to(pos_nr2)],
    robot_1 :: get_val(commands, Sent),
    format("    robot_1 has sent ~d commands~n~n", [Sent]),
    show_variables(robot_1),

    format("~nDynamic creation with a name chosen by the name server~n"),
    arm :: create(Arm, none),
    format("    arm :: create(Arm, none) gives Arm = ~w~n", [Arm]),
    Arm :: move_to(pos_nr2),
    name_space(Names),
    format("    names in use: ~w~n", [Names]),
    Arm :: destroy,
    format("    ~w :: destroy; ~w is free again~n", [Arm, Arm]),

    format("~nAn unknown method raises an error that names object, class and method~n"),
    catch(robot_1 :: fly, Error, true),
    format("    robot_1 :: fly  raises  ~q~n", [Error]),
    phrase(prolog:message(Error), Lines),
    print_message_lines(user_output, '    ', Lines).

show_variables(Instance) :-
    format("Instance variables of ~w:~n", [Instance]),
    forall(inst(Instance, Var, Value),
           format("    ~w = ~q~n", [Var, Value])).
