/*  Tests of library(proloop/network): topologies, routes, link timing,
    and objects on nodes in virtual time.
*/
:- module(test_network, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(process)).
:- use_module(library(sgml)).
:- use_module(library(proloop)).
:- use_module(library(proloop/network)).
:- use_module(programs/network_nodes).
:- use_module(lib/eventually).

%   Round figures, so that the expected times can be written out.
options([link_rate(1.0e6), startup(1.0e-5), hop(1.0e-6), switch(0)]).

with_network(Topology, Extra, Net, Goal) :-
    options(Options0),
    append(Extra, Options0, Options),
    setup_call_cleanup(
        network_open(Topology, Net, Options),
        Goal,
        network_close(Net)).

%   with_nodes(+Topology, +Extra, +Placement, -Net, :Goal): Goal with the
%   instances of Placement, Name-Node pairs, created and placed.

with_nodes(Topology, Extra, Placement, Net, Goal) :-
    setup_call_cleanup(
        forall(member(Name-_, Placement), nn_node :: create(Name, none)),
        with_network(Topology, Extra, Net,
                     ( forall(member(Name-Node, Placement), network_place(Net, Name, Node)),
                       Goal )),
        forall(member(Name-_, Placement), catch(Name :: destroy, _, true))).

%   messages(+Net, -Messages): the messages of Net's events, in the order
%   they were sent, as m(From, To, Bytes, Depart, Arrive).
messages(Net, Messages) :-
    network_events(Net, Events),
    findall(m(From, To, Bytes, Depart, Arrive),
            member(event(_, message(From, To, Bytes, Depart, Arrive, _)), Events),
            Messages).

close_to(Expected, Actual) :-
    abs(Expected - Actual) =< 1.0e-9 * max(1.0, abs(Expected)).

store_and_forward(Bytes, Hops, Seconds) :-
    Seconds is 1.0e-5 + Hops*(1.0e-6 + Bytes/1.0e6).

packets(P, Bytes, Hops, Seconds) :-
    Seconds is 1.0e-5 + Hops*1.0e-6 + (Bytes + (Hops-1)*min(P, Bytes))/1.0e6.

degrees(Net, Degrees) :-
    network_nodes(Net, N),
    network_links(Net, Links),
    Last is N - 1,
    findall(D, ( between(0, Last, Node),
                 aggregate_all(count,
                               ( member(link(A, _, B, _), Links),
                                 ( A == Node ; B == Node ) ),
                               D) ),
            Degrees).

:- begin_tests(network_topologies).

topology_shape(Topology, Links, Degrees) :-
    with_network(Topology, [], Net,
                 ( network_links(Net, Ls),
                   length(Ls, Links),
                   degrees(Net, Degrees) )).

test(pipeline, [true(L-D == 4-[1, 2, 2, 2, 1])]) :-
    topology_shape(pipeline(5), L, D).
test(ring, [true(L-D == 6-[2, 2, 2, 2, 2, 2])]) :-
    topology_shape(ring(6), L, D).
test(mesh, [true(L-D == 17-[2, 3, 3, 2, 3, 4, 4, 3, 2, 3, 3, 2])]) :-
    topology_shape(mesh(3, 4), L, D).
test(torus, [true(L-D == 24-[4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4])]) :-
    topology_shape(torus(3, 4), L, D).
test(hypercube, [true(L-D == 12-[3, 3, 3, 3, 3, 3, 3, 3])]) :-
    topology_shape(hypercube(3), L, D).
test(hypercube_four, [true(L-Ds == 32-[4])]) :-
    topology_shape(hypercube(4), L, D),
    sort(D, Ds).
test(single_node, [true(L-D == 0-[0])]) :-
    topology_shape(hypercube(0), L, D).
test(tree, [true(L-D == 6-[2, 3, 3, 1, 1, 1, 1])]) :-
    topology_shape(tree(7), L, D).
test(wiring, [true(L-D == 2-[1, 2, 1])]) :-
    topology_shape(wiring(3, [link(0, 0, 1, 0), link(1, 1, 2, 0)]), L, D).
