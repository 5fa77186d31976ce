/*  Tests of library(proloop/objects): classes, methods, instances,
    instance variables and load-time errors.
*/
:- module(test_objects, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(proloop)).
:- use_module(programs/cell_robots).
:- use_module(programs/cell_conveyors).
:- use_module(programs/not_proloop, []).
:- use_module(lib/eventually).

:- prolog_load_context(directory, Dir),
   asserta(test_directory(Dir)).

deterministic(Goal) :-
    call_cleanup(Goal, Det = true),
    Det == true.

program_file(Name, File) :-
    test_directory(Dir),
    atomic_list_concat([Dir, '/programs/', Name, '.pl'], File).

message_text(Term, Text) :-
    phrase('$messages':translate_message(Term), Lines),
    with_output_to(string(Text), print_message_lines(current_output, '', Lines)).

%   load_errors(+Program, -Errors) loads test/programs/Program.pl (and
%   load_errors_file/2 the file File) and collects the errors it prints
%   as error(Formal, Context)-Line, in the order they are printed,
%   keeping them off the terminal.

:- dynamic
    capturing/0,
    captured/3.

:- multifile user:message_hook/3.

user:message_hook(Term, error, _) :-
    capturing,
    source_location(File, Line),
    assertz(captured(Term, File, Line)).

load_errors(Program, Errors) :-
    program_file(Program, File),
    load_errors_file(File, Errors).

load_errors_file(File, Errors) :-
    load_error_places(File, Places),
    findall(Term-Line, member(Term-at(File, Line), Places), Errors).

%   load_error_places(+File, -Errors) loads File and collects the errors
%   it prints as error(Formal, Context)-at(In, Line), wherever they are
%   reported.
load_error_places(File, Errors) :-
    retractall(captured(_, _, _)),
    setup_call_cleanup(assertz(capturing),
                       load_files(File, [if(true)]),
                       retractall(capturing)),
    findall(Term-at(In, Line), retract(captured(Term, In, Line)), Errors).

:- begin_tests(classes).

test(inherited_and_overridden_defaults,
     [true(Vars == [gripstat-"0", pos_nr1-10, pos_nr2-2, speed-unbound])]) :-
    findall(V-X, ( inst(cr_robot_1, V, X0), ( var(X0) -> X = unbound ; X = X0 ) ), Vars0),
    msort(Vars0, Vars).
test(three_levels_deep,
     [true(Vars == [gripstat-"0", pos_nr1-10, pos_nr2-20, speed-unbound, tool-gripper])]) :-
    findall(V-X, ( inst(cr_small_1, V, X0), ( var(X0) -> X = unbound ; X = X0 ) ), Vars0),
    msort(Vars0, Vars).
test(unbound_default_is_fresh_per_instance, [true(A \== B)]) :-
    cr_robot_1 :: get_val(speed, A),
    cr_small_1 :: get_val(speed, B).
test(a_kind_of_direct_class, [true(Class == cr_small_arm)]) :-
    a_kind_of(cr_small_1, Class).
test(a_kind_of_deterministic) :-
    deterministic(a_kind_of(cr_robot_1, _)).
test(a_kind_of_not_ancestor, [fail]) :-
    a_kind_of(cr_small_1, cr_arm).
test(a_kind_of_enumerates, [true(memberchk(cr_robot_1, Instances))]) :-
    findall(I, a_kind_of(I, cr_arm), Instances).
test(instance_of_nearest_first,
     [true(Classes == [cr_small_arm, cr_arm, cr_robot, object])]) :-
    findall(C, instance_of(cr_small_1, C), Classes).
test(instance_of_ancestor) :-
    instance_of(cr_small_1, cr_robot),
    !.
test(instance_of_class_is_no_instance, [fail]) :-
    instance_of(cr_arm, _).
test(class_message, [true(Class == cr_small_arm)]) :-
    cr_small_1 :: class(Class).
