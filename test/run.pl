/*  Runs plunit test files and prints one summary line.

    swipl -p library=prolog test/run.pl -- test/test_a.pl test/test_b.pl ...

    Every file is loaded, all units are run, and the last line printed is
    "plunit: N passed, N failed" (", N skipped" when tests are blocked).
    The exit status is 0 only when nothing failed and every file loaded.
*/

:- use_module(library(plunit)).
:- use_module(library(main)).

:- initialization(main, main).

main(Files) :-
    (   Files == []
    ->  print_message(error, format("test/run.pl: no test files given", [])),
        halt(2)
    ;   true
    ),
    set_test_options([silent(false)]),
    maplist(load_test_file, Files, Loaded),
    (   run_tests
    ->  true
    ;   true
    ),
    plunit:test_summary(_, Summary),
    Failed is Summary.failed + Summary.failed_assertions + Summary.sto,
    exclude(==(true), Loaded, LoadErrors),
    length(LoadErrors, LoadFailures),
    AllFailed is Failed + LoadFailures,
    summary_line(Summary.passed, AllFailed, Summary.blocked),
    (   AllFailed =:= 0
    ->  halt(0)
    ;   halt(1)
    ).

%   A test file that loads with errors or warnings (a syntax error, a
%   directive that failed) counts as a failure: its tests may be missing.
load_test_file(File, Loaded) :-
    flag(proloop_load_problems, _, 0),
    catch(load_files(File, [if(not_loaded)]), Error,
          ( print_message(error, Error), flag(proloop_load_problems, N, N+1) )),
    flag(proloop_load_problems, Problems, 0),
    (   Problems =:= 0
    ->  Loaded = true
    ;   Loaded = error(File)
    ).

:- multifile user:message_hook/3.
user:message_hook(_, Kind, _) :-
    (   Kind == error ; Kind == warning ),
    prolog_load_context(file, _),
    flag(proloop_load_problems, N, N+1),
    fail.

summary_line(Passed, Failed, 0) :-
    !,
    format("plunit: ~d passed, ~d failed~n", [Passed, Failed]).
summary_line(Passed, Failed, Skipped) :-
    format("plunit: ~d passed, ~d failed, ~d skipped~n", [Passed, Failed, Skipped]).