test(links_name_their_ends) :-
    with_network(mesh(2, 2), [], Net, network_links(Net, Links)),
    forall(member(link(A, La, B, Lb), Links),
           ( assertion(A < B),
             assertion(between(0, 3, La)),
             assertion(between(0, 3, Lb)) )).

:- end_tests(network_topologies).

linked_path([_], _) :- !.
linked_path([A, B|Rest], Links) :-
    (   memberchk(link(A, _, B, _), Links)
    ;   memberchk(link(B, _, A, _), Links)
    ),
    !,
    linked_path([B|Rest], Links).

torus_distance(Rows, Cols, From, To, D) :-
    R1 is From // Cols, C1 is From mod Cols,
    R2 is To // Cols, C2 is To mod Cols,
    DR is abs(R1 - R2), DC is abs(C1 - C2),
    D is min(DR, Rows - DR) + min(DC, Cols - DC).

:- begin_tests(network_routes).

test(torus_route, [true(Hops == 4)]) :-
    with_network(torus(4, 4), [], Net, network_route(Net, 0, 10, Route)),
    length(Route, N),
    Hops is N - 1.
test(hypercube_route, [true(Route = [0, _, _, _, 15])]) :-
    with_network(hypercube(4), [], Net, network_route(Net, 0, 15, Route)).
test(pipeline_route, [true(Route == [4, 3, 2, 1])]) :-
    with_network(pipeline(5), [], Net, network_route(Net, 4, 1, Route)).
test(route_to_itself, [true(Route == [3])]) :-
    with_network(ring(5), [], Net, network_route(Net, 3, 3, Route)).
test(routes_follow_links_and_are_shortest) :-
    with_network(torus(3, 4), [], Net,
                 ( network_links(Net, Links),
                   forall(( between(0, 11, From), between(0, 11, To) ),
                          ( network_route(Net, From, To, Route),
                            network_route(Net, From, To, Again),
                            assertion(Route == Again),
                            assertion(linked_path(Route, Links)),
                            torus_distance(3, 4, From, To, D),
                            length(Route, N),
                            assertion(N =:= D + 1) )) )).

:- end_tests(network_routes).

:- begin_tests(network_errors).

test(hypercube_of_five, [error(domain_error(transputer_topology, hypercube(5)), _)]) :-
    network_open(hypercube(5), _, []).
test(unknown_topology, [error(domain_error(transputer_topology, star(3)), _)]) :-
    network_open(star(3), _, []).
test(five_links_on_a_node, [error(domain_error(transputer_topology, W), _)]) :-
    W = wiring(6, [link(0, 0, 1, 0), link(0, 1, 2, 0), link(0, 2, 3, 0),
                   link(0, 3, 4, 0), link(0, 4, 5, 0)]),
    network_open(W, _, []).
test(link_used_twice, [error(domain_error(transputer_topology, W), _)]) :-
    W = wiring(3, [link(0, 0, 1, 0), link(0, 0, 2, 0)]),
    network_open(W, _, []).
test(disconnected, [error(domain_error(connected_network, W), _)]) :-
    W = wiring(4, [link(0, 0, 1, 0), link(2, 0, 3, 0)]),
    network_open(W, _, []).
test(unbound_topology, [error(instantiation_error, _)]) :-
    network_open(_, _, []).
test(unknown_option, [error(domain_error(network_option, colour(red)), _)]) :-
    network_open(ring(3), _, [colour(red)]).
test(zero_rate, [error(domain_error(network_option, link_rate(0)), _)]) :-
    network_open(ring(3), _, [link_rate(0)]).
test(unknown_node_in_route, [error(existence_error(network_node, 9), _)]) :-
    with_network(ring(3), [], Net, network_route(Net, 0, 9, _)).
test(unknown_node_in_transfer, [error(existence_error(network_node, 7), _)]) :-
    with_network(ring(3), [], Net, network_transfer_time(Net, 10, 7, 0, _)).
