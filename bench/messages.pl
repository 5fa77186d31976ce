/*  Benchmark of PROLoop message passing: SEQ sends against plain calls,
    instance variables, and the class-depth and class-width variation.

    make bench        or        swipl -O -p library=prolog bench/messages.pl

    Every figure is the best of several runs of a failure-driven loop, in
    nanoseconds per operation, loop included; the empty loop is measured
    too, so the table also gives the cost net of the loop.  The sends are
    compiled as in any PROLoop program: the benchmark generates a program
    module with the classes and the loops and loads it like a file.  The
    targets are ratios of figures of one run.  Replacing a dynamic fact is
    measured with them: it is what a write would cost if instance
    variables were clauses, as they are not, for that reason.  Prints
    tables and writes out/bench/messages.txt and out/bench/messages.svg.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/svg)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(lib/bench_report).

:- initialization(main, main).

iterations(300000).
repetitions(7).
depths([1, 2, 4, 8, 16, 24, 32]).
widths([1, 2, 4, 8, 16, 32, 64, 128]).

main :-
    depths(Depths),
    widths(Widths),
    program_text(Depths, Widths, Text),
    setup_call_cleanup(open_string(Text, Stream),
                       load_files(bench_program, [stream(Stream), silent(true)]),
                       close(Stream)),
    iterations(N),
    repetitions(R),
    format("PROLoop messages: ~D iterations per run, best of ~d runs~n~n", [N, R]),
    maplist(depth_case, Depths, DepthCases),
    maplist(width_case, Widths, WidthCases),
    warm_up(DepthCases),
    warm_up(WidthCases),
    maplist(measure, [ case(loop, 'empty loop', loop_empty),
                       case(plain, 'plain predicate call', loop_plain),
                       case(seq, 'SEQ send, compiled', loop_send),
                       case(run_time, 'SEQ send, run-time message', loop_send_run_time),
                       case(list, 'SEQ send of a 2-message list', loop_send_list),
                       case(get_msg, 'get_val/2 message', loop_get_message),
                       case(set_msg, 'set_val/2 message', loop_set_message),
                       case(get_body, 'get_val/2 in a method body', loop_get_body),
                       case(set_body, 'set_val/2 in a method body', loop_set_body),
                       case(create, 'create + destroy an instance', loop_create),
                       case(replace, 'replace a dynamic fact', loop_replace_fact)
                     ], Basics),
    maplist(measure, DepthCases, DepthResults),
    maplist(measure, WidthCases, WidthResults),
    print_report('out/bench/messages.txt', report(Basics, DepthResults, WidthResults)),
    svg_chart('out/bench/messages.svg', Basics, DepthResults, WidthResults),
    format("~nWrote out/bench/messages.txt and out/bench/messages.svg~n").

depth_case(Depth, case(depth(Depth), Label, Loop)) :-
    format(atom(Label), 'depth ~d', [Depth]),
    format(atom(Loop), 'loop_depth_~d', [Depth]).

width_case(Width, case(width(Width), Label, Loop)) :-
    format(atom(Label), 'width ~d', [Width]),
    format(atom(Loop), 'loop_width_~d', [Width]).

%   The generated program: a chain of classes bd_1 .. bd_32 whose
%   method ping/0 is defined in bd_1 only, so an instance of bd_D finds it
%   D-1 levels up; for every width W, W sibling classes under bw_W that
%   all define ping/0, with one instance each; one loop per figure.

program_text(Depths, Widths, Text) :-
    max_list(Depths, MaxDepth),
    with_output_to(string(Text),
                   ( program_header,
                     depth_classes(MaxDepth),
                     forall(member(D, Depths), depth_loop(D)),
                     forall(member(W, Widths), width_classes(W))
                   )).

program_header :-
    format(":- module(bench_program, []).~n"),
    format(":- use_module(library(proloop)).~n~n"),
    format("class(bench_counter, object, [value = 0]).~n"),
    format("method(ping).~n"),
    format("method(get_loop(N)) :- ( between(1, N, _), get_val(value, _), fail ; true ).~n"),
    format("method(set_loop(N)) :- ( between(1, N, I), set_val(value, I), fail ; true ).~n"),
    format(":- bench_counter :: create(bench_1, none).~n~n"),
    format("plain_ping(_).~n"),
    format("loop_empty(N) :- ( between(1, N, _), fail ; true ).~n"),
    format("loop_plain(N) :- ( between(1, N, _), plain_ping(bench_1), fail ; true ).~n"),
    format("loop_send(N) :- ( between(1, N, _), bench_1 :: ping, fail ; true ).~n"),
    format("loop_send_run_time(N) :- M = ping, ( between(1, N, _), bench_1 :: M, fail ; true ).~n"),
    format("loop_send_list(N) :- ( between(1, N, _), bench_1 :: [ping, ping], fail ; true ).~n"),
    format("loop_get_message(N) :- ( between(1, N, _), bench_1 :: get_val(value, _), fail ; true ).~n"),
    format("loop_set_message(N) :- ( between(1, N, I), bench_1 :: set_val(value, I), fail ; true ).~n"),
    format("loop_get_body(N) :- bench_1 :: get_loop(N).~n"),
    format("loop_set_body(N) :- bench_1 :: set_loop(N).~n"),
    format("loop_create(N) :- ( between(1, N, _), bench_counter :: create(I, none), I :: destroy, fail ; true ).~n"),
    format(":- dynamic bench_cell/1.~nbench_cell(0).~n"),
    format("loop_replace_fact(N) :- ( between(1, N, I), bench_cell(Old), asserta(bench_cell(I)), once(retract(bench_cell(Old))), fail ; true ).~n~n").

depth_classes(MaxDepth) :-
    format("class(bd_1, object, [v1 = 1]).~nmethod(ping).~n"),
    forall(between(2, MaxDepth, D),
           ( Father is D - 1,
             format("class(bd_~d, bd_~d, [v~d = ~d]).~n", [D, Father, D, D]),
             format("method(other_~d).~n", [D])
           )).

depth_loop(D) :-
    format(":- bd_~d :: create(bd_inst_~d, none).~n", [D, D]),
    format("loop_depth_~d(N) :- ( between(1, N, _), bd_inst_~d :: ping, fail ; true ).~n",
           [D, D]).

width_classes(W) :-
    format("class(bw_~d, object, []).~n", [W]),
    forall(between(1, W, I),
           ( format("class(bw_~d_~d, bw_~d, [v = ~d]).~n", [W, I, W, I]),
             format("method(ping).~n"),
             format(":- bw_~d_~d :: create(bw_inst_~d_~d, none).~n", [W, I, W, I])
           )),
    format("loop_width_~d(N) :- ( between(1, N, _), bw_inst_~d_~d :: ping, fail ; true ).~n",
           [W, W, W]).

% The first sends to a dispatch predicate build its clause index; that
% belongs to loading the program, not to the figures.
warm_up(Cases) :-
    forall(member(case(_, _, Loop), Cases),
           call(bench_program:Loop, 1000)).

measure(case(Key, Label, Loop), result(Key, Label, Nanoseconds)) :-
    iterations(N0),
    (   Key == create
    ->  N is N0 // 20
    ;   N = N0
    ),
    repetitions(Runs),
    numlist(1, Runs, Rs),
    maplist(run_once(bench_program:Loop, N), Rs, Times),
    min_list(Times, Best),
    Nanoseconds is Best * 1.0e9 / N.

run_once(Loop, N, _, Seconds) :-
    garbage_collect,
    statistics(cputime, T0),
    call(Loop, N),
    statistics(cputime, T1),
    Seconds is T1 - T0.

result_ns(Results, Key, Ns) :-
    memberchk(result(Key, _, Ns), Results).

report(Basics, DepthResults, WidthResults) :-
    result_ns(Basics, loop, Loop),
    result_ns(Basics, plain, Plain),
    result_ns(Basics, seq, Seq),
    format("~w~t~44|~t~w~56|~t~w~68|~t~w~80|~n",
           ['operation', 'ns/op', 'net ns/op', 'x plain']),
    format("~`-t~80|~n"),
    forall(member(result(_, Label, Ns), Basics),
           ( Net is Ns - Loop,
             Ratio is Ns / Plain,
             format("~w~t~44|~t~1f~56|~t~1f~68|~t~2f~80|~n", [Label, Ns, Net, Ratio])
           )),
    result_ns(Basics, get_msg, Get),
    result_ns(Basics, set_msg, Set),
    result_ns(Basics, create, Create),
    result_ns(Basics, replace, Replace),
    GrossRatio is Seq / Plain,
    NetRatio is (Seq - Loop) / max(Plain - Loop, 1.0e-9),
    SetRatio is Set / Get,
    ClauseWrite is (Get + Replace - Loop) / Get,
    CreateRatio is Create / Get,
    nl,
    target('SEQ send / plain call', GrossRatio, 1.5),
    format("    (~2fx net of the loop)~n", [NetRatio]),
    target('set_val/2 / get_val/2 message', SetRatio, 3),
    format("    (replacing a fact costs ~1f ns net here: a write that did would be ~2fx a read)~n",
           [Replace - Loop, ClauseWrite]),
    target('create + destroy / get_val/2 message', CreateRatio, 40),
    variation_table('class depth (method defined at the root)', 'depth', DepthResults),
    variation_table('class width (sibling classes, one instance each)', 'width', WidthResults).

target(Label, Ratio, Limit) :-
    (   Ratio =< Limit
    ->  Verdict = met
    ;   Verdict = 'not met'
    ),
    format("~w: ~2fx (target: <= ~wx, ~w)~n", [Label, Ratio, Limit, Verdict]).

variation_table(Title, Column, Results) :-
    Results = [result(_, _, First)|_],
    last(Results, result(_, LastLabel, Last)),
    format("~n~w~n", [Title]),
    format("~w~t~12|~t~w~26|~t~w~40|~n", [Column, 'ns/send', 'x first']),
    format("~`-t~40|~n"),
    forall(member(result(Key, _, Ns), Results),
           ( arg(1, Key, X),
             Ratio is Ns / First,
             format("~d~t~12|~t~1f~26|~t~3f~40|~n", [X, Ns, Ratio])
           )),
    Change is (Last - First) / First * 100,
    format("~w against the first: ~1f% (target: within 10%)~n", [LastLabel, Change]).


                 /*******************************
                 *              SVG             *
                 *******************************/

