:- module(bad_duplicate, []).
:- use_module(library(proloop)).

class(bd_twice, object, []).
method(first).

class(bd_twice, object, [x]).
method(second).
