/*  The lock of each object, for exclusive/1 in method bodies.
*/

:- module(proloop_locks,
          [ with_object_lock/2,         % +Instance, :Goal
            destroy_object_lock/1       % +Instance
          ]).

/** <module> Object locks

Each object has a reentrant lock, a mutex named after it, that the
exclusive parts of its methods run under (exclusive/1, see
library(proloop/messages)).  The mutex comes into being the first time
it is used and is destroyed with its object, so that a program that
creates and destroys many objects does not keep a mutex for each.
*/

:- meta_predicate with_object_lock(+, 0).

% object_lock_(Instance): Instance has used its lock, whose mutex exists
% unless the first use is just making it.
:- dynamic object_lock_/1.

%!  with_object_lock(+Instance, :Goal) is semidet.
%
%   Runs Goal once holding the lock of Instance.

with_object_lock(Instance, Goal) :-
    (   object_lock_(Instance)
    ->  true
    ;   with_mutex(proloop_locks,
                   (   object_lock_(Instance)
                   ->  true
                   ;   assertz(object_lock_(Instance))
                   ))
    ),
    lock_name(Instance, Mutex),
    with_mutex(Mutex, Goal).

%!  destroy_object_lock(+Instance) is det.
%
%   Destroys the lock of Instance if it has one.  A thread holding it
%   keeps it until it lets go; the lock is gone then, and a new object of
%   the same name gets a new one.  An object that never used its lock
%   costs one look-up here.

destroy_object_lock(Instance) :-
    (   object_lock_(Instance),
        retract(object_lock_(Instance))
    ->  lock_name(Instance, Mutex),
        catch(mutex_destroy(Mutex), error(existence_error(mutex, _), _), true)
    ;   true
    ).

lock_name(Instance, Mutex) :-
    atom_concat('proloop exclusive ', Instance, Mutex).
