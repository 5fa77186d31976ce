/*  Tests of library(proloop/names), the name server.
*/
:- module(test_names, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(proloop)).
:- use_module(library(proloop/names)).

deterministic(Goal) :-
    call_cleanup(Goal, Det = true),
    Det == true.

:- begin_tests(name_server).

test(fresh_name_is_atom, [true(atom(Name))]) :-
    name_server(Name).
test(fresh_names_differ, [true(A \== B)]) :-
    name_server(A),
    name_server(B).
test(fresh_name_not_in_use, [true(\+ memberchk(Name, Names))]) :-
    name_server(Name),
    name_space(Names).
test(fresh_name_skips_names_in_use, [true(Fresh \== Taken)]) :-
    flag(proloop_fresh_name, N, N),
    Next is N + 1,
    atom_concat(object_, Next, Taken),
    setup_call_cleanup(register_name(Taken, class, local),
                       name_server(Fresh),
                       unregister_name(Taken)).
test(fresh_name_deterministic) :-
    deterministic(name_server(_)).
test(unused_atom_admitted) :-
    deterministic(name_server(tn_never_used)).
test(admission_reserves_nothing, [true(\+ memberchk(tn_never_used, Names))]) :-
    name_server(tn_never_used),
    name_space(Names).
test(name_in_use, [error(permission_error(create, object, object))]) :-
    name_server(object).
test(not_a_name, [error(type_error(object_name, 42))]) :-
    name_server(42).
test(compound_not_a_name, [error(type_error(object_name, f(x)))]) :-
    name_server(f(x)).
test(string_not_a_name, [error(type_error(object_name, "s"))]) :-
    name_server("s").

:- end_tests(name_server).

:- begin_tests(name_space).

test(root_class_in_use, [true(memberchk(object, Names))]) :-
    name_space(Names).
test(sorted_set, [true(Names == Sorted)]) :-
    name_space(Names),
    sort(Names, Sorted).
test(deterministic) :-
    deterministic(name_space(_)).
test(registered_name_listed,
     [ setup(register_name(tn_listed, class, local)),
       cleanup(unregister_name(tn_listed)),
       true(memberchk(tn_listed, Names))
     ]) :-
    name_space(Names).

:- end_tests(name_space).

:- begin_tests(registration).

test(register_and_lookup,
     [ cleanup(unregister_name(tn_entry)),
       true(Kind-Location == instance(some_class)-local)
     ]) :-
    register_name(tn_entry, instance(some_class), local),
    name_entry(tn_entry, Kind, Location).
test(register_fresh, [cleanup(unregister_name(Name)), true(atom(Name))]) :-
    register_name(Name, class, local).
test(register_twice,
     [ setup(register_name(tn_twice, class, local)),
       cleanup(unregister_name(tn_twice)),
       error(permission_error(create, object, tn_twice))
     ]) :-
    register_name(tn_twice, class, local).
test(lookup_deterministic,
     [ setup(register_name(tn_det, class, local)),
       cleanup(unregister_name(tn_det))
     ]) :-
    deterministic(name_entry(tn_det, _, _)).
test(unregister_frees_name) :-
    register_name(tn_reuse, class, local),
    unregister_name(tn_reuse),
    name_server(tn_reuse),
    register_name(tn_reuse, class, local),
    unregister_name(tn_reuse).
test(unregister_unknown) :-
    deterministic(unregister_name(tn_not_registered)).
test(unregister_not_atom, [error(type_error(atom, 7))]) :-
    unregister_name(7).
test(setup_sees_name_unregistered,
     [ cleanup(unregister_name(tn_setup)),
       true(Seen == false)
     ]) :-
    register_name(tn_setup, class, local,
                  ( name_entry(tn_setup, _, _) -> Seen = true ; Seen = false )).
test(failed_setup_records_nothing, [true(\+ name_entry(tn_failed, _, _))]) :-
    \+ register_name(tn_failed, class, local, fail).
test(raising_setup_records_nothing, [true(\+ name_entry(tn_raised, _, _))]) :-
    catch(register_name(tn_raised, class, local, throw(oops)), oops, true).
test(teardown_runs_after_release, [true(Seen == false)]) :-
    register_name(tn_teardown, class, local),
    unregister_name(tn_teardown,
                    ( name_entry(tn_teardown, _, _) -> Seen = true ; Seen = false )).

:- end_tests(registration).

:- begin_tests(name_threads).

fresh_names(Count, Names) :-
    length(Names, Count),
    maplist(name_server, Names).

test(fresh_names_unique_across_threads, [true(Length =:= 400)]) :-
    concurrent_fresh_names(4, 100, All),
    sort(All, Unique),
    length(Unique, Length).

concurrent_fresh_names(Threads, PerThread, All) :-
    message_queue_create(Queue),
    findall(Id,
            ( between(1, Threads, _),
              thread_create(( fresh_names(PerThread, Names),
                              thread_send_message(Queue, names(Names))
                            ), Id, [])
            ),
            Ids),
    maplist(thread_join, Ids),
    findall(Names, ( member(_, Ids), thread_get_message(Queue, names(Names)) ), Lists),
    message_queue_destroy(Queue),
    append(Lists, All).

test(fresh_numbers_grow_and_differ_across_threads, [true(Distinct-Growing == 600-true)]) :-
    message_queue_create(Queue),
    findall(Id,
            ( between(1, 3, _),
              thread_create(( length(Ns, 200),
                              maplist([N]>>fresh_number(tn_counter, N), Ns),
                              thread_send_message(Queue, numbers(Ns)) ), Id, [])
            ),
            Ids),
    maplist(thread_join, Ids),
    findall(Ns, ( member(_, Ids), thread_get_message(Queue, numbers(Ns)) ), Lists),
    message_queue_destroy(Queue),
    append(Lists, All),
    sort(All, Unique),
    length(Unique, Distinct),
    (   forall(member(Ns, Lists), sort(Ns, Ns)) -> Growing = true ; Growing = false ).

try_register(Name, Queue) :-
    catch(( register_name(Name, class, local),
            thread_send_message(Queue, won)
          ),
          error(permission_error(create, object, Name), _),
          thread_send_message(Queue, lost)).

test(one_winner_per_name,
     [ cleanup(unregister_name(tn_contended)),
       true(Outcomes == [lost, lost, lost, won])
     ]) :-
    message_queue_create(Queue),
    findall(Id,
            ( between(1, 4, _),
              thread_create(try_register(tn_contended, Queue), Id, [])
            ),
            Ids),
    maplist(thread_join, Ids),
    findall(O, ( member(_, Ids), thread_get_message(Queue, O) ), Outcomes0),
    message_queue_destroy(Queue),
    msort(Outcomes0, Outcomes).

:- end_tests(name_threads).
