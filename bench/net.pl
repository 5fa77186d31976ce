/*  Benchmark of objects across processes (library(proloop/net)), side
    by side in one run.

    make bench        or        swipl -O -p library=prolog bench/net.pl

    A peer process (test/programs/net_peer.pl) on 127.0.0.1 exports the
    object `far`; this process calls it.  Measured:

    1. round trips: a remote SEQ send, a raw Zenoh query between two
       sessions from Rust (native/net/examples/raw_query.rs), the same
       through proloop-net's Session::call from Rust, and a local PAR_II
       post + sync, in microseconds, measured in turns;
    2. throughput between the two processes: PAR_III one-way messages
       and PAR_II lists posted back to back with one sync at the end;
    3. the round trip against the payload size, 10 B to 1 MB, with the
       startup and cost per byte fitted by least squares as chapter 7.4
       does, next to the raw Zenoh query's and the emulated T800's.

    Prints a table and writes out/bench/net.txt, out/bench/net.svg, and
    out/bench/net_points.pl, the one-way points that bench/network.pl
    draws in the network chapter's plot.
*/

:- module(bench_net, []).
:- use_module(library(proloop)).
:- use_module(library(proloop/net)).
:- use_module(library(proloop/network)).
:- use_module(library(apply)).
:- use_module(library(aggregate)).
:- use_module(library(yall)).
:- use_module(library(lists)).
:- use_module(library(process)).
:- use_module(library(readutil)).
:- use_module(library(socket)).
:- use_module(lib/bench_report).

:- initialization(main, main).

class(bn_local, object, []).
method(echo(X, X)).

main :-
    free_port(PeerPort), free_port(MyPort),
    format(atom(PeerEndpoint), 'tcp/127.0.0.1:~d', [PeerPort]),
    format(atom(MyEndpoint), 'tcp/127.0.0.1:~d', [MyPort]),
    build_raw_query,
    setup_call_cleanup(
        start_peer(PeerEndpoint, Peer),
        setup_call_cleanup(
            net_open([node(bench_main), listen([MyEndpoint]), connect([PeerEndpoint])]),
            measure_all(Results),
            net_close),
        stop_peer(Peer)),
    print_report('out/bench/net.txt', report(Results)),
    plot('out/bench/net.svg', Results),
    save_points('out/bench/net_points.pl', Results),
    format("~nWrote out/bench/net.txt, out/bench/net.svg and out/bench/net_points.pl~n").

free_port(Port) :-
    tcp_socket(Socket),
    tcp_bind(Socket, '127.0.0.1':Port),
    tcp_close_socket(Socket).

%   The peer runs optimised, as this process does under `make bench`.
start_peer(Endpoint, peer(Pid, In, Out)) :-
    process_create(path(swipl), ['-O', '-p', 'library=prolog', 'test/programs/net_peer.pl', '--',
                                 bench_peer, Endpoint, none, far],
                   [stdin(pipe(In)), stdout(pipe(Out)), stderr(std), process(Pid)]),
    read_term(Out, ready, []).

stop_peer(peer(Pid, In, Out)) :-
    catch(close(In), _, true),
    catch(process_wait(Pid, _, [timeout(5)]), _, true),
    catch(process_kill(Pid, 9), _, true),
    catch(close(Out, [force(true)]), _, true).

%   The round trips are measured in turns: a run of the raw Zenoh
%   example, then the same number of remote SEQ sends, three times; each
%   figure is the best of its turns, so that both come from the same
%   minutes of this machine.
measure_all(results(Trips, ParII, Par3Rate, Par2Rate, Sizes)) :-
    wait_visible(far, 100),
    bn_local :: create(near, none),
    Rounds = 2000,
    findall(turn(Raw, Session, Seq),
            ( between(1, 3, _),
              raw_figures(['--n', Rounds, '--puts', 20000, '--session'], Figures),
              memberchk(query_round_trip_us-Raw, Figures),
              memberchk(session_call_round_trip_us-Session, Figures),
              median_call(Rounds, far :: echo(x, _), Seq) ),
            Turns),
    best_turns(Turns, Trips),
    per_call(Rounds, ( near :<<: echo(x, _), sync ), ParII),
    par_iii_rate(20000, Par3Rate),
    par_ii_rate(5000, Par2Rate),
    raw_figures(['--n', 200, '--puts', 1, '--sizes'], RawFigures),
    findall(size(Bytes, Seconds, RawSeconds),
            ( member(Bytes, [10, 100, 1000, 10000, 100000, 1000000]),
              payload_round_trip(Bytes, Seconds),
              memberchk(query_round_trip_us_bytes(Bytes)-RawMicros, RawFigures),
              RawSeconds is RawMicros/1.0e6 ),
            Sizes).

