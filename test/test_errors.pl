/*  Tests that docs/errors.md lists the formal terms the code raises.

    The formal terms are collected from the sources as written: every
    ISO formal term with a bound name (domain_error(Name, _),
    type_error(Name, _), ...) and every error(Formal, _) with a formal
    term of PROLoop's own in the clauses of prolog/, and the names the
    native library raises, from its Rust sources.  The documented ones
    are the first cells of the tables under "Formal terms by name".  A
    formal term raised and not documented fails, and so does one
    documented and no longer raised.
*/
:- module(test_errors, []).
:- use_module(library(plunit)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(library(readutil), [read_file_to_string/3]).
:- use_module(library(filesex), [directory_member/3, directory_file_path/3]).
:- use_module(library(occurs), [sub_term/2]).
:- use_module(lib/library_source).


                 /*******************************
                 *          THE LIBRARY         *
                 *******************************/

%   library_formal(-Key, -File) enumerates the formal terms raised in
%   File.  The rules of messages (DCG rules) and the catchers of catch/3
%   name formal terms to match, not to raise, so they are left out.

library_formal(Key, File) :-
    library_files(Files),
    library_operators(Ops),
    member(File, Files),
    file_terms(File, Ops, Terms),
    member(Term, Terms),
    Term \= (_ --> _),
    without_catchers(Term, Raising),
    sub_term(Formal, Raising),
    raised_key(Formal, Key0),
    Key = Key0.

without_catchers(Term0, Term) :-
    (   var(Term0)
    ->  Term = Term0
    ;   Term0 = catch(Goal0, _, Recovery0)
    ->  without_catchers(Goal0, Goal),
        without_catchers(Recovery0, Recovery),
        Term = (Goal, Recovery)
    ;   compound(Term0)
    ->  compound_name_arguments(Term0, Name, Args0),
        maplist(without_catchers, Args0, Args),
        compound_name_arguments(Term, Name, Args)
    ;   Term = Term0
    ).

raised_key(Formal, Key) :-
    compound(Formal),
    (   iso_key(Formal, Key)
    ->  true
    ;   Formal = error(Own, _),
        compound(Own),
        \+ iso_formal(Own),
        compound_name_arity(Own, Name, Arity),
        Key = own(Name/Arity)
    ).

%   The key of a formal term: its kind and the name of the set, domain
%   or resource, a compound name such as between(1, Max) by its functor.
%   Key must be unbound: a bound key would bind an unbound name.

iso_key(domain_error(D, _), domain_error(K)) :- name_key(D, K).
iso_key(type_error(D, _), type_error(K)) :- name_key(D, K).
iso_key(existence_error(D, _), existence_error(K)) :- name_key(D, K).
iso_key(permission_error(A, D, _), permission_error(A, K)) :- atom(A), name_key(D, K).
iso_key(resource_error(D), resource_error(K)) :- name_key(D, K).
iso_key(representation_error(D), representation_error(K)) :- name_key(D, K).
iso_key(syntax_error(D), syntax_error(K)) :- compound(D), name_key(D, K).

name_key(Name, Key) :-
    atom(Name),
    !,
    Key = Name.
name_key(Name, Functor/Arity) :-
    compound(Name),
    compound_name_arity(Name, Functor, Arity).

iso_formal(Formal) :-
    compound_name_arity(Formal, Name, _),
    memberchk(Name, [ instantiation_error, type_error, domain_error, existence_error,
                      permission_error, representation_error, evaluation_error,
                      resource_error, syntax_error, uninstantiation_error ]).


                 /*******************************
                 *          THE NATIVE          *
                 *******************************/

%   native_formal(-Key, -File) enumerates the formal terms the Rust
%   sources raise: a term! with a literal name, or the name given to one
%   of the helpers that build them (a domain: or kind: field, a domain
%   argument of read_numbers, read_count or raise_domain_message).

native_formal(Key, File) :-
    native_file(File),
    read_file_to_string(File, Text, []),
    split_string(Text, "\n", "", Lines),
    member(Line, Lines),
    line_formal(Line, Key).

native_file(File) :-
    library_root(Root),
    directory_file_path(Root, '../native', Native),
    member(Crate, ['prolog/src', 'core/src']),
    directory_file_path(Native, Crate, Dir),
    directory_member(Dir, File, [extensions([rs]), recursive(true)]).

line_formal(Line, domain_error(Name)) :-
    after(Line, "domain: \"", Name).
line_formal(Line, existence_error(Name)) :-
    after(Line, "kind: \"", Name).
line_formal(Line, domain_error(Name)) :-
    member(Helper, ["read_numbers(", "read_count(", "raise_domain_message("]),
    sub_string(Line, _, _, 0, Call),
    sub_string(Call, 0, _, _, Helper),
    !,
    after(Call, "\"", Name).
line_formal(Line, Key) :-
    member(Kind, [domain_error, type_error, existence_error]),
    atom_concat(Kind, '(', Open),
    after(Line, Open, Name),
    Key =.. [Kind, Name].
line_formal(Line, permission_error(Action, Type)) :-
    after(Line, "permission_error(", Action),
    format(string(Open), "permission_error(~w, ", [Action]),
    after(Line, Open, Type).

%   after(+Line, +Prefix, -Name): Prefix occurs in Line followed by a
%   name in lower case, the first word of a literal name.

after(Line, Prefix, Name) :-
    sub_string(Line, Before, Length, _, Prefix),
    Start is Before + Length,
    sub_string(Line, Start, _, 0, Rest),
    string_codes(Rest, Codes),
    Codes = [First|_],
    code_type(First, lower),
    identifier(Codes, NameCodes),
    atom_codes(Name, NameCodes).

identifier([C|Cs], [C|Is]) :-
    code_type(C, csym),
    !,
    identifier(Cs, Is).
identifier(_, []).


                 /*******************************
                 *           THE DOCS           *
                 *******************************/

errors_doc(File) :-
    library_root(Root),
    directory_file_path(Root, '../docs/errors.md', File).

%   documented_formal(-Key, -Cell) enumerates the first cells of the
%   table rows after the heading "Formal terms by name".

documented_formal(Key, Cell) :-
    errors_doc(File),
    read_file_to_string(File, Text, []),
    sub_string(Text, Heading, _, _, "\n## Formal terms by name"),
    sub_string(Text, Heading, _, 0, Tables),
    split_string(Tables, "\n", "", Lines),
    member(Line, Lines),
    sub_string(Line, 0, _, _, "| `"),
    split_string(Line, "|", " ", [_, Quoted|_]),
    split_string(Quoted, "", "`", [Cell]),
    term_string(Formal, Cell),
    (   iso_key(Formal, Key0)
    ->  true
    ;   compound_name_arity(Formal, Name, Arity),
        Key0 = own(Name/Arity)
    ),
    Key = Key0.

%   The exceptions that are not error/2 terms are documented by their
%   names, in the text of the chapter.

library_exception(Name, File) :-
    library_files(Files),
    library_operators(Ops),
    member(File, Files),
    file_terms(File, Ops, Terms),
    member(Term, Terms),
    sub_term(throw(Ball), Term),
    nonvar(Ball),
    Ball \= error(_, _),
    functor(Ball, Name, _).

%   undocumented(:Raised, -Missing): the Key-File pairs of call(Raised,
%   Key, Path) that docs/errors.md does not name.
undocumented(Raised, Missing) :-
    findall(Key-File,
            ( call(Raised, Key, Path),
              \+ documented_formal(Key, _),
              file_base_name(Path, File)
            ),
            Missing0),
    sort(Missing0, Missing).

:- begin_tests(errors).

test(library_formals_documented, Missing == []) :-
    undocumented(library_formal, Missing).

test(native_formals_documented, Missing == []) :-
    undocumented(native_formal, Missing).

test(documented_formals_raised, Stale == []) :-
    findall(Cell,
            ( documented_formal(Key, Cell),
              \+ library_formal(Key, _),
              \+ native_formal(Key, _)
            ),
            Stale).

test(exceptions_documented, Missing == []) :-
    errors_doc(Doc),
    read_file_to_string(Doc, Text, []),
    findall(Name,
            ( library_exception(Name, _),
              format(string(Quoted), "`~w", [Name]),
              \+ sub_string(Text, _, _, _, Quoted)
            ),
            Missing0),
    sort(Missing0, Missing).

:- end_tests(errors).
