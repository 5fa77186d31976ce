/*  Test program: methods whose clauses a dispatch clause copies, or
    calls, and a method that gets a further clause after it was sent.
*/
:- module(method_clauses, [sent_while_loading/2]).
:- use_module(library(proloop)).

:- dynamic sent_while_loading_/2.

sent_while_loading(Message, Outcome) :-
    sent_while_loading_(Message, Outcome).

send_while_loading(Message) :-
    (   mc_probe :: Message
    ->  assertz(sent_while_loading_(Message, true))
    ;   assertz(sent_while_loading_(Message, false))
    ).

class(mc_thing, object, [label = thing]).

method(match(X, X)).
method(first(X)) :-
    member(X, [1, 2, 3]),
    !.
method(each(X)) :-
    member(X, [a, b, c]).
method(who(Who)) :-
    Who = self.
method(labelled(Label)) :-
    get_val(label, Label).
method(spelled(Word, Letters)) :-
    member(Word-Letters,
           [ one-[o, n, e], two-[t, w, o], three-[t, h, r, e, e], four-[f, o, u, r],
             five-[f, i, v, e], six-[s, i, x], seven-[s, e, v, e, n],
             eight-[e, i, g, h, t], nine-[n, i, n, e], ten-[t, e, n],
             eleven-[e, l, e, v, e, n], twelve-[t, w, e, l, v, e] ]),
    !.

:- mc_thing :: create(mc_probe, none).

method(grows(1)).

% The first send makes the dispatch clause of mc_probe for grows/1 while
% the method has one clause; the clause after it must reach the sends
% that follow it, while the file loads and after.
:- send_while_loading(grows(1)).

method(grows(2)).

:- send_while_loading(grows(2)).
