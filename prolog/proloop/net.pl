:- module(proloop_net,
          [ net_open/1,                 % +Options
            net_close/0,
            net_node/1,                 % -Name
            net_peers/1,                % -Names
            net_export/1,               % +Instance
            net_unexport/1,             % +Instance
            net_exported/1              % ?Instance
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(aggregate)).
:- use_module(library(socket), [gethostname/1]).
:- use_module(native).
:- use_module(names, [name_entry/3]).
:- use_module(deadline, [default_timeout/1]).
:- use_module(mailbox, [activation_result/3, close_mailbox/1]).
:- use_module(dispatch, [deliver/2]).
% The hooks this library defines clauses of or calls.
:- use_module(messages, []).
:- use_module(objects, []).
:- use_module(workers, []).

/** <module> Objects across processes and hosts

A PROLoop program may live in several SWI-Prolog processes, on one host
or many, that talk over Eclipse Zenoh (docs/distribution.md).  Each
process opens one session with net_open/1 and exports the instances the
others may reach; every other object stays private.  The name server
then spans the processes: name_space/1 lists the names that live peers
export, a name a peer exports cannot be created here, and the four
operators work on a remote receiver as on a local one:

    ?- net_open([node(cell_a), listen(['tcp/127.0.0.1:7450'])]).
    ?- rv_m1 :: create(feeder, 1), net_export(feeder).

    % in another process
    ?- net_open([node(cell_b), connect(['tcp/127.0.0.1:7450'])]).
    ?- feeder :: where(Pose).

A message to a remote receiver and its reply cross as text: the message
list written canonically, answered by true(Messages) with the bindings,
false, or error(E).  So bindings come back by unification, a failure
fails, and an exception is raised again in the sender, an error(Formal,
Context) as error(Formal, remote(Node, Context)).  A remote SEQ send
gives the first solution of its method.  PAR_I and PAR_III run their
messages at the same time (PAR_III as one-way messages, whose problems
the peer reports back to async_errors/1); the PAR_II lists one sender
posts to one remote receiver run in the order posted.  Every wait is
bounded by the flag `proloop_timeout`, and emergency_stop/0 stops the
remote work this process started.  A peer that dies leaves the name
space within two seconds; calls waiting on it raise
existence_error(object, Name).

The receiving process dispatches a remote message only as a method of
an exported object, never as a goal, on serving threads of its own that
grow while methods wait (docs/distribution.md).
*/

:- dynamic
    session_/1,                         % Node
    exported_/1,                        % Instance
    called_/1,                          % Node: a peer this process sent work to
    contacted_/1,                       % Receiver: a remote one this process sent to
    generation_/1,                      % Generation: of the open session's threads
    server_/3.                          % Thread, Generation, permanent or temporary

%!  net_open(+Options) is det.
%
%   Opens this process's session.  Options:
%
%     - node(Name): the name of this process among its peers (default
%       Host-Pid)
%     - listen(Endpoints): where peers may connect, e.g.
%       ['tcp/127.0.0.1:7447'] (default: a free port on loopback only)
%     - connect(Endpoints): peers to connect to
%     - namespace(NS): the key space shared by the peers (default proloop)
%     - multicast(Bool): scout for peers by UDP multicast (default false)
%     - auth(usrpwd(User, Password)): only peers with these credentials
%
%   @error permission_error(open, net_session, Node) if a session is open
%   @error domain_error(net_option, Option) for an unknown option
%   @error domain_error(net_endpoint, E), domain_error(net_node, N),
%   domain_error(net_namespace, NS) for malformed ones
%   @error resource_error(net_session) if Zenoh cannot open the session

net_open(Options) :-
    must_be(list, Options),
    maplist(must_be_net_option, Options),
    default_node(DefaultNode),
    option(node(Node), Options, DefaultNode),
    option(namespace(Namespace), Options, proloop),
    option(listen(Listen), Options, ['tcp/127.0.0.1:0']),
    option(connect(Connect), Options, []),
    option(multicast(Multicast), Options, false),
    (   option(auth(usrpwd(User, Password)), Options)
    ->  true
    ;   User = '', Password = ''
    ),
    with_mutex(proloop_net,
               (   session_(Open)
               ->  permission_error(open, net_session, Open)
               ;   net_open_native(Node, Namespace, Listen, Connect, Multicast,
                                   User, Password, 1.0),
                   assertz(session_(Node)),
                   start_server
               )).

must_be_net_option(Option) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   net_option(Option)
    ->  true
    ;   domain_error(net_option, Option)
    ).

