:- module(proloop_native,
          [ rvm1_forward_native/2,       % +Joints, -Pose
            rvm1_backward_all_native/2,  % +Pose, -Solutions
            rvm1_backward_batch_native/2,% +Poses, -Solutions
            rvm1_geometry_native/1,      % -Geometry
            rvm1_set_geometry_native/1,  % +Geometry
            rvm1_model_native/1,         % -Model
            rvm1_forward_in_native/3,    % +Geometry, +Joints, -Pose
            rvm1_nearest_native/4,       % +Geometry, +Pose, +From, -Joints
            cell_open_native/6,          % +Lines, +Factor, +Seed, +Trace, +Log, -Id
            cell_close_native/1,         % +Id
            cell_arms_native/2,          % +Id, -Text
            cell_command_native/4,       % +Id, +Arm, +Command, -Reply
            cell_attach_native/1,        % +Id
            cell_detach_native/1,        % +Id
            cell_detach_everywhere_native/0,
            cell_time_native/2,          % +Id, -Seconds
            cell_wait_native/2,          % +Id, +Seconds
            cell_events_native/3,        % +Id, +From, -Text
            cell_read_barcode_native/3,  % +Id, +Reader, -Text
            cell_reader_faults_native/3, % +Id, +Reader, +Setting
            cell_workpieces_native/2,    % +Id, -Text
            cell_add_workpiece_native/2, % +Id, +Line
            cell_set_conveyor_native/3,  % +Id, +Conveyor, +Speed
            cell_conveyor_native/3,      % +Id, +Conveyor, -Speed
            cell_svg_native/3,           % +Id, +Kind, -Text
            cell_arm_state_native/3,     % +Id, +Arm, -Text
            cell_arm_model_native/3      % +Id, +Arm, -Model
          ]).

/** <module> The native part of PROLoop

This module loads the foreign library `proloop_native`, written in Rust,
and is the only module that does.  Installed as a pack, the library lives
in the pack's `lib/<arch>/` folder, which SWI-Prolog adds to the `foreign`
search path when it attaches the pack.  In a checkout the Makefile builds it
into the same relative place, `lib/<arch>/` beside `prolog/`, which is
added here so that a checkout works without installing anything.

The predicates are the raw interface: they are documented, checked and
wrapped by the modules that use them, such as library(proloop/kinematics).
*/

%!  rvm1_forward_native(+Joints, -Pose) is det.
%
%   The forward transformation of joints/5 into pose/5; wrapped by
%   rvm1_forward/2.

%!  rvm1_backward_all_native(+Pose, -Solutions) is det.
%
%   All joint vectors inside the joint ranges for a pose/5, preferred first;
%   wrapped by rvm1_backward/2 and rvm1_backward_all/2.

%!  rvm1_backward_batch_native(+Poses, -Solutions) is det.
%
%   The preferred joint vector or `unreachable` for each pose of a list, in
%   one call; wrapped by rvm1_backward_batch/2.

%!  rvm1_geometry_native(-Geometry) is det.
%
%   The geometry in force as a term rvm1_geometry/15 of floats; wrapped by
%   rvm1_geometry/1.

%!  rvm1_set_geometry_native(+Geometry) is det.
%
%   Validates an rvm1_geometry/15 term and makes it the process-wide
%   geometry; wrapped by rvm1_set_geometry/1.

%!  rvm1_model_native(-Model) is det.
%
%   The shipped RV-M1 as an option list: geometry(rvm1_geometry/15),
%   joint_speeds(joints/5) in degrees per second, nest(joints/5),
%   grip_time(Seconds), top_linear_speed(MmPerSecond), speed_levels(Lo, Hi)
%   and default_speed(Level); wrapped by rvm1_model/1.

%!  rvm1_forward_in_native(+Geometry, +Joints, -Pose) is det.
%
%   As rvm1_forward_native/2 in the rvm1_geometry/15 term Geometry
%   (validated) instead of the process-wide geometry; wrapped by
%   rvm1_model_forward/3.

%!  rvm1_nearest_native(+Geometry, +Pose, +From, -Joints) is semidet.
%
%   Joints is the solution of Pose in Geometry that needs the least turn
%   of any joint from the joints/5 From, the one the controller chooses,
%   or the preferred solution for From = `none`; fails if Pose is out of
%   reach; wrapped by rvm1_model_nearest/4.

