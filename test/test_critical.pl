:- module(test_critical, []).
:- use_module(library(plunit)).
:- use_module(lib/section_waits).
:- use_module(lib/eventually).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop/critical)).

:- dynamic counter/1, inside/1, order/1.
:- discontiguous test/1, test/2.

waiting_on(Section, Thread) :-
    critical_queue(Section, _, Waiting),
    memberchk(Thread, Waiting).

holds(Section, Thread) :-
    critical_queue(Section, Thread, _).

:- begin_tests(critical_declaration).

test(declare_and_list) :-
    critical_section(decl_a, [region(box(0, 0, 0, 100, 100, 50))]),
    assertion(current_critical_section(decl_a, [region(box(0,0,0,100,100,50))])).

test(redeclare_same) :-
    critical_section(decl_b, []),
    critical_section(decl_b, []).

test(redeclare_other, [throws(error(permission_error(modify, critical_section, decl_c), _))]) :-
    critical_section(decl_c, []),
    critical_section(decl_c, [region(box(0, 0, 0, 1, 1, 1))]).

test(bad_option, [throws(error(domain_error(critical_section_option, colour(red)), _))]) :-
    critical_section(decl_d, [colour(red)]).

test(bad_region, [throws(error(domain_error(box, box(1, 2)), _))]) :-
    critical_section(decl_e, [region(box(1, 2))]).

test(bad_name, [throws(error(type_error(atom, 42), _))]) :-
    critical_section(42, []).

test(unknown_enter, [throws(error(existence_error(critical_section, nowhere), _))]) :-
    enter(nowhere).

test(unknown_with, [throws(error(existence_error(critical_section, nowhere), _))]) :-
    with_critical_section([nowhere], true).

test(bad_timeout, [throws(error(domain_error(timeout, -1), _))]) :-
    critical_section(decl_f, []),
    enter(decl_f, -1).

:- end_tests(critical_declaration).

:- begin_tests(critical_basics).

test(enter_leave) :-
    critical_section(basic, []),
    thread_self(Me),
    enter(basic),
    critical_queue(basic, Holder, Waiting),
    leave(basic),
    critical_queue(basic, After, _),
    assertion(Holder == Me),
    assertion(Waiting == []),
    assertion(After == none).

test(reentrant) :-
    critical_section(basic, []),
    thread_self(Me),
    enter(basic),
    enter(basic),
    leave(basic),
    assertion(holds(basic, Me)),
    leave(basic),
    assertion(holds(basic, none)).

test(leave_unheld, [throws(error(permission_error(leave, critical_section, basic), _))]) :-
    critical_section(basic, []),
    leave(basic).

test(leave_other_threads, [throws(error(permission_error(leave, critical_section, basic), _))]) :-
    critical_section(basic, []),
    thread_create(enter(basic), T),
    thread_join(T, true),
    call_cleanup(leave(basic), release_dead_holder(basic)).

release_dead_holder(Section) :-
    catch(with_critical_section(Section, true), _, true).

test(with_releases_on_success) :-
    critical_section(basic, []),
    with_critical_section(basic, true),
    assertion(holds(basic, none)).

test(with_releases_on_failure, [fail]) :-
    critical_section(basic, []),
    call_cleanup(with_critical_section(basic, fail),
                 assertion(holds(basic, none))).

test(with_releases_on_exception, [throws(oops)]) :-
    critical_section(basic, []),
    call_cleanup(with_critical_section(basic, throw(oops)),
                 assertion(holds(basic, none))).

test(with_is_once, [true(Xs == [1])]) :-
    critical_section(basic, []),
    findall(X, with_critical_section(basic, member(X, [1, 2, 3])), Xs).

test(with_keeps_outer_entry) :-
    critical_section(basic, []),
    critical_section(basic2, []),
    thread_self(Me),
    enter(basic),
    with_critical_section([basic2, basic], true),
    assertion(holds(basic, Me)),
    assertion(holds(basic2, none)),
    leave(basic),
    assertion(holds(basic, none)).

test(holder_died_passes_on) :-
    critical_section(orphan, []),
    thread_create(enter(orphan), T),
    thread_join(T, true),
    thread_self(Me),
    with_critical_section(orphan, holds(orphan, Me)),
    assertion(holds(orphan, none)).

%   A thread waiting behind a holder that ends without leaving gets the
%   section when the holder ends, not only when somebody asks again.
test(waiter_served_when_holder_ends) :-
    critical_section(orphan2, []),
    message_queue_create(Go),
    thread_create(( enter(orphan2), thread_get_message(Go, go) ), Holder),
    wait_until_held(orphan2),
    thread_self(Me),
    thread_create(( enter(orphan2, 10), leave(orphan2), thread_send_message(Me, served) ),
                  Waiter),
    wait_until_waiters(orphan2, 1),
    thread_send_message(Go, go),
    thread_join(Holder, true),
    assertion(thread_get_message(Me, served, [timeout(5)])),
    thread_join(Waiter, true),
    message_queue_destroy(Go),
    assertion(holds(orphan2, none)).