test(second_network, [error(permission_error(open, network, ring(4)), _)]) :-
    with_network(ring(3), [], _, network_open(ring(4), _, [])).
test(closed_network, [error(existence_error(network, Net), _)]) :-
    network_open(ring(3), Net, []),
    network_close(Net),
    network_time(Net, _).
test(place_unknown_object, [error(existence_error(object, tn_nobody), _)]) :-
    with_network(ring(3), [], Net, network_place(Net, tn_nobody, 1)).
test(place_on_unknown_node, [error(existence_error(network_node, 3), _)]) :-
    with_nodes(ring(3), [], [tn_a-0], Net, network_place(Net, tn_a, 3)).
test(place_a_class, [error(existence_error(object, nn_node), _)]) :-
    with_network(ring(3), [], Net, network_place(Net, nn_node, 1)).
test(negative_work, [error(domain_error(nonneg_number, -1), _)]) :-
    work(-1).
test(error_messages_name_the_network) :-
    network_open(ring(3), Net, []),
    network_close(Net),
    catch(network_time(Net, _), E, true),
    message_to_codes(E, Text),
    assertion(sub_string(Text, _, _, _, "not open")).

message_to_codes(E, Text) :-
    phrase('$messages':translate_message(E), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

:- end_tests(network_errors).

:- begin_tests(network_timing).

test(store_and_forward_formula) :-
    with_network(pipeline(5), [], Net,
                 forall(( member(Bytes, [1, 100, 10000, 1000000]), between(0, 4, To) ),
                        ( network_transfer_time(Net, Bytes, 0, To, T),
                          (   To =:= 0
                          ->  Expected = 0.0
                          ;   store_and_forward(Bytes, To, Expected)
                          ),
                          assertion(close_to(Expected, T)) ))).
test(packets_formula) :-
    with_network(pipeline(5), [transfer(packets(64))], Net,
                 forall(( member(Bytes, [1, 64, 100, 10000]), between(1, 4, To) ),
                        ( network_transfer_time(Net, Bytes, 0, To, T),
                          packets(64, Bytes, To, Expected),
                          assertion(close_to(Expected, T)) ))).
test(a_message_in_an_idle_network_takes_the_formula) :-
    forall(( member(Mode, [store_and_forward, packets(8)]), between(1, 4, Node) ),
           with_nodes(pipeline(5), [transfer(Mode)], [tn_far-Node], Net,
                      ( tn_far :: echo(hello, _),
                        messages(Net, [m(0, Node, Bytes, Depart, Arrive)|_]),
                        network_transfer_time(Net, Bytes, 0, Node, T),
                        assertion(close_to(T, Arrive - Depart)) ))).
test(message_size_is_its_text, [true(Bytes-Reply == 13-17)]) :-
    with_nodes(ring(3), [], [tn_a-1], Net,
               ( tn_a :: echo(hello, _),
                 messages(Net, [m(0, 1, Bytes, _, _), m(1, 0, Reply, _, _)]) )).
test(contention_on_one_link) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( tn_a :& [echo(first, _), echo(second, _)],
                 messages(Net, Messages),
                 include([m(F, _, _, _, _)]>>(F == 0), Messages,
                         [m(0, 1, B1, D1, A1), m(0, 1, B2, D2, A2)]) )),
    assertion(D1 =:= D2),
    store_and_forward(B1, 1, T1),
    assertion(close_to(D1 + T1, A1)),
    assertion(close_to(A1 + B2/1.0e6, A2)).
test(same_node_costs_nothing, [true(Messages-Time == []-0.0)]) :-
    with_nodes(ring(3), [], [tn_a-0, tn_b-0], Net,
               ( tn_a :: relay(tn_b, echo(x, _)),
                 messages(Net, Messages),
                 network_time(Net, Time) )).

:- end_tests(network_timing).

%   Receivers of messages no other test sends, so that the dispatch
%   predicates of those messages hold their clauses alone.
class(tn_cycler, object, []).

method(tn_echo(X, X)).
method(tn_twice(X, Y)) :-
    Y is 2*X.

