:- module(test_gantt, []).
:- use_module(library(plunit)).
:- use_module(lib/text_files).
:- use_module(library(lists)).
:- use_module(library(readutil)).
:- use_module(library(sgml)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/gantt)).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../data/stg', Data),
   retractall(user:file_search_path(stg_data, _)),
   assertz(user:file_search_path(stg_data, Data)).

small(problem([task(a, 4), task(b, 3), task(c, 2), task(d, 5)],
              [prec(a, c), prec(b, c), prec(b, d)])).

contains(Text, Part) :-
    sub_string(Text, _, _, _, Part),
    !.

with_tmp_file(Ext, Path, Goal) :-
    setup_call_cleanup(
        tmp_file_stream(Path, Out, [extension(Ext)]),
        ( close(Out), Goal ),
        ( exists_file(Path) -> delete_file(Path) ; true )).

%   svg_text(+Schedule, -Svg) writes Schedule as SVG and checks that the
%   file is well-formed XML with an svg root.

svg_text(Schedule, Svg) :-
    with_tmp_file(svg, File,
                  ( gantt_svg(Schedule, File),
                    load_xml(File, [element(svg, _, _)], [max_errors(0)]),
                    read_file_to_string(File, Svg, []) )).

%   A chart costs in proportion to its width, not to the schedule's
%   length: an inference limit, not a clock, bounds these goals.

bounded(Goal) :-
    call_with_inference_limit(Goal, 10_000_000, Result),
    Result \== inference_limit_exceeded.

chart_text(Schedule, Options, Text) :-
    bounded(with_output_to(string(Text), gantt(Schedule, Options))).


:- begin_tests(gantt).

test(terminal) :-
    small(P),
    schedule(P, 2, S, [algorithm(exact)]),
    with_output_to(string(Text), gantt(S, [width(60)])),
    split_string(Text, "\n", "", Lines0),
    exclude(==(""), Lines0, Lines),
    length(Lines, 5),
    Lines = [Header, Row1, Row2, Ruler, Labels],
    contains(Header, "Length 8 (optimal, lower bound 8) on 2 processors"),
    sub_string(Row1, 0, _, _, "P1"),
    sub_string(Row2, 0, _, _, "P2"),
    contains(Text, "|a"), contains(Text, "|b"),
    contains(Text, "|c"), contains(Text, "|d"),
    contains(Row1, "idle 0"),
    contains(Ruler, "+---"),
    sub_string(Labels, _, _, 0, "8"),
    forall(member(L, Lines), ( string_length(L, Len), Len =< 60 + 8 )).

test(row_names) :-
    S = schedule(4, 4, optimal, [slot(x, 1, 0, 4), slot(y, 2, 0, 2)]),
    with_output_to(string(Text), gantt(S, [width(40), row_names([left_arm, right_arm])])),
    split_string(Text, "\n", "", [_, Row1, Row2|_]),
    sub_string(Row1, 0, _, _, "left_arm  |x"),
    sub_string(Row2, 0, _, _, "right_arm |y"),
    string_length(Row1, Length),
    assertion(Length =< 40).

test(row_names_too_few, [throws(error(domain_error(row_names_for(2), [one]), _))]) :-
    S = schedule(4, 4, optimal, [slot(x, 1, 0, 4), slot(y, 2, 0, 2)]),
    with_output_to(string(_), gantt(S, [row_names([one])])).

test(idle_shown) :-
    S = schedule(10, 8, feasible, [slot(x, 1, 0, 4), slot(y, 1, 6, 10), slot(z, 2, 0, 2)]),
    with_output_to(string(Text), gantt(S, [width(40)])),
    contains(Text, "idle 2"),
    contains(Text, "idle 8"),
    contains(Text, "..").

test(long_names_not_cut) :-
    S = schedule(2, 2, optimal, [slot(a_very_long_task_name, 1, 0, 1), slot(b, 1, 1, 2)]),
    with_output_to(string(Text), gantt(S, [width(30)])),
    \+ contains(Text, "a_very_long_task_name"),
    contains(Text, "~"),
    contains(Text, "|b").

test(unused_processors) :-
    S = schedule(2, 2, optimal, [slot(a, 1, 0, 2)]),
    with_output_to(string(Text), gantt(S, [width(30), processors(3)])),
    contains(Text, "on 3 processors"),
    contains(Text, "P3"),
    contains(Text, "idle 2").

