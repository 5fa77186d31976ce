/*  A peer process for the tests of library(proloop/net).

    swipl -p library=prolog test/programs/net_peer.pl -- Node Listen Connect Export [User Password]

    Opens a session as Node listening on Listen (and connecting to
    Connect unless it is `none`), with user/password authentication when
    given, creates the objects far and hidden, exports far unless Export
    is `none`, prints `ready.` and then runs the
    goals it reads from standard input, one term at a time, printing
    true., false. or error(E). for each; end of input halts.
*/
:- module(net_peer, []).
:- use_module(library(proloop)).
:- use_module(library(proloop/net)).

class(nt_thing, object, [items = [], ticks = 0]).

method(echo(X, X)).
method(add(X)) :-
    get_val(items, Items),
    append(Items, [X], More),
    set_val(items, More).
method(items(Items)) :-
    get_val(items, Items).
method(tick) :-
    exclusive(( get_val(ticks, N0), N is N0 + 1, set_val(ticks, N) )).
method(ticks(N)) :-
    get_val(ticks, N).
method(refuse) :-
    fail.
method(explode) :-
    domain_error(nt_thing, 42).
method(nap(Seconds)) :-
    sleep(Seconds).
method(where(Node)) :-
    net_node(Node).
method(block) :-                        % until a release/1 opens the gate
    thread_get_message(nt_gate, open).
method(release(N)) :-
    forall(between(1, N, _), thread_send_message(nt_gate, open)).
method(serving_threads(N)) :-
    aggregate_all(count, proloop_net:server_(_, _, _), N).

:- message_queue_create(_, [alias(nt_gate)]).

:- initialization(main, main).

main :-
    current_prolog_flag(argv, [Node, Listen, Connect, Export|Auth]),
    connect_option([Connect|Auth], Options),
    net_open([node(Node), listen([Listen])|Options]),
    nt_thing :: create(far, none),
    nt_thing :: create(hidden, none),
    (   Export == none
    ->  true
    ;   net_export(far)
    ),
    format("ready.~n"),
    flush_output,
    serve.

connect_option([], []).
connect_option([none|Rest], Options) :-
    !,
    auth_option(Rest, Options).
connect_option([Connect|Rest], [connect([Connect])|Options]) :-
    auth_option(Rest, Options).

auth_option([], []).
auth_option([User, Password], [auth(usrpwd(User, Password))]).

serve :-
    read_term(user_input, Goal, []),
    (   Goal == end_of_file
    ->  net_close
    ;   catch(( call(Goal) -> Result = true ; Result = false ), E, Result = error(E)),
        format("~q.~n", [Result]),
        flush_output,
        serve
    ).
