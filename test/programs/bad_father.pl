:- module(bad_father, []).
:- use_module(library(proloop)).

class(bf_arm, bf_no_such_robot, [x = 1]).
method(ignored).

class(bf_ok, object, []).
