:- module(proloop_network,
          [ network_open/3,             % +Topology, -Net, +Options
            network_close/1,            % +Net
            network_nodes/2,            % +Net, -Count
            network_links/2,            % +Net, -Links
            network_route/4,            % +Net, +From, +To, -Nodes
            network_transfer_time/5,    % +Net, +Bytes, +From, +To, -Seconds
            network_send/6,             % +Net, +From, +To, +Bytes, +Depart, -Arrive
            network_place/3,            % +Net, +Instance, +Node
            instance_node/3,            % ?Instance, ?Net, ?Node
            work/1,                     % +Seconds
            network_now/2,              % -Node, -Seconds
            network_time/2,             % +Net, -Seconds
            network_stats/2,            % +Net, -Stats
            network_events/2,           % +Net, -Events
            network_svg/2,              % +Net, +File
            network_timeline_svg/2      % +Net, +File
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(filesex)).
:- use_module(native).
:- use_module(dispatch, [set_delivery_wrapper/1]).
:- use_module(names, [name_entry/3]).
% The hooks this library defines clauses of.
:- use_module(messages, []).
:- use_module(objects, []).

/** <module> The transputer network emulator

PROLoop ran on a network of T800 transputers, each with four links.  This
library puts the objects of a program on the nodes of such a network and
says what their messages and their work would cost there, in virtual
time: the program itself still runs on SWI-Prolog threads, as fast as
this machine runs it, while a discrete-event model in the native core
times every message between objects on different nodes over its route,
link by link, with a link direction carrying one message at a time.

    ?- network_open(hypercube(3), Net, []),
       network_place(Net, robot_1, 5),
       robot_1 :: swap,
       network_time(Net, T).

Virtual time follows causality.  Every thread has a place and a virtual
time: the top level and threads of its own start on node 0 at time 0.  A
message leaves at the sender's virtual time; its method starts when the
message has arrived and the receiver's node is free (with a process
switch), runs on the receiver's node, and its reply (the message with
its bindings, `false` or the exception) travels back.  A SEQ or PAR_I
sender goes on when the reply has arrived (PAR_I: the last of them), a
PAR_II sender at the sync that settles the list (a posted list travels
as one message, and its methods run one after another on the
receiver's node), a PAR_III sender at once.  Messages between objects on
one node, and messages to classes (whose code every node holds), cost
nothing.  A message's size is the byte length of its text, written
quoted with variables numbered from 'A', so that it does not depend on
the run.  work/1 charges computation to the node of the method that
calls it; with the option cpu(Factor) the processor time each method
uses on this machine, times Factor, is charged as well.

A program whose work on each node is sequential gets the same virtual
times on every run, whatever the load of the machine.  Messages that
threads send at the same time over one link direction take it in the
order they are sent, which the scheduling of this machine decides.

One network is open at a time; while it is open every message delivery
goes through the emulator (set_delivery_wrapper/1 of
library(proloop/dispatch)), and when it is closed deliveries call
methods directly again, so a program that opens no network pays nothing,
and one that has closed its network pays nothing more.
Open the network and place the objects before the program starts
sending.  The model, its defaults and their sources are in
docs/network.md.
*/

:- dynamic
    open_network_/3,                    % Net, Generation, CpuFactor
    placed_/2.                          % Instance, Node

% The place and time of a thread: the global variable '$proloop_network_at'
% holds at(Generation, Node, Time, CpuMark), Generation naming the open
% network, CpuMark the thread's processor time when it was last charged.
% The arrival times of the PAR_II lists the current activation posted
% and has not folded into its time yet are the backtrackable global
% variable '$proloop_network_pending', Generation-q(Front, Tail): an
% open list whose elements a sync binds, oldest first.

%!  network_open(+Topology, -Net, +Options) is det.
%
%   Opens a network of T800 nodes wired as Topology and unifies Net with
%   its handle, a blob.  Topology is pipeline(N), ring(N), mesh(Rows,
%   Cols), torus(Rows, Cols), hypercube(D) (D =< 4), tree(N) (binary) or
%   wiring(N, Links) with Links a list of link(A, La, B, Lb): node A's
%   link La (0..3) to node B's link Lb.  Nodes are 0..N-1.  Options:
%
%     - link_rate(BytesPerSecond): of a link direction
%     - startup(Seconds): the cost of starting a message
%     - hop(Seconds): the cost of each link a message passes
%     - transfer(Mode): store_and_forward, or packets(Bytes), which
%       passes a message on in packets of that many bytes
%     - switch(Seconds): a node's process switch at each activation
%     - cpu(Factor): also charge the measured processor time of each
%       method, times Factor (0, the default, charges none)
%     - event_log(N): how many of the latest events network_events/2
%       keeps at least (100..10^7)
%
%   The defaults are those of a T800 at 20 Mbit/s (docs/network.md).
%
%   @error domain_error(transputer_topology, Topology) for a node with
%   more than four links or another topology that is not one
%   @error domain_error(connected_network, Topology) for a wiring that
%   leaves nodes apart
%   @error domain_error(network_option, Option) for an unknown option or
%   a figure out of range
%   @error permission_error(open, network, Topology) while another
%   network is open

network_open(Topology, Net, Options) :-
    must_be(nonvar, Topology),
    must_be(list, Options),
    maplist(must_be_network_option, Options),
    network_defaults_native(Defaults),
    merge_options(Options, Defaults, Settings),
    option(link_rate(Rate0), Settings),
    option(startup(Startup0), Settings),
    option(hop(Hop0), Settings),
    option(switch(Switch0), Settings),
    option(transfer(Transfer), Settings, store_and_forward),
    option(cpu(Cpu0), Settings, 0),
    option(event_log(EventLog), Settings, 0),
    maplist(to_float, [Rate0, Startup0, Hop0, Switch0, Cpu0],
            [Rate, Startup, Hop, Switch, Cpu]),
    transfer_packet(Transfer, Packet),
    with_mutex(proloop_network,
               (   open_network_(_, _, _)
               ->  permission_error(open, network, Topology)
               ;   network_open_native(Topology, Rate, Startup, Hop, Packet, Switch,
                                       EventLog, Net0),
                   flag(proloop_network_generation, Generation, Generation + 1),
                   assertz(open_network_(Net0, Generation, Cpu)),
                   set_delivery_wrapper(proloop_network:timed_delivery)
               )),
    reclaim_dispatch_clauses,
    Net = Net0.

must_be_network_option(Option) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   network_option(Option)
    ->  true
    ;   domain_error(network_option, Option)
    ).

