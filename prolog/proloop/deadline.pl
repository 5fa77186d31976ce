:- module(proloop_deadline,
          [ default_timeout/1,          % -Timeout
            must_be_timeout/1,          % @Timeout
            deadline/2,                 % +Timeout, -Deadline
            remaining/2,                % +Deadline, -Timeout
            deadline_wait_options/2     % +Deadline, -Options
          ]).
:- use_module(library(error)).

/** <module> Timeouts and deadlines of PROLoop's blocking calls

Every blocking call of PROLoop (sync, entering a critical section, PAR_I)
has a form with a timeout in seconds, or `infinite`, and raises
`time_limit_exceeded` when it runs out.  The forms without a timeout use
the flag `proloop_timeout`, `infinite` unless set:

    ?- set_prolog_flag(proloop_timeout, 30).

A timeout becomes a deadline, an absolute time, when the call starts, so
that a call that waits several times waits no longer in total.
*/

:- create_prolog_flag(proloop_timeout, infinite, [type(term), keep(true)]).

%!  default_timeout(-Timeout) is det.
%
%   Timeout is the value of the flag `proloop_timeout`.
%
%   @error domain_error(timeout, T) if the flag holds a negative number,
%   type_error(timeout, T) if it holds something else than `infinite`
%   or a number

default_timeout(Timeout) :-
    current_prolog_flag(proloop_timeout, Timeout),
    must_be_timeout(Timeout).

%!  must_be_timeout(@Timeout) is det.
%
%   Checks that Timeout is `infinite` or a non-negative number.
%
%   @error instantiation_error if Timeout is unbound
%   @error domain_error(timeout, Timeout) for a negative number or NaN
%   @error type_error(timeout, Timeout) for anything else

must_be_timeout(Timeout) :-
    (   Timeout == infinite
    ->  true
    ;   var(Timeout)
    ->  instantiation_error(Timeout)
    ;   \+ number(Timeout)
    ->  type_error(timeout, Timeout)
    ;   Timeout >= 0
    ->  true
    ;   domain_error(timeout, Timeout)
    ).

%!  deadline(+Timeout, -Deadline) is det.
%
%   Deadline is the time (as get_time/1) Timeout seconds from now, or
%   `infinite`.

deadline(Timeout, Deadline) :-
    must_be_timeout(Timeout),
    (   Timeout == infinite
    ->  Deadline = infinite
    ;   get_time(Now),
        Deadline is Now + Timeout
    ).

%!  remaining(+Deadline, -Timeout) is det.
%
%   Timeout is the number of seconds left until Deadline (0 once it has
%   passed), or `infinite`.

remaining(infinite, infinite) :- !.
remaining(Deadline, Timeout) :-
    get_time(Now),
    Timeout is max(0, Deadline - Now).

%!  deadline_wait_options(+Deadline, -Options) is det.
%
%   Options are the options of thread_get_message/3 that wait until
%   Deadline.

deadline_wait_options(infinite, []) :- !.
deadline_wait_options(Deadline, [deadline(Deadline)]).
