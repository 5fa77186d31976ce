:- module(test_task_graph, []).
:- use_module(library(plunit)).
:- use_module(lib/text_files).
:- use_module(library(filesex)).
:- use_module(library(lists)).
:- use_module(library(proloop/task_graph)).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../data/stg', Data),
   retractall(user:file_search_path(stg_data, _)),
   assertz(user:file_search_path(stg_data, Data)).

stg(Name, Path) :-
    absolute_file_name(stg_data(Name), Path, [access(read)]).


contains(Text, Part) :-
    sub_string(Text, _, _, _, Part),
    !.

error_text(Error, Text) :-
    phrase(prolog:translate_message(Error), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

stg_error(Lines, Line, Reason, Text) :-
    with_lines_file(Lines, Path,
              catch(( read_stg(Path, _), E = no_error ), E, true)),
    E = error(syntax_error(task_graph(Reason)), file(File, Line, _, _)),
    File == Path,
    error_text(E, Text).

:- begin_tests(read_stg).

test(robot) :-
    stg('robot.stg', File),
    read_stg(File, problem(Tasks, Precs)),
    length(Tasks, 88),
    length(Precs, 131),
    \+ memberchk(task(0, _), Tasks),
    \+ memberchk(task(89, _), Tasks),
    aggregate_all(sum(T), member(task(_, T), Tasks), 2483).

test(random_50) :-
    stg('50/rand0000.stg', File),
    read_stg(File, problem(Tasks, _)),
    findall(I, member(task(I, _), Tasks), Ids),
    numlist(1, 50, Ids).

test(good_small) :-
    with_lines_file([ "2", "0 0 0", "1 5 1 0", "2 3 1 1", "3 0 1 2", "# info" ], Path,
              read_stg(Path, P)),
    P == problem([task(1, 5), task(2, 3)], [prec(1, 2)]).

test(not_an_integer) :-
    stg_error([ "2", "0 0 0", "1 x 1 0", "2 3 1 1", "3 0 1 2" ], 3,
              not_an_integer("x"), Text),
    contains(Text, ":3: "),
    contains(Text, "not an integer").

test(predecessor_count) :-
    stg_error([ "2", "0 0 0", "1 5 1 0", "2 3 2 1", "3 0 1 2" ], 4,
              predecessor_count(2, 1), _).

test(unknown_predecessor) :-
    stg_error([ "2", "0 0 0", "1 5 1 7", "2 3 1 1", "3 0 1 2" ], 3,
              predecessor(7), _).

test(wrong_id) :-
    stg_error([ "2", "0 0 0", "2 5 1 0", "2 3 1 1", "3 0 1 2" ], 3,
              task_id(1, 2), _).

test(missing_lines) :-
    stg_error([ "3", "0 0 0", "1 5 1 0", "2 3 1 1" ], 4,
              missing_task_lines(5, 3), Text),
    contains(Text, "expected 5 task lines").

test(dummy_time) :-
    stg_error([ "1", "0 4 0", "1 5 1 0", "2 0 1 1" ], 2, dummy_time(0, 4), _).

test(empty) :-
    stg_error([ "# nothing" ], 1, empty_file, _).

%   Predecessors have smaller ids, so a cycle cannot be written: the
%   first predecessor that breaks the rule is the error.
test(cycle) :-
    stg_error([ "3", "0 0 0", "1 5 2 0 3", "2 3 1 1", "3 2 1 2", "4 0 1 3" ], 3,
              later_predecessor(1, 3), Text),
    contains(Text, "does not come before").

test(later_predecessor) :-
    stg_error([ "3", "0 0 0", "1 5 1 0", "2 3 1 3", "3 2 1 0", "4 0 2 1 2" ], 4,
              later_predecessor(2, 3), _).

test(duplicate_predecessor) :-
    stg_error([ "2", "0 0 0", "1 5 1 0", "2 3 2 1 1", "3 0 1 2" ], 4,
              duplicate_predecessor(1), _).

%   Prolog number syntax is not the format's: only decimal digits.
test(prolog_number_syntax, forall(member(Field, ["0x10", "0'a", "1_000", "+5", "5.0", "1e3"]))) :-
    format(string(Line), "1 ~w 1 0", [Field]),
    stg_error([ "2", "0 0 0", Line, "2 3 1 1", "3 0 1 2" ], 3,
              not_an_integer(Field), Text),
    contains(Text, ":3: ").

test(nul_after_field) :-
    stg_error([ "2", "0 0 0", "1 5 1 0\x0\garbage", "2 3 1 1", "3 0 1 2" ], 3,
              not_an_integer("0\x0\garbage"), _).

test(nul_field) :-
    stg_error([ "2", "0 0 0", "1 5 1 \x0\ 0", "2 3 1 1", "3 0 1 2" ], 3,
              not_an_integer("\x0\"), _).

test(non_ascii_field) :-
    stg_error([ "2", "0 0 0", "1 5 1 0", "2 3 1 1", "3 0 1 2\u00b2" ], 5,
              not_an_integer(_), _).

test(header_extra_field) :-
    stg_error([ "2 7", "0 0 0", "1 5 1 0", "2 3 1 1", "3 0 1 2" ], 1,
              expected(task_count), _).

test(crlf_lines) :-
    with_lines_file([ "2\r", "0 0 0\r", "1 5 1 0\r", "2 3 1 1\r", "3 0 1 2\r" ], Path,
              read_stg(Path, P)),
    P == problem([task(1, 5), task(2, 3)], [prec(1, 2)]).

test(all_data_files) :-
    absolute_file_name(stg_data(.), Dir, [file_type(directory)]),
    findall(F, directory_member(Dir, F, [recursive(true), extensions([stg])]), Files),
    length(Files, Count),
    assertion(Count >= 90),
    forall(member(F, Files), read_stg(F, _)).

test(cycle_message) :-
    catch(problem_graph(problem([task(a, 1), task(b, 1), task(c, 1)],
                                [prec(a, b), prec(b, c), prec(c, a)]), _),
          E, true),
    E = error(domain_error(acyclic_precedence, [a, b, c, a]), _),
    error_text(E, Text),
    contains(Text, "a -> b -> c -> a").

%   The first task is only downstream of the cycle: the cycle is still
%   found, without it.
test(cycle_behind) :-
    catch(problem_graph(problem([task(x, 1), task(a, 1), task(b, 1), task(c, 1)],
                                [prec(a, b), prec(b, c), prec(c, a), prec(c, x)]), _),
          E, true),
    E = error(domain_error(acyclic_precedence, Cycle), _),
    Cycle == [c, a, b, c].

:- end_tests(read_stg).

:- begin_tests(problem_graph).

test(topological_renumbering) :-
    problem_graph(problem([task(c, 1), task(b, 2), task(a, 3)],
                          [prec(a, b), prec(b, c)]), G),
    findall(N, graph_task(G, _, N, _), Names),
    Names == [a, b, c].

test(duplicate, [error(permission_error(create, task, a))]) :-
    problem_graph(problem([task(a, 1), task(a, 2)], []), _).

test(unknown_task, [error(existence_error(task, z))]) :-
    problem_graph(problem([task(a, 1)], [prec(a, z)]), _).

test(negative_time, [error(type_error(nonneg, -1))]) :-
    problem_graph(problem([task(a, -1)], []), _).

test(bad_task, [error(type_error(task, foo))]) :-
    problem_graph(problem([foo], []), _).

:- end_tests(problem_graph).

:- begin_tests(read_schedule_in).

schedule_in([ "% the book's layout",
              "[a, b, c, d].",
              "[c, d].",
              "2.",
              "100.",
              "[10-[a, b], 25-[c], 5-[d]].",
              "(a, c)",
              "(b, c).",
              "",
              "(c, d)" ]).

test(read) :-
    schedule_in(Lines),
    with_lines_file(Lines, Path, read_schedule_in(Path, Problem, P)),
    P == 2,
    Problem == problem([task(a, 10), task(b, 10), task(c, 25), task(d, 5)],
                       [prec(a, c), prec(b, c), prec(c, d)]).

in_error(Lines, Line, Reason) :-
    with_lines_file(Lines, Path,
                    catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    E = error(syntax_error(task_graph(Reason)), file(Path, Line, _, _)).

test(unknown_task_in_pair) :-
    schedule_in(L0),
    append(L0, ["(d, e)"], Lines),
    in_error(Lines, 11, unknown_task(e)).

test(task_without_class) :-
    schedule_in(L0),
    nth1(6, L0, _, Rest),
    nth1(6, Lines, "[10-[a, b], 25-[c]].", Rest),
    in_error(Lines, 6, no_class(d)).

test(dependent_mismatch) :-
    schedule_in(L0),
    nth1(3, L0, _, Rest),
    nth1(3, Lines, "[c].", Rest),
    in_error(Lines, 3, dependent_tasks([c], [c, d])).

test(bad_processors) :-
    schedule_in(L0),
    nth1(4, L0, _, Rest),
    nth1(4, Lines, "two.", Rest),
    in_error(Lines, 4, expected(processors, two)).

test(short) :-
    in_error([ "[a].", "[]." ], 2, missing_header_lines).

test(comments_and_full_stops) :-
    with_lines_file([ "[a, b]. % tasks", "[b].", "% the processors:", "2 % no full stop",
                      "0.", "[1-[a, b]].", "(a, b) % one pair" ], Path,
                    read_schedule_in(Path, Problem, 2)),
    Problem == problem([task(a, 1), task(b, 1)], [prec(a, b)]).

test(text_after_full_stop) :-
    schedule_in(L0),
    nth1(4, L0, _, Rest),
    nth1(4, Lines, "2. garbage here (", Rest),
    in_error(Lines, 4, text_after_full_stop("garbage here (")).

test(second_pair_on_a_line) :-
    schedule_in(L0),
    nth1(7, L0, _, Rest),
    nth1(7, Lines, "(a, c). (b, d)", Rest),
    in_error(Lines, 7, text_after_full_stop("(b, d)")).

test(two_terms_without_full_stop) :-
    schedule_in(L0),
    nth1(7, L0, _, Rest),
    nth1(7, Lines, "(a, c) (b, d)", Rest),
    in_error(Lines, 7, not_a_term("(a, c) (b, d)")).

test(absurd_processors) :-
    schedule_in(L0),
    nth1(4, L0, _, Rest),
    nth1(4, Lines, "1000000000000000000000000000000.", Rest),
    P is 10^30,
    in_error(Lines, 4, expected(processors, P)).

test(nul_byte) :-
    schedule_in(L0),
    nth1(2, L0, _, Rest),
    nth1(2, Lines, "[a, b\x0\, c, d].", Rest),
    in_error(Lines, 2, not_a_term(_)).

test(cycle) :-
    with_lines_file([ "[a, b].", "[a, b].", "1.", "0.", "[1-[a, b]].", "(a, b)", "(b, a)" ],
              Path, catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    E = error(domain_error(acyclic_precedence, Cycle), _),
    memberchk(Cycle, [[a, b, a], [b, a, b]]).

:- end_tests(read_schedule_in).
