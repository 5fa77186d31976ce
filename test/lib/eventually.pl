/*  Waiting, in tests, for a state that other threads bring about.
*/
:- module(eventually,
          [ eventually/2                % :Condition, +Timeout
          ]).
:- use_module(library(error)).

/** <module> Waiting for a condition in tests

Threads, mailboxes and the simulated cell reach their states some time
after the call that starts them; a test synchronises on the state
itself, never on the passing of time.  The timeout only turns a state
that never comes into an error; it is not a measurement.
*/

:- meta_predicate eventually(0, +).

%!  eventually(:Condition, +Timeout) is det.
%
%   Calls Condition until it succeeds, keeping the bindings of its first
%   solution, and waits between the calls: 1 ms at first, twice as long
%   after every failure up to 50 ms, so a condition that holds soon is
%   seen soon and one that is expensive to check (a garbage collection,
%   say) is not checked a thousand times a second.  Raises
%   error(timeout_error(Condition, Timeout), _) when Condition has not
%   held within Timeout seconds, so the test reports which condition it
%   waited for instead of failing without a word.
%
%   @error domain_error(positive_number, Timeout) when Timeout is not a
%          number greater than zero.

eventually(Condition, Timeout) :-
    must_be(number, Timeout),
    (   Timeout > 0
    ->  true
    ;   domain_error(positive_number, Timeout)
    ),
    get_time(Now),
    Deadline is Now + Timeout,
    poll(Condition, Timeout, Deadline, 0.001).

poll(Condition, _, _, _) :-
    call(Condition),
    !.
poll(Condition, Timeout, Deadline, Delay) :-
    get_time(Now),
    (   Now < Deadline
    ->  Wait is min(Delay, Deadline - Now),
        sleep(Wait),
        Delay1 is min(0.05, 2 * Delay),
        poll(Condition, Timeout, Deadline, Delay1)
    ;   throw(error(timeout_error(Condition, Timeout), _))
    ).

:- multifile prolog:error_message//1.

prolog:error_message(timeout_error(Condition, Timeout)) -->
    [ '~p did not hold within ~w seconds'-[Condition, Timeout] ].
