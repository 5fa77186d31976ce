/*  Scheduling robot tasks on parallel processors, in the style of the
    book's Examples 6.4-6.6.

    swipl -p library=prolog examples/schedule_examples.pl

    Three task graphs of robot tasks (palletising six workpieces,
    assembling two gearboxes, inspecting and sorting five workpieces) get their task times from the RV-M1 joint motion
    model, and are scheduled on 2, 3, 4 and 5 processors.  Prints each
    Gantt chart and writes it as SVG under out/examples/; the allocation
    of the assembly on 3 processors goes to out/examples/assembly_3.pl as
    at/2 facts.
*/

:- use_module(library(apply)).
:- use_module(library(filesex)).
:- use_module(library(lists)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/robot_time)).
:- use_module(library(proloop/gantt)).

:- initialization(main, main).

:- discontiguous task/4, prec/3.


:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../out/examples', Out0),
   retractall(user:file_search_path(example_out, _)),
   assertz(user:file_search_path(example_out, Out0)).

main :-
    absolute_file_name(example_out(.), OutDir),
    make_directory_path(OutDir),
    forall(job(Job, Title),
           ( job_problem(Job, Problem),
             Problem = problem(Tasks, Precs),
             length(Tasks, NT), length(Precs, NP),
             aggregate_all(sum(T), member(task(_, T), Tasks), Work),
             format("~n== ~w: ~d tasks, ~d precedences, ~d time units of work \c
                     (0.1 s each) ==~n", [Title, NT, NP, Work]),
             forall(between(2, 5, P), show(Job, Problem, P, OutDir)) )),
    job_problem(assembly, Assembly),
    schedule(Assembly, 3, S, [algorithm(exact), time_limit(5)]),
    directory_file_path(OutDir, 'assembly_3.pl', AllocationFile),
    write_allocation(S, AllocationFile),
    read_allocation(AllocationFile, Allocation),
    check_allocation(Assembly, Allocation, Checked),
    Checked = schedule(Length, _, _, _),
    format("~nWrote ~w; checked back, it gives length ~w.~n",
           [AllocationFile, Length]).

show(Job, Problem, P, OutDir) :-
    schedule(Problem, P, S, [algorithm(exact), time_limit(5)]),
    format("~n~w on ~d processors~n", [Job, P]),
    gantt(S, [width(100), processors(P)]),
    format(atom(Base), '~w_~d.svg', [Job, P]),
    directory_file_path(OutDir, Base, File),
    gantt_svg(S, File, [processors(P)]).

job_problem(Job, problem(Tasks, Precs)) :-
    findall(Task,
            ( task(Job, Name, Poses, Extra),
              maplist(pose, Poses, Joints),
              robot_task(Name, Joints, Task, [extra(Extra)]) ),
            Tasks),
    findall(prec(A, B), prec(Job, A, B), Precs).

job(palletising, 'Example 1, palletising').
job(assembly, 'Example 2, assembly').
job(inspection, 'Example 3, inspection and sorting').

%   Joint vectors (degrees) of the places the robots move between.

pose(home,     joints(0, 0, 90, 0, 0)).
pose(conveyor, joints(-60, 30, 60, -60, 0)).
pose(reader,   joints(-30, 20, 70, -45, 90)).
pose(buffer,   joints(0, 35, 55, -60, 0)).
pose(pallet_a, joints(50, 40, 40, -50, 0)).
pose(pallet_b, joints(70, 45, 35, -50, 90)).
pose(fixture,  joints(20, 50, 30, -70, 0)).
pose(screwer,  joints(35, 25, 65, -40, 45)).
pose(camera,   joints(-10, 10, 80, -20, 0)).
pose(bin_good, joints(100, 30, 50, -60, 0)).
pose(bin_bad,  joints(-100, 30, 50, -60, 0)).

%   task(Job, Name, Poses, ExtraSeconds): a robot task moving through
%   Poses, plus time for gripping, reading or fastening.  prec(Job, A, B):
%   task A ends before task B starts.

%   Palletising: six workpieces are identified, picked from the conveyor
%   and placed on two pallets; the pallets are wrapped when full.
task(palletising, Name, Poses, Extra) :-
    between(1, 6, I),
    (   I mod 2 =:= 1 -> Pallet = pallet_a ; Pallet = pallet_b ),
    member(Step-Poses-Extra,
           [ read-[home, reader]-0.8,
             pick-[reader, conveyor]-0.5,
             place-[conveyor, Pallet]-0.5 ]),
    numbered(Step, I, Name).
task(palletising, wrap_a, [home, pallet_a, pallet_b], 1.5).
task(palletising, wrap_b, [home, pallet_b, pallet_a], 1.5).

prec(palletising, A, B) :-
    between(1, 6, I),
    member(SA-SB, [read-pick, pick-place]),
    numbered(SA, I, A),
    numbered(SB, I, B).
prec(palletising, Place, Wrap) :-
    between(1, 6, I),
    numbered(place, I, Place),
    (   I mod 2 =:= 1 -> Wrap = wrap_a ; Wrap = wrap_b ).

%   Assembly: two gearboxes are built in the fixture and on the buffer
%   place at the same time, then inspected and packed together.
task(assembly, Name, Poses, Extra) :-
    member(Box-Place, [1-fixture, 2-buffer]),
    member(Step-Poses-Extra,
           [ base-[home, conveyor, Place]-0.6,
             shaft-[home, pallet_a, Place]-1.0,
             gear-[home, pallet_b, Place]-1.2,
             cover-[home, pallet_a, Place]-0.8,
             screw-[home, screwer, Place, screwer, Place]-2.0,
             inspect-[Place, camera]-1.0 ]),
    numbered(Step, Box, Name).
task(assembly, pack, [camera, conveyor, home], 1.0).

prec(assembly, A, B) :-
    member(Box, [1, 2]),
    member(SA-SB, [base-shaft, shaft-gear, base-cover, gear-screw,
                   cover-screw, screw-inspect]),
    numbered(SA, Box, A),
    numbered(SB, Box, B).
prec(assembly, Inspect, pack) :-
    member(Box, [1, 2]),
    numbered(inspect, Box, Inspect).

%   Inspection: five workpieces are taken from the conveyor, looked at
%   by the camera and sorted into bins; a report follows.
task(inspection, Name, Poses, Extra) :-
    between(1, 5, I),
    (   I mod 3 =:= 0 -> Bin = bin_bad ; Bin = bin_good ),
    member(Step-Poses-Extra,
           [ take-[home, conveyor]-0.5,
             look-[conveyor, camera]-1.2,
             sort-[camera, Bin]-0.4 ]),
    numbered(Step, I, Name).
task(inspection, report, [home, reader], 0.6).

prec(inspection, A, B) :-
    between(1, 5, I),
    member(SA-SB, [take-look, look-sort]),
    numbered(SA, I, A),
    numbered(SB, I, B).
prec(inspection, Sort, report) :-
    between(1, 5, I),
    numbered(sort, I, Sort).

numbered(Step, I, Name) :-
    format(atom(Name), '~w_~d', [Step, I]).
