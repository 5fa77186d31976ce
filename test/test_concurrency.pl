/*  Tests of the concurrent operators (PAR_I, PAR_II with sync, PAR_III),
    exclusive/1 and the emergency stop.  Threads meet through message
    queues; timeouts only turn a hang into a failure.  Each concurrency
    test runs many times so that a race shows up.
*/
:- module(test_concurrency, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(time), [call_with_time_limit/2]).
:- use_module(library(proloop)).
:- use_module(programs/concurrent_robots).
:- use_module(programs/waiting_robots).
:- use_module(lib/section_waits).
:- use_module(lib/eventually).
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

test(nested_par_i_at_pool_limit, [true(X-Y == (a-b)-(a-b))]) :-
    worker_pool(Saved),
    memberchk(min(Min), Saved),
    memberchk(max(Max), Saved),
    setup_call_cleanup(set_worker_pool([min(1), max(2)]),
                       par_i(cw_1, [nested_par(X), nested_par(Y)], 30),
                       set_worker_pool([min(Min), max(Max)])).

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

test(bindings_at_sync, [true(X == hello)]) :-
    cw_1 :<<: echo(hello, X),
    sync.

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

test(nested_activation_keeps_order) :-
    forall(between(1, 20, _), nested_order_round).

%   The outer lists wait behind a busy receiver; a nested activation in
%   the same thread posts to the same receiver and syncs: its list must
%   run after the outer ones.
nested_order_round :-
    fresh_worker(nested_target),
    with_queues([Q],
                ( nested_target :<<: wait_then_log(Q, 0),
                  nested_target :<<: append_log(1),
                  thread_send_message(Q, go),
                  cw_2 :: post_log(nested_target, 2),
                  sync )),
    nested_target :: get_val(log, Log),
    nested_target :: destroy,
    assertion(Log == [2, 1, 0]).

test(interrupted_sync_keeps_lists, [true(X-Y == first-second)]) :-
    fresh_worker(interrupted_target),
    with_queues([Q],
                ( interrupted_target :<<: wait_then_log(Q, 0),
                  interrupted_target :<<: echo(first, X),
                  interrupted_target :<<: echo(second, Y),
                  % The alarm interrupts the sync from outside (a signal),
                  % not by the sync's own timeout.
                  catch(call_with_time_limit(0.1, sync), time_limit_exceeded, true),
                  thread_send_message(Q, go),
                  sync(10) )),
    interrupted_target :: destroy.

%   The answer of one receiver comes while the sync waits for another
%   that runs a list, which nobody can take back: the interrupted sync
%   keeps the answer it had, and the next one settles both lists.
test(interrupted_wait_keeps_answers, [true(X-Y == first-second)]) :-
    fresh_worker(waited_target),
    with_queues([Q],
                ( waited_target :<<: [wait_then_log(Q, 0), echo(second, Y)],
                  cw_1 :<<: echo(first, X),
                  catch(call_with_time_limit(0.1, sync), time_limit_exceeded, true),
                  thread_send_message(Q, go),
                  sync(10) )),
    waited_target :: destroy.

%   Lists posted while their receiver is destroyed: each post is refused
%   or its list runs and is answered (a message to a destroyed object
%   raises), so no sync waits for ever, and the mailbox thread ends.  The
%   destruction comes after the poster's first list was answered, while it
%   goes on posting.
test(posts_meeting_destruction_are_answered) :-
    thread_count(Before),
    forall(between(1, 30, _), posts_meeting_destruction),
    eventually(thread_count_at_most(Before), 10).

posts_meeting_destruction :-
    fresh_worker(doomed_target),
    thread_self(Main),
    thread_create(post_until_gone(doomed_target, Main, 0), Poster, []),
    thread_get_message(posting(Poster, First)),
    assertion(First == accepted),
    doomed_target :: destroy,
    call_with_time_limit(10, thread_join(Poster, Status)),
    assertion(Status == true).

post_until_gone(Name, Main, N) :-
    (   N < 200,
        catch(Name :<<: echo(N, _), error(existence_error(object, Name), _), fail)
    ->  catch(sync(10), error(existence_error(_, _), _), true),
        (   N == 0
        ->  thread_self(Me),
            thread_send_message(Main, posting(Me, accepted))
        ;   true
        ),
        N1 is N + 1,
        post_until_gone(Name, Main, N1)
    ;   N == 0
    ->  thread_self(Me),
        thread_send_message(Main, posting(Me, refused))
    ;   true
    ).

%   A cyclic term crosses to the mailbox thread and back, and is kept
%   by its sender while the list is outstanding.
test(cyclic_terms_posted, [true(Y == X)]) :-
    X = f(X),
    cw_1 :<<: echo(X, Y),
    sync.

