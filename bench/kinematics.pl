/*  Benchmark of the RV-M1 transformations: native against pure Prolog.

    make bench        or        swipl -O -p library=prolog bench/kinematics.pl

    Every implementation transforms the same trajectory in one run; each
    figure is the best of several repetitions, in nanoseconds per pose,
    including the conversion of terms between Prolog and native code.
    Prints a table and writes out/bench/kinematics.txt and
    out/bench/kinematics.svg.
*/

:- use_module(library(proloop/kinematics)).
:- use_module(library(proloop/kinematics_reference)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(lib/bench_report).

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
    print_report('out/bench/kinematics.txt', report(Results)),
    maplist(chart_bar, Results, Bars),
    svg_bar_chart('out/bench/kinematics.svg',
                  'RV-M1 transformation cost, ns per pose', Bars),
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
    best_time(Goal, Runs, Best),
    Nanoseconds is Best * 1.0e9 / Count,
    format(user_error, "  measured ~w~n", [Label]).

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

chart_bar(result(Label, Ns), bar(Label, Ns, ns, Colour)) :-
    (   sub_atom(Label, _, _, _, native)
    ->  Colour = '#2b7bb9'
    ;   sub_atom(Label, _, _, _, 'pure Prolog')
    ->  Colour = '#c0504d'
    ;   Colour = '#999999'
    ).
