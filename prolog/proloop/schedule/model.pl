:- module(proloop_schedule_model,
          [ search_context/4,           % +Graph, +P, +Priority, -Context
            chain_context/4,            % +Graph, +P, +Priority, -Context
            with_priority/3,            % +Context0, +Priority, -Context
            with_order/3,               % +Context0, +Order, -Context
            initial_state/2,            % +Context, -State
            successor/3,                % +Context, +State, -Next
            complete_length/2           % +State, -Length
          ]).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(ordsets)).
:- use_module(library(pairs)).
:- use_module(heads).

/** <module> The scheduler's model: search contexts and partial schedules

The terms every algorithm of library(proloop/schedule) works on.  A
search context holds the problem as arrays over task numbers, compiled
once; a partial schedule is a state of the search, and following its
first successor is list scheduling.  The terms are read by position in
the modules of the scheduler, for speed, so their layout is documented
here once:

    ctx(P, N, Times, Succs, PredMasks, After, Ranks, Tails, AfterOrder,
        Heads, Graph)

P processors, N tasks, and arrays over task numbers: Times, Succs, the
bit set of predecessors PredMasks, Heads and After (lower bounds on the
start of the task and on the time from its end to the end of the
schedule: the chains before and after it, strengthened by the load of
library(proloop/schedule/heads) in the contexts of search_context/4),
Ranks (see with_priority/3) and Tails
(After plus the task's own time); AfterOrder is the list of
q(After, Task, Time, Bit) by decreasing After that the tail-load bound
scans, and Graph the graph(...) term of problem_graph/2, whose plain
heads and tails the priorities rank by.
*/

%!  search_context(+Graph, +P, +Priority, -Context) is det.
%
%   Context is the search context of the graph(...) term of
%   problem_graph/2 on P processors, its tasks ranked by Priority (see
%   with_priority/3), with the heads and chains after the tasks
%   strengthened by the load (load_heads/4).

search_context(Graph, P, Priority, Context) :-
    load_heads(Graph, P, Heads, After),
    context(Graph, P, Priority, Heads, After, Context).

%!  chain_context(+Graph, +P, +Priority, -Context) is det.
%
%   Context is the search context of search_context/4 with the plain
%   heads and chains after the tasks of Graph, the longest paths.  Its
%   bounds are weaker, but it costs a fraction of the load-aware one,
%   and a list schedule, which reads neither, is the same in both.

chain_context(Graph, P, Priority, Context) :-
    Graph = graph(N, _, Times, _, _, Heads, Tails, _),
    functor(After, after, N),
    forall(between(1, N, I),
           ( arg(I, Tails, T), arg(I, Times, D),
             Q is T - D,
             nb_setarg(I, After, Q) )),
    context(Graph, P, Priority, Heads, After, Context).

context(Graph, P, Priority, Heads, After, Context) :-
    Graph = graph(N, _Names, Times, Preds, Succs, _, _, _),
    functor(PredMasks, masks, N),
    functor(Tails, tails, N),
    forall(between(1, N, I),
           ( arg(I, Preds, Ps),
             foldl(add_bit, Ps, 0, Mask),
             nb_setarg(I, PredMasks, Mask),
             arg(I, After, Q), arg(I, Times, D),
             T is Q + D,
             nb_setarg(I, Tails, T) )),
    findall(Q-I, (between(1, N, I), arg(I, After, Q)), AfterPairs),
    sort(1, @>=, AfterPairs, AfterOrder0),
    findall(q(Q, I, D, Bit),
            ( member(Q-I, AfterOrder0), arg(I, Times, D), Bit is 1 << I ),
            AfterOrder),
    Context0 = ctx(P, N, Times, Succs, PredMasks, After, _, Tails,
                   AfterOrder, Heads, Graph),
    with_priority(Context0, Priority, Context).

add_bit(I, M0, M) :-
    M is M0 \/ (1 << I).

%!  with_priority(+Context0, +Priority, -Context) is det.
%
%   Context is Context0 with the tasks ranked by Priority, `cp_misf` or
%   `hlfet` (see library(proloop/schedule)).  Ranks number the tasks in
%   priority order; a search tries the tasks of lower rank first and a
%   list schedule always picks the lowest rank.

with_priority(Context0, Priority, Context) :-
    Context0 = ctx(_, N, _, Succs, _, _, _, _, _, _, Graph),
    arg(7, Graph, Tails),
    findall(Key-I,
            ( between(1, N, I),
              priority_key(Priority, Tails, Succs, I, Key) ),
            Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Order),
    with_order(Context0, Order, Context).

%!  with_order(+Context0, +Order, -Context) is det.
%
%   Context is Context0 with the tasks ranked in the order of the list
%   Order of all task numbers, the first of rank 1.