%   The tables of the mailboxes take only their own handles and request
%   numbers.
test(mailbox_table_arguments_checked) :-
    catch(proloop_native:mailbox_request_native(not_a_mailbox, _), E1, true),
    assertion(E1 = error(type_error(mailbox, not_a_mailbox), _)),
    proloop_native:mailbox_native(Mailbox),
    catch(proloop_native:mailbox_serve_native(Mailbox, -1, _), E2, true),
    assertion(E2 = error(domain_error(mailbox_request, -1), _)),
    catch(proloop_native:mailbox_take_native(Mailbox, _, _), E3, true),
    assertion(E3 = error(instantiation_error, _)).

%   A closed table takes no more requests, and is drained once the ones
%   it took have ended.
test(closed_mailbox_table_drains) :-
    proloop_native:mailbox_native(Mailbox),
    proloop_native:mailbox_request_native(Mailbox, Id),
    proloop_native:mailbox_close_native(Mailbox),
    assertion(\+ proloop_native:mailbox_request_native(Mailbox, _)),
    assertion(\+ proloop_native:mailbox_drained_native(Mailbox)),
    assertion(proloop_native:mailbox_take_native(Mailbox, Id, run)),
    assertion(proloop_native:mailbox_drained_native(Mailbox)).

test(post_through_helper_is_synced, [fail]) :-
    cw_1 :& post_via_helper(cw_2).

test(destroyed_object_releases_mailbox) :-
    thread_count(Before),
    forall(between(1, 20, I),
           ( atom_concat(short_lived_, I, Name),
             fresh_worker(Name),
             Name :<<: echo(a, _),
             sync,
             Name :: destroy )),
    eventually(thread_count_at_most(Before), 10).

thread_count(N) :-
    aggregate_all(count, thread_property(_, status(running)), N).

thread_count_at_most(N) :-
    thread_count(Count),
    Count =< N.

%   Each message tells which one ran before it.  Posting and syncing cost
%   the same per list however many are outstanding, so this takes seconds;
%   the limit only turns a cost that grows with them into a failure.
test(hundred_thousand_posts_one_sync, [true(Previous == Expected)]) :-
    setup_call_cleanup(waiting_robot :: create(wr_counted, none),
                       call_with_time_limit(120,
                                            ( numlist(1, 100000, Ns),
                                              maplist([N, P]>>(wr_counted :<<: next(N, P)),
                                                      Ns, Previous),
                                              sync )),
                       wr_counted :: destroy),
    numlist(0, 99999, Expected).

test(unknown_receiver, [throws(error(existence_error(object, nobody), _))]) :-
    nobody :<<: echo(a, _).

test(partial_list, [throws(error(type_error(list, [echo(a, _)|foo]), _))]) :-
    cw_1 :<<: [echo(a, _)|foo].

:- end_tests(par_ii).

errors_kept(N) :-
    aggregate_all(count, proloop_messages:async_error_(_, _, _), Count),
    Count >= N.

%   What objects may hold while they exist: atoms, flags, message queues,
%   mutexes, threads and the dynamic facts of PROLoop's modules.
resources(resources(Atoms, Flags, Queues, Mutexes, Threads, Facts)) :-
    garbage_collect,
    garbage_collect_clauses,
    garbage_collect_atoms,
    statistics(atoms, Atoms),
    aggregate_all(count, current_flag(_), Flags),
    aggregate_all(count, message_queue_property(_, size(_)), Queues),
    aggregate_all(count, mutex_property(_, status(_)), Mutexes),
    aggregate_all(count, thread_property(_, status(running)), Threads),
    aggregate_all(sum(N),
                  ( current_module(M),
                    sub_atom(M, 0, _, _, proloop_),
                    current_predicate(M:Name/Arity),
                    functor(Head, Name, Arity),
                    predicate_property(M:Head, dynamic),
                    \+ predicate_property(M:Head, imported_from(_)),
                    predicate_property(M:Head, number_of_clauses(N)) ),
                  Facts).

%   Creates Count objects, sends each a PAR_II list that takes its lock
%   and answers, syncs and destroys them all.  Runs under \+ \+, so
%   that only what PROLoop keeps can hold the objects' names.
object_cycle(Count) :-
    \+ \+ ( numlist(1, Count, Is),
            maplist([I, Name]>>format(atom(Name), 'tc_cycled_~d', [I]), Is, Names),
            forall(member(Name, Names), fresh_worker(Name)),
            maplist([Name, Y]>>(Name :<<: [increment, echo(Name, Y)]), Names, Ys),
            sync,
            assertion(Ys == Names),
            forall(member(Name, Names), Name :: destroy) ).

