:- module(bench_report,
          [ best_time/3,                % :Goal, +Runs, -Seconds
            write_text_file/2,          % +File, +Text
            svg_bar_chart/3,            % +File, +Title, +Bars
            svg_bar_chart/4             % +File, +Title, +Bars, +Scale
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(filesex)).

/** <module> Measuring and reporting for the benchmarks in bench/

Each benchmark measures its cases side by side in one run, prints a
table, and writes its figures under out/bench/.
*/

:- meta_predicate best_time(0, +, -).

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

%!  write_text_file(+File, +Text) is det.
%
%   Writes Text to File, creating its directory.

write_text_file(File, Text) :-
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
    length(Bars, N),
    Height is 60 + N*34,
    maplist([bar(_, V, _, _), V]>>true, Bars, Values),
    max_list(Values, Max),
    (   Scale == log
    ->  AxisMax is 10**ceiling(log10(max(10, Max)))
    ;   AxisMax is max(Max, 1.0e-9)
    ),
    file_directory_name(File, Dir),
    make_directory_path(Dir),
    setup_call_cleanup(
        open(File, write, Out),
        ( format(Out, '<svg xmlns="http://www.w3.org/2000/svg" width="820" height="~d" font-family="sans-serif" font-size="13">~n', [Height]),
          format(Out, '<rect width="100%" height="100%" fill="white"/>~n', []),
          format(Out, '<text x="10" y="22" font-size="15" font-weight="bold">~w (~w scale)</text>~n', [Title, Scale]),
          foldl(svg_bar(Out, Scale, AxisMax), Bars, 0, _),
          format(Out, '</svg>~n', [])
        ),
        close(Out)).

svg_bar(Out, Scale, AxisMax, bar(Label, Value, Unit, Colour), I, I1) :-
    I1 is I + 1,
    Y is 40 + I*34,
    (   Scale == log
    ->  Width is max(2, 400 * log10(max(1, Value)) / log10(AxisMax))
    ;   Width is max(2, 400 * Value / AxisMax)
    ),
    TextY is Y + 17,
    format(Out, '<text x="10" y="~d">~w</text>~n', [TextY, Label]),
    format(Out, '<rect x="300" y="~d" width="~1f" height="24" fill="~w"/>~n', [Y, Width, Colour]),
    LabelX is 306 + Width,
    figure(Value, Figure),
    format(Out, '<text x="~1f" y="~d">~w ~w</text>~n', [LabelX, TextY, Figure, Unit]).

figure(Value, Figure) :-
    (   Value >= 100 -> format(atom(Figure), '~0f', [Value])
    ;   Value >= 1   -> format(atom(Figure), '~1f', [Value])
    ;   format(atom(Figure), '~3f', [Value])
    ).
