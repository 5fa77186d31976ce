/*  Tests of library(proloop/net): objects in other processes, reached
    over Zenoh on 127.0.0.1 with multicast off.  The peers are swipl
    processes this file starts on free ports and stops by their process
    ids, also when a test fails.
*/
:- module(test_net, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(process)).
:- use_module(library(socket)).
:- use_module(library(readutil)).
:- use_module(library(proloop)).
:- use_module(library(proloop/net)).
:- use_module(lib/eventually).

checkout(Top) :-
    module_property(test_net, file(Here)),
    file_directory_name(Here, TestDir),
    file_directory_name(TestDir, Top).

free_port(Port) :-
    tcp_socket(Socket),
    tcp_bind(Socket, '127.0.0.1':Port),
    tcp_close_socket(Socket).

endpoint(Port, Endpoint) :-
    format(atom(Endpoint), 'tcp/127.0.0.1:~d', [Port]).

%   start_peer(+Node, +Listen, +Connect, +Auth, -Peer): a peer process
%   (test/programs/net_peer.pl) that exports `far` and has printed
%   `ready.`; start_peer/6 names what it exports (`none`: nothing).
start_peer(Node, Listen, Connect, Auth, Peer) :-
    start_peer(Node, Listen, Connect, far, Auth, Peer).

start_peer(Node, Listen, Connect, Exports, Auth, peer(Pid, In, Out)) :-
    checkout(Top),
    format(atom(Library), 'library=~w/prolog', [Top]),
    format(atom(Program), '~w/test/programs/net_peer.pl', [Top]),
    append([Node, Listen, Connect, Exports], Auth, Arguments),
    process_create(path(swipl), ['-p', Library, Program, '--'|Arguments],
                   [stdin(pipe(In)), stdout(pipe(Out)), stderr(std), process(Pid)]),
    Peer = peer(Pid, In, Out),
    catch(peer_read(Peer, Ready), Error, (stop_peer(Peer), throw(Error))),
    (   Ready == ready
    ->  true
    ;   stop_peer(Peer),
        throw(error(domain_error(peer_ready, Ready), _))
    ).

peer_read(peer(_, _, Out), Term) :-
    (   wait_for_input([Out], [_], 20)
    ->  read_term(Out, Term, [])
    ;   throw(error(timeout_error(peer_answer, 20), _))
    ).

peer_send(peer(_, In, _), Goal) :-
    format(In, '~q.~n', [Goal]),
    flush_output(In).

peer_do(Peer, Goal, Result) :-
    peer_send(Peer, Goal),
    peer_read(Peer, Result).

stop_peer(peer(Pid, In, Out)) :-
    catch(process_kill(Pid, 9), _, true),
    catch(process_wait(Pid, _, [timeout(10)]), _, true),
    catch(close(In, [force(true)]), _, true),
    catch(close(Out, [force(true)]), _, true).

%   with_peer(-Peer, :Goal): Goal with a peer `peer_a` that exports `far`,
%   and this process connected to it as `test_main`.
with_peer(Peer, Goal) :-
    with_peer([], Peer, [], Goal).

with_peer(PeerAuth, Peer, MyOptions, Goal) :-
    free_port(PeerPort), endpoint(PeerPort, PeerEndpoint),
    free_port(MyPort), endpoint(MyPort, MyEndpoint),
    setup_call_cleanup(
        start_peer(peer_a, PeerEndpoint, none, PeerAuth, Peer),
        setup_call_cleanup(
            net_open([node(test_main), listen([MyEndpoint]), connect([PeerEndpoint])|MyOptions]),
            Goal,
            net_close),
        stop_peer(Peer)).

visible(Name) :-
    name_space(Names),
    memberchk(Name, Names).

with_far(Goal) :-
    with_peer(_, ( eventually(visible(far), 10), Goal )).

:- dynamic seen_error/1.

%   The PAR_III problems reported so far: async_errors/1 clears what it
%   gives.
async_errors_so_far(Errors) :-
    async_errors(New),
    forall(member(E, New), assertz(seen_error(E))),
    findall(E, seen_error(E), Errors).

net_peer_serves(Name) :-
    proloop_native:net_owner_native(Name, _).

