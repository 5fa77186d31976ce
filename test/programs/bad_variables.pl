:- module(bad_variables, []).
:- use_module(library(proloop)).

class(bv_not_list, object, pos_nr1).
class(bv_malformed, object, [pos_nr1 = 1, 42]).
class(bv_twice, object, [a = 1, b, a = 2]).
class(bv_name, object, ["string" = 1]).
class("bv_string", object, []).
class(bv_unbound, object, [V, V]).