test(port_recorded, [true(Ports == [2, none])]) :-
    instance_port(cr_robot_1, P1),
    instance_port(cr_small_1, P2),
    Ports = [P1, P2].
test(classes_are_names, [true(subtract([cr_robot, cr_arm, cr_small_arm, object], Names, []))]) :-
    name_space(Names).

:- end_tests(classes).

created(Name) :-
    name_space(Names),
    memberchk(Name, Names).

:- begin_tests(creation).

test(static_instance_exists) :-
    a_kind_of(cr_robot_1, cr_arm),
    !.
test(dynamic_creation, [cleanup(to_dynamic :: destroy), true(P == 10)]) :-
    cr_arm :: create(to_dynamic, 1),
    to_dynamic :: get_val(pos_nr1, P).
test(run_time_creation, [cleanup(to_run_time :: destroy)]) :-
    Message = create(to_run_time, none),
    cr_robot :: Message,
    a_kind_of(to_run_time, cr_robot).
test(variable_named_creation,
     [ cleanup(Name :: destroy),
       true(Name-Class == Name-cr_arm)
     ]) :-
    cr_arm :: create(Name, none),
    atom(Name),
    a_kind_of(Name, Class).
test(variable_names_differ, [cleanup(maplist([N]>>(N :: destroy), [A, B])), true(A \== B)]) :-
    cr_arm :: create(A, none),
    cr_arm :: create(B, none).
test(creation_deterministic, [cleanup(to_det :: destroy)]) :-
    deterministic(cr_arm :: create(to_det, none)).
test(destroy_deterministic, [setup(cr_arm :: create(to_det_destroy, none))]) :-
    deterministic(to_det_destroy :: destroy).
test(name_in_use, [error(permission_error(create, object, cr_robot_1))]) :-
    cr_arm :: create(cr_robot_1, none).
test(class_name_in_use, [error(permission_error(create, object, cr_robot))]) :-
    cr_arm :: create(cr_robot, none).
test(bad_name, [error(type_error(object_name, f(x)))]) :-
    cr_arm :: create(f(x), none).
test(bad_port, [error(domain_error(port, 5))]) :-
    cr_arm :: create(to_bad_port, 5).
test(port_not_integer, [error(domain_error(port, two))]) :-
    cr_arm :: create(to_bad_port, two).
test(port_unbound, [error(instantiation_error)]) :-
    cr_arm :: create(to_bad_port, _).
test(failed_creation_leaves_nothing, [true(\+ memberchk(to_bad_port, Names))]) :-
    catch(cr_arm :: create(to_bad_port, 9), error(domain_error(_, _), _), true),
    name_space(Names).
test(destroy_removes_everything,
     [true(Left == [])]) :-
    cr_arm :: create(to_gone, none),
    to_gone :: destroy,
    findall(x, ( inst(to_gone, _, _) ; a_kind_of(to_gone, _) ; instance_port(to_gone, _) ), Left0),
    name_space(Names),
    (   memberchk(to_gone, Names) -> Left = [name|Left0] ; Left = Left0 ).
test(destroyed_object_unknown, [error(existence_error(object, to_destroyed), _)]) :-
    cr_arm :: create(to_destroyed, none),
    to_destroyed :: destroy,
    to_destroyed :: kind(_).
test(reuse_name_with_other_class, [cleanup(to_reused :: destroy), true(K == small_arm)]) :-
    cr_arm :: create(to_reused, none),
    to_reused :: set_val(pos_nr1, 99),
    to_reused :: destroy,
    cr_small_arm :: create(to_reused, none),
    to_reused :: kind(K),
    to_reused :: get_val(pos_nr1, 10).
test(create_in_unknown_class, [error(existence_error(class, to_no_class))]) :-
    proloop_objects:create_instance(to_no_class, _, none).
test(classes_understand_create_only, [error(existence_error(method, destroy/0), _)]) :-
    cr_arm :: destroy.

