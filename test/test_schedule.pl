:- module(test_schedule, []).
:- use_module(library(plunit)).
:- use_module(lib/allocations).
:- use_module(library(apply)).
:- use_module(library(csv)).
:- use_module(library(lists)).
:- use_module(library(pairs)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/task_graph), [problem_graph/2]).
:- use_module(library(proloop/schedule/model), [search_context/4]).
:- use_module(library(proloop/schedule/list), [list_schedule/3]).
:- use_module(library(proloop/schedule/improve), [new_walk/3, improve_incumbent/5]).
:- use_module(library(proloop/schedule/propagation), [deadline_bound/5, new_shaving/1, shaved_bound/6]).
:- use_module(library(proloop/bestfirst), [bestfirst/0, bestfirst_schedule/4]).
:- use_module(library(proloop/gantt),
              [write_allocation/2, read_allocation/2, check_allocation/3]).
:- use_module(library(filesex)).
:- use_module(lib/text_files).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../data/stg', Data),
   retractall(user:file_search_path(stg_data, _)),
   assertz(user:file_search_path(stg_data, Data)).

stg(Name, Problem) :-
    absolute_file_name(stg_data(Name), Path, [access(read)]),
    read_stg(Path, Problem).

%   published(?Graph, ?P, ?Lower, ?Upper) from optimal.csv.

published(Graph, P, Lower, Upper) :-
    absolute_file_name(stg_data('optimal.csv'), Path, [access(read)]),
    csv_read_file(Path, [_|Rows]),
    member(row(Graph, P, Lower, Upper), Rows).

%   valid_schedule(+Problem, +P, +Schedule) checks everything a schedule
%   promises: every task once with its own time, on a processor 1..P,
%   no two tasks overlapping on a processor, every precedence respected,
%   and a length and bound that fit the slots.

valid_schedule(problem(Tasks, Precs), P,
               schedule(Length, Lower, Status, Slots)) :-
    must_be(list, Slots),
    length(Tasks, N),
    length(Slots, N),
    forall(member(task(Name, Time), Tasks),
           ( aggregate_all(count, member(slot(Name, _, _, _), Slots), 1),
             memberchk(slot(Name, Proc, Start, End), Slots),
             End - Start =:= Time,
             Start >= 0,
             between(1, P, Proc) )),
    forall(member(prec(A, B), Precs),
           ( memberchk(slot(A, _, _, EndA), Slots),
             memberchk(slot(B, _, StartB, _), Slots),
             EndA =< StartB )),
    forall(between(1, P, Proc),
           ( findall(S-E, member(slot(_, Proc, S, E), Slots), Intervals0),
             msort(Intervals0, Intervals),
             no_overlap(Intervals) )),
    foldl([slot(_, _, _, E), M0, M]>>(M is max(M0, E)), Slots, 0, Length),
    Lower =< Length,
    (   Status == optimal
    ->  Lower =:= Length
    ;   Status == feasible
    ).

no_overlap([]).
no_overlap([_]).
no_overlap([_-E1, S2-E2|Rest]) :-
    E1 =< S2,
    no_overlap([S2-E2|Rest]).

algorithms([list(cp_misf), list(hlfet), best_first, exact]).

:- begin_tests(lower_bound).

test(chain) :-
    schedule_lower_bound(problem([task(a, 3), task(b, 4), task(c, 5)],
                                 [prec(a, b), prec(b, c)]), 3, B),
    B == 12.

%   ⌈12/2⌉ = 6, but Fernandez-Bussell sees that [1, 5] must hold 9 units
%   of work and finds the optimum, 7.
test(independent) :-
    schedule_lower_bound(problem([task(a, 3), task(b, 4), task(c, 5)], []), 2, B),
    B == 7.

test(empty) :-
    schedule_lower_bound(problem([], []), 2, B),
    B == 0.

%   Fernandez-Bussell lifts robot.stg above max(CP, work/P) at P=3 and 4.
test(robot_fernandez_bussell, forall(member(P-Expected, [2-1242, 3-843, 4-657, 5-569]))) :-
    stg('robot.stg', Problem),
    schedule_lower_bound(Problem, P, B),
    B == Expected.

