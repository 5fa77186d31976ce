/*  Waiting, in tests, for critical sections to reach a state.
*/
:- module(section_waits,
          [ wait_until_held/1,          % +Section
            wait_until_waiters/2        % +Section, +Count
          ]).
:- use_module(library(proloop/critical)).
:- use_module(eventually).

%!  wait_until_held(+Section) is det.
%
%   Waits up to ten seconds for a thread to hold Section; raises the
%   timeout error of eventually/2 otherwise.

wait_until_held(Section) :-
    eventually(held(Section), 10).

held(Section) :-
    critical_queue(Section, Holder, _),
    Holder \== none.

%!  wait_until_waiters(+Section, +Count) is det.
%
%   Waits up to ten seconds for Count requests to queue up for Section;
%   raises the timeout error of eventually/2 otherwise.

wait_until_waiters(Section, Count) :-
    eventually(waiters(Section, Count), 10).

waiters(Section, Count) :-
    critical_queue(Section, _, Waiting),
    length(Waiting, Count).
