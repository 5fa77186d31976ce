:- module(proloop_schedule_heads,
          [ load_heads/4                % +Graph, +P, -Heads, -Afters
          ]).
:- use_module(library(apply)).
:- use_module(library(lists)).

/** <module> Heads and tails strengthened by the processors' load

The head of a task, the longest path before it, bounds its start only
as if every processor were free for its predecessors; on P processors
all its ancestors must have run before it starts.  For a task J and
its ancestors I, each with a head H(I) and a gap G(I) (the longest
chain strictly between I and J, which must run after I and before J),
every subset S of the ancestors gives

    start(J) >= min H(S) + M(S) + min G(S)

where M(S) is a lower bound on the time P processors need for the
tasks of S: the larger of ⌈work/P⌉, the longest task and, when S has
more than P tasks, the sum of its P-th and (P+1)-th longest, since two
of its P+1 longest tasks share a processor.  The subsets tried are the
ancestors with a head of at least H and those with a gap of at least
G, for every H and G.  The same seen from the end bounds the time that
must follow a task.  On dense layered graphs, where a task waits for a
whole layer wider than P, these bounds lift the critical path by a
fifth and more; the bounds of library(proloop/schedule/bounds) and
deadline propagation start from them.
*/

%!  load_heads(+Graph, +P, -Heads, -Afters) is det.
%
%   Heads and Afters are terms with, for every task of the graph(...)
%   term Graph, a lower bound on its start and on the time from its end
%   to the end of every schedule on P processors, each at least the
%   longest chain before (after) the task.

load_heads(Graph, P, Heads, Afters) :-
    Graph = graph(N, _, Times, Preds, Succs, _, _, _),
    findall(I, between(1, N, I), Forward),
    reverse(Forward, Backward),
    directed_heads(Forward, N, P, Times, Preds, Heads),
    directed_heads(Backward, N, P, Times, Succs, Afters).

%   directed_heads(+Order, +N, +P, +Times, +Before, -Heads) computes the
%   heads along Order, a topological order of the arcs Before (the tasks
%   that must come first).

directed_heads(Order, N, P, Times, Before, Heads) :-
    functor(Heads, heads, N),
    functor(Ancestors, ancestors, N),
    Env = e(P, Times, Before, Heads, Ancestors),
    foldl(task_head(Env), Order, [], _).

task_head(Env, J, Done, [J|Done]) :-
    Env = e(P, Times, Before, Heads, Ancestors),
    arg(J, Before, Ps),
    foldl(ancestor_bits(Ancestors), Ps, 0, Mask),
    nb_setarg(J, Ancestors, Mask),
    foldl(chain_end(Heads, Times), Ps, 0, Chain),
    (   Mask =:= 0
    ->  Head = Chain
    ;   ancestor_items(Done, J, Mask, Env, Items),
        items_bound(Items, P, Chain, Head)
    ),
    nb_setarg(J, Heads, Head).

ancestor_bits(Ancestors, I, M0, M) :-
    arg(I, Ancestors, A),
    M is M0 \/ A \/ (1 << I).

chain_end(Heads, Times, I, B0, B) :-
    arg(I, Heads, H),
    arg(I, Times, D),
    B is max(B0, H + D).

%   ancestor_items(+Done, +J, +Mask, +Env, -Items): Items holds i(H, G, D)
%   for every ancestor of J with time, in the order of Done, the tasks
%   already processed, latest first.  The gap of an ancestor is the
%   largest over the tasks it must come before, among J and the other
%   ancestors, of their own gap plus time; those come before it in Done,
%   so each ancestor, once reached, hands its gap plus time on to the
%   tasks before it.  Gaps holds the gaps handed on so far, an unbound
%   argument for none.  Only the arcs among the ancestors are walked.

ancestor_items(Done, J, Mask, Env, Items) :-
    Env = e(_, Times, Before, Heads, _),
    functor(Times, _, N),
    functor(Gaps, gaps, N),
    arg(J, Before, Ps),
    hand_on(Ps, 0, Gaps),
    ancestor_items_(Done, Mask, Times, Before, Heads, Gaps, Items).

ancestor_items_([], _, _, _, _, _, []).
ancestor_items_([I|Done], Mask, Times, Before, Heads, Gaps, Items) :-
    (   Mask /\ (1 << I) =:= 0
    ->  Items = Items1
    ;   arg(I, Gaps, G),
        arg(I, Times, D),
        arg(I, Before, Ps),
        Through is G + D,
        hand_on(Ps, Through, Gaps),
        (   D > 0
        ->  arg(I, Heads, H),
            Items = [i(H, G, D)|Items1]
        ;   Items = Items1
        )
    ),
    ancestor_items_(Done, Mask, Times, Before, Heads, Gaps, Items1).

hand_on([], _, _).
hand_on([I|Is], Gap, Gaps) :-
    arg(I, Gaps, G0),
    (   ( var(G0) ; Gap > G0 )
    ->  nb_setarg(I, Gaps, Gap)
    ;   true
    ),
    hand_on(Is, Gap, Gaps).

%   items_bound(+Items, +P, +Bound0, -Bound): the subsets by least head
%   and by least gap.

items_bound(Items, P, Bound0, Bound) :-
    sort(1, @>=, Items, ByHead),
    subsets_bound(ByHead, P, Bound0, Bound1),
    sort(2, @>=, Items, ByGap),
    subsets_bound(ByGap, P, Bound1, Bound).

%   subsets_bound(+Items, +P, +Bound0, -Bound) bounds every prefix of
%   Items.  Along the prefix, Top holds the P+1 longest times so far,
%   shortest first, and Longest the longest.

subsets_bound([], _, Bound, Bound).
subsets_bound([i(H, G, D)|Items], P, Bound0, Bound) :-
    Bound1 is max(Bound0, H + D + G),
    prefix_bounds(Items, P, p(1, D, [D], D, H, G), Bound1, Bound).

prefix_bounds([], _, _, Bound, Bound).
prefix_bounds([i(H, G, D)|Items], P, p(Count0, Work0, Top0, Longest0, MinH0, MinG0),
              Bound0, Bound) :-
    Count is Count0 + 1,
    Work is Work0 + D,
    keep_longest(Top0, D, Count, P, Top),
    Longest is max(Longest0, D),
    MinH is min(MinH0, H),
    MinG is min(MinG0, G),
    M0 is max((Work + P - 1) // P, Longest),
    (   Count > P
    ->  Top = [A, B|_],
        M is max(M0, A + B)
    ;   M = M0
    ),
    Bound1 is max(Bound0, MinH + M + MinG),
    prefix_bounds(Items, P, p(Count, Work, Top, Longest, MinH, MinG), Bound1, Bound).

%   Once Top is full, a time no longer than its shortest leaves it as it
%   is.

keep_longest(Top0, D, Count, P, Top) :-
    (   Count =< P + 1
    ->  insert_ascending(Top0, D, Top)
    ;   Top0 = [Shortest|Rest],
        (   D =< Shortest
        ->  Top = Top0
        ;   insert_ascending(Rest, D, Top)
        )
    ).

insert_ascending([], D, [D]).
insert_ascending([X|Xs], D, Ys) :-
    (   D =< X
    ->  Ys = [D, X|Xs]
    ;   Ys = [X|Ys1],
        insert_ascending(Xs, D, Ys1)
    ).
