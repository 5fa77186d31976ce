:- module(proloop_task_graph,
          [ problem_graph/2,            % +Problem, -Graph
            graph_task/4,               % +Graph, ?Index, ?Name, ?Time
            read_stg/2,                 % +File, -Problem
            read_schedule_in/3,         % +File, -Problem, -Processors
            max_processors/1,           % -Max
            must_be_processors/1        % @Processors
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
    Every field is a string of decimal digits and every predecessor
    has a smaller id than its task, as the format defines.  The reader
    takes nothing else: a sign, a radix, a NUL byte or a later
    predecessor means a damaged or foreign file, and reading it as
    numbers would hide that.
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
    task is in exactly one class.  Every line holds at most one term;
    its full stop is optional, `%` starts a comment and blank lines are
    skipped.  Anything after the full stop but a comment is an error,
    not a second term silently dropped.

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
%   entry and precedes the exit anyway.  A field that is not a string of
%   decimal digits (a NUL or any other stray byte included), a missing
%   field, a wrong task id, a predecessor that does not exist, does not
%   come before its task or is listed twice, too few or too many task
%   lines or a non-zero dummy time raise a syntax error naming the file
%   and line.  As predecessors come first, the graph has no cycle.

read_stg(File, Problem) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    file_lines(Path, octet, Lines),
    stg_lines(Path, Lines, Problem).

%   file_lines(+Path, +Encoding, -Lines): Lines holds No-Line for every
%   line of the file, Line a string without the line end.  Lines and
%   fields are split on codes here, as read_line_to_string/2 and
%   split_string/4 take a NUL for the end of a line or a separator and
%   so would hide a NUL and what follows it.

file_lines(Path, Encoding, Lines) :-
    setup_call_cleanup(
        open(Path, read, In, [encoding(Encoding)]),
        read_stream_to_codes(In, Codes),
        close(In)),
    code_lines(Codes, 1, Lines).

code_lines([], _, []) :-
    !.
code_lines(Codes, No, [No-Line|Lines]) :-
    line_codes(Codes, LineCodes, Rest),
    string_codes(Line, LineCodes),
    Next is No + 1,
    code_lines(Rest, Next, Lines).

line_codes([], [], []).
line_codes([C|Cs], Line, Rest) :-
    (   C == 0'\n
    ->  Line = [],
        Rest = Cs
    ;   C == 0'\r, Cs = [0'\n|Rest0]
    ->  Line = [],
        Rest = Rest0
    ;   Line = [C|Line1],
        line_codes(Cs, Line1, Rest)
    ).

%   line_fields(+Line, -Fields): the strings between spaces and tabs.

line_fields(Line, Fields) :-
    string_codes(Line, Codes),
    code_fields(Codes, Fields).

code_fields([], []).
code_fields([C|Cs], Fields) :-
    (   layout(C)
    ->  code_fields(Cs, Fields)
    ;   field_codes([C|Cs], FieldCodes, Rest),
        string_codes(Field, FieldCodes),
        Fields = [Field|More],
        code_fields(Rest, More)
    ).

field_codes([], [], []).
field_codes([C|Cs], Field, Rest) :-
    (   layout(C)
    ->  Field = [],
        Rest = [C|Cs]
    ;   Field = [C|Field1],
        field_codes(Cs, Field1, Rest)
    ).

layout(0' ).
layout(0'\t).

stg_lines(File, Lines0, problem(Tasks, Precs)) :-
    exclude(blank_line, Lines0, Lines1),
    take_until_comment(Lines1, Lines),
    (   Lines = [HeadNo-Head|TaskLines]
    ->  true
    ;   file_error(File, 1, empty_file)
    ),
    line_integers(File, HeadNo, Head, HeadInts),
    (   HeadInts = [N]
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
    foldl(stg_task(File, N), Used, Entries, 0, _),
    findall(task(Id, Time),
            ( member(Id-Time-_, Entries), Id >= 1, Id =< N ),
            Tasks),
    findall(prec(P, Id),
            ( member(Id-_-Ps, Entries), Id =< N, member(P, Ps), P >= 1 ),
            Precs).

blank_line(_-Line) :-
    line_fields(Line, []).

take_until_comment([], []).
take_until_comment([No-Line|Lines], Taken) :-
    (   line_fields(Line, [First|_]),
        sub_string(First, 0, 1, _, "#")
    ->  Taken = []
    ;   Taken = [No-Line|Rest],
        take_until_comment(Lines, Rest)
    ).

last_line_number(Lines, No) :-
    (   last(Lines, No-_)
    ->  true
    ;   No = 1
    ).

stg_task(File, N, No-Line, Id-Time-Preds, Expected, Next) :-
    line_integers(File, No, Line, Ints),
    (   Ints = [Id, Time, NPred|Preds]
    ->  true
    ;   file_error(File, No, expected(task_line))
    ),
    (   Id =:= Expected
    ->  true
    ;   file_error(File, No, task_id(Expected, Id))
    ),
    length(Preds, Count),
    (   NPred =:= Count
    ->  true
    ;   file_error(File, No, predecessor_count(NPred, Count))
    ),
    foldl(stg_predecessor(File, No, N, Id), Preds, [], _),
    (   (Id =:= 0 ; Id =:= N+1), Time =\= 0
    ->  file_error(File, No, dummy_time(Id, Time))
    ;   true
    ),
    Next is Expected + 1.

stg_predecessor(File, No, N, Id, P, Seen, [P|Seen]) :-
    (   P > N + 1
    ->  file_error(File, No, predecessor(P))
    ;   P >= Id
    ->  file_error(File, No, later_predecessor(Id, P))
    ;   memberchk(P, Seen)
    ->  file_error(File, No, duplicate_predecessor(P))
    ;   true
    ).

line_integers(File, No, Line, Ints) :-
    line_fields(Line, Fields),
    maplist(field_integer(File, No), Fields, Ints).

%   Only digits: number_codes/2 would also take a sign, a radix, digit
%   groups and character codes, none of which the format has.

field_integer(File, No, Field, Int) :-
    string_codes(Field, Codes),
    (   maplist(decimal_digit, Codes)
    ->  number_codes(Int, Codes)
    ;   file_error(File, No, not_an_integer(Field))
    ).

decimal_digit(Code) :-
    between(0'0, 0'9, Code).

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
%   ignored: the scheduler finds its own bounds.  A line that is not one
%   term, text after the full stop of a line, a processor count outside
%   1..max_processors/1, a task without class, a task in two classes, a
%   pair naming an unknown task, or a dependent-task list that does not
%   match the pairs raise a syntax error naming the file and line.

read_schedule_in(File, Problem, Processors) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    file_lines(Path, utf8, Lines0),
    convlist(content_line(Path), Lines0, Lines),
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

%   content_line(+File, +No-Text, -No-Term) is semidet: fails for a line
%   of layout and comments only.

content_line(File, No-Text, No-Term) :-
    line_content(Text, Content),
    Content \== blank,
    (   Content = term(Term)
    ->  (   ground(Term)
        ->  true
        ;   file_error(File, No, not_ground(Text))
        )
    ;   Content = after_full_stop(Rest)
    ->  file_error(File, No, text_after_full_stop(Rest))
    ;   file_error(File, No, not_a_term(Text))
    ).

%   line_content(+Text, -Content): Content is `blank`, term(Term) for a
%   line of one term, after_full_stop(Rest) when a term and its full stop
%   are followed by more than layout and comments, or `not_a_term`.  A
%   line without full stop is read again with one after a newline, which
%   also ends a comment on the line.

line_content(Text, Content) :-
    string_content(Text, Content0),
    (   Content0 == no_full_stop
    ->  string_concat(Text, "\n.", Closed),
        string_content(Closed, Content1),
        (   Content1 = term(_)
        ->  Content = Content1
        ;   Content = not_a_term
        )
    ;   Content = Content0
    ).

string_content(Text, Content) :-
    setup_call_cleanup(
        open_string(Text, In),
        stream_content(In, Text, Content),
        close(In)).

stream_content(In, Text, Content) :-
    (   catch(read_term(In, Term, []), error(syntax_error(_), _), fail)
    ->  (   Term == end_of_file
        ->  Content = blank
        ;   character_count(In, End),
            (   catch(read_term(In, end_of_file, []), error(syntax_error(_), _), fail)
            ->  Content = term(Term)
            ;   sub_string(Text, End, _, 0, Rest0),
                strip_text(Rest0, Rest),
                Content = after_full_stop(Rest)
            )
        )
    ;   Content = no_full_stop
    ).

%   strip_text(+Text, -Stripped): Text without the spaces and tabs at
%   either end.

strip_text(Text, Stripped) :-
    string_codes(Text, Codes0),
    strip_layout(Codes0, Codes1),
    reverse(Codes1, Reversed0),
    strip_layout(Reversed0, Reversed),
    reverse(Reversed, Codes),
    string_codes(Stripped, Codes).

strip_layout([C|Cs], Stripped) :-
    layout(C),
    !,
    strip_layout(Cs, Stripped).
strip_layout(Codes, Codes).

header_term(File, No-Value, What, Value) :-
    (   header_ok(What, Value)
    ->  true
    ;   file_error(File, No, expected(What, Value))
    ).

header_ok(task_list, L) :- is_list(L).
header_ok(dependent_tasks, L) :- is_list(L).
header_ok(processors, P) :-
    integer(P),
    max_processors(Max),
    between(1, Max, P).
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

pair_prec(File, Names, No-Term, prec(A, B)) :-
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
                 *          PROCESSORS          *
                 *******************************/

%!  max_processors(-Max) is det.
%
%   Max (1024) is the largest number of processors that schedules,
%   allocations, charts and `schedule.in` files may have.  A schedule
%   never uses more processors than it has tasks, while what a schedule,
%   its allocation and its chart cost grows with the number of
%   processors: the bound turns an absurd count such as 10^30 into a
%   domain error where it would otherwise exhaust memory.

max_processors(1024).

%!  must_be_processors(@Processors) is det.
%
%   Checks that Processors is a positive integer of at most
%   max_processors/1.
%
%   @error type_error(positive_integer, Processors) if it is not a
%   positive integer, domain_error(between(1, Max), Processors) if it
%   exceeds the maximum.

must_be_processors(Processors) :-
    must_be(positive_integer, Processors),
    max_processors(Max),
    (   Processors =< Max
    ->  true
    ;   domain_error(between(1, Max), Processors)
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
task_graph_reason(predecessor_count(NPred, Count)) -->
    [ 'announces ~d predecessors but lists ~d'-[NPred, Count] ].
task_graph_reason(predecessor(P)) -->
    [ 'no such predecessor task: ~d'-[P] ].
task_graph_reason(later_predecessor(Id, P)) -->
    [ 'predecessor ~d of task ~d does not come before it \c
       (predecessors have smaller ids)'-[P, Id] ].
task_graph_reason(duplicate_predecessor(P)) -->
    [ 'predecessor ~d is listed twice'-[P] ].
task_graph_reason(dummy_time(Id, Time)) -->
    [ 'dummy task ~d must have time 0, not ~d'-[Id, Time] ].
task_graph_reason(not_an_integer(Field)) -->
    [ 'not an integer (decimal digits only): ~q'-[Field] ].
task_graph_reason(missing_header_lines) -->
    [ 'expected five header lines: task list, dependent tasks, processors, \c
       time bound, task classes' ].
task_graph_reason(not_a_term(Text)) -->
    [ 'not a Prolog term: ~q'-[Text] ].
task_graph_reason(text_after_full_stop(Rest)) -->
    [ 'one term per line; text after the full stop: ~q'-[Rest] ].
task_graph_reason(not_ground(Text)) -->
    [ 'variables are not allowed: ~s'-[Text] ].
task_graph_reason(expected(processors, Value)) -->
    !,
    { max_processors(Max) },
    [ 'expected the number of processors, 1 to ~d, found ~q'-[Max, Value] ].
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
