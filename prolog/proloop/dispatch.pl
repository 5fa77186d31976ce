/*  PROLoop message dispatch tables.

    A message is delivered by one first-argument indexed call: for every
    message name and arity there is one dispatch predicate, with one
    clause per receiver that has been sent the message.  That clause is
    made the first time the receiver gets the message, from the method
    table of the receiver's kind, in which inheritance is resolved
    already: the cost of a delivery does not depend on the class
    hierarchy, and creating an object makes no clause at all.
*/

:- module(proloop_dispatch,
          [ set_kind_methods/2,         % +Kind, +Methods
            kind_method/4,              % ?Kind, ?Name, ?Arity, ?Implementation
            unbind_receiver/1,          % +Receiver
            unbind_implementation/1,    % +Implementation
            deliver/2,                  % +Receiver, +Message
            delivery_goal/3,            % +Receiver, +Message, -Goal
            message_list/3,             % @Messages, -List, :Refuse
            must_be_message/2,          % @Message, :Refuse
            receiver_error/3,           % +Formal, +Receiver, +Message
            stop_dispatch/0,
            resume_dispatch/0,
            set_delivery_wrapper/1      % +Wrapper
          ]).
:- use_module(library(error)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(names).

/** <module> PROLoop message dispatch

Every receiver has a kind, the one the name server records for its name:
`class`, or instance(Class).  The method table of a kind lists the
messages its receivers understand, each with the Module:Implementation
that runs it, a predicate taking the message arguments followed by the
receiver.  library(proloop/objects) fills the tables as it resolves the
classes (set_kind_methods/2).

The dispatch predicate of the message Name/Arity is named 'Name/Arity'
and lives in this module.  It takes the receiver, the message arguments
and a flag, and has one clause for each receiver that has been sent the
message:

    'Name/Arity'(Receiver, Arg1, ..., ArgN, Failed) :-
        (   Method *-> true ; Failed = failed   ).

where Method is the method's only clause, copied with its receiver
bound, when the method has one small clause, and a call of its
implementation otherwise; a method that is a fact with distinct
arguments gives a fact.  A send is

    (   'Name/Arity'(Receiver, Arg1, ..., ArgN, Failed)
    *-> var(Failed)
    ;   undelivered(Receiver, Message)
    )

so that a send whose method succeeds makes one call, one whose method
fails fails, and only a receiver that has no clause yet (or never will)
reaches undelivered/2.  That makes the receiver's clause and delivers,
or raises the error that explains why the message cannot be delivered.
Exactly one clause matches a receiver, so a deterministic method leaves
no choice point.

A clause is made from the table of the kind as it is at that moment;
changing a table, withdrawing a receiver or its class, or giving a
method further clauses removes the clauses made from the old state
(unbind_receiver/1, unbind_implementation/1), and the next send makes
them again.  Messages that end their receiver (the hook
transient_message/2) make no clause per receiver, as their receiver
will not get them again: their dispatch predicate has one clause, for
every receiver, that finds the method in the table of the receiver's
kind.
*/

:- dynamic
    message_table/3,                    % Name, Arity, Predicate
    message_goal_/4,                    % Message, Receiver, Failed, DispatchCall
    instance_method_/4,                 % Class, Name, Arity, Module:Implementation
    class_method_/3,                    % Name, Arity, Module:Implementation
    binding/3,                          % Receiver, Name/Arity, Implementation
    stop_clause/1,                      % ClauseRef
    stopped_/0,
    delivery_wrapper_/1.                % Module:Name

%!  transient_message(?Name, ?Arity) is nondet.
%
%   Hook: a receiver that has been delivered the message Name/Arity is
%   gone, so its delivery makes no dispatch clause.
%   library(proloop/objects) declares destroy/0.

:- multifile transient_message/2.
:- dynamic transient_message/2.

% A method clause of more cells than this is called, not copied into the
% clause of every receiver.
inline_limit(200).


                 /*******************************
                 *         METHOD TABLES        *
                 *******************************/

%!  set_kind_methods(+Kind, +Methods) is det.
%
%   Makes Methods, a list of m(Name, Arity, Module:Implementation), the
%   method table of the receivers of Kind.  The new entries are in place
%   before the old ones go, so a send meanwhile finds one or the other.
%   The dispatch clauses made from the old table stay until the caller
%   unbinds their receivers; library(proloop/objects) does it under the
%   mutex proloop_objects, which every change of the tables holds.

set_kind_methods(Kind, Methods) :-
    must_be(list, Methods),
    kind_table(Kind, _, _, _, Entry),
    findall(Ref, clause(Entry, true, Ref), Old),
    forall(member(m(Name, Arity, Implementation), Methods),
           ( kind_table(Kind, Name, Arity, Implementation, New),
             assertz(New) )),
    maplist(erase, Old).

%!  kind_method(?Kind, ?Name, ?Arity, ?Implementation) is nondet.
%
%   The receivers of Kind understand Name/Arity, run by Implementation.

kind_method(Kind, Name, Arity, Implementation) :-
    kind_table(Kind, Name, Arity, Implementation, Entry),
    call(Entry).

% The table of instances is indexed on their class, an atom; a table
% keyed on instance(Class) would put every class behind one key.
kind_table(instance(Class), Name, Arity, Implementation,
           instance_method_(Class, Name, Arity, Implementation)).
kind_table(class, Name, Arity, Implementation,
           class_method_(Name, Arity, Implementation)).

%   kind_understands(+Kind, +Name, +Arity, -Implementation) is semidet.

kind_understands(instance(Class), Name, Arity, Implementation) :-
    instance_method_(Class, Name, Arity, Implementation0),
    !,
    Implementation = Implementation0.
kind_understands(class, Name, Arity, Implementation) :-
    class_method_(Name, Arity, Implementation0),
    !,
    Implementation = Implementation0.


                 /*******************************
                 *      DISPATCH PREDICATES     *
                 *******************************/

%   message_predicate(+Name, +Arity, -Predicate) gives the dispatch
%   predicate of messages Name/Arity, created on first use: once named it
%   exists, so compiled sends never meet an unknown procedure.

message_predicate(Name, Arity, Predicate) :-
    (   message_table(Name, Arity, Predicate0)
    ->  Predicate = Predicate0
    ;   with_mutex(proloop_dispatch, create_message_predicate(Name, Arity, Predicate))
    ).

% The goal that delivers a message of the predicate is recorded with it,
% so that a run-time send finds it by the message's principal functor.
create_message_predicate(Name, Arity, Predicate) :-
    (   message_table(Name, Arity, Predicate)
    ->  true
    ;   format(atom(Predicate), '~w/~d', [Name, Arity]),
        DispatchArity is Arity + 2,
        dynamic(Predicate/DispatchArity),
        functor(Message, Name, Arity),
        dispatch_call(Predicate, Receiver, Message, Failed, Call),
        (   stopped_
        ->  add_stop_clause(Predicate/DispatchArity)
        ;   true
        ),
        (   transient_message(Name, Arity)
        ->  assertz((Call :- kind_delivery(Receiver, Message, Failed)))
        ;   true
        ),
        assertz(message_goal_(Message, Receiver, Failed, Call)),
        assertz(message_table(Name, Arity, Predicate))
    ).

dispatch_call(Predicate, Receiver, Message, Failed, Call) :-
    Message =.. [_|Arguments],
    append([Receiver|Arguments], [Failed], CallArguments),
    Call =.. [Predicate|CallArguments].

%!  stop_dispatch is det.
%
%   Makes every delivery raise `proloop_stopped`, by a first clause in
%   every dispatch predicate, until resume_dispatch/0: an emergency stop
%   costs the sends nothing while it is not in force.

stop_dispatch :-
    with_mutex(proloop_dispatch,
               (   stopped_
               ->  true
               ;   assertz(stopped_),
                   forall(message_table(_, Arity, Predicate),
                          ( DispatchArity is Arity + 2,
                            add_stop_clause(Predicate/DispatchArity) ))
               )).

add_stop_clause(Predicate/DispatchArity) :-
    functor(Head, Predicate, DispatchArity),
    asserta((Head :- throw(proloop_stopped)), Ref),
    assertz(stop_clause(Ref)).

%!  resume_dispatch is det.
%
%   Undoes stop_dispatch/0.

resume_dispatch :-
    with_mutex(proloop_dispatch,
               ( retractall(stopped_),
                 forall(retract(stop_clause(Ref)), erase(Ref)) )).

not_stopped :-
    (   stopped_
    ->  throw(proloop_stopped)
    ;   true
    ).


                 /*******************************
                 *       DISPATCH CLAUSES       *
                 *******************************/

%   bind_on_demand(+Receiver, +Name, +Arity) makes the dispatch clause of
%   Receiver for Name/Arity unless it has one, under the mutex that every
%   change of the method tables holds, so that the clause is made from
%   the table as it is, and the lock of the name server, which every
%   destruction holds, so that the receiver cannot go meanwhile.  A
%   receiver that has gone or no longer understands the message gets
%   none.

bind_on_demand(Receiver, Name, Arity) :-
    with_mutex(proloop_objects, bind_named(Receiver, Name, Arity)).

bind_named(Receiver, Name, Arity) :-
    with_mutex(proloop_names, locked_bind(Receiver, Name, Arity)).

locked_bind(Receiver, Name, Arity) :-
    (   binding(Receiver, Name/Arity, _)
    ->  true
    ;   name_entry(Receiver, Kind, _),
        kind_understands(Kind, Name, Arity, Implementation)
    ->  dispatch_clause(Receiver, Name/Arity, Implementation, Clause),
        assertz(Clause),
        assertz(binding(Receiver, Name/Arity, Implementation))
    ;   true
    ).

%   dispatch_clause(+Receiver, +Name/Arity, +Module:Implementation, -Clause):
%   the clause of the dispatch predicate that runs the method, through
%   the delivery wrapper when one is set.

dispatch_clause(Receiver, Name/Arity, Implementation, (Head :- Body)) :-
    message_predicate(Name, Arity, Predicate),
    functor(Message, Name, Arity),
    dispatch_call(Predicate, Receiver, Message, Failed, Head),
    method_goal(Implementation, Message, Receiver, Goal),
    (   delivery_wrapper_(WrapperModule:Wrapper)
    ->  Wrapped =.. [Wrapper, Receiver, Message, Goal],
        Method = WrapperModule:Wrapped
    ;   inlined_method(Goal, Inlined)
    ->  Method = Inlined
    ;   Method = Goal
    ),
    (   Method == true
    ->  Body = true
    ;   Body = (Method *-> true ; Failed = failed)
    ).

method_goal(Module:Implementation, Message, Receiver, Module:Goal) :-
    (   atom(Message)
    ->  Goal =.. [Implementation, Receiver]
    ;   Message =.. [_|Arguments],
        append(Arguments, [Receiver], ImplementationArguments),
        Goal =.. [Implementation|ImplementationArguments]
    ).

%   inlined_method(+Module:Goal, -Inlined) is semidet.
%
%   Inlined runs Goal, a call of a method with fresh message arguments
%   and a bound receiver, by the body of the method's only clause: the
%   head's arguments are unified in the body, so that the dispatch clause
%   matches every call of its receiver, and a fact with distinct
%   arguments gives `true`.  A method that may change (dynamic), a large
%   clause, or a clause that cannot be read gives no inlined body.  The
%   clause's cut stays a cut of that clause alone: the receiver has no
%   other clause in the dispatch predicate.

inlined_method(Module:Goal, Inlined) :-
    predicate_property(Module:Goal, number_of_clauses(1)),
    \+ predicate_property(Module:Goal, dynamic),
    \+ predicate_property(Module:Goal, transparent),
    \+ current_prolog_flag(protect_static_code, true),
    functor(Goal, Implementation, ImplementationArity),
    functor(Head, Implementation, ImplementationArity),
    clause(Module:Head, Body0),
    inline_limit(Limit),
    term_size(Head-Body0, Size),
    Size =< Limit,
    Goal =.. [_|GoalArguments],
    Head =.. [_|HeadArguments],
    append(Arguments, [Receiver], GoalArguments),
    append(Patterns, [Self], HeadArguments),
    var(Self),
    Self = Receiver,
    head_unifications(Arguments, Patterns, [], Unifications),
    (   Body0 == true
    ->  Goals = Unifications
    ;   append(Unifications, [Body0], Goals)
    ),
    (   Goals == []
    ->  Inlined = true
    ;   list_conjunction(Goals, Body),
        Inlined = Module:Body
    ).

% A pattern that is a variable not met before becomes the argument
% itself; any other one is unified with the argument in the body, so the
% arguments of the head stay distinct variables.
head_unifications([], [], _, []).
head_unifications([Argument|Arguments], [Pattern|Patterns], Seen, Unifications) :-
    (   var(Pattern),
        \+ ( member(Earlier, Seen), Earlier == Pattern )
    ->  Pattern = Argument,
        Unifications = Unifications1
    ;   Unifications = [Argument = Pattern|Unifications1]
    ),
    head_unifications(Arguments, Patterns, [Argument|Seen], Unifications1).

list_conjunction([Goal], Goal) :-
    !.
list_conjunction([Goal|Goals], (Goal, Conjunction)) :-
    list_conjunction(Goals, Conjunction).

%!  unbind_receiver(+Receiver) is det.
%
%   Removes every dispatch clause of Receiver: its next send of each
%   message makes the clause again from the table of its kind.

unbind_receiver(Receiver) :-
    (   binding(Receiver, _, _)
    ->  forall(retract(binding(Receiver, Signature, _)), remove_clause(Receiver, Signature))
    ;   true
    ).

%!  unbind_implementation(+Implementation) is det.
%
%   Removes every dispatch clause that runs Implementation, a
%   Module:Name whose clauses changed, so that no receiver keeps a copy
%   of the old ones.

unbind_implementation(Implementation) :-
    forall(retract(binding(Receiver, Signature, Implementation)),
           remove_clause(Receiver, Signature)).

% A receiver has one clause in the dispatch predicate of a message, so
% its head and body name it, and no clause reference needs keeping (a
% reference keeps its erased clause, and the atoms in it, until the
% atom garbage collector finds the reference unused).  The body tells
% the receiver's clause from those for every receiver: a stop clause
% and the clause of a transient message.
remove_clause(Receiver, Name/Arity) :-
    message_table(Name, Arity, Predicate),
    functor(Message, Name, Arity),
    dispatch_call(Predicate, Receiver, Message, _, Head),
    (   clause(Head, Body),
        \+ every_receiver_body(Body),
        retract((Head :- Body))
    ->  true
    ;   true
    ).

every_receiver_body(throw(proloop_stopped)).
every_receiver_body(kind_delivery(_, _, _)).

%!  set_delivery_wrapper(+Wrapper) is det.
%
%   Makes every delivery, compiled or not, run the method through
%   Wrapper, a Module:Name whose predicate Name(Receiver, Message, Goal)
%   must call Goal as often as it succeeds; `none` makes deliveries call
%   methods directly again.  Every dispatch clause is removed, and the
%   next send of each message to each receiver makes it again with the
%   wrapper, so it costs one clause per receiver and message sent.  It
%   runs under the mutex proloop_objects, which every clause that is
%   made holds, so no clause made without the wrapper stays.  A network
%   emulator (library(proloop/network)) times the messages between nodes
%   this way, and a program that opens none pays nothing for it.
%
%   @error domain_error(delivery_wrapper, Wrapper) unless Wrapper is
%   `none` or Module:Name with atoms

set_delivery_wrapper(Wrapper) :-
    (   Wrapper == none
    ->  true
    ;   nonvar(Wrapper),
        Wrapper = Module:Name,
        atom(Module),
        atom(Name)
    ->  true
    ;   must_be(nonvar, Wrapper),
        domain_error(delivery_wrapper, Wrapper)
    ),
    with_mutex(proloop_objects,
               ( retractall(delivery_wrapper_(_)),
                 (   Wrapper == none
                 ->  true
                 ;   assertz(delivery_wrapper_(Wrapper))
                 ),
                 forall(retract(binding(Receiver, Signature, _)),
                        remove_clause(Receiver, Signature)) )).


                 /*******************************
                 *           DELIVERY           *
                 *******************************/

%!  deliver(+Receiver, +Message) is nondet.
%
%   Run the method of Receiver for Message in the calling thread.  This
%   is the run-time path of a send whose message is not known when the
%   program is compiled; delivery_goal/3 gives the compiled path.
%   Succeeds as often as the method does.
%
%   @error instantiation_error if Receiver or Message is unbound.
%   @error type_error(callable, Message) if Message is not callable.
%   @error existence_error(object, Receiver), existence_error(method,
%   Name/Arity) as for compiled sends.

deliver(Receiver, Message) :-
    (   callable(Message)
    ->  true
    ;   var(Message)
    ->  receiver_error(instantiation_error, Receiver, Message)
    ;   receiver_error(type_error(callable, Message), Receiver, Message)
    ),
    dispatch(Receiver, Message).

dispatch(Receiver, Message) :-
    (   atom(Receiver),
        message_goal_(Message, Receiver, Failed, Call)
    ->  (   Call
        *-> var(Failed)
        ;   undelivered(Receiver, Message)
        )
    ;   undelivered(Receiver, Message)
    ).

%!  delivery_goal(+Receiver, +Message, -Goal) is det.
%
%   Goal delivers the callable Message to Receiver with a direct call of
%   its dispatch predicate.  Used to compile sends whose message is
%   known at load time; a receiver that is not known then is checked to
%   be an atom at run time, because an unbound first argument would
%   match every receiver's clause.

delivery_goal(Receiver, Message, Goal) :-
    functor(Message, Name, Arity),
    message_predicate(Name, Arity, Predicate),
    dispatch_call(Predicate, Receiver, Message, Failed, Call),
    Send = (   proloop_dispatch:Call
           *-> var(Failed)
           ;   proloop_dispatch:undelivered(Receiver, Message)
           ),
    (   atom(Receiver)
    ->  Goal = Send
    ;   Goal = (   atom(Receiver)
               ->  Send
               ;   proloop_dispatch:undelivered(Receiver, Message)
               )
    ).

% The receiver has no dispatch clause for the message: make it and
% deliver if the receiver understands the message, else say why not.  A
% name that is registered but not understood here will be an object
% living elsewhere, reached through the name server.
undelivered(Receiver, Message) :-
    (   var(Receiver)
    ->  receiver_error(instantiation_error, Receiver, Message)
    ;   \+ atom(Receiver)
    ->  receiver_error(type_error(object_name, Receiver), Receiver, Message)
    ;   functor(Message, Name, Arity),
        name_entry(Receiver, Kind, _),
        kind_understands(Kind, Name, Arity, Implementation)
    ->  not_stopped,
        (   transient_message(Name, Arity)
        ->  direct_delivery(Receiver, Message, Implementation)
        ;   bind_on_demand(Receiver, Name, Arity),
            dispatch(Receiver, Message)
        )
    ;   name_entry(Receiver, _Kind, _Location)
    ->  functor(Message, Name, Arity),
        receiver_error(existence_error(method, Name/Arity), Receiver, Message)
    ;   remote_name(Receiver, _Node)
    ->  remote_delivery(Receiver, Message)
    ;   receiver_error(existence_error(object, Receiver), Receiver, Message)
    ).

% The one clause of the dispatch predicate of a transient message: it
% finds the method in the table of the receiver's kind at each delivery,
% and fails, for undelivered/2 to explain, where there is none.
kind_delivery(Receiver, Message, Failed) :-
    atom(Receiver),
    name_entry(Receiver, Kind, _),
    functor(Message, Name, Arity),
    kind_understands(Kind, Name, Arity, Implementation),
    (   direct_delivery(Receiver, Message, Implementation)
    *-> true
    ;   Failed = failed
    ).

direct_delivery(Receiver, Message, Implementation) :-
    (   delivery_wrapper_(WrapperModule:Wrapper)
    ->  method_goal(Implementation, Message, Receiver, Goal),
        Wrapped =.. [Wrapper, Receiver, Message, Goal],
        call(WrapperModule:Wrapped)
    ;   atom(Message)
    ->  call(Implementation, Receiver)
    ;   method_goal(Implementation, Message, Receiver, Goal),
        call(Goal)
    ).

%!  remote_delivery(+Receiver, +Message) is semidet.
%
%   Hook: delivers Message to Receiver, an object a live peer serves
%   (proloop_names:remote_name/2), and succeeds, fails or raises as its
%   method did there; library(proloop/net) defines it.

:- multifile remote_delivery/2.
:- dynamic remote_delivery/2.

%!  message_list(@Messages, -List, :Refuse) is det.
%
%   List is the list of messages that a send of Messages delivers:
%   Messages itself if it is a proper list, else the one message
%   [Messages].  The messages are not checked (see must_be_message/2):
%   a SEQ send checks each when it comes to it.  Every sender, to an
%   object or to a port, makes this check, and raises its own error
%   with call(Refuse, Formal, Culprit), which must not return.
%
%   @error instantiation_error if Messages is unbound
%   @error type_error(list, Messages) for a partial or improper list

:- meta_predicate
    message_list(?, -, 2),
    must_be_message(?, 2).

message_list(Messages, List, Refuse) :-
    (   var(Messages)
    ->  call(Refuse, instantiation_error, Messages)
    ;   is_list(Messages)
    ->  List = Messages
    ;   Messages = [_|_]
    ->  call(Refuse, type_error(list, Messages), Messages)
    ;   List = [Messages]
    ).

%!  must_be_message(@Message, :Refuse) is det.
%
%   Checks that Message is callable, raising the error with
%   call(Refuse, Formal, Message) otherwise, as message_list/3 does.
%
%   @error instantiation_error if Message is unbound
%   @error type_error(callable, Message) if it is not callable

must_be_message(Message, Refuse) :-
    (   var(Message)
    ->  call(Refuse, instantiation_error, Message)
    ;   callable(Message)
    ->  true
    ;   call(Refuse, type_error(callable, Message), Message)
    ).

%!  receiver_error(+Formal, +Receiver, +Message)
%
%   Raise error(Formal, object(Receiver, Kind, Message)), where Kind is
%   what the name server knows of Receiver: `class`, instance(Class) or
%   `unknown`.  The context lets the message name the object, its class
%   and the message.  Never returns.

receiver_error(Formal, Receiver, Message) :-
    (   atom(Receiver),
        name_entry(Receiver, Kind0, _Location)
    ->  Kind = Kind0
    ;   Kind = unknown
    ),
    throw(error(Formal, object(Receiver, Kind, Message))).

:- multifile prolog:message//1.

% Only an error raised by receiver_error/3 is PROLoop's to explain: the
% head must not bind an unbound context or formal of somebody else's.
prolog:message(error(Formal, Context)) -->
    { nonvar(Formal),
      nonvar(Context),
      Context = object(Receiver, Kind, Message),
      receiver_kind(Kind)
    },
    receiver_problem(Formal, Receiver, Kind, Message).

receiver_kind(Kind) :-
    nonvar(Kind),
    receiver_kind_(Kind),
    !.

receiver_kind_(class).
receiver_kind_(unknown).
receiver_kind_(instance(_)).
receiver_kind_(super(_)).

receiver_problem(existence_error(method, Name/Arity), Receiver, Kind, _) -->
    receiver(Receiver, Kind),
    [ ' does not understand ~q'-[Name/Arity] ],
    understood_by(Kind).
receiver_problem(existence_error(object, Receiver), Receiver, _, Message) -->
    [ 'Unknown object ~q (message ~q)'-[Receiver, Message] ].
receiver_problem(type_error(callable, Message), Receiver, Kind, Message) -->
    [ 'Message to ' ], receiver(Receiver, Kind),
    [ ' is not callable: ~q'-[Message] ].
receiver_problem(type_error(list, Messages), Receiver, Kind, Messages) -->
    [ 'Message list to ' ], receiver(Receiver, Kind),
    [ ' is not a proper list: ~q'-[Messages] ].
receiver_problem(type_error(object_name, Receiver), Receiver, _, Message) -->
    [ 'Receiver of ~q is not an object name: ~q'-[Message, Receiver] ].
receiver_problem(instantiation_error, Receiver, Kind, Message) -->
    (   { var(Receiver) }
    ->  [ 'Receiver of ~q is unbound'-[Message] ]
    ;   [ 'Message to ' ], receiver(Receiver, Kind), [ ' is unbound' ]
    ).
receiver_problem(existence_error(instance_variable, Var), Receiver, Kind, _) -->
    receiver(Receiver, Kind),
    [ ' has no instance variable ~q'-[Var] ].

receiver(Receiver, instance(Class)) -->
    !,
    [ '~q (an instance of ~q)'-[Receiver, Class] ].
receiver(Receiver, class) -->
    !,
    [ 'class ~q'-[Receiver] ].
receiver(Receiver, super(Father)) -->
    !,
    [ 'super of ~q (class ~q)'-[Receiver, Father] ].
receiver(Receiver, _) -->
    [ '~q'-[Receiver] ].

understood_by(class) -->
    !,
    [ '; a class understands create/2' ].
understood_by(_) -->
    [].
