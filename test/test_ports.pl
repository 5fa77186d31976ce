/*  Tests of library(proloop/ports): connecting ports to devices and
    port Op write_robot/read_robot in methods, with every operator.
*/
:- module(test_ports, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(aggregate)).
:- use_module(library(readutil)).
:- use_module(library(proloop)).
:- use_module(library(proloop/cell)).
:- use_module(lib/eventually).

class(tp_device, object, []).

method(send(Command)) :-
    port :: write_robot(Command).
method(ask(Command, Reply)) :-
    port :: [write_robot(Command), read_robot(Reply)].
method(receive(Reply)) :-
    port :: read_robot(Reply).
method(unknown_port_message) :-
    port :: rewind.

%   Example 4.2 of the book: reset :- port <Mode> [write_robot("RS")],
%   where Mode is any of the message passing operators (`::` is the
%   send/1 method above).
method(reset(par_i), [port :& [write_robot("RS")]]).
method(reset(par_ii), [port :<<: [write_robot("RS")]]).
method(reset(par_iii), [port :<< [write_robot("RS")]]).
method(reset(par_iii_second_spelling), [port << [write_robot("RS")]]).
method(reset(par_i_timeout), [par_i(port, [write_robot("RS")], 30)]).

method(par_i(Messages)) :-
    port :& Messages.
method(par_ii(Messages)) :-
    port :<<: Messages.
method(par_iii(Messages)) :-
    port :<< Messages.
method(post_then_write(Reply)) :-
    port :<<: read_robot(Reply),
    port :: write_robot("pong").
method(stop_then(seq)) :-
    emergency_stop,
    port :: write_robot("RS").
method(stop_then(par_iii)) :-
    emergency_stop,
    port :<< write_robot("RS").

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

%   with_line(+Port, -In, :Goal) runs Goal with Port connected to a line
%   that gives back what is written to it: a command written to the port
%   is the next line of In, and the next reply of the port.
with_line(Port, In, Goal) :-
    free_ports,
    pipe(In, Out),
    setup_call_cleanup(connect_port(Port, stream(In, Out)),
                       Goal,
                       ( disconnect_port(Port), close(In), close(Out) )).

%   next_line(+In, -Line) reads the next command from the line, waiting
%   10 s at most: a command that never comes fails the test rather than
%   hang it.
next_line(In, Line) :-
    wait_for_input([In], [In], 10),
    read_line_to_string(In, Line0),
    split_string(Line0, "", "\r", [Line]).

%   async_errors_soon(+N, -Errors) waits until N PAR_III problems are
%   kept and takes them, sorted.
async_errors_soon(N, Errors) :-
    eventually(errors_kept(N), 10),
    async_errors(Errors0),
    msort(Errors0, Errors).

errors_kept(N) :-
    aggregate_all(count, proloop_messages:async_error_(_, _, _), Count),
    Count >= N.

error_of(Goal, Error) :-
    catch(Goal, Error0, true),
    Error = Error0.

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

%   Example 4.2 of the book sends to the port with any message passing
%   mode, reset :- port <Mode> [write_robot("RS")].  The port takes each
%   operator with the meaning it has for objects: PAR_II as Definition
%   4.3, PAR_III as Definition 4.4 define them.

:- begin_tests(port_operators).

test(example_4_2_reset_through_port_par_i, [true(Line == "RS")]) :-
    with_line(2, In, with_instance(tp_reset_par_i, 2,
                                   ( tp_reset_par_i :: reset(par_i), next_line(In, Line) ))).
test(example_4_2_reset_through_port_par_i_timeout, [true(Line == "RS")]) :-
    with_line(2, In, with_instance(tp_reset_par_i_t, 2,
                                   ( tp_reset_par_i_t :: reset(par_i_timeout),
                                     next_line(In, Line) ))).
test(example_4_2_reset_through_port_par_ii, [true(Line == "RS")]) :-
    with_line(2, In, with_instance(tp_reset_par_ii, 2,
                                   ( tp_reset_par_ii :: reset(par_ii), next_line(In, Line) ))).
test(example_4_2_reset_through_port_par_iii, [true(Line == "RS")]) :-
    with_line(2, In, with_instance(tp_reset_par_iii, 2,
                                   ( tp_reset_par_iii :: reset(par_iii), next_line(In, Line) ))).
test(example_4_2_reset_through_port_par_iii_second_spelling, [true(Line == "RS")]) :-
    with_line(2, In, with_instance(tp_reset_par_iii2, 2,
                                   ( tp_reset_par_iii2 :: reset(par_iii_second_spelling),
                                     next_line(In, Line) ))).

%   The port is self's, whichever thread writes: two instances on two
%   ports each reach their own line.
test(port_is_the_senders, [true(Lines == ["RS", "RS"])]) :-
    free_ports,
    pipe(In1, Out1),
    pipe(In2, Out2),
    setup_call_cleanup(
        ( connect_port(1, stream(In1, Out1)), connect_port(3, stream(In2, Out2)) ),
        with_instance(tp_own_1, 1,
                      with_instance(tp_own_3, 3,
                                    ( tp_own_3 :: reset(par_iii),
                                      tp_own_1 :: reset(par_ii),
                                      next_line(In1, L1),
                                      next_line(In2, L2) ))),
        ( free_ports, maplist(close, [In1, Out1, In2, Out2]) )),
    Lines = [L1, L2].

