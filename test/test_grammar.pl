/*  The grammar of docs/grammar.md, encoded as a checker of program
    terms, run over every example and test program that loads
    library(proloop): the programs and the documented syntax cannot drift
    apart.  Programs whose name starts with bad_ are wrong on purpose; the
    one with bad method heads breaks the grammar.
*/
:- module(test_grammar, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(yall)).
:- use_module(library(proloop)).

%   proloop_program(-File): a program of the checkout that loads
%   library(proloop).
proloop_program(File) :-
    module_property(test_grammar, file(Here)),
    file_directory_name(Here, TestDir),
    file_directory_name(TestDir, Top),
    member(Pattern, ['examples/*.pl', 'test/programs/*.pl']),
    atomic_list_concat([Top, /, Pattern], Glob),
    expand_file_name(Glob, Files),
    member(File, Files),
    loads_proloop(File).

loads_proloop(File) :-
    program_terms(File, Terms),
    memberchk((:- use_module(library(proloop))), Terms).

%   program_terms(+File, -Terms): the clauses of File as read with the
%   operators of library(proloop).
program_terms(File, Terms) :-
    setup_call_cleanup(open(File, read, In),
                       read_all(In, Terms),
                       close(In)).

read_all(In, Terms) :-
    read_term(In, Term, [module(test_grammar)]),
    (   Term == end_of_file
    ->  Terms = []
    ;   Terms = [Term|Rest],
        read_all(In, Rest)
    ).

%   The rules of docs/grammar.md.

program_clause(class(Class, Father, Variables)) :-
    !,
    atom(Class),
    atom(Father),
    is_list(Variables),
    maplist(variable_decl, Variables).
program_clause(method(Head, Subgoals)) :-
    !,
    head(Head),
    is_list(Subgoals),
    maplist(goal, Subgoals).
program_clause(method(Head)) :-
    !,
    head(Head).
program_clause((method(Head) :- Body)) :-
    !,
    head(Head),
    goal(Body).
program_clause((:- Directive)) :-
    !,
    goal(Directive).
program_clause((_ :- Body)) :-
    !,
    goal(Body).
program_clause(_).

variable_decl(Name = _) :-
    !,
    atom(Name).
variable_decl(Name) :-
    atom(Name).

head(Head) :-
    callable(Head),
    Head \= [_|_],
    Head \== [].

goal(Goal) :-
    var(Goal),
    !.
goal(Goal) :-
    control(Goal, Goals),
    !,
    maplist(goal, Goals).
goal(Goal) :-
    compound(Goal),
    compound_name_arguments(Goal, Operator, [Receiver, Messages]),
    operator(Operator),
    !,
    receiver(Receiver, Operator),
    messages(Messages).
goal(Goal) :-
    callable(Goal).

operator(::).
operator(:&).
operator(:<<:).
operator(:<<).
operator(<<).

receiver(Receiver, _) :-
    var(Receiver),
    !.
receiver(super, Operator) :-
    !,
    Operator == (::).
receiver(Receiver, _) :-
    atom(Receiver).

messages(Messages) :-
    var(Messages),
    !.
messages(Messages) :-
    is_list(Messages),
    !,
    Messages \== [],
    maplist(message, Messages).
messages(Message) :-
    message(Message).

message(Message) :-
    var(Message),
    !.
message(create(_, Port)) :-
    !,
    port(Port).
message(Message) :-
    callable(Message),
    Message \= [_|_].

port(Port) :-
    var(Port),
    !.
port(none).
port(Port) :-
    integer(Port),
    between(1, 4, Port).

%   The goals of the control constructs and meta-predicates that programs
%   use, whose arguments are goals too.
control((A, B), [A, B]).
control((A ; B), [A, B]).
control((A -> B), [A, B]).
control((A *-> B), [A, B]).
control(\+ A, [A]).
control(call(A), [A]).
control(once(A), [A]).
control(ignore(A), [A]).
control(forall(A, B), [A, B]).
control(findall(_, A, _), [A]).
control(aggregate_all(_, A, _), [A]).
control(catch(A, _, B), [A, B]).
control(call_cleanup(A, B), [A, B]).
control(setup_call_cleanup(A, B, C), [A, B, C]).
control(exclusive(A), [A]).
control(with_critical_section(_, A), [A]).
control(with_mutex(_, A), [A]).
control(initialization(A), [A]).
control(initialization(A, _), [A]).

:- begin_tests(grammar).

test(programs_follow_the_grammar) :-
    findall(File, ( proloop_program(File),
                    file_base_name(File, Base),
                    \+ sub_atom(Base, 0, _, _, bad_) ),
            Files),
    assertion(Files \== []),
    forall(member(File, Files),
           ( program_terms(File, Terms),
             forall(member(Term, Terms),
                    assertion(program_clause(Term))) )).

%   A method whose head is a list, the book's syntax line read literally,
%   breaks the grammar, and so does every bad head of the bad program.
test(list_head_breaks_the_grammar, [fail]) :-
    program_clause(method([reset, [write_robot("RS")]])).

test(bad_heads_break_the_grammar) :-
    proloop_program(File),
    file_base_name(File, 'bad_method_head.pl'),
    !,
    program_terms(File, Terms),
    include([T]>>(T = method(_, _) ; T = method(_) ; T = (method(_) :- _)), Terms, Methods),
    exclude(program_clause, Methods, Broken),
    length(Methods, Count),
    length(Broken, BrokenCount),
    assertion(BrokenCount =:= Count - 1).

test(super_takes_seq_only, [fail]) :-
    goal(super :<<: reset).

test(create_needs_a_port, [fail]) :-
    goal(arm :: create(robot_1, 7)).

test(every_operator_is_a_send) :-
    forall(operator(Op),
           ( Goal =.. [Op, robot_1, [reset, move_to(pos_nr1)]],
             assertion(goal(Goal)) )).

:- end_tests(grammar).
