/*  The example programs as integration tests: each runs as a user would
    run it from a checkout, must exit 0 and print what it is about.
*/
:- module(test_examples, []).
:- use_module(library(plunit)).
:- use_module(library(process)).
:- use_module(library(readutil)).

example_output(Example, Status, Output) :-
    module_property(test_examples, file(Here)),
    file_directory_name(Here, TestDir),
    file_directory_name(TestDir, Top),
    directory_file_path(Top, prolog, Library),
    format(atom(LibraryAlias), 'library=~w', [Library]),
    directory_file_path(Top, examples, ExampleDir),
    directory_file_path(ExampleDir, Example, File),
    setup_call_cleanup(
        process_create(path(swipl), ['-p', LibraryAlias, File],
                       [ stdout(pipe(Out)), stderr(std), cwd(Top), process(Pid) ]),
        read_string(Out, _, Output),
        close(Out)),
    process_wait(Pid, exit(Status)).

runs_and_prints(Example, Fragments) :-
    example_output(Example, Status, Output),
    assertion(Status == 0),
    forall(member(Fragment, Fragments),
           assertion(sub_string(Output, _, _, _, Fragment))).

:- begin_tests(examples).

test(kinematics_tour) :-
    runs_and_prints('kinematics_tour.pl',
                    ["Forward transformation", "Backward transformation",
                     "out of reach", "pure Prolog"]).

test(class_tour) :-
    runs_and_prints('class_tour.pl', ["robot_1", "pos_nr2 = 20"]).

test(two_robots_shared_space) :-
    runs_and_prints('two_robots_shared_space.pl',
                    ["SEQ", "PAR_I", "PAR_II", "PAR_III",
                     "buffer held by one robot at a time: yes",
                     "robot_1 8, robot_2 8"]).

test(schedule_examples) :-
    runs_and_prints('schedule_examples.pl', ["Wrote"]).

test(simple_cell) :-
    runs_and_prints('simple_cell.pl',
                    ["Table holds [w1,w2,w3] (model) and [w1,w2,w3] (cell)",
                     "All workpieces moved"]).

test(plan_and_schedule) :-
    runs_and_prints('plan_and_schedule.pl',
                    ["c_aside transfer(c,north_table)", "after [b,c_aside]",
                     "(optimal, lower bound", "Allocation: [at(",
                     "The run in the simulated cell", "Collisions: 0; goals not met: []",
                     "The tables hold what the goal says"]).

test(sorting_cell) :-
    runs_and_prints('sorting_cell.pl',
                    ["p1 read A", "p6 into bin_b", "sorted:     6 of 6",
                     "collisions: 0", "misplaced:  []",
                     "waits for the buffer_zone section: feeder 0, sorter 6",
                     "All workpieces sorted, no collision",
                     "Wrote out/sorting_cell.svg"]).

test(collision_without_sections) :-
    runs_and_prints('collision_without_sections.pl',
                    ["error state 1 (collision)", "Collision at",
                     "Collision detected, as expected"]).

:- end_tests(examples).