test(never_above_optimum) :-
    forall(( published(Graph, P, Lower, Upper),
             sub_atom(Graph, 0, _, _, '50/rand00') ),
           ( stg(Graph, Problem),
             schedule_lower_bound(Problem, P, B),
             assertion(B =< Upper),
             (   Lower == Upper
             ->  assertion(B =< Lower)
             ;   true
             ) )).

%   In a dense layered graph a task waits for a whole layer of more
%   tasks than processors: 14 tasks on 8 processors take two rounds, and
%   the heads strengthened by that load lift the bound from the critical
%   path (32) and work/P (34) to the optimum, 42.
test(layered_load_heads, [B == 42]) :-
    stg('50/rand0110.stg', Problem),
    schedule_lower_bound(Problem, 8, B).

test(open_instances_below_best_known) :-
    forall(( published(Graph, P, Lower, Upper), Lower < Upper ),
           ( stg(Graph, Problem),
             schedule_lower_bound(Problem, P, B),
             assertion(B =< Upper) )).

%   Layered random problems, each task after most of the layer before:
%   the bound never passes the optimum.
test(load_heads_never_above_optimum, forall(between(1, 30, Seed))) :-
    layered_problem(Seed, Problem),
    P is 2 + Seed mod 2,
    schedule_lower_bound(Problem, P, B),
    brute_force(Problem, P, Best),
    assertion(B =< Best).

test(bad_processors, [error(type_error(positive_integer, 0))]) :-
    schedule_lower_bound(problem([], []), 0, _).

test(absurd_processors, [error(domain_error(between(1, 1024), P))]) :-
    P is 10^30,
    schedule_lower_bound(problem([task(a, 1)], []), P, _).

:- end_tests(lower_bound).

:- begin_tests(edge_of_domain).

test(max_processors, [Max == 1024]) :-
    max_processors(Max).

test(absurd_processors, [error(domain_error(between(1, 1024), P))]) :-
    P is 10^30,
    schedule(problem([task(a, 1)], []), P, _, []).

test(most_processors) :-
    Problem = problem([task(a, 2), task(b, 3)], []),
    schedule(Problem, 1024, S, []),
    valid_schedule(Problem, 1024, S),
    S = schedule(3, 3, optimal, _).

test(one_processor_too_many, [error(domain_error(between(1, 1024), 1025))]) :-
    schedule(problem([task(a, 1)], []), 1025, _, []).

test(unbound_priority, [error(instantiation_error)]) :-
    schedule(problem([task(a, 1)], []), 1, _, [algorithm(list(_))]).

test(unbound_time_limit, [error(instantiation_error)]) :-
    schedule(problem([task(a, 1)], []), 1, _, [time_limit(_)]).

test(not_a_number_time_limit, [error(domain_error(timeout, NaN))]) :-
    NaN is nan,
    schedule(problem([task(a, 1)], []), 1, _, [time_limit(NaN)]).

test(time_limit_beyond_floats, [S = schedule(1, 1, optimal, _)]) :-
    Limit is 10^400,
    schedule(problem([task(a, 1)], []), 1, S, [time_limit(Limit)]).

%   Task times beyond the range of floats schedule exactly.
test(times_beyond_floats, forall(( algorithms(As), member(A, As) ))) :-
    T is 10^400,
    Problem = problem([task(a, T), task(b, 3), task(c, T)], [prec(a, b)]),
    schedule(Problem, 2, S, [algorithm(A)]),
    valid_schedule(Problem, 2, S),
    S = schedule(L, _, _, _),
    L =:= T + 3.

%   Deadline propagation refutes lengths at doubling steps: with task
%   times a million times those of robot.stg the gap to the list
%   schedule is a million times wider, and trying it unit by unit would
%   go on long after the time limit.  The bound is on inferences.
test(propagation_respects_time_limit) :-
    stg('robot.stg', problem(Tasks0, Precs)),
    findall(task(N, T), ( member(task(N, T0), Tasks0), T is T0 * 1_000_000 ), Tasks),
    call_with_inference_limit(
        schedule(problem(Tasks, Precs), 4, S, [time_limit(0)]),
        50_000_000, Result),
    Result \== inference_limit_exceeded,
    valid_schedule(problem(Tasks, Precs), 4, S).

