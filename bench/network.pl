/*  Benchmark of the transputer network emulator: chapter 7.4 of the book
    (communication cost) on the emulated T800 and on this machine, side
    by side.

    make bench        or        swipl -O -p library=prolog bench/network.pl

    1. Message time against size (1 B to 1 MB) and hops (1 to 4), for
       store-and-forward and packet transfer: the emulated message (an
       object's request, timed by the emulator) next to the analytic
       model.
    2. Startup time and cost per byte, estimated by least squares from
       measured points: for the emulated T800, and for a real SWI-Prolog
       message queue between two threads of this machine.
    3. An all-to-all exchange on 16 nodes as ring, torus and hypercube:
       makespan and link load.
    4. What the emulator costs: simulated messages per second, from Rust
       and from Prolog, and a SEQ send with and without a network open,
       after it is closed and after a hundred more were opened and
       closed, in turns with a message no network ever carried.

    Prints tables and writes out/bench/network.txt, out/bench/network.svg
    (time against size, model over the points) and
    out/bench/network_<topology>.svg (the exchange's link load).
*/

:- module(bench_network, []).
:- use_module(library(proloop)).
:- use_module(library(proloop/network)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(library(process)).
:- use_module(library(readutil)).
:- use_module(library(yall)).
:- use_module(lib/bench_report).

:- initialization(main, main).

sizes([1, 10, 100, 1000, 10000, 100000, 1000000]).
packet_bytes(256).
exchange_bytes(1024).

class(bn_node, object, []).

method(take(_)).
method(echo(X, X)).
method(mirror(X, X)).
method(reflect(X, X)).

main :-
    bn_node :: create(bn_near, none),
    bn_node :: create(bn_far, none),
    sizes(Sizes),
    maplist(size_row(store_and_forward), Sizes, StoreRows),
    packet_bytes(P),
    maplist(size_row(packets(P)), Sizes, PacketRows),
    startup_fit(t800, Sizes, T800Fit),
    queue_points(Sizes, QueuePoints),
    fit(QueuePoints, QueueFit),
    maplist(exchange, [ring(16), torus(4, 4), hypercube(4)], Exchanges),
    emulator_rates(RustRates, PrologRate),
    send_costs(SendCosts),
    print_report('out/bench/network.txt',
                 report(StoreRows, PacketRows, T800Fit, QueuePoints, QueueFit,
                        Exchanges, RustRates, PrologRate, SendCosts)),
    size_plot('out/bench/network.svg', StoreRows, PacketRows, QueuePoints, QueueFit),
    format("~nWrote out/bench/network.txt, out/bench/network.svg and out/bench/network_*.svg~n").


                 /*******************************
                 *      1. TIME AGAINST SIZE     *
                 *******************************/

%   size_row(+Mode, +Bytes, -Row): Row is row(Sent, Cells), Sent the bytes
%   of the request, with a cell
%   hops(H, Emulated, Analytic) for 1 to 4 hops of a pipeline.  Emulated
%   is the time of a real request of an object on node H, whose text is
%   padded to Bytes (at least its smallest form).

size_row(Mode, Bytes, row(Sent, Cells)) :-
    findall(Sent0-hops(H, Emulated, Analytic),
            ( between(1, 4, H),
              emulated_request(Mode, H, Bytes, Sent0, Emulated),
              with_t800(pipeline(5), Mode, Net,
                        network_transfer_time(Net, Sent0, 0, H, Analytic)) ),
            Pairs),
    Pairs = [Sent-_|_],
    pairs_values(Pairs, Cells).

emulated_request(Mode, Hops, Bytes, Sent, Seconds) :-
    padding(Bytes, Pad),
    with_t800(pipeline(5), Mode, Net,
              ( network_place(Net, bn_far, Hops),
                bn_far :: take(Pad),
                network_events(Net, Events),
                memberchk(event(_, message(0, Hops, Sent, Depart, Arrive, _)), Events) )),
    Seconds is Arrive - Depart.

%   The request take(Pad) is 6 bytes more than Pad; the smallest one,
%   take(''), has 8.
padding(Bytes, Pad) :-
    N is max(0, Bytes - 6),
    length(Codes, N),
    maplist(=(0'x), Codes),
    atom_codes(Pad, Codes).

with_t800(Topology, Mode, Net, Goal) :-
    setup_call_cleanup(
        network_open(Topology, Net, [transfer(Mode)]),
        Goal,
        network_close(Net)).


                 /*******************************
                 *       2. STARTUP FIT          *
                 *******************************/

%   The emulated T800, one hop: the messages of section 1 as points.
startup_fit(t800, Sizes, fit(Points, Startup, PerByte)) :-
    findall(Bytes-Seconds,
            ( member(Size, Sizes),
              with_t800(pipeline(2), store_and_forward, Net,
                        ( network_send(Net, 0, 1, Size, 0.0, Seconds),
                          Bytes = Size )) ),
            Points),
    least_squares(Points, Startup, PerByte).

fit(Points, fit(Points, Startup, PerByte)) :-
    least_squares(Points, Startup, PerByte).

%   queue_points(+Sizes, -Points): the one-way time of a message of each
%   size between two threads of this machine, half the best round trip
%   of a string of that many bytes sent to an echoing thread and back.

queue_points(Sizes, Points) :-
    thread_create(echo_loop, Echo, []),
    call_cleanup(maplist(queue_point(Echo), Sizes, Points),
                 ( thread_send_message(Echo, stop),
                   thread_join(Echo, _) )).

echo_loop :-
    thread_get_message(Message),
    (   Message = ping(From, Data)
    ->  thread_send_message(From, pong(Data)),
        echo_loop
    ;   true
    ).

queue_point(Echo, Bytes, Bytes-Seconds) :-
    length(Codes, Bytes),
    maplist(=(0'x), Codes),
    string_codes(Data, Codes),
    Rounds is max(5, min(5000, 5000000 // (Bytes + 1000))),
    thread_self(Me),
    best_time(forall(between(1, Rounds, _),
                     ( thread_send_message(Echo, ping(Me, Data)),
                       thread_get_message(pong(_)) )),
              9, Total),
    Seconds is Total/Rounds/2.


                 /*******************************
                 *      3. ALL-TO-ALL EXCHANGE   *
                 *******************************/

%   Every node sends one message to every other node, all leaving at 0,
%   in rounds: in round R node I sends to node (I+R) mod 16.

exchange(Topology, exchange(Topology, Makespan, Messages, MaxBusy, MeanBusy, Links)) :-
    exchange_bytes(Bytes),
    with_t800(Topology, store_and_forward, Net,
              ( network_nodes(Net, N),
                Last is N - 1,
                forall(( between(1, Last, R), between(0, Last, I) ),
                       ( J is (I + R) mod N,
                         network_send(Net, I, J, Bytes, 0.0, _) )),
                network_time(Net, Makespan),
                network_stats(Net, Stats),
                topology_file(Topology, File),
                network_svg(Net, File) )),
    memberchk(messages(Messages), Stats),
    memberchk(links(LinkStats), Stats),
    findall(Busy, member(link(_, _, _, _, Busy), LinkStats), Busies),
    length(Busies, Links),
    max_list(Busies, MaxBusy),
    sum_list(Busies, TotalBusy),
    MeanBusy is TotalBusy/Links.

topology_file(Topology, File) :-
    functor(Topology, Name, _),
    format(atom(File), 'out/bench/network_~w.svg', [Name]).


                 /*******************************
                 *    4. WHAT THE EMULATOR COSTS *
                 *******************************/

emulator_rates(RustRates, PrologRate) :-
    rust_rates(RustRates),
    Count = 100000,
    with_t800(torus(4, 4), store_and_forward, Net,
              best_time(forall(between(1, Count, I),
                               ( From is I mod 16, To is (I*7 + 3) mod 16,
                                 network_send(Net, From, To, 100, 0.0, _) )),
                        3, Seconds)),
    PrologRate is Count/Seconds.

%   The native example floods topologies with messages from Rust; its
%   lines are `messages_per_second Topology Figure`.
rust_rates(Rates) :-
    setup_call_cleanup(
        process_create(path(cargo),
                       ['run', '--quiet', '--release', '--locked', '-p', 'proloop-core',
                        '--example', 'network_rate'],
                       [stdout(pipe(Out)), process(Pid)]),
        read_string(Out, _, Text),
        ( close(Out), process_wait(Pid, _) )),
    split_string(Text, "\n", " ", Lines),
    findall(rate(Topology, Rate),
            ( member(Line, Lines),
              split_string(Line, " ", "", ["messages_per_second", Topology, Figure]),
              number_string(Rate, Figure) ),
            Rates).

%   send_costs(-Costs): the ns of a compiled SEQ send of echo/2 before
%   any network is opened, with one open (to an object on the same node
%   and on the next), after it is closed, and after a hundred more were
%   opened, sent through and closed.  The sends after a close are timed
%   in turns with those of a message sent for the first time then, which
%   no network carried (mirror/2, then reflect/2), so that a slow moment
%   of the machine cannot fall on one side alone.

send_costs([plain(Plain), same_node(Same), across(Across),
            after_close(After, Fresh), after_networks(Networks, Later, FreshLater)]) :-
    Count = 100000,
    seq_loop_time(echo, Count, Plain),
    with_t800(pipeline(2), store_and_forward, Net,
              ( seq_loop_time(echo, Count, Same),
                network_place(Net, bn_near, 1),
                seq_loop_time(echo, Count, Across),
                network_place(Net, bn_near, 0) )),
    in_turns(Count, mirror, After, Fresh),
    Networks = 100,
    forall(between(1, Networks, _),
           with_t800(pipeline(2), store_and_forward, _, bn_near :: echo(x, _))),
    in_turns(Count, reflect, Later, FreshLater).

seq_loop_time(Message, Count, NanosPerSend) :-
    best_time(seq_loop(Message, Count), 5, Seconds),
    NanosPerSend is Seconds/Count*1.0e9.

%   in_turns(+Count, +Fresh, -Echo, -FreshNanos): the best of eighteen
%   loops of echo/2 and of the message Fresh, taking turns in the order
%   echo, Fresh, Fresh, echo.  A loop of calls of a dynamic predicate,
%   such as these sends, runs 1.6 to 2.2 times as long after some of the
%   garbage collections that best_time/3 makes before each run, often
%   every other one: in that order each message runs after both.
in_turns(Count, Fresh, Echo, FreshNanos) :-
    numlist(1, 9, Rounds),
    maplist(turn(Count, Fresh), Rounds, Pairs),
    pairs_keys_values(Pairs, Echoes, Freshes),
    min_list(Echoes, EchoSeconds),
    min_list(Freshes, FreshSeconds),
    Echo is EchoSeconds/Count*1.0e9,
    FreshNanos is FreshSeconds/Count*1.0e9.

turn(Count, Fresh, _, Echo-FreshSeconds) :-
    best_time(seq_loop(echo, Count), 1, Echo1),
    best_time(seq_loop(Fresh, Count), 1, Fresh1),
    best_time(seq_loop(Fresh, Count), 1, Fresh2),
    best_time(seq_loop(echo, Count), 1, Echo2),
    Echo is min(Echo1, Echo2),
    FreshSeconds is min(Fresh1, Fresh2).

%   seq_loop(+Message, +Count): Count sends of Message, each compiled.
seq_loop(echo, Count) :-
    (   between(1, Count, _),
        bn_near :: echo(x, _),
        fail
    ;   true
    ).
seq_loop(mirror, Count) :-
    (   between(1, Count, _),
        bn_near :: mirror(x, _),
        fail
    ;   true
    ).
seq_loop(reflect, Count) :-
    (   between(1, Count, _),
        bn_near :: reflect(x, _),
        fail
    ;   true
    ).


                 /*******************************
                 *            REPORT             *
                 *******************************/

report(StoreRows, PacketRows, fit(_, TS, TB), QueuePoints, fit(_, QS, QB),
       Exchanges, RustRates, PrologRate, SendCosts) :-
    network_defaults_line,
    format("~n1. One message, emulated T800 against the model (seconds)~n"),
    size_table('store and forward', StoreRows),
    packet_bytes(P),
    format(atom(PacketTitle), 'packets of ~d bytes', [P]),
    size_table(PacketTitle, PacketRows),
    format("~n2. Startup and cost per byte, least squares over 1 B .. 1 MB~n~n"),
    format("~w~t~40|~w~t~56|~w~n", ['', 'startup', 'per byte']),
    format("~w~t~40|~3f us~t~56|~3f ns~n", ['emulated T800, one link', TS*1.0e6, TB*1.0e9]),
    format("~w~t~40|~3f us~t~56|~3f ns~n", ['SWI-Prolog queue between threads', QS*1.0e6, QB*1.0e9]),
    format("~nSWI-Prolog queue, one way: time, transfer (size x per byte), startup share~n"),
    forall(member(Bytes-Seconds, QueuePoints),
           ( Transfer is QB*Bytes,
             Share is 100*QS/Seconds,
             format("  ~t~D~10| B  ~t~3f~24| us  ~t~3f~38| us  ~t~1f~46| %~n",
                    [Bytes, Seconds*1.0e6, Transfer*1.0e6, Share]) )),
    exchange_bytes(EB),
    format("~n3. All-to-all on 16 nodes, ~D bytes each, all leaving at 0~n~n", [EB]),
    format("~w~t~14|~w~t~28|~w~t~40|~w~t~54|~w~t~68|~w~n",
           [topology, 'makespan', messages, 'busiest link', 'mean link', directions]),
    forall(member(exchange(T, M, N, Max, Mean, L), Exchanges),
           format("~w~t~14|~3f ms~t~28|~d~t~40|~3f ms~t~54|~3f ms~t~68|~d~n",
                  [T, M*1000, N, Max*1000, Mean*1000, L])),
    format("~n4. The emulator's own cost~n~n"),
    forall(member(rate(T, R), RustRates),
           format("  from Rust, ~w~t~36|~t~D~50| messages/s~n", [T, integer(R)])),
    format("  from Prolog, network_send/6~t~36|~t~D~50| messages/s~n", [integer(PrologRate)]),
    SendCosts = [plain(Plain), same_node(Same), across(Across),
                 after_close(After, Fresh), after_networks(Networks, Later, FreshLater)],
    format("~n  SEQ send, compiled (ns per send)~n"),
    format("    no network opened yet~t~46|~t~0f~54|~n", [Plain]),
    format("    network open, same node~t~46|~t~0f~54|~n", [Same]),
    format("    network open, to the next node~t~46|~t~0f~54|~n", [Across]),
    format("    network closed again~t~46|~t~0f~54|~n", [After]),
    format("    in turns, a message no network carried~t~46|~t~0f~54|~n", [Fresh]),
    Ratio is After/Fresh,
    format("    closed again / never opened~t~46|~t~2f~54|~n", [Ratio]),
    format("    ~d more networks opened and closed~t~46|~t~0f~54|~n", [Networks, Later]),
    format("    in turns, a message no network carried~t~46|~t~0f~54|~n", [FreshLater]),
    LaterRatio is Later/FreshLater,
    format("    ~d networks later / never opened~t~46|~t~2f~54|~n", [Networks, LaterRatio]).

network_defaults_line :-
    with_t800(pipeline(2), store_and_forward, Net,
              ( network_transfer_time(Net, 0, 0, 1, Empty),
                network_transfer_time(Net, 1000000, 0, 1, Mega) )),
    Rate is 1000000/(Mega - Empty),
    format("Emulated T800 defaults: ~0f bytes/s per link direction, ~3f us startup + hop~n",
           [Rate, Empty*1.0e6]).

size_table(Title, Rows) :-
    findall(Head, ( between(1, 4, H), format(atom(Head), '~d hop(s): emulated / model', [H]) ), Heads),
    format("~n  ~w~n", [Title]),
    table_line(bytes, Heads),
    forall(member(row(Bytes, Cells), Rows),
           ( findall(Cell, ( member(hops(_, E, A), Cells),
                             format(atom(Cell), '~4e / ~4e', [E, A]) ),
                     Texts),
             format(atom(Size), '~D', [Bytes]),
             table_line(Size, Texts) )).

%   table_line(+First, +Cells): a line of a table, each cell padded to
%   its column.
table_line(First, Cells) :-
    format(atom(Lead), '~t~w~10|  ', [First]),
    maplist([Text, Padded]>>format(atom(Padded), '~w~t~28|', [Text]), Cells, Padded),
    atomic_list_concat([Lead|Padded], Line),
    format("  ~w~n", [Line]).

size_plot(File, StoreRows, PacketRows, QueuePoints, fit(_, QS, QB)) :-
    findall(Series,
            ( member(Mode-Rows-Colour, [store-StoreRows-'#1f77b4', packets-PacketRows-'#d62728']),
              member(H, [1, 4]),
              hop_series(Mode, Rows, Colour, H, Series) ),
            Nested),
    append(Nested, Emulated),
    findall(B-T, ( member(B-_, QueuePoints), T is QS + QB*B ), QueueLine),
    net_series(NetSeries),
    append([ Emulated,
             [ series('SWI-Prolog thread queue, measured', '#2ca02c', points, QueuePoints),
               series('SWI-Prolog thread queue, least-squares fit', '#2ca02c', line, QueueLine)
             ],
             NetSeries
           ],
           Series),
    svg_log_plot(File, 'Message time against size: emulated T800 and this machine',
                 axes('message size (bytes)', 'time (s)'), Series).

%   The one-way times between two processes over Zenoh that bench/net.pl
%   measured, when it has run (make bench runs it first).
net_series(Series) :-
    NetPoints = 'out/bench/net_points.pl',
    (   exists_file(NetPoints)
    ->  setup_call_cleanup(
            open(NetPoints, read, In),
            ( read_term(In, net_one_way(Points), []),
              read_term(In, net_fit(Startup, PerByte), []) ),
            close(In)),
        findall(B-T, ( member(B-_, Points), T is Startup + PerByte*B ), Line),
        Series = [ series('two PROLoop processes over Zenoh (bench/net.pl), measured', '#9467bd',
                          points, Points),
                   series('two PROLoop processes over Zenoh, least-squares fit', '#9467bd',
                          line, Line)
                 ]
    ;   Series = []
    ).

hop_series(Mode, Rows, Colour, H, [Points, Line]) :-
    findall(B-E, ( member(row(B, Cells), Rows), memberchk(hops(H, E, _), Cells) ), Ps),
    findall(B-A, ( member(row(B, Cells), Rows), memberchk(hops(H, _, A), Cells) ), Ls),
    format(atom(PL), 'T800 ~w, ~d hop(s), emulated', [Mode, H]),
    format(atom(LL), 'T800 ~w, ~d hop(s), model', [Mode, H]),
    Points = series(PL, Colour, points, Ps),
    Line = series(LL, Colour, line, Ls).
