/*  The sorting cell's handover without critical sections: a collision.

    swipl examples/collision_without_sections.pl           (pack installed)
    swipl -p library=prolog examples/collision_without_sections.pl

    The motions of examples/sorting_cell.pl at the buffer, where the spaces
    of the two arms overlap: arm1 (feeder) brings a workpiece from the
    magazine above the buffer and tells arm2 (sorter), which moves above
    the buffer at once to take it.  With the critical section of the
    buffer region, arm2 would wait there until arm1 had left.  Here both
    arms move with `critical_sections` off, so they meet above the buffer:
    the cell detects the collision, stops both arms, and their
    controllers go into error state 1, which the arms report as errors.

    Exits 0 when the collision happened and was detected, as it should.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(apply)).
:- use_module(library(lists)).

:- initialization(main, main).

class(feeding_arm, rv_m1, []).

method(feed(Workpiece, Filled)) :-
    call_cleanup(( self :: [ speed(9), pick(Workpiece), move(point(350, 0, 200)) ],
                   thread_send_message(Filled, Workpiece),
                   self :: place(buffer_table) ),
                 thread_send_message(Filled, done)).

class(sorting_arm, rv_m1, []).

method(sort_into(Filled, Bin)) :-
    self :: speed(9),
    thread_get_message(Filled, Next),
    (   Next == done
    ->  true
    ;   self :: [move(point(350, 0, 200)), pick(Next), place(Bin)]
    ).

main :-
    set_prolog_flag(proloop_timeout, 60),
    cell_open(default, Cell, [mode(fast)]),
    connect_cell_ports(Cell, _),
    feeding_arm :: create(feeder, 1),
    sorting_arm :: create(sorter, 2),
    feeder :: set_val(critical_sections, off),
    sorter :: set_val(critical_sections, off),
    workpiece :: create(w1, none),
    w1 :: from_cell(Cell, w1),
    (table) :: create(buffer_table, none),
    buffer_table :: from_cell(Cell, buffer),
    bin :: create(bin_a, none),
    bin_a :: from_cell(Cell, bin_a),
    message_queue_create(Filled),
    format("Handover at the buffer without critical sections~n"),
    feeder :<<: feed(w1, Filled),
    sorter :<<: sort_into(Filled, bin_a),
    catch(sync, Error, true),
    cell_events(Cell, Events),
    include([event(_, What)]>>(What = collision(_, _, _)), Events, Collisions),
    (   var(Error)
    ->  format("The arms finished without an error~n")
    ;   error_text(Error, Text),
        format("An arm reported: ~w~n", [Text])
    ),
    forall(member(event(Time, collision(Body1, Body2, point(X, Y, Z))), Collisions),
           ( maplist([C, R]>>(R is round(C) + 0), [X, Y, Z], [RX, RY, RZ]),
             format("Collision at ~2f s: ~w against ~w at (~d, ~d, ~d) mm~n",
                    [Time, Body1, Body2, RX, RY, RZ]) )),
    forall(member(Arm, [arm1, arm2]),
           ( cell_command(Cell, Arm, "ER", State),
             format("~w error state: ~w~n", [Arm, State]) )),
    cell_close(Cell),
    (   Collisions \== []
    ->  format("Collision detected, as expected without critical sections~n")
    ;   format("No collision: the arms should have met above the buffer~n"),
        halt(1)
    ).

error_text(Error, Text) :-
    '$messages':translate_message(Error, Lines, []),
    with_output_to(string(Printed), print_message_lines(current_output, '', Lines)),
    split_string(Printed, "", " \n", [Text]).