network_option(link_rate(R)) :- number(R), R > 0.
network_option(startup(S)) :- number(S), S >= 0.
network_option(hop(S)) :- number(S), S >= 0.
network_option(switch(S)) :- number(S), S >= 0.
network_option(cpu(F)) :- number(F), F >= 0.
network_option(event_log(N)) :- integer(N), N >= 0.
network_option(transfer(store_and_forward)).
network_option(transfer(packets(P))) :- integer(P), P > 0.

to_float(X, F) :-
    F is float(X).

transfer_packet(store_and_forward, 0).
transfer_packet(packets(P), P).

%!  network_close(+Net) is det.
%
%   Closes Net: its objects are placed nowhere any more and deliveries
%   call methods directly again.
%
%   @error existence_error(network, Net) if Net is not open

network_close(Net) :-
    with_mutex(proloop_network,
               (   open_network_(Open, _, _),
                   Open == Net
               ->  set_delivery_wrapper(none),
                   retractall(open_network_(_, _, _)),
                   retractall(placed_(_, _)),
                   network_close_native(Net)
               ;   network_close_native(Net)   % raises the existence error
               )),
    reclaim_dispatch_clauses.

%   reclaim_dispatch_clauses: set_delivery_wrapper/1 removes every
%   dispatch clause, and a removed clause stays in its predicate, for the
%   sends to pass over, until the clause garbage collector runs.  Running
%   it at once leaves nothing behind however often networks open and
%   close.  The clause removed last is reclaimed only once some clause
%   changes after it: at a close the network's own facts do.  With
%   nothing to reclaim it costs about 0.1 us.

reclaim_dispatch_clauses :-
    garbage_collect_clauses.

%!  network_nodes(+Net, -Count) is det.
%
%   Count is the number of nodes of Net, numbered 0..Count-1.

network_nodes(Net, Count) :-
    network_nodes_native(Net, Count).

%!  network_links(+Net, -Links) is det.
%
%   Links is the list of Net's links, each link(A, La, B, Lb) joining
%   node A's link La to node B's link Lb, with A < B.

