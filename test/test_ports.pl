/*  Tests of library(proloop/ports): connecting ports to devices and
    port :: write_robot/read_robot in methods.
*/
:- module(test_ports, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(proloop)).
:- use_module(library(proloop/cell)).

class(tp_device, object, []).

method(send(Command)) :-
    port :: write_robot(Command).
method(ask(Command, Reply)) :-
    port :: [write_robot(Command), read_robot(Reply)].
method(receive(Reply)) :-
    port :: read_robot(Reply).
method(unknown_port_message) :-
    port :: rewind.

message_text(Term, Text) :-
    phrase('$messages':translate_message(Term), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

error_text(Goal, Text) :-
    catch(Goal, E, true),
    nonvar(E),
    message_text(E, Text).

%   with_default_cell(-Cell, :Goal) runs Goal with the default cell open
%   and every port free, and frees them and closes the cell afterwards.
with_default_cell(Cell, Goal) :-
    setup_call_cleanup(( free_ports, cell_open(default, Cell, [mode(fast)]) ),
                       Goal,
                       ( free_ports, catch(cell_close(Cell), _, true) )).

free_ports :-
    forall(between(1, 4, Port), disconnect_port(Port)).

with_instance(Name, Port, Goal) :-
    setup_call_cleanup(tp_device :: create(Name, Port),
                       Goal,
                       Name :: destroy).

:- begin_tests(ports).

test(port_below_range, [throws(error(domain_error(port, 0), _))]) :-
    connect_port(0, stream(user_input, user_output)).
test(port_above_range, [throws(error(domain_error(port, 5), _))]) :-
    connect_port(5, stream(user_input, user_output)).
test(port_not_integer, [throws(error(type_error(integer, one), _))]) :-
    connect_port(one, stream(user_input, user_output)).
test(port_unbound, [throws(error(instantiation_error, _))]) :-
    connect_port(_, stream(user_input, user_output)).
test(device_unknown_kind, [throws(error(domain_error(port_device, printer(lp0)), _))]) :-
    connect_port(1, printer(lp0)).
test(device_unbound, [throws(error(instantiation_error, _))]) :-
    connect_port(1, _).

test(arm_not_in_cell, [throws(error(existence_error(arm, arm9), _))]) :-
    with_default_cell(Cell, connect_port(1, arm(Cell, arm9))).
test(reader_not_in_cell, [throws(error(existence_error(reader, scanner), _))]) :-
    with_default_cell(Cell, connect_port(1, reader(Cell, scanner))).
test(closed_cell, [throws(error(existence_error(cell, _), _))]) :-
    cell_open(default, Cell, []),
    cell_close(Cell),
    connect_port(1, arm(Cell, arm1)).

test(connect_and_list, [Connections == [1-arm(Cell, arm1), 2-reader(Cell, reader)]]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        connect_port(2, reader(Cell, reader)),
                        findall(P-D, port_connection(P, D), Connections) )).

test(connect_again_same_device) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        connect_port(1, arm(Cell, arm1)),
                        findall(D, port_connection(1, D), [arm(Cell, arm1)]) )).

test(connect_taken_port, [throws(error(permission_error(connect, port, 1), _))]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        connect_port(1, arm(Cell, arm2)) )).

test(disconnect) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        disconnect_port(1),
                        \+ port_connection(1, _),
                        disconnect_port(1),
                        connect_port(1, arm(Cell, arm2)) )).

test(disconnect_out_of_range, [throws(error(domain_error(port, 9), _))]) :-
    disconnect_port(9).

test(cell_ports, [Connections == [1-arm(Cell, arm1), 2-arm(Cell, arm2), 3-reader(Cell, reader)]]) :-
    with_default_cell(Cell, connect_cell_ports(Cell, Connections)),
    \+ port_connection(_, _).

test(cell_ports_too_many, [throws(error(resource_error(ports), _))]) :-
    findall(arm(Name, [base(X, 0, 0)]),
            ( between(1, 5, I), atom_concat(a, I, Name), X is I*1000 ),
            Arms),
    setup_call_cleanup(( free_ports, cell_open(Arms, Cell, []) ),
                       connect_cell_ports(Cell, _),
                       ( free_ports, cell_close(Cell) )).

test(create_port_out_of_range, [throws(error(domain_error(port, 7), _))]) :-
    tp_device :: create(tp_seven, 7).

test(instance_without_port, [throws(error(existence_error(port, tp_none), _))]) :-
    with_instance(tp_none, none, tp_none :: send("NT")).

test(port_not_connected, [throws(error(existence_error(port_connection, 4), _))]) :-
    free_ports,
    with_instance(tp_four, 4, tp_four :: send("NT")).

