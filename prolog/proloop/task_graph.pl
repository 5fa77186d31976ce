:- module(proloop_task_graph,
          [ problem_graph/2,            % +Problem, -Graph
            graph_task/4,               % +Graph, ?Index, ?Name, ?Time
            read_stg/2,                 % +File, -Problem
            read_schedule_in/3,         % +File, -Problem, -Processors
            read_schedule_in/4,         % +File, -Problem, -Processors, -Info
            class_time/3,               % +Classes, +Time, -ClassTime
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
  - read_schedule_in/3 and read_schedule_in/4 read the `schedule.in`
    file of the book's scheduling program (App. A): five header lines,
    then one precedence pair per line.

    ```
    [a/4, b/3, c/2, d/5, e/3].   % tasks, Name/Time
    [[c/2, e/3]].                % dependent tasks: chains
    2.                           % processors
    100.                         % time bound
    [3/3, 0/5].                  % classes, Bound/ClassTime
    (a, c)                       % A ends before B starts
    (b, d)
    ```

    A chain lists tasks of the task list, with the same times, that run
    back to back on one processor: the listing schedules it as one task
    whose time is the sum of theirs and writes its tasks back apart into
    allocate.pro.  The classes give the times the search plans with: a
    task (or chain) of time T gets the ClassTime of the first class
    whose Bound is at least T, where Bound 0 takes every time (see
    class_time/3); an empty list plans with the times themselves.  The
    time bound is the longest schedule, in class times, the search may
    return; 0 sets none.  How bestfirst/0 of library(proloop/bestfirst)
    uses them is described there.

    Every line holds at most one term: its full stop is optional, `%`
    starts a comment and blank lines are skipped.  Anything after the
    full stop but a comment is an error, not a second term silently
    dropped.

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
%!  read_schedule_in(+File, -Problem, -Processors, -Info) is det.
%
%   Reads a `schedule.in` file in the book's layout (see the module
%   header) into problem(Tasks, Precedences), the number of processors
%   and Info, the list [chains(Chains), time_bound(Bound),
%   classes(Classes)]: Chains holds the task names of every chain in
%   order, Bound the time bound and Classes the Bound/ClassTime pairs.
%   Problem has every task of the file on its own, with the time the
%   task list gives it, so that an allocation that lists the tasks of a
%   chain apart checks against it (check_allocation/3).  As the listing
%   schedules a chain as one task, Precedences hold a pair for each two
%   neighbours in a chain, and a pair that names a chain member applies
%   to the whole chain: a predecessor comes before its first task, a
%   successor after its last; a pair within one chain in chain order
%   says nothing new and is dropped.  Repeated pairs are kept once.
%   A line that is not one term, text after the full stop of a line, a
%   task that is not Name/Time with a non-negative integer time, a task
%   named twice, a chain member that is not a task or has another time
%   there, a task in two chains, a processor count outside
%   1..max_processors/1, a class that is not Bound/ClassTime, a task or
%   chain no class takes, a pair naming an unknown task, a task before
%   itself and a pair against the order of a chain raise a syntax error
%   naming the file and line; a cyclic precedence relation raises
%   domain_error(acyclic_precedence, Cycle).

read_schedule_in(File, Problem, Processors) :-
    read_schedule_in(File, Problem, Processors, _).

read_schedule_in(File, Problem, Processors, Info) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    file_lines(Path, utf8, Lines0),
    convlist(content_line(Path), Lines0, Lines),
    (   Lines = [L1, L2, L3, L4, L5|PairLines]
    ->  true
    ;   last_line_number(Lines0, LastNo),
        file_error(Path, LastNo, missing_header_lines)
    ),
    book_tasks(Path, L1, Tasks),
    book_chains(Path, L2, Tasks, Chains),
    header_term(Path, L3, processors, Processors),
    header_term(Path, L4, time_bound, Bound),
    book_classes(Path, L5, Tasks, Chains, Classes),
    foldl(pair_prec(Path, Tasks, Chains), PairLines, Precs0, ChainPrecs),
    foldl(chain_precs, Chains, ChainPrecs, []),
    list_to_set(Precs0, Precs),
    Problem0 = problem(Tasks, Precs),
    in_file(read_schedule_in/4, Path, problem_graph(Problem0, _)),
    Problem = Problem0,
    Info = [chains(Chains), time_bound(Bound), classes(Classes)].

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

header_ok(processors, P) :-
    integer(P),
    max_processors(Max),
    between(1, Max, P).
header_ok(time_bound, B) :-
    integer(B),
    B >= 0.
header_ok(task_list, L) :-
    is_list(L).
header_ok(dependent_tasks, L) :-
    is_list(L).
header_ok(task_classes, L) :-
    is_list(L).

%   The task list: Name/Time entries, each name once.

book_tasks(File, No-List, Tasks) :-
    header_term(File, No-List, task_list, List),
    maplist(book_task(File, No), List, Tasks),
    findall(Name, member(task(Name, _), Tasks), Names),
    msort(Names, Sorted),
    (   append(_, [Name, Name|_], Sorted)
    ->  file_error(File, No, duplicate_task(Name))
    ;   true
    ).

book_task(File, No, Entry, task(Name, Time)) :-
    (   timed_name(Entry, Name, Time)
    ->  true
    ;   file_error(File, No, expected(task, Entry))
    ).

timed_name(Name/Time, Name, Time) :-
    integer(Time),
    Time >= 0.

%   The dependent tasks: chains of tasks from the task list, each with
%   the time the task list gives it, no task in two chains.  Chains are
%   returned as lists of names.

book_chains(File, No-List, Tasks, Chains) :-
    header_term(File, No-List, dependent_tasks, List),
    maplist(book_chain(File, No, Tasks), List, Chains),
    append(Chains, Members),
    msort(Members, Sorted),
    (   append(_, [Name, Name|_], Sorted)
    ->  file_error(File, No, task_in_two_chains(Name))
    ;   true
    ).

book_chain(File, No, Tasks, Chain, Names) :-
    (   is_list(Chain), Chain \== []
    ->  maplist(chain_member(File, No, Tasks), Chain, Names)
    ;   file_error(File, No, expected(chain, Chain))
    ).

chain_member(File, No, Tasks, Entry, Name) :-
    (   timed_name(Entry, Name, Time)
    ->  true
    ;   file_error(File, No, expected(task, Entry))
    ),
    (   memberchk(task(Name, TaskTime), Tasks)
    ->  true
    ;   file_error(File, No, unknown_task(Name))
    ),
    (   Time =:= TaskTime
    ->  true
    ;   file_error(File, No, chain_time(Name, Time, TaskTime))
    ).

%   The classes, checked against what the search will classify: every
%   task outside the chains and every chain with the sum of its times.

book_classes(File, No-List, Tasks, Chains, List) :-
    header_term(File, No-List, task_classes, List),
    forall(member(Class, List),
           (   Class = Bound/ClassTime, integer(Bound), Bound >= 0,
               integer(ClassTime), ClassTime >= 0
           ->  true
           ;   file_error(File, No, task_class(Class))
           )),
    append(Chains, Chained),
    forall(( member(task(Name, Time), Tasks), \+ memberchk(Name, Chained) ),
           classified(File, No, List, task(Name), Time)),
    forall(member(Chain, Chains),
           ( chain_time(Tasks, Chain, Time),
             classified(File, No, List, chain(Chain), Time) )).

classified(File, No, Classes, Unit, Time) :-
    (   class_time(Classes, Time, _)
    ->  true
    ;   file_error(File, No, no_class(Unit, Time))
    ).

chain_time(Tasks, Chain, Time) :-
    foldl(add_task_time(Tasks), Chain, 0, Time).

add_task_time(Tasks, Name, T0, T) :-
    memberchk(task(Name, D), Tasks),
    T is T0 + D.

%!  class_time(+Classes, +Time, -ClassTime) is semidet.
%
%   ClassTime is the time the classes of a `schedule.in` file give a
%   task (or chain) of Time: the ClassTime of the first Bound/ClassTime
%   in Classes whose Bound is 0 or at least Time, as the listing
%   classifies.  An empty Classes leaves Time as it is; fails when no
%   class takes Time.

class_time(Classes, Time, ClassTime) :-
    must_be(list, Classes),
    must_be(nonneg, Time),
    (   Classes == []
    ->  ClassTime = Time
    ;   first_class(Classes, Time, ClassTime)
    ).

first_class([Bound/ClassTime0|Classes], Time, ClassTime) :-
    (   ( Bound =:= 0 ; Time =< Bound )
    ->  ClassTime = ClassTime0
    ;   first_class(Classes, Time, ClassTime)
    ).

%   pair_prec(+File, +Tasks, +Chains, +No-Term)// is one precedence
%   pair, lifted to the ends of the chains it names, or nothing for a
%   pair inside one chain in chain order.

pair_prec(File, Tasks, Chains, No-Term, Precs0, Precs) :-
    (   Term = (A, B)
    ->  true
    ;   file_error(File, No, expected(pair, Term))
    ),
    (   member(X, [A, B]), \+ memberchk(task(X, _), Tasks)
    ->  file_error(File, No, unknown_task(X))
    ;   A == B
    ->  file_error(File, No, self_precedence(A))
    ;   true
    ),
    (   member(Chain, Chains), memberchk(A, Chain), memberchk(B, Chain)
    ->  once(nth1(IA, Chain, A)),
        once(nth1(IB, Chain, B)),
        (   IA < IB
        ->  Precs0 = Precs
        ;   file_error(File, No, against_chain(A, B, Chain))
        )
    ;   chain_end(Chains, last, A, From),
        chain_end(Chains, first, B, To),
        Precs0 = [prec(From, To)|Precs]
    ).

chain_end(Chains, End, Name, Task) :-
    (   member(Chain, Chains), memberchk(Name, Chain)
    ->  (   End == first
        ->  Chain = [Task|_]
        ;   last(Chain, Task)
        )
    ;   Task = Name
    ).

chain_precs([_], Precs, Precs) :-
    !.
chain_precs([A, B|Chain], [prec(A, B)|Precs0], Precs) :-
    chain_precs([B|Chain], Precs0, Precs).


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
    [ 'expected five header lines: tasks, dependent tasks (chains), processors, \c
       time bound, classes' ].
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
    { expected_text(What, Text) },
    [ 'expected ~w, found ~q'-[Text, Value] ].
task_graph_reason(duplicate_task(Name)) -->
    [ 'task ~q is in the task list twice'-[Name] ].
task_graph_reason(chain_time(Name, Time, TaskTime)) -->
    [ 'task ~q has time ~d in its chain but ~d in the task list'-
      [Name, Time, TaskTime] ].
task_graph_reason(task_in_two_chains(Name)) -->
    [ 'task ~q is in more than one chain, or twice in one'-[Name] ].
task_graph_reason(task_class(Class)) -->
    [ 'a class is Bound/ClassTime with non-negative integers, found ~q'-[Class] ].
task_graph_reason(no_class(Unit, Time)) -->
    { unit_text(Unit, Text) },
    [ '~w of time ~d is in no class (a class 0/ClassTime takes every time)'-
      [Text, Time] ].
task_graph_reason(unknown_task(Name)) -->
    [ 'unknown task ~q'-[Name] ].
task_graph_reason(self_precedence(Name)) -->
    [ 'task ~q cannot come before itself'-[Name] ].
task_graph_reason(against_chain(A, B, Chain)) -->
    [ 'the pair (~q, ~q) runs against the order of the chain ~q'-[A, B, Chain] ].

expected_text(task_list, 'the task list [Name/Time, ...]').
expected_text(task, 'a task Name/Time with a non-negative integer time').
expected_text(dependent_tasks, 'the dependent tasks, a list of chains [[Name/Time, ...], ...]').
expected_text(chain, 'a chain, a non-empty list [Name/Time, ...]').
expected_text(time_bound, 'the time bound, a non-negative integer').
expected_text(task_classes, 'the classes [Bound/ClassTime, ...]').
expected_text(pair, 'a precedence pair (A, B)').

unit_text(task(Name), Text) :-
    format(atom(Text), 'task ~q', [Name]).
unit_text(chain(Names), Text) :-
    format(atom(Text), 'the chain ~q', [Names]).
