/*  A bounded fuzz run of the readers and of the cell's command path from
    Prolog: random texts, made of pieces of valid input, figures at the
    edges and random characters, must read as a problem or raise an ISO
    error; the process must survive them all.

    PROLOOP_FUZZ_CASES sets the number of cases per test (default 200);
    `make fuzz` runs many more.  The random seed is fixed, so a failure
    repeats.
*/
:- module(test_fuzz, []).
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(random)).
:- use_module(library(proloop/task_graph)).
:- use_module(library(proloop/cell)).

cases(N) :-
    (   getenv('PROLOOP_FUZZ_CASES', Text),
        catch(atom_number(Text, N0), _, fail),
        integer(N0), N0 > 0
    ->  N = N0
    ;   N = 200
    ).

%   fragment(+Kind, -Codes): one piece of a random input.
fragment(stg, Codes) :-
    random_member(Piece,
                  [ "  4\n", "   0   0   0\n", "   1   3   1   0\n", "   2   2   1   1\n",
                    "   3   0   2   1   2\n", "   5   1\n", "#", " ", "\n", "0x10", "0'a",
                    "1_000", "+5", "-1", "99999999999999999999999", "1.5", "abc" ]),
    string_codes(Piece, Codes).
fragment(schedule_in, Codes) :-
    random_member(Piece,
                  [ "[a/4, b/3, c/2].\n", "[[c/2, b/3]].\n", "[].\n", "2.\n", "100.\n",
                    "[3/3, 0/5].\n", "(a, c)\n", "(b, a).\n", "%", " ", "\n", "(", ")",
                    "[", "]", ".", "a/ -1", "0'", "\"", "'", "1.0e309", "f(X)" ]),
    string_codes(Piece, Codes).
fragment(_, Codes) :-
    random_between(1, 6, Length),
    length(Codes, Length),
    maplist(random_code, Codes).

random_code(Code) :-
    random_member(Range, [0-31, 32-126, 127-255, 0x100-0x2FFF]),
    Range = Low-High,
    random_between(Low, High, Code).

random_text(Kind, Text) :-
    random_between(0, 12, Count),
    length(Pieces, Count),
    maplist(random_piece(Kind), Pieces),
    append(Pieces, Codes),
    string_codes(Text, Codes).

random_piece(Kind, Codes) :-
    (   maybe(0.8)
    ->  fragment(Kind, Codes)
    ;   fragment(random, Codes)
    ).

%   The outcome of reading Text with Read: a problem or an ISO error term
%   of a kind a reader may raise.
reads_or_refuses(Text, Read) :-
    tmp_file_stream(utf8, File, Out),
    format(Out, "~s", [Text]),
    close(Out),
    call_cleanup(catch(( call(Read, File, Problem)
                       ->  Outcome = read(Problem)
                       ;   Outcome = failed ),
                       Error, Outcome = raised(Error)),
                 delete_file(File)),
    acceptable(Outcome, Text).

acceptable(read(problem(Tasks, Precedences)), _) :-
    is_list(Tasks), is_list(Precedences),
    forall(member(T, Tasks), ( T = task(_, Time), integer(Time), Time >= 0 )),
    !.
acceptable(raised(error(Formal, _)), _) :-
    nonvar(Formal),
    functor(Formal, Name, _),
    memberchk(Name, [syntax_error, domain_error, type_error, representation_error,
                     existence_error]),
    !.
acceptable(Outcome, Text) :-
    format(user_error, "~nUnexpected outcome ~q~nfor ~q~n", [Outcome, Text]),
    fail.

read_schedule(File, Problem) :-
    read_schedule_in(File, Problem, _).

:- begin_tests(fuzz).

test(stg_reader) :-
    cases(N),
    set_random(seed(1997)),
    forall(between(1, N, _),
           ( random_text(stg, Text),
             assertion(reads_or_refuses(Text, read_stg)) )).

test(schedule_in_reader) :-
    cases(N),
    set_random(seed(1998)),
    forall(between(1, N, _),
           ( random_text(schedule_in, Text),
             assertion(reads_or_refuses(Text, read_schedule)) )).

%   Random command texts through the foreign interface: each gets a reply
%   string, and the arm stays in a known error state.
test(cell_commands) :-
    cases(N),
    set_random(seed(1999)),
    setup_call_cleanup(
        cell_open(default, Cell, []),
        forall(between(1, N, _),
               ( random_command(Command),
                 cell_command(Cell, arm1, Command, Reply),
                 assertion(string(Reply)),
                 cell_command(Cell, arm1, "ER", State),
                 assertion(memberchk(State, ["0", "1", "2"])),
                 cell_command(Cell, arm1, "RS", _) )),
        cell_close(Cell)).

:- end_tests(fuzz).

random_command(Command) :-
    random_member(Mnemonic, ["MP ", "MJ ", "PD 1,", "SP ", "TI ", "DW ", "WH", "XX", ""]),
    random_between(0, 5, Count),
    length(Arguments, Count),
    maplist(random_argument, Arguments),
    atomic_list_concat(Arguments, ',', Tail),
    (   maybe(0.1)
    ->  random_text(random, Junk)
    ;   Junk = ""
    ),
    string_concat(Mnemonic, Tail, Command0),
    string_concat(Command0, Junk, Command).

random_argument(Argument) :-
    random_member(Argument0, [0, 1, -90, 250.5, 1.0e308, nan, 1.0e-300, "", x, 99999]),
    (   Argument0 == 1
    ->  random_between(-700, 700, Argument)
    ;   Argument = Argument0
    ).
