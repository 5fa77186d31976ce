/*  Scheduler benchmark on the Standard Task Graph Set samples.

    swipl -p library=prolog bench/schedule.pl            quick: every 3rd graph
    swipl -p library=prolog bench/schedule.pl -- --full  all 90 graphs
    swipl -p library=prolog bench/schedule.pl -- --versus cpsat

    For the 50-task random graphs on 2, 4, 8 and 16 processors and for
    robot.stg, every algorithm runs on every instance: list scheduling
    (cp_misf, hlfet), best_first with a 1 s limit and exact with a 10 s
    limit (--best-first-limit=S and --exact-limit=S change them).  The
    table gives per algorithm and processor count the mean and worst
    percentage above the known optimum (the best known length for open
    instances), how many instances reach the known optimum, how many the
    algorithm proves optimal, how many published-open instances it closes,
    and the time per instance.  Writes out/bench/schedule.txt and
    out/bench/schedule.svg.

    --versus cpsat runs exact and the CP-SAT model of
    bench/lib/cpsat_schedule.py (OR-Tools, 2 workers) with the same time
    limit (--limit=S, default 10) one after the other on the same
    instances: the published-open instances of the 50- and 100-task
    graphs and robot.stg (--instances=all takes every 50- and 100-task
    instance).  It prints the lengths, bounds, proofs and times of both
    side by side, counts where exact is longer and what each proves, and
    writes out/bench/schedule_versus_cpsat.txt (with --instances=all
    schedule_versus_cpsat_all.txt).  The Python is the one of the
    checkout's .venv (make bench installs ortools there), else python3;
    without ortools only exact runs.
*/

:- use_module(library(aggregate)).
:- use_module(library(apply)).
:- use_module(library(csv)).
:- use_module(library(filesex)).
:- use_module(library(lists)).
:- use_module(library(main)).
:- use_module(library(option)).
:- use_module(library(process)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/svg)).
:- use_module(lib/bench_report).

:- initialization(main, main).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '..', Root0),
   absolute_file_name(Root0, Root),
   retractall(user:file_search_path(proloop_root, _)),
   assertz(user:file_search_path(proloop_root, Root)).

main(Argv) :-
    argv_options(Argv, Positional, Options),
    (   versus_cpsat(Positional, Options)
    ->  versus_main(Options)
    ;   standard_main(Options)
    ).

versus_cpsat(Positional, Options) :-
    (   option(versus(cpsat), Options)
    ->  true
    ;   option(versus(true), Options),
        Positional == [cpsat]
    ).

standard_main(Options) :-
    (   option(full(true), Options)
    ->  Mode = full, Every = 1
    ;   Mode = quick, Every = 3
    ),
    option(best_first_limit(BFLimit), Options, 1),
    option(exact_limit(ExLimit), Options, 10),
    Algorithms = [ list(cp_misf)-0, list(hlfet)-0,
                   best_first-BFLimit, exact-ExLimit ],
    instances(Every, Instances),
    length(Instances, NI),
    format("Scheduler benchmark, ~w mode: ~d instances, best_first ~w s, exact ~w s~n",
           [Mode, NI, BFLimit, ExLimit]),
    findall(Group, instance_group(Instances, Group), Groups0),
    sort(Groups0, Groups),
    findall(Row,
            ( member(Group, Groups),
              member(Algorithm-Limit, Algorithms),
              run_group(Group, Instances, Algorithm, Limit, Row) ),
            Rows),
    absolute_file_name(proloop_root('out/bench'), OutDir),
    directory_file_path(OutDir, 'schedule.txt', TextFile),
    nl,
    print_report(TextFile, print_table(Mode, BFLimit, ExLimit, Rows)),
    directory_file_path(OutDir, 'schedule.svg', SvgFile),
    write_plot(SvgFile, Mode, Rows),
    format("Wrote ~w and ~w~n", [TextFile, SvgFile]).

%   instances(+Every, -Instances): inst(Set, Graph, P, Lower, Upper) from
%   optimal.csv, every Every-th 50-task graph, and all robot.stg rows.

