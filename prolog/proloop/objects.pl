/*  PROLoop object system: classes, methods, instances, instance variables.

    The classes of a program are declared here by the method compiler
    (library(proloop/method_compiler)) as it loads the program;
    inheritance is resolved at the same time into the dispatch tables of
    library(proloop/dispatch).
*/

:- module(proloop_objects,
          [ a_kind_of/2,                % ?Instance, ?Class
            instance_of/2,              % ?Instance, ?Class
            inst/3,                     % ?Instance, ?Var, ?Value
            instance_port/2,            % ?Instance, ?Port
            declare_class/6,            % +Class, +Father, +Vars, +Module, +File, +Line
            declare_method/4,           % +Class, +Name, +Arity, +Module:Implementation
            methods_loaded/1,           % +File
            withdraw_classes/1          % +File
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(names).
:- use_module(dispatch).
:- use_module(mailbox, [close_mailboxes/1]).
:- use_module(locks, [destroy_object_lock/1]).
:- use_module(native, [ ivar_store_native/2, ivar_get_native/3, ivar_set_native/3,
                        ivar_values_native/2, ivar_close_native/1
                      ]).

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
on the method's own arguments works as for any predicate.  The method
compiler makes those clauses and declares classes and methods here with
declare_class/6 and declare_method/4.  Resolving a class gives the
method table of its instances in library(proloop/dispatch), with the
inherited methods in it, so creating an instance adds no dispatch
clause: the instance is its name entry, its variables and its port.

The root class `object` gives every instance get_val/2, set_val/2,
class/1, destroy/0 and create(Name, Port), which creates an instance of
the receiver's class; every class understands create(Name, Port) too.

The variables of an instance live in a native store found by the
instance's name (see ivar_store_native/2 in library(proloop/native)),
which every thread sees: a write swaps one value under a lock, a read
copies the value out, so a reader sees the old value or the new one and
a write that fails (a cyclic term) changes nothing.  Destroying the
instance removes the store: no value outlives its object.  An instance
on a port keeps the port in a fact of its own.  Creating and destroying
an instance is atomic with respect to the name server.
*/

:- meta_predicate class_change(0).

:- dynamic
    class_def/6,            % Class, Father, OwnVars, Module, File, Line
    class_vars/2,           % Class, Vars: inherited and own, resolved
    method_def/4,           % Class, Name, Arity, Module:Implementation
    instance_on_port/2.     % Instance, Port (1..4)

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
    (   atom(Instance)
    ->  true
    ;   a_kind_of(Instance, _)
    ),
    ivar_values_native(Instance, Pairs),
    member(Var = Value, Pairs).

%!  instance_port(?Instance, ?Port) is nondet.
%
%   True when Instance was created with Port, `none` or 1..4.  Det when
%   Instance is given.

instance_port(Instance, Port) :-
    atom(Instance),
    !,
    a_kind_of(Instance, _),
    (   instance_on_port(Instance, Port0)
    ->  Port = Port0
    ;   Port = none
    ).
instance_port(Instance, Port) :-
    a_kind_of(Instance, _),
    instance_port(Instance, Port).


                 /*******************************
                 *       INSTANCE VARIABLES     *
                 *******************************/

%   The root class's methods get_val/2 and set_val/2 are also what
%   get_val/2 and set_val/2 in a method body compile to.  Each is one small
%   clause, so the dispatch clause of a receiver holds its body: a message
%   makes one call of the native store.

'object::get_val'(Var, Value, Self) :-
    (   ivar_get_native(Self, Var, Value0)
    ->  Value = Value0
    ;   no_instance_variable(Self, Var, get_val(Var, Value))
    ).
'object::set_val'(Var, Value, Self) :-
    (   ivar_set_native(Self, Var, Value)
    ->  true
    ;   refused_value(Self, Var, Value)
    ).

% The context leaves out a cyclic value, which a message could not print.
refused_value(Self, Var, Value) :-
    (   atom(Var),
        \+ acyclic_term(Value)
    ->  receiver_error(representation_error(cyclic_term), Self, set_val(Var, _))
    ;   no_instance_variable(Self, Var, set_val(Var, Value))
    ).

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
    register_name(Name, instance(Class), local, set_up_instance(Class, Name, Port)).

valid_port(Port) :-
    (   var(Port)
    ->  instantiation_error(Port)
    ;   Port == none
    ->  true
    ;   integer(Port), between(1, 4, Port)
    ->  true
    ;   throw(error(domain_error(port, Port), port(Port)))
    ).

% Runs under the lock of the name server, which every change of the
% classes holds too (class_change/1): the class is as it was before or
% after any change.
set_up_instance(Class, Name, Port) :-
    (   class_vars(Class, Vars)
    ->  true
    ;   existence_error(class, Class)
    ),
    ivar_store_native(Name, Vars),
    (   Port == none
    ->  true
    ;   assertz(instance_on_port(Name, Port))
    ).

destroy_instance(Name) :-
    unregister_name(Name, tear_down_instance(Name)).

% The variables go even when releasing the receiver raises, so that the
% name can be used again.
tear_down_instance(Name) :-
    call_cleanup(release_receiver(Name), forget_variables(Name)).

% A write reaches the store before it goes or finds no store.  A method
% of the destroyed object that still runs when another object has taken
% the name writes to that object, as any message to the name would.
forget_variables(Name) :-
    ivar_close_native(Name),
    (   instance_on_port(Name, _)
    ->  retract(instance_on_port(Name, _))
    ;   true
    ).

% What every receiver, class or instance, may have acquired: nothing of
% it outlives the object, not even the mailbox of its port, nor what a
% library keeps about it (the hook receiver_released/1).
release_receiver(Name) :-
    close_mailboxes([Name, port(Name)]),
    destroy_object_lock(Name),
    unbind_receiver(Name),
    (   receiver_released(Name),
        fail
    ;   true
    ).

%!  receiver_released(+Name) is nondet.
%
%   Hook: every clause is called when the object Name is destroyed or its
%   class withdrawn, after it has stopped receiving messages, so that a
%   library forgets what it keeps about the object.

:- multifile receiver_released/1.
:- dynamic receiver_released/1.


                 /*******************************
                 *          ROOT CLASS          *
                 *******************************/

'object::class'(Class, Self) :-
    a_kind_of(Self, Class).
'object::destroy'(Self) :-
    destroy_instance(Self).
'object::create'(Name, Port, Self) :-
    a_kind_of(Self, Class),
    create_instance(Class, Name, Port).

'class::create'(Name, Port, Class) :-
    create_instance(Class, Name, Port).

% An instance that has been sent destroy/0 is gone: its delivery makes no
% dispatch clause.
:- multifile proloop_dispatch:transient_message/2.

proloop_dispatch:transient_message(destroy, 0).

declare_root_class :-
    class_def(object, _, _, _, _, _),
    !.
declare_root_class :-
    source_location(File, Line),
    class_change(
        ( register_name(object, class, local,
                        assertz(class_def(object, none, [], proloop_objects, File, Line))),
          forall(member(Name/Arity, [get_val/2, set_val/2, class/1, destroy/0, create/2]),
                 ( atom_concat('object::', Name, Implementation),
                   assertz(method_def(object, Name, Arity, proloop_objects:Implementation))
                 )),
          set_kind_methods(class, [m(create, 2, proloop_objects:'class::create')]),
          resolve_class(object)
        )).


                 /*******************************
                 *          RESOLUTION          *
                 *******************************/

%   resolve_class(+Class) computes the variables and methods of Class
%   from its father's and its own, makes them the method table of its
%   instances, unbinds its instances and resolves its subclasses:
%   afterwards every instance's dispatch clauses are made from its class
%   as declared now.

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
    set_kind_methods(instance(Class), Methods),
    forall(a_kind_of(Instance, Class), unbind_receiver(Instance)),
    forall(class_def(Child, Class, _, _, _, _), resolve_class(Child)).

class_method(Class, Name, Arity, Implementation) :-
    kind_method(instance(Class), Name, Arity, Implementation).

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
                 *         DECLARATIONS         *
                 *******************************/

%!  declare_class(+Class, +Father, +Vars, +Module, +File, +Line) is det.
%
%   Declares Class under Father with the variable declarations Vars, the
%   class/3 of the program Module at File:Line, and resolves it.  The
%   method compiler calls this for every class/3 it loads.
%
%   @error type_error(atom, Class), type_error(atom, Father),
%   type_error(list, Vars), domain_error(variable_declaration, Spec),
%   permission_error(declare, instance_variable, Name) in the context
%   class_declaration(Class)
%   @error existence_error(class, Father) if Father is not declared
%   @error permission_error(create, class, Class) if Class is declared
%   already, permission_error(inherit_from, class, Father) for a cycle

declare_class(Class, Father, Vars, Module, File, Line) :-
    Declaration = class_declaration(Class),
    checked(must_be(atom, Class), Declaration),
    checked(must_be(atom, Father), Declaration),
    own_variables(Vars, OwnVars, Declaration),
    class_change(
        ( not_declared(Class),
          known_father(Class, Father),
          checked(register_name(Class, class, local,
                                assertz(class_def(Class, Father, OwnVars, Module, File, Line))),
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

%!  declare_method(+Class, +Name, +Arity, +Implementation) is det.
%
%   Class has a method for the messages Name/Arity, run by
%   Implementation, a Module:PredicateName whose predicate takes the
%   message arguments followed by the receiver.  Every receiver of Class
%   and its subclasses understands the message from now on.  The first
%   declaration stands; a further one announces a further clause of the
%   method's predicate, so the dispatch clauses that copied its clauses
%   are made again.
%
%   @error existence_error(class, Class) if Class is not declared

declare_method(Class, Name, Arity, Implementation) :-
    must_be(atom, Class),
    must_be(atom, Name),
    must_be(nonneg, Arity),
    must_be(callable, Implementation),
    (   class_def(Class, _, _, _, _, _)
    ->  true
    ;   existence_error(class, Class)
    ),
    (   method_def(Class, Name, Arity, _)
    ->  with_mutex(proloop_objects, unbind_implementation(Implementation))
    ;   class_change(( assertz(method_def(Class, Name, Arity, Implementation)),
                         resolve_class(Class)
                       ))
    ).

%!  methods_loaded(+File) is det.
%
%   The method clauses of the classes File declares are all loaded: the
%   dispatch clauses made while File loaded, from methods that had not
%   all their clauses yet, are made again at the next send.  The method
%   compiler calls this at the end of every program file.

methods_loaded(File) :-
    must_be(atom, File),
    with_mutex(proloop_objects,
               forall(( class_def(Class, _, _, _, File, _),
                        method_def(Class, _, _, Implementation) ),
                      unbind_implementation(Implementation))).

%!  withdraw_classes(+File) is det.
%
%   Withdraws the classes that File declared, with their instances, so
%   that File can be loaded again.

withdraw_classes(File) :-
    must_be(atom, File),
    class_change(forall(class_def(Class, _, _, _, File, _), withdraw_class(Class))).

%   class_change(:Goal) runs Goal, a change of the classes, under the
%   mutex proloop_objects, which the making of dispatch clauses holds
%   too, and the lock of the name server, which the creation and the
%   destruction of an instance hold, so that they see a class as it was
%   before or after the change.

class_change(Goal) :-
    with_mutex(proloop_objects, with_mutex(proloop_names, Goal)).

withdraw_class(Class) :-
    retractall(class_def(Class, _, _, _, _, _)),
    retractall(class_vars(Class, _)),
    retractall(method_def(Class, _, _, _)),
    set_kind_methods(instance(Class), []),
    unregister_name(Class, release_receiver(Class)),
    forall(a_kind_of(Instance, Class), destroy_instance(Instance)).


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

:- declare_root_class.
