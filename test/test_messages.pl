/*  Tests of library(proloop/messages): the SEQ operator.
*/
:- module(test_messages, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(proloop)).
:- use_module(programs/cell_robots).
:- use_module(programs/method_clauses).

deterministic(Goal) :-
    call_cleanup(Goal, Det = true),
    Det == true.

message_text(Term, Text) :-
    phrase('$messages':translate_message(Term), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

%   run_time(+Receiver, +Messages) sends with the run-time path: the
%   message is not known where the send is compiled.

run_time(Receiver, Messages) :-
    Receiver :: Messages.

unbound(_).

read_in_this_module(String, Term) :-
    term_string(Term, String, [module(test_messages)]).

setup_arm(Name) :-
    cr_arm :: create(Name, none).

:- begin_tests(seq).

test(single_message, [true(Text == 'arm: robot at 10')]) :-
    cr_robot_1 :: describe(Text).
test(single_message_run_time, [true(Text == 'arm: robot at 10')]) :-
    run_time(cr_robot_1, describe(Text)).
test(list_in_order, [setup(setup_arm(tm_list)), cleanup(tm_list :: destroy), true(T == 'arm: robot at 5')]) :-
    tm_list :: [set_val(pos_nr1, 5), describe(T)].
test(list_run_time, [setup(setup_arm(tm_rt)), cleanup(tm_rt :: destroy), true(T == 'arm: robot at 5')]) :-
    run_time(tm_rt, [set_val(pos_nr1, 5), describe(T)]).
test(empty_list) :-
    deterministic(cr_robot_1 :: []).
test(empty_list_run_time) :-
    deterministic(run_time(cr_robot_1, [])).
test(deterministic_method) :-
    deterministic(cr_robot_1 :: describe(_)).
test(deterministic_method_run_time) :-
    deterministic(run_time(cr_robot_1, describe(_))).
test(deterministic_list) :-
    deterministic(cr_robot_1 :: [describe(_), kind(_)]).
test(nondeterministic_method, [true(Xs == [a, b, c])]) :-
    findall(X, cr_robot_1 :: choose(X), Xs).
test(nondeterministic_run_time, [true(Xs == [a, b, c])]) :-
    findall(X, run_time(cr_robot_1, choose(X)), Xs).
test(failing_method, [fail]) :-
    cr_robot_1 :: refuse.
test(failing_method_run_time, [fail]) :-
    run_time(cr_robot_1, refuse).
test(failing_message_stops_list, [setup(setup_arm(tm_stop)), cleanup(tm_stop :: destroy), true(P == 10)]) :-
    \+ tm_stop :: [refuse, set_val(pos_nr1, 1)],
    tm_stop :: get_val(pos_nr1, P).
test(exception_reaches_caller, [throws(exploded)]) :-
    cr_robot_1 :: explode.
test(exception_run_time, [throws(exploded)]) :-
    run_time(cr_robot_1, explode).
test(self_is_receiver, [true(Me == cr_small_1)]) :-
    cr_small_1 :: me(Me).
test(self_send_recursion, [setup(setup_arm(tm_rec)), cleanup(tm_rec :: destroy), true(P == 0)]) :-
    tm_rec :: count_down(4),
    tm_rec :: get_val(pos_nr1, P).
test(method_calls_module_predicate, [true(memberchk(moved(tm_logged), Log))]) :-
    cr_arm :: create(tm_log, none),
    tm_log :: [set_val(pos_nr2, tm_logged), move_to(pos_nr2)],
    tm_log :: destroy,
    robot_log(Log).
test(concurrency_operators_parse,
     [true(Functors == [(:&)/2, (:<<:)/2, (:<<)/2, (<<)/2])]) :-
    read_in_this_module("robot_1 :& [a, b]", T1),
    read_in_this_module("robot_1 :<<: [a, b]", T2),
    read_in_this_module("robot_1 :<< [a, b]", T3),
    read_in_this_module("robot_1 << [a, b]", T4),
    maplist([T, F/A]>>functor(T, F, A), [T1, T2, T3, T4], Functors).
%   Definition 4.4 of the book: `:<<` is the PAR_III operator, declared
%   like the other three; `:<<:` (Definition 4.3) stays one operator.
test(definition_4_4_par_iii_operator,
     [true(Ops-T1-T2-T3 == [op(600, xfy, (::)), op(600, xfy, (:&)), op(600, xfy, (:<<:)),
                            op(600, xfy, (:<<))]
                           -(:<<(a, [b]))
                           -(:<<:(a, [b]))
                           -','(:<<(a, m), :<<(b, n)))]) :-
    findall(op(P, T, O),
            ( member(O, [::, :&, :<<:, :<<]),
              current_op(P, T, test_messages:O)
            ),
            Ops),
    read_in_this_module("a :<< [b]", T1),
    read_in_this_module("a :<<: [b]", T2),
    read_in_this_module("a :<< m, b :<< n", T3).
test(send_binds_tighter_than_conjunction, [true(T = (_ :: _, _ :: _))]) :-
    read_in_this_module("a :: m, b :: n", T).
test(class_receives_create, [cleanup(tm_created :: destroy)]) :-
    cr_arm :: create(tm_created, none),
    a_kind_of(tm_created, cr_arm),
    !.

:- end_tests(seq).

:- begin_tests(inheritance).

test(override, [true(Kinds == [robot, arm, small_arm])]) :-
    cr_robot :: create(R, none),
    maplist([I, K]>>(I :: kind(K)), [R, cr_robot_1, cr_small_1], Kinds),
    R :: destroy.
test(inherited_method, [true(X == a)]) :-
    cr_small_1 :: choose(X),
    !.
test(super_chain, [true(Text == 'small arm: robot at 10')]) :-
    cr_small_1 :: describe(Text).
test(super_is_the_father_of_the_defining_class, [true(Mine-Fathers == small_arm-robot)]) :-
    cr_small_1 :: both_kinds(Mine, Fathers).
test(super_of_inherited_method, [true(Mine-Fathers == arm-robot)]) :-
    cr_robot_1 :: both_kinds(Mine, Fathers).
test(super_list, [true(A-B == 'robot at 10'-robot)]) :-
    cr_robot_1 :: parent_twice(A, B).
test(object_methods_everywhere, [true(C == cr_small_arm)]) :-
    cr_small_1 :: class(C).

:- end_tests(inheritance).

:- begin_tests(send_errors).

test(unknown_receiver, [error(existence_error(object, tm_nobody), object(tm_nobody, unknown, kind(_)))]) :-
    tm_nobody :: kind(_).
test(unknown_receiver_run_time, [error(existence_error(object, tm_nobody), _)]) :-
    run_time(tm_nobody, kind(_)).
test(unknown_method, [error(existence_error(method, fly/1), object(cr_robot_1, instance(cr_arm), fly(_)))]) :-
    cr_robot_1 :: fly(_).
test(unknown_method_run_time, [error(existence_error(method, fly/1), _)]) :-
    run_time(cr_robot_1, fly(_)).
test(never_defined_message_run_time, [error(existence_error(method, tm_no_such_message/3), _)]) :-
    run_time(cr_robot_1, tm_no_such_message(_, _, _)).
test(method_of_subclass_only, [error(existence_error(method, move_to/1), _)]) :-
    cr_robot :: create(R, none),
    call_cleanup(R :: move_to(pos_nr1), R :: destroy).
test(unknown_method_of_class, [error(existence_error(method, kind/1), object(cr_arm, class, _))]) :-
    cr_arm :: kind(_).
test(unbound_receiver, [error(instantiation_error, _)]) :-
    run_time(_, kind(_)).
test(unbound_receiver_compiled, [error(instantiation_error, _)]) :-
    unbound(Receiver),
    Receiver :: kind(_).
test(receiver_not_a_name, [error(type_error(object_name, f(x)), _)]) :-
    run_time(f(x), kind(_)).
test(unbound_message, [error(instantiation_error, _)]) :-
    run_time(cr_robot_1, _).
test(unbound_message_in_list, [error(instantiation_error, _)]) :-
    run_time(cr_robot_1, [kind(_), _]).
test(not_callable, [error(type_error(callable, 42), object(cr_robot_1, instance(cr_arm), 42))]) :-
    run_time(cr_robot_1, 42).
test(not_callable_compiled, [error(type_error(callable, 42), _)]) :-
    cr_robot_1 :: 42.
test(not_callable_in_list, [error(type_error(callable, "s"), _)]) :-
    cr_robot_1 :: [kind(_), "s"].
test(partial_list, [error(type_error(list, [kind(_)|_]), _)]) :-
    run_time(cr_robot_1, [kind(_)|_]).
test(improper_list, [error(type_error(list, [kind(_)|foo]), _)]) :-
    run_time(cr_robot_1, [kind(_)|foo]).
test(unknown_super, [error(existence_error(method, fly/0), object(_, super(cr_robot), fly))]) :-
    proloop_objects:send_super(cr_robot, fly, cr_robot_1).
test(unbound_super_message, [error(instantiation_error, object(_, super(cr_robot), _))]) :-
    proloop_objects:send_super(cr_robot, _, cr_robot_1).
test(not_callable_super_message, [error(type_error(callable, 1), _)]) :-
    proloop_objects:send_super(cr_robot, 1, cr_robot_1).

:- end_tests(send_errors).

:- begin_tests(send_error_messages).

error_text(Goal, Text) :-
    catch(Goal, E, true),
    nonvar(E),
    message_text(E, Text).

has_text(Goal, Expected) :-
    error_text(Goal, Text),
    sub_string(Text, _, _, _, Expected),
    !.

test(unknown_method_names_object_class_method) :-
    has_text(cr_robot_1 :: fly(_), "cr_robot_1 (an instance of cr_arm) does not understand fly/1").
test(unknown_method_of_class_text) :-
    has_text(cr_arm :: kind(_), "class cr_arm does not understand kind/1; a class understands create/2").
test(unknown_object_text) :-
    has_text(tm_nobody :: kind(_), "Unknown object tm_nobody (message kind(_").
test(not_callable_text) :-
    has_text(run_time(cr_robot_1, 42), "Message to cr_robot_1 (an instance of cr_arm) is not callable: 42").
test(improper_list_text) :-
    has_text(run_time(cr_robot_1, [a|b]), "Message list to cr_robot_1 (an instance of cr_arm) is not a proper list: [a|b]").
test(unbound_receiver_text) :-
    has_text(run_time(_, kind(_)), "Receiver of kind(_").
test(unbound_message_text) :-
    has_text(run_time(cr_robot_1, _), "Message to cr_robot_1 (an instance of cr_arm) is unbound").
test(receiver_not_a_name_text) :-
    has_text(run_time(7, kind(_)), "is not an object name: 7").
test(super_text) :-
    has_text(proloop_objects:send_super(cr_robot, fly, cr_robot_1),
             "super of cr_robot_1 (class cr_robot) does not understand fly/0").

%   Errors that are not PROLoop's (an unbound context, another library's
%   context, an unbound formal) keep the messages they have without
%   library(proloop).
test(foreign_errors_keep_their_messages) :-
    forall(member(Goal, [ must_be(positive_integer, _),
                          must_be(list, foo),
                          must_be(callable, 3),
                          name_server(42),
                          atom_length(_, _),
                          throw(error(type_error(list, foo), context(foo/1, _))),
                          throw(error(existence_error(object, x), object(x, y, z))),
                          throw(error(_, object(a, unknown, m))),
                          throw(error(_, _))
                        ]),
           ( error_text(Goal, Text),
             assertion(\+ sub_string(Text, _, _, _, "Receiver")),
             assertion(\+ sub_string(Text, _, _, _, "Message")),
             assertion(\+ sub_string(Text, _, _, _, "an instance of")),
             assertion(\+ sub_string(Text, _, _, _, "Unknown object")) )).