%   Tasks of no time start together; their slots list a predecessor
%   first, so the allocation written from them runs.
test(zero_time_slots_predecessor_first) :-
    Problem = problem([task(a, 0), task(b, 0)], [prec(b, a)]),
    schedule(Problem, 1, S, []),
    S = schedule(0, _, _, Slots),
    Slots == [slot(b, 1, 0, 0), slot(a, 1, 0, 0)],
    with_lines_file([], File,
                    ( write_allocation(S, File),
                      read_allocation(File, Allocation) )),
    check_allocation(Problem, Allocation, Checked),
    Checked == S.

:- end_tests(edge_of_domain).

:- begin_tests(valid_schedules).

test(every_algorithm,
     forall(( member(Graph, ['50/rand0000.stg', '50/rand0030.stg', '50/rand0114.stg']),
              member(P, [2, 4, 8]),
              algorithms(As), member(A, As) ))) :-
    stg(Graph, Problem),
    schedule(Problem, P, S, [algorithm(A), time_limit(0.3)]),
    valid_schedule(Problem, P, S).

test(robot, forall(( member(P, [3, 4]), algorithms(As), member(A, As) ))) :-
    stg('robot.stg', Problem),
    schedule(Problem, P, S, [algorithm(A), time_limit(0.3)]),
    valid_schedule(Problem, P, S).

test(zero_times, forall(( algorithms(As), member(A, As) ))) :-
    Problem = problem([task(a, 0), task(b, 2), task(c, 0), task(d, 3), task(e, 0)],
                      [prec(a, b), prec(a, d), prec(b, c), prec(d, c), prec(c, e)]),
    schedule(Problem, 2, S, [algorithm(A)]),
    valid_schedule(Problem, 2, S),
    S = schedule(3, _, optimal, _).

test(empty_problem) :-
    schedule(problem([], []), 3, S, []),
    S == schedule(0, 0, optimal, []).

test(more_processors_than_tasks) :-
    Problem = problem([task(a, 2), task(b, 3)], []),
    schedule(Problem, 5, S, [algorithm(exact)]),
    valid_schedule(Problem, 5, S),
    S = schedule(3, 3, optimal, _).

test(list_is_not_searched) :-
    stg('robot.stg', Problem),
    schedule(Problem, 3, S, [algorithm(list(cp_misf))]),
    S = schedule(Length, 843, feasible, _),
    Length > 843.

%   A list schedule builds the load-aware heads only when the plain
%   chains do not prove it; either way its bound is the root bound.  On
%   rand0100 at P = 3 the critical path and the load bounds stay below
%   121 and only the load-aware heads prove the list schedule optimal.
test(list_bound_is_root_bound,
     forall(( member(Graph-P, ['50/rand0100.stg'-3, '50/rand0110.stg'-8,
                               '50/rand0000.stg'-16, 'robot.stg'-5]),
              member(A, [list(cp_misf), list(hlfet)]) ))) :-
    stg(Graph, Problem),
    schedule(Problem, P, schedule(Length, Lower, Status, _), [algorithm(A)]),
    schedule_lower_bound(Problem, P, Root),
    (   Status == optimal
    ->  assertion(Lower-Root == Length-Length)
    ;   assertion(Lower == Root)
    ).

test(list_proven_by_load_heads, [Length-Lower-Status == 121-121-optimal]) :-
    stg('50/rand0100.stg', Problem),
    schedule(Problem, 3, schedule(Length, Lower, Status, _), [algorithm(list(cp_misf))]).

test(bad_algorithm, [error(domain_error(schedule_algorithm, magic))]) :-
    schedule(problem([], []), 2, _, [algorithm(magic)]).

test(bad_processors, [error(type_error(positive_integer, two))]) :-
    schedule(problem([], []), two, _, []).

test(bad_problem, [error(type_error(problem, foo))]) :-
    schedule(foo, 2, _, []).

:- end_tests(valid_schedules).

%   Brute force over every topological order, each task appended to a
%   chosen processor as early as it can start; that space contains an
%   optimal schedule, so its minimum is the optimum.

brute_force(problem(Tasks, Precs), P, Best) :-
    aggregate_all(min(L), brute_length(Tasks, Precs, P, L), Best).