%   Section 4.1.3 of the book: the creation methods belong to the root
%   class object and are inherited by every class, so an instance creates
%   an instance of its own class, by any operator (Examples 4.3 and 4.4:
%   create(robot_1, 2) statically, `arm <Mode> [create(robot_1, 1)]`
%   dynamically).

test(example_4_4_instance_creates_by_seq,
     [cleanup(to_by_instance :: destroy), true(Class-P == cr_arm-10)]) :-
    cr_robot_1 :: create(to_by_instance, 1),
    a_kind_of(to_by_instance, Class),
    to_by_instance :: get_val(pos_nr1, P).
test(example_4_4_instance_creates_by_par_i,
     [cleanup(Name :: destroy), true(Class == cr_small_arm)]) :-
    cr_small_1 :& [create(Name, none)],
    a_kind_of(Name, Class).
test(example_4_4_instance_creates_by_par_ii,
     [cleanup(to_by_par_ii :: destroy), true(Class-Port == cr_arm-1)]) :-
    cr_robot_1 :<<: [create(to_by_par_ii, 1)],
    sync,
    a_kind_of(to_by_par_ii, Class),
    instance_port(to_by_par_ii, Port).
test(example_4_4_instance_creates_by_par_iii,
     [cleanup(to_by_par_iii :: destroy), true(Class == cr_arm)]) :-
    cr_robot_1 :<< [create(to_by_par_iii, none)],
    eventually(created(to_by_par_iii), 10),
    a_kind_of(to_by_par_iii, Class).
test(example_4_4_created_instance_creates_too,
     [cleanup(Name :: destroy), true(Class == cr_arm)]) :-
    cr_robot_1 :: create(Name, none),
    Name :: create(Other, none),
    call_cleanup(a_kind_of(Other, Class), Other :: destroy).
test(instance_create_name_in_use, [error(permission_error(create, object, cr_small_1))]) :-
    cr_robot_1 :: create(cr_small_1, none).
test(instance_create_bad_port, [error(domain_error(port, 5))]) :-
    cr_robot_1 :: create(to_bad_instance_port, 5).

:- end_tests(creation).

:- begin_tests(instance_variables).

test(get_val, [true(P == 10)]) :-
    cr_robot_1 :: get_val(pos_nr1, P).
test(get_val_deterministic) :-
    deterministic(cr_robot_1 :: get_val(pos_nr1, _)).
test(set_val, [cleanup(cr_robot_1 :: set_val(pos_nr2, 2)), true(P == 20)]) :-
    cr_robot_1 :: set_val(pos_nr2, 20),
    cr_robot_1 :: get_val(pos_nr2, P).
test(set_val_deterministic, [cleanup(cr_robot_1 :: set_val(pos_nr2, 2))]) :-
    deterministic(cr_robot_1 :: set_val(pos_nr2, 7)).
test(get_val_mismatch_fails, [fail]) :-
    cr_robot_1 :: get_val(pos_nr1, 11).
test(set_val_copies, [cleanup(cr_robot_1 :: set_val(speed, _)), true(X-Y == unbound-same)]) :-
    cr_robot_1 :: set_val(speed, f(V)),
    V = 1,
    cr_robot_1 :: get_val(speed, f(W)),
    ( var(W) -> X = unbound ; X = bound ),
    ( cr_robot_1 :: get_val(speed, f(_)) -> Y = same ; Y = other ).
test(instances_are_independent, [cleanup(cr_small_1 :: set_val(pos_nr1, 10)), true(P == 10)]) :-
    cr_small_1 :: set_val(pos_nr1, 5),
    cr_robot_1 :: get_val(pos_nr1, P).
test(set_in_method, [cleanup(cr_robot_1 :: set_val(pos_nr1, 10)), true(P == 2)]) :-
    cr_robot_1 :: move_to(pos_nr2),
    cr_robot_1 :: get_val(pos_nr1, P).
