:- module(bad_method, []).
:- use_module(library(proloop)).

class(bm_class, object, []).
method(subgoals_not_list, true).
method(42, [true]).
method(Head) :- call(Head).
