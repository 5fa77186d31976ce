:- module(bad_method_first, []).
:- use_module(library(proloop)).

method(orphan, [true]).

class(bmf_ok, object, []).
method(fine).
