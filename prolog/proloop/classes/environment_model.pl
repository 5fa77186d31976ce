/*  The environment model: what a robot program knows of its cell.
*/

:- module(proloop_environment_model, []).
:- use_module(library(proloop)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop/cell), [cell_description/2, must_be_cell_point/1]).

/** <module> Environment model classes

The program's world model, the book's `environment_model` branch of the
class hierarchy.  Its instances are what the program believes about the
cell: where each workpiece is, what holds it, what lies on a table or in
a bin.  Robot actions (library(proloop/classes/robot)) and sensor
readings (library(proloop/classes/sensor)) update it; the program reads
it to decide what to do next.  Positions are points point(X,Y,Z) in cell
coordinates (mm).

    environment_model        device, box, contents
      workpiece              code, at, holder, height
      conveyor               from, to, height, speed
      table                  (drop points on a grid)
      bin                    codes it accepts
      magazine               (hands its workpieces out in order)

Every model is created without a port (it drives nothing) and may be
initialised from the cell description with from_cell(Cell, Device):

    ?- (table) :: create(work_table, none),
       work_table :: from_cell(Cell, table).

(`table` is a prefix operator of SWI-Prolog, hence the parentheses when
the class receives a message.)

Messages common to all models:

  - from_cell(+Cell, +Device): take device, box and position from the
    description of Device in Cell.
  - put(+Workpiece), take(+Workpiece), contents(-Workpieces): what the
    model holds, in the order it was put there; put/1 makes the model
    the holder of a workpiece model.
  - reserve(+Workpiece, -Point): the drop point for Workpiece, held for
    it at once (robots place/1 through it, so that two robots putting
    workpieces down on one table at the same time get different spots).
  - drop_point(-Point): where a robot puts the next workpiece down; a
    point 16 mm above the middle of the box top, for a 30 mm workpiece.
*/

class(environment_model, object, [device = none, box = none, contents = []]).

method(from_cell(Cell, Device)) :-
    must_be(atom, Device),
    device_item(Cell, Device, Item),
    set_val(device, Device),
    (   arg(2, Item, Box),
        Box = box(_, _, _, _, _, _)
    ->  set_val(box, Box)
    ;   true
    ).

method(put(Workpiece)) :-
    must_be(atom, Workpiece),
    exclusive(( get_val(contents, Contents0),
                (   memberchk(Workpiece, Contents0)
                ->  Contents = Contents0
                ;   append(Contents0, [Workpiece], Contents)
                ),
                set_val(contents, Contents) )),
    (   instance_of(Workpiece, workpiece)
    ->  Workpiece :: set_val(holder, self)
    ;   true
    ).

%   reserve(+Workpiece, -Point): Point is the drop point for Workpiece,
%   and the model holds Workpiece there from now on, so that a robot
%   putting another one down at the same time gets another point.
method(reserve(Workpiece, Point)) :-
    exclusive(( self :: drop_point(Point),
                self :: put(Workpiece),
                (   instance_of(Workpiece, workpiece)
                ->  Workpiece :: put_at(self, Point)
                ;   true
                ) )).

method(take(Workpiece)) :-
    exclusive(( get_val(contents, Contents0),
                (   selectchk(Workpiece, Contents0, Contents)
                ->  set_val(contents, Contents)
                ;   existence_error(model_content, Workpiece)
                ) )).

method(contents(Workpieces)) :-
    get_val(contents, Workpieces).

method(drop_point(Point)) :-
    get_val(box, Box),
    box_top_centre(Box, Point).

box_top_centre(box(X1, Y1, Z1, X2, Y2, Z2), point(X, Y, Z)) :-
    !,
    X is (X1 + X2) / 2,
    Y is (Y1 + Y2) / 2,
    Z is max(Z1, Z2) + 16.
box_top_centre(Box, _) :-
    domain_error(box, Box).

device_item(Cell, Device, Item) :-
    cell_description(Cell, Description),
    (   member(Item, Description),
        arg(1, Item, Device),
        \+ functor(Item, place, 2),
        \+ functor(Item, region, 2)
    ->  true
    ;   existence_error(cell_device, Device)
    ).