%   PAR_I: the messages run at the same time and the sender waits for
%   all; the read gets the line that the write puts on it, which it could
%   not one after another in this order.
test(par_i_messages_at_the_same_time, [true(Reply == "ping")]) :-
    with_line(2, _, with_instance(tp_par_i, 2,
                                  tp_par_i :: par_i([read_robot(Reply), write_robot("ping")]))).

%   PAR_II: the list is posted and the sender goes on (here it writes the
%   line the posted read waits for); the reply is bound at the sync the
%   method does before it returns.
test(par_ii_sender_goes_on_results_at_sync, [true(Reply == "pong")]) :-
    with_line(2, _, with_instance(tp_par_ii, 2, tp_par_ii :: post_then_write(Reply))).
test(par_ii_list_in_order, [true(X-Y == "a"-"b")]) :-
    with_line(2, _, with_instance(tp_par_ii_order, 2,
                                  tp_par_ii_order :: par_ii([ write_robot("a"), write_robot("b"),
                                                              read_robot(X), read_robot(Y) ]))).

test(par_i_error_rethrown, [error(type_error(text, 42), _)]) :-
    with_line(2, _, with_instance(tp_par_i_42, 2, tp_par_i_42 :: par_i([write_robot(42)]))).
test(par_i_unknown_message, [error(existence_error(method, rewind/0), port(tp_par_i_rw, rewind))]) :-
    with_line(2, _, with_instance(tp_par_i_rw, 2, tp_par_i_rw :: par_i([rewind]))).
test(par_ii_error_at_sync, [error(type_error(text, 42), _)]) :-
    with_line(2, _, with_instance(tp_par_ii_42, 2, tp_par_ii_42 :: par_ii([write_robot(42)]))).

%   As every message, a port message is refused during an emergency stop.
test(seq_refused_in_emergency_stop,
     [true(E == proloop_stopped), cleanup(reset_emergency_stop)]) :-
    with_line(2, _, with_instance(tp_stop_seq, 2,
                                  ( catch(tp_stop_seq :: stop_then(seq), E, true),
                                    reset_emergency_stop ))).
test(par_iii_refused_in_emergency_stop,
     [true(E == proloop_stopped), cleanup(reset_emergency_stop)]) :-
    with_line(2, _, with_instance(tp_stop_par_iii, 2,
                                  ( catch(tp_stop_par_iii :: stop_then(par_iii), E, true),
                                    reset_emergency_stop ))).

%   PAR_III: no result, problems are kept for async_errors/1 under the
%   receiver port(Self).
test(par_iii_problems_kept,
     [Errors = [ async_error(port(tp_par_iii_bad), rewind,
                             exception(error(existence_error(method, rewind/0),
                                             port(tp_par_iii_bad, rewind)))),
                 async_error(port(tp_par_iii_bad), write_robot(42),
                             exception(error(type_error(text, 42), _)))
               ]]) :-
    async_errors(_),
    with_line(2, _, with_instance(tp_par_iii_bad, 2,
                                  ( tp_par_iii_bad :: par_iii([write_robot(42), rewind]),
                                    async_errors_soon(2, Errors) ))).

%   Whose port and which device are settled in the sender, when it sends:
%   a missing or unconnected port raises there, whatever the operator.
test(concurrent_send_without_port,
     [true(Errors == [E, E, E])]) :-
    E = error(existence_error(port, tp_no_port), port(tp_no_port, none)),
    with_instance(tp_no_port, none,
                  maplist([M, Error]>>error_of(tp_no_port :: M, Error),
                          [ par_i([write_robot("RS")]), par_ii([write_robot("RS")]),
                            par_iii([write_robot("RS")]) ],
                          Errors)).
test(concurrent_send_port_not_connected,
     [true(Errors == [E, E, E])]) :-
    free_ports,
    E = error(existence_error(port_connection, 4), port(tp_port_four, 4)),
    with_instance(tp_port_four, 4,
                  maplist([M, Error]>>error_of(tp_port_four :: M, Error),
                          [ par_i([write_robot("RS")]), par_ii([write_robot("RS")]),
                            par_iii([write_robot("RS")]) ],
                          Errors)).
test(concurrent_send_bad_messages,
     [true(Errors =@= [ error(type_error(list, [write_robot("RS")|T]),
                              port(tp_bad_list, [write_robot("RS")|T])),
                        error(instantiation_error, port(tp_bad_list, _)),
                        error(type_error(callable, 42), port(tp_bad_list, 42))
                      ])]) :-
    with_line(2, _, with_instance(tp_bad_list, 2,
                                  maplist([M, Error]>>error_of(tp_bad_list :: M, Error),
                                          [ par_iii([write_robot("RS")|T]),
                                            par_ii([write_robot("RS"), _]),
                                            par_i([write_robot("RS"), 42]) ],
                                          Errors))).

%   The port's mailbox goes with its instance.
test(port_mailbox_goes_with_instance, [true(Left == [])]) :-
    with_line(2, _,
              ( with_instance(tp_mailbox, 2,
                              ( tp_mailbox :: reset(par_ii),
                                assertion(proloop_mailbox:mailbox_(port(tp_mailbox), _, _, _)) )),
                findall(Q, proloop_mailbox:mailbox_(port(tp_mailbox), Q, _, _), Left) )).

test(object_device_must_be_named, [error(type_error(atom, 42), _)]) :-
    connect_port(4, object(42)).

:- end_tests(port_operators).
