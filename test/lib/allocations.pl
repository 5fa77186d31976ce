:- module(allocations, [consecutive/2]).
:- use_module(library(lists)).
:- use_module(library(apply)).

/** <module> Checks of allocation facts for tests
*/

%!  consecutive(+Names, +Allocation) is semidet.
%
%   The at/2 facts of Names follow one another in Allocation, in the
%   order of Names, all on one processor: a chain written back apart.

consecutive(Names, Allocation) :-
    findall(at(N, _), member(N, Names), Facts),
    append(_, Rest, Allocation),
    append(Facts, _, Rest),
    !,
    Facts = [at(_, P)|_],
    forall(member(at(_, Q), Facts), Q == P).
