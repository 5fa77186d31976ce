/*  PROLoop method compiler: class/3 and method declarations, method
    bodies and SEQ sends of a program, compiled at load time.
*/

:- module(proloop_method_compiler, []).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(occurs), [sub_term/2]).
:- use_module(objects, [declare_class/6, declare_method/4, methods_loaded/1,
                        withdraw_classes/1]).
:- use_module(dispatch, [delivery_goal/3]).
% exclusive/2 and sync_activation/1 are called by the methods this
% module compiles, not by the module itself.
:- use_module(messages, [exclusive/2, op(600, xfy, ::)]).
:- use_module(mailbox, [sync_activation/1]).

/** <module> PROLoop method compiler

A PROLoop program is compiled by two expansion hooks that act only in
modules that load library(proloop):

  - term_expansion/2 declares each class/3 with library(proloop/objects)
    and turns each method(Head, Subgoals) and method(Head) :- Body into
    a clause of the predicate 'Class::Name'/Arity+1 of the program
    module, the receiver being the last argument;
  - goal_expansion/2 turns a SEQ send whose message (or list of
    messages) is written out, `Receiver :: Messages`, into direct calls
    of the dispatch predicates of library(proloop/dispatch).

In a method body `self` becomes the receiver, and get_val/2, set_val/2,
`super :: Messages` and exclusive/1 become calls that name it.  A body
that posts PAR_II lists syncs them before the method returns.  Other
goals of the body, and the goal arguments of meta-predicates, are
rewritten in the same way; a library can add goals of its own through
the hook method_goal/3, as library(proloop/ports) does for `port Op
Messages`.

The code this module generates calls predicates of the modules it
imports, qualified with their module, so that a program needs to import
nothing but library(proloop).
*/

:- dynamic
    current_class/2,                % File, class(Class, Father) | failed(Class)
    declared_classes/1,             % File: a class was declared in this load
    loaded_program/1.               % File

%!  method_goal(+Goal, +Self, -Expanded) is semidet.
%
%   Multifile hook: Goal, a goal written in a method body of the
%   receiver Self, compiles to Expanded.  Goal is never unbound; a
%   clause must not bind it, and should succeed once.  The goals the
%   method compiler rewrites itself (control constructs, get_val/2,
%   set_val/2, exclusive/1, `super :: Messages`) are not passed.

:- multifile method_goal/3.


                 /*******************************
                 *        PROGRAM MODULES       *
                 *******************************/

%   program_module(+Module) is true when Module loaded library(proloop):
%   only there are class/3, method declarations and sends PROLoop's to
%   compile.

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

:- multifile user:goal_expansion/2.
:- dynamic user:goal_expansion/2.

user:goal_expansion(Receiver :: Messages, Goal) :-
    prolog_load_context(module, Module),
    program_module(Module),
    compiled_send(Receiver, Messages, Goal).


                 /*******************************
                 *      CLASS DECLARATIONS      *
                 *******************************/

expand_program_term(end_of_file, _, File, _, _) :-
    !,
    retractall(current_class(File, _)),
    (   retract(declared_classes(File))
    ->  retractall(loaded_program(File)),
        assertz(loaded_program(File)),
        methods_loaded(File)
    ;   true
    ),
    fail.
expand_program_term(class(Class, Father, Vars), Module, File, Line, []) :-
    !,
    reloading(File),
    retractall(current_class(File, _)),
    assertz(current_class(File, failed(Class))),
    declare_class(Class, Father, Vars, Module, File, Line),
    retractall(current_class(File, _)),
    assertz(current_class(File, class(Class, Father))),
    (   declared_classes(File)
    ->  true
    ;   assertz(declared_classes(File))
    ).
expand_program_term(method(Head, Subgoals), Module, File, _, Clauses) :-
    !,
    (   is_list(Subgoals)
    ->  true
    ;   throw(error(type_error(list, Subgoals), method_declaration(Head)))
    ),
    conjunction(Subgoals, Body),
    define_method(Head, Body, Module, File, Clauses).
expand_program_term(method(Head), Module, File, _, Clauses) :-
    !,
    define_method(Head, true, Module, File, Clauses).
expand_program_term((method(Head) :- Body), Module, File, _, Clauses) :-
    define_method(Head, Body, Module, File, Clauses).

% The first class/3 of a file that was loaded before starts a reload:
% the classes that file declared are withdrawn with their instances, to
% be declared again, and its static instances created again.
reloading(File) :-
    (   retract(loaded_program(File))
    ->  withdraw_classes(File)
    ;   true
    ).

%   conjunction(+Goals, -Conjunction): Conjunction runs the list Goals
%   in order, as the subgoals of a method and the messages of a send do.

conjunction([], true).
conjunction([Goal], Goal) :-
    !.
conjunction([Goal|Goals], (Goal, Conjunction)) :-
    conjunction(Goals, Conjunction).


                 /*******************************
                 *            METHODS           *
                 *******************************/

define_method(Head, Body, Module, File, Clauses) :-
    method_head(Head, Name, Arity),
    (   current_class(File, Current)
    ->  true
    ;   throw(error(existence_error(class_declaration, Name/Arity),
                    method_declaration(Head)))
    ),
    (   Current = failed(_)
    ->  Clauses = []                    % the class was reported already
    ;   Current = class(Class, Father),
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
        declare_method(Class, Name, Arity, Module:Implementation)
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
% super :: Messages and the goals of method_goal/3 need self and the
% class, which only the method knows.
% Arguments of meta-predicates are goals too.
method_body(Goal, _, _, _, Goal) :-
    var(Goal),
    !.
method_body(Control, Self, Father, Module, Expanded) :-
    control(Control, Expanded, Pairs),
    !,
    maplist(method_body_pair(Self, Father, Module), Pairs).
method_body(get_val(Var, Value), Self, _, _, proloop_objects:'object::get_val'(Var, Value, Self)) :-
    !.
method_body(set_val(Var, Value), Self, _, _, proloop_objects:'object::set_val'(Var, Value, Self)) :-
    !.
method_body(exclusive(Goal), Self, Father, Module,
            proloop_messages:exclusive(Self, Module:Expanded)) :-
    !,
    method_body(Goal, Self, Father, Module, Expanded).
method_body(Receiver :: Messages, Self, Father, _,
            proloop_objects:send_super(Father, Messages, Self)) :-
    Receiver == super,
    !.
method_body(Goal, Self, _, _, Expanded) :-
    method_goal(Goal, Self, Expanded0),
    !,
    Expanded = Expanded0.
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
                 *           SEQ SENDS          *
                 *******************************/

% The message text is known here, so the dispatch predicate is too: the
% send becomes one direct, first-argument indexed call.
compiled_send(Receiver, Messages, Goal) :-
    nonvar(Messages),
    (   is_list(Messages)
    ->  maplist(compiled_message(Receiver), Messages, Goals),
        conjunction(Goals, Goal)
    ;   compiled_message(Receiver, Messages, Goal)
    ).

compiled_message(Receiver, Message, Goal) :-
    callable(Message),
    Message \= [_|_],
    delivery_goal(Receiver, Message, Goal).


                 /*******************************
                 *            MESSAGES          *
                 *******************************/

:- multifile prolog:message//1.

% Only errors raised with a method declaration context are PROLoop's:
% the head must not bind an unbound context or formal of somebody else's.
prolog:message(error(Formal, Context)) -->
    { nonvar(Formal),
      nonvar(Context),
      Context = method_declaration(Head)
    },
    [ 'method ~q: '-[Head] ],
    method_problem(Formal).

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
