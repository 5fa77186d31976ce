/*  Test program: objects whose methods meet through message queues, so
    that tests can tell which methods really run at the same time.
*/
:- module(concurrent_robots, [journal/1, clear_journal/0]).
:- use_module(library(proloop)).

:- dynamic journal_/1.

journal(Entries) :-
    findall(Entry, journal_(Entry), Entries).

clear_journal :-
    retractall(journal_(_)).

note(Entry) :-
    assertz(journal_(Entry)).

class(worker, object, [count = 0, log = []]).

% Signals Other, then waits (at most Seconds) for its own signal: two of
% these complete only if they run at the same time.
method(meet(Mine, Other, Seconds)) :-
    thread_send_message(Other, go),
    thread_get_message(Mine, go, [timeout(Seconds)]).
method(echo(X, X)).
method(count(N)) :-
    get_val(count, N).
method(increment) :-
    exclusive(( get_val(count, N),
                N1 is N + 1,
                set_val(count, N1) )).
method(append_log(Entry)) :-
    exclusive(( get_val(log, L),
                set_val(log, [Entry|L]) )).
method(refuse) :-
    fail.
% Counts its runs, then fails.
method(refuse_counted) :-
    exclusive(( get_val(count, N),
                N1 is N + 1,
                set_val(count, N1) )),
    fail.
method(explode) :-
    throw(exploded).
% Blocks until cancelled, noting that its cleanup ran.
method(block(Tag, Ready)) :-
    setup_call_cleanup(true,
                       ( thread_send_message(Ready, blocking(Tag)),
                         thread_get_message(Ready, never_sent(Tag)) ),
                       note(cleaned(Tag))).
% Waits until block(Tag, Ready) runs, then fails or raises: its sibling
% must then be cancelled while it is running.
method(after_block_refuse(Ready, Tag)) :-
    thread_get_message(Ready, blocking(Tag)),
    fail.
method(after_block_explode(Ready, Tag)) :-
    thread_get_message(Ready, blocking(Tag)),
    throw(exploded).
% Posts to itself and returns: the activation syncs before returning.
method(posts_to_self(A, B)) :-
    self :<<: echo(first, A),
    self :<<: [increment, echo(second, B)].
method(nested_par(X)) :-
    self :& [echo(a, A), echo(b, B)],
    X = A-B.
method(square(X, Y)) :-
    Y is X * X.
method(busy_sum(N, S)) :-
    numlist(1, N, L),
    sum_list(L, S).
method(signal(Queue, Term)) :-
    thread_send_message(Queue, Term).
% As meet/3, then reports to Done whether the meeting happened.
method(meet_and_report(Mine, Other, Seconds, Done)) :-
    (   self :: meet(Mine, Other, Seconds)
    ->  thread_send_message(Done, met(Mine))
    ;   thread_send_message(Done, missed(Mine))
    ).
% Waits for go on Queue, then appends Entry to the log.
method(wait_then_log(Queue, Entry)) :-
    thread_get_message(Queue, go),
    self :: append_log(Entry).
% Posts through a helper predicate: the body shows no :<<: send.
method(post_via_helper(Receiver)) :-
    helper_post(Receiver).
% Posts to Receiver from a nested activation and syncs there.
method(post_log(Receiver, Entry)) :-
    Receiver :<<: append_log(Entry).

helper_post(Receiver) :-
    Receiver :<<: refuse.

:- worker :: create(cw_1, none).
:- worker :: create(cw_2, none).