test(bad_schedule, [error(type_error(schedule, foo))]) :-
    gantt(foo).

test(svg) :-
    small(P),
    schedule(P, 2, S, []),
    with_tmp_file(svg, File, ( gantt_svg(S, File), read_file_to_string(File, Svg, []) )),
    contains(Svg, "<svg"),
    contains(Svg, "</svg>"),
    forall(member(N, ["a", "b", "c", "d"]),
           ( format(string(Title), "<title>~w: ", [N]), contains(Svg, Title) )).

test(empty_schedule) :-
    schedule(problem([], []), 2, S, []),
    with_output_to(string(Text), gantt(S)),
    contains(Text, "Length 0 (optimal, lower bound 0)"),
    contains(Text, "No tasks"),
    svg_text(S, Svg),
    contains(Svg, "No tasks").

test(huge_length) :-
    L is 10^30,
    S = schedule(L, L, optimal, [slot(a, 1, 0, L)]),
    chart_text(S, [width(60)], Text),
    split_string(Text, "\n", "", [_, Row, _, Labels|_]),
    contains(Row, "|a"),
    contains(Row, "idle 0"),
    sub_string(Labels, _, _, 0, "1000000000000000000000000000000"),
    bounded(svg_text(S, Svg)),
    contains(Svg, "<title>a: 0-1000000000000000000000000000000</title>").

%   Beyond the range of floats the chart still places every slot.
test(length_beyond_floats) :-
    L is 10^400,
    H is L // 2,
    S = schedule(L, L, optimal, [slot(a, 1, 0, H), slot(b, 1, H, L)]),
    chart_text(S, [width(60)], Text),
    contains(Text, "|a"),
    contains(Text, "|b"),
    bounded(svg_text(S, _)).

bad_slot(slot(a, 0, 0, 2)).             % processor 0
bad_slot(slot(a, 1, 5, 2)).             % start after end
bad_slot(slot(a, 1, -3, 2)).            % negative start
bad_slot(slot(a, 1, 0, 3)).             % ends after the schedule
bad_slot(slot(a, 1025, 0, 2)).          % beyond max_processors/1

test(bad_slot_chart, [forall(bad_slot(Slot)), error(domain_error(slot, Slot))]) :-
    gantt(schedule(2, 2, optimal, [Slot]), [width(40)]).

test(bad_slot_svg, [forall(bad_slot(Slot)), error(domain_error(slot, Slot))]) :-
    with_tmp_file(svg, File, gantt_svg(schedule(2, 2, optimal, [Slot]), File)).

test(bad_slot_allocation, [forall(bad_slot(Slot)), error(domain_error(slot, Slot))]) :-
    with_tmp_file(pl, File, write_allocation(schedule(2, 2, optimal, [Slot]), File)).

test(slot_message) :-
    catch(( gantt(schedule(2, 2, optimal, [slot(a, 1, 5, 2)])), E = no_error ), E, true),
    phrase(prolog:translate_message(E), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)),
    contains(Text, "0 =< Start =< End"),
    contains(Text, "slot(a,1,5,2)").

test(overlapping_slots,
     [error(domain_error(disjoint_slots, [slot(a, 1, 0, 2), slot(b, 1, 1, 3)]))]) :-
    gantt(schedule(3, 3, optimal, [slot(b, 1, 1, 3), slot(a, 1, 0, 2)]), [width(40)]).

test(zero_time_slot_inside_another) :-
    S = schedule(4, 4, optimal, [slot(a, 1, 0, 4), slot(z, 1, 2, 2)]),
    chart_text(S, [width(40)], Text),
    contains(Text, "idle 0").

test(fractional_start, [error(type_error(integer, 0.5))]) :-
    gantt(schedule(2, 2, optimal, [slot(a, 1, 0.5, 2)])).

test(partial_slot, [error(instantiation_error)]) :-
    gantt(schedule(2, 2, optimal, [slot(a, 1, _, 2)])).

test(unbound_length, [error(instantiation_error)]) :-
    gantt(schedule(_, 0, optimal, [])).

test(negative_length, [error(type_error(nonneg, -5))]) :-
    gantt(schedule(-5, 0, optimal, [])).