with_order(Context0, Order, Context) :-
    Context0 = ctx(P, N, Times, Succs, PredMasks, After, _, Tails,
                   AfterOrder, Heads, Graph),
    Context = ctx(P, N, Times, Succs, PredMasks, After, Ranks, Tails,
                  AfterOrder, Heads, Graph),
    functor(Ranks, ranks, N),
    foldl(set_rank(Ranks), Order, 1, _).

priority_key(hlfet, Tails, _, I, k(NegTail, I)) :-
    arg(I, Tails, T),
    NegTail is -T.
priority_key(cp_misf, Tails, Succs, I, k(NegTail, NegSuccs, I)) :-
    arg(I, Tails, T),
    NegTail is -T,
    arg(I, Succs, Ss),
    length(Ss, NS),
    NegSuccs is -NS.

set_rank(Ranks, I, R, R1) :-
    nb_setarg(I, Ranks, R),
    R1 is R + 1.


                 /*******************************
                 *        PARTIAL SCHEDULES     *
                 *******************************/

%   A partial schedule is
%
%     s(T, Started, Finished, Running, Ready, LastRank, Idle, Starts,
%       NotStarted, Work)
%
%   at decision time T: Started and Finished are bit sets of tasks,
%   Running the ordered list of Finish-Task of the started tasks that
%   have not finished by T, Ready the ordered list of Rank-Task of the
%   unstarted tasks whose predecessors have finished, Idle the number of
%   idle processors, Starts the Task-Start pairs so far, NotStarted the
%   number of tasks left and Work their total time.  LastRank is the
%   rank of the last task started at T: tasks started at one time are
%   started in rank order, so that each set of tasks is tried once.

%!  initial_state(+Context, -State) is det.
%
%   State is the empty partial schedule at time 0.

initial_state(Context, s(0, 0, 0, [], Ready, 0, P, [], N, Work)) :-
    Context = ctx(P, N, Times, _, PredMasks, _, Ranks, _, _, _, _),
    findall(R-I,
            ( between(1, N, I), arg(I, PredMasks, 0), arg(I, Ranks, R) ),
            Ready0),
    sort(Ready0, Ready),
    Times =.. [_|Ts],
    sum_list(Ts, Work).

%!  successor(+Context, +State, -Next) is nondet.
%
%   Next is a successor of State, enumerated in the order the searches
%   try them: starting a ready task, lowest rank first, then waiting for
%   the next completion.  A processor never idles while a ready task
%   would fit into the gap before the next completion (the dominance
%   rule of library(proloop/schedule)).

successor(Context, S0, S) :-
    S0 = s(T, Started0, Finished, Running0, Ready0, LastRank, Idle0, Starts0,
           Left0, Work0),
    Idle0 > 0,
    select(R-I, Ready0, Ready),
    R > LastRank,
    Context = ctx(_, _, Times, _, _, _, _, _, _, _, _),
    arg(I, Times, D),
    F is T + D,
    ord_add_element(Running0, F-I, Running),
    Started is Started0 \/ (1 << I),
    Idle is Idle0 - 1,
    Left is Left0 - 1,
    Work is Work0 - D,
    S = s(T, Started, Finished, Running, Ready, R, Idle, [I-T|Starts0],
          Left, Work).
successor(Context, S0, S) :-
    S0 = s(T, Started, Finished0, [F-I|Running0], Ready0, _, Idle0, Starts,
           Left, Work),
    Context = ctx(_, _, Times, Succs, PredMasks, _, Ranks, _, _, _, _),
    \+ ( Idle0 > 0,
         member(_-U, Ready0),
         arg(U, Times, D),
         T + D =< F
       ),
    finishing(Running0, F, [I], Done, Running),
    foldl(add_bit, Done, Finished0, Finished),
    released(Done, Succs, PredMasks, Ranks, Finished, New),
    ord_union(Ready0, New, Ready),
    length(Done, ND),
    Idle is Idle0 + ND,
    S = s(F, Started, Finished, Running, Ready, 0, Idle, Starts, Left, Work).

finishing([F1-I|Running0], F, Done0, Done, Running) :-
    F1 =:= F,
    !,
    finishing(Running0, F, [I|Done0], Done, Running).
finishing(Running, _, Done, Done, Running).

released(Done, Succs, PredMasks, Ranks, Finished, New) :-
    findall(R-S,
            ( member(I, Done),
              arg(I, Succs, Ss),
              member(S, Ss),
              arg(S, PredMasks, M),
              M /\ Finished =:= M,
              arg(S, Ranks, R) ),
            New0),
    sort(New0, New).

%!  complete_length(+State, -Length) is semidet.
%
%   Length is the length of State when it has started every task; fails
%   otherwise.

complete_length(s(T, _, _, Running, _, _, _, _, 0, _), Length) :-
    (   last(Running, F-_)
    ->  Length is max(T, F)
    ;   Length = T
    ).