:- end_tests(send_error_messages).

:- begin_tests(compiled_sends).

probe_known(K) :-
    cr_robot_1 :: kind(K).
probe_receiver(R, K) :-
    R :: kind(K).
probe_list(K, D) :-
    cr_robot_1 :: [kind(K), describe(D)].
probe_unknown(M) :-
    cr_robot_1 :: M.

body(Head, Body) :-
    clause(Head, Body).

test(known_message_compiles_to_dispatch, [true(Call = proloop_dispatch:_)]) :-
    body(probe_known(_), (Call *-> var(_) ; _)).
test(unknown_receiver_checked_at_run_time) :-
    body(probe_receiver(_, _), (atom(_) -> _ ; _)).
test(list_compiles_to_conjunction) :-
    body(probe_list(_, _), ((_ *-> _ ; _), (_ *-> _ ; _))).
test(unknown_message_runs_at_run_time, [true(Body = (cr_robot_1 :: _))]) :-
    body(probe_unknown(_), Body).
test(compiled_and_run_time_agree, [true(K1 == K2)]) :-
    probe_known(K1),
    probe_unknown(kind(K2)).

:- end_tests(compiled_sends).

:- begin_tests(send_threads).

sender(Instance, Count) :-
    forall(between(1, Count, _),
           ( Instance :: describe(_),
             Instance :: kind(arm)
           )).