brute_length(Tasks, Precs, P, Length) :-
    length(Free, P),
    maplist(=(0), Free),
    place(Tasks, Precs, Free, [], Length).

place([], _, Free, _, Length) :-
    max_list(Free, Length).
place(Tasks, Precs, Free0, Done, Length) :-
    select(task(T, D), Tasks, Rest),
    \+ ( member(prec(A, T), Precs), \+ memberchk(A-_, Done) ),
    findall(E, ( member(prec(A, T), Precs), memberchk(A-E, Done) ), Ends),
    max_list([0|Ends], Ready),
    nth1(Proc, Free0, F, Others),
    \+ ( nth1(Prev, Free0, F0), Prev < Proc, F0 == F ),
    Start is max(Ready, F),
    End is Start + D,
    nth1(Proc, Free, End, Others),
    place(Rest, Precs, Free, [T-End|Done], Length).

layered_problem(Seed, problem(Tasks, Precs)) :-
    set_random(seed(Seed)),
    Layers = [[1, 2, 3], [4, 5], [6]],
    findall(task(I, D), ( member(L, Layers), member(I, L), random_between(1, 6, D) ), Tasks),
    findall(prec(A, B),
            ( nextto(L1, L2, Layers), member(A, L1), member(B, L2),
              random(X), X < 0.8 ),
            Precs).

random_problem(Seed, N, problem(Tasks, Precs)) :-
    set_random(seed(Seed)),
    findall(task(I, D), ( between(1, N, I), random_between(1, 6, D) ), Tasks),
    findall(prec(A, B),
            ( between(1, N, B), between(1, N, A), A < B, random(X), X < 0.3 ),
            Precs).

:- begin_tests(optimality).

test(exact_matches_brute_force, forall(between(1, 12, Seed))) :-
    random_problem(Seed, 6, Problem),
    P is 2 + Seed mod 2,
    brute_force(Problem, P, Best),
    schedule(Problem, P, S, [algorithm(exact), time_limit(60)]),
    valid_schedule(Problem, P, S),
    S = schedule(Length, _, Status, _),
    assertion(Status == optimal),
    assertion(Length == Best).

test(best_first_matches_brute_force, forall(between(13, 20, Seed))) :-
    random_problem(Seed, 6, Problem),
    brute_force(Problem, 2, Best),
    schedule(Problem, 2, S, [algorithm(best_first), time_limit(60)]),
    S = schedule(Length, _, Status, _),
    assertion(Status == optimal),
    assertion(Length == Best).

test(robot_exact, forall(member(P-Opt, [2-1242, 3-843, 4-658, 5-569, 8-569]))) :-
    stg('robot.stg', Problem),
    schedule(Problem, P, S, [algorithm(exact), time_limit(60)]),
    valid_schedule(Problem, P, S),
    S = schedule(Length, _, optimal, _),
    Length == Opt.

%   At P=4 the root bound is 657 and the optimum 658: deadline
%   propagation refutes 657 before the search starts.
test(deadline_propagation_closes_robot_4, [Lower-Status == 658-optimal]) :-
    stg('robot.stg', Problem),
    schedule(Problem, 4, schedule(_, Lower, Status, _), [algorithm(best_first), time_limit(60)]).

%   valid_starts(+Context, +Starts, +Length): the Task-Start pairs of a
%   local search start every task once, after its predecessors, with at
%   most P tasks running at any time, and end by Length.

valid_starts(Context, Starts, Length) :-
    Context = ctx(P, N, Times, _, _, _, _, _, _, _, graph(_, _, _, Preds, _, _, _, _)),
    msort(Starts, Sorted),
    findall(I, member(I-_, Sorted), Tasks),
    numlist(1, N, Tasks),
    forall(( member(I-S, Starts), arg(I, Preds, Ps), member(J, Ps) ),
           ( memberchk(J-SJ, Starts), arg(J, Times, DJ), SJ + DJ =< S )),
    forall(( member(I-S, Starts), arg(I, Times, D), D > 0 ),
           ( S + D =< Length,
             aggregate_all(count,
                           ( member(J-SJ, Starts), arg(J, Times, DJ), DJ > 0,
                             SJ =< S, S < SJ + DJ ),
                           Running),
             Running =< P )).

