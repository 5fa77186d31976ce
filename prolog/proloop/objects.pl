/*  PROLoop object system: classes, methods, instances, instance variables.

    A PROLoop program is an ordinary module that loads library(proloop).
    Its class/3 and method declarations are compiled at load time into
    ordinary clauses of that module; inheritance is resolved at the same
    time into the dispatch tables of library(proloop/dispatch).
*/

:- module(proloop_objects,
          [ a_kind_of/2,                % ?Instance, ?Class
            instance_of/2,              % ?Instance, ?Class
            inst/3,                     % ?Instance, ?Var, ?Value
            instance_port/2             % ?Instance, ?Port
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(occurs), [sub_term/2]).
:- use_module(names).
:- use_module(dispatch).
:- use_module(mailbox, [close_mailbox/1]).
:- use_module(locks, [destroy_object_lock/1]).

:- op(600, xfy, ::).

/** <module> PROLoop classes, methods and instances

Inside a module that loads library(proloop):

    class(arm, robot, [pos_nr1 = 1, pos_nr2 = 2, gripstat = "0"]).

    method(reset, [set_val(pos_nr1, 1)]).
    method(move_to(N)) :- get_val(N, Pos), self :: move(Pos).

    :- arm :: create(robot_1, 2).

class(Class, Father, Vars) declares Class under Father (`object` for a
root class); Vars is a list of `Name = Default` or bare `Name`.  A class
has its father's variables with their defaults, its own defaults
override inherited ones.  method(Head, Subgoals) and method(Head) :- Body
define a method of the class declared last above it in the same file; a
method overrides the father's method of the same name and arity.  In a
method body `self` is the receiver, `super :: Message` runs the father's
method on self, get_val(Var, Value) and set_val(Var, Value) read and
write self's variables.

A method of class C named f/N becomes the predicate 'C::f'/N+1 of the
program module, the receiver being the last argument, so clause indexing
on the method's own arguments works as for any predicate.

The root class `object` gives every instance get_val/2, set_val/2,
class/1, destroy/0 and create(Name, Port), which creates an instance of
the receiver's class; every class understands create(Name, Port) too.

Instance variables are dynamic facts indexed on instance and variable.
Writes are serialised by a mutex and add the new value before they
remove the old one, so a write that fails changes nothing.  Reads take
the mutex only when they find no value, which can happen when they meet
a write halfway, so a reader always sees the old or the new value.
Creating and destroying an instance is atomic with respect to the name
server.
*/

:- dynamic
    class_def/6,            % Class, Father, OwnVars, Module, File, Line
    class_vars/2,           % Class, Vars: inherited and own, resolved
    method_def/4,           % Class, Name, Arity, Module:Implementation
    class_method/4,         % Class, Name, Arity, Module:Implementation
    ivar/3,                 % Instance, Var, Value
    port/2,                 % Instance, Port
    current_program_class/2,% File, Class | failed(Class)
    loaded_program/1.       % File

%!  a_kind_of(?Instance, ?Class) is nondet.
%
%   True when Instance is an instance of Class, its direct class.  Det
%   when Instance is given.

a_kind_of(Instance, Class) :-
    name_entry(Instance, instance(Class), _Location).

%!  instance_of(?Instance, ?Class) is nondet.
%
%   True when Class is the class of Instance or one of its ancestors,
%   nearest first; `object` is the last.

instance_of(Instance, Class) :-
    a_kind_of(Instance, Direct),
    class_or_ancestor(Direct, Class).

class_or_ancestor(Class, Class).
class_or_ancestor(Class, Ancestor) :-
    class_def(Class, Father, _, _, _, _),
    Father \== none,
    class_or_ancestor(Father, Ancestor).

%!  inst(?Instance, ?Var, ?Value) is nondet.
%
%   True when instance variable Var of Instance has Value.  A read-only
%   view: change variables with the set_val/2 message.  For a given
%   instance the variables come in the order of their declaration, the
%   inherited ones first.

inst(Instance, Var, Value) :-
    atom(Instance),
    !,
    a_kind_of(Instance, Class),
    class_vars(Class, Vars),
    member(Var = _, Vars),
    ivar(Instance, Var, Value).
inst(Instance, Var, Value) :-
    ivar(Instance, Var, Value).

%!  instance_port(?Instance, ?Port) is nondet.
%
%   True when Instance was created with Port, `none` or 1..4.

instance_port(Instance, Port) :-
    port(Instance, Port).


                 /*******************************
                 *       INSTANCE VARIABLES     *
                 *******************************/

%   get_val(+Self, +Var, ?Value) and set_val(+Self, +Var, +Value) are
%   what get_val/2 and set_val/2 in a method body compile to.

get_val(Self, Var, Value) :-
    (   atom(Var),
        ivar(Self, Var, Value0)
    ->  Value = Value0
    ;   with_mutex(proloop_ivars, locked_get_val(Self, Var, Value))
    ).

% A read without the lock can miss the clause a concurrent write puts in
% place of the old one (the clause indexes of SWI-Prolog 9.0.4 can), so a
% reader that finds no value looks again under the writers' lock.
locked_get_val(Self, Var, Value) :-
    (   atom(Var),
        ivar(Self, Var, Value0)
    ->  Value = Value0
    ;   no_instance_variable(Self, Var, get_val(Var, Value))
    ).

% The new value is stored before the old one goes, so a value that
% cannot be stored (a cyclic term) leaves the variable as it was.  A
% reader takes the first clause: the old value or the new one.
set_val(Self, Var, Value) :-
    with_mutex(proloop_ivars,
               (   atom(Var),
                   clause(ivar(Self, Var, _), true, Old)
               ->  asserta(ivar(Self, Var, Value)),
                   erase(Old)
               ;   no_instance_variable(Self, Var, set_val(Var, Value))
               )).

no_instance_variable(Self, Var, Message) :-
    (   var(Var)
    ->  receiver_error(instantiation_error, Self, Message)
    ;   atom(Var)
    ->  receiver_error(existence_error(instance_variable, Var), Self, Message)
    ;   receiver_error(type_error(atom, Var), Self, Message)
    ).


                 /*******************************
                 *     CREATION, DESTRUCTION    *
                 *******************************/

create_instance(Class, Name, Port) :-
    valid_port(Port),
    with_mutex(proloop_objects,
               ( (   class_vars(Class, Vars)
                 ->  true
                 ;   existence_error(class, Class)
                 ),
                 register_name(Name, instance(Class), local,
                               set_up_instance(Name, Class, Vars, Port))
               )).

valid_port(Port) :-
    (   var(Port)
    ->  instantiation_error(Port)
    ;   Port == none
    ->  true
    ;   integer(Port), between(1, 4, Port)
    ->  true
    ;   throw(error(domain_error(port, Port), port(Port)))
    ).

set_up_instance(Name, Class, Vars, Port) :-
    forall(member(Var = Default, Vars), assertz(ivar(Name, Var, Default))),
    assertz(port(Name, Port)),
    bind_instance(Name, Class).

bind_instance(Instance, Class) :-
    unbind_receiver(Instance),
    forall(class_method(Class, Name, Arity, Implementation),
           bind_method(Instance, Name/Arity, Implementation)).

destroy_instance(Name) :-
    with_mutex(proloop_objects,
               unregister_name(Name, tear_down_instance(Name))).

tear_down_instance(Name) :-
    release_receiver(Name),
    retractall(ivar(Name, _, _)),
    retractall(port(Name, _)).

% What every receiver, class or instance, may have acquired: nothing of
% it outlives the object, not even the mailbox of its port.
release_receiver(Name) :-
    close_mailbox(Name),
    close_mailbox(port(Name)),
    destroy_object_lock(Name),
    unbind_receiver(Name).


                 /*******************************
                 *          ROOT CLASS          *
                 *******************************/

'object::get_val'(Var, Value, Self) :-
    get_val(Self, Var, Value).
'object::set_val'(Var, Value, Self) :-
    set_val(Self, Var, Value).
'object::class'(Class, Self) :-
    a_kind_of(Self, Class).
'object::destroy'(Self) :-
    destroy_instance(Self).
'object::create'(Name, Port, Self) :-
    a_kind_of(Self, Class),
    create_instance(Class, Name, Port).

'class::create'(Name, Port, Class) :-
    create_instance(Class, Name, Port).

declare_root_class :-
    class_def(object, _, _, _, _, _),
    !.
declare_root_class :-
    source_location(File, Line),
    with_mutex(proloop_objects,
               ( register_name(object, class, local,
                               assertz(class_def(object, none, [], proloop_objects,
                                                 File, Line))),
                 forall(member(Name/Arity, [get_val/2, set_val/2, class/1, destroy/0,
                                            create/2]),
                        ( atom_concat('object::', Name, Implementation),
                          assertz(method_def(object, Name, Arity,
                                             proloop_objects:Implementation))
                        )),
                 resolve_class(object)
               )).


                 /*******************************
                 *          RESOLUTION          *
                 *******************************/

%   resolve_class(+Class) computes the variables and methods of Class
%   from its father's and its own, rebinds its instances and resolves its
%   subclasses: afterwards every receiver's dispatch clauses are those of
%   its class as declared now.

resolve_class(Class) :-
    class_def(Class, Father, OwnVars, _, _, _),
    (   Father == none
    ->  InheritedVars = [],
        Inherited = []
    ;   class_vars(Father, InheritedVars),
        findall(m(Name, Arity, Impl), class_method(Father, Name, Arity, Impl), Inherited)
    ),
    foldl(override_variable, OwnVars, InheritedVars, Vars),
    findall(m(Name, Arity, Impl), method_def(Class, Name, Arity, Impl), Own),
    foldl(override_method, Own, Inherited, Methods),
    retractall(class_vars(Class, _)),
    assertz(class_vars(Class, Vars)),
    retractall(class_method(Class, _, _, _)),
    forall(member(m(Name, Arity, Impl), Methods),
           assertz(class_method(Class, Name, Arity, Impl))),
    unbind_receiver(Class),
    bind_method(Class, create/2, proloop_objects:'class::create'),
    forall(a_kind_of(Instance, Class), bind_instance(Instance, Class)),
    forall(class_def(Child, Class, _, _, _, _), resolve_class(Child)).

override_variable(Name = Default, Vars0, Vars) :-
    (   selectchk(Name = _, Vars0, Name = Default, Vars1)
    ->  Vars = Vars1
    ;   append(Vars0, [Name = Default], Vars)
    ).

override_method(m(Name, Arity, Impl), Methods0, Methods) :-
    (   selectchk(m(Name, Arity, _), Methods0, m(Name, Arity, Impl), Methods1)
    ->  Methods = Methods1
    ;   append(Methods0, [m(Name, Arity, Impl)], Methods)
    ).

%   send_super(+Father, +Messages, +Self) is what `super :: Messages` in
%   a method of a class with father Father compiles to.

send_super(Father, Messages, Self) :-
    (   is_list(Messages)
    ->  maplist(super_message(Father, Self), Messages)
    ;   super_message(Father, Self, Messages)
    ).

super_message(Father, Self, Message) :-
    (   callable(Message)
    ->  true
    ;   var(Message)
    ->  throw(error(instantiation_error, object(Self, super(Father), Message)))
    ;   throw(error(type_error(callable, Message), object(Self, super(Father), Message)))
    ),
    functor(Message, Name, Arity),
    (   class_method(Father, Name, Arity, Module:Implementation)
    ->  Message =.. [_|Arguments],
        append(Arguments, [Self], ImplementationArguments),
        Goal =.. [Implementation|ImplementationArguments],
        call(Module:Goal)
    ;   throw(error(existence_error(method, Name/Arity),
                    object(Self, super(Father), Message)))
    ).


                 /*******************************
                 *        LOAD-TIME PROGRAM     *
                 *******************************/

%   program_module(+Module) is true when Module loaded library(proloop):
%   only there are class/3 and method declarations PROLoop's to compile.

program_module(Module) :-
    Module \== proloop_objects,
    predicate_property(Module:a_kind_of(_, _), imported_from(proloop_objects)).

program_term(class(_, _, _)).
program_term(method(_)).
program_term(method(_, _)).
program_term((method(_) :- _)).
program_term(end_of_file).

:- multifile user:term_expansion/2.
:- dynamic user:term_expansion/2.

user:term_expansion(Term, Clauses) :-
    program_term(Term),
    prolog_load_context(module, Module),
    program_module(Module),
    prolog_load_context(source, File),
    source_location(_, Line),
    expand_program_term(Term, Module, File, Line, Clauses).

expand_program_term(end_of_file, _, File, _, _) :-
    !,
    retractall(current_program_class(File, _)),
    (   class_def(_, _, _, _, File, _)
    ->  retractall(loaded_program(File)),
        assertz(loaded_program(File))
    ;   true
    ),
    fail.
expand_program_term(class(Class, Father, Vars), Module, File, Line, []) :-
    !,
    reloading(File),
    retractall(current_program_class(File, _)),
    assertz(current_program_class(File, failed(Class))),
    declare_class(Class, Father, Vars, Module, File, Line),
    retractall(current_program_class(File, _)),
    assertz(current_program_class(File, Class)).
expand_program_term(method(Head, Subgoals), Module, File, _, Clauses) :-
    !,
    (   is_list(Subgoals)
    ->  true
    ;   throw(error(type_error(list, Subgoals), method_declaration(Head)))
    ),
    list_to_conjunction(Subgoals, Body),
    define_method(Head, Body, Module, File, Clauses).
expand_program_term(method(Head), Module, File, _, Clauses) :-
    !,
    define_method(Head, true, Module, File, Clauses).
expand_program_term((method(Head) :- Body), Module, File, _, Clauses) :-
    define_method(Head, Body, Module, File, Clauses).

list_to_conjunction([], true).
list_to_conjunction([Goal], Goal) :-
    !.
list_to_conjunction([Goal|Goals], (Goal, Conjunction)) :-
    list_to_conjunction(Goals, Conjunction).

% The first class/3 of a file that was loaded before starts a reload:
% the classes that file declared are withdrawn with their instances, to
% be declared again, and its static instances created again.
reloading(File) :-
    (   retract(loaded_program(File))
    ->  with_mutex(proloop_objects,
                   forall(class_def(Class, _, _, _, File, _), withdraw_class(Class)))
    ;   true
    ).

withdraw_class(Class) :-
    retractall(class_def(Class, _, _, _, _, _)),
    retractall(class_vars(Class, _)),
    retractall(method_def(Class, _, _, _)),
    retractall(class_method(Class, _, _, _)),
    unregister_name(Class, release_receiver(Class)),
    forall(a_kind_of(Instance, Class), destroy_instance(Instance)).

declare_class(Class, Father, Vars, Module, File, Line) :-
    Declaration = class_declaration(Class),
    checked(must_be(atom, Class), Declaration),
    checked(must_be(atom, Father), Declaration),
    own_variables(Vars, OwnVars, Declaration),
    with_mutex(proloop_objects,
               ( not_declared(Class),
                 known_father(Class, Father),
                 checked(register_name(Class, class, local,
                                       assertz(class_def(Class, Father, OwnVars,
                                                         Module, File, Line))),
                         Declaration),
                 resolve_class(Class)
               )).

checked(Goal, Declaration) :-
    catch(Goal, error(Formal, _), throw(error(Formal, Declaration))).

not_declared(Class) :-
    (   class_def(Class, _, _, _, File, Line)
    ->  throw(error(permission_error(create, class, Class),
                    class_declaration(Class, File:Line)))
    ;   true
    ).

known_father(Class, Father) :-
    (   class_def(Father, _, _, _, _, _)
    ->  (   class_or_ancestor(Father, Class)
        ->  throw(error(permission_error(inherit_from, class, Father),
                        class_cycle(Class)))
        ;   true
        )
    ;   Father == Class
    ->  throw(error(permission_error(inherit_from, class, Father), class_cycle(Class)))
    ;   throw(error(existence_error(class, Father), class_declaration(Class)))
    ).

own_variables(Vars, OwnVars, Declaration) :-
    (   is_list(Vars)
    ->  true
    ;   throw(error(type_error(list, Vars), Declaration))
    ),
    maplist(variable_declaration(Declaration), Vars, OwnVars),
    unique_variables(OwnVars, [], Declaration).

variable_declaration(Declaration, Spec, Name = Default) :-
    (   var(Spec)
    ->  throw(error(instantiation_error, Declaration))
    ;   Spec = (Name = Default),
        atom(Name)
    ->  true
    ;   atom(Spec)
    ->  Name = Spec
    ;   throw(error(domain_error(variable_declaration, Spec), Declaration))
    ).

unique_variables([], _, _).
unique_variables([Name = _|Vars], Seen, Declaration) :-
    (   memberchk(Name, Seen)
    ->  throw(error(permission_error(declare, instance_variable, Name), Declaration))
    ;   unique_variables(Vars, [Name|Seen], Declaration)
    ).

define_method(Head, Body, Module, File, Clauses) :-
    method_head(Head, Name, Arity),
    (   current_program_class(File, Class)
    ->  true
    ;   throw(error(existence_error(class_declaration, Name/Arity),
                    method_declaration(Head)))
    ),
    (   Class = failed(_)
    ->  Clauses = []                    % the class was reported already
    ;   class_def(Class, Father, _, _, _, _),
        atomic_list_concat([Class, '::', Name], Implementation),
        Head =.. [Name|Arguments],
        append(Arguments, [Self], ImplementationArguments),
        ImplementationHead =.. [Implementation|ImplementationArguments],
        replace_self(Body, Self, Body1),
        method_body(Body1, Self, Father, Module, MethodBody0),
        activation_body(Body1, MethodBody0, Module, MethodBody),
        ImplementationArity is Arity + 1,
        Clauses = [ (:- discontiguous(Implementation/ImplementationArity)),
                    (ImplementationHead :- MethodBody)
                  ],
        (   method_def(Class, Name, Arity, _)
        ->  true
        ;   with_mutex(proloop_objects,
                       ( assertz(method_def(Class, Name, Arity, Module:Implementation)),
                         resolve_class(Class)
                       ))
        )
    ).

% A head names the message the method answers: an atom or a compound.
% A list is callable too, but no send can mean the message '[|]'/2 or
% [], so it is the mistake of writing head and subgoals as one list.
method_head(Head, Name, Arity) :-
    (   var(Head)
    ->  throw(error(instantiation_error, method_declaration(Head)))
    ;   ( Head == [] ; Head = [_|_] )
    ->  throw(error(domain_error(method_head, Head), method_declaration(Head)))
    ;   callable(Head)
    ->  functor(Head, Name, Arity)
    ;   throw(error(type_error(callable, Head), method_declaration(Head)))
    ).

% A body that posts PAR_II lists, to objects or to the port, syncs them
% before the method returns, so that their results are never lost; other
% bodies pay nothing for it.  The posts are looked for in the body as
% written, where they are still `Receiver :<<: Messages`.
activation_body(Written, Body, Module, Activation) :-
    (   sub_term(Post, Written),
        compound(Post),
        compound_name_arity(Post, ':<<:', 2)
    ->  Activation = proloop_mailbox:sync_activation(Module:Body)
    ;   Activation = Body
    ).

replace_self(Term, Self, Replaced) :-
    (   Term == self
    ->  Replaced = Self
    ;   compound(Term)
    ->  Term =.. [Functor|Arguments],
        maplist(replace_self_(Self), Arguments, Replaced1),
        Replaced =.. [Functor|Replaced1]
    ;   Replaced = Term
    ).

replace_self_(Self, Term, Replaced) :-
    replace_self(Term, Self, Replaced).

% Rewrites the goals of a method body: get_val/2, set_val/2,
% super :: Messages and port Op Messages need self and the class, which
% only the method knows.
% Arguments of meta-predicates are goals too.
method_body(Goal, _, _, _, Goal) :-
    var(Goal),
    !.
method_body(Control, Self, Father, Module, Expanded) :-
    control(Control, Expanded, Pairs),
    !,
    maplist(method_body_pair(Self, Father, Module), Pairs).
method_body(get_val(Var, Value), Self, _, _, proloop_objects:get_val(Self, Var, Value)) :-
    !.
method_body(set_val(Var, Value), Self, _, _, proloop_objects:set_val(Self, Var, Value)) :-
    !.
method_body(exclusive(Goal), Self, Father, Module,
            proloop_messages:exclusive(Self, Module:Expanded)) :-
    !,
    method_body(Goal, Self, Father, Module, Expanded).
method_body(Receiver :: Messages, Self, Father, _,
            proloop_objects:send_super(Father, Messages, Self)) :-
    Receiver == super,
    !.
method_body(Send, Self, _, _, proloop_ports:port_send(Operator, Self, Messages)) :-
    sent_to_port(Send, Operator, Messages),
    !.
method_body(par_i(Receiver, Messages, Timeout), Self, _, _,
            proloop_ports:port_par_i(Self, Messages, Timeout)) :-
    Receiver == port,
    !.
method_body(Goal, Self, Father, Module, Expanded) :-
    callable(Goal),
    Goal \= _:_,
    predicate_property(Module:Goal, meta_predicate(Spec)),
    !,
    Goal =.. [Name|Arguments],
    Spec =.. [_|Specs],
    maplist(meta_argument(Self, Father, Module), Specs, Arguments, Expanded1),
    Expanded =.. [Name|Expanded1].
method_body(Goal, _, _, _, Goal).

% `port Op Messages` sends to the port of self with any operator; self
% is only known here, in the method, so this is where the port is named.
% `<<` is PAR_III as `:<<` is.
sent_to_port(Send, Operator, Messages) :-
    compound(Send),
    compound_name_arguments(Send, Written, [Receiver, Messages]),
    Receiver == port,
    send_operator(Written, Operator).

send_operator(::, ::).
send_operator(:&, :&).
send_operator(:<<:, :<<:).
send_operator(:<<, :<<).
send_operator(<<, :<<).

method_body_pair(Self, Father, Module, Goal-Expanded) :-
    method_body(Goal, Self, Father, Module, Expanded).

control((A, B), (EA, EB), [A-EA, B-EB]).
control((A ; B), (EA ; EB), [A-EA, B-EB]).
control((A -> B), (EA -> EB), [A-EA, B-EB]).
control((A *-> B), (EA *-> EB), [A-EA, B-EB]).
control(\+ A, \+ EA, [A-EA]).

meta_argument(Self, Father, Module, 0, Goal, Expanded) :-
    !,
    method_body(Goal, Self, Father, Module, Expanded).
meta_argument(Self, Father, Module, ^, Goal, Expanded) :-
    !,
    (   nonvar(Goal),
        Goal = Var^Inner
    ->  Expanded = Var^ExpandedInner,
        meta_argument(Self, Father, Module, ^, Inner, ExpandedInner)
    ;   method_body(Goal, Self, Father, Module, Expanded)
    ).
meta_argument(_, _, _, _, Argument, Argument).


                 /*******************************
                 *            MESSAGES          *
                 *******************************/

:- multifile prolog:message//1.

% Only errors raised with a declaration context are PROLoop's: the head
% must not bind an unbound context or formal of somebody else's.
prolog:message(error(Formal, Context)) -->
    { nonvar(Formal),
      nonvar(Context)
    },
    declaration_message(Formal, Context).

declaration_message(Formal, class_declaration(Class)) -->
    [ 'class ~q: '-[Class] ],
    declaration_problem(Formal).
declaration_message(permission_error(create, class, Class),
                    class_declaration(Class, File:Line)) -->
    [ 'class ~q is declared already, at ~w:~d'-[Class, File, Line] ].
declaration_message(permission_error(inherit_from, class, Father), class_cycle(Class)) -->
    [ 'class ~q cannot inherit from ~q: that makes a cycle'-[Class, Father] ].
declaration_message(Formal, method_declaration(Head)) -->
    [ 'method ~q: '-[Head] ],
    method_problem(Formal).

declaration_problem(existence_error(class, Father)) -->
    !,
    [ 'father class ~q does not exist (declare it above)'-[Father] ].
declaration_problem(type_error(list, Vars)) -->
    !,
    [ 'the variables must be a list of Name = Default or Name, found ~q'-[Vars] ].
declaration_problem(domain_error(variable_declaration, Spec)) -->
    !,
    [ 'malformed variable ~q: expected Name = Default or Name'-[Spec] ].
declaration_problem(permission_error(declare, instance_variable, Name)) -->
    !,
    [ 'variable ~q is declared twice'-[Name] ].
declaration_problem(Formal) -->
    '$messages':translate_message(error(Formal, context(_, _))).

method_problem(existence_error(class_declaration, _)) -->
    !,
    [ 'no class/3 declaration above it in this file' ].
method_problem(type_error(list, Subgoals)) -->
    !,
    [ 'the subgoals must be a list, found ~q'-[Subgoals] ].
method_problem(domain_error(method_head, _)) -->
    !,
    [ 'a method head is Name or Name(Arguments...), not a list; ',
      'write method(Head, Subgoals) or method(Head) :- Body' ].
method_problem(Formal) -->
    '$messages':translate_message(error(Formal, context(_, _))).

:- declare_root_class.
