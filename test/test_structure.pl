/*  Tests of the structure of the library: the module graph of prolog/
    has no cycle.

    The graph has an edge A -> B when module A imports B (use_module/1,2,
    reexport/1,2, autoload/1,2) or names B in a qualified term M:G
    anywhere in its source: a qualified goal in a clause body, a clause
    of B's multifile hook, or a goal in the code A generates for programs
    at load time.  Those qualified terms are calls at run time that the
    imports alone do not show, so a graph of imports alone can look
    acyclic while the modules depend on each other.

    The sources are read, not loaded, so the test sees the files as they
    are written.
*/
:- module(test_structure,
          [ module_graph/1,             % -Edges
            module_cycles/2             % +Edges, -Cycles
          ]).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(library(ugraphs)).
:- use_module(library(filesex), [directory_file_path/3]).
:- use_module(library(occurs), [sub_term/2]).
:- use_module(lib/library_source).


                 /*******************************
                 *          THE GRAPH           *
                 *******************************/

%!  module_graph(-Edges) is det.
%
%   Edges is the sorted list of edge(From, To, Why) of the modules of
%   the library, Why being import(Spec) or qualified(Term).  Modules
%   outside the library and a module's references to itself make no
%   edge.

module_graph(Edges) :-
    library_files(Files),
    maplist(file_module, Files, Modules),
    pairs_keys_values(FileModules, Files, Modules),
    library_operators(Ops),
    findall(Edge,
            ( member(File-Module, FileModules),
              file_edge(File, Module, FileModules, Ops, Edge)
            ),
            Edges0),
    sort(Edges0, Edges).

file_module(File, Module) :-
    setup_call_cleanup(open(File, read, In),
                       read_term(In, Term, []),
                       close(In)),
    (   Term = (:- module(Module, _))
    ->  true
    ;   Module = user
    ).

file_edge(File, Module, FileModules, Ops, edge(Module, To, Why)) :-
    file_terms(File, Ops, Terms),
    member(Term, Terms),
    term_reference(Term, File, FileModules, To, Why),
    To \== Module.

term_reference((:- Directive), File, FileModules, To, import(Spec)) :-
    import_directive(Directive, Specs),
    member(Spec, Specs),
    spec_file(Spec, File, Target),
    memberchk(Target-To, FileModules).
term_reference(Term, _, FileModules, To, qualified(Qualified)) :-
    sub_term(Qualified, Term),
    compound(Qualified),
    Qualified = To:_,
    atom(To),
    memberchk(_-To, FileModules).

import_directive(use_module(Specs), List) :- spec_list(Specs, List).
import_directive(use_module(Specs, _), List) :- spec_list(Specs, List).
import_directive(reexport(Specs), List) :- spec_list(Specs, List).
import_directive(reexport(Specs, _), List) :- spec_list(Specs, List).
import_directive(autoload(Specs), List) :- spec_list(Specs, List).
import_directive(autoload(Specs, _), List) :- spec_list(Specs, List).

spec_list(Specs, List) :-
    (   is_list(Specs)
    ->  List = Specs
    ;   List = [Specs]
    ).

%   A library(...) spec names a file of this library only through the
%   root of the checkout, whatever else is on the library path; any
%   other spec is relative to the importing file.
spec_file(library(Path), _, Target) :-
    !,
    library_root(Root),
    path_spec_file(Path, Root, Target).
spec_file(Path, File, Target) :-
    \+ ( compound(Path), compound_name_arity(Path, _, 1) ),
    file_directory_name(File, Dir),
    path_spec_file(Path, Dir, Target).

path_spec_file(Path, Dir, Target) :-
    term_to_atom(Path, Relative),
    (   file_name_extension(_, pl, Relative)
    ->  Base = Relative
    ;   file_name_extension(Relative, pl, Base)
    ),
    directory_file_path(Dir, Base, Target0),
    exists_file(Target0),
    absolute_file_name(Target0, Target).


                 /*******************************
                 *            CYCLES            *
                 *******************************/

%!  module_cycles(+Edges, -Cycles) is det.
%
%   Cycles has a pair Modules-Cycle for every strongly connected part
%   of the graph of Edges that has more than one module: Modules are the
%   modules of that part, that all reach each other, and Cycle, a list
%   [M1, M2, ..., M1], is a shortest cycle through the first of them.

module_cycles(Edges, Cycles) :-
    findall(From-To, member(edge(From, To, _), Edges), Pairs0),
    sort(Pairs0, Pairs),
    vertices_edges_to_ugraph([], Pairs, Graph),
    vertices(Graph, Vertices),
    components(Vertices, Graph, Components),
    findall([First|Component]-Cycle,
            ( member([First|Component], Components),
              Component \== [],
              cycle_through(First, Graph, Cycle)
            ),
            Cycles).

% Vertices reaching each other: each vertex's set of reachable vertices,
% grouped, is enough for the few dozen modules of the library.
components([], _, []).
components([V|Vs], Graph, [Component|Components]) :-
    reachable(V, Graph, Forward),
    include(reaches(Graph, V), Forward, Component0),
    sort(Component0, Component1),
    (   selectchk(V, Component1, Others)
    ->  Component = [V|Others]
    ;   Component = [V]
    ),
    subtract(Vs, Component, Rest),
    components(Rest, Graph, Components).

reaches(Graph, Target, V) :-
    reachable(V, Graph, Reached),
    memberchk(Target, Reached).

% A shortest path from a successor of Start back to Start.
cycle_through(Start, Graph, [Start|Path]) :-
    neighbours(Start, Graph, Next),
    findall(Path0, ( member(N, Next), shortest_path(N, Start, Graph, Path0) ), Paths),
    map_list_to_pairs(length, Paths, Keyed),
    keysort(Keyed, [_-Path|_]).

shortest_path(From, To, Graph, Path) :-
    breadth_first([[From]], To, Graph, [From], Reversed),
    reverse(Reversed, Path).

breadth_first([[To|Rest]|_], To, _, _, [To|Rest]) :-
    !.
breadth_first([[V|Rest]|Queue], To, Graph, Seen, Path) :-
    neighbours(V, Graph, Next),
    subtract(Next, Seen, New),
    append(Seen, New, Seen1),
    findall([N, V|Rest], member(N, New), Extended),
    append(Queue, Extended, Queue1),
    breadth_first(Queue1, To, Graph, Seen1, Path).

print_cycles(Edges, Cycles) :-
    forall(member(Modules-Cycle, Cycles),
           ( format(user_error, "modules that reach each other: ~q~n", [Modules]),
             format(user_error, "  a cycle:~n", []),
             forall(nextto(From, To, Cycle),
                    ( once(member(edge(From, To, Why), Edges)),
                      format(user_error, "    ~q -> ~q   ~q~n", [From, To, Why])
                    ))
           )).

:- begin_tests(structure).

test(graph_sees_imports_and_qualified_calls) :-
    module_graph(Edges),
    memberchk(edge(proloop_dispatch, proloop_names, import(names)), Edges),
    once(member(edge(_, _, qualified(_)), Edges)).

test(qualified_only_into_imported_modules, Unimported == []) :-
    module_graph(Edges),
    findall(From-Qualified,
            ( member(edge(From, To, qualified(Qualified)), Edges),
              \+ memberchk(edge(From, To, import(_)), Edges)
            ),
            Unimported).

test(no_cycle_in_the_library) :-
    module_graph(Edges),
    module_cycles(Edges, Cycles),
    (   Cycles == []
    ->  true
    ;   print_cycles(Edges, Cycles),
        fail
    ).

:- end_tests(structure).
