/*  Tests of the concurrent operators (PAR_I, PAR_II with sync, PAR_III),
    exclusive/1 and the emergency stop.  Threads meet through message
    queues; timeouts only turn a hang into a failure.  Each concurrency
    test runs many times so that a race shows up.
*/
:- module(test_concurrency, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop)).
:- use_module(programs/concurrent_robots).
:- discontiguous test/1, test/2.

with_queues(Queues, Goal) :-
    setup_call_cleanup(maplist([Q]>>message_queue_create(Q), Queues),
                       Goal,
                       maplist([Q]>>catch(message_queue_destroy(Q), _, true), Queues)).

fresh_worker(Name) :-
    worker :: create(Name, none).

:- begin_tests(par_i).

test(methods_run_at_the_same_time) :-
    forall(between(1, 50, _),
           with_queues([A, B],
                       assertion(cw_1 :& [meet(A, B, 5), meet(B, A, 5)]))).

test(seq_does_not_run_them_at_the_same_time, [fail]) :-
    with_queues([A, B], cw_1 :: [meet(A, B, 0.05), meet(B, A, 0.05)]).

test(bindings_at_once, [true(X-Y-Z == a-4-b)]) :-
    cw_1 :& [echo(a, X), square(2, Y), echo(b, Z)].

test(single_message, [true(X == 9)]) :-
    cw_1 :& square(3, X).

test(failure_cancels_siblings, [true(Cleaned == [cleaned(f)])]) :-
    clear_journal,
    with_queues([R], \+ cw_1 :& [block(f, R), after_block_refuse(R, f)]),
    journal(Cleaned).

test(exception_rethrown_after_cancel, [true(E-Cleaned == exploded-[cleaned(x)])]) :-
    clear_journal,
    with_queues([R], catch(cw_1 :& [block(x, R), after_block_explode(R, x)], E, true)),
    journal(Cleaned).

test(timeout_cancels_all, [true(E-Cleaned == time_limit_exceeded-[cleaned(t)])]) :-
    clear_journal,
    with_queues([R], catch(par_i(cw_1, [block(t, R)], 0.1), E, true)),
    journal(Cleaned).

test(nested_par_i_does_not_starve) :-
    forall(between(1, 20, _),
           ( cw_1 :& [nested_par(A), nested_par(B), nested_par(C), nested_par(D)],
             assertion([A, B, C, D] == [a-b, a-b, a-b, a-b]) )).

test(stress_results, [true(Squares == [1, 4, 9, 16])]) :-
    forall(between(1, 200, _),
           ( cw_2 :& [square(1, P), square(2, Q), square(3, R), square(4, S)],
             assertion([P, Q, R, S] == [1, 4, 9, 16]) )),
    cw_2 :& [square(1, P1), square(2, Q1), square(3, R1), square(4, S1)],
    Squares = [P1, Q1, R1, S1].

test(unknown_receiver, [throws(error(existence_error(object, nobody), _))]) :-
    nobody :& [echo(a, _)].

test(bad_message, [throws(error(type_error(callable, 42), _))]) :-
    cw_1 :& [echo(a, _), 42].

test(unknown_method, [throws(error(existence_error(method, fly/0), _))]) :-
    cw_1 :& [fly].

:- end_tests(par_i).

:- begin_tests(par_ii).

test(bindings_only_at_sync) :-
    cw_1 :<<: echo(hello, X),
    (   var(X) -> Before = unbound ; Before = bound ),
    sync,
    assertion(Before == unbound),
    assertion(X == hello).

test(receivers_run_at_the_same_time) :-
    forall(between(1, 50, _),
           with_queues([A, B],
                       ( cw_1 :<<: meet(A, B, 5),
                         cw_2 :<<: meet(B, A, 5),
                         assertion(sync) ))).

test(one_senders_lists_in_order) :-
    forall(between(1, 10, _), ordered_round).