network_links(Net, Links) :-
    network_links_native(Net, Links).

%!  network_route(+Net, +From, +To, -Nodes) is det.
%
%   Nodes is the route a message from node From to node To takes: a
%   shortest path, the same on every call, from From to To inclusive.
%
%   @error existence_error(network_node, Node) for a node Net lacks

network_route(Net, From, To, Nodes) :-
    must_be(nonneg, From),
    must_be(nonneg, To),
    network_route_native(Net, From, To, Nodes).

%!  network_transfer_time(+Net, +Bytes, +From, +To, -Seconds) is det.
%
%   Seconds is what a message of Bytes bytes from node From to node To
%   takes in an idle network: for h links of the route, startup +
%   h*(hop + Bytes/rate) when stored and forwarded, startup + h*hop +
%   (Bytes + (h-1)*min(P, Bytes))/rate in packets of P bytes, and 0 from
%   a node to itself.  A single message in an idle network takes exactly
%   this long.

network_transfer_time(Net, Bytes, From, To, Seconds) :-
    must_be(nonneg, Bytes),
    must_be(nonneg, From),
    must_be(nonneg, To),
    network_transfer_time_native(Net, Bytes, From, To, Seconds).

%!  network_send(+Net, +From, +To, +Bytes, +Depart, -Arrive) is det.
%
%   Times one message of Bytes bytes from node From, leaving at virtual
%   time Depart, as the messages of objects are timed: over the route,
%   after the messages already sent over its links.  Arrive is its
%   arrival at node To.  For models of communication that need no
%   objects, such as an all-to-all exchange.

network_send(Net, From, To, Bytes, Depart, Arrive) :-
    must_be(nonneg, From),
    must_be(nonneg, To),
    must_be(nonneg, Bytes),
    must_be(number, Depart),
    (   Depart >= 0
    ->  true
    ;   domain_error(nonneg_number, Depart)
    ),
    Time is float(Depart),
    network_send_native(Net, From, To, Bytes, Time, message, Arrive).

%!  network_place(+Net, +Instance, +Node) is det.
%
%   Puts Instance on Node of the open network Net; an instance placed
%   again moves.  Instances never placed live on node 0.  The place goes
%   when the instance is destroyed or the network closed.
%
%   @error existence_error(network, Net) if Net is not the open network
%   @error existence_error(object, Instance) if no instance has that name
%   @error existence_error(network_node, Node) for a node Net lacks

network_place(Net, Instance, Node) :-
    must_be(atom, Instance),
    must_be(nonneg, Node),
    open_network(Net),
    (   name_entry(Instance, instance(_), _)
    ->  true
    ;   existence_error(object, Instance)
    ),
    network_nodes_native(Net, Count),
    (   Node < Count
    ->  true
    ;   existence_error(network_node, Node)
    ),
    with_mutex(proloop_network,
               (   open_network_(Open, _, _),
                   Open == Net
               ->  retractall(placed_(Instance, _)),
                   assertz(placed_(Instance, Node))
               ;   existence_error(network, Net)
               )).

%!  instance_node(?Instance, ?Net, ?Node) is nondet.
%
%   True when Instance lives on Node of the open network Net: where it
%   was placed, else node 0.  Enumerates the instances when Instance is
%   unbound; fails when no network is open.
%
%   @error existence_error(network, Net) if Net is bound to a network
%   that is not open

instance_node(Instance, Net, Node) :-
    (   var(Net)
    ->  open_network_(Net, _, _)
    ;   open_network(Net)
    ),
    (   var(Instance)
    ->  name_entry(Instance, instance(_), _)
    ;   must_be(atom, Instance),
        name_entry(Instance, instance(_), _)
    ),
    object_node(Instance, Node0),
    Node = Node0.

open_network(Net) :-
    (   open_network_(Open, _, _),
        Open == Net
    ->  true
    ;   must_be(nonvar, Net),
        existence_error(network, Net)
    ).

object_node(Object, Node) :-
    (   placed_(Object, Node0)
    ->  Node = Node0
    ;   Node = 0
    ).

