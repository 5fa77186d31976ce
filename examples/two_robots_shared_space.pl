/*  Two robots that share a buffer place, with each message operator.

    swipl examples/two_robots_shared_space.pl      (pack installed)
    swipl -p library=prolog examples/two_robots_shared_space.pl

    Each robot works in cycles: it fetches a part at its own place, moves
    into the shared buffer, where its space overlaps the other robot's,
    puts the part down and leaves.  The buffer is a critical section, so
    the robots never are in it together.  Robots "move" by taking time and
    logging; the same program runs with SEQ, PAR_I, PAR_II and PAR_III,
    and the logs show how the four operators interleave the robots.
*/

:- use_module(library(proloop)).
:- use_module(library(apply)).
:- use_module(library(lists)).

:- initialization(main, main).

:- critical_section(buffer, [region(box(250, -60, 0, 350, 60, 150))]).

:- dynamic
    log_entry/3,                        % Milliseconds, Robot, Event
    started/1.                          % Time the current run started

class(robot, object, [parts = 0]).

method(work(Cycles)) :-
    forall(between(1, Cycles, Cycle), self :: cycle(Cycle)).

method(cycle(Cycle)) :-
    self :: move(own_place, Cycle),
    with_critical_section(buffer,
                          ( self :: move(buffer, Cycle),
                            self :: put_part,
                            self :: move(leaving_buffer, Cycle) )),
    self :: move(own_place, Cycle).

method(move(Place, Cycle)) :-
    note(self, at(Place, Cycle)),
    sleep(0.004).

method(put_part) :-
    exclusive(( get_val(parts, N), N1 is N + 1, set_val(parts, N1) )).

method(work_and_report(Cycles, Queue)) :-
    self :: work(Cycles),
    thread_send_message(Queue, done(self)).

% The cell runs both robots: PAR_I runs the two messages of its list,
% one per robot, at the same time.
class(cell, object, []).

method(run(Robot, Cycles)) :-
    Robot :: work(Cycles).

:- robot :: create(robot_1, none).
:- robot :: create(robot_2, none).
:- cell :: create(the_cell, none).

note(Robot, Event) :-
    get_time(Now),
    started(Start),
    Ms is round((Now - Start) * 1000),
    assertz(log_entry(Ms, Robot, Event)).

main :-
    Cycles = 2,
    format("Two robots, ~d cycles each, sharing the critical section `buffer`~n", [Cycles]),
    run_with('SEQ: robot_1 :: work, then robot_2 :: work',
             ( robot_1 :: work(Cycles), robot_2 :: work(Cycles) )),
    run_with('PAR_I: the_cell :& [run(robot_1), run(robot_2)]',
             the_cell :& [run(robot_1, Cycles), run(robot_2, Cycles)]),
    run_with('PAR_II: robot_1 :<<: work, robot_2 :<<: work, sync',
             ( robot_1 :<<: work(Cycles), robot_2 :<<: work(Cycles), sync )),
    run_with('PAR_III: robot_1 :<< work, robot_2 :<< work (each reports when done)',
             par_iii(Cycles)),
    robot_1 :: get_val(parts, P1),
    robot_2 :: get_val(parts, P2),
    format("~nParts put into the buffer: robot_1 ~d, robot_2 ~d~n", [P1, P2]),
    (   log_problem(_)
    ->  format("The buffer was shared: the critical section failed~n"),
        halt(1)
    ;   true
    ).

:- dynamic log_problem/1.

%   PAR_III answers nothing: the robots report through a queue.
par_iii(Cycles) :-
    message_queue_create(Queue),
    robot_1 :<< work_and_report(Cycles, Queue),
    robot_2 :<< work_and_report(Cycles, Queue),
    thread_get_message(Queue, done(_)),
    thread_get_message(Queue, done(_)),
    message_queue_destroy(Queue).

run_with(Title, Goal) :-
    retractall(log_entry(_, _, _)),
    get_time(Start),
    retractall(started(_)),
    assertz(started(Start)),
    call(Goal),
    get_time(End),
    Ms is round((End - Start) * 1000),
    format("~n~w  (~d ms)~n", [Title, Ms]),
    format("  ~t~w~6|     ~w~t~40|~w~n", [time, robot_1, robot_2]),
    findall(T-R-E, log_entry(T, R, E), Entries),
    forall(member(T-R-E, Entries), print_entry(T, R, E)),
    (   buffer_exclusive(Entries)
    ->  format("  buffer held by one robot at a time: yes~n")
    ;   format("  buffer held by one robot at a time: NO~n"),
        assertz(log_problem(Title))
    ).

print_entry(T, robot_1, E) :-
    format("  ~t~d~6| ms  ~w~n", [T, E]).
print_entry(T, robot_2, E) :-
    format("  ~t~d~6| ms  ~t~40|~w~n", [T, E]).

%   The log is in the order the events happened.  Between a robot's
%   arrival in the buffer and its leaving in the same cycle, no other
%   robot arrives there.
buffer_exclusive(Entries) :-
    \+ ( append(_, [_-R-at(buffer, C)|Rest], Entries),
         append(Inside, [_-R-at(leaving_buffer, C)|_], Rest),
         member(_-Other-at(buffer, _), Inside),
         Other \== R ).