test(bad_status, [error(domain_error(schedule_status, done))]) :-
    gantt(schedule(2, 2, done, [slot(a, 1, 0, 2)])).

test(absurd_processors, [error(domain_error(between(1, 1024), P))]) :-
    P is 10^30,
    gantt(schedule(2, 2, optimal, [slot(a, 1, 0, 2)]), [processors(P)]).

test(absurd_width, [error(domain_error(between(1, 1000), W))]) :-
    W is 10^30,
    gantt(schedule(2, 2, optimal, [slot(a, 1, 0, 2)]), [width(W)]).

test(svg_names_escaped) :-
    svg_text(schedule(2, 2, optimal, [slot('a<b&c', 1, 0, 2)]), Svg),
    contains(Svg, "<title>a&lt;b&amp;c: 0-2</title>").

test(svg_row_names) :-
    S = schedule(4, 4, optimal, [slot(x, 1, 0, 4), slot(y, 2, 0, 2)]),
    with_tmp_file(svg, File, ( gantt_svg(S, File, [row_names([left_arm, 'r<2>'])]),
                               read_file_to_string(File, Svg, []) )),
    contains(Svg, ">left_arm</text>"),
    contains(Svg, ">r&lt;2&gt;</text>").

:- end_tests(gantt).

:- begin_tests(allocation).

test(round_trip) :-
    absolute_file_name(stg_data('50/rand0000.stg'), Path, [access(read)]),
    read_stg(Path, P),
    schedule(P, 4, S, [time_limit(1)]),
    with_tmp_file(pl, File,
                  ( write_allocation(S, File),
                    read_allocation(File, Allocation) )),
    length(Allocation, 50),
    check_allocation(P, Allocation, S2),
    S2 = schedule(L2, _, _, _),
    S = schedule(L, _, _, _),
    L2 =< L.

test(round_trip_exact) :-
    small(P),
    schedule(P, 2, S, [algorithm(exact)]),
    with_tmp_file(pl, File,
                  ( write_allocation(S, File),
                    read_allocation(File, Allocation) )),
    check_allocation(P, Allocation, S2),
    S2 == S.

test(user_allocation) :-
    small(P),
    check_allocation(P, [at(b, 1), at(d, 1), at(a, 2), at(c, 2)], S),
    S == schedule(8, 8, optimal,
                  [slot(b, 1, 0, 3), slot(d, 1, 3, 8),
                   slot(a, 2, 0, 4), slot(c, 2, 4, 6)]).

test(user_allocation_waits) :-
    small(P),
    check_allocation(P, [at(a, 1), at(b, 1), at(d, 1), at(c, 2)], S),
    S = schedule(12, 8, feasible, Slots),
    memberchk(slot(c, 2, 7, 9), Slots).

test(unknown_task, [error(existence_error(task, zz))]) :-
    small(P),
    check_allocation(P, [at(a, 1), at(b, 1), at(c, 1), at(d, 1), at(zz, 1)], _).

test(twice, [error(permission_error(allocate, task, a))]) :-
    small(P),
    check_allocation(P, [at(a, 1), at(b, 1), at(c, 1), at(d, 1), at(a, 2)], _).

test(missing, [error(existence_error(allocation, d))]) :-
    small(P),
    check_allocation(P, [at(a, 1), at(b, 1), at(c, 1)], _).

test(bad_processor, [error(type_error(allocation, at(a, 0)))]) :-
    small(P),
    check_allocation(P, [at(a, 0), at(b, 1), at(c, 1), at(d, 1)], _).

test(deadlock) :-
    small(P),
    catch(check_allocation(P, [at(c, 1), at(a, 1), at(b, 2), at(d, 2)], _), E, true),
    E = error(domain_error(executable_allocation, Waits), _),
    Waits == [waits(c, 1, a)],
    phrase(prolog:translate_message(E), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)),
    contains(Text, "deadlocks").

test(read_error) :-
    with_lines_file(["at(a, 1).", "at(b, x)."], File,
               catch(( read_allocation(File, _), E = no_error ), E, true)),
    E = error(syntax_error(allocation(at(b, x))), file(_, 2, _, _)).