cycler_sends(Receivers) :-
    forall(member(Receiver, Receivers),
           ( Receiver :: tn_echo(a, _),
             Receiver :: tn_twice(1, _) )).

%   dispatch_footprint(+Receivers, -Footprint): the clauses, counts and
%   sizes of the dispatch predicates of the cyclers' messages, and the
%   bindings of Receivers; a size counts the erased clauses not yet
%   reclaimed.
dispatch_footprint(Receivers, footprint(Predicates, Bindings)) :-
    findall(Name/Arity-Clauses-Count-Rules-Size,
            ( member(Name/Arity, [tn_echo/2, tn_twice/2]),
              proloop_dispatch:message_table(Name, Arity, Predicate),
              DispatchArity is Arity + 2,
              functor(Head, Predicate, DispatchArity),
              findall(Head-Body, clause(proloop_dispatch:Head, Body), Clauses),
              predicate_property(proloop_dispatch:Head, number_of_clauses(Count)),
              predicate_property(proloop_dispatch:Head, number_of_rules(Rules)),
              predicate_property(proloop_dispatch:Head, size(Size)) ),
            Predicates),
    findall(Receiver-Signature,
            ( member(Receiver, Receivers),
              proloop_dispatch:binding(Receiver, Signature, _) ),
            Bindings0),
    msort(Bindings0, Bindings).

:- begin_tests(network_operators).

test(seq_goes_on_at_the_reply) :-
    with_nodes(pipeline(3), [], [tn_a-2], Net,
               ( tn_a :: echo(hello, X),
                 network_now(Node, Now),
                 messages(Net, [m(0, 2, B1, 0.0, A1), m(2, 0, B2, D2, A2)]) )),
    assertion(X == hello),
    assertion(Node == 0),
    store_and_forward(B1, 2, T1),
    store_and_forward(B2, 2, T2),
    assertion(close_to(T1, A1)),
    assertion(close_to(A1, D2)),
    assertion(close_to(A1 + T2, A2)),
    assertion(close_to(A2, Now)).
test(work_is_charged_to_the_receivers_node) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( tn_a :: compute(0.5),
                 network_now(_, Now),
                 messages(Net, [m(0, 1, _, _, A1), m(1, 0, _, D2, A2)]) )),
    assertion(close_to(A1 + 0.5, D2)),
    assertion(close_to(A2, Now)).
test(work_on_one_node_is_sequential) :-
    with_nodes(pipeline(2), [], [tn_a-1, tn_b-1], Net,
               ( tn_a :<< compute(1.0),
                 eventually(( network_time(Net, T), T >= 1.0 ), 10),
                 tn_b :: compute(1.0),
                 network_now(_, Now) )),
    assertion(Now > 2.0).
test(par_i_goes_on_at_the_last_reply) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( tn_a :& [compute_and_answer(0.25, _), compute_and_answer(1.0, _)],
                 network_now(_, Now),
                 messages(Net, Messages),
                 network_time(Net, End) )),
    findall(A, member(m(1, 0, _, _, A), Messages), Arrivals),
    max_list(Arrivals, Last),
    assertion(close_to(Last, Now)),
    assertion(close_to(End, Now)),
    assertion(Now > 1.25).
test(par_ii_goes_on_at_once_and_waits_at_sync) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( tn_a :<<: [compute(0.5), echo(x, X)],
                 network_now(_, Posted),
                 sync,
                 network_now(_, Synced),
                 messages(Net, [m(0, 1, _, 0.0, A1), m(1, 0, _, D2, A2)]) )),
    assertion(X == x),
    assertion(Posted =:= 0.0),
    assertion(close_to(A1 + 0.5, D2)),
    assertion(close_to(A2, Synced)).
test(par_ii_list_in_a_method_is_synced_before_the_reply) :-
    with_nodes(pipeline(3), [], [tn_a-1, tn_b-2], Net,
               ( tn_a :: post_and_sync(tn_b, compute(0.5)),
                 network_now(_, Now),
                 network_time(Net, End) )),
    assertion(close_to(End, Now)),
    assertion(Now > 0.5).
