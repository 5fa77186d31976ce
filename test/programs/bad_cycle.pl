:- module(bad_cycle, []).
:- use_module(library(proloop)).

class(bc_loop, bc_loop, []).