test(concurrent_senders) :-
    findall(Id, ( between(1, 4, _), thread_create(sender(cr_robot_1, 500), Id, []) ), Ids),
    maplist([Id]>>thread_join(Id, true), Ids).

:- end_tests(send_threads).

%   A dispatch clause runs the method's only clause in place, or calls
%   the method: either way a send behaves as a call of the method.
:- begin_tests(method_clauses).

test(repeated_head_variable_fails_on_other_arguments, [fail]) :-
    mc_probe :: match(a, b).
test(repeated_head_variable_binds, [true(X == a)]) :-
    mc_probe :: match(a, X).
test(repeated_head_variable_run_time, [true(X == a)]) :-
    run_time(mc_probe, match(a, X)).
test(fact_method_deterministic) :-
    deterministic(mc_probe :: match(a, a)).
test(cut_commits_the_method, [true(Xs == [1])]) :-
    findall(X, mc_probe :: first(X), Xs).
test(nondeterministic_method, [true(Xs == [a, b, c])]) :-
    findall(X, mc_probe :: each(X), Xs).
test(nondeterministic_method_run_time, [true(Xs == [a, b, c])]) :-
    findall(X, run_time(mc_probe, each(X)), Xs).
test(self_is_each_receiver, [cleanup(tm_second :: destroy), true(W1-W2 == mc_probe-tm_second)]) :-
    mc_probe :: who(W1),
    mc_thing :: create(tm_second, none),
    tm_second :: who(W2).
test(variables_of_each_receiver, [cleanup(tm_labelled :: destroy), true(L1-L2 == thing-other)]) :-
    mc_thing :: create(tm_labelled, none),
    tm_labelled :: set_val(label, other),
    mc_probe :: labelled(L1),
    tm_labelled :: labelled(L2).
test(large_method, [true(L == [t, w, e, l, v, e])]) :-
    mc_probe :: spelled(twelve, L).
test(clause_added_after_a_send) :-
    sent_while_loading(grows(1), true),
    sent_while_loading(grows(2), true),
    mc_probe :: grows(1),
    mc_probe :: grows(2).
test(destroyed_receiver_unknown_after_a_send, [error(existence_error(object, tm_short), _)]) :-
    mc_thing :: create(tm_short, none),
    tm_short :: match(a, _),
    tm_short :: destroy,
    tm_short :: match(a, _).

:- end_tests(method_clauses).