net_option(node(N)) :- atom(N).
net_option(namespace(N)) :- atom(N).
net_option(listen(L)) :- is_list(L), maplist(atom, L).
net_option(connect(L)) :- is_list(L), maplist(atom, L).
net_option(multicast(B)) :- is_of_type(boolean, B).
net_option(auth(usrpwd(U, P))) :- atom(U), U \== '', atomic(P).

default_node(Node) :-
    gethostname(Host0),
    atomic_list_concat(Parts, '.', Host0),
    Parts = [Host|_],
    current_prolog_flag(pid, Pid),
    format(atom(Node), '~w-~d', [Host, Pid]).

%!  net_close is det.
%
%   Closes the session: exported objects are unreachable again, the
%   names of peers leave the name space, and the mailboxes that sent to
%   remote receivers close.  Does nothing when no session is open; it
%   runs at halt.

net_close :-
    with_mutex(proloop_net,
               (   retract(session_(_))
               ->  stop_server,
                   forall(retract(contacted_(Receiver)), close_mailbox(Receiver)),
                   retractall(exported_(_)),
                   retractall(called_(_)),
                   net_close_native
               ;   true
               )).

:- at_halt(net_close).

%!  net_node(-Name) is det.
%
%   Name is this process's node name.
%
%   @error existence_error(net_session, proloop) if no session is open

net_node(Node) :-
    net_node_native(Node).

%!  net_peers(-Names) is det.
%
%   Names are the sorted node names of the live peers.

net_peers(Names) :-
    net_peers_native(Names).

%!  net_export(+Instance) is det.
%
%   Makes Instance reachable from the peers under its name.  No two
%   processes ever serve one name: the peers agree on one of them, also
%   when they export it at the same moment (docs/distribution.md).  An
%   exported instance that is destroyed is unexported.
%
%   @error existence_error(object, Instance) if it is no instance here
%   @error permission_error(create, object, Instance) if a live peer
%   serves the name

net_export(Instance) :-
    must_be(atom, Instance),
    (   name_entry(Instance, instance(_), _)
    ->  true
    ;   existence_error(object, Instance)
    ),
    (   exported_(Instance)
    ->  true
    ;   net_export_native(Instance),
        assertz(exported_(Instance))
    ).

%!  net_unexport(+Instance) is det.
%
%   Makes Instance private again.

net_unexport(Instance) :-
    must_be(atom, Instance),
    (   retract(exported_(Instance))
    ->  net_unexport_native(Instance)
    ;   true
    ).

%!  net_exported(?Instance) is nondet.
%
%   Instance is exported by this process.

net_exported(Instance) :-
    exported_(Instance).


                 /*******************************
                 *            SENDING           *
                 *******************************/

:- multifile
    proloop_names:remote_name/2,
    proloop_dispatch:remote_delivery/2,
    proloop_messages:remote_detached/2,
    proloop_messages:stop_robots/0,
    proloop_objects:receiver_released/1.

proloop_names:remote_name(Name, Node) :-
    session_(_),
    (   atom(Name)
    ->  \+ name_entry(Name, _, _),
        net_owner_native(Name, Node)
    ;   var(Name)
    ->  net_remote_names_native(Pairs),
        member(Name-Node, Pairs)
    ).

%   A remote SEQ send: the message goes as the list [Message]; the reply
%   binds it, fails or raises.

proloop_dispatch:remote_delivery(Receiver, Message) :-
    remote_call(Receiver, [Message], Reply),
    remote_outcome(Reply, Receiver, [Message]).

remote_call(Receiver, Messages, Reply) :-
    canonical_text(Messages, Payload),
    default_timeout(Timeout),
    note_contacted(Receiver),
    net_call_native(Receiver, Payload, Timeout, Text),
    term_string(Reply, Text).

%   The peers and the remote receivers this process sent to: the peers
%   an emergency stop reaches, the receivers whose mailboxes here (which
%   send PAR_II lists there in order) close with the session.
note_contacted(Receiver) :-
    (   contacted_(Receiver)
    ->  true
    ;   assertz(contacted_(Receiver))
    ),
    (   net_owner_native(Receiver, Node)
    ->  note_called(Node)
    ;   true
    ).