:- begin_tests(net_operators).

test(seq_binds, [true(X == hello)]) :-
    with_far(far :: echo(hello, X)).
test(seq_list_in_order, [true(Items == [1, 2, 3])]) :-
    with_far(far :: [add(1), add(2), add(3), items(Items)]).
test(failure_fails, [fail]) :-
    with_far(far :: refuse).
test(exception_names_the_peer, [true(Node == peer_a)]) :-
    with_far(catch(far :: explode,
                   error(domain_error(nt_thing, 42), remote(Node, _)),
                   true)).
test(a_message_is_never_a_goal) :-
    with_far(( catch(far :: halt, error(Formal, _), true),
               far :: echo(still_here, X) )),
    assertion(Formal == existence_error(method, halt/0)),
    assertion(X == still_here).
test(private_objects_are_unreachable, [true(Formal == existence_error(object, hidden))]) :-
    with_far(catch(hidden :: echo(x, _), error(Formal, _), true)).
test(par_i_binds_all, [true(A-B == a-b)]) :-
    with_far(far :& [echo(a, A), echo(b, B)]).
test(par_ii_lists_run_in_the_order_posted, [true(Items == Expected)]) :-
    numlist(1, 40, Expected),
    with_far(( forall(member(I, Expected), far :<<: add(I)),
               sync,
               far :: items(Items) )).
test(par_ii_binds_at_sync, [true(X == posted)]) :-
    with_far(( far :<<: echo(posted, X), sync )).
test(par_iii_errors_come_back) :-
    async_errors(_),
    with_far(( far :<< [refuse, explode],
               eventually(( async_errors_so_far(Errors), length(Errors, 2) ), 10) )),
    assertion(memberchk(async_error(far, refuse, failed), Errors)),
    assertion(memberchk(async_error(far, explode, exception(error(domain_error(nt_thing, 42), _))),
                        Errors)).

%   Three methods that block until released keep busy more serving
%   threads than a session starts with: the release can only run on a
%   thread added for it, and the added threads end when idle.
test(blocked_methods_do_not_hold_up_another_request, [true(Left == 2)]) :-
    with_far(( forall(between(1, 3, _), far :<< block),
               far :: release(3),
               eventually(( far :: serving_threads(Left), Left == 2 ), 20) )).
test(proloop_timeout_bounds_a_remote_wait, [true(Caught == time_limit_exceeded)]) :-
    current_prolog_flag(proloop_timeout, Old),
    with_far(setup_call_cleanup(
                 set_prolog_flag(proloop_timeout, 0.5),
                 catch(far :: nap(5), Caught, true),
                 set_prolog_flag(proloop_timeout, Old))).

:- end_tests(net_operators).

:- begin_tests(net_names).

test(remote_names_are_in_the_name_space) :-
    with_far(( name_space(Names), net_peers(Peers) )),
    assertion(memberchk(far, Names)),
    assertion(\+ memberchk(hidden, Names)),
    assertion(Peers == [peer_a]).
test(a_name_a_peer_serves_cannot_be_created_here,
     [error(permission_error(create, object, far), _)]) :-
    with_far(nn_class_for_net_test :: create(far, none)).
test(a_name_a_peer_serves_cannot_be_exported_here,
     [ setup(nn_class_for_net_test :: create(twin, none)),
       cleanup(twin :: destroy),
       error(permission_error(create, object, twin), _) ]) :-
    with_peer(Peer,
              ( peer_do(Peer, (nt_thing :: create(twin, none), net_export(twin)), true),
                eventually(net_peer_serves(twin), 10),
                net_export(twin) )).

test(unexported_names_leave) :-
    with_peer(Peer,
              ( eventually(visible(far), 10),
                peer_do(Peer, net_unexport(far), true),
                eventually(\+ visible(far), 10) )).
test(exactly_one_process_serves_a_name_exported_at_once) :-
    free_port(PA), endpoint(PA, EA),
    free_port(PB), endpoint(PB, EB),
    setup_call_cleanup(
        ( start_peer(race_a, EA, none, none, [], A),
          start_peer(race_b, EB, EA, none, [], B) ),
        forall(member(Name, [contested_1, contested_2, contested_3]),
               race(A, B, Name)),
        ( stop_peer(A), stop_peer(B) )).