stg_context(Graph, P, Context) :-
    stg(Graph, Problem),
    problem_graph(Problem, G),
    search_context(G, P, cp_misf, Context).

%   The CP/MISF list schedule of 50/rand0094 on 8 processors is 52; the
%   local search, without a time limit, reaches the optimum 51.
test(local_search_reaches_optimum, [Length0-Length == 52-51]) :-
    stg_context('50/rand0094.stg', 8, Context),
    list_schedule(Context, Length0, Starts),
    Incumbent = incumbent(Length0, Starts),
    new_walk(incumbent, 1, Walk),
    improve_incumbent(Context, 51, inf, Walk, Incumbent),
    Incumbent = incumbent(Length, Starts1),
    valid_starts(Context, Starts1, Length).

%   With task times a thousand times those of robot.stg the total work
%   is too large for a profile of time slots: the local search places
%   the tasks in a list of steps instead, and only ever shortens.
test(local_search_long_times) :-
    stg('robot.stg', problem(Tasks0, Precs)),
    findall(task(N, T), ( member(task(N, T0), Tasks0), T is T0 * 1000 ), Tasks),
    Problem = problem(Tasks, Precs),
    problem_graph(Problem, G),
    search_context(G, 3, cp_misf, Context),
    list_schedule(Context, Length0, Starts),
    Incumbent = incumbent(Length0, Starts),
    get_time(Now),
    Stop is Now + 0.5,
    new_walk(incumbent, 1, Walk),
    improve_incumbent(Context, 0, Stop, Walk, Incumbent),
    Incumbent = incumbent(Length, Starts1),
    assertion(Length =< Length0),
    valid_starts(Context, Starts1, Length).

%   On 50/rand0178 at 8 processors propagation stops at the root bound
%   58; shaving refutes 58, proving the schedule of 59 optimal.
test(shaving_refutes_what_propagation_leaves, [B1-B2 == 58-59]) :-
    stg_context('50/rand0178.stg', 8, Context),
    deadline_bound(Context, 58, 59, inf, B1),
    new_shaving(Shaving),
    shaved_bound(Context, B1, 59, inf, Shaving, B2).

test(stg_exact, forall(member(Graph-P, ['50/rand0000.stg'-2, '50/rand0002.stg'-2,
                                        '50/rand0030.stg'-4]))) :-
    once(published(Graph, P, Opt, Opt)),
    stg(Graph, Problem),
    schedule(Problem, P, S, [algorithm(exact), time_limit(60)]),
    S = schedule(Length, _, optimal, _),
    Length == Opt.

:- end_tests(optimality).


:- begin_tests(resources).

%   Two tasks that share a resource never overlap, whatever the algorithm.
resources_respected(Uses, schedule(_, _, _, Slots)) :-
    forall(( member(A-RAs, Uses), member(B-RBs, Uses), A @< B,
             member(R, RAs), memberchk(R, RBs) ),
           ( memberchk(slot(A, _, SA, EA), Slots),
             memberchk(slot(B, _, SB, EB), Slots),
             ( EA =< SB ; EB =< SA ) )).

test(shared_resource_serialises, [Length-Status == 6-optimal]) :-
    Problem = problem([task(a, 3), task(b, 3), task(c, 2), task(d, 2)], [prec(a, c)]),
    Uses = [a-[r], b-[r], c-[q], d-[q]],
    schedule(Problem, 2, S, [resources(Uses)]),
    valid_schedule(Problem, 2, S),
    resources_respected(Uses, S),
    S = schedule(Length, _, Status, _).

test(every_algorithm_respects_resources) :-
    stg('50/rand0000.stg', Problem),
    Problem = problem(Tasks, _),
    findall(T-[Resource],
            ( member(task(T, _), Tasks), T mod 3 =:= 0,
              R is T mod 2, atom_concat(r, R, Resource) ),
            Uses),
    algorithms(Algorithms),
    forall(member(A, Algorithms),
           ( schedule(Problem, 4, S, [algorithm(A), resources(Uses), time_limit(1)]),
             valid_schedule(Problem, 4, S),
             resources_respected(Uses, S),
             S = schedule(Length, Lower, _, _),
             schedule_lower_bound(Problem, 4, Free),
             assertion(Lower >= Free),
             assertion(Lower =< Length) )).