note_called(Node) :-
    (   called_(Node)
    ->  true
    ;   assertz(called_(Node))
    ).

remote_outcome(true(Bound), _, Messages) :-
    !,
    Messages = Bound.
remote_outcome(false, _, _) :-
    !,
    fail.
remote_outcome(error(Exception), Receiver, _) :-
    !,
    (   net_owner_native(Receiver, Node)
    ->  true
    ;   Node = unknown
    ),
    remote_exception(Exception, Node, Raised),
    throw(Raised).
remote_outcome(Reply, Receiver, _) :-
    throw(error(domain_error(net_reply, Reply), remote(Receiver, unknown))).

remote_exception(error(Formal, Context), Node, error(Formal, remote(Node, Context))) :- !.
remote_exception(Exception, _, Exception).

proloop_messages:remote_detached(Receiver, Messages) :-
    note_contacted(Receiver),
    forall(member(Message, Messages),
           ( canonical_text([Message], Payload),
             net_post_native(Receiver, Payload) )).

%   The emergency stop reaches the peers this process sent work to, and
%   the work this process serves for its peers; a clause of the hook must
%   succeed, also with no session open.
proloop_messages:stop_robots :-
    (   session_(_)
    ->  forall(called_(Node), catch(net_stop_native(Node), _, true)),
        stop_serving(everyone)
    ;   true
    ).

proloop_objects:receiver_released(Name) :-
    (   retract(exported_(Name))
    ->  catch(net_unexport_native(Name), _, true)
    ;   true
    ).

canonical_text(Term, Text) :-
    format(string(Text), '~k', [Term]).


                 /*******************************
                 *            SERVING           *
                 *******************************/

%   The serving threads wait for what arrives inside the session itself,
%   so a request reaches the thread that runs its method with no hop
%   between threads, and nothing on that path takes a lock.  A long
%   method never holds up another request for long: when what arrived
%   has waited 10 ms with every serving thread busy, the supervisor
%   starts another one, up to max_servers, which ends when it finds
%   nothing waiting.  A flood of short messages keeps the queue moving and
%   so adds no thread.  The threads of a session (its generation) end
%   with it.

max_servers(64).
permanent_servers(2).

start_server :-
    with_mutex(proloop_net_servers,
               (   (   retract(generation_(Previous))
                   ->  Generation is Previous + 1
                   ;   Generation = 1
                   ),
                   assertz(generation_(Generation)),
                   permanent_servers(Permanent),
                   forall(between(1, Permanent, _),
                          start_serving_thread(Generation, permanent))
               )),
    thread_create(supervise(Generation), _, [detached(true)]).

%   Runs with the mutex proloop_net_servers held.
start_serving_thread(Generation, Role) :-
    thread_create(serve_loop(Generation, Role), Thread, [detached(true)]),
    assertz(server_(Thread, Generation, Role)).

%   A new generation makes every thread of the old one leave: the idle
%   ones and the supervisor within a slice of their wait, the busy ones
%   when their method is done.
stop_server :-
    with_mutex(proloop_net_servers,
               (   retract(generation_(Generation))
               ->  Next is Generation + 1,
                   assertz(generation_(Next))
               ;   true
               )).

supervise(Generation) :-
    (   \+ generation_(Generation)
    ->  true
    ;   catch(net_wait_stalled_native(0.1), Error, true)
    ->  (   var(Error)
        ->  with_mutex(proloop_net_servers, add_serving_thread(Generation)),
            supervise(Generation)
        ;   closed_session(Error)
        ->  true
        ;   print_message(error, Error)
        )
    ;   supervise(Generation)
    ).

closed_session(error(existence_error(net_session, _), _)).

add_serving_thread(Generation) :-
    max_servers(Max),
    aggregate_all(count, server_(_, Generation, _), Count),
    (   Count < Max,
        generation_(Generation)
    ->  start_serving_thread(Generation, temporary)
    ;   true
    ).