instances(Every, Instances) :-
    published_rows(Rows0),
    exclude(hundred_task_row, Rows0, Rows),
    findall(File, ( member(row(File, _, _, _), Rows),
                    sub_atom(File, 0, _, _, '50/') ), Files0),
    sort(Files0, Files),
    findall(F, ( nth0(I, Files, F), I mod Every =:= 0 ), Chosen),
    findall(inst(Set, File, P, Lo, Hi),
            ( member(row(File, P, Lo, Hi), Rows),
              (   sub_atom(File, 0, _, _, '50/')
              ->  Set = '50', memberchk(File, Chosen)
              ;   file_base_name(File, Base),
                  file_name_extension(Set, _, Base)
              ) ),
            Instances).

hundred_task_row(row(File, _, _, _)) :-
    sub_atom(File, 0, _, _, '100/').

published_rows(Rows) :-
    absolute_file_name(proloop_root('data/stg/optimal.csv'), Csv, [access(read)]),
    csv_read_file(Csv, [_|Rows]).

instance_group(Instances, group(Set, P)) :-
    member(inst(Set, _, P, _, _), Instances).

run_group(group(Set, P), Instances, Algorithm, Limit, Row) :-
    get_time(T0),
    findall(Result,
            ( member(inst(Set, File, P, Lo, Hi), Instances),
              run_instance(File, P, Lo, Hi, Algorithm, Limit, Result) ),
            Results),
    get_time(T1),
    Elapsed is T1 - T0,
    summarise(Set, P, Algorithm, Results, Row),
    length(Results, N),
    format("  ~w P=~w ~w: ~d instances in ~1f s~n",
           [Set, P, Algorithm, N, Elapsed]),
    flush_output.

run_instance(File, P, Lo, Hi, Algorithm, Limit, r(Lo, Hi, Length, Status, Time)) :-
    absolute_file_name(proloop_root(data/stg/File), Path, [access(read)]),
    read_stg(Path, Problem),
    (   Limit =:= 0
    ->  Options = [algorithm(Algorithm)]
    ;   Options = [algorithm(Algorithm), time_limit(Limit)]
    ),
    get_time(T0),
    schedule(Problem, P, schedule(Length, _, Status, _), Options),
    get_time(T1),
    Time is T1 - T0.

summarise(Set, P, Algorithm, Results, Row) :-
    length(Results, N),
    include(known_optimum, Results, Known),
    length(Known, NKnown),
    aggregate_all(count, ( member(r(Lo, _, L, _, _), Known), L =:= Lo ), Hits),
    aggregate_all(count, member(r(_, _, _, optimal, _), Results), Proven),
    aggregate_all(count, member(r(_, _, _, optimal, _), Known), ProvenKnown),
    aggregate_all(count, ( member(r(Lo, Hi, _, optimal, _), Results), Lo < Hi ),
                  Closed),
    maplist(excess, Results, Excess),
    maplist(excess, Known, KnownExcess),
    mean(Excess, Mean),
    mean(KnownExcess, KnownMean),
    max_list([0|Excess], Worst),
    findall(T, member(r(_, _, _, _, T), Results), Times),
    mean(Times, MeanTime),
    max_list([0|Times], MaxTime),
    aggregate_all(count,
                  ( member(r(Lo, Hi, L, St, _), Results),
                    ( L < Lo ; St == optimal, L > Hi ) ),
                  Inconsistent),
    Row = row(Set, P, Algorithm, N, NKnown, Hits, Proven, ProvenKnown, Closed,
              Mean, KnownMean, Worst, MeanTime, MaxTime, Inconsistent).

known_optimum(r(Lo, Hi, _, _, _)) :-
    Lo =:= Hi.

excess(r(_, Hi, L, _, _), E) :-
    E is 100 * (L - Hi) / Hi.

mean([], 0) :- !.
mean(Xs, M) :-
    sum_list(Xs, S),
    length(Xs, N),
    M is S / N.

