/*  The sorting cell: two RV-M1 arms sort workpieces into bins by barcode.

    swipl examples/sorting_cell.pl                 (pack installed)
    swipl -p library=prolog examples/sorting_cell.pl

    The default simulated cell (library(proloop/cell)): a conveyor brings
    workpieces one at a time past a barcode reader to arm1.  The belt stops
    at the reader, which is read until it gives a code (its read and
    system errors are injected at random, so some reads are retried).
    arm1 (robot feeder) picks each workpiece at the end of the belt and
    puts it on the buffer table, where the spaces of the two arms
    overlap; arm2 (robot sorter) takes it from there into the bin for its
    code.  The buffer region is a critical section: each arm enters it
    when it moves into the region and leaves it when it has moved out, so
    the two arms are never in it together.  The two arms work at the same
    time (PAR_II), handing the workpieces over through the buffer, which
    holds one at a time.  The feeder tells the sorter which workpiece comes
    as soon as it is above the buffer, and the sorter moves there at once:
    the critical section holds it back until the feeder has left, so the
    two arms never meet (examples/collision_without_sections.pl shows
    what happens without it).

    It prints a line per workpiece and a summary, writes the cell and its
    timeline as SVG under out/, and exits 0 when every workpiece lies in
    the bin for its code and no collision happened.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(filesex), [make_directory_path/1]).

:- initialization(main, main).

%   The workpieces the conveyor brings, with their barcodes.
arrival(p1, 'A').
arrival(p2, 'B').
arrival(p3, 'C').
arrival(p4, 'A').
arrival(p5, 'C').
arrival(p6, 'B').

bin_codes(bin_a, ['A']).
bin_codes(bin_b, ['B']).
bin_codes(bin_c, ['C', unreadable]).   % and the rejects

max_reads(6).

%   The feeding arm: conveyor, reader, and the buffer side of the cell.
class(feeding_arm, rv_m1, [retried = 0]).

%   The sorter stops at `done`, also when feeding failed: sync/0 then
%   reports the failure instead of waiting for the sorter forever.
method(feed(Cell, Workpieces, Handover)) :-
    Handover = handover(_, Filled),
    call_cleanup(( self :: speed(9),
                   forall(member(Workpiece-Code, Workpieces),
                          self :: feed_one(Cell, Workpiece, Code, Handover)) ),
                 thread_send_message(Filled, done)).

method(feed_one(Cell, Workpiece, Code, handover(Free, Filled))) :-
    belt :: start_point(Start),
    Start = point(X, Y, Z),
    cell_add_workpiece(Cell, workpiece(Workpiece, [at(X, Y, Z), barcode(Code)])),
    workpiece :: create(Workpiece, none),
    Workpiece :: located(Start),
    belt :: put(Workpiece),
    self :: convey(Cell, Start, point(0, -300, 116)),
    max_reads(MaxReads),
    scanner :: read_retrying(MaxReads, Result, Failures),
    length(Failures, Retries),
    exclusive(( get_val(retried, R0), R is R0 + Retries, set_val(retried, R) )),
    (   Result = code(Read)
    ->  true
    ;   Read = unreadable
    ),
    Workpiece :: identified(Read),
    belt :: end_point(End),
    self :: convey(Cell, point(0, -300, 116), End),
    Workpiece :: located(End),
    self :: pick(Workpiece),
    thread_get_message(Free, free),
    self :: move(point(350, 0, 200)),
    thread_send_message(Filled, Workpiece),
    self :: [place(buffer_table), move(point(135, -300, 200))],
    cell_time(Cell, Time),
    progress(Time, Workpiece, 'read ~w, on the buffer'-[Read], retries(Retries)).

%   Runs the belt until a workpiece at From has come to To, and stops it
%   there; the stopper at the belt's end holds it in any case.
method(convey(Cell, From, To)) :-
    belt :: travel_time(From, To, Seconds),
    cell_set_conveyor_speed(Cell, conveyor, 100),
    cell_wait(Cell, Seconds),
    cell_set_conveyor_speed(Cell, conveyor, 0),
    cell_wait(Cell, 0.2).

%   The sorting arm: from the buffer into the bins.
class(sorting_arm, rv_m1, [sorted = 0]).

method(sort_from(Cell, Handover, Bins)) :-
    self :: speed(9),
    Handover = handover(Free, Filled),
    thread_get_message(Filled, Next),
    (   Next == done
    ->  true
    ;   self :: [move(point(350, 0, 200)), pick(Next)],
        thread_send_message(Free, free),
        Next :: get_val(code, Code),
        (   member(Bin, Bins),
            Bin :: accepts(Code)
        ->  true
        ),
        self :: place(Bin),
        exclusive(( get_val(sorted, S0), S is S0 + 1, set_val(sorted, S) )),
        cell_time(Cell, Time),
        progress(Time, Next, 'into ~w'-[Bin], none),
        self :: sort_from(Cell, Handover, Bins)
    ).

progress(Time, Workpiece, Format-Arguments, Retries) :-
    format(string(What), Format, Arguments),
    (   Retries = retries(1)
    ->  Note = " (1 read retried)"
    ;   Retries = retries(N), N > 1
    ->  format(string(Note), " (~d reads retried)", [N])
    ;   Note = ""
    ),
    format("  ~t~1f~7| s  ~w ~w~w~n", [Time, Workpiece, What, Note]),
    flush_output.

main :-
    set_prolog_flag(proloop_timeout, 60),   % a stuck arm is an error, not a hang
    get_time(WallStart),
    cell_open(default, Cell, [mode(fast), seed(3)]),
    cell_set_conveyor_speed(Cell, conveyor, 0),
    cell_reader_faults(Cell, reader, probability(0.3, 0.1)),
    connect_cell_ports(Cell, Ports),
    Ports = [1-arm(Cell, arm1), 2-arm(Cell, arm2), 3-reader(Cell, reader)],
    feeding_arm :: create(feeder, 1),
    sorting_arm :: create(sorter, 2),
    barcode_reader :: create(scanner, 3),
    set_up_models(Cell, Bins),
    findall(W-C, arrival(W, C), Workpieces),
    length(Workpieces, Count),
    format("Sorting cell: ~d workpieces, conveyor -> reader -> feeder -> buffer -> sorter -> bins~n",
           [Count]),
    message_queue_create(Free),
    message_queue_create(Filled),
    thread_send_message(Free, free),
    Handover = handover(Free, Filled),
    feeder :<<: feed(Cell, Workpieces, Handover),
    sorter :<<: sort_from(Cell, Handover, Bins),
    sync,
    get_time(WallEnd),
    cell_time(Cell, SimTime),
    Wall is WallEnd - WallStart,
    check_and_report(Cell, Workpieces, SimTime, Wall, Right),
    make_directory_path(out),
    cell_svg(Cell, 'out/sorting_cell.svg'),
    cell_timeline_svg(Cell, 'out/sorting_cell_timeline.svg'),
    format("Wrote out/sorting_cell.svg and out/sorting_cell_timeline.svg~n"),
    cell_close(Cell),
    (   Right == true
    ->  true
    ;   halt(1)
    ).

set_up_models(Cell, Bins) :-
    conveyor :: create(belt, none),
    belt :: from_cell(Cell, conveyor),
    (table) :: create(buffer_table, none),
    buffer_table :: from_cell(Cell, buffer),
    findall(Bin, bin_codes(Bin, _), Bins),
    forall(bin_codes(Bin, Codes),
           ( bin :: create(Bin, none),
             Bin :: [from_cell(Cell, Bin), set_val(codes, Codes)] )).

check_and_report(Cell, Workpieces, SimTime, Wall, Right) :-
    sorter :: get_val(sorted, Sorted),
    feeder :: get_val(retried, Retried),
    scanner :: statistics(Reads, Failed),
    cell_events(Cell, Events),
    include([event(_, What)]>>(What = collision(_, _, _)), Events, Collisions),
    length(Collisions, CollisionCount),
    cell_workpieces(Cell, Positions),
    partition(in_its_bin(Cell, Positions), Workpieces, _, Misplaced),
    length(Workpieces, Count),
    Speedup is SimTime / max(Wall, 0.001),
    format("~nSummary~n"),
    format("  sorted:     ~d of ~d~n", [Sorted, Count]),
    format("  retried:    ~d reads (~d reads, ~d failed)~n", [Retried, Reads, Failed]),
    format("  collisions: ~d~n", [CollisionCount]),
    feeder :: get_val(section_waits, FeederWaits),
    sorter :: get_val(section_waits, SorterWaits),
    format("  waits for the buffer_zone section: feeder ~d, sorter ~d~n",
           [FeederWaits, SorterWaits]),
    format("  misplaced:  ~w~n", [Misplaced]),
    format("  simulated time ~2f s, wall time ~3f s (~0f x real time)~n",
           [SimTime, Wall, Speedup]),
    (   Sorted =:= Count, CollisionCount =:= 0, Misplaced == []
    ->  Right = true,
        format("All workpieces sorted, no collision~n")
    ;   Right = false,
        format("The cell did not sort correctly~n")
    ).

%   A workpiece is right when it lies in the bin for the code the reader
%   gave, which is its barcode unless it could not be read at all.
in_its_bin(Cell, Positions, Workpiece-_Code) :-
    Workpiece :: get_val(code, Read),
    bin_codes(Bin, Codes),
    memberchk(Read, Codes),
    memberchk(workpiece(Workpiece, Barcode, point(X, Y, _), free), Positions),
    ( Read == unreadable ; Read == Barcode ),
    cell_description(Cell, Description),
    memberchk(bin(Bin, box(X1, Y1, _, X2, Y2, _)), Description),
    X >= min(X1, X2), X =< max(X1, X2),
    Y >= min(Y1, Y2), Y =< max(Y1, Y2).
