:- module(bad_method_head, []).
:- use_module(library(proloop)).

class(bmh_robot, object, []).
method([reset, [write_robot("RS")]]).
method([reset], [true]).
method([]).
method([reset|_]) :- true.
method(4.2, [true]).
method(_, [true]).
method(reset, [true]).
