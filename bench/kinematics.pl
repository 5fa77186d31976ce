/*  Benchmark of the RV-M1 transformations: native against pure Prolog.

    make bench        or        swipl -O -p library=prolog bench/kinematics.pl

    Every implementation transforms the same trajectory in one run; each
    figure is the best of several repetitions, in nanoseconds per pose,
    including the conversion of terms between Prolog and native code.
    Prints a table and writes out/bench/kinematics.txt and
    out/bench/kinematics.svg.
*/

:- use_module(library(proloop/kinematics)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(filesex)).

:- initialization(main, main).

pose_count(20000).
repetitions(7).

main :-
    pose_count(Count),
    trajectory(Count, Poses, JointVectors),
    format("RV-M1 kinematics, ~D poses per run, best of ~d runs~n~n",
           [Count, 7]),
    Cases = [ case('loop overhead (member/2 only)', forall(member(_, Poses), true)),
              case('forward, native',
                   forall(member(J, JointVectors), rvm1_forward(J, _))),
              case('forward, pure Prolog',
                   forall(member(J, JointVectors), rvm1_forward_pl(J, _))),
              case('backward, native batch',
                   rvm1_backward_batch(Poses, _)),
              case('backward, native single calls',
                   forall(member(P, Poses), rvm1_backward_all(P, _))),
              case('backward, pure Prolog',
                   forall(member(P, Poses), rvm1_backward_all_pl(P, _)))
            ],
    maplist(measure(Count), Cases, Results),
    with_output_to(string(Report), report(Results)),
    write(Report),
    make_directory_path('out/bench'),
    write_file('out/bench/kinematics.txt', Report),
    svg_chart('out/bench/kinematics.svg', Results),
    format("~nWrote out/bench/kinematics.txt and out/bench/kinematics.svg~n").

%   A trajectory through the workspace: a spiral over the table, so that
%   every pose is reachable and the poses differ.
trajectory(Count, Poses, JointVectors) :-
    numlist(1, Count, Is),
    maplist(spiral_pose(Count), Is, Poses),
    maplist([P, J]>>once(rvm1_backward(P, J)), Poses, JointVectors).

spiral_pose(Count, I, pose(X, Y, Z, -90, Roll)) :-
    T is I / Count,
    Angle is 6*pi*T,
    Radius is 30 + 40*T,
    X is 330 + Radius*cos(Angle),
    Y is Radius*sin(Angle),
    Z is 80 + 80*T,
    Roll is 90*sin(Angle).

measure(Count, case(Label, Goal), result(Label, Nanoseconds)) :-
    repetitions(Runs),
    numlist(1, Runs, Rs),
    maplist(run_once(Goal), Rs, Times),
    min_list(Times, Best),
    Nanoseconds is Best * 1.0e9 / Count,
    format(user_error, "  measured ~w~n", [Label]).

run_once(Goal, _, Seconds) :-
    garbage_collect,
    statistics(cputime, T0),
    \+ \+ call(Goal),
    statistics(cputime, T1),
    Seconds is T1 - T0.

report(Results) :-
    result_time(Results, 'backward, pure Prolog', Prolog),
    result_time(Results, 'backward, native batch', Batch),
    result_time(Results, 'forward, pure Prolog', ForwardProlog),
    format("~w~t~40|~t~w~52|~t~w~66|~n", ['operation', 'ns/pose', 'vs Prolog']),
    format("~`-t~66|~n"),
    forall(member(result(Label, Ns), Results),
           (   reference_for(Label, Prolog, ForwardProlog, Reference)
           ->  Ratio is Reference / Ns,
               format("~w~t~40|~t~0f~52|~t~1fx~66|~n", [Label, Ns, Ratio])
           ;   format("~w~t~40|~t~0f~52|~t~w~66|~n", [Label, Ns, '-'])
           )),
    format("~n"),
    Speedup is Prolog / Batch,
    verdict(Batch =< 300, BatchOk),
    verdict(Speedup >= 5, SpeedupOk),
    format("target: batch <= 300 ns/pose: ~0f ns (~w)~n", [Batch, BatchOk]),
    format("target: batch >= 5x faster than pure Prolog: ~1fx (~w)~n",
           [Speedup, SpeedupOk]).

reference_for(Label, _, ForwardProlog, ForwardProlog) :-
    sub_atom(Label, 0, _, _, forward),
    !.
reference_for(Label, Prolog, _, Prolog) :-
    sub_atom(Label, 0, _, _, backward).

result_time(Results, Label, Ns) :-
    memberchk(result(Label, Ns), Results).

verdict(Goal, met) :- call(Goal), !.
verdict(_, 'not met').

write_file(File, Text) :-
    setup_call_cleanup(open(File, write, Out),
                       write(Out, Text),
                       close(Out)).

%   A horizontal bar chart on a logarithmic axis: the figures span two
%   orders of magnitude.
svg_chart(File, Results) :-
    length(Results, N),
    Height is 60 + N*34,
    maplist([result(_, Ns), Ns]>>true, Results, Values),
    max_list(Values, Max),
    AxisMax is 10**ceiling(log10(Max)),
    setup_call_cleanup(
        open(File, write, Out),
        ( format(Out, '<svg xmlns="http://www.w3.org/2000/svg" width="760" height="~d" font-family="sans-serif" font-size="13">~n', [Height]),
          format(Out, '<rect width="100%" height="100%" fill="white"/>~n', []),
          format(Out, '<text x="10" y="22" font-size="15" font-weight="bold">RV-M1 transformation cost, ns per pose (log scale)</text>~n', []),
          foldl(svg_bar(Out, AxisMax), Results, 0, _),
          format(Out, '</svg>~n', [])
        ),
        close(Out)).

svg_bar(Out, AxisMax, result(Label, Ns), I, I1) :-
    I1 is I + 1,
    Y is 40 + I*34,
    Width is max(2, 380 * log10(max(1, Ns)) / log10(AxisMax)),
    (   sub_atom(Label, _, _, _, native) -> Colour = '#2b7bb9' ; Colour = '#c0504d' ),
    TextY is Y + 17,
    format(Out, '<text x="10" y="~d">~w</text>~n', [TextY, Label]),
    format(Out, '<rect x="270" y="~d" width="~1f" height="24" fill="~w"/>~n', [Y, Width, Colour]),
    LabelX is 276 + Width,
    format(Out, '<text x="~1f" y="~d">~0f ns</text>~n', [LabelX, TextY, Ns]).
