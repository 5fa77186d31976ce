/*  Robots: the book's `robot` branch of the class hierarchy.
*/

:- module(proloop_robot, []).
:- use_module(library(proloop)).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(proloop/postprocessor)).
:- use_module(library(proloop/rvm1_model), [rvm1_model_figure/3, rvm1_model_forward/3,
                                             rvm1_model_nearest/4]).
:- use_module(library(proloop/robot_time), [motion_time/4]).
:- use_module(library(proloop/deadline), [default_timeout/1, deadline/2, remaining/2]).
:- use_module(library(proloop/cell), [cell_regions/2,
                                      cell_places/2, cell_to_arm/4, arm_to_cell/4,
                                      cell_arm_model/3,
                                      cell_attach/1, cell_detach/1, cell_arm_state/3,
                                      cell_time/2, cell_wait/2, must_be_cell_point/1]).

/** <module> Robot classes

    robot                    holding, approach, rest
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
  - transfer(+Workpiece, +Target): pick, place and back to the point
    `rest` (unless it is `none`), where the robot waits between tasks.
  - perform(+Jobs, +Board): runs the robot's share of a plan of
    library(proloop/classes/planning): each job(Task, Action,
    Predecessors) in order, Action a message to the robot, once the
    Board (the planner) reports its predecessors done; reports each job
    done or failed to the Board.
  - now(-Seconds), pause(+Seconds): the robot's clock, and letting its
    time pass (the wall clock here; a simulated arm's is its cell's).
  - transfer_regions(+From, +To, -Regions): the critical regions a
    transfer holds throughout (none here).

Pick and place are built on move(Point), move_straight(Point) and grip(State),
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
  - estimate(transfer(+From, +To), -Seconds): how long transfer/2 takes
    between two cell points
  - transfer_regions(+From, +To, -Regions): the regions where it picks
    and puts down

Points in the cell frame are reached with the tool pointing down, pitch
and roll given by the variables `pitch` (-90) and `roll` (0).

**The cell's clock.**  While an rv_m1 robot executes a command, picks
or places, its thread drives the cell's clock (cell_attach/1): simulated
time stands still while the thread computes between the commands of such
a motion, so the robot's timeline does not depend on the machine's load.
Between motions, and while it waits for a critical section, the thread
lets go of the clock; performing a plan (perform/2), it holds it from the
first job to the last.

**Critical regions.**  A motion whose path from the tool point to the
target meets a region of the cell description (cell_regions/2) first
enters the critical section of that name (declared on first use
with the region's box).  The robot holds it while its tool point stays
in the region and leaves it after the first motion that ends outside;
`section_waits` counts the sections it found held by another robot and
waited for.  Sections are entered in the standard order of their names,
first come, first served; a transfer enters the regions where it picks
and where it puts down before it starts and holds them to its end.  An arm stopped by an error keeps the sections of the regions
it stopped in, so that no other robot runs into it.
The path of a straight-line motion is the line to the target; that of a
joint-interpolated motion to a pose, a point or the nest is sampled from
the joints turning evenly, as the controller turns them (a register's
joints are not known, so a motion to a register is taken as straight).
Regions should still leave room for the arm's links around the tool.
A motion to a register defined other than by define/2 has no known
target and enters nothing.  Set the
variable `critical_sections` to `off` to move without them.  Sections
belong to the thread that entered them, so a robot that holds one must
be moved on by that thread.
*/

class(robot, object, [holding = none, approach = 60, rest = none]).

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
    (   model(Target)
    ->  Target :: reserve(Workpiece, Point)
    ;   self :: target_point(Target, Point)
    ),
    get_val(approach, Approach),
    above(Point, Approach, Above),
    catch(self :: [ move(Above), move_straight(Point), grip(open), move_straight(Above) ],
          Error,
          ( unreserve(Target, Workpiece, self),
            throw(Error) )),
    (   model(Target)
    ->  true
    ;   Workpiece :: put_at(none, Point)
    ),
    set_val(holding, none).

method(transfer(Workpiece, Target)) :-
    self :: [pick(Workpiece), place(Target)],
    get_val(rest, Rest),
    (   Rest == none
    ->  true
    ;   self :: move(Rest)
    ).

method(perform(Jobs, Board)) :-
    must_be(list, Jobs),
    setup_call_cleanup(nb_setval('$proloop_board', Board),
                       forall(member(Job, Jobs),
                              self :: perform_job(Job, Board)),
                       nb_setval('$proloop_board', none)).

