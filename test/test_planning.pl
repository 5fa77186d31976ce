/*  Tests of the planning class (library(proloop/classes/planning)): tasks
    derived from goals, estimates, schedules, allocations and runs in the
    simulated cell.
*/
:- module(test_planning, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(aggregate)).
:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).

%   with_world(+Stacks, :Goal) runs Goal with the tables tp_left and
%   tp_right and the workpieces of Stacks, Table-[Bottom, ..., Top], as
%   models without a cell, and the planner tp_planner (aside tp_right).
with_world(Stacks, Goal) :-
    setup_call_cleanup(create_world(Stacks), Goal,
                       destroy_instances([workpiece, table, planning])).

create_world(Stacks) :-
    (table) :: create(tp_left, none),
    (table) :: create(tp_right, none),
    planning :: create(tp_planner, none),
    tp_planner :: set_val(aside, tp_right),
    forall(member(Table-Workpieces, Stacks), create_stack(Workpieces, Table)).

create_stack([], _).
create_stack([W|Ws], Below) :-
    workpiece :: create(W, none),
    Below :: put(W),
    create_stack(Ws, W).

destroy_instances(Classes) :-
    forall(( instance_of(Object, Class),
             memberchk(Class, Classes) ),
           catch(Object :: destroy, _, true)).

tasks(Goal, Jobs, Precedences) :-
    tp_planner :: tasks(Goal, Jobs, Precedences).

:- begin_tests(planning_tasks).

test(goal_already_met, [Jobs-Precs == []-[]]) :-
    with_world([tp_left-[tp_a, tp_b]],
               tasks([stack(tp_left, [tp_a, tp_b])], Jobs, Precs)).

test(reverse_a_stack, [Jobs-Precs == [ job(tp_a, transfer(tp_a, tp_b)),
                                       job(tp_b, transfer(tp_b, tp_right)) ]-
                                     [prec(tp_b, tp_a)]]) :-
    with_world([tp_left-[tp_a, tp_b]],
               tasks([stack(tp_right, [tp_b, tp_a])], Jobs, Precs)).

test(move_a_tower_through_aside,
     [Jobs-Precs == [ job(tp_e, transfer(tp_e, tp_right)),
                      job(tp_f_aside, transfer(tp_f, tp_left)),
                      job(tp_f, transfer(tp_f, tp_e)) ]-
                    [prec(tp_e, tp_f), prec(tp_f_aside, tp_e), prec(tp_f_aside, tp_f)]]) :-
    with_world([tp_left-[tp_e, tp_f]],
               ( tp_planner :: set_val(aside, tp_left),
                 tasks([stack(tp_right, [tp_e, tp_f])], Jobs, Precs) )).

test(blocker_without_goal_goes_aside,
     [Jobs-Precs == [ job(tp_a, transfer(tp_a, tp_right)),
                      job(tp_x, transfer(tp_x, tp_right)) ]-
                    [prec(tp_x, tp_a)]]) :-
    with_world([tp_left-[tp_a, tp_x]],
               tasks([on(tp_a, tp_right)], Jobs, Precs)).

test(target_cleared_first,
     [Jobs-Precs == [ job(tp_w, transfer(tp_w, tp_a)),
                      job(tp_x, transfer(tp_x, tp_right)) ]-
                    [prec(tp_x, tp_w)]]) :-
    with_world([tp_left-[tp_a, tp_x], tp_right-[tp_w]],
               tasks([on(tp_w, tp_a)], Jobs, Precs)).

test(what_lies_on_a_staying_target_stays, [Jobs-Precs == [job(tp_w, transfer(tp_w, tp_a))]-[]]) :-
    with_world([tp_left-[tp_a, tp_b], tp_right-[tp_w]],
               tasks([on(tp_w, tp_left)], Jobs0, Precs0)),
    Jobs0 == [job(tp_w, transfer(tp_w, tp_left))],
    Precs0 == [],
    with_world([tp_left-[tp_a], tp_right-[tp_w]],
               tasks([on(tp_w, tp_a)], Jobs, Precs)).