%!  work(+Seconds) is det.
%
%   Charges Seconds of computation to the node of the calling method (or
%   thread): its virtual time moves on by that much once the node is
%   free.  Does nothing while no network is open, so that a program runs
%   the same with and without one.
%
%   @error type_error(number, Seconds), domain_error(nonneg_number,
%   Seconds)

work(Seconds) :-
    must_be(number, Seconds),
    (   Seconds >= 0
    ->  true
    ;   domain_error(nonneg_number, Seconds)
    ),
    (   open_network_(Net, Generation, _)
    ->  now(Net, Generation, Node, Time),
        Work is float(Seconds),
        network_work_native(Net, Node, Time, Work, End),
        set_activity(Generation, Node, End)
    ;   true
    ).

%!  network_now(-Node, -Seconds) is semidet.
%
%   Node and Seconds are where the calling thread (or the method it runs)
%   is in the open network and its virtual time now.  Fails when no
%   network is open.

network_now(Node, Seconds) :-
    open_network_(Net, Generation, _),
    now(Net, Generation, Node, Seconds).

%!  network_time(+Net, -Seconds) is det.
%
%   Seconds is the latest virtual time anything in Net has ended at: the
%   makespan of the program so far.

network_time(Net, Seconds) :-
    network_time_native(Net, Seconds).

%!  network_stats(+Net, -Stats) is det.
%
%   Stats is a list of time(T), messages(M), bytes(B), links(Links) and
%   nodes(Nodes): per link direction link(From, To, Messages, Bytes,
%   BusySeconds), per node node(Node, Activations, BusySeconds).

network_stats(Net, Stats) :-
    network_stats_native(Net, Stats).

%!  network_events(+Net, -Events) is det.
%
%   Events is what happened in Net, oldest first, as event(Time, What)
%   terms (docs/network.md lists them), led by discarded(N) when the
%   event log no longer keeps N of them.

network_events(Net, Events) :-
    network_events_native(Net, 0, Events).

%!  network_svg(+Net, +File) is det.
%!  network_timeline_svg(+Net, +File) is det.
%
%   Writes an SVG picture of Net: its topology with each link drawn by
%   its load, or a timeline with a row for each node and each link
%   direction that carried a message, over virtual time.

network_svg(Net, File) :-
    network_svg_native(Net, topology, Text),
    write_picture(File, Text).

network_timeline_svg(Net, File) :-
    network_svg_native(Net, timeline, Text),
    write_picture(File, Text).

write_picture(File, Text) :-
    file_directory_name(File, Directory),
    make_directory_path(Directory),
    setup_call_cleanup(
        open(File, write, Stream, [encoding(utf8)]),
        write(Stream, Text),
        close(Stream)).


                 /*******************************
                 *         VIRTUAL TIME         *
                 *******************************/

%   now(+Net, +Generation, -Node, -Time): the place and virtual time of
%   the calling thread, after the replies of its settled PAR_II lists and
%   the processor time it used (with cpu(Factor)) are accounted for.

now(Net, Generation, Node, Time) :-
    (   nb_current('$proloop_network_at', at(Generation, Node0, Time0, Mark))
    ->  Node = Node0
    ;   Node = 0, Time0 = 0.0, Mark = none
    ),
    settled_replies(Generation, Time0, Time1),
    charged_cpu(Net, Generation, Node, Time1, Mark, Time),
    (   Time == Time0
    ->  true
    ;   set_activity(Generation, Node, Time)
    ).

set_activity(Generation, Node, Time) :-
    (   open_network_(_, Generation, Cpu),
        Cpu > 0
    ->  statistics(cputime, Mark)
    ;   Mark = none
    ),
    nb_setval('$proloop_network_at', at(Generation, Node, Time, Mark)).

charged_cpu(Net, Generation, Node, Time0, Mark, Time) :-
    (   number(Mark),
        open_network_(_, Generation, Cpu),
        Cpu > 0,
        statistics(cputime, Now),
        Used is (Now - Mark)*Cpu,
        Used > 0
    ->  network_work_native(Net, Node, Time0, Used, Time)
    ;   Time = Time0
    ).

settled_replies(Generation, Time0, Time) :-
    (   nb_current('$proloop_network_pending', Generation-q(Front, Tail)),
        nonvar(Front),
        Front = [Arrive|_],
        nonvar(Arrive)
    ->  latest_settled(Front, Rest, Time0, Time),
        b_setval('$proloop_network_pending', Generation-q(Rest, Tail))
    ;   Time = Time0
    ).

