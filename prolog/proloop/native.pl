:- module(proloop_native,
          [ rvm1_forward_native/2,       % +Joints, -Pose
            rvm1_backward_all_native/2,  % +Pose, -Solutions
            rvm1_backward_batch_native/2,% +Poses, -Solutions
            rvm1_geometry_native/1,      % -Geometry
            rvm1_set_geometry_native/1,  % +Geometry
            rvm1_model_native/1,         % -Model
            rvm1_forward_in_native/3,    % +Geometry, +Joints, -Pose
            rvm1_nearest_native/4,       % +Geometry, +Pose, +From, -Joints
            cell_open_native/6,          % +Items, +Factor, +Seed, +Trace, +Log, -Cell
            cell_close_native/1,         % +Cell
            cell_arms_native/2,          % +Cell, -Arms
            cell_command_native/4,       % +Cell, +Arm, +Command, -Reply
            cell_attach_native/1,        % +Cell
            cell_detach_native/1,        % +Cell
            cell_detach_everywhere_native/0,
            cell_time_native/2,          % +Cell, -Seconds
            cell_wait_native/2,          % +Cell, +Seconds
            cell_events_native/3,        % +Cell, +From, -Events
            cell_read_barcode_native/3,  % +Cell, +Reader, -Result
            cell_reader_faults_native/3, % +Cell, +Reader, +Faults
            cell_workpieces_native/2,    % +Cell, -Workpieces
            cell_add_workpiece_native/2, % +Cell, +Workpiece
            cell_description_native/2,   % +Cell, -Description
            cell_set_conveyor_native/3,  % +Cell, +Conveyor, +Speed
            cell_conveyor_native/3,      % +Cell, +Conveyor, -Speed
            cell_svg_native/3,           % +Cell, +Kind, -Text
            cell_arm_state_native/3,     % +Cell, +Arm, -State
            cell_arm_model_native/3,     % +Cell, +Arm, -Model
            mailbox_native/1,            % -Mailbox
            mailbox_request_native/2,    % +Mailbox, ?Id
            mailbox_close_native/1,      % +Mailbox
            mailbox_drained_native/1,    % +Mailbox
            mailbox_serve_native/3,      % +Mailbox, +Id, -Outcome
            mailbox_take_native/3,       % +Mailbox, +Id, -Outcome
            mailbox_served_native/2,     % +Mailbox, +Id
            mailbox_request_state_native/3, % +Mailbox, +Id, -State
            mailbox_blocked_native/2,    % +Mailbox, +Id
            mailbox_withdraw_native/1,   % -Number
            mailbox_withdrawals_native/1, % -Count
            network_defaults_native/1,   % -Defaults
            network_open_native/8,       % +Topology, +Rate, +Startup, +Hop, +Packet, +Switch, +Log, -Net
            network_close_native/1,      % +Net
            network_nodes_native/2,      % +Net, -Count
            network_links_native/2,      % +Net, -Links
            network_route_native/4,      % +Net, +From, +To, -Nodes
            network_transfer_time_native/5, % +Net, +Bytes, +From, +To, -Seconds
            network_send_native/7,       % +Net, +From, +To, +Payload, +Depart, +Label, -Arrive
            network_activate_native/5,   % +Net, +Node, +At, +Label, -Start
            network_work_native/5,       % +Net, +Node, +At, +Seconds, -End
            network_time_native/2,       % +Net, -Seconds
            network_stats_native/2,      % +Net, -Stats
            network_events_native/3,     % +Net, +From, -Events
            network_svg_native/3,        % +Net, +Kind, -Text
            net_open_native/8,           % +Node, +Namespace, +Listen, +Connect, +Multicast, +User, +Password, +Lease
            net_close_native/0,
            net_node_native/1,           % -Node
            net_peers_native/1,          % -Nodes
            net_export_native/1,         % +Name
            net_unexport_native/1,       % +Name
            net_remote_names_native/1,   % -Pairs
            net_owner_native/2,          % +Name, -Node
            net_call_native/4,           % +Name, +Payload, +Timeout, -Reply
            net_post_native/2,           % +Name, +Payload
            net_report_native/2,         % +Node, +Payload
            net_stop_native/1,           % +Node
            net_next_incoming_native/2,  % +Timeout, -Incoming
            net_wait_stalled_native/1,   % +Timeout
            net_reply_native/2,          % +Id, +Text
            ivar_store_native/2,         % +Instance, +Declarations
            ivar_get_native/3,           % +Instance, +Name, -Value
            ivar_set_native/3,           % +Instance, +Name, +Value
            ivar_values_native/2,        % +Instance, -Pairs
            ivar_close_native/1          % +Instance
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

%!  cell_open_native(+Items, +Factor, +Seed, +Trace, +EventLog, -Cell) is det.
%
%   Opens a simulated cell from a list of description terms, checked and
%   read by the native cell (Factor 0.0 is fast mode, Trace '' writes no
%   trace, EventLog 0 keeps the default), and gives its handle, a
%   `proloop_cell` blob; wrapped by cell_open/3.  The predicates below take
%   that handle as Cell.

%!  cell_close_native(+Cell) is det.
%
%   Closes the cell, stopping its arms and waking its waiting threads;
%   wrapped by cell_close/1.

%!  cell_arms_native(+Cell, -Arms) is det.
%
%   The list of the cell's arm names; wrapped by cell_arms/2.

%!  cell_command_native(+Cell, +Arm, +Command, -Reply) is det.
%
%   Executes one Movemaster command string on Arm in simulated time and
%   gives the reply string; wrapped by cell_command/4.

%!  cell_attach_native(+Cell) is det.
%
%   Makes the calling thread a driver of the cell's fast clock; wrapped by
%   cell_attach/1.

%!  cell_detach_native(+Cell) is det.
%
%   Ends the calling thread's attachment to the cell; wrapped by
%   cell_detach/1.

%!  cell_detach_everywhere_native is det.
%
%   Detaches the calling thread from every cell not yet freed; run by the
%   thread-exit hook that cell_attach/1 installs.

%!  cell_time_native(+Cell, -Seconds) is det.
%
%   The cell's simulated time in seconds; wrapped by cell_time/2.

%!  cell_wait_native(+Cell, +Seconds) is det.
%
%   Lets Seconds of simulated time pass; wrapped by cell_wait/2.

%!  cell_events_native(+Cell, +From, -Events) is det.
%
%   The list of events from index From on, led by discarded(N) when the
%   log no longer keeps some; wrapped by cell_events/2 and cell_events/3.

%!  cell_read_barcode_native(+Cell, +Reader, -Result) is det.
%
%   One reading of Reader: code/1, read_error/2 or system_error/2;
%   wrapped by cell_read_barcode/3.

%!  cell_reader_faults_native(+Cell, +Reader, +Faults) is det.
%
%   Sets Reader's fault injection from the term `none`,
%   probability(ReadError, SystemError) or script(Reads); wrapped by
%   cell_reader_faults/3.

%!  cell_workpieces_native(+Cell, -Workpieces) is det.
%
%   Every workpiece with its barcode, centre and holder; wrapped by
%   cell_workpieces/2.

%!  cell_add_workpiece_native(+Cell, +Workpiece) is det.
%
%   Adds a workpiece(Name, Options) term of a description; wrapped by
%   cell_add_workpiece/2.

%!  cell_description_native(+Cell, -Description) is det.
%
%   The cell's items in the order given with every option filled in;
%   wrapped by cell_description/2.

%!  cell_set_conveyor_native(+Cell, +Conveyor, +Speed) is det.
%
%   Sets a conveyor's belt speed in mm/s (a float); wrapped by
%   cell_set_conveyor_speed/3.

%!  cell_conveyor_native(+Cell, +Conveyor, -Speed) is det.
%
%   A conveyor's belt speed in mm/s; wrapped by cell_conveyor_speed/3.

%!  cell_svg_native(+Cell, +Kind, -Text) is det.
%
%   The SVG text of the cell seen from above and from the side (Kind
%   `views`) or of its timeline (Kind `timeline`); wrapped by cell_svg/2 and
%   cell_timeline_svg/2.

%!  cell_arm_state_native(+Cell, +Arm, -State) is det.
%
%   Arm's joints, pose, gripper, error state, speed level and busy flag;
%   wrapped by cell_arm_state/3.

%!  cell_arm_model_native(+Cell, +Arm, -Model) is det.
%
%   The model of Arm as rvm1_model_native/1 gives it, with the geometry
%   and joint speeds of the arm's URDF; wrapped by cell_arm_model/3.

%!  mailbox_native(-Mailbox) is det.
%!  mailbox_request_native(+Mailbox, ?Id) is semidet.
%!  mailbox_serve_native(+Mailbox, +Id, -Outcome) is semidet.
%!  mailbox_take_native(+Mailbox, +Id, -Outcome) is semidet.
%!  mailbox_served_native(+Mailbox, +Id) is det.
%
%   The table of the requests of a PAR_II mailbox, and a request Id
%   queued there: a new one, or one taken back and given back.  The
%   mailbox thread (serve) or the sender (take) claims a queued request,
%   Outcome `run` or `withdrawn(N)`; whoever comes second fails.  The
%   mailbox thread runs a request from its claim until it has served it.
%   Wrapped by library(proloop/mailbox).

%!  mailbox_close_native(+Mailbox) is det.
%!  mailbox_drained_native(+Mailbox) is semidet.
%
%   A closed mailbox takes no more requests (mailbox_request_native/2
%   fails); it is drained once every request it took has ended.

%!  mailbox_request_state_native(+Mailbox, +Id, -State) is semidet.
%!  mailbox_blocked_native(+Mailbox, +Id) is semidet.
%!  mailbox_withdraw_native(-Number) is det.
%!  mailbox_withdrawals_native(-Count) is det.
%
%   State is `queued` or `running` until request Id has ended; Id is
%   blocked while it is queued and the mailbox thread runs another
%   request.  mailbox_withdraw_native/1 withdraws every request queued
%   in any mailbox, the Number-th withdrawal: a later claim of one has
%   Outcome `withdrawn(Number)`.  Count is the number of withdrawals
%   made so far.

%!  network_defaults_native(-Defaults) is det.
%
%   The options of network_open/3 with their defaults, a T800's.

%!  network_open_native(+Topology, +Rate, +Startup, +Hop, +Packet, +Switch,
%!                      +EventLog, -Net) is det.
%
%   Opens a network emulator; Packet 0 is store-and-forward, EventLog 0
%   the default log.  Wrapped by network_open/3.

%!  network_close_native(+Net) is det.
%!  network_nodes_native(+Net, -Count) is det.
%!  network_links_native(+Net, -Links) is det.
%!  network_route_native(+Net, +From, +To, -Nodes) is det.
%!  network_transfer_time_native(+Net, +Bytes, +From, +To, -Seconds) is det.
%
%   Close a network, and its nodes, links, routes and the analytic cost
%   of a message; wrapped by the predicates of library(proloop/network)
%   of the same names.

%!  network_send_native(+Net, +From, +To, +Payload, +Depart, +Label,
%!                      -Arrive) is det.
%!  network_activate_native(+Net, +Node, +At, +Label, -Start) is det.
%!  network_work_native(+Net, +Node, +At, +Seconds, -End) is det.
%
%   Time a message (Payload a byte count or a text), the start of a
%   method activation on a node, and work on a node, in virtual seconds;
%   the timing of library(proloop/network).

%!  network_time_native(+Net, -Seconds) is det.
%!  network_stats_native(+Net, -Stats) is det.
%!  network_events_native(+Net, +From, -Events) is det.
%!  network_svg_native(+Net, +Kind, -Text) is det.
%
%   The latest virtual time, the statistics, the events from index From
%   on and the SVG text (Kind `topology` or `timeline`) of a network;
%   wrapped by library(proloop/network).

%!  net_open_native(+Node, +Namespace, +Listen, +Connect, +Multicast,
%!                  +User, +Password, +Lease) is det.
%
%   Opens the process's zenoh session as node Node (an atom) in Namespace,
%   listening on and connecting to the endpoint atoms of Listen and
%   Connect, with multicast scouting if Multicast is `true`, presenting and
%   accepting only User and Password unless User is '', and a link lease of
%   Lease seconds; wrapped by net_open/1.

%!  net_close_native is det.
%
%   Closes the session, withdrawing its names and ending every wait on it;
%   nothing happens when none is open.  Wrapped by net_close/0.

%!  net_node_native(-Node) is det.
%!  net_peers_native(-Nodes) is det.
%
%   This session's node name, and the sorted list of the other live nodes;
%   wrapped by net_node/1 and net_peers/1.

%!  net_export_native(+Name) is det.
%!  net_unexport_native(+Name) is det.
%
%   Serve Name to the other processes after the claim protocol of
%   docs/distribution.md, raising permission_error(create, object, Name)
%   when a live peer serves or wins it; withdraw it.  Wrapped by
%   net_export/1 and net_unexport/1.

%!  net_remote_names_native(-Pairs) is det.
%
%   The sorted list of Name-Node for the names live peers serve; the
%   network half of name_space/1.

%!  net_owner_native(+Name, -Node) is semidet.
%
%   Node serves Name (this node included); fails if no live node does.

%!  net_call_native(+Name, +Payload, +Timeout, -Reply) is det.
%
%   Sends the string Payload to the remote object Name and gives the reply
%   string; Timeout is seconds or `infinite`.  Raises existence_error(object,
%   Name) when nobody serves Name or its server dies meanwhile, and
%   time_limit_exceeded when no reply comes in time.

%!  net_post_native(+Name, +Payload) is det.
%!  net_report_native(+Node, +Payload) is det.
%!  net_stop_native(+Node) is det.
%
%   Send the string Payload one way to the remote object Name, a report to
%   Node, or an emergency stop to Node.

%!  net_next_incoming_native(+Timeout, -Incoming) is semidet.
%
%   The next message for this node, waiting up to Timeout (seconds or
%   `infinite`): request(Id, Name, Payload, From), one_way(Name, Payload,
%   From), report(From, Payload) or stop(From); fails when nothing came in
%   time.

%!  net_wait_stalled_native(+Timeout) is semidet.
%
%   Succeeds when what arrived for this node has waited 10 ms with no
%   thread taking any (all of them are busy); fails when that did not
%   happen within Timeout (seconds or `infinite`).

%!  net_reply_native(+Id, +Text) is det.
%
%   Answers request Id with the string Text, from any thread; a request
%   whose caller gave up is ignored.

%!  ivar_store_native(+Instance, +Declarations) is det.
%
%   Makes the store of instance variables of Instance, holding `Name =
%   Default` for each element of Declarations, in order; wrapped by
%   library(proloop/objects).  An Instance that has a store already is a
%   permission_error(create, object, Instance).

%!  ivar_get_native(+Instance, +Name, -Value) is semidet.
%
%   Value is a copy of variable Name of Instance; fails when Instance has
%   no store or its store no variable Name.

%!  ivar_set_native(+Instance, +Name, +Value) is semidet.
%
%   Makes a copy of Value the value of Name; fails, changing nothing,
%   when Instance has no store, its store no variable Name, or Value is
%   cyclic.

%!  ivar_values_native(+Instance, -Pairs) is semidet.
%
%   Pairs is `Name = Value` for every variable of Instance, in the order
%   of declaration; fails when Instance has no store.

%!  ivar_close_native(+Instance) is det.
%
%   Removes the store of Instance and frees its values, if it has one.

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
