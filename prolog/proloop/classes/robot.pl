/*  Robots: the book's `robot` branch of the class hierarchy.
*/

:- module(proloop_robot, []).
:- use_module(library(proloop)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(proloop/postprocessor)).
:- use_module(library(proloop/cell), [cell_description/2, cell_regions/2,
                                      cell_places/2, cell_to_arm/4]).

/** <module> Robot classes

    robot                    holding, approach
      rv_m1                  speed, positions, critical_sections, pitch, roll,
                           sections, section_waits

`robot` is what every robot can do with the world model
(library(proloop/classes/environment_model)):

  - pick(+Workpiece): Workpiece is a workpiece model instance whose `at`
    is known.  The robot opens its gripper above it, goes down straight,
    closes the gripper and goes up straight again; afterwards the model
    says the robot holds the workpiece, and the model it lay on (its
    holder) no longer has it.
  - place(+Target): puts the workpiece it holds down at Target, a point
    point(X,Y,Z), a model instance (its drop_point/1) or, for an arm of a
    cell, a place of the cell description.  The workpiece model then lies
    on Target.
  - holding(-Workpiece): the workpiece held, or `none`.

Both are built on move(Point), move_straight(Point) and grip(State),
which a subclass implements; `approach` is the height in mm above the
workpiece from which pick and place go straight down.

`rv_m1` is a Mitsubishi RV-M1 arm driven through its instance's port
(library(proloop/ports)) connected to an arm of a cell, arm(Cell, Arm).
Each instruction becomes a command string by library(proloop/postprocessor);
after each command the controller's error state is read, and a
state other than 0 raises rvm1_error(Robot, State, Command) (1 is a
collision, 2 a command the controller could not execute).

  - reset, nest, speed(0..9), grip(open|closed), error_state(-State)
  - define(+N, +Target): position register N; Target is pose(X,Y,Z,P,R)
    in the arm's frame or point(X,Y,Z) in the cell's
  - move(+Target): joint-interpolated, to a register N, a pose or a point
  - move_straight(+Target): straight line, to a register or a point
  - where(-Pose): pose(X,Y,Z,P,R) in the arm's frame, as `WH` answers
  - position(-Point): the tool point in cell coordinates

Points in the cell frame are reached with the tool pointing down, pitch
and roll given by the variables `pitch` (-90) and `roll` (0).

**Critical regions.**  A motion whose straight path from the tool point
to the target meets a region of the cell description (cell_regions/2)
first enters the critical section of that name (declared on first use
with the region's box).  The robot holds it while its tool point stays
in the region and leaves it after the first motion that ends outside;
`section_waits` counts the sections it found held by another robot and
waited for.  An arm stopped by an error keeps the sections of the regions
it stopped in, so that no other robot runs into it.
The path of a joint-interpolated motion is not straight: the regions of a
cell must be drawn with room for that.  A motion to a register defined
other than by define/2 has no known target and enters nothing.  Set the
variable `critical_sections` to `off` to move without them.  Sections
belong to the thread that entered them, so a robot that holds one must
be moved on by that thread.
*/

class(robot, object, [holding = none, approach = 60]).

method(holding(Workpiece)) :-
    get_val(holding, Workpiece).

method(pick(Workpiece)) :-
    must_be(atom, Workpiece),
    Workpiece :: [get_val(at, Point), get_val(holder, Holder)],
    (   Point = point(_, _, _)
    ->  true
    ;   throw(error(existence_error(workpiece_location, Workpiece), _))
    ),
    get_val(approach, Approach),
    above(Point, Approach, Above),
    self :: [ grip(open), move(Above), move_straight(Point), grip(closed),
              move_straight(Above) ],
    (   model(Holder)
    ->  Holder :: take(Workpiece)
    ;   true
    ),
    Workpiece :: held_by(self),
    set_val(holding, Workpiece).

method(place(Target)) :-
    get_val(holding, Workpiece),
    (   Workpiece == none
    ->  throw(error(existence_error(held_workpiece, self), place(Target)))
    ;   true
    ),
    self :: target_point(Target, Point),
    get_val(approach, Approach),
    above(Point, Approach, Above),
    self :: [ move(Above), move_straight(Point), grip(open), move_straight(Above) ],
    (   model(Target)
    ->  Target :: put(Workpiece),
        Workpiece :: put_at(Target, Point)
    ;   Workpiece :: put_at(none, Point)
    ),
    set_val(holding, none).

method(target_point(Target, Point)) :-
    (   Target = point(X, Y, Z)
    ->  maplist(must_be(number), [X, Y, Z]),
        Point = Target
    ;   model(Target)
    ->  Target :: drop_point(Point)
    ;   must_be(nonvar, Target),
        domain_error(place_target, Target)
    ).

model(Object) :-
    atom(Object),
    instance_of(Object, environment_model),
    !.

above(point(X, Y, Z), Height, point(X, Y, Above)) :-
    Above is Z + Height.


