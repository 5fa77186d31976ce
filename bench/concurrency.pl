/*  Benchmark of PROLoop's concurrent operators and critical sections.

    make bench        or        swipl -O -p library=prolog bench/concurrency.pl

    Measured side by side in one run:
      - the cost of one message by each operator, against SEQ, and the
        round trip of a bare message queue to a persistent thread: the
        floor any operator that crosses threads pays on this machine;
        with it the same round trip carrying a record of the message
        that the sender asserts and the thread retracts, the least a
        mailbox costs whose lists their sender can take back;
      - PAR_II fan-out to N objects and gather with sync/0;
      - entering and leaving a critical section, uncontended and with
        2 and 4 threads competing;
      - the speedup of PAR_I on CPU-bound methods with 1 and 2 workers.
    Prints tables and writes out/bench/concurrency.txt and .svg.
*/

:- use_module(library(proloop)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(lib/bench_report).

:- initialization(main, main).

class(bench_object, object, [n = 0]).

method(echo(X, X)).
method(work(N, S)) :-
    work_loop(N, 0, S).

%   Arithmetic without allocation: what the speedup measures is the
%   operator, not the garbage collector.
work_loop(0, S, S) :- !.
work_loop(N, S0, S) :-
    S1 is S0 + N mod 7,
    N1 is N - 1,
    work_loop(N1, S1, S).

:- forall(between(1, 8, I),
          ( atom_concat(bench_, I, Name),
            bench_object :: create(Name, none) )).

runs(5).

main :-
    current_prolog_flag(cpu_count, Cores),
    format("PROLoop concurrency benchmark (~d cores)~n~n", [Cores]),
    message_costs(MessageRows),
    fan_out(FanRows),
    critical_costs(CriticalRows),
    par_i_speedup(SpeedupRows),
    print_report('out/bench/concurrency.txt',
                 report(MessageRows, FanRows, CriticalRows, SpeedupRows)),
    maplist(message_bar, MessageRows, Bars),
    svg_bar_chart('out/bench/concurrency.svg',
                  'Cost of one message by operator, microseconds', Bars),
    format("~nWrote out/bench/concurrency.txt and out/bench/concurrency.svg~n").

per_op(Goal, Count, Microseconds) :-
    runs(Runs),
    best_time(Goal, Runs, Seconds),
    Microseconds is Seconds * 1.0e6 / Count.

		 /*******************************
		 *        MESSAGE COSTS         *
		 *******************************/

message_costs(Rows) :-
    N = 2000,
    per_op(forall(between(1, N, _), bench_1 :: echo(a, _)), N, Seq),
    per_op(forall(between(1, N, _), bench_1 :& echo(a, _)), N, ParI),
    per_op(forall(between(1, N, _), ( bench_1 :<<: echo(a, _), sync )), N, ParII),
    per_op(par_iii_round(N), N, ParIII),
    round_trip(bare, N, Raw),
    round_trip(claimed, N, Claimed),
    Rows = [ row('SEQ  O :: M', Seq),
             row('PAR_I  O :& M', ParI),
             row('PAR_II  O :<<: M, sync', ParII),
             row('PAR_III  O :<< M (until all ran)', ParIII),
             row('bare queue round trip to a thread', Raw),
             row('the same, with a claimed record', Claimed)
           ].

%   PAR_III answers nothing: the run ends when a last message, sent after
%   the others, has signalled back.
par_iii_round(N) :-
    thread_self(Me),
    forall(between(1, N, _), bench_2 :<< echo(a, _)),
    bench_2 :<< thread_signal_back(Me),
    thread_get_message(par_iii_done).

method(thread_signal_back(Thread)) :-
    thread_send_message(Thread, par_iii_done).

%   round_trip(+Kind, +N, -Microseconds): a message to a persistent
%   thread and its answer, through bare message queues.  Kind `claimed`
%   adds what a mailbox needs so that the sender can take a list back
%   that the thread has not taken yet: a record of the message, asserted
%   before it is sent and claimed, retracted, by the thread.

:- dynamic claimable/1.

round_trip(Kind, N, Microseconds) :-
    message_queue_create(Queue),
    thread_self(Me),
    thread_create(echo_loop(Kind, Queue), Thread, []),
    per_op(forall(between(1, N, I), ping(Kind, Queue, Me, I)), N, Microseconds),
    thread_send_message(Queue, stop),
    thread_join(Thread, _),
    message_queue_destroy(Queue).

ping(bare, Queue, Me, I) :-
    thread_send_message(Queue, ping(Me, I)),
    thread_get_message(pong(I)).
ping(claimed, Queue, Me, I) :-
    assertz(claimable(I)),
    thread_send_message(Queue, ping(Me, I)),
    thread_get_message(pong(I)).

echo_loop(Kind, Queue) :-
    thread_get_message(Queue, Message),
    (   Message = ping(Client, I)
    ->  claim(Kind, I),
        thread_send_message(Client, pong(I)),
        echo_loop(Kind, Queue)
    ;   true
    ).

claim(bare, _).
claim(claimed, I) :-
    retract(claimable(I)).

		 /*******************************
		 *            FAN-OUT           *
		 *******************************/

fan_out(Rows) :-
    Rounds = 500,
    maplist(fan_row(Rounds), [1, 2, 4, 8], Rows).

fan_row(Rounds, N, fan(N, Microseconds)) :-
    numlist(1, N, Is),
    maplist([I, O]>>atom_concat(bench_, I, O), Is, Objects),
    per_op(forall(between(1, Rounds, _),
                  ( forall(member(O, Objects), O :<<: echo(a, _)),
                    sync )),
           Rounds, Microseconds).

		 /*******************************
		 *       CRITICAL SECTIONS      *
		 *******************************/

critical_costs(Rows) :-
    critical_section(bench_section, []),
    N = 20000,
    per_op(forall(between(1, N, _), ( enter(bench_section), leave(bench_section) )), N, Bare),
    per_op(forall(between(1, N, _), with_critical_section(bench_section, true)), N, With),
    contended(2, 4000, Two),
    contended(4, 2000, Four),
    Rows = [ row('enter/1 + leave/1, uncontended', Bare),
             row('with_critical_section/2, uncontended', With),
             row('with_critical_section/2, 2 threads competing', Two),
             row('with_critical_section/2, 4 threads competing', Four)
           ].

%   Time per entry while Threads threads each enter Count times.
contended(Threads, Count, Microseconds) :-
    Total is Threads * Count,
    numlist(1, Threads, Is),
    per_op(( maplist([_, T]>>thread_create(forall(between(1, Count, _),
                                                   with_critical_section(bench_section, true)), T),
                     Is, Ts),
             maplist([T]>>thread_join(T, true), Ts) ),
           Total, Microseconds).

		 /*******************************
		 *        PAR_I SPEEDUP         *
		 *******************************/

par_i_speedup(Rows) :-
    worker_pool(Saved),
    memberchk(min(Min), Saved),
    memberchk(max(Max), Saved),
    Work = 1000000,
    Goal = bench_3 :& [work(Work, _), work(Work, _), work(Work, _), work(Work, _)],
    per_op(( bench_3 :: work(Work, _), bench_3 :: work(Work, _),
             bench_3 :: work(Work, _), bench_3 :: work(Work, _) ), 1, Seq),
    set_worker_pool([min(1), max(1)]),
    per_op(Goal, 1, One),
    set_worker_pool([min(2), max(2)]),
    per_op(Goal, 1, Two),
    set_worker_pool([min(Min), max(Max)]),
    Rows = [speedup('SEQ, four methods one after another', Seq),
            speedup('PAR_I, 1 worker', One),
            speedup('PAR_I, 2 workers', Two)].

		 /*******************************
		 *            REPORT            *
		 *******************************/

report(MessageRows, FanRows, CriticalRows, SpeedupRows) :-
    memberchk(row(_, Seq), MessageRows),
    format("Cost of one message~n"),
    format("~w~t~44|~t~w~56|~t~w~68|~n", [operator, 'us/msg', 'vs SEQ']),
    format("~`-t~68|~n"),
    forall(member(row(Label, Us), MessageRows),
           ( Ratio is Us / Seq,
             format("~w~t~44|~t~2f~56|~t~1fx~68|~n", [Label, Us, Ratio]) )),
    nl,
    format("PAR_II fan-out to N objects and gather (post N, sync)~n"),
    format("~w~t~10|~t~w~24|~t~w~36|~n", ['N', 'us/round', 'vs N=1']),
    format("~`-t~36|~n"),
    memberchk(fan(1, One), FanRows),
    forall(member(fan(N, Us), FanRows),
           ( Ratio is Us / One,
             format("~d~t~10|~t~1f~24|~t~2fx~36|~n", [N, Us, Ratio]) )),
    nl,
    format("Critical sections~n"),
    format("~w~t~50|~t~w~62|~n", [case, 'us/entry']),
    format("~`-t~62|~n"),
    forall(member(row(Label, Us), CriticalRows),
           format("~w~t~50|~t~2f~62|~n", [Label, Us])),
    nl,
    format("PAR_I on four CPU-bound methods~n"),
    format("~w~t~44|~t~w~56|~t~w~68|~n", [case, 'ms', 'speedup']),
    format("~`-t~68|~n"),
    memberchk(speedup(_, SeqUs), SpeedupRows),
    forall(member(speedup(Label, Us), SpeedupRows),
           ( Ms is Us / 1000, S is SeqUs / Us,
             format("~w~t~44|~t~1f~56|~t~2fx~68|~n", [Label, Ms, S]) )),
    nl,
    memberchk(row('PAR_II  O :<<: M, sync', ParII), MessageRows),
    memberchk(row('bare queue round trip to a thread', Raw), MessageRows),
    memberchk(row('the same, with a claimed record', Claimed), MessageRows),
    memberchk(fan(4, Four), FanRows),
    RoundTripRatio is ParII / Raw,
    ClaimedRatio is ParII / Claimed,
    FloorRatio is Claimed / Raw,
    FanRatio is Four / One,
    verdict(RoundTripRatio =< 1.5, RoundTripOk),
    verdict(FanRatio =< 4, FanOk),
    format("target: PAR_II post + sync / bare queue round trip <= 1.5x: ~2fx (~w)~n",
           [RoundTripRatio, RoundTripOk]),
    format("    (a claimed record alone makes the round trip ~2fx the bare one; PAR_II is ~2fx that)~n",
           [FloorRatio, ClaimedRatio]),
    format("target: fan-out to 4 objects <= 4x one: ~2fx (~w)~n", [FanRatio, FanOk]).

verdict(Goal, met) :- call(Goal), !.
verdict(_, 'not met').

% The round trips of bare queues are references, drawn grey.
message_bar(row(Label, Us), bar(Label, Us, us, Colour)) :-
    (   ( sub_atom(Label, 0, _, _, bare) ; sub_atom(Label, 0, _, _, 'the same') )
    ->  Colour = '#999999'
    ;   Colour = '#2b7bb9'
    ).