test(par_iii_goes_on_at_once) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( tn_a :<< compute(0.5),
                 network_now(_, Now),
                 eventually(( network_time(Net, T), T >= 0.5 ), 10) )),
    assertion(Now =:= 0.0).
test(failure_comes_back_as_a_reply, [true(Kind-Now == false-A2)]) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( ( tn_a :: refuse -> Kind = true ; Kind = false ),
                 network_now(_, Now),
                 messages(Net, [_, m(1, 0, 5, _, A2)]) )).
test(exception_comes_back_as_a_reply, [true(E-Back == nn_exploded-true)]) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net,
               ( catch(tn_a :: explode, E, true),
                 messages(Net, Messages),
                 ( memberchk(m(1, 0, _, _, _), Messages) -> Back = true ; Back = false ) )).
test(relay_passes_the_message_on) :-
    with_nodes(pipeline(3), [], [tn_a-1, tn_b-2], Net,
               ( tn_a :: relay(tn_b, echo(y, Y)),
                 messages(Net, Messages) )),
    assertion(Y == y),
    assertion(Messages = [m(0, 1, _, _, _), m(1, 2, _, _, _), m(2, 1, _, _, _), m(1, 0, _, _, _)]).
test(class_messages_cost_nothing, [true(Messages == [])]) :-
    with_network(pipeline(2), [], Net,
                 ( nn_node :: create(tn_made, none),
                   tn_made :: destroy,
                   messages(Net, Messages) )).
test(unplaced_objects_live_on_node_zero, [true(Nodes == [tn_a-1, tn_b-0])]) :-
    with_nodes(pipeline(2), [], [tn_a-1, tn_b-0], Net,
               ( nn_node :: create(tn_c, none),
                 findall(I-N, ( member(I, [tn_a, tn_b]), instance_node(I, Net, N) ), Nodes),
                 instance_node(tn_c, Net, C),
                 tn_c :: destroy )),
    assertion(C == 0).
test(destroyed_objects_leave_their_node) :-
    with_nodes(pipeline(2), [], [tn_gone-1], Net,
               ( tn_gone :: destroy,
                 nn_node :: create(tn_gone, none),
                 instance_node(tn_gone, Net, Node) )),
    assertion(Node == 0).
test(instance_node_enumerates) :-
    with_nodes(pipeline(3), [], [tn_a-1, tn_b-2], Net,
               findall(I-N, instance_node(I, Net, N), Pairs)),
    assertion(memberchk(tn_a-1, Pairs)),
    assertion(memberchk(tn_b-2, Pairs)).
test(no_network_no_time) :-
    nn_node :: create(tn_plain, none),
    call_cleanup(( tn_plain :: compute(10),
                   tn_plain :: echo(z, Z) ),
                 tn_plain :: destroy),
    assertion(Z == z),
    assertion(\+ network_now(_, _)),
    assertion(\+ instance_node(_, _, _)).
test(closing_restores_direct_calls) :-
    with_network(ring(3), [], _, true),
    nn_node :: create(tn_direct, none),
    call_cleanup(( tn_direct :: echo(z, _),
                   clause(proloop_dispatch:'echo/2'(tn_direct, _, _, _), Body) ),
                 tn_direct :: destroy),
    assertion(Body \= (proloop_network:_ *-> _ ; _)).
test(networks_opened_and_closed_leave_no_dispatch_clauses) :-
    Receivers = [tn_cycler_a, tn_cycler_b],
    setup_call_cleanup(
        forall(member(Name, Receivers), tn_cycler :: create(Name, none)),
        ( cycler_sends(Receivers),
          garbage_collect_clauses,
          dispatch_footprint(Receivers, Before),
          forall(between(1, 25, _),
                 ( with_network(pipeline(2), [], Net,
                                ( network_place(Net, tn_cycler_b, 1),
                                  cycler_sends(Receivers) )),
                   cycler_sends(Receivers) )),
          dispatch_footprint(Receivers, After) ),
        forall(member(Name, Receivers), Name :: destroy)),
    Before = footprint(Predicates, _),
    assertion(length(Predicates, 2)),
    assertion(After =@= Before).