svg_chart(File, Basics, DepthResults, WidthResults) :-
    result_ns(Basics, plain, Plain),
    findall(Ns, ( member(result(_, _, Ns), DepthResults)
                ; member(result(_, _, Ns), WidthResults)
                ), All),
    max_list([Plain|All], Max0),
    Max is Max0 * 1.25,
    svg_file(File, [width=760, height=340, 'font-family'='sans-serif', 'font-size'=12],
             chart(DepthResults, WidthResults, Plain, Max)).

chart(DepthResults, WidthResults, Plain, Max, Out) :-
    svg_element(Out, rect, [width=760, height=340, fill=white]),
    svg_element(Out, text, [x=380, y=20, 'text-anchor'=middle, 'font-size'=14],
                ['PROLoop SEQ send: ns per send against class depth and class width']),
    panel(Out, 40, 'class depth', DepthResults, Plain, Max),
    panel(Out, 410, 'class width', WidthResults, Plain, Max).

% One panel: x is the position of the figure in the series (depths and
% widths grow geometrically), y is ns per send from 0 to Max; the dashed
% line is the plain call, the dotted one twice that.
panel(Out, Left, Title, Results, Plain, Max) :-
    Top = 50, Width = 310, Height = 230,
    Bottom is Top + Height,
    Right is Left + Width,
    length(Results, Count),
    TitleX is Left + Width // 2,
    TitleY is Bottom + 40,
    svg_element(Out, text, [x=TitleX, y=TitleY, 'text-anchor'=middle], [Title]),
    svg_element(Out, line, [x1=Left, y1=Bottom, x2=Right, y2=Bottom, stroke=black]),
    svg_element(Out, line, [x1=Left, y1=Top, x2=Left, y2=Bottom, stroke=black]),
    TickX is Left - 4,
    forall(member(Tick, [0, 0.25, 0.5, 0.75, 1.0]),
           ( TickY is Bottom - Tick * Height + 3,
             V is Tick * Max,
             format(atom(Figure), '~0f', [V]),
             svg_element(Out, text, [x=TickX, y=TickY, 'text-anchor'=end, 'font-size'=10],
                         [Figure])
           )),
    UnitX is Left - 30,
    UnitY is Top - 8,
    svg_element(Out, text, [x=UnitX, y=UnitY, 'font-size'=10], [ns]),
    guide(Out, Left, Right, Bottom, Height, Max, Plain, '6,4', 'plain call'),
    Twice is 2 * Plain,
    guide(Out, Left, Right, Bottom, Height, Max, Twice, '2,3', '2 x plain call'),
    findall(X-Y-Label,
            ( nth0(I, Results, result(Key, _, Ns)),
              arg(1, Key, Label),
              X is Left + 20 + I * (Width - 40) / max(Count - 1, 1),
              Y is Bottom - Ns / Max * Height
            ),
            Points),
    findall(S, ( member(X-Y-_, Points), format(atom(S), '~1f,~1f', [X, Y]) ), Coords),
    atomic_list_concat(Coords, ' ', Polyline),
    svg_element(Out, polyline, [points=Polyline, fill=none, stroke='#1f77b4', 'stroke-width'=2]),
    LabelY is Bottom + 14,
    forall(member(X-Y-Label, Points),
           ( svg_element(Out, circle, [cx=X, cy=Y, r=3, fill='#1f77b4']),
             svg_element(Out, text, [x=X, y=LabelY, 'text-anchor'=middle, 'font-size'=10], [Label])
           )).

guide(Out, Left, Right, Bottom, Height, Max, Value, Dash, Label) :-
    Y is Bottom - Value / Max * Height,
    svg_element(Out, line, [x1=Left, y1=Y, x2=Right, y2=Y, stroke=gray, 'stroke-dasharray'=Dash]),
    LabelY is Y - 3,
    svg_element(Out, text, [x=Right, y=LabelY, 'text-anchor'=end, 'font-size'=10, fill=gray],
                [Label]).