ordered_round :-
    fresh_worker(ordered),
    numlist(1, 300, Ns),
    forall(member(N, Ns), ordered :<<: append_log(N)),
    sync,
    ordered :: get_val(log, Log),
    ordered :: destroy,
    reverse(Log, InOrder),
    assertion(InOrder == Ns).

test(list_runs_in_order, [true(L == [3, 2, 1])]) :-
    fresh_worker(listed),
    listed :<<: [append_log(1), append_log(2), append_log(3), get_val(log, L)],
    sync,
    listed :: destroy.

test(fan_out_and_gather, [true(Ys == [1, 4, 9, 16])]) :-
    forall(member(N, [fan_1, fan_2, fan_3, fan_4]), fresh_worker(N)),
    maplist([O, X, Y]>>(O :<<: square(X, Y)), [fan_1, fan_2, fan_3, fan_4], [1, 2, 3, 4], Ys),
    sync,
    forall(member(N, [fan_1, fan_2, fan_3, fan_4]), N :: destroy).

test(sync_fails_if_a_list_failed, [fail]) :-
    cw_1 :<<: echo(a, _),
    cw_2 :<<: refuse,
    sync.

test(failed_sync_settles_everything, [true(X == b)]) :-
    cw_1 :<<: refuse,
    \+ sync,
    cw_1 :<<: echo(b, X),
    sync.

test(sync_rethrows, [throws(exploded)]) :-
    cw_1 :<<: explode,
    sync.

test(sync_timeout_then_later_sync, [true(E-X == time_limit_exceeded-late)]) :-
    with_queues([A, B],
                ( cw_1 :<<: [meet(A, B, 5), echo(late, X)],
                  catch(sync(0.05), E, true),
                  thread_send_message(A, go),
                  sync )).

test(activation_syncs_before_return, [true(A-B == first-second)]) :-
    forall(between(1, 50, _),
           ( cw_2 :: posts_to_self(A0, B0),
             assertion(A0-B0 == first-second) )),
    cw_2 :: posts_to_self(A, B).

test(self_send_from_mailbox_thread, [true(A-B == first-second)]) :-
    cw_1 :<<: posts_to_self(A, B),
    sync.

test(unknown_receiver, [throws(error(existence_error(object, nobody), _))]) :-
    nobody :<<: echo(a, _).

test(partial_list, [throws(error(type_error(list, [echo(a, _)|foo]), _))]) :-
    cw_1 :<<: [echo(a, _)|foo].

:- end_tests(par_ii).

% Both meetings completed when both queues are empty again and each
% signal was taken: poll the observable state, bounded.
wait_met(A, B) :-
    wait_met(A, B, 10000).
wait_met(A, B, N) :-
    message_queue_property(A, size(SA)),
    message_queue_property(B, size(SB)),
    (   SA =:= 0, SB =:= 0
    ->  true
    ;   N > 0
    ->  sleep(0.001), N1 is N - 1, wait_met(A, B, N1)
    ;   fail
    ).

wait_errors(N) :-
    wait_errors(N, 10000).
wait_errors(N, Tries) :-
    (   aggregate_all(count, proloop_messages:async_error_(_, _, _), C), C >= N
    ->  true
    ;   Tries > 0
    ->  sleep(0.001), T1 is Tries - 1, wait_errors(N, T1)
    ;   fail
    ).

:- begin_tests(par_iii).

test(methods_run_at_the_same_time) :-
    forall(between(1, 30, _),
           with_queues([A, B, Done],
                       ( cw_1 << [meet(A, B, 5), meet(B, A, 5)],
                         cw_2 << [signal(Done, one)],
                         thread_get_message(Done, one, [timeout(5)]),
                         wait_met(A, B) ))).

test(problems_are_kept_and_cleared, [true(Kept-Again == [async_error(cw_1, explode, exception(exploded)), async_error(cw_1, refuse, failed)]-[])]) :-
    async_errors(_),
    with_queues([Done],
                ( cw_1 << explode,
                  cw_1 << refuse,
                  cw_1 << signal(Done, marker),
                  thread_get_message(Done, marker, [timeout(5)]),
                  wait_errors(2) )),
    async_errors(Kept0),
    msort(Kept0, Kept),
    async_errors(Again).

