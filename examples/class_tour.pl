/*  A tour of PROLoop's classes, instances and messages: the robot arm
    of Examples 4.2-4.8 of Pollmann's book, written as there.

    swipl examples/class_tour.pl                       (pack installed)
    swipl -p library=prolog examples/class_tour.pl     (from a checkout)

    Declares class `robot` with the book's reset method and its subclass
    `arm`, sends reset through robot_1's port with each of the four
    message passing modes, creates the instance robot_1 statically and
    robot_2 by a message, shows the a_kind_of/2 and inst/3 clauses that
    creation adds, reads and writes instance variables, sends a list of
    messages, lets an instance create an instance of its class, and shows
    what an unknown method does.
*/

:- module(class_tour, []).
:- use_module(library(proloop)).
:- use_module(library(readutil)).

:- initialization(main, main).

%   Example 4.2: the method reset of class robot sends the postprocessor
%   instruction "RS" through the port of its instance,
%   reset :- port <Mode> [write_robot("RS")], where Mode is any of the
%   four message passing operators.  Here there is one clause per mode.

class(robot, object, []).

method(reset(seq), [port :: [write_robot("RS")]]).
method(reset(par_i), [port :& [write_robot("RS")]]).
method(reset(par_ii), [port :<<: [write_robot("RS")]]).
method(reset(par_iii), [port :<< [write_robot("RS")]]).

%   The class arm of the examples: a robot with two stored positions and
%   the state of its gripper.

class(arm, robot, [pos_nr1 = 1, pos_nr2 = 2, gripstat = "0"]).

method(move_to(Var)) :-
    get_val(Var, Position),
    format(string(Command), "MO ~w", [Position]),
    port :: write_robot(Command).

method(grip) :-
    port :: write_robot("GC"),
    set_val(gripstat, "1").

%   Example 4.3: the static instance robot_1 on port 2, created when this
%   file is loaded.

:- arm :: create(robot_1, 2).

main :-
    format("PROLoop class tour~n"),
    %   Port 2 is connected to a line that stands for robot_1's drive
    %   unit: the tour reads from it the commands the methods send.
    pipe(Line, ToLine),
    connect_port(2, stream(Line, ToLine)),

    format("~nExample 4.2: reset :- port <Mode> [write_robot(\"RS\")], with each Mode~n"),
    forall(member(Mode-Name, [seq-'SEQ', par_i-'PAR_I', par_ii-'PAR_II', par_iii-'PAR_III']),
           ( robot_1 :: reset(Mode),
             read_command(Line, Command),
             format(string(Send), "robot_1 :: reset(~w)", [Mode]),
             format("    ~w~t~32|~w~t~41|port 2 received ~q~n", [Send, Name, Command]) )),

    format("~nExample 4.3: static creation, by a directive of this file~n"),
    instance_port(robot_1, Port),
    format("    :- arm :: create(robot_1, ~w).~n", [Port]),

    format("~nExample 4.4: dynamic creation by a message~n"),
    format("    arm :<<: [create(robot_2, 1)], sync~n"),
    arm :<<: [create(robot_2, 1)],
    sync,

    format("~nExample 4.5: creation adds the clause~n"),
    a_kind_of(robot_2, Class2),
    portray_clause(user_output, a_kind_of(robot_2, Class2), [indent(4)]),

    format("~nExample 4.6: the clauses of robot_1~n"),
    portray_clause(user_output, a_kind_of(robot_1, arm), [indent(4)]),
    forall(inst(robot_1, Var, Value),
           portray_clause(user_output, inst(robot_1, Var, Value), [indent(4)])),
    findall(C, instance_of(robot_1, C), Ancestors),
    format("    robot_1 is an instance of each of ~w (nearest first)~n", [Ancestors]),

    format("~nExample 4.7: robot_1 :: get_val(pos_nr1, V)~n"),
    robot_1 :: get_val(pos_nr1, V),
    format("    V = ~w~n", [V]),
    (   robot_1 :: get_val(pos_nr1, 20)
    ->  true
    ;   format("    robot_1 :: get_val(pos_nr1, 20) fails: get_val/2 unifies~n")
    ),

    format("~nExample 4.8: robot_1 :: set_val(pos_nr2, 20)~n"),
    robot_1 :: set_val(pos_nr2, 20),
    show_variables(robot_1),

    format("~nA list of messages runs in order (SEQ)~n"),
    format("    robot_1 :: [move_to(pos_nr1), grip, move_to(pos_nr2)]~n"),
    robot_1 :: [move_to(pos_nr1), grip, move_to(pos_nr2)],
    forall(between(1, 3, _),
           ( read_command(Line, Command),
             format("    port 2 received ~q~n", [Command]) )),
    show_variables(robot_1),

    format("~nAn instance creates an instance of its own class (root class object)~n"),
    robot_2 :: create(Arm, none),
    a_kind_of(Arm, ArmClass),
    format("    robot_2 :: create(Arm, none) gives Arm = ~w, a kind of ~w~n", [Arm, ArmClass]),
    name_space(Names),
    format("    names in use: ~w~n", [Names]),
    Arm :: destroy,
    format("    ~w :: destroy; ~w is free again~n", [Arm, Arm]),

    format("~nAn unknown method raises an error that names object, class and method~n"),
    catch(robot_1 :: fly, Error, true),
    format("    robot_1 :: fly  raises  ~q~n", [Error]),
    phrase(prolog:message(Error), Lines),
    print_message_lines(user_output, '    ', Lines).

%   The next command on the line, without its CR LF.
read_command(Line, Command) :-
    read_line_to_string(Line, Text),
    split_string(Text, "", "\r", [Command]).

show_variables(Instance) :-
    format("    instance variables of ~w:~n", [Instance]),
    forall(inst(Instance, Var, Value),
           format("        ~w = ~q~n", [Var, Value])).