test(read_absurd_processor) :-
    with_lines_file(["at(a, 1).", "", "at(b, 1000000000000000000000000000000)."], File,
                    catch(( read_allocation(File, _), E = no_error ), E, true)),
    P is 10^30,
    E = error(syntax_error(allocation(at(b, P))), file(Path, 3, _, _)),
    Path == File.

%   The file is UTF-8 whatever the default encoding of the process.
test(read_utf8_names, [Allocation == [at('Greifer_ä', 1)]]) :-
    S = schedule(2, 2, optimal, [slot('Greifer_ä', 1, 0, 2)]),
    with_tmp_file(pl, File,
                  ( write_allocation(S, File),
                    current_prolog_flag(encoding, Encoding),
                    setup_call_cleanup(
                        set_prolog_flag(encoding, iso_latin_1),
                        read_allocation(File, Allocation),
                        set_prolog_flag(encoding, Encoding)) )).

test(empty_allocation) :-
    schedule(problem([], []), 2, S, []),
    with_tmp_file(pl, File,
                  ( write_allocation(S, File),
                    read_allocation(File, Allocation) )),
    Allocation == [],
    check_allocation(problem([], []), Allocation, S2),
    S2 == schedule(0, 0, optimal, []).

test(absurd_allocated_processor, [error(type_error(allocation, at(a, P)))]) :-
    P is 10^30,
    small(Problem),
    check_allocation(Problem, [at(a, P), at(b, 1), at(c, 1), at(d, 1)], _).

test(unbound_allocation, [error(instantiation_error)]) :-
    small(P),
    check_allocation(P, [_, at(b, 1), at(c, 1), at(d, 1)], _).

test(unbound_allocated_task, [error(instantiation_error)]) :-
    small(P),
    check_allocation(P, [at(_, 1), at(b, 1), at(c, 1), at(d, 1)], _).

test(unbound_allocated_processor, [error(instantiation_error)]) :-
    small(P),
    check_allocation(P, [at(a, _), at(b, 1), at(c, 1), at(d, 1)], _).

:- end_tests(allocation).

%   The chart of the App. A listing: gantt/2 picks the scale (gant/2
%   with mode 1 up to 34 time units, mode 0 up to 67), prepare/5 and
%   gant_text/1 put the names that do not fit their bars on the line
%   above, single_sched/3 and mode_put/5 draw the bars, ruler/4 the time
%   axis of each processor with `#` where a bar ends, gant_ruler/1 the
%   labels.

:- dynamic book_warning/1.

:- multifile user:message_hook/3.

user:message_hook(proloop_gantt(Message), warning, _) :-
    nb_current(test_gantt_capture, true),
    assertz(book_warning(Message)).

%   book_chart(+Schedule, +Options, -Lines, -Warnings): the lines the
%   book's chart prints and the warnings it gives, kept off the terminal.

book_chart(Schedule, Options, Lines, Warnings) :-
    retractall(book_warning(_)),
    setup_call_cleanup(
        b_setval(test_gantt_capture, true),
        chart_text(Schedule, [style(book)|Options], Text),
        b_setval(test_gantt_capture, false)),
    findall(W, retract(book_warning(W)), Warnings),
    split_string(Text, "\n", "", Lines0),
    once(append(Lines, [""], Lines0)).

book_example(schedule(9, 9, optimal,
                      [ slot(a, 1, 0, 4), slot(c, 1, 4, 6), slot(e, 1, 6, 9),
                        slot(b, 2, 0, 3), slot(d, 2, 4, 9) ])).

ruler(Marks, Line) :-
    length(Codes, 68),
    foldl(ruler_mark(Marks), Codes, 1, _),
    format(string(Line), "|~s> t", [Codes]).

ruler_mark(Marks, Code, Col, Next) :-
    (   memberchk(Col, Marks)
    ->  Code = 0'#
    ;   Code = 0'-
    ),
    Next is Col + 1.

:- begin_tests(gantt_book).

test(listing_gant_mode_1_two_columns_a_unit) :-
    book_example(S),
    book_chart(S, [], Lines, Warnings),
    Warnings == [],
    ruler([8, 12, 18], Ruler1),
    ruler([6, 8, 18], Ruler2),
    Lines == [ "Processor 1: a 0-4, c 4-6, e 6-9",
               "Processor 2: b 0-3, idle 3-4, d 4-9",
               "Schedule length 9",
               "",
               "Processors",
               "^",
               "|",
               "|---a---|-c-|--e--|",
               Ruler1,
               "|",
               "|--b--| |----d----|",
               Ruler2,
               "    2   4   6   8  10  12  14  16  18  20  22  24  26  28  30  32  34" ].