test(unknown_get, [error(existence_error(instance_variable, tool), object(cr_robot_1, instance(cr_arm), _))]) :-
    cr_robot_1 :: get_val(tool, _).
test(unknown_set, [error(existence_error(instance_variable, tool), _)]) :-
    cr_robot_1 :: set_val(tool, x).
test(unbound_variable_name, [error(instantiation_error, _)]) :-
    cr_robot_1 :: get_val(_, _).
test(variable_name_not_atom, [error(type_error(atom, 3), _)]) :-
    cr_robot_1 :: set_val(3, x).
test(unknown_variable_in_method, [error(existence_error(instance_variable, no_var), _)]) :-
    cr_robot_1 :: move_to(no_var).
test(unknown_variable_message,
     [true(sub_string(Text, _, _, _, "cr_robot_1 (an instance of cr_arm) has no instance variable tool"))]) :-
    catch(cr_robot_1 :: get_val(tool, _), E, true),
    message_text(E, Text).
test(failed_set_val_keeps_old_value,
     [ setup(cr_arm :: create(to_cyclic, none)),
       cleanup(to_cyclic :: destroy),
       true(P-Q == 10-10)
     ]) :-
    X = f(X),
    catch(to_cyclic :: set_val(pos_nr1, X), error(_, _), true),
    to_cyclic :: get_val(pos_nr1, P),
    catch(to_cyclic :: set_val(pos_nr1, X), error(_, _), true),
    to_cyclic :: get_val(pos_nr1, Q).

test(cyclic_value_refused,
     [ setup(cr_arm :: create(to_cyclic_error, none)),
       cleanup(to_cyclic_error :: destroy),
       error(representation_error(cyclic_term), object(to_cyclic_error, instance(cr_arm), set_val(pos_nr1, _)))
     ]) :-
    X = f(X),
    to_cyclic_error :: set_val(pos_nr1, X).
test(values_of_every_kind,
     [ setup(cr_arm :: create(to_kinds, none)),
       cleanup(to_kinds :: destroy),
       true(Same-Unbound == true-true)
     ]) :-
    numlist(1, 5000, Long),
    Big is 2^100,
    Values = [atom, -7, Big, 2.5, "text", [], g(A, A, _), Long, 'a b'(1)],
    maplist([V, R]>>( to_kinds :: set_val(speed, V), to_kinds :: get_val(speed, R) ), Values, Read),
    ( Read =@= Values -> Same = true ; Same = false ),
    A = bound_after_the_write,
    memberchk(g(B, _, _), Read),
    ( var(B) -> Unbound = true ; Unbound = false ).
test(failed_teardown_frees_the_name,
     [ setup(assertz((proloop_objects:receiver_released(to_failing) :- throw(teardown_failed)))),
       cleanup(retractall(proloop_objects:receiver_released(to_failing))),
       true(P-Port == 10-none)
     ]) :-
    cr_arm :: create(to_failing, 2),
    catch(to_failing :: destroy, teardown_failed, true),
    retractall(proloop_objects:receiver_released(to_failing)),
    cr_arm :: create(to_failing, none),
    to_failing :: get_val(pos_nr1, P),
    instance_port(to_failing, Port),
    to_failing :: destroy.
test(destroyed_instance_keeps_no_value,
     [ cleanup(catch(to_again :: destroy, _, true)),
       true(P == 10)
     ]) :-
    cr_arm :: create(to_again, none),
    to_again :: set_val(pos_nr1, 99),
    to_again :: destroy,
    cr_arm :: create(to_again, none),
    to_again :: get_val(pos_nr1, P).
test(inst_in_declaration_order, [true(Vars == [pos_nr1, gripstat, speed, pos_nr2])]) :-
    findall(V, inst(cr_robot_1, V, _), Vars).
test(inst_enumerates_instances, [true(P == 10)]) :-
    once(( inst(I, pos_nr1, P), I == cr_robot_1 )).

:- end_tests(instance_variables).

:- begin_tests(instance_variable_store).