%   Mailbox threads end, and destroy their queues, after their objects,
%   and what an ended thread referred to goes some time after it: waits
%   until Resources are within those of Before (allowing a fixed slack of
%   atoms), and gives the last ones when they are not within ten seconds,
%   so that the test's assertions name the resource that stays.
settled_resources(Before, Resources) :-
    catch(eventually(settled(Before, Resources), 10),
          error(timeout_error(_, _), _),
          resources(Resources)).

settled(Before, Resources) :-
    resources(Resources),
    within(Before, Resources).

within(resources(Atoms0, Flags0, Queues0, Mutexes0, Threads0, Facts0),
       resources(Atoms, Flags, Queues, Mutexes, Threads, Facts)) :-
    Atoms =< Atoms0 + 100,
    Flags =< Flags0,
    Queues =< Queues0,
    Mutexes =< Mutexes0,
    Threads =< Threads0,
    Facts =< Facts0.

:- begin_tests(object_lifecycle).

test(create_destroy_cycle_leaves_nothing_behind) :-
    object_cycle(10),
    resources(Before),
    object_cycle(2000),
    settled_resources(Before, After),
    Before = resources(Atoms0, Flags0, Queues0, Mutexes0, Threads0, Facts0),
    After = resources(Atoms, Flags, Queues, Mutexes, Threads, Facts),
    assertion(Atoms =< Atoms0 + 100),
    assertion(Flags =< Flags0),
    assertion(Queues =< Queues0),
    assertion(Mutexes =< Mutexes0),
    assertion(Threads =< Threads0),
    assertion(Facts =< Facts0).

%   Threads send a failing method at the same time to a fresh object,
%   whose dispatch clause the first of them makes: each send fails, and
%   the method runs once for each.
test(first_sends_of_a_failing_method) :-
    forall(between(1, 50, _),
           ( fresh_worker(tc_refusing),
             findall(T, ( between(1, 4, _),
                          thread_create(\+ tc_refusing :: refuse_counted, T, []) ), Ts),
             maplist([T]>>thread_join(T, true), Ts),
             tc_refusing :: get_val(count, Runs),
             tc_refusing :: destroy,
             assertion(Runs == 4) )).

%   Writes that meet the destruction of their object leave no value for
%   the next object of that name.
test(writes_meeting_destruction_leave_nothing) :-
    forall(between(1, 200, _),
           ( fresh_worker(tc_written),
             findall(W, ( between(1, 2, _), thread_create(keep_writing(tc_written), W, []) ), Ws),
             eventually(( tc_written :: get_val(count, C), C > 0 ), 10),
             tc_written :: destroy,
             maplist([W]>>thread_join(W, true), Ws),
             fresh_worker(tc_written),
             findall(V, inst(tc_written, count, V), Values),
             tc_written :: destroy,
             assertion(Values == [0]) )).

%   Writes until the object has gone.
keep_writing(Name) :-
    catch(keep_writing(Name, 1), error(existence_error(_, _), _), true).

keep_writing(Name, I) :-
    Name :: set_val(count, I),
    I1 is I + 1,
    keep_writing(Name, I1).

:- end_tests(object_lifecycle).

:- begin_tests(wait_for_graph).

%   A method holds a section while its PAR_I jobs need it: one of the
%   waiters raises proloop_deadlock, a job or the method.  A time-out
%   fails the test.
test(par_i_deadlock_detected) :-
    thread_self(Me),
    catch(call_with_time_limit(10, wr_1 :: job), E, true),
    assertion(( E = proloop_deadlock([waits(W, wr_buffer, Me), waits(Me, job(step), W)])
              ; E = proloop_deadlock([waits(Me, job(step), W), waits(W, wr_buffer, Me)])
              )).

%   A sender holds a section and syncs on a list that waits for it.
test(sync_deadlock_detected) :-
    thread_self(Me),
    catch(call_with_time_limit(10,
                               with_critical_section(wr_buffer,
                                                     ( wr_1 :<<: step,
                                                       wait_until_waiters(wr_buffer, 1),
                                                       sync ))),
          E, true),
    sync,
    assertion(E = proloop_deadlock([waits(Me, sync(wr_1), T), waits(T, wr_buffer, Me)])).

test(section_released_after_deadlock, [true(Holder-Waiting == none-[])]) :-
    catch(call_with_time_limit(10, wr_1 :: job), E, true),
    assertion(subsumes_term(proloop_deadlock(_), E)),
    critical_queue(wr_buffer, Holder, Waiting).

:- end_tests(wait_for_graph).

:- begin_tests(par_iii).

