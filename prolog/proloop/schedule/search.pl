:- module(proloop_schedule_search,
          [ search/6                    % +Algorithm, +Context, +RootBound, +Deadline, !Incumbent, -Lower
          ]).
:- use_module(library(apply)).
:- use_module(library(heaps)).
:- use_module(model).
:- use_module(bounds).

/** <module> The best-first and exact searches

The two searches of library(proloop/schedule) over the partial schedules
of library(proloop/schedule/model), pruned by the node bound of
library(proloop/schedule/bounds): `best_first` expands the open states
by least f = max(g, h), deepest first among equals; `exact` is
depth-first branch and bound (DF/IHS).  Both share the pruning and the
trie of visited states, held in the term

    search(Context, RootBound, Deadline, Incumbent, Seen, Count)

whose Incumbent and Count change in place.  Stopping is an exception,
search_stop(optimal) when the incumbent meets the root bound and
search_stop(time_limit(Lower)) when the deadline passes, caught by
search/6: it unwinds the deepest recursion at once.
*/

%!  search(+Algorithm, +Context, +RootBound, +Deadline, !Incumbent, -Lower) is det.
%
%   Runs the search Algorithm, `best_first` or `exact`, from the empty
%   partial schedule until it has proven Incumbent optimal or the time
%   Deadline (`inf` for none) has passed.  It improves Incumbent =
%   incumbent(Length, Starts) in place (nb_setarg/3) and yields the
%   lower bound proven when it stops.

search(Algorithm, Context, Bound, Deadline, Incumbent, Lower) :-
    trie_new(Seen),
    Search = search(Context, Bound, Deadline, Incumbent, Seen, 0),
    initial_state(Context, S0),
    catch(search_algorithm(Algorithm, Search, S0, Lower0),
          search_stop(Reason),
          stop_lower(Reason, Bound, Lower0)),
    trie_destroy(Seen),
    Incumbent = incumbent(Length, _),
    Lower is min(Length, Lower0).

stop_lower(optimal, Bound, Bound).
stop_lower(time_limit(Lower), _, Lower).

search_algorithm(exact, Search, S0, Lower) :-
    depth_first(Search, S0),
    arg(4, Search, incumbent(Lower, _)).
search_algorithm(best_first, Search, S0, Lower) :-
    Search = search(Context, _, _, _, _, _),
    state_bound(Context, S0, inf, F0),
    Search = search(_, Root, _, _, _, _),
    F1 is max(F0, Root),
    singleton_heap(Heap, k(F1, 0, 0, 0), 0-S0),
    best_first(Heap, Search, 1, Lower).

%   Every visited state passes through visit/3: it counts the states,
%   checks the time limit now and then, and drops states seen before.
%   A state is identified by T, the started set, the running tasks and
%   LastRank; Finished, Ready and the idle count follow from those.

visit(Search, S, LowerIfStopped) :-
    arg(6, Search, Count0),
    Count is Count0 + 1,
    nb_setarg(6, Search, Count),
    (   Count /\ 255 =:= 0
    ->  arg(3, Search, Deadline),
        get_time(Now),
        (   Now > Deadline
        ->  throw(search_stop(time_limit(LowerIfStopped)))
        ;   true
        )
    ;   true
    ),
    S = s(T, Started, _, Running, _, LastRank, _, _, _, _),
    arg(5, Search, Seen),
    trie_insert(Seen, k(T, Started, Running, LastRank)).

improve(Search, S) :-
    complete_length(S, Length),
    arg(4, Search, Incumbent),
    Incumbent = incumbent(Best, _),
    (   Length < Best
    ->  arg(8, S, Starts),
        nb_setarg(1, Incumbent, Length),
        nb_setarg(2, Incumbent, Starts),
        arg(2, Search, Bound),
        (   Length =< Bound
        ->  throw(search_stop(optimal))
        ;   true
        )
    ;   true
    ).

depth_first(Search, S0) :-
    (   arg(9, S0, 0)
    ->  improve(Search, S0)
    ;   arg(1, Search, Context),
        arg(2, Search, Root),
        (   successor(Context, S0, S),
            arg(4, Search, incumbent(Best, _)),
            state_bound(Context, S, Best, Bound),
            Bound < Best,
            visit(Search, S, Root),
            depth_first(Search, S),
            fail
        ;   true
        )
    ).

%   Keys are k(F, Left, Discrepancy, Order): least f first, then the
%   state with fewest tasks left, then the one that strays least from the
%   priority order (the n-th successor of a state adds n-1), then the
%   order of generation.  The least f on the heap is a lower bound of the
%   whole remaining search.

best_first(Heap0, Search, Order0, Lower) :-
    arg(4, Search, incumbent(Best, _)),
    (   get_from_heap(Heap0, k(F, _, _, _), Disc-S0, Heap1),
        F < Best
    ->  arg(1, Search, Context),
        findall(S-Bound,
                ( successor(Context, S0, S),
                  state_bound(Context, S, Best, Bound0),
                  Bound is max(F, Bound0),
                  Bound < Best ),
                Successors),
        foldl(expand(Search, F), Successors, Heap1-Order0-Disc, Heap-Order-_),
        best_first(Heap, Search, Order, Lower)
    ;   Lower = Best
    ).

expand(Search, F, S-Bound, Heap0-Order0-Disc, Heap-Order-Disc1) :-
    Disc1 is Disc + 1,
    arg(4, Search, incumbent(Best, _)),
    (   Bound >= Best
    ->  Heap = Heap0, Order = Order0
    ;   arg(9, S, 0)
    ->  improve(Search, S),
        Heap = Heap0, Order = Order0
    ;   visit(Search, S, F)
    ->  arg(9, S, Left),
        add_to_heap(Heap0, k(Bound, Left, Disc, Order0), Disc-S, Heap),
        Order is Order0 + 1
    ;   Heap = Heap0, Order = Order0
    ).