print_table(Mode, BFLimit, ExLimit, Rows) :-
    format("Scheduler on the STG samples (~w mode; best_first ~w s, exact ~w s)~n",
           [Mode, BFLimit, ExLimit]),
    format("% above: length over the known optimum, or the best known length of an \c
            open instance~n"),
    format("~w~t~8|~w~t~12|~w~t~27|~w~t~32|~w~t~38|~w~t~46|~w~t~54|~w~t~61|~w~t~69|~w~t~78|~w~n",
           [graphs, 'P', algorithm, n, known, 'at opt', proven, closed,
            'mean %', 'worst %', 'time mean/max s']),
    forall(member(row(Set, P, A, N, NK, Hits, Proven, _, Closed, Mean, _, Worst, MT, XT, _),
                  Rows),
           format("~w~t~8|~w~t~12|~w~t~27|~d~t~32|~d~t~38|~d~t~46|~d~t~54|~d~t~61|\c
                   ~3f~t~69|~2f~t~78|~3f / ~2f~n",
                  [Set, P, A, N, NK, Hits, Proven, Closed, Mean, Worst, MT, XT])),
    nl,
    targets(Rows).

%   The targets of the scheduler: on the proven 50-task instances
%   best_first (1 s) reaches the optimum on 97% with a mean excess of at
%   most 0.2%, and exact (10 s) proves 97%; exact proves every robot.stg
%   instance.

targets(Rows) :-
    totals(Rows, '50', best_first, BF),
    totals(Rows, '50', exact, EX),
    BF = t(NK, Hits, _, SumExcess),
    EX = t(NK2, _, ProvenKnown, _),
    HitRate is 100 * Hits / max(1, NK),
    MeanExcess is SumExcess / max(1, NK),
    ProveRate is 100 * ProvenKnown / max(1, NK2),
    verdict(HitRate >= 97, V1),
    verdict(MeanExcess =< 0.2, V2),
    verdict(ProveRate >= 97, V3),
    format("best_first at the optimum on proven 50-task instances: ~d/~d = ~1f% \c
            (target >= 97%: ~w)~n", [Hits, NK, HitRate, V1]),
    format("best_first mean above the optimum on them: ~3f% (target <= 0.2%: ~w)~n",
           [MeanExcess, V2]),
    format("exact proves optimal on proven 50-task instances: ~d/~d = ~1f% \c
            (target >= 97%: ~w)~n", [ProvenKnown, NK2, ProveRate, V3]),
    aggregate_all(sum(C), member(row('50', _, exact, _, _, _, _, _, C, _, _, _, _, _, _), Rows),
                  Closed),
    format("exact closes ~d published-open 50-task instances~n", [Closed]),
    aggregate_all(sum(X), member(row(_, _, _, _, _, _, _, _, _, _, _, _, _, _, X), Rows),
                  Inconsistent),
    format("results contradicting the published bounds (shorter than the lower \c
            bound, or proven optimal above the upper): ~d~n", [Inconsistent]),
    findall(P-Proven/N,
            member(row(robot, P, exact, N, _, _, Proven, _, _, _, _, _, _, _, _), Rows),
            Robot),
    format("exact proves robot.stg optimal (P-proven/instances): ~w~n", [Robot]).

totals(Rows, Set, Algorithm, t(NK, Hits, ProvenKnown, SumExcess)) :-
    aggregate_all(sum(K), member(row(Set, _, Algorithm, _, K, _, _, _, _, _, _, _, _, _, _),
                                 Rows), NK),
    aggregate_all(sum(H), member(row(Set, _, Algorithm, _, _, H, _, _, _, _, _, _, _, _, _),
                                 Rows), Hits),
    aggregate_all(sum(PK), member(row(Set, _, Algorithm, _, _, _, _, PK, _, _, _, _, _, _, _),
                                  Rows), ProvenKnown),
    aggregate_all(sum(S),
                  ( member(row(Set, _, Algorithm, _, K, _, _, _, _, _, KM, _, _, _, _), Rows),
                    S is K * KM ),
                  SumExcess).

verdict(Goal, Verdict) :-
    (   call(Goal)
    ->  Verdict = met
    ;   Verdict = 'NOT met'
    ).

%   Two panels of grouped bars over the 50-task processor counts: the
%   share of instances at the known optimum and the share proven optimal.

write_plot(File, Mode, Rows) :-
    Algorithms = [list(cp_misf), list(hlfet), best_first, exact],
    Colours = ['#9ecae1', '#4292c6', '#fd8d3c', '#31a354'],
    Ps = [2, 4, 8, 16],
    svg_file(File, [width=900, height=380, 'font-family'='sans-serif', 'font-size'=12],
             plot(Mode, Rows, Algorithms, Colours, Ps)).

plot(Mode, Rows, Algorithms, Colours, Ps, Out) :-
    format(atom(Title), 'Scheduler on the 50-task STG graphs (~w mode)', [Mode]),
    svg_element(Out, text, [x=20, y=22, 'font-size'=15], [Title]),
    plot_panel(Out, 40, 'at the known optimum (%)', hits, Rows, Algorithms, Colours, Ps),
    plot_panel(Out, 470, 'proven optimal (%)', proven, Rows, Algorithms, Colours, Ps),
    forall(nth1(I, Algorithms, A),
           ( nth1(I, Colours, C),
             X is 40 + (I - 1) * 200,
             TX is X + 18,
             format(atom(Name), '~w', [A]),
             svg_element(Out, rect, [x=X, y=350, width=14, height=14, fill=C]),
             svg_element(Out, text, [x=TX, y=362], [Name]) )).

plot_panel(Out, X0, Title, What, Rows, Algorithms, Colours, Ps) :-
    Top = 50, Height = 250, Width = 390,
    Bottom is Top + Height,
    Right is X0 + Width,
    svg_element(Out, text, [x=X0, y=36], [Title]),
    forall(member(Pct, [0, 25, 50, 75, 100]),
           ( Y is Bottom - Height * Pct / 100,
             LX is X0 - 4, LY is Y + 4,
             svg_element(Out, line, [x1=X0, y1=Y, x2=Right, y2=Y, stroke='#ddd']),
             svg_element(Out, text, [x=LX, y=LY, 'text-anchor'=end], [Pct]) )),
    svg_element(Out, line, [x1=X0, y1=Bottom, x2=Right, y2=Bottom, stroke='#000']),
    length(Ps, NP),
    GroupW is Width / NP,
    length(Algorithms, NA),
    BarW is (GroupW - 16) / NA,
    forall(nth1(G, Ps, P),
           ( GX is X0 + (G - 1) * GroupW + 8,
             LX is GX + (GroupW - 16) / 2,
             LY is Bottom + 16,
             format(atom(Label), 'P=~w', [P]),
             svg_element(Out, text, [x=LX, y=LY, 'text-anchor'=middle], [Label]),
             forall(nth1(I, Algorithms, A),
                    ( nth1(I, Colours, C),
                      share(What, Rows, P, A, Share),
                      BX is GX + (I - 1) * BarW,
                      BH is Height * Share / 100,
                      BY is Bottom - BH,
                      format(atom(Tip), '~w P=~w: ~1f%', [A, P, Share]),
                      svg_element(Out, rect, [x=BX, y=BY, width=BarW, height=BH, fill=C],
                                  [element(title, [], [Tip])]) )) )).

share(What, Rows, P, A, Share) :-
    (   memberchk(row('50', P, A, N, NK, Hits, Proven, _, _, _, _, _, _, _, _), Rows)
    ->  (   What == hits
        ->  Share is 100 * Hits / max(1, NK)
        ;   Share is 100 * Proven / max(1, N)
        )
    ;   Share = 0
    ).


                 /*******************************
                 *        EXACT VERSUS CP-SAT   *
                 *******************************/

versus_main(Options) :-
    option(limit(Limit), Options, 10),
    option(instances(Which), Options, open),
    must_be(oneof([open, all]), Which),
    versus_instances(Which, Instances),
    length(Instances, N),
    python(Python),
    (   ortools_importable(Python)
    ->  Solvers = [exact, cpsat]
    ;   Solvers = [exact],
        format("ortools is not importable by ~w: exact runs alone~n", [Python])
    ),
    format("Exact versus CP-SAT, ~w instances (~d), ~w s each~n", [Which, N, Limit]),
    findall(V,
            ( member(Instance, Instances),
              versus_instance(Instance, Solvers, Python, Limit, V) ),
            Versus),
    (   Which == open
    ->  Name = 'schedule_versus_cpsat.txt'
    ;   Name = 'schedule_versus_cpsat_all.txt'
    ),
    directory_file_path('out/bench', Name, Relative),
    absolute_file_name(proloop_root(Relative), File),
    nl,
    print_report(File, print_versus(Which, Limit, Solvers, Versus)),
    format("Wrote ~w~n", [File]).

%   versus_instances(+Which, -Instances): the inst/5 terms of the
%   published-open 50- and 100-task instances and of robot.stg, or of
%   every 50- and 100-task instance.

versus_instances(Which, Instances) :-
    published_rows(Rows),
    findall(inst(Set, File, P, Lo, Hi),
            ( member(row(File, P, Lo, Hi), Rows),
              instance_set(File, Set),
              (   Which == all
              ->  Set \== robot
              ;   ( Lo < Hi ; Set == robot )
              ) ),
            Instances).

instance_set(File, Set) :-
    (   sub_atom(File, Before, _, _, '/')
    ->  sub_atom(File, 0, Before, _, Set)
    ;   file_name_extension(Set, _, File)
    ).

python(Python) :-
    absolute_file_name(proloop_root('.venv/bin/python'), Venv),
    (   exists_file(Venv)
    ->  Python = Venv
    ;   absolute_file_name(path(python3), Python, [access(execute)])
    ).

ortools_importable(Python) :-
    catch(( process_create(Python, ['-c', 'import ortools.sat.python.cp_model'],
                           [stdout(null), stderr(null), process(Pid)]),
            process_wait(Pid, exit(0)) ),
          _, fail).

%   versus_instance(+Inst, +Solvers, +Python, +Limit, -Versus): Versus is
%   v(Inst, Exact, CpSat) with each result r(Length, Bound, Status,
%   Seconds), CpSat `none` when it did not run.

versus_instance(inst(Set, File, P, Lo, Hi), Solvers, Python, Limit,
                v(inst(Set, File, P, Lo, Hi), Exact, CpSat)) :-
    absolute_file_name(proloop_root(data/stg/File), Path, [access(read)]),
    read_stg(Path, Problem),
    garbage_collect,
    get_time(T0),
    schedule(Problem, P, schedule(Length, Lower, Status, _),
             [algorithm(exact), time_limit(Limit)]),
    get_time(T1),
    Seconds is T1 - T0,
    Exact = r(Length, Lower, Status, Seconds),
    (   memberchk(cpsat, Solvers)
    ->  cpsat(Python, Path, P, Limit, CpSat)
    ;   CpSat = none
    ),
    format("  ~w P=~w: exact ~w, cpsat ~w~n", [File, P, Exact, CpSat]),
    flush_output.

cpsat(Python, Path, P, Limit, r(Length, Bound, Status, Seconds)) :-
    absolute_file_name(proloop_root('bench/lib/cpsat_schedule.py'), Script,
                       [access(read)]),
    setup_call_cleanup(
        process_create(Python, [Script, Path, P, Limit, 2],
                       [stdout(pipe(Out)), process(Pid)]),
        read_term(Out, Term, []),
        close(Out)),
    process_wait(Pid, Exit),
    (   Exit == exit(0),
        Term = cpsat(Length, Bound, Status, Seconds)
    ->  true
    ;   throw(error(cpsat_failed(Path, P, Exit), _))
    ).

%   A length compares as `shorter`, `equal` or `longer` than CP-SAT's;
%   a CP-SAT run without a schedule counts as longer than any.

compare_length(r(L1, _, _, _), r(L2, _, _, _), Verdict) :-
    (   L2 < 0
    ->  Verdict = shorter
    ;   L1 < L2
    ->  Verdict = shorter
    ;   L1 =:= L2
    ->  Verdict = equal
    ;   Verdict = longer
    ).

print_versus(Which, Limit, Solvers, Versus) :-
    format("Exact scheduler versus CP-SAT (OR-Tools, 2 workers), ~w s each, ~w instances~n",
           [Limit, Which]),
    format("published: best lower bound..best known length; per solver length/bound, \c
            * = proven optimal, seconds~n"),
    format("~w~t~18|~w~t~22|~w~t~33|~w~t~46|~w~t~54|~w~t~67|~w~t~75|~w~n",
           [graph, 'P', published, exact, s, 'cp-sat', s, 'exact is']),
    forall(member(v(inst(_, File, P, Lo, Hi), Exact, CpSat), Versus),
           ( result_text(Exact, ET, ES),
             (   CpSat == none
             ->  CT = '-', CS = '-', Verdict = '-'
             ;   result_text(CpSat, CT, CS),
                 compare_length(Exact, CpSat, Verdict)
             ),
             format("~w~t~18|~w~t~22|~w..~w~t~33|~w~t~46|~w~t~54|~w~t~67|~w~t~75|~w~n",
                    [File, P, Lo, Hi, ET, ES, CT, CS, Verdict]) )),
    nl,
    findall(Set, member(v(inst(Set, _, _, _, _), _, _), Versus), Sets0),
    sort(Sets0, Sets),
    forall(member(Set, Sets), versus_summary(Set, Solvers, Versus)),
    (   memberchk(cpsat, Solvers)
    ->  versus_summary(all, Solvers, Versus),
        versus_target(Versus)
    ;   true
    ).

result_text(r(Length, Bound, Status, Seconds), Text, Time) :-
    (   Status == optimal
    ->  format(atom(Text), '~w*', [Length])
    ;   Length < 0
    ->  format(atom(Text), 'none/~w', [Bound])
    ;   format(atom(Text), '~w/~w', [Length, Bound])
    ),
    format(atom(Time), '~2f', [Seconds]).

versus_summary(Set, Solvers, Versus0) :-
    (   Set == all
    ->  Versus = Versus0
    ;   include(in_set(Set), Versus0, Versus)
    ),
    length(Versus, N),
    aggregate_all(count, member(v(_, r(_, _, optimal, _), _), Versus), ExactProved),
    aggregate_all(sum(S), member(v(_, r(_, _, _, S), _), Versus), ExactTime),
    (   memberchk(cpsat, Solvers)
    ->  aggregate_all(count, member(v(_, _, r(_, _, optimal, _)), Versus), CpProved),
        aggregate_all(sum(S), member(v(_, _, r(_, _, _, S)), Versus), CpTime),
        verdict_count(longer, Versus, Longer),
        verdict_count(shorter, Versus, Shorter),
        format("~w: ~d instances; exact longer on ~d, shorter on ~d; proves ~d vs ~d; \c
                time ~1f s vs ~1f s~n",
               [Set, N, Longer, Shorter, ExactProved, CpProved, ExactTime, CpTime])
    ;   format("~w: ~d instances; exact proves ~d in ~1f s~n",
               [Set, N, ExactProved, ExactTime])
    ).

in_set(Set, v(inst(Set, _, _, _, _), _, _)).

verdict_count(Verdict, Versus, Count) :-
    aggregate_all(count,
                  ( member(v(_, Exact, CpSat), Versus),
                    compare_length(Exact, CpSat, Verdict) ),
                  Count).

%   The target: exact is never longer than CP-SAT and proves at least as
%   many instances optimal.

versus_target(Versus) :-
    verdict_count(longer, Versus, Longer),
    aggregate_all(count, member(v(_, r(_, _, optimal, _), _), Versus), ExactProved),
    aggregate_all(count, member(v(_, _, r(_, _, optimal, _)), Versus), CpProved),
    verdict(( Longer =:= 0, ExactProved >= CpProved ), Verdict),
    format("target, exact never longer and proving at least as many: ~w~n", [Verdict]).
