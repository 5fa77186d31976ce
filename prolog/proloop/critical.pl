:- module(proloop_critical,
          [ critical_section/2,         % +Name, +Options
            current_critical_section/2, % ?Name, ?Options
            enter/1,                    % +Name
            enter/2,                    % +Name, +Timeout
            enter/3,                    % +Name, +Timeout, :Options
            leave/1,                    % +Name
            with_critical_section/2,    % +Sections, :Goal
            with_critical_section/3,    % +Sections, :Goal, +Options
            critical_queue/3,           % +Name, -Holder, -Waiting
            begin_wait/1                % :Record
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(option)).
:- use_module(library(assoc)).
:- use_module(deadline).

/** <module> Critical sections for robots that share a workspace

Robots whose operational spaces overlap share a critical section: a named
resource that one robot at a time may hold while it moves in the shared
space.  Each section keeps a first-come, first-served list of requests
(the book's L_ΩK), served in order: a robot that leaves a section hands it
straight to the oldest request, so no later request can overtake.

The holder of a section is a thread; a thread may enter a section it holds
again (the entries nest and must be left as often).  A thread that ends
holding sections releases them as it ends.  with_critical_section/2
acquires several sections in one global order (the standard order of their
names), which makes programs that only use it free of deadlock, and releases
them however its goal ends: success, failure, exception or cancellation of
the thread.  Programs that nest enter/1 calls by hand, or that wait
holding a section for work that needs it (a PAR_I job, a PAR_II list),
can still build a cycle of waiters; the wait that would close the cycle
raises proloop_deadlock(Cycle) instead of waiting forever.

The cycles are found in a wait-for graph of threads: a thread waiting
for a section waits for its holder, and the hook thread_wait/3 adds the
waits of the other blocking calls of PROLoop (a PAR_I caller waits for
the workers running its jobs, a syncing sender for the mailbox threads
running or about to run its lists).  Every wait that adds edges to the
graph is checked under one lock (begin_wait/1), so of two waits that
close a cycle together the later one sees it.

Every blocking call has a timeout form and raises `time_limit_exceeded`
when it runs out.  The flag `proloop_timeout` (`infinite` or seconds) is
the timeout of the forms without one.
*/

:- meta_predicate
    enter(+, +, :),
    with_critical_section(+, 0),
    with_critical_section(+, 0, +),
    begin_wait(0).

% section_(Name, Options): a declared section.
% holder_(Name, Thread, Depth): Thread holds Name, entered Depth times.
% request_(Name, Seq, Thread, Queue): Thread waits for Name; Queue receives
% the grant.  Requests are asserted in order of Seq, so the first clause of
% a section is the oldest request.
:- dynamic
    section_/2,
    holder_/3,
    request_/4.

%!  critical_section(+Name, +Options) is det.
%
%   Declares the critical section Name (an atom).  Options may give
%   region(box(X1,Y1,Z1,X2,Y2,Z2)), the shared space in cell coordinates
%   (mm), for documentation and for tools that check motions against it.
%   Declaring the same section again with the same options does nothing,
%   so a file that declares sections can be reloaded.
%
%   @error permission_error(modify, critical_section, Name) if Name is
%   declared with other options
%   @error domain_error(critical_section_option, O) for an unknown option

critical_section(Name, Options) :-
    must_be(atom, Name),
    must_be(list, Options),
    maplist(check_section_option, Options),
    with_mutex(proloop_critical, declare_section(Name, Options)).

check_section_option(Option) :-
    var(Option),
    !,
    instantiation_error(Option).
check_section_option(region(Box)) :-
    !,
    must_be(compound, Box),
    (   Box = box(X1, Y1, Z1, X2, Y2, Z2)
    ->  maplist(must_be(number), [X1, Y1, Z1, X2, Y2, Z2])
    ;   domain_error(box, Box)
    ).
check_section_option(Option) :-
    domain_error(critical_section_option, Option).

declare_section(Name, Options) :-
    (   section_(Name, Existing)
    ->  (   Existing == Options
        ->  true
        ;   permission_error(modify, critical_section, Name)
        )
    ;   assertz(section_(Name, Options))
    ).

%!  current_critical_section(?Name, ?Options) is nondet.
%
%   True when Name is a declared section with Options.

current_critical_section(Name, Options) :-
    section_(Name, Options).

%!  enter(+Name) is det.
%
%   Enters the critical section Name, waiting for it first-come,
%   first-served while another thread holds it.  Waits at most the time
%   given by the flag `proloop_timeout`.
%
%   @error existence_error(critical_section, Name) if Name is not declared
%   @error time_limit_exceeded if the flag's timeout runs out
%   @error proloop_deadlock(Cycle) if waiting would close a cycle of
%   waiters; Cycle is a list of waits(Thread, What, Thread2): Thread
%   waits for the section What held by Thread2, for the job job(Template)
%   run by Thread2 or for a list sync(Receiver) run by Thread2

enter(Name) :-
    default_timeout(Timeout),
    enter(Name, Timeout).

%!  enter(+Name, +Timeout) is det.
%
%   As enter/1, waiting at most Timeout seconds (a number, or `infinite`).
%
%   @error time_limit_exceeded if Timeout runs out first

enter(Name, Timeout) :-
    enter(Name, Timeout, []).

%!  enter(+Name, +Timeout, :Options) is det.
%
%   As enter/2.  Option check(Goal) calls Goal every 0.2 s (or every
%   every(Seconds)) while the request waits, keeping its place in the
%   queue; when Goal raises an exception, the request is withdrawn and
%   the exception raised.  A robot waiting for a section so notices
%   that the work it waits for has been called off.
%
%   @error domain_error(enter_option, O) for an unknown option

enter(Name, Timeout, Module:Options) :-
    must_be(atom, Name),
    must_be_timeout(Timeout),
    must_be(list, Options),
    maplist(check_enter_option, Options),
    known_section(Name),
    (   option(check(Check), Options)
    ->  option(every(Every), Options, 0.2),
        Watch = watch(Module:Check, Every)
    ;   Watch = none
    ),
    (   acquire(Name, Timeout, Watch)
    ->  true
    ;   throw(time_limit_exceeded)
    ).

check_enter_option(Option) :-
    (   var(Option)
    ->  instantiation_error(Option)
    ;   Option = check(Goal)
    ->  must_be(callable, Goal)
    ;   Option = every(Seconds)
    ->  must_be(number, Seconds),
        (   Seconds > 0
        ->  true
        ;   domain_error(positive_number, Seconds)
        )
    ;   domain_error(enter_option, Option)
    ).

known_section(Name) :-
    (   section_(Name, _)
    ->  true
    ;   existence_error(critical_section, Name)
    ).

%   acquire(+Name, +Timeout[, +Watch]) is semidet: fails if Timeout ran
%   out.  The request is made in the setup, where no signal can
%   interrupt, and settled in the cleanup: a thread cancelled at any
%   point leaves no request behind and loses no grant.

acquire(Name, Timeout) :-
    acquire(Name, Timeout, none).

acquire(Name, Timeout, Watch) :-
    thread_self(Me),
    release_at_exit,
    deadline(Timeout, Deadline),
    setup_call_catcher_cleanup(
        with_mutex(proloop_critical, request(Name, Me, Outcome)),
        once(await_outcome(Outcome, Deadline, Watch)),
        Catcher,
        settle_outcome(Outcome, Catcher, Name, Me)),
    holder_(Name, Me, _).

%   A thread that ends holding sections releases them as it ends, so
%   that the threads waiting for them get them at once.  The hook is set
%   before the first request, so that no grant can come before it.

release_at_exit :-
    (   nb_current('$proloop_critical_exit', true)
    ->  true
    ;   thread_at_exit(with_mutex(proloop_critical, release_all)),
        nb_setval('$proloop_critical_exit', true)
    ).

release_all :-
    thread_self(Me),
    forall(retract(holder_(Name, Me, _)), hand_over(Name)).

%   The wait must be deterministic: the cleanup that settles the request
%   runs only once the wait has no choice left.

await_outcome(entered, _, _).
await_outcome(wait(_, Queue), Deadline, Watch) :-
    (   Watch = watch(Check, Every)
    ->  await_watching(Queue, Deadline, Check, Every)
    ;   deadline_wait_options(Deadline, Options),
        ignore(thread_get_message(Queue, granted, Options))
    ).
await_outcome(deadlock(Cycle), _, _) :-
    throw(proloop_deadlock(Cycle)).

%   Waits in slices of Every seconds, calling Check between them, until
%   the grant arrives or Deadline passes.
await_watching(Queue, Deadline, Check, Every) :-
    remaining(Deadline, Left),
    (   Left == infinite
    ->  Slice = Every
    ;   Slice is min(Every, Left)
    ),
    (   thread_get_message(Queue, granted, [timeout(Slice)])
    ->  true
    ;   Left \== infinite,
        Left =< Slice
    ->  true
    ;   ignore(Check),
        await_watching(Queue, Deadline, Check, Every)
    ).

request(Name, Me, Outcome) :-
    (   retract(holder_(Name, Me, Depth))
    ->  Depth1 is Depth + 1,
        assertz(holder_(Name, Me, Depth1)),
        Outcome = entered
    ;   holder_(Name, Holder, _)
    ->  request_held(Name, Holder, Me, Outcome)
    ;   assertz(holder_(Name, Me, 1)),
        Outcome = entered
    ).

request_held(Name, Holder, Me, Outcome) :-
    (   \+ alive(Holder)
    ->  print_message(warning, proloop_critical(holder_died(Name, Holder))),
        retractall(holder_(Name, Holder, _)),
        hand_over(Name),
        request(Name, Me, Outcome)
    ;   wait_cycle([waits(Me, Name, Holder)], Me, Cycle)
    ->  Outcome = deadlock(Cycle)
    ;   flag(proloop_critical_request, Seq, Seq + 1),
        message_queue_create(Queue),
        assertz(request_(Name, Seq, Me, Queue)),
        Outcome = wait(Seq, Queue)
    ).

alive(Thread) :-
    catch(thread_property(Thread, status(running)), _, fail).

%   wait_cycle(+Steps, +Me, -Cycle): following one of the waits Steps of
%   Me through what each thread waits for leads back to Me.  A thread may
%   wait for several others (the workers of its PAR_I jobs), so this is a
%   depth-first search of the graph, each thread searched once.

wait_cycle(Steps, Me, Cycle) :-
    maplist(one_step_path, Steps, Paths),
    empty_assoc(Visited),
    search_cycle(Paths, Me, Visited, Cycle).

one_step_path(Step, [Step]).

search_cycle([Path|Paths], Me, Visited, Cycle) :-
    Path = [waits(_, _, Thread)|_],
    (   Thread == Me
    ->  reverse(Path, Cycle)
    ;   get_assoc(Thread, Visited, _)
    ->  search_cycle(Paths, Me, Visited, Cycle)
    ;   put_assoc(Thread, Visited, true, Visited1),
        findall([waits(Thread, What, Next)|Path], waits_for(Thread, What, Next), Longer),
        append(Longer, Paths, Paths1),
        search_cycle(Paths1, Me, Visited1, Cycle)
    ).

waits_for(Thread, Section, Holder) :-
    request_(Section, _, Thread, _),
    holder_(Section, Holder, _).
waits_for(Thread, What, Target) :-
    thread_wait(Thread, What, Target).

%!  thread_wait(?Thread, ?What, ?Target) is nondet.
%
%   Multifile hook: Thread is blocked until thread Target has done What
%   for it.  The modules whose calls block define it (PAR_I jobs in
%   library(proloop/workers), PAR_II lists in library(proloop/mailbox));
%   an edge must hold only while the wait is real, so that a cycle in the
%   graph is a deadlock.

:- multifile thread_wait/3.

%!  begin_wait(:Record) is det.
%
%   Runs Record once, which records a wait of the calling thread that
%   thread_wait/3 reports, atomically with the deadlock check: if the
%   calling thread now waits, through the graph, for itself, the wait
%   must not begin.  Undoing Record when the wait ends (or raises) is the
%   caller's task.
%
%   @error proloop_deadlock(Cycle) if the wait would close a cycle

begin_wait(Record) :-
    thread_self(Me),
    with_mutex(proloop_critical,
               ( once(Record),
                 findall(waits(Me, What, Target), waits_for(Me, What, Target), Steps),
                 (   wait_cycle(Steps, Me, Cycle)
                 ->  throw(proloop_deadlock(Cycle))
                 ;   true
                 ) )).

%   Whatever ended the wait, a request still queued is withdrawn, and a
%   grant that arrived while the waiter was being cancelled is passed on,
%   so that a section is never lost.

settle_outcome(wait(Seq, Queue), Catcher, Name, Me) :-
    !,
    with_mutex(proloop_critical, settle_request(Catcher, Name, Me, Seq, Queue)).
settle_outcome(_, _, _, _).

settle_request(Catcher, Name, Me, Seq, Queue) :-
    message_queue_destroy(Queue),
    (   retract(request_(Name, Seq, Me, Queue))
    ->  true
    ;   Catcher == exit
    ->  true
    ;   release(Name, Me)
    ).

%!  leave(+Name) is det.
%
%   Leaves the critical section Name.  When the last entry of the holder
%   is left, the section goes to the oldest waiting request.
%
%   @error permission_error(leave, critical_section, Name) if the calling
%   thread does not hold Name

leave(Name) :-
    must_be(atom, Name),
    known_section(Name),
    thread_self(Me),
    with_mutex(proloop_critical, release(Name, Me)).

release(Name, Me) :-
    (   retract(holder_(Name, Me, Depth))
    ->  (   Depth > 1
        ->  Depth1 is Depth - 1,
            assertz(holder_(Name, Me, Depth1))
        ;   hand_over(Name)
        )
    ;   permission_error(leave, critical_section, Name)
    ).

hand_over(Name) :-
    (   request_(Name, Seq, Thread, Queue)
    ->  retract(request_(Name, Seq, Thread, Queue)),
        assertz(holder_(Name, Thread, 1)),
        thread_send_message(Queue, granted)
    ;   true
    ).

%!  with_critical_section(+Sections, :Goal) is semidet.
%
%   Runs Goal once holding the critical section Sections, or every
%   section of the list Sections.  The sections are acquired in the
%   standard order of their names, so that two calls never wait for each
%   other in a cycle, and released in reverse order when Goal succeeds,
%   fails or raises, and when the thread is cancelled.  Waits as enter/1.

with_critical_section(Sections, Goal) :-
    default_timeout(Timeout),
    with_critical_section(Sections, Goal, [timeout(Timeout)]).

%!  with_critical_section(+Sections, :Goal, +Options) is semidet.
%
%   As with_critical_section/2.  Option timeout(Seconds) limits the time
%   spent waiting for all the sections together; when it runs out the
%   sections already acquired are released and `time_limit_exceeded` is
%   raised.

with_critical_section(Sections, Goal, Options) :-
    section_list(Sections, Names),
    maplist(known_section, Names),
    option(timeout(Timeout), Options, infinite),
    deadline(Timeout, Deadline),
    thread_self(Me),
    maplist(held_depth(Me), Names, Depths),
    setup_call_cleanup(
        true,
        ( acquire_all(Names, Deadline),
          once(Goal)
        ),
        restore_depths(Names, Depths, Me)).

section_list(Sections, Names) :-
    (   is_list(Sections)
    ->  maplist(must_be(atom), Sections),
        sort(Sections, Names)
    ;   must_be(atom, Sections),
        Names = [Sections]
    ).

acquire_all([], _).
acquire_all([Name|Names], Deadline) :-
    remaining(Deadline, Timeout),
    (   acquire(Name, Timeout)
    ->  acquire_all(Names, Deadline)
    ;   throw(time_limit_exceeded)
    ).

%   The depths a thread held before are the record of what to give back:
%   unlike a list built while acquiring, they stay right wherever a signal
%   interrupts the acquisition.

held_depth(Me, Name, Depth) :-
    (   holder_(Name, Me, Depth0)
    ->  Depth = Depth0
    ;   Depth = 0
    ).

restore_depths(Names, Depths, Me) :-
    reverse(Names, RevNames),
    reverse(Depths, RevDepths),
    maplist(restore_depth(Me), RevNames, RevDepths).

restore_depth(Me, Name, Depth) :-
    with_mutex(proloop_critical, release_to(Name, Me, Depth)).

release_to(Name, Me, Depth) :-
    (   holder_(Name, Me, Current),
        Current > Depth
    ->  release(Name, Me),
        release_to(Name, Me, Depth)
    ;   true
    ).

%!  critical_queue(+Name, -Holder, -Waiting) is det.
%
%   Holder is the thread holding the section Name, or `none`; Waiting is
%   the list of threads whose requests wait for it, oldest first.

critical_queue(Name, Holder, Waiting) :-
    must_be(atom, Name),
    known_section(Name),
    with_mutex(proloop_critical,
               ( (   holder_(Name, Holder0, _)
                 ->  Holder = Holder0
                 ;   Holder = none
                 ),
                 findall(T, request_(Name, _, T, _), Waiting)
               )).


		 /*******************************
		 *            MESSAGES          *
		 *******************************/

:- multifile prolog:message//1.

prolog:message(proloop_deadlock(Cycle)) -->
    { is_list(Cycle) },
    [ 'Deadlock: a cycle of threads waiting for each other:'-[] ],
    cycle_steps(Cycle).
prolog:message(proloop_critical(holder_died(Name, Thread))) -->
    [ 'Critical section ~q: holder ~q ended without leaving it; passed on'-[Name, Thread] ].

cycle_steps([]) --> [].
cycle_steps([waits(Thread, What, Target)|Steps]) -->
    [ nl, '    ~q waits for '-[Thread] ],
    waited_for(What, Target),
    cycle_steps(Steps).

waited_for(job(Template), Worker) -->
    !,
    [ 'its job ~q, run by ~q'-[Template, Worker] ].
waited_for(sync(Receiver), Thread) -->
    !,
    [ 'its list to ~q, run by ~q'-[Receiver, Thread] ].
waited_for(Section, Holder) -->
    [ 'section ~q, held by ~q'-[Section, Holder] ].
