/*  Waiting, in tests, for critical sections to reach a state.
*/
:- module(section_waits,
          [ wait_until_held/1,          % +Section
            wait_until_waiters/2        % +Section, +Count
          ]).
:- use_module(library(proloop/critical)).

%!  wait_until_held(+Section) is semidet.
%
%   Waits up to two seconds for a thread to hold Section.

wait_until_held(Section) :-
    between(1, 2000, _),
    (   critical_queue(Section, Holder, _), Holder \== none
    ->  !
    ;   sleep(0.001),
        fail
    ).

%!  wait_until_waiters(+Section, +Count) is semidet.
%
%   Waits up to two seconds for Count requests to queue up for Section.

wait_until_waiters(Section, Count) :-
    between(1, 2000, _),
    (   critical_queue(Section, _, Waiting), length(Waiting, Count)
    ->  !
    ;   sleep(0.001),
        fail
    ).
