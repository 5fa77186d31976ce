/*  Benchmark of the RV-M1 transformations: native against pure Prolog.

    make bench        or        swipl -O -p library=prolog bench/kinematics.pl

    Every implementation transforms the same trajectory in one run; each
    figure is the best of several repetitions, in nanoseconds per pose,
    including the conversion of terms between Prolog and native code.  The
    batch is one call for the whole list; the other cases call once per
    pose in a forall/member loop, whose own cost is the first line and is
    taken off in the column "net".  Copying the pose list with copy_term/2,
    which reads as many terms as the batch and builds as many, in C, shows
    what converting the terms costs at the least.  Prints a table with the
    targets of the batch (issue 16: at most 150 ns per pose and at least
    40 times faster than the pure Prolog reference) and writes
    out/bench/kinematics.txt and out/bench/kinematics.svg.
*/

:- use_module(library(proloop/kinematics)).
:- use_module(library(proloop/kinematics_reference)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(lib/bench_report).

:- initialization(main, main).

pose_count(20000).
repetitions(15).

main :-
    pose_count(Count),
    repetitions(Runs),
    trajectory(Count, Poses, JointVectors),
    machine(Machine),
    %   case(Label, Kind, Goal): Kind is loop for the bare loop, looped for
    %   a call per pose in that loop, once for one call over the list.
    Cases = [ case('loop overhead (member/2 only)', loop,
                   forall(member(_, Poses), true)),
              case('copy of the pose list (copy_term/2)', once,
                   copy_term(Poses, _)),
              case('forward, native', looped,
                   forall(member(J, JointVectors), rvm1_forward(J, _))),
              case('forward, pure Prolog', looped,
                   forall(member(J, JointVectors), rvm1_forward_pl(J, _))),
              case('backward, native batch', once,
                   rvm1_backward_batch(Poses, _)),
              case('backward, native single calls', looped,
                   forall(member(P, Poses), rvm1_backward_all(P, _))),
              case('backward, pure Prolog', looped,
                   forall(member(P, Poses), rvm1_backward_all_pl(P, _)))
            ],
    measure(Count, Cases, Results),
    print_report('out/bench/kinematics.txt',
                 report(Count, Runs, Machine, Results)),
    maplist(chart_bar, Results, Bars),
    svg_bar_chart('out/bench/kinematics.svg',
                  'RV-M1 transformation cost, ns per pose', Bars),
    format("~nWrote out/bench/kinematics.txt and out/bench/kinematics.svg~n").

%   machine(-Text): the cores and how busy the machine is, which decides
%   how much of the batch's solving the other cores can take on.

machine(Text) :-
    current_prolog_flag(cpu_count, Cores),
    (   catch(read_file_to_string('/proc/loadavg', Load, []), _, fail),
        split_string(Load, " ", "", [Minute|_])
    ->  format(string(Text), "~d cores, load average ~s before the run",
               [Cores, Minute])
    ;   format(string(Text), "~d cores", [Cores])
    ).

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

%   measure(+Count, +Cases, -Results): the best time of each case, in
%   rounds that run every case in turn, so that a change in the load of
%   the machine falls on all cases alike and not on the ones measured
%   then.  In a round each case runs twice in a row, the second time with
%   its data in the caches, as in a program that calls it repeatedly.

measure(Count, Cases, Results) :-
    repetitions(Runs),
    numlist(1, Runs, Rounds),
    maplist(round_times(Cases), Rounds, [First|Others]),
    foldl(keep_faster, Others, First, Best),
    maplist(case_result(Count), Cases, Best, Results).

round_times(Cases, Round, Times) :-
    maplist(case_time, Cases, Times),
    format(user_error, "  round ~d measured~n", [Round]).

case_time(case(_, _, Goal), Seconds) :-
    best_time(Goal, 2, Seconds).

keep_faster(Times, Best0, Best) :-
    maplist([Time, B0, B]>>(B is min(Time, B0)), Times, Best0, Best).

case_result(Count, case(Label, Kind, _), Best, result(Label, Kind, Nanoseconds)) :-
    Nanoseconds is Best * 1.0e9 / Count.

report(Count, Runs, Machine, Results) :-
    format("RV-M1 kinematics, ~D poses per run, best of ~d runs~n~s~n~n",
           [Count, Runs, Machine]),
    result_time(Results, 'backward, pure Prolog', Prolog),
    result_time(Results, 'backward, native batch', Batch),
    result_time(Results, 'forward, pure Prolog', ForwardProlog),
    memberchk(result(_, loop, LoopNs), Results),
    format("~w~t~40|~t~w~52|~t~w~60|~t~w~74|~n",
           ['operation', 'ns/pose', net, 'vs Prolog']),
    format("~`-t~74|~n"),
    forall(member(Result, Results),
           report_line(Result, LoopNs, Prolog, ForwardProlog)),
    format("~n"),
    Speedup is Prolog / Batch,
    verdict(Batch =< 150, BatchOk),
    verdict(Speedup >= 40, SpeedupOk),
    format("target: batch <= 150 ns/pose: ~0f ns (~w)~n", [Batch, BatchOk]),
    format("target: batch >= 40x faster than pure Prolog: ~1fx (~w)~n",
           [Speedup, SpeedupOk]).

%   report_line(+Result, +LoopNs, +Prolog, +ForwardProlog): one line of
%   the table.  The ratio compares whole figures, as a caller sees them;
%   the net figure of a looped case is its cost beyond the loop's.

report_line(result(Label, Kind, Ns), LoopNs, Prolog, ForwardProlog) :-
    net_time(Kind, Ns, LoopNs, Net),
    (   reference_for(Label, Prolog, ForwardProlog, Reference)
    ->  format(atom(Ratio), "~1fx", [Reference / Ns])
    ;   Ratio = '-'
    ),
    format("~w~t~40|~t~0f~52|~t~w~60|~t~w~74|~n", [Label, Ns, Net, Ratio]).

net_time(loop, _, _, -).
net_time(once, Ns, _, Net) :-
    format(atom(Net), "~0f", [Ns]).
net_time(looped, Ns, LoopNs, Net) :-
    format(atom(Net), "~0f", [Ns - LoopNs]).

reference_for(Label, _, ForwardProlog, ForwardProlog) :-
    sub_atom(Label, 0, _, _, forward),
    !.
reference_for(Label, Prolog, _, Prolog) :-
    sub_atom(Label, 0, _, _, backward).

result_time(Results, Label, Ns) :-
    memberchk(result(Label, _, Ns), Results).

verdict(Goal, met) :- call(Goal), !.
verdict(_, 'not met').

chart_bar(result(Label, _, Ns), bar(Label, Ns, ns, Colour)) :-
    (   sub_atom(Label, _, _, _, native)
    ->  Colour = '#2b7bb9'
    ;   sub_atom(Label, _, _, _, 'pure Prolog')
    ->  Colour = '#c0504d'
    ;   Colour = '#999999'
    ).