test(instance_device_without_port, [throws(error(existence_error(port, tp_none2), _))]) :-
    with_instance(tp_none2, none, instance_device(tp_none2, _)).

test(write_and_read_arm, [Reply == "160.0,0.0,371.0,-90.0,0.0"]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_arm, 1, tp_arm :: ask("WH", Reply)) )).

test(command_moves_arm, [Where == "300.0,0.0,200.0,-90.0,0.0"]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_mover, 1,
                                      tp_mover :: [ send("MP 300,0,200,-90,0"),
                                                    ask("WH", Where) ]) )).

test(replies_in_order, [Replies == ["0", "160.0,0.0,371.0,-90.0,0.0"]]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_order, 1,
                                      ( tp_order :: [send("ER"), send("NT"), send("WH"),
                                                     receive(R1), receive(R2)] )) )),
    Replies = [R1, R2].

test(no_reply_waiting, [throws(error(existence_error(robot_reply, 1), _))]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_silent, 1, tp_silent :: ask("NT", _)) )).

test(command_not_text, [throws(error(type_error(text, 42), _))]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_number, 1, tp_number :: send(42)) )).

test(unknown_port_message, [throws(error(existence_error(method, rewind/0), _))]) :-
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_rewind, 1, tp_rewind :: unknown_port_message) )).

test(reader_reads, [Result == code('4711')]) :-
    with_default_cell(Cell,
                      ( cell_set_conveyor_speed(Cell, conveyor, 0),
                        cell_add_workpiece(Cell, workpiece(n1, [at(0, -300, 116), barcode('4711')])),
                        cell_wait(Cell, 0.3),
                        connect_port(3, reader(Cell, reader)),
                        with_instance(tp_reader, 3, tp_reader :: ask("RD", Result)) )).

test(reader_fault_reply, [Result = read_error(2, _)]) :-
    with_default_cell(Cell,
                      ( cell_reader_faults(Cell, reader, script([read_error(2)])),
                        connect_port(3, reader(Cell, reader)),
                        with_instance(tp_reader2, 3, tp_reader2 :: ask("RD", Result)) )).

test(reader_bad_command, [throws(error(domain_error(reader_command, "WH"), _))]) :-
    with_default_cell(Cell,
                      ( connect_port(3, reader(Cell, reader)),
                        with_instance(tp_reader3, 3, tp_reader3 :: send("WH")) )).

test(stream_device, [Reply == "WH"]) :-
    free_ports,
    pipe(In, Out),
    setup_call_cleanup(connect_port(2, stream(In, Out)),
                       with_instance(tp_line, 2, tp_line :: ask("WH", Reply)),
                       ( disconnect_port(2), close(In), close(Out) )).

test(messages) :-
    error_text(connect_port(5, stream(user_input, user_output)), T1),
    assertion(sub_string(T1, _, _, _, "1..4")),
    error_text(tp_device :: create(tp_bad_port, 7), T1a),
    assertion(sub_string(T1a, _, _, _, "1..4")),
    error_text(connect_port(1, printer(lp0)), T1b),
    assertion(sub_string(T1b, _, _, _, "is not a device")),
    message_text(error(existence_error(port, r), port(r, none)), T2),
    assertion(sub_string(T2, _, _, _, "has no port")),
    message_text(error(existence_error(port_connection, 2), port(r, 2)), T3),
    assertion(sub_string(T3, _, _, _, "not connected")),
    message_text(error(permission_error(connect, port, 1), connected_to(arm(c, a))), T4),
    assertion(sub_string(T4, _, _, _, "disconnect_port/1")),
    with_default_cell(Cell,
                      ( connect_port(1, arm(Cell, arm1)),
                        with_instance(tp_silent2, 1, error_text(tp_silent2 :: receive(_), T5)) )),
    assertion(sub_string(T5, _, _, _, "no reply waiting on port 1 of tp_silent2")).

%   Errors of the same formal terms raised elsewhere, without a port
%   context, keep their standard messages.
test(foreign_errors_keep_their_messages) :-
    forall(member(E, [ error(domain_error(port, 5), _),
                       error(domain_error(port, 5), context(tcp_connect/2, _)),
                       error(domain_error(port_device, x), _),
                       error(existence_error(robot_reply, 1), _),
                       error(domain_error(reader_command, "WH"), _),
                       error(_, port(1))
                     ]),
           ( message_text(E, Text),
             assertion(\+ sub_string(Text, _, _, _, "1..4")),
             assertion(\+ sub_string(Text, _, _, _, "is not a device")),
             assertion(\+ sub_string(Text, _, _, _, "no reply waiting")),
             assertion(\+ sub_string(Text, _, _, _, "understands only")) )).

:- end_tests(ports).
