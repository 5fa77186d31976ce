:- module(proloop_task_graph,
          [ problem_graph/2,            % +Problem, -Graph
            graph_task/4,               % +Graph, ?Index, ?Name, ?Time
            read_stg/2,                 % +File, -Problem
            read_schedule_in/3          % +File, -Problem, -Processors
          ]).
:- use_module(library(apply)).
:- use_module(library(assoc)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(library(readutil)).

/** <module> Task graphs: scheduling problems and their file formats

A scheduling problem is a term problem(Tasks, Precedences): Tasks is a
list of task(Name, Time) with a non-negative integer Time and unique
ground names, Precedences a list of prec(A, B) meaning that A ends before
B starts.  problem_graph/2 validates such a term and compiles it into the
array form the scheduler works on; it is also where a cyclic precedence
relation is found and reported with its cycle.

Two file formats are read:

  - read_stg/2 reads the Standard Task Graph Set format (Kasahara
    Laboratory): the number n of real tasks, then n+2 lines
    `Id Time NPred Pred...`, then comment lines starting with `#`.
    The dummy entry (0) and exit (n+1) tasks carry no work and their
    precedences are implied, so they are left out of the problem.
  - read_schedule_in/3 reads the book's `schedule.in` layout, five
    header lines followed by one precedence pair per line:

    ```
    [a, b, c, d].            % task list
    [c, d].                  % dependent tasks (those with a predecessor)
    2.                       % processors
    100.                     % time bound (the book's search bound)
    [10-[a, b], 25-[c, d]].  % task classes: Time-Tasks
    (a, c)
    (b, c)
    (c, d)
    ```

    A task class groups the tasks that share a processing time; every
    task is in exactly one class.  The final full stop of a line is
    optional, `%` starts a comment and blank lines are skipped.

A malformed file raises error(syntax_error(task_graph(Reason)),
file(File, Line, -1, 0)), which prints as `File:Line: Reason`.
*/

%!  problem_graph(+Problem, -Graph) is det.
%
%   Validates Problem and compiles it into Graph, the internal array form
%   used by the scheduler: tasks are numbered 1..N in a topological
%   order, and Graph holds their names, times, predecessors, successors,
%   heads (longest path from the start, excluding the task) and tails
%   (longest path to the end, including the task).  Access the tasks
%   with graph_task/4.  Raises a type error for a malformed term,
%   permission_error(create, task, Name) for a duplicate name,
%   existence_error(task, Name) for a precedence naming an unknown task
%   and domain_error(acyclic_precedence, Cycle) for a cycle, where Cycle
%   lists the task names around it, first name repeated at the end.

problem_graph(Problem, Graph) :-
    must_be(nonvar, Problem),
    (   Problem = problem(Tasks, Precs)
    ->  true
    ;   type_error(problem, Problem)
    ),
    must_be(list, Tasks),
    must_be(list, Precs),
    maplist(task_pair, Tasks, NameTimes),
    pairs_keys(NameTimes, Names0),
    name_index(Names0, 1, Index0),
    maplist(prec_edge(Index0), Precs, Edges0),
    sort(Edges0, Edges),
    length(Names0, N),
    pairs_values(NameTimes, Times0),
    topological_order(N, Edges, Names0, Order),
    renumber(Order, N, Names0, Times0, Edges, Graph).

task_pair(Task, Name-Time) :-
    (   nonvar(Task), Task = task(Name, Time)
    ->  true
    ;   type_error(task, Task)
    ),
    (   ground(Name)
    ->  true
    ;   type_error(task_name, Name)
    ),
    must_be(nonneg, Time).

name_index(Names, Base, Index) :-
    empty_assoc(Empty),
    foldl(add_name, Names, Base-Empty, _-Index).

add_name(Name, I0-A0, I-A) :-
    (   get_assoc(Name, A0, _)
    ->  permission_error(create, task, Name)
    ;   put_assoc(Name, A0, I0, A),
        I is I0 + 1
    ).

prec_edge(Index, Prec, From-To) :-
    (   nonvar(Prec), Prec = prec(A, B)
    ->  true
    ;   type_error(prec, Prec)
    ),
    task_number(Index, A, From),
    task_number(Index, B, To).

task_number(Index, Name, I) :-
    (   ground(Name), get_assoc(Name, Index, I)
    ->  true
    ;   existence_error(task, Name)
    ).

%   Kahn's algorithm, taking the lowest-numbered ready task first so that
%   an already topological input keeps its order.

topological_order(N, Edges, Names, Order) :-
    functor(InDeg, indeg, N),
    forall(between(1, N, I), nb_setarg(I, InDeg, 0)),
    forall(member(_-B, Edges),
           ( arg(B, InDeg, D0), D is D0+1, nb_setarg(B, InDeg, D) )),
    adjacency(N, Edges, SuccLists),
    findall(I, (between(1, N, I), arg(I, InDeg, 0)), Ready0),
    list_to_ord_set(Ready0, Ready),
    kahn(Ready, InDeg, SuccLists, Order, Count),
    (   Count =:= N
    ->  true
    ;   find_cycle(N, Order, Edges, Cycle0),
        maplist(nth1_name(Names), Cycle0, Cycle),
        domain_error(acyclic_precedence, Cycle)
    ).

adjacency(N, Edges, Lists) :-
    functor(Lists, adj, N),
    group_pairs_by_key(Edges, Grouped),     % Edges are sorted by source
    forall(between(1, N, I), nb_setarg(I, Lists, [])),
    forall(member(A-Bs, Grouped), nb_setarg(A, Lists, Bs)).

kahn([], _, _, [], 0).
kahn([I|Ready0], InDeg, Succs, [I|Order], Count) :-
    arg(I, Succs, Bs),
    foldl(release(InDeg), Bs, [], New0),
    sort(New0, New),
    ord_union(Ready0, New, Ready),
    kahn(Ready, InDeg, Succs, Order, Count0),
    Count is Count0 + 1.

release(InDeg, B, New0, New) :-
    arg(B, InDeg, D0),
    D is D0 - 1,
    nb_setarg(B, InDeg, D),
    (   D =:= 0
    ->  New = [B|New0]
    ;   New = New0
    ).

%   Every task left out of the topological order still has a predecessor
%   left out, so walking predecessors inside that set must come back to a
%   task already on the walk; the walk runs against the precedences.

find_cycle(N, Order, Edges, Cycle) :-
    numlist(1, N, All),
    sort(Order, Done),
    ord_subtract(All, Done, Rest),
    Rest = [Start|_],
    transpose_pairs(Edges, Reversed),
    sort(Reversed, RevEdges),
    adjacency(N, RevEdges, Preds),
    walk(Start, Rest, Preds, [], Cycle).

walk(I, Rest, Preds, Path, Cycle) :-
    (   memberchk(I, Path)
    ->  append(Loop, [I|_], Path),
        !,
        append([I|Loop], [I], Cycle)
    ;   arg(I, Preds, Ps),
        member(P, Ps), ord_memberchk(P, Rest),
        !,
        walk(P, Rest, Preds, [I|Path], Cycle)
    ).

nth1_name(Names, I, Name) :-
    nth1(I, Names, Name).

%   The compiled graph: graph(N, Names, Times, Preds, Succs, Heads,
%   Tails, Index), with compound terms as arrays over the new numbers.

renumber(Order, N, Names0, Times0, Edges0, Graph) :-
    Graph = graph(N, Names, Times, Preds, Succs, Heads, Tails, Index),
    functor(NewOf, new, N),
    foldl(new_number(NewOf), Order, 1, _),
    Names0A =.. [n|Names0],
    Times0A =.. [t|Times0],
    functor(Names, names, N),
    functor(Times, times, N),
    forall(nth1(New, Order, Old),
           ( arg(Old, Names0A, Nm), nb_setarg(New, Names, Nm),
             arg(Old, Times0A, Tm), nb_setarg(New, Times, Tm) )),
    maplist(renumber_edge(NewOf), Edges0, Edges1),
    sort(Edges1, Edges),
    adjacency(N, Edges, Succs),
    transpose_pairs(Edges, Reversed),
    sort(Reversed, RevEdges),
    adjacency(N, RevEdges, Preds),
    functor(Heads, heads, N),
    forall(between(1, N, I),
           ( arg(I, Preds, Ps),
             foldl(max_finish(Heads, Times), Ps, 0, H),
             nb_setarg(I, Heads, H) )),
    functor(Tails, tails, N),
    forall(between(1, N, J),
           ( I is N + 1 - J,
             arg(I, Succs, Ss),
             foldl(max_tail(Tails), Ss, 0, T0),
             arg(I, Times, D),
             T is T0 + D,
             nb_setarg(I, Tails, T) )),
    findall(Nm-I, (between(1, N, I), arg(I, Names, Nm)), NamePairs),
    list_to_assoc(NamePairs, Index).

new_number(NewOf, Old, New, Next) :-
    nb_setarg(Old, NewOf, New),
    Next is New + 1.

renumber_edge(NewOf, A0-B0, A-B) :-
    arg(A0, NewOf, A),
    arg(B0, NewOf, B).

max_finish(Heads, Times, P, M0, M) :-
    arg(P, Heads, H),
    arg(P, Times, D),
    M is max(M0, H + D).

max_tail(Tails, S, M0, M) :-
    arg(S, Tails, T),
    M is max(M0, T).

%!  graph_task(+Graph, ?Index, ?Name, ?Time) is nondet.
%
%   True when task number Index of the compiled Graph is called Name and
%   takes Time.  Enumerates the tasks in topological order when Index
%   and Name are unbound; det when either is given.

graph_task(graph(N, Names, Times, _, _, _, _, Index), I, Name, Time) :-
    (   integer(I)
    ->  I >= 1, I =< N
    ;   ground(Name)
    ->  get_assoc(Name, Index, I)
    ;   between(1, N, I)
    ),
    arg(I, Names, Name),
    arg(I, Times, Time).


                 /*******************************
                 *          STG FILES           *
                 *******************************/

%!  read_stg(+File, -Problem) is det.
%
%   Reads a Standard Task Graph Set file into problem(Tasks,
%   Precedences).  Task names are the integer ids of the file; the dummy
%   entry and exit tasks are left out, since every other task follows the
%   entry and precedes the exit anyway.  A missing or non-numeric field,
%   a wrong task id, a predecessor that does not exist, too few task
%   lines or a non-zero dummy time raise a syntax error naming the file
%   and line; a cycle raises domain_error(acyclic_precedence, Cycle).

read_stg(File, Problem) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    setup_call_cleanup(
        open(Path, read, In),
        read_numbered_lines(In, 1, Lines),
        close(In)),
    stg_lines(Path, Lines, Problem0),
    in_file(read_stg/2, Path, problem_graph(Problem0, _)),
    Problem = Problem0.

read_numbered_lines(In, LineNo, Lines) :-
    read_line_to_string(In, Line),
    (   Line == end_of_file
    ->  Lines = []
    ;   Lines = [LineNo-Line|Rest],
        Next is LineNo + 1,
        read_numbered_lines(In, Next, Rest)
    ).

stg_lines(File, Lines0, problem(Tasks, Precs)) :-
    exclude(blank_line, Lines0, Lines1),
    take_until_comment(Lines1, Lines),
    (   Lines = [HeadNo-Head|TaskLines]
    ->  true
    ;   file_error(File, 1, empty_file)
    ),
    line_integers(File, HeadNo, Head, HeadInts),
    (   HeadInts = [N|_], N >= 0
    ->  true
    ;   file_error(File, HeadNo, expected(task_count))
    ),
    Total is N + 2,
    length(TaskLines, Got),
    (   Got >= Total
    ->  length(Used, Total),
        append(Used, Extra, TaskLines),
        (   Extra = [ExtraNo-_|_]
        ->  file_error(File, ExtraNo, extra_task_line(N))
        ;   true
        )
    ;   last_line_number(Lines0, LastNo),
        file_error(File, LastNo, missing_task_lines(Total, Got))
    ),
    foldl(stg_task(File, N), Used, 0, _),
    findall(task(Id, Time)-Ps,
            ( member(No-Line, Used),
              line_integers(File, No, Line, [Id, Time, _|Ps]),
              Id >= 1, Id =< N ),
            TaskPreds),
    pairs_keys(TaskPreds, Tasks),
    findall(prec(P, Id),
            ( member(task(Id, _)-Ps, TaskPreds),
              member(P, Ps), P >= 1, P =< N ),
            Precs).

blank_line(_-Line) :-
    split_string(Line, "", " \t\r", [""]).

take_until_comment([], []).
take_until_comment([No-Line|Lines], Taken) :-
    (   sub_string(Line, 0, 1, _, "#")
    ->  Taken = []
    ;   split_string(Line, "", " \t\r", [Trimmed]),
        sub_string(Trimmed, 0, 1, _, "#")
    ->  Taken = []
    ;   Taken = [No-Line|Rest],
        take_until_comment(Lines, Rest)
    ).

last_line_number(Lines, No) :-
    (   last(Lines, No-_)
    ->  true
    ;   No = 1
    ).

stg_task(File, N, No-Line, Expected, Next) :-
    line_integers(File, No, Line, Ints),
    (   Ints = [Id, Time, NPred|Preds]
    ->  true
    ;   file_error(File, No, expected(task_line))
    ),
    (   Id =:= Expected
    ->  true
    ;   file_error(File, No, task_id(Expected, Id))
    ),
    (   Time >= 0
    ->  true
    ;   file_error(File, No, negative_time(Time))
    ),
    length(Preds, Count),
    (   NPred =:= Count
    ->  true
    ;   file_error(File, No, predecessor_count(NPred, Count))
    ),
    (   member(P, Preds), \+ (P >= 0, P =< N+1, P =\= Id)
    ->  file_error(File, No, predecessor(P))
    ;   true
    ),
    (   (Id =:= 0 ; Id =:= N+1), Time =\= 0
    ->  file_error(File, No, dummy_time(Id, Time))
    ;   true
    ),
    Next is Expected + 1.

line_integers(File, No, Line, Ints) :-
    split_string(Line, " \t\r", " \t\r", Fields0),
    exclude(==(""), Fields0, Fields),
    maplist(field_integer(File, No), Fields, Ints).

field_integer(File, No, Field, Int) :-
    (   catch(number_string(Int, Field), _, fail), integer(Int)
    ->  true
    ;   file_error(File, No, not_an_integer(Field))
    ).

file_error(File, Line, Reason) :-
    throw(error(syntax_error(task_graph(Reason)), file(File, Line, -1, 0))).

%   Errors from validating a problem read from File carry the file as
%   context so that the message says where the bad graph came from.

in_file(Reader, File, Goal) :-
    catch(Goal, error(Formal, _), throw(error(Formal, context(Reader, File)))).


                 /*******************************
                 *       SCHEDULE.IN FILES      *
                 *******************************/

%!  read_schedule_in(+File, -Problem, -Processors) is det.
%
%   Reads the book's `schedule.in` layout (see the module header) into
%   problem(Tasks, Precedences) and the number of processors.  The time
%   bound line is checked to be a non-negative integer and otherwise
%   ignored: the scheduler finds its own bounds.  A line that is not a
%   term, a task without class, a task in two classes, a pair naming an
%   unknown task, or a dependent-task list that does not match the pairs
%   raise a syntax error naming the file and line.

read_schedule_in(File, Problem, Processors) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    setup_call_cleanup(
        open(Path, read, In),
        read_numbered_lines(In, 1, Lines0),
        close(In)),
    convlist(content_line, Lines0, Lines),
    (   Lines = [L1, L2, L3, L4, L5|PairLines]
    ->  true
    ;   last_line_number(Lines0, LastNo),
        file_error(Path, LastNo, missing_header_lines)
    ),
    header_term(Path, L1, task_list, Names),
    header_term(Path, L2, dependent_tasks, Dependent),
    header_term(Path, L3, processors, Processors),
    header_term(Path, L4, time_bound, _Bound),
    header_term(Path, L5, task_classes, Classes),
    L5 = ClassNo-_,
    class_times(Path, ClassNo, Classes, TimeOf),
    maplist(named_task(Path, ClassNo, TimeOf), Names, Tasks),
    list_to_ord_set(Names, NameSet),
    forall(( member(_-Name, TimeOf), \+ ord_memberchk(Name, NameSet) ),
           file_error(Path, ClassNo, unknown_task(Name))),
    maplist(pair_prec(Path, NameSet), PairLines, Precs),
    L2 = DepNo-_,
    check_dependent(Path, DepNo, NameSet, Dependent, Precs),
    Problem0 = problem(Tasks, Precs),
    in_file(read_schedule_in/3, Path, problem_graph(Problem0, _)),
    Problem = Problem0.

content_line(No-Line0, No-Text) :-
    (   sub_string(Line0, Before, _, _, "%")
    ->  sub_string(Line0, 0, Before, _, Line)
    ;   Line = Line0
    ),
    split_string(Line, "", " \t\r", [Text0]),
    Text0 \== "",
    (   sub_string(Text0, B, 1, 0, ".")
    ->  sub_string(Text0, 0, B, _, Text1),
        split_string(Text1, "", " \t", [Text])
    ;   Text = Text0
    ).

line_term(File, No-Text, Term) :-
    catch(term_string(Term, Text), _, file_error(File, No, not_a_term(Text))),
    (   ground(Term)
    ->  true
    ;   file_error(File, No, not_ground(Text))
    ).

header_term(File, No-Text, What, Value) :-
    line_term(File, No-Text, Value),
    (   header_ok(What, Value)
    ->  true
    ;   file_error(File, No, expected(What, Value))
    ).

header_ok(task_list, L) :- is_list(L).
header_ok(dependent_tasks, L) :- is_list(L).
header_ok(processors, P) :- integer(P), P >= 1.
header_ok(time_bound, B) :- integer(B), B >= 0.
header_ok(task_classes, L) :- is_list(L).

class_times(File, No, Classes, TimeOf) :-
    foldl(class_members(File, No), Classes, [], Pairs),
    msort(Pairs, Sorted),
    (   append(_, [Name-_, Name-_|_], Sorted)
    ->  file_error(File, No, task_in_two_classes(Name))
    ;   true
    ),
    transpose_pairs(Sorted, TimeOf0),
    sort(TimeOf0, TimeOf).

class_members(File, No, Class, Pairs0, Pairs) :-
    (   Class = Time-Members, integer(Time), Time >= 0, is_list(Members)
    ->  findall(M-Time, member(M, Members), New),
        append(Pairs0, New, Pairs)
    ;   file_error(File, No, task_class(Class))
    ).

named_task(File, No, TimeOf, Name, task(Name, Time)) :-
    (   memberchk(Time-Name, TimeOf)
    ->  true
    ;   file_error(File, No, no_class(Name))
    ).

pair_prec(File, Names, No-Text, prec(A, B)) :-
    line_term(File, No-Text, Term),
    (   Term = (A, B)
    ->  true
    ;   file_error(File, No, expected(pair, Term))
    ),
    (   member(X, [A, B]), \+ ord_memberchk(X, Names)
    ->  file_error(File, No, unknown_task(X))
    ;   true
    ).

check_dependent(File, No, Names, Dependent, Precs) :-
    findall(B, member(prec(_, B), Precs), Bs),
    sort(Bs, Expected),
    sort(Dependent, Given),
    (   member(X, Given), \+ ord_memberchk(X, Names)
    ->  file_error(File, No, unknown_task(X))
    ;   Given == Expected
    ->  true
    ;   file_error(File, No, dependent_tasks(Given, Expected))
    ).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

:- multifile prolog:error_message//1.

prolog:error_message(syntax_error(task_graph(Reason))) -->
    task_graph_reason(Reason).
prolog:error_message(domain_error(acyclic_precedence, Cycle)) -->
    { atomic_list_concat(Cycle, ' -> ', Text) },
    [ 'Cyclic precedence relation: ~w'-[Text] ].

task_graph_reason(empty_file) -->
    [ 'empty task graph file' ].
task_graph_reason(expected(task_count)) -->
    [ 'expected the number of tasks' ].
task_graph_reason(expected(task_line)) -->
    [ 'expected a task line: id, time, number of predecessors, predecessors' ].
task_graph_reason(extra_task_line(N)) -->
    [ 'more task lines than the ~d tasks plus 2 dummies announced'-[N] ].
task_graph_reason(missing_task_lines(Total, Got)) -->
    [ 'expected ~d task lines (tasks plus 2 dummies), found ~d'-[Total, Got] ].
task_graph_reason(task_id(Expected, Id)) -->
    [ 'expected task id ~d, found ~d'-[Expected, Id] ].
task_graph_reason(negative_time(Time)) -->
    [ 'negative processing time ~d'-[Time] ].
task_graph_reason(predecessor_count(NPred, Count)) -->
    [ 'announces ~d predecessors but lists ~d'-[NPred, Count] ].
task_graph_reason(predecessor(P)) -->
    [ 'no such predecessor task: ~d'-[P] ].
task_graph_reason(dummy_time(Id, Time)) -->
    [ 'dummy task ~d must have time 0, not ~d'-[Id, Time] ].
task_graph_reason(not_an_integer(Field)) -->
    [ 'not an integer: "~s"'-[Field] ].
task_graph_reason(missing_header_lines) -->
    [ 'expected five header lines: task list, dependent tasks, processors, \c
       time bound, task classes' ].
task_graph_reason(not_a_term(Text)) -->
    [ 'not a Prolog term: ~s'-[Text] ].
task_graph_reason(not_ground(Text)) -->
    [ 'variables are not allowed: ~s'-[Text] ].
task_graph_reason(expected(What, Value)) -->
    [ 'expected ~w, found ~q'-[What, Value] ].
task_graph_reason(task_class(Class)) -->
    [ 'a task class is Time-[Task, ...], found ~q'-[Class] ].
task_graph_reason(task_in_two_classes(Name)) -->
    [ 'task ~q is in two task classes'-[Name] ].
task_graph_reason(no_class(Name)) -->
    [ 'task ~q is in no task class'-[Name] ].
task_graph_reason(unknown_task(Name)) -->
    [ 'unknown task ~q'-[Name] ].
task_graph_reason(dependent_tasks(Given, Expected)) -->
    [ 'dependent tasks ~q do not match the precedence pairs, which give ~q'-
      [Given, Expected] ].
