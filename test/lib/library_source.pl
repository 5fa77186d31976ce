:- module(library_source,
          [ library_root/1,             % -Directory
            library_files/1,            % -Files
            library_operators/1,        % -Ops
            file_terms/3                % +File, +Ops, -Terms
          ]).
:- use_module(library(lists)).
:- use_module(library(filesex), [directory_member/3, directory_file_path/3]).

/** <module> The source terms of the library under prolog/

Tests that check the library as it is written read its files instead of
loading them: the terms are those of the files, not those of a program
that loading them has changed.
*/

:- dynamic root/1.

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, '../../prolog', Prolog0),
   absolute_file_name(Prolog0, Prolog, [file_type(directory)]),
   retractall(root(_)),
   assertz(root(Prolog)).

%!  library_root(-Directory) is det.
%
%   Directory is the absolute path of the checkout's prolog/.

library_root(Root) :-
    root(Root).

%!  library_files(-Files) is det.
%
%   Files are the absolute paths of every .pl file under prolog/, sorted.

library_files(Files) :-
    library_root(Root),
    findall(File, directory_member(Root, File, [extensions([pl]), recursive(true)]),
            Files0),
    sort(Files0, Files).

%!  library_operators(-Ops) is det.
%
%   Ops are the op/3 terms the modules of the library export: the terms
%   of other modules are read with them, as the files that import them
%   are loaded with them.

library_operators(Ops) :-
    library_files(Files),
    findall(Op, ( member(File, Files), module_op(File, Op) ), Ops).

module_op(File, op(P, T, N)) :-
    setup_call_cleanup(open(File, read, In),
                       read_term(In, Term, []),
                       close(In)),
    Term = (:- module(_, Exports)),
    member(op(P, T, N), Exports).

%!  file_terms(+File, +Ops, -Terms) is det.
%
%   Terms are the terms of File, read with the operators Ops and those
%   the file declares with op/3 directives.

file_terms(File, Ops, Terms) :-
    Scratch = library_source_reading,
    forall(member(op(P, T, N), Ops), op(P, T, Scratch:N)),
    setup_call_cleanup(open(File, read, In),
                       read_all(In, Scratch, Terms),
                       close(In)).

read_all(In, Scratch, Terms) :-
    read_term(In, Term, [module(Scratch)]),
    (   Term == end_of_file
    ->  Terms = []
    ;   (   Term = (:- op(P, T, N))
        ->  op(P, T, Scratch:N)
        ;   true
        ),
        Terms = [Term|Rest],
        read_all(In, Scratch, Rest)
    ).
