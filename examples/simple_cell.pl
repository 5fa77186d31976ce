/*  The simple cell: one arm moves workpieces from a magazine to a table.

    swipl examples/simple_cell.pl                  (pack installed)
    swipl -p library=prolog examples/simple_cell.pl

    arm1 of the default simulated cell (library(proloop/cell)) takes the
    three workpieces of the magazine, one after another, and puts them
    side by side on the table.  The program's world model (the
    environment_model classes of library(proloop/classes)) knows what the
    magazine holds and where the table has room; the arm, an rv_m1 driven
    through port 1, keeps it up to date as it picks and places.

    Exits 0 when the table holds the three workpieces, in the model and
    in the cell.
*/

:- use_module(library(proloop)).
:- use_module(library(proloop/classes)).
:- use_module(library(proloop/cell)).
:- use_module(library(lists)).

:- initialization(main, main).

class(handling_arm, rv_m1, []).

method(unload(Magazine, Table)) :-
    (   Magazine :: next(Workpiece)
    ->  self :: [pick(Workpiece), place(Table)],
        Table :: contents(OnTable),
        length(OnTable, N),
        Workpiece :: get_val(at, point(X, Y, _)),
        format("  ~w on the table at (~0f, ~0f), ~d there now~n", [Workpiece, X, Y, N]),
        self :: unload(Magazine, Table)
    ;   self :: nest
    ).

main :-
    cell_open(default, Cell, [mode(fast)]),
    connect_port(1, arm(Cell, arm1)),
    handling_arm :: create(handler, 1),
    magazine :: create(magazine_1, none),
    magazine_1 :: from_cell(Cell, magazine),
    (table) :: create(table_1, none),
    table_1 :: from_cell(Cell, table),
    forall(member(W, [w1, w2, w3]),
           ( workpiece :: create(W, none),
             W :: from_cell(Cell, W),
             magazine_1 :: put(W) )),
    format("Simple cell: arm1 moves the magazine's workpieces to the table~n"),
    handler :: [speed(9), unload(magazine_1, table_1)],
    table_1 :: contents(OnTable),
    magazine_1 :: contents(Left),
    cell_workpieces(Cell, Positions),
    cell_description(Cell, Description),
    memberchk(table(table, box(X1, Y1, _, X2, Y2, Top)), Description),
    findall(W, ( member(workpiece(W, _, point(X, Y, Z), free), Positions),
                 X >= X1, X =< X2, Y >= Y1, Y =< Y2, Z > Top ),
            OnCellTable),
    cell_time(Cell, Time),
    cell_close(Cell),
    format("Table holds ~w (model) and ~w (cell); magazine left ~w; ~2f s simulated~n",
           [OnTable, OnCellTable, Left, Time]),
    (   msort(OnTable, [w1, w2, w3]),
        msort(OnCellTable, [w1, w2, w3]),
        Left == []
    ->  format("All workpieces moved~n")
    ;   format("The workpieces did not all reach the table~n"),
        halt(1)
    ).