:- use_module(library(proloop/native), [ ivar_store_native/2, ivar_get_native/3, ivar_set_native/3,
                                          ivar_values_native/2, ivar_close_native/1
                                        ]).

test(store_round_trip, [cleanup(ivar_close_native(ts_plain)), true(V-Pairs == 2-[a = 2, b = x])]) :-
    ivar_store_native(ts_plain, [a = 1, b = x]),
    ivar_set_native(ts_plain, a, 2),
    ivar_get_native(ts_plain, a, V),
    ivar_values_native(ts_plain, Pairs).
test(unknown_name_fails, [cleanup(ivar_close_native(ts_plain)), fail]) :-
    ivar_store_native(ts_plain, [a = 1]),
    ivar_get_native(ts_plain, b, _).
test(unknown_name_not_written, [cleanup(ivar_close_native(ts_plain)), fail]) :-
    ivar_store_native(ts_plain, [a = 1]),
    ivar_set_native(ts_plain, b, 2).
test(closed_store_is_gone) :-
    ivar_store_native(ts_plain, [a = 1]),
    ivar_close_native(ts_plain),
    \+ ivar_get_native(ts_plain, a, _),
    \+ ivar_set_native(ts_plain, a, 2),
    \+ ivar_values_native(ts_plain, _),
    ivar_close_native(ts_plain).
test(new_store_of_the_same_name_starts_afresh, [cleanup(ivar_close_native(ts_plain)), true(V == new)]) :-
    ivar_store_native(ts_plain, [a = old]),
    ivar_set_native(ts_plain, a, written),
    ivar_close_native(ts_plain),
    ivar_store_native(ts_plain, [a = new]),
    ivar_get_native(ts_plain, a, V).
test(second_store_refused,
     [ cleanup(ivar_close_native(ts_plain)),
       error(permission_error(create, object, ts_plain), _)
     ]) :-
    ivar_store_native(ts_plain, [a = 1]),
    ivar_store_native(ts_plain, [a = 2]).
test(refused_store_leaves_the_first, [cleanup(ivar_close_native(ts_plain)), true(V == 1)]) :-
    ivar_store_native(ts_plain, [a = 1]),
    catch(ivar_store_native(ts_plain, [a = 2]), error(permission_error(_, _, _), _), true),
    ivar_get_native(ts_plain, a, V).
test(stores_of_many_instances, [true(Bad == [])]) :-
    numlist(1, 3000, Ns),
    maplist([N]>>( atom_concat(ts_many_, N, I), ivar_store_native(I, [n = N]) ), Ns),
    findall(N, ( member(N, Ns), atom_concat(ts_many_, N, I), \+ ivar_get_native(I, n, N) ), Bad),
    forall(member(N, Ns), ( atom_concat(ts_many_, N, I), ivar_close_native(I) )).
test(no_store_for_a_non_atom, [fail]) :-
    ivar_get_native(f(x), a, _).
test(bad_instance, [error(type_error(object_name, f(x)), _)]) :-
    ivar_store_native(f(x), []).
test(unbound_instance, [error(instantiation_error, _)]) :-
    ivar_close_native(_).
test(bad_declaration, [error(domain_error(instance_variable_declaration, 1 = a), _)]) :-
    ivar_store_native(ts_plain, [a = 1, 1 = a]).
test(declarations_not_a_list, [error(type_error(list, [a = 1|b]), _)]) :-
    ivar_store_native(ts_plain, [a = 1|b]).
test(partial_declarations, [error(instantiation_error, _)]) :-
    ivar_store_native(ts_plain, [a = 1|_]).
test(cyclic_default, [error(representation_error(cyclic_term), _)]) :-
    X = f(X),
    ivar_store_native(ts_plain, [a = X]).
test(refused_declarations_make_no_store, [fail]) :-
    catch(ivar_store_native(ts_plain, [a = 1, 1 = a]), error(_, _), true),
    ivar_get_native(ts_plain, a, _).