test(swap_two_places,
     [Jobs-Precs == [ job(tp_a_aside, transfer(tp_a, tp_right)),
                      job(tp_a, transfer(tp_a, point(50, 0, 15))),
                      job(tp_b, transfer(tp_b, point(0, 0, 15))) ]-
                    [prec(tp_a_aside, tp_a), prec(tp_a_aside, tp_b), prec(tp_b, tp_a)]]) :-
    with_world([tp_left-[tp_a], tp_left-[tp_b]],
               ( tp_a :: located(point(0, 0, 15)),
                 tp_b :: located(point(50, 0, 16)),
                 tasks([at(tp_a, point(50, 0, 15)), at(tp_b, point(0, 0, 15))], Jobs, Precs) )).

test(at_a_place_already, [Jobs == []]) :-
    with_world([tp_left-[tp_a]],
               ( tp_a :: located(point(0, 0, 15)),
                 tasks([at(tp_a, point(5, -5, 20))], Jobs, _) )).

test(place_not_a_point, [throws(error(domain_error(cell_point, tp_left), _))]) :-
    with_world([tp_left-[tp_a]], tasks([at(tp_a, tp_left)], _, _)).

test(two_workpieces_at_one_place,
     [throws(error(domain_error(consistent_goal, [at(tp_a, point(0, 0, 15)),
                                                  at(tp_b, point(3, 0, 15))]), _))]) :-
    with_world([tp_left-[tp_a], tp_left-[tp_b]],
               tasks([at(tp_a, point(0, 0, 15)), at(tp_b, point(3, 0, 15))], _, _)).

test(no_aside_model, [throws(error(existence_error(aside_model, tp_x), _))]) :-
    with_world([tp_left-[tp_a, tp_x]],
               ( tp_planner :: set_val(aside, none),
                 tasks([on(tp_a, tp_right)], _, _) )).

test(two_goals_for_one_workpiece,
     [throws(error(domain_error(consistent_goal, [on(tp_a, tp_left), on(tp_a, tp_right)]), _))]) :-
    with_world([tp_left-[tp_a]],
               tasks([on(tp_a, tp_left), on(tp_a, tp_right)], _, _)).

test(goal_in_a_circle, [throws(error(domain_error(acyclic_goal, [tp_a, tp_b, tp_a]), _))]) :-
    with_world([tp_left-[tp_a], tp_right-[tp_b]],
               tasks([on(tp_a, tp_b), on(tp_b, tp_a)], _, _)).

test(unknown_workpiece, [throws(error(existence_error(workpiece, tp_zz), _))]) :-
    with_world([], tasks([on(tp_zz, tp_left)], _, _)).

test(unknown_target, [throws(error(existence_error(environment_model, nowhere), _))]) :-
    with_world([tp_left-[tp_a]], tasks([on(tp_a, nowhere)], _, _)).

test(bad_goal, [throws(error(domain_error(planning_goal, lift(tp_a)), _))]) :-
    with_world([tp_left-[tp_a]], tasks([lift(tp_a)], _, _)).

test(goal_not_a_list, [throws(error(type_error(list, on(tp_a, tp_right)), _))]) :-
    with_world([tp_left-[tp_a]], tasks(on(tp_a, tp_right), _, _)).

test(stacks_unfold, [Pairs == [tp_a-tp_left, tp_b-tp_a, tp_c-tp_right]]) :-
    with_world([tp_right-[tp_a, tp_b, tp_c]],
               tp_planner :: goal_relation([stack(tp_left, [tp_a, tp_b]), on(tp_c, tp_right)],
                                           Pairs)).

test(no_robots, [throws(error(existence_error(planning_robots, tp_planner), _))]) :-
    with_world([tp_left-[tp_a]], tp_planner :: plan([on(tp_a, tp_right)], _)).

test(robot_not_a_robot, [throws(error(type_error(robot_instance, tp_left), _))]) :-
    with_world([tp_left-[tp_a]],
               tp_planner :: [set_val(robots, [tp_left]), plan([on(tp_a, tp_right)], _)]).

:- end_tests(planning_tasks).


%   The shipped two-table cell with a stack of two on the north table,
%   two workpieces on the south table and one out of reach.

planning_workpieces([ workpiece(tp_a, [at(225, 160, 95)]),
                      workpiece(tp_b, [at(225, 160, 125)]),
                      workpiece(tp_c, [at(225, -210, 95)]),
                      workpiece(tp_d, [at(275, -210, 95)]),
                      workpiece(tp_far, [at(-300, 0, 95)]) ]).

with_planning_cell(Cell, Goal) :-
    setup_call_cleanup(open_planning_cell(Cell), Goal, close_planning_cell(Cell)).