latest_settled(List, Rest, Time0, Time) :-
    (   nonvar(List),
        List = [Arrive|More],
        nonvar(Arrive)
    ->  Time1 is max(Time0, Arrive),
        latest_settled(More, Rest, Time1, Time)
    ;   Rest = List,
        Time = Time0
    ).

pending(Generation, Pending) :-
    (   nb_current('$proloop_network_pending', Generation-Pending0)
    ->  Pending = Pending0
    ;   Pending = q(Tail, Tail)
    ).

fresh_pending(Generation) :-
    b_setval('$proloop_network_pending', Generation-q(Tail, Tail)).

add_pending(Generation, Arrive) :-
    pending(Generation, q(Front, [Arrive|Tail])),
    b_setval('$proloop_network_pending', Generation-q(Front, Tail)).

%   The state of the calling thread that an activation run for somebody
%   else (a job, a list taken back by its sender) must leave as it found.

saved_state(state(At, Pending)) :-
    (   nb_current('$proloop_network_at', At0)
    ->  At = At0
    ;   At = none
    ),
    (   nb_current('$proloop_network_pending', Pending0)
    ->  Pending = Pending0
    ;   Pending = none
    ).

restore_state(state(At, Pending)) :-
    (   At == none
    ->  nb_setval('$proloop_network_at', none)
    ;   nb_setval('$proloop_network_at', At)
    ),
    (   Pending == none
    ->  b_setval('$proloop_network_pending', none)
    ;   b_setval('$proloop_network_pending', Pending)
    ).


                 /*******************************
                 *       TIMED DELIVERIES       *
                 *******************************/

%   timed_delivery(+Receiver, +Message, :Goal): the delivery wrapper of
%   every dispatch clause while a network is open.

:- public timed_delivery/3.

timed_delivery(Receiver, Message, Goal) :-
    (   open_network_(Net, Generation, _)
    ->  now(Net, Generation, From, Time),
        receiver_node(Receiver, From, To),
        (   From == To
        ->  call(Goal)
        ;   across(Net, Generation, From, Time, To, Message, Goal)
        )
    ;   call(Goal)
    ).

%   receiver_node(+Receiver, +From, -Node): a class answers where it is
%   asked; the port of an instance is where the instance is.

receiver_node(Receiver, From, Node) :-
    (   placed_(Receiver, Node0)
    ->  Node = Node0
    ;   Receiver = port(Instance)
    ->  object_node(Instance, Node)
    ;   name_entry(Receiver, class, _)
    ->  Node = From
    ;   Node = 0
    ).

%   across(+Net, +Generation, +From, +Time, +To, +Message, :Goal): runs
%   Goal, the method of Message (or the methods of a list), on node To
%   for a sender on node From at Time, timing the message there and the
%   reply back; the sender's time becomes the reply's arrival.

across(Net, Generation, From, Time, To, Message, Goal) :-
    message_label(Message, Label),
    payload(Message, Request),
    network_send_native(Net, From, To, Request, Time, Label, Arrive),
    network_activate_native(Net, To, Arrive, Label, Start),
    pending(Generation, Outer),
    fresh_pending(Generation),
    set_activity(Generation, To, Start),
    (   catch(Goal, Error, true)
    *-> (   var(Error)
        ->  reply(Net, Generation, From, Message, Label, Outer)
        ;   reply(Net, Generation, From, error(Error), Label, Outer),
            throw(Error)
        )
    ;   reply(Net, Generation, From, false, Label, Outer),
        fail
    ).

reply(Net, Generation, From, Reply, Label, Outer) :-
    now(Net, Generation, Node, End),
    payload(Reply, Bytes),
    network_send_native(Net, Node, From, Bytes, End, Label, Arrive),
    b_setval('$proloop_network_pending', Generation-Outer),
    set_activity(Generation, From, Arrive).

%   payload(+Term, -Text): the text of Term as it travels, the same on
%   every run whatever its variables are called.
payload(Term, Text) :-
    copy_term_nat(Term, Copy),
    numbervars(Copy, 0, _, [singletons(true)]),
    format(string(Text), '~W', [Copy, [quoted(true), numbervars(true)]]).

