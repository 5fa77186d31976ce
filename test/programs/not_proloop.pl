/*  Test program: a module that does not load library(proloop).  Its
    class/3 and method facts are ordinary data.
*/
:- module(not_proloop, [class/3, method/2, method/1]).

class(plain_data, object, [a]).
method(plain, [true]).
method(head_only) :-
    true.