open_planning_cell(Cell) :-
    forall(between(1, 4, Port), disconnect_port(Port)),
    cell_two_tables_description(Tables),
    planning_workpieces(Workpieces),
    append(Tables, Workpieces, Description),
    cell_open(Description, Cell, [mode(fast)]),
    connect_cell_ports(Cell, _),
    rv_m1 :: create(tp_robot1, 1),
    rv_m1 :: create(tp_robot2, 2),
    tp_robot1 :: [speed(9), set_val(rest, point(130, 0, 340)), move(point(130, 0, 340))],
    tp_robot2 :: [speed(9), set_val(rest, point(370, 0, 340)), move(point(370, 0, 340))],
    forall(member(T-Device, [tp_north-north_table, tp_south-south_table]),
           ( (table) :: create(T, none), T :: from_cell(Cell, Device) )),
    forall(member(W-On, [tp_a-tp_north, tp_b-tp_a, tp_c-tp_south, tp_d-tp_south]),
           ( workpiece :: create(W, none), W :: from_cell(Cell, W), On :: put(W) )),
    planning :: create(tp_planner, none),
    tp_planner :: [ set_val(robots, [tp_robot1, tp_robot2]), set_val(aside, tp_south) ].

close_planning_cell(Cell) :-
    destroy_instances([workpiece, table, planning, rv_m1]),
    forall(between(1, 4, Port), disconnect_port(Port)),
    catch(cell_close(Cell), _, true).

%   A schedule is valid when every task has one slot as long as the task,
%   no processor runs two tasks at once and every precedence holds.
valid_schedule(problem(Tasks, Precs), schedule(Length, Lower, _, Slots)) :-
    length(Tasks, N),
    length(Slots, N),
    forall(member(task(T, Time), Tasks),
           ( member(slot(T, _, S, E), Slots), E - S =:= Time )),
    forall(member(prec(A, B), Precs),
           ( memberchk(slot(A, _, _, EA), Slots), memberchk(slot(B, _, SB, _), Slots),
             EA =< SB )),
    forall(( select(slot(_, P, S1, E1), Slots, Rest), member(slot(_, P, S2, E2), Rest) ),
           ( E1 =< S2 ; E2 =< S1 )),
    aggregate_all(max(E), member(slot(_, _, _, E), Slots), Length),
    Lower =< Length.

goal([stack(tp_south, [tp_b, tp_a]), on(tp_d, tp_c)]).

:- begin_tests(planning_cell).

test(estimate_grows_with_distance) :-
    with_planning_cell(_,
        ( tp_robot1 :: estimate(transfer(point(225, 160, 95), point(275, 160, 95)), Near),
          tp_robot1 :: estimate(transfer(point(225, 160, 95), point(275, -210, 95)), Far),
          assertion(Near > 0.9),
          assertion(Far > Near) )).

test(estimate_out_of_reach,
     [throws(error(domain_error(reachable_point, point(-300, 0, 155)), _))]) :-
    with_planning_cell(_,
        tp_robot1 :: estimate(transfer(point(-300, 0, 95), point(275, 160, 95)), _)).

test(plan_is_a_valid_schedule) :-
    with_planning_cell(_,
        ( goal(Goal),
          tp_planner :: plan(Goal, Plan),
          Plan = plan(Problem, Schedule, Assignment),
          Problem = problem(Tasks, Precs),
          assertion(valid_schedule(Problem, Schedule)),
          pairs_keys_values(Assignment, Robots, JobLists),
          assertion(Robots == [tp_robot1, tp_robot2]),
          append(JobLists, Jobs),
          findall(T, member(job(T, _, _), Jobs), Assigned),
          findall(T, member(task(T, _), Tasks), All),
          msort(Assigned, Sorted),
          msort(All, Sorted),
          assertion(memberchk(prec(tp_b, tp_a), Precs)),
          tp_planner :: allocation(Plan, Allocation),
          length(Allocation, Count),
          length(All, Count),
          forall(member(at(T, R), Allocation),
                 ( member(R-RJobs, Assignment), memberchk(job(T, _, _), RJobs) )) )).

test(task_out_of_reach,
     [throws(error(permission_error(perform, task(tp_far, transfer(tp_far, tp_north)),
                                    tp_robot1), _))]) :-
    with_planning_cell(Cell,
        ( workpiece :: create(tp_far, none),
          tp_far :: from_cell(Cell, tp_far),
          tp_planner :: plan([on(tp_far, tp_north)], _) )).