:- end_tests(instance_variable_store).

:- begin_tests(modules).

test(second_module_class, [true(Items-Speed == [b, a]-3)]) :-
    cc_belt_1 :: [set_val(items, []), start(3), put(a), put(b), get_val(items, Items), get_val(speed, Speed)].
test(methods_run_in_their_module, [true(Module == cell_conveyors)]) :-
    cc_belt_1 :: where(Module).
test(inherits_across_modules, [cleanup(M :: destroy), true(K-D-W == mobile_arm-'arm: robot at 10'-cell_conveyors)]) :-
    cc_mobile_arm :: create(M, none),
    M :: [kind(K), describe(D), where(W)].
test(cross_module_ancestors, [true(Classes == [cc_mobile_arm, cr_arm, cr_robot, object])]) :-
    cc_mobile_arm :: create(M, none),
    findall(C, instance_of(M, C), Classes),
    M :: destroy.
test(module_without_proloop_untouched,
     [true(Facts == [class(plain_data, object, [a]), method(plain, [true]), (method(head_only) :- true)])]) :-
    findall(class(A, B, C), not_proloop:class(A, B, C), F1),
    findall(method(A, B), not_proloop:method(A, B), F2),
    findall((method(A) :- B), clause(not_proloop:method(A), B), F3),
    append([F1, F2, F3], Facts).
test(no_class_from_plain_module, [true(\+ memberchk(plain_data, Names))]) :-
    name_space(Names).
test(reload_redeclares, [true(Errors-S == []-1)]) :-
    load_errors(reloadable, _),
    load_errors(reloadable, Errors),
    rl_thing_1 :: size(S).

:- end_tests(modules).

:- begin_tests(load_errors).

test(method_before_class,
     [true(Errors = [error(existence_error(class_declaration, orphan/0), _)-4])]) :-
    load_errors(bad_method_first, Errors).
test(method_before_class_rest_loads) :-
    bmf_inst_check.
test(unknown_father,
     [true(Errors = [error(existence_error(class, bf_no_such_robot), class_declaration(bf_arm))-4])]) :-
    load_errors(bad_father, Errors).
test(unknown_father_not_declared, [true(\+ memberchk(bf_arm, Names))]) :-
    load_errors(bad_father, _),
    name_space(Names).
test(unknown_father_methods_skipped, [error(existence_error(object, bf_arm), _)]) :-
    load_errors(bad_father, _),
    bf_arm :: create(_, none).
test(unknown_father_rest_loads) :-
    load_errors(bad_father, _),
    bf_ok :: create(I, none),
    I :: destroy.
test(cycle,
     [true(Errors = [error(permission_error(inherit_from, class, bc_loop), class_cycle(bc_loop))-4])]) :-
    load_errors(bad_cycle, Errors).
test(duplicate_class,
     [true(Errors = [error(permission_error(create, class, bd_twice), class_declaration(bd_twice, _:4))-7])]) :-
    load_errors(bad_duplicate, Errors).
test(duplicate_class_keeps_first, [error(existence_error(method, second/0), _)]) :-
    load_errors(bad_duplicate, _),
    bd_twice :: create(I, none),
    call_cleanup(I :: second, I :: destroy).
test(malformed_variables,
     [true(Formals = [ type_error(list, pos_nr1)-4,
                       domain_error(variable_declaration, 42)-5,
                       permission_error(declare, instance_variable, a)-6,
                       domain_error(variable_declaration, "string" = 1)-7,
                       type_error(atom, "bv_string")-8,
                       instantiation_error-9
                     ])]) :-
    load_errors(bad_variables, Errors),
    findall(F-L, member(error(F, _)-L, Errors), Formals).
test(malformed_method,
     [true(Formals = [type_error(list, true)-5, type_error(callable, 42)-6, instantiation_error-7])]) :-
    load_errors(bad_method, Errors),
    findall(F-L, member(error(F, _)-L, Errors), Formals).