%   A temporary thread serves until it finds nothing waiting.
serve_loop(Generation, Role) :-
    (   \+ generation_(Generation)
    ->  leave_servers
    ;   role_wait(Role, Wait),
        catch(net_next_incoming_native(Wait, Incoming), Error, true)
    ->  (   var(Error)
        ->  catch(ignore(take(Incoming)), Problem, print_message(error, Problem)),
            serve_loop(Generation, Role)
        ;   closed_session(Error)
        ->  leave_servers
        ;   print_message(error, Error),
            leave_servers
        )
    ;   Role == temporary
    ->  leave_servers
    ;   serve_loop(Generation, Role)                    % nothing came
    ).

role_wait(permanent, 0.1).
role_wait(temporary, 0).

leave_servers :-
    thread_self(Me),
    with_mutex(proloop_net_servers, retractall(server_(Me, _, _))).

take(request(Id, Name, Payload, From)) :-
    serving(From, serve_request(Id, Name, Payload)).
take(one_way(Name, Payload, From)) :-
    serving(From, serve_one_way(Name, Payload, From)).
take(report(_From, Payload)) :-
    (   catch(term_string(async_error(Receiver, Message, Problem), Payload), _, fail)
    ->  proloop_workers:detached_problem(async(Receiver, Message), Problem)
    ;   true
    ).
take(stop(From)) :-
    stop_serving(peer(From)).

%   serving(+From, :Goal): Goal runs the work of the peer From, which
%   that peer's emergency stop interrupts (stop_serving/1).
serving(From, Goal) :-
    setup_call_cleanup(
        nb_setval(proloop_net_serving, From),
        Goal,
        nb_setval(proloop_net_serving, '')).

%   stop_serving(+Whose): Whose is peer(Node) or `everyone`.  Every
%   serving thread checks in itself whether it runs such work: the one
%   to stop is known only there, at that moment.
stop_serving(Whose) :-
    forall(server_(Thread, _, _),
           catch(thread_signal(Thread, proloop_net:stop_if_serving(Whose)), _, true)).

:- public stop_if_serving/1.

stop_if_serving(Whose) :-
    (   nb_current(proloop_net_serving, Serving),
        Serving \== '',
        (   Whose == everyone
        ->  true
        ;   Whose == peer(Serving)
        )
    ->  throw(proloop_stopped)
    ;   true
    ).

serve_request(Id, Name, Payload) :-
    request_reply(Name, Payload, Reply),
    canonical_text(Reply, Text),
    net_reply_native(Id, Text).

request_reply(Name, Payload, Reply) :-
    (   catch(term_string(Messages, Payload), Error, true),
        (   nonvar(Error)
        ->  Reply = error(Error)
        ;   exported_messages(Name, Messages, Reply)
        )
    ->  true
    ;   Reply = error(error(domain_error(net_request, Payload), _))
    ).

%   Only a proper list of messages to an exported object is run, each as
%   a method of that object.
exported_messages(Name, Messages, Reply) :-
    (   \+ exported_(Name)
    ->  Reply = error(error(existence_error(object, Name), _))
    ;   \+ is_list(Messages)
    ->  Reply = error(error(type_error(list, Messages), _))
    ;   activation_result(deliver_each(Messages, Name), Messages, Result),
        result_reply(Result, Reply)
    ).

deliver_each([], _).
deliver_each([Message|Messages], Name) :-
    deliver(Name, Message),
    !,
    deliver_each(Messages, Name).

result_reply(true(Messages), true(Messages)).
result_reply(failed, false).
result_reply(exception(E), error(E)).

serve_one_way(Name, Payload, From) :-
    request_reply(Name, Payload, Reply),
    (   Reply = true(_)
    ->  true
    ;   From == ''
    ->  true
    ;   catch(term_string([Message], Payload), _, Message = Payload),
        (   Reply == false
        ->  Problem = failed
        ;   Reply = error(E),
            Problem = exception(E)
        ),
        canonical_text(async_error(Name, Message, Problem), Text),
        catch(net_report_native(From, Text), _, true)
    ).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

:- multifile prolog:message//1.

prolog:message(error(Formal, Context)) -->
    { nonvar(Context),
      Context = remote(Node, Inner),
      nonvar(Formal)
    },
    '$messages':translate_message(error(Formal, Inner)),
    [ nl, '  (raised by the peer ~q)'-[Node] ].
prolog:message(error(Formal, _)) -->
    { nonvar(Formal),
      Formal = existence_error(net_session, proloop)
    },
    [ 'No PROLoop network session is open (see net_open/1)' ].
