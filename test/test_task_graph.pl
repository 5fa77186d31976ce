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

%   The input part of the App. A listing reads schedule.in with scan/1,
%   one line a term: the tasks, the dependent tasks, the processors,
%   the time bound and the classes; then scan_prdcs asserts one
%   precedence pair per line until the end of the file.

schedule_in([ "[a/4, b/3, c/2, d/5, e/3].",
              "[[c/2, e/3]].",
              "2.",
              "100.",
              "[3/3, 0/5].",
              "(a, c)",
              "(b, d)" ]).

replaced(No, Line, Lines) :-
    schedule_in(L0),
    nth1(No, L0, _, Rest),
    nth1(No, Lines, Line, Rest).

in_error(Lines, Line, Reason) :-
    with_lines_file(Lines, Path,
                    catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    E = error(syntax_error(task_graph(Reason)), file(File, Line, _, _)),
    File == Path.

test(listing_scan_five_header_lines) :-
    schedule_in(Lines),
    with_lines_file(Lines, Path, read_schedule_in(Path, Problem, P, Info)),
    P == 2,
    Problem == problem([task(a, 4), task(b, 3), task(c, 2), task(d, 5), task(e, 3)],
                       [prec(a, c), prec(b, d), prec(c, e)]),
    Info == [chains([[c, e]]), time_bound(100), classes([3/3, 0/5])].

test(listing_scan_three_arguments) :-
    schedule_in(Lines),
    with_lines_file(Lines, Path, read_schedule_in(Path, problem(Tasks, _), 2)),
    length(Tasks, 5).

%   unpack/5 replaces a chain by one task named after its last member:
%   a pair naming a member holds for the whole chain.
test(listing_unpack_pairs_hold_for_the_chain) :-
    with_lines_file([ "[a/1, c/2, e/3, x/1].", "[[c/2, e/3]].", "1.", "0.", "[].",
                      "(a, e)", "(c, x)", "(c, e)", "(a, c)" ],
                    Path, read_schedule_in(Path, problem(_, Precs), 1)),
    Precs == [prec(a, c), prec(e, x), prec(c, e)].

test(listing_unpack_pair_against_the_chain) :-
    schedule_in(L0),
    append(L0, ["(e, c)"], Lines),
    in_error(Lines, 8, against_chain(e, c, [c, e])).

%   tot_dep_time/4 sums the times of a chain as written there; they must
%   be the task list's.
test(listing_tot_dep_time_chain_time) :-
    replaced(2, "[[c/2, e/4]].", Lines),
    in_error(Lines, 2, chain_time(e, 4, 3)).

test(listing_unpack_task_in_two_chains) :-
    replaced(2, "[[c/2, e/3], [a/4, e/3]].", Lines),
    in_error(Lines, 2, task_in_two_chains(e)).

test(listing_unpack_unknown_chain_task) :-
    replaced(2, "[[c/2, z/3]].", Lines),
    in_error(Lines, 2, unknown_task(z)).

test(listing_unpack_empty_chain) :-
    replaced(2, "[[c/2, e/3], []].", Lines),
    in_error(Lines, 2, expected(chain, [])).

%   classify/4 runs after unpack/5, so a chain is classified by the sum
%   of its times: c and e would each fall under 3/3, the chain of 5 not.
test(listing_classify_chain_by_its_sum) :-
    with_lines_file([ "[a/3, c/2, e/3].", "[[c/2, e/3]].", "1.", "0.", "[3/3].",
                      "(a, c)" ], Path,
                    catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    E = error(syntax_error(task_graph(no_class(chain([c, e]), 5))), file(Path, 5, _, _)).

test(listing_convert_no_class) :-
    replaced(5, "[3/3, 4/4].", Lines),
    in_error(Lines, 5, no_class(task(d), 5)).

test(listing_convert_bad_class) :-
    replaced(5, "[3/3, 0-5].", Lines),
    in_error(Lines, 5, task_class(0-5)).

%   convert/3: the first class with T =< Bound, or with Bound 0, gives
%   the class time; classify/4 with no classes keeps the times.
test(listing_convert_first_class,
     forall(member(Classes-Time-ClassTime,
                   [ [3/3, 0/5]-3-3, [3/3, 0/5]-4-5, [3/3, 0/5]-0-3,
                     [0/5, 3/3]-1-5, [2/2, 4/4, 0/6]-4-4, []-7-7 ]))) :-
    class_time(Classes, Time, ClassTime).

test(listing_convert_fails_without_class, [fail]) :-
    class_time([3/3, 4/4], 5, _).

test(listing_scan_task_without_time) :-
    replaced(1, "[a, b, c, d, e].", Lines),
    in_error(Lines, 1, expected(task, a)).

test(duplicate_task) :-
    replaced(1, "[a/4, b/3, c/2, d/5, e/3, a/1].", Lines),
    in_error(Lines, 1, duplicate_task(a)).

test(negative_task_time) :-
    replaced(1, "[a/4, b/ -3, c/2, d/5, e/3].", Lines),
    in_error(Lines, 1, expected(task, b/ -3)).

test(bad_time_bound) :-
    replaced(4, "-1.", Lines),
    in_error(Lines, 4, expected(time_bound, -1)).

test(bad_processors) :-
    replaced(3, "two.", Lines),
    in_error(Lines, 3, expected(processors, two)).

test(absurd_processors) :-
    replaced(3, "1000000000000000000000000000000.", Lines),
    P is 10^30,
    in_error(Lines, 3, expected(processors, P)).

%   assert_precs aborts on an entry that is not a pair ("Input file
%   format error"); here it is an error naming the line.
test(listing_assert_precs_not_a_pair) :-
    schedule_in(L0),
    append(L0, ["[a, b]"], Lines),
    in_error(Lines, 8, expected(pair, [a, b])).

test(unknown_task_in_pair) :-
    schedule_in(L0),
    append(L0, ["(d, z)"], Lines),
    in_error(Lines, 8, unknown_task(z)).

test(self_precedence) :-
    schedule_in(L0),
    append(L0, ["(d, d)"], Lines),
    in_error(Lines, 8, self_precedence(d)).

test(short) :-
    in_error([ "[a/1].", "[]." ], 2, missing_header_lines).

test(comments_and_full_stops) :-
    with_lines_file([ "[a/1, b/1]. % tasks", "[].", "% the processors:", "2 % no full stop",
                      "0.", "[].", "", "(a, b) % one pair" ], Path,
                    read_schedule_in(Path, Problem, 2)),
    Problem == problem([task(a, 1), task(b, 1)], [prec(a, b)]).

test(text_after_full_stop) :-
    replaced(3, "2. garbage here (", Lines),
    in_error(Lines, 3, text_after_full_stop("garbage here (")).

test(second_pair_on_a_line) :-
    replaced(6, "(a, c). (b, d)", Lines),
    in_error(Lines, 6, text_after_full_stop("(b, d)")).

test(two_terms_without_full_stop) :-
    replaced(6, "(a, c) (b, d)", Lines),
    in_error(Lines, 6, not_a_term("(a, c) (b, d)")).

test(nul_byte) :-
    replaced(1, "[a/4, b/3\x0\, c/2, d/5, e/3].", Lines),
    in_error(Lines, 1, not_a_term(_)).

test(error_text) :-
    replaced(5, "[3/3].", Lines),
    with_lines_file(Lines, Path,
                    catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    error_text(E, Text),
    format(string(Where), "~w:5: ", [Path]),
    contains(Text, Where),
    contains(Text, "task a of time 4 is in no class").

%   The chain's order and the pairs lifted to its ends can close a
%   cycle that no single pair shows.
test(cycle_through_a_chain) :-
    with_lines_file([ "[c/2, e/3, x/1].", "[[c/2, e/3]].", "1.", "0.", "[].",
                      "(e, x)", "(x, c)" ],
              Path, catch(( read_schedule_in(Path, _, _), E = no_error ), E, true)),
    E = error(domain_error(acyclic_precedence, Cycle), context(_, File)),
    File == Path,
    msort(Cycle, Sorted),
    memberchk(Sorted, [[c, c, e, x], [c, e, e, x], [c, e, x, x]]).

:- end_tests(read_schedule_in).