test(messages_name_the_problem, [true(Texts == [true, true, true, true])]) :-
    maplist([P, S, T]>>( load_errors(P, [E-_|_]),
                         message_text(E, Text),
                         ( sub_string(Text, _, _, _, S) -> T = true ; T = Text )
                       ),
            [bad_method_first, bad_father, bad_cycle, bad_duplicate],
            [ "method orphan: no class/3 declaration above it",
              "class bf_arm: father class bf_no_such_robot does not exist",
              "class bc_loop cannot inherit from bc_loop",
              "class bd_twice is declared already, at "
            ],
            Texts).

%   Section 4.1.2 of the book writes the syntax of a method definition as
%   method([<Name>(<[Arguments]>), <[Subgoals]>]); read literally, as one
%   list, it is a head no message can reach.

test(method_head_not_a_message,
     [true(Errors =@= [ error(domain_error(method_head, [reset, [write_robot("RS")]]),
                              method_declaration([reset, [write_robot("RS")]]))-at(File, 5),
                        error(domain_error(method_head, [reset]),
                              method_declaration([reset]))-at(File, 6),
                        error(domain_error(method_head, []),
                              method_declaration([]))-at(File, 7),
                        error(domain_error(method_head, [reset|T]),
                              method_declaration([reset|T]))-at(File, 8),
                        error(type_error(callable, 4.2),
                              method_declaration(4.2))-at(File, 9),
                        error(instantiation_error, method_declaration(_))-at(File, 10)
                      ])]) :-
    program_file(bad_method_head, File),
    load_error_places(File, Errors).
test(method_head_not_a_message_rest_loads, [true(Signatures == [reset/0])]) :-
    load_errors(bad_method_head, _),
    findall(N/A, proloop_objects:method_def(bmh_robot, N, A, _), Signatures).
test(method_head_not_a_message_text,
     [true(sub_string(Text, _, _, _, "not a list; write method(Head, Subgoals)"))]) :-
    load_errors(bad_method_head, [E-_|_]),
    message_text(E, Text).

bmf_inst_check :-
    load_errors(bad_method_first, _),
    bmf_ok :: create(I, none),
    call_cleanup(I :: fine, I :: destroy).

%   Programs written during the test, to be loaded, changed and reloaded.

write_program(File, Lines) :-
    setup_call_cleanup(open(File, write, Out),
                       forall(member(Line, Lines), format(Out, "~w~n", [Line])),
                       close(Out)).

temporary_programs(Father, Child) :-
    tmp_file(proloop_father, Base),
    atom_concat(Base, '_father.pl', Father),
    atom_concat(Base, '_child.pl', Child).

father_program(Father, Module, Clauses) :-
    append([ [':- module(~w, []).'-[Module], ':- use_module(library(proloop)).'-[]],
             Clauses ], Lines0),
    maplist([Format-Args, Line]>>format(atom(Line), Format, Args), Lines0, Lines),
    write_program(Father, Lines).

test(reloaded_father_reaches_subclass_in_other_file,
     [ cleanup(( lt_child_1 :: destroy,
                 delete_file(Father), delete_file(Child) )),
       true(Answer-Errors == new-[])
     ]) :-
    temporary_programs(Father, Child),
    father_program(Father, lt_father_module,
                   ['class(lt_father, object, []).'-[], 'method(old).'-[]]),
    father_program(Child, lt_child_module,
                   ['class(lt_child, lt_father, []).'-[],
                    ':- lt_child :: create(lt_child_1, none).'-[]]),
    load_files(Father, [if(true)]),
    load_files(Child, [if(true)]),
    father_program(Father, lt_father_module,
                   ['class(lt_father, object, []).'-[], 'method(old).'-[],
                    'method(added(new)).'-[]]),
    load_errors_file(Father, Errors),
    lt_child_1 :: added(Answer),
    lt_child_1 :: old.

