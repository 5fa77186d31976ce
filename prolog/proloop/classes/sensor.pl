/*  Sensors: the book's `sensor` branch of the class hierarchy.
*/

:- module(proloop_sensor, []).
:- use_module(library(proloop)).
:- use_module(library(error)).

/** <module> Sensor classes

    sensor                   reads, failures
      barcode_reader

A sensor counts its readings: statistics(-Reads, -Failures).  A
barcode_reader is created with the port its reader is connected to
(library(proloop/ports)) and understands

  - read(-Result): one reading.  Result is code(Code) with the barcode
    read, or an error of one of the two sets of the book, each with its
    message text: read_error(N, Text), the label could not be read (1 no
    label in the field of view, 2 label not decodable, 3 check digit
    wrong), or system_error(N, Text), the reader itself failed (1 it does
    not answer, 2 not ready, 3 transmission error).
  - read_retrying(+MaxReads, -Result, -Failures): reads until a code comes
    or MaxReads readings were made.  Result is the code(Code) read, or
    the last error; Failures lists the failed readings in order.

    ?- barcode_reader :: create(scanner, 3),
       scanner :: read_retrying(5, Result, Failures).
    Result = code('A'), Failures = [read_error(2, "label not decodable")].
*/

class(sensor, object, [reads = 0, failures = 0]).

method(statistics(Reads, Failures)) :-
    get_val(reads, Reads),
    get_val(failures, Failures).

method(count(Result)) :-
    exclusive(( get_val(reads, Reads0),
                Reads is Reads0 + 1,
                set_val(reads, Reads),
                (   Result = code(_)
                ->  true
                ;   get_val(failures, Failures0),
                    Failures is Failures0 + 1,
                    set_val(failures, Failures)
                ) )).


class(barcode_reader, sensor, []).

method(read(Result)) :-
    port :: [write_robot("RD"), read_robot(Result0)],
    self :: count(Result0),
    Result = Result0.

method(read_retrying(MaxReads, Result, Failures)) :-
    must_be(positive_integer, MaxReads),
    self :: read(First),
    (   First = code(_)
    ->  Result = First,
        Failures = []
    ;   MaxReads =:= 1
    ->  Result = First,
        Failures = [First]
    ;   Left is MaxReads - 1,
        Failures = [First|More],
        self :: read_retrying(Left, Result, More)
    ).