%   A request that checks while it waits keeps its place: a later plain
%   request does not overtake it.
test(checking_waiter_keeps_its_place, [Order == [checking, later]]) :-
    critical_section(watched, []),
    message_queue_create(Go),
    message_queue_create(Served),
    thread_create(( enter(watched), thread_get_message(Go, go), leave(watched) ), Holder),
    wait_until_held(watched),
    thread_create(( enter(watched, 10, [check(true), every(0.05)]),
                    thread_send_message(Served, checking), leave(watched) ), B),
    wait_until_waiters(watched, 1),
    sleep(0.2),
    thread_create(( enter(watched, 10), thread_send_message(Served, later), leave(watched) ), C),
    wait_until_waiters(watched, 2),
    thread_send_message(Go, go),
    maplist(thread_join, [Holder, B, C]),
    thread_get_message(Served, First, [timeout(0)]),
    thread_get_message(Served, Second, [timeout(0)]),
    Order = [First, Second],
    message_queue_destroy(Go),
    message_queue_destroy(Served).

test(check_ends_the_wait, [E-Free == stop-none]) :-
    critical_section(watched2, []),
    message_queue_create(Go),
    thread_create(( enter(watched2), thread_get_message(Go, go), leave(watched2) ), Holder),
    wait_until_held(watched2),
    catch(enter(watched2, 10, [check(throw(stop)), every(0.05)]), E, true),
    critical_queue(watched2, _, Waiting),
    assertion(Waiting == []),
    thread_send_message(Go, go),
    thread_join(Holder, true),
    message_queue_destroy(Go),
    critical_queue(watched2, Free, _).

test(bad_enter_option, [throws(error(domain_error(enter_option, soon), _))]) :-
    critical_section(watched3, []),
    enter(watched3, 1, [soon]).

:- end_tests(critical_basics).

:- begin_tests(critical_concurrency).

%   Eight threads each increment a shared counter 1000 times inside the
%   section, by a read, a pause and a write: without mutual exclusion
%   updates are lost.  A second counter checks that nobody is ever inside
%   together with somebody else.
test(mutual_exclusion, [true(Final-Overlaps == 8000-0)]) :-
    critical_section(counter, []),
    retractall(counter(_)), assertz(counter(0)),
    retractall(inside(_)), assertz(inside(0)),
    flag(overlaps, _, 0),
    numlist(1, 8, Ids),
    maplist([_, T]>>thread_create(increment_loop(1000), T), Ids, Threads),
    maplist([T]>>thread_join(T, true), Threads),
    counter(Final),
    flag(overlaps, Overlaps, Overlaps).

increment_loop(0) :- !.
increment_loop(N) :-
    with_critical_section(counter, unsafe_increment),
    N1 is N - 1,
    increment_loop(N1).

unsafe_increment :-
    retract(inside(I0)), I is I0 + 1, assertz(inside(I)),
    (   I > 1 -> flag(overlaps, O, O + 1) ; true ),
    counter(C0),
    thread_yield_work,
    C is C0 + 1,
    retract(counter(C0)),
    assertz(counter(C)),
    retract(inside(J0)), J is J0 - 1, assertz(inside(J)).

thread_yield_work :-
    numlist(1, 20, L),
    sum_list(L, _).

test(fifo_service) :-
    forall(between(1, 20, _),
           ( fifo_round(Order),
             assertion(Order == [w1, w2, w3, w4]) )).

fifo_round(Order) :-
    critical_section(fifo, []),
    retractall(order(_)),
    enter(fifo),
    foldl(queue_waiter, [w1, w2, w3, w4], [], Threads),
    leave(fifo),
    maplist([T]>>thread_join(T, true), Threads),
    findall(W, order(W), Order).

%   Starts a waiter and waits until its request is queued, so that the
%   requests arrive in a known order.
queue_waiter(Name, Threads0, [T|Threads0]) :-
    thread_create(with_critical_section(fifo, assertz(order(Name))), T),
    eventually(waiting_on(fifo, T), 10).

test(deadlock_detected) :-
    forall(between(1, 20, _), deadlock_round).

deadlock_round :-
    critical_section(dl_a, []),
    critical_section(dl_b, []),
    thread_self(Me),
    enter(dl_a),
    thread_create(deadlock_partner(Me), Partner),
    eventually(holds(dl_b, Partner), 10),
    catch(enter(dl_b), E, true),
    leave(dl_a),
    thread_join(Partner, PartnerStatus),
    (   nonvar(E)
    ->  Raiser = me, Error = E
    ;   PartnerStatus = exception(Error),
        Raiser = partner,
        leave(dl_b)
    ),
    assertion(Error = proloop_deadlock([_, _])),
    assertion(Raiser == me ; Raiser == partner),
    assertion(holds(dl_a, none)),
    assertion(holds(dl_b, none)).

