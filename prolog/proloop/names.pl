/*  PROLoop name server.

    Every object of a PROLoop program, class or instance, is known by an
    atom that is unique in the process.  This module is the one place
    that knows which names are in use, what kind of object each names and
    where it lives, so that senders need nothing but the receiver's name.
*/

:- module(proloop_names,
          [ name_server/1,              % ?Name
            name_space/1,               % -Names
            register_name/3,            % ?Name, +Kind, +Location
            register_name/4,            % ?Name, +Kind, +Location, :Setup
            unregister_name/1,          % +Name
            unregister_name/2,          % +Name, :Teardown
            name_entry/3,               % ?Name, ?Kind, ?Location
            remote_name/2,              % ?Name, ?Node
            fresh_number/2              % +Counter, -Number
          ]).
:- use_module(library(error)).
:- meta_predicate
    register_name(?, +, +, 0),
    unregister_name(+, 0).

/** <module> PROLoop name server

The name server admits names for new objects and records, for every
name in use, its kind (`class` or instance(Class)) and its location.
All objects are `local` for now; a location is what a message sender
consults to reach an object living elsewhere.

Registration and release are atomic: they run under the mutex
`proloop_names`, so two threads can never obtain the same name.
*/

:- dynamic
    entry/3.                            % Name, Kind, Location

%!  name_server(?Name) is det.
%
%   Admit Name for a new object.  If Name is unbound it is bound to a
%   fresh atom that is not in use.  If Name is an atom that is not in
%   use, name_server/1 succeeds.  The name is not reserved: creation
%   reserves it atomically with register_name/3.
%
%   @error permission_error(create, object, Name) if Name is in use.
%   @error type_error(object_name, Name) if Name is neither an atom nor
%   a variable.

name_server(Name) :-
    var(Name),
    !,
    with_mutex(proloop_names, fresh_name(Name)).
name_server(Name) :-
    admissible(Name).

admissible(Name) :-
    (   atom(Name)
    ->  (   entry(Name, _, _)
        ->  permission_error(create, object, Name)
        ;   remote_name(Name, _)
        ->  permission_error(create, object, Name)
        ;   true
        )
    ;   type_error(object_name, Name)
    ).

% The numbers only grow, so a fresh name is never handed out twice even
% when it was not used; names a program chose itself are skipped.
fresh_name(Name) :-
    fresh_number(proloop_fresh_name, N),
    atom_concat(object_, N, Candidate),
    (   (   entry(Candidate, _, _)
        ;   remote_name(Candidate, _)
        )
    ->  fresh_name(Name)
    ;   Name = Candidate
    ).

%!  fresh_number(+Counter, -Number) is det.
%
%   Number is a positive integer that the counter Counter, an atom, has
%   never given in this process, and larger than every number it gave
%   the calling thread before.  Each thread takes its numbers from a
%   block of its own, which it reserves with one update of the shared
%   flag Counter, so that a number costs no update of shared state.  The
%   thread keeps the next number and the end of its block in global
%   variables, integers that nb_linkval/2 stores with nothing to copy.

fresh_number(Counter, Number) :-
    block_keys(Counter, NextKey, EndKey),
    (   nb_current(NextKey, Number0),
        nb_current(EndKey, End),
        Number0 < End
    ->  Number = Number0
    ;   fresh_block(Size),
        flag(Counter, Start, Start + Size),
        Number is Start + 1,
        End is Number + Size,
        nb_linkval(EndKey, End)
    ),
    Next is Number + 1,
    nb_linkval(NextKey, Next).

block_keys(proloop_fresh_name, '$proloop_name_next', '$proloop_name_end') :- !.
block_keys(proloop_request, '$proloop_request_next', '$proloop_request_end') :- !.
block_keys(Counter, NextKey, EndKey) :-
    atom_concat(Counter, '$next', NextKey),
    atom_concat(Counter, '$end', EndKey).

fresh_block(64).

%!  name_space(-Names:list(atom)) is det.
%
%   Names is the sorted list of all names in use, classes and
%   instances alike: those of this process and those that live peers
%   serve (remote_name/2).

name_space(Names) :-
    findall(Name, ( entry(Name, _, _) ; remote_name(Name, _) ), Names0),
    sort(Names0, Names).

%!  remote_name(?Name, ?Node) is nondet.
%
%   Hook: Name is an object that the live peer Node serves, in another
%   process (library(proloop/net) defines the clauses).  A name a peer
%   serves cannot be created here, and messages to it go to that peer.
%   Semidet when Name is given.

:- multifile remote_name/2.
:- dynamic remote_name/2.

%!  register_name(?Name, +Kind, +Location) is det.
%!  register_name(?Name, +Kind, +Location, :Setup) is det.
%
%   Admit Name as name_server/1 does and record it as the name of an
%   object of Kind (`class` or instance(Class)) living at Location, in
%   one atomic step.  Setup runs (as once/1) after Name is admitted and
%   before it becomes visible, so nobody can reach a half-made object;
%   if Setup fails or raises, nothing is recorded.
%
%   @error as name_server/1.

register_name(Name, Kind, Location) :-
    register_name(Name, Kind, Location, true).

register_name(Name, Kind, Location, Setup) :-
    with_mutex(proloop_names, locked_register_name(Name, Kind, Location, Setup)).

locked_register_name(Name, Kind, Location, Setup) :-
    (   var(Name)
    ->  fresh_name(Name)
    ;   admissible(Name)
    ),
    once(Setup),
    assertz(entry(Name, Kind, Location)).

%!  unregister_name(+Name) is det.
%!  unregister_name(+Name, :Teardown) is det.
%
%   Release Name, which may then be admitted again.  Teardown runs (as
%   once/1) after the name has gone, atomically with respect to
%   register_name/4, so a name is never reused before its old object has
%   been taken apart.  Releasing a name that is not in use does nothing
%   but run Teardown.

unregister_name(Name) :-
    unregister_name(Name, true).

unregister_name(Name, Teardown) :-
    (   atom(Name)
    ->  true
    ;   must_be(atom, Name)
    ),
    with_mutex(proloop_names, locked_unregister_name(Name, Teardown)).

% A name has one entry at most: register_name/4 admits it only once.
locked_unregister_name(Name, Teardown) :-
    (   retract(entry(Name, _, _))
    ->  true
    ;   true
    ),
    once(Teardown).

%!  name_entry(?Name, ?Kind, ?Location) is nondet.
%
%   True when Name is in use for an object of Kind living at Location.
%   Det when Name is given.

name_entry(Name, Kind, Location) :-
    atom(Name),
    !,
    entry(Name, Kind0, Location0),
    !,
    Kind = Kind0,
    Location = Location0.
name_entry(Name, Kind, Location) :-
    entry(Name, Kind, Location).