%!  cell_open_native(+Lines, +Factor, +Seed, +Trace, +EventLog, -Id) is det.
%
%   Opens a simulated cell from its description lines (Factor 0.0 is fast
%   mode, Trace '' writes no trace, EventLog 0 keeps the default) and gives
%   its integer Id; wrapped by cell_open/3.

%!  cell_close_native(+Id) is det.
%
%   Closes the cell Id, stopping its arms and waking its waiting threads;
%   wrapped by cell_close/1.

%!  cell_arms_native(+Id, -Text) is det.
%
%   The cell's arm names as the text of a Prolog list; wrapped by
%   cell_arms/2.

%!  cell_command_native(+Id, +Arm, +Command, -Reply) is det.
%
%   Executes one Movemaster command string on Arm in simulated time and
%   gives the reply string; wrapped by cell_command/4.

%!  cell_attach_native(+Id) is det.
%
%   Makes the calling thread a driver of the cell's fast clock; wrapped by
%   cell_attach/1.

%!  cell_detach_native(+Id) is det.
%
%   Ends the calling thread's attachment to the cell; wrapped by
%   cell_detach/1.

%!  cell_detach_everywhere_native is det.
%
%   Detaches the calling thread from every open cell; run by the thread-exit
%   hook that cell_attach/1 installs.

%!  cell_time_native(+Id, -Seconds) is det.
%
%   The cell's simulated time in seconds; wrapped by cell_time/2.

%!  cell_wait_native(+Id, +Seconds) is det.
%
%   Lets Seconds of simulated time pass; wrapped by cell_wait/2.

%!  cell_events_native(+Id, +From, -Text) is det.
%
%   The events from index From on as term text, led by discarded(N) when
%   the log no longer keeps some; wrapped by cell_events/2 and
%   cell_events/3.

%!  cell_read_barcode_native(+Id, +Reader, -Text) is det.
%
%   One reading of Reader as term text (code/1, read_error/2 or
%   system_error/2); wrapped by cell_read_barcode/3.

%!  cell_reader_faults_native(+Id, +Reader, +Setting) is det.
%
%   Sets Reader's fault injection from its text form (`none`,
%   `probability R S` or `script ...`); wrapped by cell_reader_faults/3.

%!  cell_workpieces_native(+Id, -Text) is det.
%
%   Every workpiece with its barcode, centre and holder as term text;
%   wrapped by cell_workpieces/2.

%!  cell_add_workpiece_native(+Id, +Line) is det.
%
%   Adds a workpiece given as one description line; wrapped by
%   cell_add_workpiece/2.

%!  cell_set_conveyor_native(+Id, +Conveyor, +Speed) is det.
%
%   Sets a conveyor's belt speed in mm/s (a float); wrapped by
%   cell_set_conveyor_speed/3.

%!  cell_conveyor_native(+Id, +Conveyor, -Speed) is det.
%
%   A conveyor's belt speed in mm/s; wrapped by cell_conveyor_speed/3.

%!  cell_svg_native(+Id, +Kind, -Text) is det.
%
%   The SVG text of the cell seen from above and from the side (Kind
%   `views`) or of its timeline (Kind `timeline`); wrapped by cell_svg/2 and
%   cell_timeline_svg/2.

%!  cell_arm_state_native(+Id, +Arm, -Text) is det.
%
%   Arm's joints, pose, gripper, error state, speed level and busy flag as
%   term text; wrapped by cell_arm_state/3.

%!  cell_arm_model_native(+Id, +Arm, -Model) is det.
%
%   The model of Arm as rvm1_model_native/1 gives it, with the geometry
%   and joint speeds of the arm's URDF; wrapped by cell_arm_model/3.

:- multifile user:file_search_path/2.
:- dynamic user:file_search_path/2.

:- prolog_load_context(directory, Dir),
   current_prolog_flag(arch, Arch),
   atomic_list_concat([Dir, '/../../lib/', Arch], LibDir0),
   absolute_file_name(LibDir0, LibDir),
   (   user:file_search_path(foreign, LibDir)
   ->  true
   ;   assertz(user:file_search_path(foreign, LibDir))
   ).

:- use_foreign_library(foreign(proloop_native)).