test(listing_gant_34_units_is_mode_1) :-
    book_chart(schedule(34, 34, optimal, [slot(a, 1, 0, 34)]), [], Lines, []),
    last(Lines, Labels),
    sub_string(Labels, _, _, 0, "32  34"),
    nth1(7, Lines, Bar),
    string_length(Bar, 69).

test(listing_gant_mode_0_one_column_a_unit) :-
    S = schedule(40, 40, optimal,
                 [slot(a, 1, 0, 40), slot(longer, 2, 10, 12), slot(x, 2, 12, 13),
                  slot(y, 2, 13, 14)]),
    book_chart(S, [], Lines, []),
    once(append(_, ["Processors", "^"|Rows], Lines)),
    ruler([40], Ruler1),
    ruler([10, 12, 13, 14], Ruler2),
    Rows == [ "|",
              "|-------------------a-------------------|",
              Ruler1,
              "|         longer x y",
              "|         |-|||",
              Ruler2,
              "    4   8  12  16  20  24  28  32  36  40  44  48  52  56  60  64  68" ].

%   prepare/5 keeps a name inside its bar when the bar has room for it
%   (Scale >= Len); gant_text/1 moves a name that would touch the one
%   before it to one column after it.
test(listing_prepare_names_above_their_bars) :-
    S = schedule(6, 6, optimal,
                 [slot(gripper, 1, 0, 1), slot(arm, 1, 1, 2), slot(vision, 1, 2, 6)]),
    book_chart(S, [], Lines, []),
    nth1(6, Lines, Above),
    nth1(7, Lines, Bar),
    Above == "|gripper arm",
    Bar == "|-|-|vision-|".

test(listing_gant_unused_processor_row) :-
    book_chart(schedule(2, 2, optimal, [slot(a, 1, 0, 2)]), [processors(2)], Lines, []),
    nth1(2, Lines, "Processor 2: no tasks"),
    ruler([], Empty),
    once(append(_, ["|", "|", Empty, _], Lines)).

test(listing_gantt_schedule_too_long) :-
    book_chart(schedule(68, 68, optimal, [slot(a, 1, 0, 68)]), [], Lines, Warnings),
    Warnings == [book_chart(length(68))],
    Lines == [ "Processor 1: a 0-68", "Schedule length 68" ].

test(listing_gantt_67_units_fit) :-
    book_chart(schedule(67, 67, optimal, [slot(a, 1, 0, 67)]), [], Lines, []),
    memberchk("Processors", Lines).

test(listing_gantt_too_many_processors) :-
    findall(slot(T, P, 0, 1), ( between(1, 5, P), atom_concat(t, P, T) ), Slots),
    book_chart(schedule(1, 1, optimal, Slots), [], Lines, Warnings),
    Warnings == [book_chart(processors(5))],
    length(Lines, 6),
    \+ memberchk("Processors", Lines).

test(book_chart_warning_text) :-
    message_to_codes(proloop_gantt(book_chart(length(70))), Text),
    contains(Text, "shorter than 68 time units, not 70").

test(book_style_empty_schedule) :-
    book_chart(schedule(0, 0, optimal, []), [], Lines, []),
    Lines == [ "Schedule length 0", "", "Processors", "^",
               "    2   4   6   8  10  12  14  16  18  20  22  24  26  28  30  32  34" ].

test(unknown_style, [error(domain_error(gantt_style, fancy))]) :-
    book_example(S),
    gantt(S, [style(fancy)]).

test(default_style_stays_the_default) :-
    book_example(S),
    with_output_to(string(Default), gantt(S, [width(60)])),
    with_output_to(string(Named), gantt(S, [width(60), style(default)])),
    with_output_to(string(Book), gantt(S, [width(60), style(book)])),
    Default == Named,
    Book \== Default,
    contains(Default, "Length 9 (optimal, lower bound 9) on 2 processors").

:- end_tests(gantt_book).

message_to_codes(Message, Text) :-
    phrase(prolog:message(Message), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).