%   Holds dl_b, then asks for dl_a once its partner waits for dl_b: one of
%   the two requests closes the cycle.
deadlock_partner(Partner) :-
    enter(dl_b),
    eventually(( waiting_on(dl_b, Partner) ; \+ holds(dl_a, Partner) ), 10),
    catch(( enter(dl_a), leave(dl_a) ), E, true),
    leave(dl_b),
    (   nonvar(E) -> throw(E) ; true ).

test(deadlock_cycle_names_both) :-
    critical_section(cy_a, []),
    critical_section(cy_b, []),
    thread_self(Me),
    enter(cy_a),
    thread_create(( enter(cy_b),
                    thread_send_message(Me, has_b),
                    catch(enter(cy_a), _, true),
                    leave(cy_a), leave(cy_b) ), Partner),
    thread_get_message(has_b),
    eventually(waiting_on(cy_a, Partner), 10),
    catch(enter(cy_b), proloop_deadlock(Cycle), true),
    leave(cy_a),
    thread_join(Partner, true),
    assertion(Cycle == [waits(Me, cy_b, Partner), waits(Partner, cy_a, Me)]).

test(ordered_acquisition_never_deadlocks) :-
    forall(between(1, 5, _), ordered_round).

ordered_round :-
    critical_section(ord_a, []),
    critical_section(ord_b, []),
    thread_create(forall(between(1, 300, _), with_critical_section([ord_a, ord_b], true)), T1),
    thread_create(forall(between(1, 300, _), with_critical_section([ord_b, ord_a], true)), T2),
    thread_join(T1, S1),
    thread_join(T2, S2),
    assertion(S1-S2 == true-true).

test(timeout_raises, [throws(time_limit_exceeded)]) :-
    critical_section(slow, []),
    while_held_elsewhere(slow, enter(slow, 0.05)).

test(timeout_withdraws_request, [true(Waiting == [])]) :-
    critical_section(slow, []),
    while_held_elsewhere(slow,
                         ( catch(enter(slow, 0.02), time_limit_exceeded, true),
                           critical_queue(slow, _, Waiting) )).

test(with_timeout_releases_acquired) :-
    critical_section(tw_a, []),
    critical_section(tw_b, []),
    while_held_elsewhere(tw_b,
                         ( catch(with_critical_section([tw_a, tw_b], true, [timeout(0.02)]), E, true),
                           critical_queue(tw_a, HolderA, _) )),
    assertion(E == time_limit_exceeded),
    assertion(HolderA == none).

test(default_timeout_flag, [throws(time_limit_exceeded)]) :-
    critical_section(slow, []),
    setup_call_cleanup(set_prolog_flag(proloop_timeout, 0.02),
                       while_held_elsewhere(slow, enter(slow)),
                       set_prolog_flag(proloop_timeout, infinite)).

test(cancel_waiter_withdraws_request) :-
    forall(between(1, 20, _), cancel_waiter_round).

cancel_waiter_round :-
    critical_section(cancel, []),
    enter(cancel),
    thread_create(catch(enter(cancel), cancelled, true), T),
    eventually(waiting_on(cancel, T), 10),
    thread_signal(T, throw(cancelled)),
    thread_join(T, Status),
    critical_queue(cancel, _, Waiting),
    leave(cancel),
    assertion(Status == true),
    assertion(Waiting == []),
    assertion(holds(cancel, none)).

test(cancel_holder_releases) :-
    forall(between(1, 20, _), cancel_holder_round).

cancel_holder_round :-
    critical_section(cancel, []),
    thread_self(Me),
    thread_create(catch(with_critical_section(cancel,
                                              ( thread_send_message(Me, inside),
                                                thread_get_message(never) )),
                        cancelled, true),
                  T),
    thread_get_message(inside),
    thread_signal(T, throw(cancelled)),
    thread_join(T, Status),
    assertion(Status == true),
    assertion(holds(cancel, none)).

test(cancel_racing_grant_is_not_lost) :-
    forall(between(1, 50, _), racing_grant_round).

racing_grant_round :-
    critical_section(race, []),
    enter(race),
    thread_create(catch(with_critical_section(race, true), cancelled, true), T),
    eventually(waiting_on(race, T), 10),
    leave(race),
    catch(thread_signal(T, throw(cancelled)), _, true),
    thread_join(T, _),
    assertion(holds(race, none)),
    critical_queue(race, _, Waiting),
    assertion(Waiting == []).

%   while_held_elsewhere(+Section, :Goal): runs Goal while another thread
%   holds Section, and lets that thread go however Goal ends.
:- meta_predicate while_held_elsewhere(+, 0).
while_held_elsewhere(Section, Goal) :-
    setup_call_cleanup(hold_in_thread(Section, Holder),
                       Goal,
                       release_holder(Holder)).

hold_in_thread(Section, Holder) :-
    thread_self(Me),
    thread_create(( enter(Section),
                    thread_send_message(Me, held(Section)),
                    thread_get_message(release),
                    leave(Section) ),
                  Holder),
    thread_get_message(held(Section)).

release_holder(Holder) :-
    thread_send_message(Holder, release),
    thread_join(Holder, _).

:- end_tests(critical_concurrency).
