:- module(bench_report,
          [ best_time/3,                % :Goal, +Runs, -Seconds
            print_report/2,             % +File, :Goal
            svg_bar_chart/3,            % +File, +Title, +Bars
            svg_bar_chart/4             % +File, +Title, +Bars, +Scale
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(filesex)).
:- use_module(library(proloop/svg)).

/** <module> Measuring and reporting for the benchmarks in bench/

Each benchmark measures its cases side by side in one run, prints its
tables and keeps them in a text file (print_report/2), and draws its
figures as SVG under out/bench/.
*/

:- meta_predicate
    best_time(0, +, -),
    print_report(+, 0).

%!  best_time(:Goal, +Runs, -Seconds) is det.
%
%   Seconds is the shortest wall time of Runs runs of Goal, each after a
%   garbage collection; Goal's bindings are discarded.  The shortest run
%   is the one least disturbed by the rest of the machine.

best_time(Goal, Runs, Seconds) :-
    numlist(1, Runs, Rs),
    maplist(time_once(Goal), Rs, Times),
    min_list(Times, Seconds).

time_once(Goal, _, Seconds) :-
    garbage_collect,
    get_time(T0),
    \+ \+ call(Goal),
    get_time(T1),
    Seconds is T1 - T0.

%!  print_report(+File, :Goal) is det.
%
%   Prints what Goal writes to current_output, the tables of a
%   benchmark, and writes the same text to File, creating its directory:
%   the file of a run then holds exactly what the run showed.

print_report(File, Goal) :-
    must_be(atomic, File),
    with_output_to(string(Text), Goal),
    write(Text),
    file_directory_name(File, Dir),
    make_directory_path(Dir),
    setup_call_cleanup(open(File, write, Out),
                       write(Out, Text),
                       close(Out)).

%!  svg_bar_chart(+File, +Title, +Bars) is det.
%
%   Writes a horizontal bar chart on a logarithmic axis to File.  Bars is
%   a list of bar(Label, Value, Unit, Colour); the figures of a benchmark
%   often span orders of magnitude, hence the logarithmic axis.

svg_bar_chart(File, Title, Bars) :-
    svg_bar_chart(File, Title, Bars, log).

%!  svg_bar_chart(+File, +Title, +Bars, +Scale) is det.
%
%   As svg_bar_chart/3 on a `log` or `linear` Scale; figures of one
%   order of magnitude compare better on a linear one.

svg_bar_chart(File, Title, Bars, Scale) :-
    must_be(oneof([log, linear]), Scale),
    must_be(list, Bars),
    length(Bars, N),
    Height is 60 + N*34,
    maplist([bar(_, V, _, _), V]>>true, Bars, Values),
    max_list(Values, Max),
    (   Scale == log
    ->  AxisMax is 10**ceiling(log10(max(10, Max)))
    ;   AxisMax is max(Max, 1.0e-9)
    ),
    format(atom(Heading), '~w (~w scale)', [Title, Scale]),
    svg_file(File, [width=820, height=Height, 'font-family'='sans-serif', 'font-size'=13],
             bar_chart(Heading, Scale, AxisMax, Bars)).

bar_chart(Heading, Scale, AxisMax, Bars, Out) :-
    svg_element(Out, rect, [width='100%', height='100%', fill=white]),
    svg_element(Out, text, [x=10, y=22, 'font-size'=15, 'font-weight'=bold], [Heading]),
    foldl(svg_bar(Out, Scale, AxisMax), Bars, 0, _).

svg_bar(Out, Scale, AxisMax, bar(Label, Value, Unit, Colour), I, I1) :-
    I1 is I + 1,
    Y is 40 + I*34,
    (   Scale == log
    ->  Width is max(2, 400 * log10(max(1, Value)) / log10(AxisMax))
    ;   Width is max(2, 400 * Value / AxisMax)
    ),
    TextY is Y + 17,
    svg_element(Out, text, [x=10, y=TextY], [Label]),
    svg_element(Out, rect, [x=300, y=Y, width=Width, height=24, fill=Colour]),
    LabelX is 306 + Width,
    figure(Value, Figure),
    format(atom(Text), '~w ~w', [Figure, Unit]),
    svg_element(Out, text, [x=LabelX, y=TextY], [Text]).

figure(Value, Figure) :-
    (   Value >= 100 -> format(atom(Figure), '~0f', [Value])
    ;   Value >= 1   -> format(atom(Figure), '~1f', [Value])
    ;   format(atom(Figure), '~3f', [Value])
    ).