method(perform_job(job(Task, Action, Predecessors), Board)) :-
    default_timeout(Timeout),
    deadline(Timeout, Deadline),
    await_predecessors(self, Predecessors, Board, Deadline),
    self :: now(Start),
    (   catch(self :: Action, Error,
              ( Board :: failed(Task, Error),
                throw(Error) ))
    ->  true
    ;   Failure = error(failed_task(Task, Action), self),
        Board :: failed(Task, Failure),
        throw(Failure)
    ),
    self :: now(End),
    Board :: completed(Task, self, Start, End).

method(now(Seconds)) :-
    get_time(Seconds).

%   A robot of its own knows no critical regions.
method(transfer_regions(_From, _To, [])).

method(pause(Seconds)) :-
    sleep(Seconds).

method(target_point(Target, Point)) :-
    (   Target = point(X, Y, Z)
    ->  maplist(must_be(number), [X, Y, Z]),
        Point = Target
    ;   model(Target)
    ->  Target :: drop_point(Point)
    ;   must_be(nonvar, Target),
        domain_error(place_target, Target)
    ).

%   The predecessors of a job may be another robot's: wait for them in
%   steps of 50 ms of the robot's clock, and give up when any job of the
%   run has failed, so that an error does not leave the others waiting,
%   or when the flag proloop_timeout runs out (wall time), so that jobs
%   that wait for each other do not wait for ever.
await_predecessors(Robot, Predecessors, Board, Deadline) :-
    (   Board :: finished(Predecessors)
    ->  true
    ;   Board :: failure(Task)
    ->  throw(error(existence_error(completed_task, Task), Robot))
    ;   remaining(Deadline, 0)
    ->  throw(time_limit_exceeded)
    ;   Robot :: pause(0.05),
        await_predecessors(Robot, Predecessors, Board, Deadline)
    ).