test(no_bindings_come_back) :-
    cw_1 << echo(a, X),
    assertion(var(X)).

:- end_tests(par_iii).

:- begin_tests(exclusive).

test(exclusive_increments_are_exact, [true(N == 1600)]) :-
    fresh_worker(counted),
    numlist(1, 8, Is),
    maplist([_, T]>>thread_create(forall(between(1, 200, _), counted :: increment), T), Is, Ts),
    maplist([T]>>thread_join(T, true), Ts),
    counted :: count(N),
    counted :: destroy.

test(exclusive_under_par_i, [true(N == 400)]) :-
    fresh_worker(par_counted),
    forall(between(1, 100, _),
           par_counted :& [increment, increment, increment, increment]),
    par_counted :: count(N),
    par_counted :: destroy.

test(variables_always_readable) :-
    fresh_worker(readable),
    thread_create(forall(between(1, 2000, I), readable :: set_val(count, I)), W),
    forall(between(1, 2000, _),
           ( readable :: get_val(count, V), assertion(integer(V)) )),
    thread_join(W, true),
    readable :: destroy.

:- end_tests(exclusive).

:- begin_tests(emergency_stop, [cleanup(reset_emergency_stop)]).

test(running_method_cancelled_with_cleanup,
     [true(E-Cleaned == proloop_stopped-[cleaned(stop)]), cleanup(reset_emergency_stop)]) :-
    clear_journal,
    with_queues([R],
                ( thread_self(Me),
                  thread_create(( catch(cw_1 :& [block(stop, R)], E0, true),
                                  thread_send_message(Me, ended(E0)) ), T),
                  thread_get_message(R, blocking(stop)),
                  emergency_stop,
                  thread_get_message(ended(E)),
                  thread_join(T, _) )),
    journal(Cleaned).

test(new_messages_refused, [cleanup(reset_emergency_stop)]) :-
    emergency_stop,
    catch(cw_1 :: echo(a, _), E1, true),
    catch(cw_1 :& echo(a, _), E2, true),
    catch(cw_1 :<<: echo(a, _), E3, true),
    catch(cw_1 << echo(a, _), E4, true),
    assertion([E1, E2, E3, E4] == [proloop_stopped, proloop_stopped, proloop_stopped, proloop_stopped]),
    assertion(emergency_stopped).

test(reset_restores, [true(X == a)]) :-
    emergency_stop,
    reset_emergency_stop,
    \+ emergency_stopped,
    cw_1 :: echo(a, X).

test(mailbox_list_cancelled, [true(E == proloop_stopped), cleanup(reset_emergency_stop)]) :-
    clear_journal,
    with_queues([R],
                ( cw_2 :<<: block(mb, R),
                  thread_get_message(R, blocking(mb)),
                  emergency_stop,
                  catch(sync, E, true) )).

:- multifile proloop_messages:stop_robots/0.
:- dynamic robots_stopped/0.
proloop_messages:stop_robots :-
    assertz(robots_stopped).

test(stop_robots_hook_called, [cleanup(reset_emergency_stop)]) :-
    retractall(robots_stopped),
    emergency_stop,
    assertion(robots_stopped).

:- end_tests(emergency_stop).

:- begin_tests(worker_pool).

test(configure_and_read) :-
    worker_pool(Before),
    memberchk(min(Min), Before),
    memberchk(max(Max), Before),
    set_worker_pool([min(1), max(64)]),
    worker_pool(After),
    set_worker_pool([min(Min), max(Max)]),
    assertion(memberchk(min(1), After)),
    assertion(memberchk(max(64), After)).

test(bad_option, [throws(error(domain_error(worker_pool_option, size(3)), _))]) :-
    set_worker_pool([size(3)]).

test(min_above_max, [throws(error(domain_error(worker_pool, _), _))]) :-
    set_worker_pool([min(10), max(2)]).

:- end_tests(worker_pool).