:- end_tests(network_operators).

:- begin_tests(network_runs).

%   A program whose work on each node is sequential: three objects next
%   to node 0 of a cube each compute and ask a neighbour of their own,
%   over links no other message takes.
cube_program(Events, Time) :-
    Placement = [tn_x-1, tn_y-2, tn_z-4, tn_x2-3, tn_y2-6, tn_z2-5],
    with_nodes(hypercube(3), [], Placement, Net,
               ( tn_x :<<: [compute(0.1), relay(tn_x2, compute_and_answer(0.3, _))],
                 tn_y :<<: [compute(0.2), relay(tn_y2, compute_and_answer(0.2, _))],
                 tn_z :<<: [compute(0.3), relay(tn_z2, compute_and_answer(0.1, _))],
                 sync,
                 network_events(Net, Events0),
                 msort(Events0, Events),
                 network_time(Net, Time) )).

test(virtual_time_does_not_depend_on_the_load_of_the_machine) :-
    cube_program(Quiet, QuietTime),
    with_load(cube_program(Loaded, LoadedTime)),
    assertion(QuietTime == LoadedTime),
    assertion(Quiet == Loaded).

%   with_load(:Goal): Goal while two processes keep both cores busy; they
%   are stopped by their process ids whatever Goal does.
with_load(Goal) :-
    setup_call_cleanup(
        findall(Pid, ( between(1, 2, _),
                       process_create(path(sh), ['-c', 'while :; do :; done'],
                                      [process(Pid)]) ),
                Pids),
        Goal,
        forall(member(Pid, Pids),
               ( catch(process_kill(Pid, 9), _, true),
                 catch(process_wait(Pid, _, [timeout(10)]), _, true) ))).

test(cpu_time_is_charged_when_asked) :-
    with_nodes(pipeline(2), [], [tn_a-1], Net0,
               ( tn_a :: spin(200), network_time(Net0, Plain) )),
    with_nodes(pipeline(2), [cpu(1000)], [tn_a-1], Net1,
               ( tn_a :: spin(200), network_time(Net1, Charged) )),
    assertion(Charged > Plain).

test(stats_count_what_happened) :-
    with_nodes(pipeline(3), [], [tn_a-1, tn_b-2], Net,
               ( tn_a :: relay(tn_b, compute(0.5)),
                 network_stats(Net, Stats),
                 messages(Net, Messages) )),
    memberchk(messages(M), Stats),
    length(Messages, M),
    assertion(M == 4),
    memberchk(nodes(Nodes), Stats),
    memberchk(node(2, 1, Busy2), Nodes),
    assertion(Busy2 >= 0.5),
    memberchk(links(Links), Stats),
    aggregate_all(sum(C), member(link(_, _, C, _, _), Links), Carried),
    assertion(Carried =:= 4).        % four messages of one link each

test(pictures_are_svg) :-
    tmp_file_stream(text, Topology, S1), close(S1),
    tmp_file_stream(text, Timeline, S2), close(S2),
    with_nodes(torus(2, 3), [], [tn_a-4], Net,
               ( tn_a :: compute(0.1),
                 network_svg(Net, Topology),
                 network_timeline_svg(Net, Timeline) )),
    forall(member(File, [Topology, Timeline]),
           ( load_xml(File, [element(Root, _, _)], []),
             assertion(Root == svg),
             delete_file(File) )).

test(event_log_is_bounded) :-
    with_nodes(pipeline(2), [event_log(100)], [tn_a-1], Net,
               ( forall(between(1, 100, _), tn_a :: echo(x, _)),
                 network_events(Net, Events) )),
    Events = [event(_, discarded(N))|Kept],
    assertion(N > 0),
    length(Kept, K),
    assertion(K >= 100).

:- end_tests(network_runs).