%   A place that failed gives the reserved spot back: the workpiece is
%   still in the gripper, as far as the model knows.
unreserve(Target, Workpiece, Robot) :-
    (   model(Target)
    ->  catch(Target :: take(Workpiece), _, true),
        Workpiece :: held_by(Robot)
    ;   true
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

%   A robot of a simulated cell drives the cell's clock while it executes
%   a command, picks or places (cell_attach/1): simulated time stands
%   still while it computes between the commands of one such motion, so
%   its timeline does not depend on the load of the machine.  Between
%   motions, and while it waits for a critical section, it lets go.
method(pick(Workpiece)) :-
    setup_call_cleanup(drive_cell(self, Attached),
                       super :: pick(Workpiece),
                       release_cell(Attached)).

method(place(Target)) :-
    setup_call_cleanup(drive_cell(self, Attached),
                       super :: place(Target),
                       release_cell(Attached)).

method(command(Instruction)) :-
    setup_call_cleanup(drive_cell(self, Attached),
                       self :: controller_command(Instruction),
                       release_cell(Attached)).

method(controller_command(Instruction)) :-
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

%   A transfer first enters the sections of the regions where it picks
%   and where it puts down, all at once, and holds them to its end: two
%   robots that would each wait in the region the other wants next (one
%   carrying from A to B, the other from B to A) cannot both start.  On
%   the way it enters the regions it only passes, as every motion does.
method(transfer(Workpiece, Target)) :-
    Workpiece :: get_val(at, From),
    self :: target_point(Target, To),
    self :: transfer_regions(From, To, Zones),
    self :: enter_sections(Zones),
    call_cleanup(super :: transfer(Workpiece, Target),
                 maplist(leave, Zones)).

%   transfer_regions(+From, +To, -Regions): the regions (critical
%   sections) a transfer from cell point From to To holds from start to
%   end: those where it picks and where it puts down, in the standard
%   order of their names; none with `critical_sections` off.
method(transfer_regions(From, To, Zones)) :-
    get_val(critical_sections, Use),
    (   Use == off
    ->  Zones = []
    ;   arm_of(self, Cell, _),
        cell_sections(Cell, Regions),
        get_val(approach, Approach),
        findall(Name,
                ( member(Point, [From, To]),
                  (   Near = Point
                  ;   above(Point, Approach, Near)
                  ),
                  member(region(Name, Box), Regions),
                  inside(Near, Box) ),
                Names),
        sort(Names, Zones)
    ).

%   The simulated arm's clock is its cell's: waiting lets the cell's
%   time pass, and a robot performing a plan drives the cell's clock
%   (cell_attach/1), so that the run takes the same simulated time
%   whatever the load of the machine.
method(now(Seconds)) :-
    arm_of(self, Cell, _),
    cell_time(Cell, Seconds).

method(pause(Seconds)) :-
    arm_of(self, Cell, _),
    cell_wait(Cell, Seconds).

method(perform(Jobs, Board)) :-
    arm_of(self, _, _),
    setup_call_cleanup(drive_cell(self, Attached),
                       super :: perform(Jobs, Board),
                       release_cell(Attached)).

%   estimate(transfer(+From, +To), -Seconds): the time transfer/2 takes
%   for a workpiece at cell point From put down at To, at the robot's
%   speed: from `rest` (or where the tool is now) above From, straight
%   down and up, above To, down and up, back to `rest`, and three
%   gripper actions.  Each motion is timed as library(proloop/robot_time)
%   does, with no acceleration overhead (the simulated controller has
%   none) and straight lines no faster than the flange's top speed.  The
%   joints, joint speeds, top speed and grip time are those of the arm's
%   model (cell_arm_model/3), the figures its controller moves with,
%   whatever rvm1_set_geometry/1 has set.
%   Raises domain_error(reachable_point, Point) for a point out of reach.
method(estimate(transfer(From, To), Seconds)) :-
    must_be_cell_point(From),
    must_be_cell_point(To),
    get_val(rest, Rest0),
    (   Rest0 == none
    ->  self :: position(Rest)
    ;   Rest = Rest0
    ),
    get_val(approach, Approach),
    above(From, Approach, AboveFrom),
    above(To, Approach, AboveTo),
    get_val(speed, Speed),
    self :: arm_view(View),
    view_point_joints(View, Rest, none, Joints0),
    foldl(leg_time(View, Speed),
          [ joint-AboveFrom, straight-From, straight-AboveFrom,
            joint-AboveTo, straight-To, straight-AboveTo, joint-Rest ],
          Rest-Joints0-0.0, _-_-Moving),
    View = view(_, _, Model, _, _),
    rvm1_model_figure(Model, grip_time, Grip),
    Seconds is Moving + 3 * Grip.

%   point_joints(+Point, +Previous, -Joints): the joints that put the tool
%   at cell point Point pointing down, the solution nearest Previous (as
%   the controller chooses) or the preferred one for Previous = none.
method(point_joints(Point, Previous, Joints)) :-
    self :: arm_view(View),
    view_point_joints(View, Point, Previous, Joints).

%   arm_view(-View): view(Cell, Arm, Model, Pitch, Roll), what the
%   estimates need to know of the arm: its cell, its model and the tool
%   direction for cell points.
method(arm_view(view(Cell, Arm, Model, Pitch, Roll))) :-
    arm_of(self, Cell, Arm),
    cell_arm_model(Cell, Arm, Model),
    get_val(pitch, Pitch),
    get_val(roll, Roll).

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
    cell_arm_model(Cell, Arm, Model),
    rvm1_model_figure(Model, nest, Joints),
    rvm1_model_forward(Model, Joints, pose(X, Y, Z, _, _)),
    arm_to_cell(Cell, Arm, point(X, Y, Z), Nest),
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
        self :: motion_path(Target, Instruction, Path),
        cell_sections(Cell, Regions),
        findall(Name, ( member(region(Name, Box), Regions),
                        polyline_meets_box(Path, Box) ),
                Needed),
        get_val(sections, Held),
        subtract(Needed, Held, Entering),
        self :: enter_sections(Entering),
        append(Held, Entering, Holding),
        catch(self :: command(Instruction), Error,
              ( self :: [position(Stopped), keep_sections(Regions, Holding, Stopped)],
                throw(Error) )),
        self :: keep_sections(Regions, Holding, Target)
    ).