%   Definition 4.4 of the book: `:<<` is PAR_III, concurrency between
%   objects and between the methods of one list, the sender not waiting.
test(methods_run_at_the_same_time) :-
    forall(between(1, 30, _),
           with_queues([A, B, Done],
                       ( cw_1 :<< [meet_and_report(A, B, 5, Done),
                                  meet_and_report(B, A, 5, Done)],
                         thread_get_message(Done, R1),
                         thread_get_message(Done, R2),
                         msort([R1, R2], Reports),
                         assertion(Reports = [met(_), met(_)]) ))).

test(problems_are_kept_and_cleared, [true(Kept-Again == [async_error(cw_1, explode, exception(exploded)), async_error(cw_1, refuse, failed)]-[])]) :-
    async_errors(_),
    with_queues([Done],
                ( cw_1 :<< explode,
                  cw_1 :<< refuse,
                  cw_1 :<< signal(Done, marker),
                  thread_get_message(Done, marker, [timeout(5)]),
                  eventually(errors_kept(2), 10) )),
    async_errors(Kept0),
    msort(Kept0, Kept),
    async_errors(Again).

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

test(lock_destroyed_with_its_object) :-
    fresh_worker(locked),
    locked :: increment,
    assertion(mutex_property('proloop exclusive locked', status(_))),
    locked :: destroy,
    assertion(\+ catch(mutex_property('proloop exclusive locked', _), _, fail)),
    fresh_worker(locked),
    locked :: [increment, count(N)],
    assertion(N == 1),
    locked :: destroy.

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

%   Taking the clauses of a receiver out of the dispatch predicates
%   leaves the stop in front of the clauses of the others.
test(stop_outlives_a_destruction, [cleanup(reset_emergency_stop), true(E == proloop_stopped)]) :-
    cw_1 :: echo(x, _),
    fresh_worker(tc_stopping),
    tc_stopping :: echo(x, _),
    emergency_stop,
    proloop_objects:destroy_instance(tc_stopping),
    catch(cw_1 :: echo(y, _), E, true).

test(new_messages_refused, [cleanup(reset_emergency_stop)]) :-
    emergency_stop,
    catch(cw_1 :: echo(a, _), E1, true),
    catch(cw_1 :& echo(a, _), E2, true),
    catch(cw_1 :<<: echo(a, _), E3, true),
    catch(cw_1 :<< echo(a, _), E4, true),
    catch(cw_1 << echo(a, _), E5, true),
    assertion([E1, E2, E3, E4, E5] == [proloop_stopped, proloop_stopped, proloop_stopped,
                                       proloop_stopped, proloop_stopped]),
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
:- dynamic robots_stopped/1.
proloop_messages:stop_robots :-
    assertz(robots_stopped(first)).
proloop_messages:stop_robots :-
    throw(driver_failed).
proloop_messages:stop_robots :-
    assertz(robots_stopped(third)).

test(every_driver_stopped, [true(Stopped == [first, third]), cleanup(reset_emergency_stop)]) :-
    retractall(robots_stopped(_)),
    emergency_stop,
    findall(R, robots_stopped(R), Stopped).

test(queued_lists_withdrawn, [true(E-Log == proloop_stopped-[]), cleanup(reset_emergency_stop)]) :-
    fresh_worker(stop_target),
    with_queues([R],
                ( stop_target :<<: block(queued, R),
                  thread_get_message(R, blocking(queued)),
                  forall(between(1, 5, I), stop_target :<<: append_log(I)),
                  emergency_stop,
                  catch(sync, E, true),
                  reset_emergency_stop )),
    stop_target :: get_val(log, Log),
    stop_target :: destroy.

%   A withdrawal of the queued lists right after each post, as an
%   emergency stop makes one: no list runs to its end, claimed by its
%   mailbox thread before the withdrawal or after, and withdrawals for one
%   reason keep one record of it.  The posts come from a thread of their
%   own, whose lists end with it.
:- dynamic finished_list/1.

test(list_posted_before_a_withdrawal_never_finishes,
     [ setup(fresh_worker(withdrawn_target)),
       cleanup(( withdrawn_target :: destroy, retractall(finished_list(_)) )),
       true(Status-Finished-Records == true-[]-1)
     ]) :-
    thread_create(posts_withdrawn(100), Poster, []),
    thread_join(Poster, Status),
    findall(N, finished_list(N), Finished),
    aggregate_all(count, proloop_mailbox:withdrawal_(_, test_withdrawal), Records).

posts_withdrawn(Count) :-
    forall(between(1, Count, N),
           ( proloop_mailbox:post(withdrawn_target, _, (sleep(0.01), assertz(finished_list(N)))),
             proloop_mailbox:cancel_all_mailboxes(test_withdrawal),
             catch(sync(5), test_withdrawal, true)
           )).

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