best_turns(Turns, trips(Seq, Raw, Session)) :-
    aggregate_all(min(S), member(turn(_, _, S), Turns), Seq),
    aggregate_all(min(R), member(turn(R, _, _), Turns), Raw),
    aggregate_all(min(C), member(turn(_, C, _), Turns), Session).

wait_visible(Name, Tries) :-
    (   name_space(Names), memberchk(Name, Names)
    ->  true
    ;   Tries > 0
    ->  sleep(0.1),
        T is Tries - 1,
        wait_visible(Name, T)
    ;   existence_error(object, Name)
    ).

per_call(Rounds, Goal, Micros) :-
    best_time(forall(between(1, Rounds, _), Goal), 3, Seconds),
    Micros is Seconds/Rounds*1.0e6.

%   The median of Rounds timed calls, in microseconds, as the raw
%   example reports its figures.
median_call(Rounds, Goal, Micros) :-
    findall(T,
            ( between(1, Rounds, _),
              get_time(T0),
              once(Goal),
              get_time(T1),
              T is (T1 - T0)*1.0e6 ),
            Times),
    msort(Times, Sorted),
    Middle is Rounds // 2,
    nth0(Middle, Sorted, Micros).

%   Every one-way message counted at the peer, then the rate.
par_iii_rate(Count, Rate) :-
    far :: ticks(T0),
    get_time(Start),
    forall(between(1, Count, _), far :<< tick),
    Target is T0 + Count,
    wait_ticks(Target),
    get_time(End),
    Rate is Count/(End - Start).

%   While the peer's queue is full of one-way messages it refuses
%   requests; the count is asked again.
wait_ticks(Target) :-
    catch(far :: ticks(T), error(resource_error(net_queue), _), T = 0),
    (   T >= Target
    ->  true
    ;   sleep(0.01),
        wait_ticks(Target)
    ).

par_ii_rate(Count, Rate) :-
    get_time(Start),
    forall(between(1, Count, _), far :<<: echo(x, _)),
    sync,
    get_time(End),
    Rate is Count/(End - Start).