test(resource_bound, [Lower == 9]) :-
    Problem = problem([task(a, 3), task(b, 3), task(c, 3)], []),
    schedule(Problem, 3, schedule(_, Lower, optimal, _), [resources([a-[r], b-[r], c-[r]])]).

test(no_resources_used, [S1 == S2]) :-
    Problem = problem([task(a, 3), task(b, 2)], [prec(a, b)]),
    schedule(Problem, 2, S1, [resources([a-[], b-[]])]),
    schedule(Problem, 2, S2, []).

test(unbound_task, [throws(error(instantiation_error, _))]) :-
    schedule(problem([task(a, 1)], []), 1, _, [resources([_-[r]])]).

test(unknown_task, [throws(error(existence_error(task, zz), _))]) :-
    schedule(problem([task(a, 1)], []), 1, _, [resources([zz-[r]])]).

test(bad_use, [throws(error(type_error(resource_use, a), _))]) :-
    schedule(problem([task(a, 1)], []), 1, _, [resources([a])]).

test(bad_resources, [throws(error(type_error(list(atom), r), _))]) :-
    schedule(problem([task(a, 1)], []), 1, _, [resources([a-r])]).

:- end_tests(resources).


%   The book's program (App. A): bestfirst runs start/2 (scan the file,
%   unpack the chains, classify, best/5), prints the Gantt chart and
%   writes allocate.pro with alloc_table/3, jet/2 writing a chain's
%   tasks apart.

book_schedule_in([ "[a/4, b/3, c/2, d/5, e/3].",
                   "[[c/2, e/3]].",
                   "2.",
                   "100.",
                   "[3/3, 0/5].",
                   "(a, c)",
                   "(b, e)",
                   "(e, d)" ]).

%   in_schedule_dir(+Lines, -Dir, :Goal): Goal runs with a fresh working
%   directory Dir that holds schedule.in with Lines.

in_schedule_dir(Lines, Dir, Goal) :-
    tmp_file(bestfirst, Dir),
    make_directory(Dir),
    directory_file_path(Dir, 'schedule.in', In),
    setup_call_cleanup(
        ( setup_call_cleanup(open(In, write, Out),
                             forall(member(L, Lines), format(Out, "~w~n", [L])),
                             close(Out)),
          working_directory(Old, Dir) ),
        Goal,
        ( working_directory(_, Old),
          delete_directory_and_contents(Dir) )).

read_book_file(Lines, Problem, P, Info) :-
    with_lines_file(Lines, Path, read_schedule_in(Path, Problem, P, Info)).


:- begin_tests(bestfirst).

test(listing_bestfirst_chart_and_allocate_pro) :-
    book_schedule_in(Lines),
    in_schedule_dir(Lines, Dir,
                    ( with_output_to(string(Chart), bestfirst),
                      read_allocation('allocate.pro', Allocation),
                      read_schedule_in('schedule.in', Problem, 2, _),
                      check_allocation(Problem, Allocation, Schedule) )),
    assertion(\+ exists_directory(Dir)),
    contains(Chart, "\nProcessors\n^\n"),
    contains(Chart, "Schedule length 14\n"),
    Schedule = schedule(14, _, _, _),
    length(Allocation, 5).

%   jet/2 writes at(c, P) and at(e, P) for the processor of the chain
%   that unpack/5 made of them.
test(listing_jet_writes_the_chain_apart) :-
    book_schedule_in(Lines),
    in_schedule_dir(Lines, _,
                    ( with_output_to(string(_), bestfirst),
                      read_allocation('allocate.pro', Allocation) )),
    consecutive([c, e], Allocation).

%   unpack/5 makes the chain one task: a successor of its first task
%   waits for the whole chain, which runs back to back.
test(listing_unpack_chain_as_one_task) :-
    read_book_file([ "[p/1, q/5, x/5].", "[[p/1, q/5]].", "2.", "0.", "[].",
                     "(p, x)" ], Problem, 2, Info),
    bestfirst_schedule(Problem, 2, Info, schedule(Length, _, _, Slots)),
    Length == 11,
    memberchk(slot(p, P, 0, 1), Slots),
    memberchk(slot(q, P, 1, 6), Slots),
    memberchk(slot(x, _, 6, 11), Slots).

