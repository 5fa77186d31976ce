:- module(proloop_native,
          [ rvm1_forward_native/2,       % +Joints, -Pose
            rvm1_backward_all_native/2,  % +Pose, -Solutions
            rvm1_backward_batch_native/2,% +Poses, -Solutions
            rvm1_geometry_native/1,      % -Geometry
            rvm1_set_geometry_native/1,  % +Geometry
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
            cell_arm_state_native/3      % +Id, +Arm, -Text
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