%   motion_path(+Target, +Instruction, -Path): the points the tool passes
%   on its way to the cell point Target, as a polyline in cell
%   coordinates.  A joint-interpolated motion to a pose or the nest turns
%   all joints evenly, as the controller does, so its path is sampled
%   from the joint path (in the arm's model); other motions go straight.
method(motion_path(Target, Instruction, Path)) :-
    arm_of(self, Cell, Arm),
    cell_arm_model(Cell, Arm, Model),
    (   joint_motion_end(Instruction, Model, End),
        cell_arm_state(Cell, Arm, State),
        memberchk(joints(A1, A2, A3, A4, A5), State),
        end_joints(End, Model, joints(A1, A2, A3, A4, A5), Joints1)
    ->  Samples = 16,
        findall(Point,
                ( between(0, Samples, K),
                  S is K / Samples,
                  interpolate_joints(joints(A1, A2, A3, A4, A5), Joints1, S, Joints),
                  rvm1_model_forward(Model, Joints, pose(X, Y, Z, _, _)),
                  arm_to_cell(Cell, Arm, point(X, Y, Z), Point) ),
                Path)
    ;   self :: position(Start),
        Path = [Start, Target]
    ).

%   enter_sections(+Sections) enters Sections in the standard order of
%   their names, first come, first served, and counts in `section_waits`
%   those it found held by another robot.  A robot that drives its cell's
%   clock (perform/2) lets go of the clock while it waits, so that the
%   robot holding the section can move out; a robot performing a plan
%   gives up when a job of the plan has failed (the robot that failed
%   keeps the sections of the regions it stopped in).
method(enter_sections(Sections)) :-
    sort(Sections, Ordered),
    (   nb_current('$proloop_driven_cell', Cell0)
    ->  Cell = Cell0
    ;   Cell = none
    ),
    (   nb_current('$proloop_board', Board0)
    ->  Board = Board0
    ;   Board = none
    ),
    enter_in_order(Ordered, Cell, Board, 0, Waits),
    (   Waits > 0
    ->  exclusive(( get_val(section_waits, Waits0),
                    Waits1 is Waits0 + Waits,
                    set_val(section_waits, Waits1) ))
    ;   true
    ).

%   keep_sections(+Regions, +Holding, +Point) leaves the sections of
%   Holding whose regions do not contain Point, where the tool is now.
%   An arm stopped by an error keeps those it stopped in, so that no
%   other robot runs into it.
method(keep_sections(Regions, Holding, Point)) :-
    partition(region_contains(Regions, Point), Holding, Keep, Leaving),
    maplist(leave, Leaving),
    set_val(sections, Keep).

%   A section that cannot be entered leaves the ones entered before it.
enter_in_order([], _, _, Waits, Waits).
enter_in_order([Section|Sections], Cell, Board, Waits0, Waits) :-
    enter_waiting(Cell, Board, Section, Waits0, Waits1),
    catch(enter_in_order(Sections, Cell, Board, Waits1, Waits), Error,
          ( leave(Section),
            throw(Error) )).

enter_waiting(Cell, Board, Section, Waits0, Waits) :-
    (   catch(enter(Section, 0), time_limit_exceeded, fail)
    ->  Waits = Waits0
    ;   Waits is Waits0 + 1,
        (   Cell == none
        ->  enter_watching(Board, Section)
        ;   setup_call_cleanup(cell_detach(Cell),
                               enter_watching(Board, Section),
                               cell_attach(Cell))
        )
    ).

%   Waits for Section in its place in the queue, looking at the board of
%   the plan every 0.2 s (wall time).
enter_watching(none, Section) :-
    !,
    enter(Section).
enter_watching(Board, Section) :-
    default_timeout(Timeout),
    enter(Section, Timeout, [check(board_intact(Board))]).

board_intact(Board) :-
    (   Board :: failure(Task)
    ->  throw(error(existence_error(completed_task, Task), _))
    ;   true
    ).

%   view_point_joints(+View, +Point, +Previous, -Joints): the joints of
%   the arm of View (see arm_view/1) that put the tool at cell point Point,
%   the solution nearest Previous or the preferred one for Previous = none.
view_point_joints(view(Cell, Arm, Model, Pitch, Roll), Point, Previous, Joints) :-
    cell_to_arm(Cell, Arm, Point, point(X, Y, Z)),
    (   rvm1_model_nearest(Model, pose(X, Y, Z, Pitch, Roll), Previous, Joints0)
    ->  Joints = Joints0
    ;   domain_error(reachable_point, Point)
    ).

%   A leg at speed level Speed: joint-interpolated as robot_time times it
%   with the arm's joint speeds, a straight line no faster than the
%   model's top linear speed at that level.
leg_time(View, Speed, Kind-Point, From-Joints0-T0, Point-Joints-T) :-
    view_point_joints(View, Point, Joints0, Joints),
    View = view(_, _, Model, _, _),
    rvm1_model_figure(Model, joint_speeds, Speeds),
    motion_time(Joints0, Joints, Turn, [speed(Speed), overhead(0), joint_speeds(Speeds)]),
    (   Kind == straight
    ->  distance(From, Point, Length),
        rvm1_model_figure(Model, top_linear_speed, Top),
        rvm1_model_figure(Model, speed_levels, _-Highest),
        Leg is max(Turn, Length / (Top * (Speed + 1) / (Highest + 1)))
    ;   Leg = Turn
    ),
    T is T0 + Leg.

distance(point(X1, Y1, Z1), point(X2, Y2, Z2), D) :-
    D is sqrt((X2-X1)**2 + (Y2-Y1)**2 + (Z2-Z1)**2).

%   drive_cell(+Robot, -Attached): attaches the calling thread to the cell
%   of Robot's arm unless it drives that cell already; Attached is the
%   cell attached here, for release_cell/1, or `none`.
drive_cell(Self, Attached) :-
    (   instance_device(Self, arm(Cell, _)),
        \+ nb_current('$proloop_driven_cell', Cell)
    ->  cell_attach(Cell),
        nb_setval('$proloop_driven_cell', Cell),
        Attached = Cell
    ;   Attached = none
    ).

%   A cell closed meanwhile has no drivers left to detach.
release_cell(none) :- !.
release_cell(Cell) :-
    nb_setval('$proloop_driven_cell', none),
    catch(cell_detach(Cell), error(existence_error(cell, _), _), true).

arm_of(Self, Cell, Arm) :-
    instance_device(Self, Device),
    (   Device = arm(Cell, Arm)
    ->  true
    ;   throw(error(domain_error(rvm1_device, Device), Self))
    ).

%   The critical sections of a cell are those of its regions, declared
%   under the regions' names: robots in the same cell meet in them.
cell_sections(Cell, Regions) :-
    cell_regions(Cell, Regions),
    forall(member(region(Name, Box), Regions),
           critical_section(Name, [region(Box)])).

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

%   joint_motion_end(+Instruction, +Model, -End): where a
%   joint-interpolated motion ends, a pose or the joints of the nest.
joint_motion_end(move(pose(X, Y, Z, P, R)), _, pose(X, Y, Z, P, R)).
joint_motion_end(nest, Model, Nest) :-
    rvm1_model_figure(Model, nest, Nest).

%   end_joints(+End, +Model, +From, -Joints): the joints at End, for a
%   pose the solution the controller chooses from From.
end_joints(joints(J1, J2, J3, J4, J5), _, _, joints(J1, J2, J3, J4, J5)).
end_joints(pose(X, Y, Z, P, R), Model, From, Joints) :-
    rvm1_model_nearest(Model, pose(X, Y, Z, P, R), From, Joints).

interpolate_joints(joints(A1, A2, A3, A4, A5), joints(B1, B2, B3, B4, B5), S,
                   joints(C1, C2, C3, C4, C5)) :-
    C1 is A1 + S*(B1 - A1),
    C2 is A2 + S*(B2 - A2),
    C3 is A3 + S*(B3 - A3),
    C4 is A4 + S*(B4 - A4),
    C5 is A5 + S*(B5 - A5).

polyline_meets_box(Path, Box) :-
    append(_, [A, B|_], Path),
    path_meets_box(A, B, Box),
    !.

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

%   The formal term must be bound: print_message(error, error(_, _))
%   is not one of these.
prolog:message(error(Formal, Context)) -->
    { nonvar(Formal) },
    robot_message(Formal, Context).

robot_message(rvm1_error(Robot, State, Command), _) -->
    [ '~q: the RV-M1 controller answered error state ~w '-[Robot, State] ],
    rvm1_state(State),
    [ ' after ~q'-[Command] ].
robot_message(existence_error(workpiece_location, Workpiece), _) -->
    [ 'the model does not know where ~q is (set its `at`)'-[Workpiece] ].
robot_message(existence_error(held_workpiece, Robot), Context) -->
    { nonvar(Context), Context = place(Target) },
    [ '~q cannot place anything at ~q: it holds no workpiece'-[Robot, Target] ].
robot_message(failed_task(Task, Action), Robot) -->
    [ '~q failed task ~q: ~q failed'-[Robot, Task, Action] ].
robot_message(existence_error(completed_task, Task), _) -->
    [ 'the plan stopped: its task ~q failed'-[Task] ].
robot_message(domain_error(rvm1_device, Device), Robot) -->
    { atom(Robot) },
    [ '~q drives an RV-M1, but its port is connected to ~q, not an arm(Cell, Arm)'-
      [Robot, Device] ].

rvm1_state(1) --> !, [ '(collision)' ].
rvm1_state(2) --> !, [ '(command not executable)' ].
rvm1_state(_) --> [].