%   Class workpiece.
%
%   A workpiece: code is its barcode once a reader identified it
%   (`unknown` before), at its position (`unknown` while carried), holder
%   the robot carrying it or the model it lies on (`none` if neither is
%   known), height its size in mm from bottom to top (from the cell
%   description's size/3, default 30).  Another workpiece can lie on it:
%   its drop_point/1 is on top of it.

class(workpiece, environment_model, [code = unknown, at = unknown, holder = none,
                                     height = 30]).

method(from_cell(Cell, Device)) :-
    super :: from_cell(Cell, Device),
    device_item(Cell, Device, workpiece(_, Options)),
    memberchk(at(X, Y, Z), Options),
    set_val(at, point(X, Y, Z)),
    (   memberchk(size(_, _, Height), Options)
    ->  set_val(height, Height)
    ;   true
    ).

%   A workpiece of the same height goes on top of this one, released
%   1 mm above it as on a table; there is room for one.
method(drop_point(point(X, Y, Above))) :-
    get_val(at, At),
    (   At = point(X, Y, Z)
    ->  true
    ;   throw(error(existence_error(workpiece_location, self), drop_point))
    ),
    (   get_val(contents, [])
    ->  true
    ;   resource_error(workpiece_top)
    ),
    get_val(height, Height),
    Above is Z + Height + 1.

method(located(Point)) :-
    must_be_cell_point(Point),
    set_val(at, Point).

method(identified(Code)) :-
    must_be(atomic, Code),
    set_val(code, Code).

method(held_by(Robot)) :-
    must_be(atom, Robot),
    exclusive(( set_val(holder, Robot), set_val(at, unknown) )).

method(put_at(Holder, Point)) :-
    must_be(atom, Holder),
    must_be_cell_point(Point),
    exclusive(( set_val(holder, Holder), set_val(at, Point) )).


%   Class conveyor.
%
%   A belt from `from` to `to` (points (X,Y)), its surface at `height`,
%   running at `speed` mm/s.  end_point(-Point) is where a workpiece
%   stopped at the far end waits, start_point(-Point) where a new one is
%   put down, travel_time(+Point1, +Point2, -Seconds) how long a workpiece
%   takes between two points along the belt.

class(conveyor, environment_model, [from = none, to = none, height = 100, speed = 100]).

method(from_cell(Cell, Device)) :-
    super :: from_cell(Cell, Device),
    device_item(Cell, Device, conveyor(_, Options)),
    memberchk(from(X1, Y1), Options),
    memberchk(to(X2, Y2), Options),
    set_val(from, point(X1, Y1)),
    set_val(to, point(X2, Y2)),
    (   memberchk(height(H), Options) -> set_val(height, H) ; true ),
    (   memberchk(speed(S), Options) -> set_val(speed, S) ; true ).

% Points on the belt are for 30 mm workpieces: at the far end one rests
% against the stopper, its centre 15 mm before the end; a new one is put
% down 20 mm after the start, clear of the belt's edge.
method(end_point(point(X, Y, Z))) :-
    get_val(from, point(X1, Y1)),
    get_val(to, point(X2, Y2)),
    get_val(height, H),
    Length is sqrt((X2-X1)**2 + (Y2-Y1)**2),
    X is X2 - 15*(X2-X1)/Length,
    Y is Y2 - 15*(Y2-Y1)/Length,
    Z is H + 15.

method(start_point(point(X, Y, Z))) :-
    get_val(from, point(X1, Y1)),
    get_val(to, point(X2, Y2)),
    get_val(height, H),
    Length is sqrt((X2-X1)**2 + (Y2-Y1)**2),
    X is X1 + 20*(X2-X1)/Length,
    Y is Y1 + 20*(Y2-Y1)/Length,
    Z is H + 16.

method(distance(point(X, Y, _), Distance)) :-
    get_val(from, point(X1, Y1)),
    get_val(to, point(X2, Y2)),
    Length is sqrt((X2-X1)**2 + (Y2-Y1)**2),
    Distance is ((X-X1)*(X2-X1) + (Y-Y1)*(Y2-Y1)) / Length.

method(travel_time(Point1, Point2, Seconds)) :-
    self :: [distance(Point1, D1), distance(Point2, D2), get_val(speed, Speed)],
    (   Speed =:= 0
    ->  Seconds = inf
    ;   Seconds is abs(D2 - D1) / abs(Speed)
    ).

method(drop_point(Point)) :-
    self :: start_point(Point).


%   Class table.
%
%   A table holds workpieces side by side on a grid of 50 mm over its
%   top.  drop_point/1 gives the first spot, row by row, that is free:
%   a workpiece the table holds takes the spots it lies on or too near
%   (closer than the spacing less 10 mm on both axes), and one whose
%   position is not known takes the first spot left.

class(table, environment_model, [spacing = 50]).

method(drop_point(point(X, Y, Z))) :-
    get_val(box, box(X1, Y1, Z1, X2, Y2, Z2)),
    get_val(spacing, Spacing),
    get_val(contents, Contents),
    Columns is max(1, floor((abs(X2-X1) - 10) / Spacing)),
    Rows is max(1, floor((abs(Y2-Y1) - 10) / Spacing)),
    Last is Columns * Rows - 1,
    findall(SX-SY,
            ( between(0, Last, Spot),
              SX is min(X1, X2) + (abs(X2-X1) - (Columns-1)*Spacing)/2
                   + (Spot mod Columns)*Spacing,
              SY is min(Y1, Y2) + (abs(Y2-Y1) - (Rows-1)*Spacing)/2
                   + (Spot // Columns)*Spacing ),
            Spots),
    partition(located, Contents, Located, Unlocated),
    maplist(position_of, Located, Positions),
    exclude(spot_taken(Positions, Spacing), Spots, Free),
    length(Unlocated, Skip),
    (   length(Before, Skip),
        append(Before, [X-Y|_], Free)
    ->  Z is max(Z1, Z2) + 16
    ;   resource_error(table_space)
    ).

located(Workpiece) :-
    instance_of(Workpiece, workpiece),
    Workpiece :: get_val(at, point(_, _, _)).

position_of(Workpiece, Point) :-
    Workpiece :: get_val(at, Point).

%   A workpiece takes every spot it is closer to than the spacing less
%   10 mm on both axes, also when it lies between spots.
spot_taken(Positions, Spacing, X-Y) :-
    Near is Spacing - 10,
    member(point(WX, WY, _), Positions),
    abs(WX - X) < Near,
    abs(WY - Y) < Near,
    !.


%   Class bin.
%
%   An open box that collects workpieces by barcode: accepts(+Code) is
%   true when Code is one of its `codes`.  Robots drop workpieces into it
%   from 30 mm above its rim.

class(bin, environment_model, [codes = []]).

method(accepts(Code)) :-
    get_val(codes, Codes),
    memberchk(Code, Codes).

method(drop_point(point(X, Y, Z))) :-
    get_val(box, box(X1, Y1, Z1, X2, Y2, Z2)),
    X is (X1 + X2) / 2,
    Y is (Y1 + Y2) / 2,
    Z is max(Z1, Z2) + 30.


%   Class magazine.
%
%   A magazine hands out the workpieces it holds in the order they were
%   put there: next(-Workpiece) is the first one, failing when empty.

class(magazine, environment_model, []).

method(next(Workpiece)) :-
    get_val(contents, [Workpiece|_]).


:- multifile prolog:message//1.

% The formal terms name what only the environment model has; an unbound
% formal of somebody else's must not be taken for one of them.
prolog:message(error(Formal, _)) -->
    { nonvar(Formal) },
    model_problem(Formal).

model_problem(existence_error(model_content, Workpiece)) -->
    [ 'the model does not hold ~q'-[Workpiece] ].
model_problem(resource_error(table_space)) -->
    [ 'the table has no free spot left' ].
model_problem(resource_error(workpiece_top)) -->
    [ 'a workpiece lies on that workpiece already' ].
model_problem(existence_error(cell_device, Device)) -->
    [ 'the cell description has no device ~q'-[Device] ].