class(rv_m1, robot, [ speed = 4, positions = [], critical_sections = on,
                      pitch = -90, roll = 0, sections = [], section_waits = 0 ]).

%   A robot destroyed while it holds sections hands them on, so that the
%   other robots of its cell are not locked out of the regions.
method(destroy) :-
    get_val(sections, Held),
    forall(member(Section, Held),
           catch(leave(Section), error(permission_error(leave, _, _), _), true)),
    super :: destroy.

method(command(Instruction)) :-
    robot_command(Instruction, Command),
    port :: [write_robot(Command), write_robot("ER"), read_robot(Reply)],
    (   reply_error_state(Reply, State)
    ->  true
    ;   State = Reply
    ),
    (   State == 0
    ->  true
    ;   throw(error(rvm1_error(self, State, Command), _))
    ).

method(reset) :-
    port :: write_robot("RS").

method(error_state(State)) :-
    port :: [write_robot("ER"), read_robot(Reply)],
    reply_error_state(Reply, State).

method(speed(Speed)) :-
    self :: command(speed(Speed)),
    set_val(speed, Speed).

method(grip(State)) :-
    self :: command(grip(State)).

method(where(Pose)) :-
    port :: [write_robot("WH"), read_robot(Reply)],
    (   reply_pose(Reply, Pose0)
    ->  Pose = Pose0
    ;   throw(error(rvm1_error(self, bad_reply, Reply), _))
    ).

method(position(Point)) :-
    arm_of(self, Cell, Arm),
    self :: where(pose(X, Y, Z, _, _)),
    arm_to_cell(Cell, Arm, point(X, Y, Z), Point).

method(define(N, Target)) :-
    self :: target_pose(Target, Pose, CellPoint),
    self :: command(define(N, Pose)),
    exclusive(( get_val(positions, Positions0),
                (   selectchk(N-_, Positions0, Positions1)
                ->  true
                ;   Positions1 = Positions0
                ),
                set_val(positions, [N-CellPoint|Positions1]) )).

%   The nest's tool point is fixed by the controller's nest joints.
method(nest) :-
    arm_of(self, Cell, Arm),
    arm_to_cell(Cell, Arm, point(160, 0, 371), Nest),
    self :: through_regions(Nest, nest).

method(move(Target)) :-
    (   integer(Target)
    ->  self :: register_point(Target, CellPoint),
        Instruction = move(Target)
    ;   self :: target_pose(Target, Pose, CellPoint),
        Instruction = move(Pose)
    ),
    self :: through_regions(CellPoint, Instruction).

method(move_straight(Target)) :-
    (   integer(Target)
    ->  self :: register_point(Target, CellPoint),
        Instruction = move_straight(Target)
    ;   self :: target_pose(Target, pose(X, Y, Z, _, _), CellPoint),
        self :: where(pose(X0, Y0, Z0, _, _)),
        DX is X - X0, DY is Y - Y0, DZ is Z - Z0,
        Instruction = move_straight_by(DX, DY, DZ)
    ),
    self :: through_regions(CellPoint, Instruction).

method(register_point(N, CellPoint)) :-
    get_val(positions, Positions),
    (   memberchk(N-CellPoint, Positions)
    ->  true
    ;   CellPoint = unknown
    ).

%   target_pose(+Target, -Pose, -CellPoint): Pose in the arm's frame and
%   the tool point in the cell's for a pose or a cell point.
method(target_pose(Target, Pose, CellPoint)) :-
    arm_of(self, Cell, Arm),
    (   Target = pose(X, Y, Z, _, _)
    ->  robot_command(move(Target), _),
        Pose = Target,
        arm_to_cell(Cell, Arm, point(X, Y, Z), CellPoint)
    ;   Target = point(_, _, _)
    ->  cell_to_arm(Cell, Arm, Target, point(X, Y, Z)),
        get_val(pitch, Pitch),
        get_val(roll, Roll),
        Pose = pose(X, Y, Z, Pitch, Roll),
        CellPoint = Target
    ;   must_be(nonvar, Target),
        domain_error(rvm1_target, Target)
    ).

method(target_point(Target, Point)) :-
    (   atom(Target),
        arm_of(self, Cell, _),
        cell_places(Cell, Places),
        memberchk(place(Target, Point0), Places),
        \+ model(Target)
    ->  Point = Point0
    ;   super :: target_point(Target, Point)
    ).