payload_round_trip(Bytes, Seconds) :-
    length(Codes, Bytes),
    maplist(=(0'x), Codes),
    string_codes(Data, Codes),
    Rounds is max(5, min(500, 2000000 // (Bytes + 1000))),
    best_time(forall(between(1, Rounds, _), far :: echo(Data, _)), 3, Total),
    Seconds is Total/Rounds.

build_raw_query :-
    process_create(path(cargo),
                   ['build', '--quiet', '--release', '--locked', '-p', 'proloop-net',
                    '--example', 'raw_query'],
                   [process(Pid)]),
    process_wait(Pid, Status),
    (   Status == exit(0)
    ->  true
    ;   throw(error(process_error(cargo, Status), _))
    ).

%   raw_figures(+Options, -Figures): runs the Rust example with Options;
%   its lines are `Key Figure` or `Key Bytes Figure`, and Figures holds
%   Key-Figure and Key(Bytes)-Figure.
raw_figures(Options, Figures) :-
    (   getenv('CARGO_TARGET_DIR', Target)
    ->  true
    ;   Target = target
    ),
    format(atom(Example), '~w/release/examples/raw_query', [Target]),
    maplist([O, A]>>format(atom(A), '~w', [O]), Options, Arguments),
    setup_call_cleanup(
        process_create(Example, Arguments, [stdout(pipe(Out)), process(Pid)]),
        read_string(Out, _, Text),
        ( close(Out), process_wait(Pid, Status) )),
    (   Status == exit(0)
    ->  true
    ;   throw(error(process_error(Example, Status), _))
    ),
    split_string(Text, "\n", " ", Lines),
    findall(Figure, ( member(Line, Lines), raw_figure(Line, Figure) ), Figures).

raw_figure(Line, Key-Value) :-
    split_string(Line, " ", "", [KeyText, ValueText]),
    atom_string(Key, KeyText),
    number_string(Value, ValueText).
raw_figure(Line, Key-Value) :-
    split_string(Line, " ", "", [KeyText, BytesText, ValueText]),
    atom_string(Name, KeyText),
    number_string(Bytes, BytesText),
    number_string(Value, ValueText),
    Key =.. [Name, Bytes].

report(results(trips(Seq, Raw, Session), ParII, Par3Rate, Par2Rate, Sizes)) :-
    format("PROLoop across two processes on 127.0.0.1 (Zenoh, TCP)~n~n"),
    format("1. Round trips (us, medians, best of three turns)~n"),
    format("  remote SEQ send~t~44|~t~1f~54|~n", [Seq]),
    format("  raw Zenoh query, from Rust~t~44|~t~1f~54|~n", [Raw]),
    format("  proloop-net Session::call, from Rust~t~44|~t~1f~54|~n", [Session]),
    Ratio is Seq/max(Raw, 1.0e-9),
    format("  remote SEQ / raw query~t~44|~t~2f~54|   (target <= 1.5)~n", [Ratio]),
    format("  local PAR_II post + sync~t~44|~t~1f~54|~n", [ParII]),
    format("~n2. Throughput between the processes (messages/s)~n"),
    format("  PAR_III one-way~t~44|~t~D~54|   (target >= 50,000)~n", [integer(Par3Rate)]),
    format("  PAR_II lists, one sync~t~44|~t~D~54|~n", [integer(Par2Rate)]),
    format("~n3. Round trip against payload size (us)~n"),
    format("  ~t~w~12|~t~w~30|~t~w~48|~n", ['bytes', 'remote SEQ', 'raw Zenoh query']),
    forall(member(size(B, S, R), Sizes),
           format("  ~t~D~12|~t~1f~30|~t~1f~48|~n", [B, S*1.0e6, R*1.0e6])),
    one_way_points(Sizes, OneWays, RawOneWays),
    least_squares(OneWays, Startup, PerByte),
    least_squares(RawOneWays, RawStartup, RawPerByte),
    format("~n  one way, least squares: startup ~1f us, ~3f ns a byte (raw Zenoh: ~1f us, ~3f ns)~n",
           [Startup*1.0e6, PerByte*1.0e9, RawStartup*1.0e6, RawPerByte*1.0e9]).

%   Half of each round trip: the one-way time chapter 7.4 fits.
one_way_points(Sizes, OneWays, RawOneWays) :-
    findall(B-O, ( member(size(B, S, _), Sizes), O is S/2 ), OneWays),
    findall(B-O, ( member(size(B, _, R), Sizes), O is R/2 ), RawOneWays).

%   The measured points, for the plot of bench/network.pl.
save_points(File, results(_, _, _, _, Sizes)) :-
    one_way_points(Sizes, OneWays, _),
    least_squares(OneWays, Startup, PerByte),
    setup_call_cleanup(
        open(File, write, Out),
        ( format(Out, '% One-way remote SEQ times of bench/net.pl: Bytes-Seconds.~n', []),
          format(Out, '~q.~n', [net_one_way(OneWays)]),
          format(Out, '~q.~n', [net_fit(Startup, PerByte)]) ),
        close(Out)).

plot(File, results(_, _, _, _, Sizes)) :-
    one_way_points(Sizes, Points, RawPoints),
    least_squares(Points, Startup, PerByte),
    findall(B-T, ( member(B-_, Points), T is Startup + PerByte*B ), Fit),
    setup_call_cleanup(
        network_open(pipeline(2), Net, []),
        findall(B-T, ( member(B-_, Points), network_transfer_time(Net, B, 0, 1, T) ), T800),
        network_close(Net)),
    svg_log_plot(File, 'One-way message time: two PROLoop processes over Zenoh, and a T800 link',
                 axes('message size (bytes)', 'time (s)'),
                 [ series('PROLoop remote SEQ, half the round trip', '#9467bd', points, Points),
                   series('least-squares fit', '#9467bd', line, Fit),
                   series('raw Zenoh query from Rust, half the round trip', '#8c564b', points, RawPoints),
                   series('emulated T800, one link (model)', '#1f77b4', line, T800)
                 ]).
