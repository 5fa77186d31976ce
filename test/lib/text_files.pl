:- module(text_files, [with_lines_file/3]).
:- use_module(library(lists)).

/** <module> Temporary text files for tests
*/

:- meta_predicate with_lines_file(+, -, 0).

%!  with_lines_file(+Lines, -Path, :Goal) is semidet.
%
%   Runs Goal with Path naming a temporary file that holds Lines, one per
%   line, and deletes the file however Goal ends.

with_lines_file(Lines, Path, Goal) :-
    setup_call_cleanup(
        ( tmp_file_stream(text, Path, Out),
          forall(member(L, Lines), format(Out, "~w~n", [L])),
          close(Out) ),
        Goal,
        delete_file(Path)).