test(execute_reaches_the_goal) :-
    with_planning_cell(Cell,
        ( goal(Goal),
          tp_planner :: [plan(Goal, Plan), execute(Plan, Run)],
          Run = run(Seconds, Done),
          assertion(Seconds > 0),
          Plan = plan(problem(Tasks, Precs), _, _),
          forall(member(task(T, _), Tasks), assertion(memberchk(done(T, _, _, _), Done))),
          forall(member(prec(A, B), Precs),
                 ( memberchk(done(A, _, _, EA), Done), memberchk(done(B, _, SB, _), Done),
                   assertion(EA =< SB) )),
          cell_events(Cell, Events),
          assertion(\+ memberchk(event(_, collision(_, _, _)), Events)),
          cell_workpieces(Cell, Positions),
          memberchk(workpiece(tp_a, _, point(XA, YA, ZA), free), Positions),
          memberchk(workpiece(tp_b, _, point(XB, YB, ZB), free), Positions),
          assertion(abs(XA - XB) < 10), assertion(abs(YA - YB) < 10),
          assertion(abs(ZA - ZB - 30) < 5),
          assertion(YB < -130),
          memberchk(workpiece(tp_c, _, point(XC, YC, ZC), free), Positions),
          memberchk(workpiece(tp_d, _, point(XD, YD, ZD), free), Positions),
          assertion(abs(XC - XD) < 10), assertion(abs(YC - YD) < 10),
          assertion(abs(ZD - ZC - 30) < 5),
          tp_a :: get_val(holder, HolderA),
          assertion(HolderA == tp_b),
          tp_planner :: run_schedule(Plan, Run, RunSchedule),
          RunSchedule = schedule(_, _, feasible, Slots),
          length(Slots, N),
          length(Tasks, N) )).

test(jobs_waiting_for_each_other, [throws(time_limit_exceeded)]) :-
    Plan = plan(problem([task(x, 1), task(y, 1)], []), schedule(1, 1, feasible, []),
                [ tp_robot1-[job(x, transfer(tp_a, tp_south), [y])],
                  tp_robot2-[job(y, transfer(tp_c, tp_north), [x])] ]),
    current_prolog_flag(proloop_timeout, Timeout),
    with_planning_cell(_,
        setup_call_cleanup(set_prolog_flag(proloop_timeout, 0.5),
                           tp_planner :: execute(Plan, _),
                           set_prolog_flag(proloop_timeout, Timeout))).

test(failing_job_stops_the_run,
     [throws(error(failed_task(x, holding(tp_nothing)), tp_robot1))]) :-
    Plan = plan(problem([task(x, 1), task(y, 1)], [prec(x, y)]), schedule(2, 2, feasible, []),
                [ tp_robot1-[job(x, holding(tp_nothing), [])],
                  tp_robot2-[job(y, holding(_), [x])] ]),
    with_planning_cell(_, tp_planner :: execute(Plan, _)).

test(bad_plan, [throws(error(type_error(plan, nothing), _))]) :-
    with_planning_cell(_, tp_planner :: execute(nothing, _)).

test(execute_swaps_two_places) :-
    with_planning_cell(Cell,
        ( tp_planner :: [ plan([at(tp_c, point(275, -210, 95)), at(tp_d, point(225, -210, 95))],
                               Plan),
                          execute(Plan, _) ],
          Plan = plan(problem(Tasks, _), _, _),
          length(Tasks, 3),
          cell_workpieces(Cell, Positions),
          memberchk(workpiece(tp_c, _, point(XC, YC, _), free), Positions),
          memberchk(workpiece(tp_d, _, point(XD, YD, _), free), Positions),
          assertion(abs(XC - 275) < 5), assertion(abs(YC + 210) < 5),
          assertion(abs(XD - 225) < 5), assertion(abs(YD + 210) < 5) )).

test(execute_reports_a_robot_error, [throws(error(rvm1_error(_, 2, _), _))]) :-
    with_planning_cell(_,
        ( goal(Goal),
          tp_planner :: plan(Goal, Plan),
          tp_robot1 :: set_val(rest, point(-300, 0, 95)),   % out of reach
          tp_robot2 :: set_val(rest, point(800, 0, 95)),
          tp_planner :: execute(Plan, _) )).

:- end_tests(planning_cell).