test(cycle_through_reload,
     [ cleanup(( delete_file(Father), delete_file(Child) )),
       true(Errors = [error(permission_error(inherit_from, class, lc_b), class_cycle(lc_a))-_])
     ]) :-
    temporary_programs(Father, Child),
    father_program(Father, lc_a_module, ['class(lc_a, object, []).'-[]]),
    father_program(Child, lc_b_module, ['class(lc_b, lc_a, []).'-[]]),
    load_files(Father, [if(true)]),
    load_files(Child, [if(true)]),
    father_program(Father, lc_a_module, ['class(lc_a, lc_b, []).'-[]]),
    load_errors_file(Father, Errors).

:- end_tests(load_errors).

:- begin_tests(object_threads).

create_and_destroy(Prefix, Count) :-
    forall(between(1, Count, N),
           ( atom_concat(Prefix, N, Name),
             cr_arm :: create(Name, none),
             Name :: set_val(pos_nr1, N),
             Name :: get_val(pos_nr1, N),
             Name :: destroy
           )).

test(concurrent_create_destroy, [true(Left == [])]) :-
    findall(Id,
            ( member(P, [tot_a_, tot_b_, tot_c_, tot_d_]),
              thread_create(create_and_destroy(P, 200), Id, [])
            ),
            Ids),
    maplist([Id]>>thread_join(Id, true), Ids),
    findall(I, ( a_kind_of(I, cr_arm), sub_atom(I, 0, _, _, tot_) ), Left).

writer(Instance, Values) :-
    forall(member(V, Values), Instance :: set_val(pos_nr1, V)).

reader(Instance, Count, Allowed, Bad) :-
    findall(V,
            ( between(1, Count, _),
              Instance :: get_val(pos_nr1, V),
              \+ memberchk(V, Allowed)
            ),
            Bad).

test(concurrent_values_are_whole,
     [ setup(cr_arm :: create(tot_shared, none)),
       cleanup(tot_shared :: destroy),
       true(Bad == [])
     ]) :-
    numlist(1, 300, Values),
    Allowed = [10|Values],
    thread_create(writer(tot_shared, Values), W1, []),
    thread_create(writer(tot_shared, Values), W2, []),
    reader(tot_shared, 3000, Allowed, Bad),
    thread_join(W1, true),
    thread_join(W2, true).

test(concurrent_same_name_one_winner,
     [ cleanup(tot_once :: destroy),
       true(Outcomes == [lost, lost, lost, won])
     ]) :-
    message_queue_create(Queue),
    findall(Id,
            ( between(1, 4, _),
              thread_create(
                  catch(( cr_arm :: create(tot_once, none),
                          thread_send_message(Queue, won) ),
                        error(permission_error(create, object, tot_once), _),
                        thread_send_message(Queue, lost)),
                  Id, [])
            ),
            Ids),
    maplist(thread_join, Ids),
    findall(O, ( member(_, Ids), thread_get_message(Queue, O) ), Outcomes0),
    message_queue_destroy(Queue),
    msort(Outcomes0, Outcomes).

compound_writer(Instance, Count) :-
    forall(between(1, Count, V), Instance :: set_val(speed, f(V, [V, V], "v"))).

torn_values(Instance, Count, Torn) :-
    findall(T,
            ( between(1, Count, _),
              Instance :: get_val(speed, T),
              \+ ( T = f(V, [V1, V2], "v"), V == V1, V == V2 ),
              T \== 1
            ),
            Torn).

test(concurrent_compound_values_are_whole,
     [ setup(( cr_arm :: create(tot_compound, none),
               tot_compound :: set_val(speed, 1) )),
       cleanup(tot_compound :: destroy),
       true(Torn == [])
     ]) :-
    thread_create(compound_writer(tot_compound, 3000), W1, []),
    thread_create(compound_writer(tot_compound, 3000), W2, []),
    torn_values(tot_compound, 5000, Torn),
    thread_join(W1, true),
    thread_join(W2, true).

:- end_tests(object_threads).
