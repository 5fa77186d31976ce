/*  The scheduling program of the book's Appendix A, from its one goal.

    swipl -p library=prolog examples/book_scheduling.pl

    data/schedule.in is a robot job in the book's layout: the tasks as
    Name/Time, the dependent tasks as chains that run back to back on
    one processor, the processors, the time bound, the classes the
    search plans with, then one precedence pair per line.  The example
    copies it into out/book_scheduling/ and runs bestfirst/0 there, as
    the book's user runs it in the directory of the file: it prints the
    book's Gantt chart and writes allocate.pro.  It then reads
    allocate.pro back, checks it against the problem, says where the
    chains went and shows the same schedule as the default chart.
*/

:- use_module(library(apply)).
:- use_module(library(filesex)).
:- use_module(library(lists)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/bestfirst)).
:- use_module(library(proloop/gantt)).

:- initialization(main, main).

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../data/schedule.in', In),
   directory_file_path(Dir, '../out/book_scheduling', Out),
   retractall(user:file_search_path(book_data, _)),
   retractall(user:file_search_path(book_out, _)),
   assertz(user:file_search_path(book_data, In)),
   assertz(user:file_search_path(book_out, Out)).

main :-
    absolute_file_name(book_data(.), Data, [access(read)]),
    absolute_file_name(book_out(.), Dir),
    make_directory_path(Dir),
    directory_file_path(Dir, 'schedule.in', In),
    copy_file(Data, In),
    read_schedule_in(In, Problem, Processors, Info),
    Problem = problem(Tasks, _),
    length(Tasks, NT),
    memberchk(chains(Chains), Info),
    memberchk(time_bound(Bound), Info),
    memberchk(classes(Classes), Info),
    format("Copied ~w to ~w:~n~d tasks, chains ~q, ~d processors, time bound ~d, \c
            classes ~q.~n", [Data, In, NT, Chains, Processors, Bound, Classes]),
    format("~n?- bestfirst.     % in ~w~n~n", [Dir]),
    setup_call_cleanup(working_directory(Old, Dir),
                       bestfirst,
                       working_directory(_, Old)),
    directory_file_path(Dir, 'allocate.pro', AllocationFile),
    read_allocation(AllocationFile, Allocation),
    check_allocation(Problem, Allocation, Schedule),
    Schedule = schedule(Length, _, _, Slots),
    format("~nWrote ~w; checked back against the problem, it gives length ~d.~n",
           [AllocationFile, Length]),
    forall(member(Chain, Chains), report_chain(Chain, Slots)),
    format("~nThe same schedule as the default chart:~n~n"),
    gantt(Schedule, [width(80), processors(Processors)]).

report_chain(Chain, Slots) :-
    Chain = [First|_],
    last(Chain, Last),
    memberchk(slot(First, P, Start, _), Slots),
    memberchk(slot(Last, P, _, End), Slots),
    format("Chain ~q runs on processor ~d from ~d to ~d.~n", [Chain, P, Start, End]).