%   classify/4 hands best/5 the class times: four tasks of class time 1
%   go two to a processor, so d (3) shares one; the real times alone
%   would put a, b and c beside d.
test(listing_classify_search_plans_with_class_times) :-
    Lines = [ "[a/1, b/1, c/1, d/3].", "[].", "2.", "0.", "[0/1]." ],
    read_book_file(Lines, Problem, 2, Info),
    bestfirst_schedule(Problem, 2, Info, schedule(Length, Lower, Status, _)),
    Length == 4,
    Lower == 3,
    Status == feasible,
    bestfirst_schedule(Problem, 2, [classes([])], schedule(Plain, _, _, _)),
    Plain == 3.

%   start/2 hands the time bound to best/5 with the classified tasks:
%   in class times the example takes 15 (a, the chain and d are 5 each,
%   one after another), in real times 14.
test(listing_time_bound_in_class_times) :-
    book_schedule_in(Lines),
    read_book_file(Lines, Problem, 2, Info0),
    selectchk(time_bound(_), Info0, time_bound(15), Info15),
    bestfirst_schedule(Problem, 2, Info15, schedule(14, _, _, _)),
    selectchk(time_bound(_), Info0, time_bound(14), Info14),
    catch(bestfirst_schedule(Problem, 2, Info14, _), E, true),
    E = error(domain_error(time_bound_at_least(15), 14), _),
    error_text(E, Text),
    contains(Text, "No schedule meets the time bound 14").

test(time_bound_0_is_none) :-
    book_schedule_in(Lines),
    read_book_file(Lines, Problem, 2, Info0),
    selectchk(time_bound(_), Info0, time_bound(0), Info),
    bestfirst_schedule(Problem, 2, Info, schedule(14, _, _, _)).

test(listing_bestfirst_too_short_a_bound_writes_nothing) :-
    book_schedule_in(Lines0),
    nth1(4, Lines0, _, Rest),
    nth1(4, Lines, "10.", Rest),
    in_schedule_dir(Lines, _,
                    ( catch(with_output_to(string(_), bestfirst), E, true),
                      ( exists_file('allocate.pro') -> Written = yes ; Written = no ) )),
    E = error(domain_error(time_bound_at_least(15), 10), _),
    Written == no.

test(bestfirst_malformed_file) :-
    book_schedule_in(Lines0),
    nth1(5, Lines0, _, Rest),
    nth1(5, Lines, "[3/3].", Rest),
    in_schedule_dir(Lines, Dir,
                    ( catch(bestfirst, E, true),
                      ( exists_file('allocate.pro') -> Written = yes ; Written = no ) )),
    E = error(syntax_error(task_graph(no_class(task(a), 4))), file(File, 5, _, _)),
    directory_file_path(Dir, 'schedule.in', In),
    same_file(File, In),
    Written == no.

%   With class times of 0 every task plans at time 0; the allocation
%   still lists b, the predecessor, first, whatever the names' order.
test(zero_class_times_keep_precedences) :-
    read_book_file([ "[a/1, b/1].", "[].", "1.", "0.", "[0/0].", "(b, a)" ],
                   Problem, 1, Info),
    bestfirst_schedule(Problem, 1, Info, schedule(2, _, _, Slots)),
    Slots == [slot(b, 1, 0, 1), slot(a, 1, 1, 2)].

test(unknown_chain_task, [error(existence_error(task, z))]) :-
    bestfirst_schedule(problem([task(a, 1)], []), 1, [chains([[a, z]])], _).

test(empty_chain, [error(domain_error(chain, []))]) :-
    bestfirst_schedule(problem([task(a, 1)], []), 1, [chains([[]])], _).

test(task_in_two_chains, [error(permission_error(chain, task, a))]) :-
    bestfirst_schedule(problem([task(a, 1), task(b, 1)], []), 1,
                       [chains([[a, b], [a]])], _).

test(unclassified_task, [error(existence_error(class, task(a)-4))]) :-
    bestfirst_schedule(problem([task(a, 4)], []), 1, [classes([3/3])], _).

:- end_tests(bestfirst).

contains(Text, Part) :-
    sub_string(Text, _, _, _, Part),
    !.

error_text(Error, Text) :-
    phrase(prolog:translate_message(Error), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).