%   through_regions(+CellPoint, +Instruction) executes the motion
%   Instruction to CellPoint (or `unknown`) holding the critical sections
%   of the regions its path meets.
method(through_regions(Target, Instruction)) :-
    get_val(critical_sections, Use),
    (   ( Use == off ; Target == unknown )
    ->  self :: command(Instruction)
    ;   arm_of(self, Cell, _),
        self :: position(Start),
        cell_sections(Cell, Regions),
        findall(Name, ( member(region(Name, Box), Regions),
                        path_meets_box(Start, Target, Box) ),
                Needed),
        get_val(sections, Held),
        subtract(Needed, Held, Entering),
        include(held_by_another, Entering, Busy),
        length(Busy, Waits),
        (   Waits > 0
        ->  exclusive(( get_val(section_waits, Waits0),
                        Waits1 is Waits0 + Waits,
                        set_val(section_waits, Waits1) ))
        ;   true
        ),
        maplist(enter, Entering),
        append(Held, Entering, Holding),
        catch(self :: command(Instruction), Error,
              ( self :: [position(Stopped), keep_sections(Regions, Holding, Stopped)],
                throw(Error) )),
        self :: keep_sections(Regions, Holding, Target)
    ).

%   keep_sections(+Regions, +Holding, +Point) leaves the sections of
%   Holding whose regions do not contain Point, where the tool is now.
%   An arm stopped by an error keeps those it stopped in, so that no
%   other robot runs into it.
method(keep_sections(Regions, Holding, Point)) :-
    partition(region_contains(Regions, Point), Holding, Keep, Leaving),
    maplist(leave, Leaving),
    set_val(sections, Keep).

arm_of(Self, Cell, Arm) :-
    instance_device(Self, Device),
    (   Device = arm(Cell, Arm)
    ->  true
    ;   throw(error(domain_error(rvm1_device, Device), Self))
    ).

arm_to_cell(Cell, Arm, point(AX, AY, AZ), point(X, Y, Z)) :-
    cell_description(Cell, Description),
    memberchk(arm(Arm, Options), Description),
    (   memberchk(base(BX, BY, BZ), Options)
    ->  true
    ;   BX = 0, BY = 0, BZ = 0
    ),
    option(yaw(Yaw), Options, 0),
    A is Yaw*pi/180,
    X is BX + AX*cos(A) - AY*sin(A),
    Y is BY + AX*sin(A) + AY*cos(A),
    Z is BZ + AZ.

%   The critical sections of a cell are those of its regions, declared
%   under the regions' names: robots in the same cell meet in them.
cell_sections(Cell, Regions) :-
    cell_regions(Cell, Regions),
    forall(member(region(Name, Box), Regions),
           critical_section(Name, [region(Box)])).

held_by_another(Section) :-
    critical_queue(Section, Holder, _),
    Holder \== none,
    thread_self(Me),
    Holder \== Me.

region_contains(Regions, Point, Name) :-
    memberchk(region(Name, Box), Regions),
    inside(Point, Box).

inside(point(X, Y, Z), box(X1, Y1, Z1, X2, Y2, Z2)) :-
    between_bounds(X, X1, X2),
    between_bounds(Y, Y1, Y2),
    between_bounds(Z, Z1, Z2).

between_bounds(V, A, B) :-
    V >= min(A, B),
    V =< max(A, B).

%   path_meets_box(+From, +To, +Box): the segment From-To has a point in
%   Box (the slab method: the parameter intervals in which the segment
%   is between the planes of each axis overlap).
path_meets_box(point(X0, Y0, Z0), point(X1, Y1, Z1), box(BX1, BY1, BZ1, BX2, BY2, BZ2)) :-
    foldl(slab, [X0-X1-BX1-BX2, Y0-Y1-BY1-BY2, Z0-Z1-BZ1-BZ2], 0.0-1.0, Low-High),
    Low =< High.

slab(From-To-B1-B2, Low0-High0, Low-High) :-
    Min is min(B1, B2),
    Max is max(B1, B2),
    D is To - From,
    (   D =:= 0
    ->  From >= Min, From =< Max,
        Low = Low0, High = High0
    ;   T1 is (Min - From) / D,
        T2 is (Max - From) / D,
        Low is max(Low0, min(T1, T2)),
        High is min(High0, max(T1, T2))
    ).


:- multifile prolog:message//1.

prolog:message(error(rvm1_error(Robot, State, Command), _)) -->
    [ '~q: the RV-M1 controller answered error state ~w '-[Robot, State] ],
    rvm1_state(State),
    [ ' after ~q'-[Command] ].
prolog:message(error(existence_error(workpiece_location, Workpiece), _)) -->
    [ 'the model does not know where ~q is (set its `at`)'-[Workpiece] ].
prolog:message(error(existence_error(held_workpiece, Robot), Context)) -->
    { nonvar(Context), Context = place(Target) },
    [ '~q cannot place anything at ~q: it holds no workpiece'-[Robot, Target] ].
prolog:message(error(domain_error(rvm1_device, Device), Robot)) -->
    { atom(Robot) },
    [ '~q drives an RV-M1, but its port is connected to ~q, not an arm(Cell, Arm)'-
      [Robot, Device] ].

rvm1_state(1) --> !, [ '(collision)' ].
rvm1_state(2) --> !, [ '(command not executable)' ].
rvm1_state(_) --> [].