message_label(Message, Label) :-
    (   is_list(Message)
    ->  maplist(message_signature, Message, Signatures),
        format(atom(Label), '~w', [Signatures])
    ;   message_signature(Message, Signature),
        format(atom(Label), '~w', [Signature])
    ).

message_signature(Message, Name/Arity) :-
    (   callable(Message)
    ->  functor(Message, Name, Arity)
    ;   Name = '?', Arity = 0
    ).

:- multifile
    proloop_messages:timed_jobs/4,
    proloop_messages:timed_post/5,
    proloop_objects:receiver_released/1.

%   PAR_I and PAR_III jobs run with the sender's place and time; a PAR_I
%   sender goes on at the latest arrival of the replies.

proloop_messages:timed_jobs(Operator, Jobs, TimedJobs, Resume) :-
    open_network_(Net, Generation, _),
    now(Net, Generation, From, Time),
    Context = at(Generation, From, Time),
    maplist(timed_job(Operator, Context), Jobs, TimedJobs, Arrivals),
    Resume = proloop_network:resumed(Generation, Arrivals).

timed_job(par_i, Context, Template-Goal,
          (Template+Arrive)-(proloop_network:job_at(Context, Goal, Arrive)), Arrive).
timed_job(par_iii, Context, Template-Goal,
          Template-(proloop_network:job_at(Context, Goal, _)), _).

:- public job_at/3, list_at/5, resumed/2.

job_at(at(Generation, From, Time), Goal, Arrive) :-
    as_sender(Generation, From, Time,
              ( call(Goal),
                arrival(Generation, Time, Arrive) )).

%   as_sender(+Generation, +From, +Time, :Goal): runs Goal once with the
%   place and time of a sender, and gives the calling thread its own
%   back whatever Goal does: a job or a list may run in a thread that
%   has a time of its own (a list its sender took back, a job its client
%   ran).

as_sender(Generation, From, Time, Goal) :-
    saved_state(Saved),
    catch(( fresh_pending(Generation),
            set_activity(Generation, From, Time),
            once(Goal)
          -> restore_state(Saved)
          ;  restore_state(Saved),
             fail
          ),
          Error,
          ( restore_state(Saved),
            throw(Error) )).

arrival(Generation, Time, Arrive) :-
    (   open_network_(Net, Generation, _)
    ->  now(Net, Generation, _, Arrive)
    ;   Arrive = Time
    ).

resumed(Generation, Arrivals) :-
    (   open_network_(Net, Generation, _)
    ->  now(Net, Generation, Node, Time0),
        max_list([Time0|Arrivals], Time),
        set_activity(Generation, Node, Time)
    ;   true
    ).

%   A PAR_II list travels as one message; its arrival back is bound at
%   the sync that settles it, and folded into the sender's time then.

proloop_messages:timed_post(Receiver, List, Goal, List+Arrive,
                            proloop_network:list_at(Context, Receiver, List, Goal, Arrive)) :-
    open_network_(Net, Generation, _),
    now(Net, Generation, From, Time),
    Context = at(Generation, From, Time),
    add_pending(Generation, Arrive).

list_at(at(Generation, From, Time), Receiver, List, Goal, Arrive) :-
    as_sender(Generation, From, Time,
              ( posted_list(Generation, From, Time, Receiver, List, Goal),
                arrival(Generation, Time, Arrive) )).

posted_list(Generation, From, Time, Receiver, List, Goal) :-
    (   open_network_(Net, Generation, _)
    ->  receiver_node(Receiver, From, To),
        (   From == To
        ->  call(Goal)
        ;   across(Net, Generation, From, Time, To, List, Goal)
        )
    ;   call(Goal)
    ).

proloop_objects:receiver_released(Name) :-
    retractall(placed_(Name, _)).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

:- multifile prolog:message//1.

prolog:message(error(Formal, _)) -->
    { nonvar(Formal),
      Formal = existence_error(network, Net),
      nonvar(Net),
      blob(Net, proloop_network)
    },
    [ 'PROLoop network ~p is not open (closed, or never opened)'-[Net] ].
prolog:message(error(Formal, _)) -->
    { nonvar(Formal),
      Formal = permission_error(open, network, Topology),
      nonvar(Topology)
    },
    [ 'A PROLoop network is open already: close it before opening ~q'-[Topology] ].