race(A, B, Name) :-
    get_time(Now),
    At is Now + 1.0,
    Goal = ( nt_thing :: create(Name, none),
             get_time(T), W is At - T, ( W > 0 -> sleep(W) ; true ),
             net_export(Name) ),
    peer_send(A, Goal),
    peer_send(B, Goal),
    peer_read(A, RA),
    peer_read(B, RB),
    msort([RA, RB], Results),
    assertion(Results = [true, error(error(permission_error(create, object, Name), _))]).

:- end_tests(net_names).

%   A class of this process, for names a peer may serve as well.
class(nn_class_for_net_test, object, []).

:- begin_tests(net_failures).

test(a_killed_peer_leaves_and_its_callers_get_an_error) :-
    free_port(PA), endpoint(PA, EA),
    free_port(MyPort), endpoint(MyPort, Mine),
    start_peer(doomed_peer, EA, none, [], Peer),
    setup_call_cleanup(
        net_open([node(test_main), listen([Mine]), connect([EA])]),
        ( eventually(visible(far), 10),
          thread_create(far :: nap(30), Caller, []),
          sleep(0.3),
          stop_peer(Peer),
          get_time(Killed),
          eventually(\+ visible(far), 5),
          get_time(Gone),
          thread_join(Caller, Status) ),
        ( stop_peer(Peer), net_close )),
    Left is Gone - Killed,
    assertion(Left =< 2.0),
    assertion(Status = exception(error(existence_error(object, far), _))).
test(emergency_stop_reaches_remote_work) :-
    async_errors(_),
    retractall(seen_error(_)),
    with_far(( far :<< nap(30),
               sleep(0.5),
               setup_call_cleanup(
                   emergency_stop,
                   eventually(( async_errors_so_far(Errors),
                                memberchk(async_error(far, nap(30), exception(proloop_stopped)),
                                          Errors) ),
                              10),
                   reset_emergency_stop) )).
test(wrong_credentials_see_nothing) :-
    with_peer([secret_user, right], _, [auth(usrpwd(secret_user, wrong))],
              ( sleep(2),
                catch(far :: echo(x, _), error(Formal, _), true) )),
    assertion(Formal == existence_error(object, far)).
test(right_credentials_reach_the_peer, [true(X == x)]) :-
    with_peer([secret_user, right], _, [auth(usrpwd(secret_user, right))],
              ( eventually(visible(far), 10),
                far :: echo(x, X) )).

%   Another language: the eclipse-zenoh package alone, in the virtual
%   environment the Makefile makes, calls `far` with a query.
test(a_python_client_calls_an_exported_object, [true(Reply == "true([echo(hello,hello)])")]) :-
    checkout(Top),
    format(atom(Python), '~w/.venv/bin/python', [Top]),
    format(atom(Client), '~w/test/python/zenoh_client.py', [Top]),
    free_port(PeerPort), endpoint(PeerPort, PeerEndpoint),
    setup_call_cleanup(
        start_peer(peer_a, PeerEndpoint, none, [], Peer),
        python_reply(Python, Client, PeerEndpoint, Status, Text),
        stop_peer(Peer)),
    assertion(Status == 0),
    split_string(Text, "", " \n", [Reply]).

:- end_tests(net_failures).

%   python_reply(+Python, +Client, +Endpoint, -Status, -Text): runs the
%   client for 30 s at most; it is killed by its process id whatever
%   happens.
python_reply(Python, Client, Endpoint, Status, Text) :-
    setup_call_cleanup(
        process_create(Python, [Client, Endpoint, far, "[echo(hello,_)]"],
                       [stdout(pipe(Out)), process(Pid)]),
        ( read_string(Out, _, Text),
          process_wait(Pid, Status0, [timeout(30)]),
          ( Status0 = exit(Status) -> true ; Status = Status0 ) ),
        ( catch(process_kill(Pid, 9), _, true),
          catch(process_wait(Pid, _, [timeout(5)]), _, true),
          close(Out, [force(true)]) )).
