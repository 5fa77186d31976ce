/*  Benchmark of PROLoop's concurrent operators and critical sections.

    make bench        or        swipl -O -p library=prolog bench/concurrency.pl

    Measured side by side in one run:
      - the cost of one message by each operator, against SEQ, and the
        round trip of a bare message queue to a persistent thread: the
        floor any operator that crosses threads pays on this machine;
        with it the same round trip carrying a record of the message
        that the sender asserts and the thread retracts, and the round
        trip of what every PAR_II list needs whatever its bookkeeping:
        the send's checks, a claim in a mailbox table (so that the
        sender can take a list back), the method run by the thread and
        its result carried back;
      - PAR_II fan-out to N objects and gather with sync/0;
      - entering and leaving a critical section, uncontended and with
        2 and 4 threads competing;
      - the speedup of PAR_I on CPU-bound methods with 1 and 2 workers.
    Prints tables and writes out/bench/concurrency.txt and .svg.
*/

:- use_module(library(proloop)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(aggregate)).
:- use_module(lib/bench_report).
:- use_module(library(proloop/native),
              [ mailbox_native/1,
                mailbox_request_native/2,
                mailbox_serve_native/3,
                mailbox_served_native/2
              ]).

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

%   PAR_II and the round trips it is compared with are measured in
%   turns, one run of each after the other, and each figure is the best
%   of its turns: how fast threads wake each other changes from one
%   second to the next on a shared machine, and a ratio of figures from
%   different moments would measure that.

message_costs(Rows) :-
    N = 2000,
    per_op(forall(between(1, N, _), bench_1 :: echo(a, _)), N, Seq),
    per_op(forall(between(1, N, _), bench_1 :& echo(a, _)), N, ParI),
    per_op(par_iii_round(N), N, ParIII),
    maplist(start_echo, [bare, claimed, list], Echoes),
    maplist(pings(N), Echoes, Pings),
    turns(7, [forall(between(1, N, _), ( bench_1 :<<: echo(a, _), sync ))|Pings], Seconds),
    maplist(stop_echo, Echoes),
    maplist(per_message(N), Seconds, [ParII, Raw, Claimed, List]),
    Rows = [ row('SEQ  O :: M', Seq),
             row('PAR_I  O :& M', ParI),
             row('PAR_II  O :<<: M, sync', ParII),
             row('PAR_III  O :<< M (until all ran)', ParIII),
             row('bare queue round trip to a thread', Raw),
             row('the same, with a claimed record', Claimed),
             row('the same, with a checked, claimed method', List)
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

%   turns(+Turns, :Goals, -Seconds): Seconds are the best wall times of
%   Goals, run one after the other Turns times.
turns(Turns, Goals, Seconds) :-
    findall(I-Time,
            ( between(1, Turns, _),
              nth1(I, Goals, Goal),
              best_time(Goal, 1, Time) ),
            Timed),
    length(Goals, Count),
    findall(Best,
            ( between(1, Count, I),
              aggregate_all(min(Time), member(I-Time, Timed), Best) ),
            Seconds).

per_message(N, Seconds, Microseconds) :-
    Microseconds is Seconds * 1.0e6 / N.

%   A round trip of Kind: a message to a persistent thread and its
%   answer, through bare message queues.  Kind `claimed` adds what a
%   mailbox needs so that the sender can take a list back that the
%   thread has not taken yet: a record of the message, asserted before it
%   is sent and claimed, retracted, by the thread.  Kind `list` carries
%   the message echo(a, X) to bench_1 as PAR_II does, with none of its
%   bookkeeping: the sender checks the send, queues a request in a
%   mailbox table and sends the list; the thread claims the request, runs
%   the method and answers with the instantiated list, which the sender
%   unifies.

:- dynamic claimable/1.

start_echo(Kind, echo(Kind, Queue, Mailbox, Thread)) :-
    message_queue_create(Queue),
    mailbox_native(Mailbox),
    thread_create(echo_loop(Kind, Queue, Mailbox), Thread, []).

stop_echo(echo(_, Queue, _, Thread)) :-
    thread_send_message(Queue, stop),
    thread_join(Thread, _),
    message_queue_destroy(Queue).

pings(N, echo(Kind, Queue, Mailbox, _), forall(between(1, N, I), ping(Kind, Queue, Mailbox, Me, I))) :-
    thread_self(Me).

ping(bare, Queue, _, Me, I) :-
    thread_send_message(Queue, ping(Me, I, none)),
    thread_get_message(pong(I, _)).
ping(claimed, Queue, _, Me, I) :-
    assertz(claimable(I)),
    thread_send_message(Queue, ping(Me, I, none)),
    thread_get_message(pong(I, _)).
ping(list, Queue, Mailbox, Me, _) :-
    proloop_messages:checked_send(bench_1, echo(a, X), List),
    mailbox_request_native(Mailbox, Id),
    thread_send_message(Queue, ping(Me, Id, List)),
    thread_get_message(pong(Id, true(List))),
    X == a.

echo_loop(Kind, Queue, Mailbox) :-
    thread_get_message(Queue, Message),
    (   Message = ping(Client, I, Job)
    ->  claim(Kind, Mailbox, I, Job, Result),
        thread_send_message(Client, pong(I, Result)),
        echo_loop(Kind, Queue, Mailbox)
    ;   true
    ).

claim(bare, _, _, _, none).
claim(claimed, _, I, _, none) :-
    retract(claimable(I)).
claim(list, Mailbox, Id, List, Result) :-
    mailbox_serve_native(Mailbox, Id, run),
    (   catch(proloop_messages:deliver_all(List, bench_1), Error, true)
    ->  (   var(Error)
        ->  Result = true(List)
        ;   Result = exception(Error)
        )
    ;   Result = failed
    ),
    mailbox_served_native(Mailbox, Id).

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
    memberchk(row('the same, with a checked, claimed method', List), MessageRows),
    memberchk(fan(4, Four), FanRows),
    RoundTripRatio is ParII / Raw,
    ClaimedRatio is Claimed / Raw,
    FloorRatio is List / Raw,
    OverFloor is ParII / List,
    FanRatio is Four / One,
    verdict(RoundTripRatio =< 1.5, RoundTripOk),
    verdict(FanRatio =< 4, FanOk),
    format("target: PAR_II post + sync / bare queue round trip <= 1.5x: ~2fx (~w)~n",
           [RoundTripRatio, RoundTripOk]),
    format("    floor: what every PAR_II list needs (checks, claim, method, result back) is ~2fx~n",
           [FloorRatio]),
    format("    the bare round trip, a claimed record alone ~2fx; PAR_II is ~2fx that floor,~n",
           [ClaimedRatio, OverFloor]),
    format("    the rest its bookkeeping: outstanding lists, templates, activations, waits~n"),
    format("target: fan-out to 4 objects <= 4x one: ~2fx (~w)~n", [FanRatio, FanOk]).

verdict(Goal, met) :- call(Goal), !.
verdict(_, 'not met').

% The round trips of bare queues are references, drawn grey.
message_bar(row(Label, Us), bar(Label, Us, us, Colour)) :-
    (   ( sub_atom(Label, 0, _, _, bare) ; sub_atom(Label, 0, _, _, 'the same') )
    ->  Colour = '#999999'
    ;   Colour = '#2b7bb9'
    ).
