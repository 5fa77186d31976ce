/*  Test program: loaded twice to check that reloading redeclares.
*/
:- module(reloadable, []).
:- use_module(library(proloop)).

class(rl_thing, object, [size = 1]).
method(size(S)) :-
    get_val(size, S).

:- rl_thing :: create(rl_thing_1, none).
