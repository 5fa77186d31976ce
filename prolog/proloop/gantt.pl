:- module(proloop_gantt,
          [ gantt/1,                    % +Schedule
            gantt/2,                    % +Schedule, +Options
            gantt_svg/2,                % +Schedule, +File
            gantt_svg/3,                % +Schedule, +File, +Options
            write_allocation/2,         % +Schedule, +File
            read_allocation/2,          % +File, -Allocation
            check_allocation/3          % +Problem, +Allocation, -Schedule
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(filesex)).
:- use_module(library(lists)).
:- use_module(library(option)).
:- use_module(library(pairs)).
:- use_module(library(proloop/task_graph)).
:- use_module(library(proloop/schedule)).
:- use_module(library(proloop/svg)).

/** <module> Gantt charts and allocation files

Shows a schedule(Length, LowerBound, Status, Slots) of
library(proloop/schedule) as a Gantt chart on the terminal (gantt/1, or
gantt/2 with style(book) for the chart of the book's scheduling program)
or as SVG (gantt_svg/2), and writes and reads the allocation of tasks to
processors as at(Task, Processor) facts, the book's allocate.pro.

An allocation file is also how a user schedules by hand: write at/2
facts, one per task, listing each processor's tasks in the order it is to
run them, and check_allocation/3 validates them and computes the
schedule they give.  Every task starts as soon as its processor has
finished the task before it and all its predecessors have finished.

Every predicate here checks the schedule it is given as schedule/4 of
library(proloop/schedule) describes it: Length and LowerBound
non-negative integers, Status `optimal` or `feasible`, and every slot
slot(Task, Processor, Start, End) with a ground task, a processor from 1
to max_processors/1 and 0 =< Start =< End =< Length, no two slots of a
processor overlapping.  Anything else raises a type, instantiation or
domain error; a chart is never drawn from a schedule it would
misrepresent.  The cost of a chart depends on its width and its slots,
not on the length of the schedule, so schedules of any length chart.
*/

%!  gantt(+Schedule) is det.
%!  gantt(+Schedule, +Options) is det.
%
%   Prints Schedule as a Gantt chart on current_output.  Option
%   style(Style) chooses the chart: `default` or `book`.
%
%   The default chart has a header with length, lower bound and status,
%   one row per processor with the task names in their time slots, dots
%   for idle time and the idle total at the end of the row, and a time
%   ruler below.  It is scaled to the terminal width, or to
%   width(Columns) when given, Columns from 1 to 1000 (a chart has at
%   least 10 columns of time).  It has a row for every processor a task
%   uses, or processors(N) rows when given (a schedule may leave
%   processors unused), N at most max_processors/1.  Rows are labelled
%   P1, P2, ... or by the names of row_names(Names), one per processor
%   (the robots a planner allocated the tasks to, for instance).  A
%   schedule without tasks prints the header and a line saying so.
%
%   style(book) prints the chart of the book's scheduling program
%   (App. A): each processor's tasks and idle times as text, then under
%   a `Processors` axis three lines per processor, from processor 1 down
%   (the names that do not fit into their bars, the bars, a time ruler
%   with `#` where a bar ends), and the time labels.  Its axis is 68
%   columns: up to 34 time units a unit takes two columns, up to 67 one.
%   It honours processors(N) and ignores the other options.  A schedule
%   on more than 4 processors or of 68 time units or more does not fit
%   the book's layout; that is not an error of the schedule, so it
%   prints a warning and the text part only, as the listing does.

gantt(Schedule) :-
    gantt(Schedule, []).

gantt(Schedule, Options) :-
    must_be(list, Options),
    option(style(Style), Options, default),
    must_be(atom, Style),
    (   memberchk(Style, [default, book])
    ->  true
    ;   domain_error(gantt_style, Style)
    ),
    schedule_parts(Schedule, Length, Lower, Status, Slots, Processors, Options),
    (   Style == book
    ->  book_chart(Length, Slots, Processors)
    ;   default_chart(Length, Lower, Status, Slots, Processors, Options)
    ).

default_chart(Length, Lower, Status, Slots, Processors, Options) :-
    (   option(width(Width), Options)
    ->  must_be_width(Width)
    ;   terminal_width(Width)
    ),
    plural(Processors, Plural),
    format("Length ~w (~w, lower bound ~w) on ~d processor~a~n",
           [Length, Status, Lower, Processors, Plural]),
    (   Slots == []
    ->  format("No tasks: the schedule is empty.~n")
    ;   row_labels(Options, Processors, Labels, LabelWidth),
        Column is max(5, LabelWidth + 1),
        RowWidth is max(10, Width - Column - 11),
        Scale = scale(RowWidth, max(1, Length)),
        forall(nth1(P, Labels, Label),
               processor_row(P, Label, Column, Slots, Length, Scale, RowWidth)),
        ruler(Column, Length, Scale, RowWidth)
    ).

plural(1, '') :- !.
plural(_, s).

max_width(1000).

must_be_width(Width) :-
    must_be(positive_integer, Width),
    max_width(Max),
    (   Width =< Max
    ->  true
    ;   domain_error(between(1, Max), Width)
    ).

terminal_width(Width) :-
    max_width(Max),
    (   catch(tty_size(_, Columns), _, fail)
    ->  Width is min(Columns, Max)
    ;   Width = 80
    ).

%   column(+Scale, +Time, -Column): the column of Time on a row of
%   Width columns for a schedule of Length, in integer arithmetic, exact
%   for lengths of any size.

column(scale(Width, Length), Time, Column) :-
    Column is Time * Width // Length.

schedule_parts(Schedule, Length, Lower, Status, Slots, Processors, Options) :-
    must_be(nonvar, Schedule),
    (   Schedule = schedule(Length, Lower, Status, Slots)
    ->  true
    ;   type_error(schedule, Schedule)
    ),
    must_be(nonneg, Length),
    must_be(nonneg, Lower),
    must_be(atom, Status),
    (   memberchk(Status, [optimal, feasible])
    ->  true
    ;   domain_error(schedule_status, Status)
    ),
    must_be(list, Slots),
    maplist(must_be_slot(Length), Slots),
    no_overlap(Slots),
    foldl(max_processor, Slots, 0, Used),
    (   option(processors(Processors), Options)
    ->  must_be_processors(Processors),
        (   Processors >= Used
        ->  true
        ;   domain_error(processors_at_least(Used), Processors)
        )
    ;   Processors = Used
    ).

must_be_slot(Length, Slot) :-
    must_be(nonvar, Slot),
    (   Slot = slot(Task, Processor, Start, End)
    ->  true
    ;   type_error(slot, Slot)
    ),
    must_be(ground, Task),
    must_be(integer, Processor),
    must_be(integer, Start),
    must_be(integer, End),
    max_processors(Max),
    (   between(1, Max, Processor),
        0 =< Start, Start =< End, End =< Length
    ->  true
    ;   domain_error(slot, Slot)
    ).

%   Slots of one processor overlap when one starts before another ends;
%   a slot of a zero-time task overlaps nothing.

no_overlap(Slots) :-
    findall(P-(Start-Slot),
            ( member(Slot, Slots), Slot = slot(_, P, Start, End), End > Start ),
            Keyed0),
    msort(Keyed0, Keyed),
    (   append(_, [P-(_-Slot1), P-(Start2-Slot2)|_], Keyed),
        arg(4, Slot1, End1),
        Start2 < End1
    ->  domain_error(disjoint_slots, [Slot1, Slot2])
    ;   true
    ).

max_processor(slot(_, P, _, _), M0, M) :-
    M is max(M0, P).

%   row_labels(+Options, +Processors, -Labels, -Width): the label of
%   each row and the length of the longest.
row_labels(Options, Processors, Labels, Width) :-
    (   option(row_names(Names), Options)
    ->  must_be(list, Names),
        length(Names, Count),
        (   Count >= Processors
        ->  length(Labels0, Processors),
            append(Labels0, _, Names),
            maplist(format_atom('~w'), Labels0, Labels)
        ;   domain_error(row_names_for(Processors), Names)
        )
    ;   numlist(1, Processors, Numbers),
        maplist(format_atom('P~w'), Numbers, Labels)
    ),
    foldl(longer, Labels, 0, Width).

format_atom(Format, Argument, Atom) :-
    format(atom(Atom), Format, [Argument]).

longer(Atom, W0, W) :-
    atom_length(Atom, L),
    W is max(W0, L).

%   A row is a list of characters, idle ('.') by default; each slot
%   writes '|' and then its name; a name that does not fit is cut and
%   ends in '~', so that it does not read as another task.  A slot too
%   short to show at the scale still gets one column.

processor_row(P, Label, Column, Slots, Length, Scale, Width) :-
    length(Row0, Width),
    maplist(=(0'.), Row0),
    Row1 =.. [row|Row0],
    include(on_processor(P), Slots, Mine),
    forall(member(slot(Name, _, Start, End), Mine),
           paint_slot(Row1, Width, Scale, Name, Start, End)),
    Row1 =.. [_|Codes],
    foldl(busy_time, Mine, 0, Busy),
    Idle is Length - Busy,
    format("~w~t~*|~s| idle ~w~n", [Label, Column, Codes, Idle]).

on_processor(P, slot(_, P, _, _)).

paint_slot(Row, Width, Scale, Name, Start, End) :-
    column(Scale, Start, S),
    column(Scale, End, E),
    C0 is min(Width - 1, S),
    C1 is max(C0 + 1, min(Width, E)),
    format(codes(NameCodes), "~w", [Name]),
    Cells is C1 - C0,
    label_codes(Cells, NameCodes, Label),
    foldl(paint_cell(Row), Label, C0, _).

label_codes(Cells, Name, Label) :-
    (   Cells =:= 1
    ->  Label = [0'|]
    ;   Room is Cells - 1,
        length(Name, L),
        (   L =< Room
        ->  Pad is Room - L,
            length(Spaces, Pad),
            maplist(=(0' ), Spaces),
            append([0'||Name], Spaces, Label)
        ;   Keep is Room - 1,
            length(Shown, Keep),
            append(Shown, _, Name),
            append([0'||Shown], [0'~], Label)
        )
    ).

paint_cell(Row, Code, C, C1) :-
    I is C + 1,
    nb_setarg(I, Row, Code),
    C1 is C + 1.

busy_time(slot(_, _, Start, End), B0, B) :-
    B is B0 + End - Start.

%   Ticks at a round step (1, 2 or 5 times a power of ten) leaving room
%   for the labels.

ruler(Column, Length, Scale, Width) :-
    tick_step(Length, Width, Step),
    ticks(Length, Step, Ticks0),
    (   last(Ticks0, Length)
    ->  Ticks = Ticks0
    ;   append(Ticks0, [Length], Ticks)
    ),
    length(Line0, Width),
    maplist(=(0'-), Line0),
    Line =.. [line|Line0],
    length(Labels0, Width),
    maplist(=(0' ), Labels0),
    Labels =.. [labels|Labels0],
    foldl(place_tick(Line, Labels, Scale, Width), Ticks, -1, _),
    Line =.. [_|LineCodes],
    Labels =.. [_|LabelCodes],
    format("~t~*|~s~n", [Column, LineCodes]),
    format("~t~*|~s~n", [Column, LabelCodes]).

%   tick_step(+Length, +Width, -Step): the least round step that puts at
%   most one tick in 8 columns, or in two more than the digits of Length
%   when these are more, found in integers, as the logarithm of a length
%   beyond the range of floats cannot be taken.

tick_step(Length, Width, Step) :-
    format(codes(Digits), "~d", [Length]),
    length(Digits, LabelWidth),
    MaxTicks is max(1, Width // max(8, LabelWidth + 2)),
    between(0, inf, E),
    member(M, [1, 2, 5]),
    Step is M * 10^E,
    Step * MaxTicks >= Length,
    !.

%   The multiples of Step up to Length, enumerated by multiple so that a
%   long schedule costs no more than a short one.

ticks(Length, Step, Ticks) :-
    Last is Length // Step,
    findall(T, ( between(0, Last, K), T is K * Step ), Ticks).

place_tick(Line, Labels, Scale, Width, T, Free, Next) :-
    column(Scale, T, TC),
    C is min(Width - 1, TC),
    I is C + 1,
    nb_setarg(I, Line, 0'+),
    format(codes(Text), "~w", [T]),
    length(Text, L),
    Begin is min(C, Width - L),
    (   Begin > Free, Begin >= 0
    ->  foldl(paint_cell(Labels), Text, Begin, _),
        Next is Begin + L
    ;   Next = Free
    ).


                 /*******************************
                 *        THE BOOK'S CHART      *
                 *******************************/

%   The listing draws at most 4 processors, and a time axis of 68
%   columns: two per time unit for schedules up to 34 long, one for
%   schedules up to 67 long.

book_max_processors(4).
book_axis(68).

book_chart(Length, Slots, Processors) :-
    book_max_processors(MaxP),
    book_axis(Axis),
    (   Processors > MaxP
    ->  print_message(warning, proloop_gantt(book_chart(processors(Processors)))),
        book_listing(Length, Slots, Processors)
    ;   Length >= Axis
    ->  print_message(warning, proloop_gantt(book_chart(length(Length)))),
        book_listing(Length, Slots, Processors)
    ;   (   2 * Length =< Axis
        ->  Unit = 2
        ;   Unit = 1
        ),
        book_listing(Length, Slots, Processors),
        format("~nProcessors~n^~n"),
        forall(between(1, Processors, P),
               book_rows(Slots, P, Unit, Axis)),
        book_labels(Unit, Axis)
    ).

%   The text part: every processor's tasks and the idle times between
%   them, in time order.

book_listing(Length, Slots, Processors) :-
    forall(between(1, Processors, P),
           ( processor_slots(Slots, P, Mine),
             include(positive_slot, Mine, Busy),
             busy_segments(Busy, 0, Segments),
             findall(S-E-Name,
                     (   member(seg(Item, S, E), Segments),
                         item_name(Item, Name)
                     ;   member(slot(Name, _, S, E), Mine), E =:= S
                     ),
                     Keyed0),
             keysort(Keyed0, Keyed),
             findall(Text,
                     ( member(S-E-Name, Keyed),
                       format(atom(Text), '~w ~w-~w', [Name, S, E]) ),
                     Texts),
             (   Texts == []
             ->  format("Processor ~d: no tasks~n", [P])
             ;   atomic_list_concat(Texts, ', ', Line),
                 format("Processor ~d: ~w~n", [P, Line])
             ) )),
    format("Schedule length ~w~n", [Length]).

item_name(task(Name), Name).
item_name(idle, idle).

processor_slots(Slots, P, Mine) :-
    findall(S-E-Slot, ( member(Slot, Slots), Slot = slot(_, P, S, E) ), Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Mine).

positive_slot(slot(_, _, S, E)) :-
    E > S.

%   busy_segments(+Busy, +T, -Segments): the tasks of positive time of
%   one processor as seg(task(Name), Start, End), with a seg(idle,
%   Start, End) for every gap before one.

busy_segments([], _, []).
busy_segments([slot(Name, _, S, E)|Busy], T, Segments) :-
    (   S > T
    ->  Segments = [seg(idle, T, S), seg(task(Name), S, E)|More]
    ;   Segments = [seg(task(Name), S, E)|More]
    ),
    busy_segments(Busy, E, More).

%   book_rows(+Slots, +P, +Unit, +Axis): the three lines of processor P.
%   A bar is `|` and Unit*Time-1 columns of `-` (a task, its name in the
%   middle when it fits) or of spaces (idle time); a name that does not
%   fit, and that of a task of no time, goes on the line above at the
%   start of its bar, at least one column after the name before it.

book_rows(Slots, P, Unit, Axis) :-
    processor_slots(Slots, P, Mine),
    include(positive_slot, Mine, Busy),
    busy_segments(Busy, 0, Segments),
    findall(Col-Name,
            ( member(slot(N, _, S, E), Mine),
              format(codes(Name), "~w", [N]),
              length(Name, L),
              L > Unit * (E - S) - 1,
              Col is max(1, Unit * S) ),
            Outside),
    outside_names(Outside, 1, 1, Text),
    format("|~s~n", [Text]),
    foldl(bar(Unit), Segments, Bar, [0'|]),
    format("~s~n", [Bar]),
    findall(C, ( member(seg(_, _, E), Segments), C is Unit * E ), Ends),
    numlist(1, Axis, Cols),
    maplist(ruler_code(Ends), Cols, Ruler),
    format("|~s> t~n", [Ruler]).

%   outside_names(+ColNames, +Column, +Free, -Codes): Column is where
%   the line has got to, Free the first column the next name may take.

outside_names([], _, _, []).
outside_names([Col-Name|More], Column, Free, Codes) :-
    Start is max(Col, Free),
    Pad is Start - Column,
    fill(Pad, 0' , Codes, Codes1),
    append(Name, Codes2, Codes1),
    length(Name, L),
    Column1 is Start + L,
    Free1 is Column1 + 1,
    outside_names(More, Column1, Free1, Codes2).

bar(Unit, seg(Item, S, E), [0'||Codes0], Codes) :-
    Width is Unit * (E - S) - 1,
    (   Item = task(Name)
    ->  format(codes(NameCodes), "~w", [Name]),
        length(NameCodes, L),
        (   L =< Width
        ->  Before is (Width - L) // 2,
            After is Width - L - Before,
            fill(Before, 0'-, Codes0, Codes1),
            append(NameCodes, Codes2, Codes1),
            fill(After, 0'-, Codes2, Codes)
        ;   fill(Width, 0'-, Codes0, Codes)
        )
    ;   fill(Width, 0' , Codes0, Codes)
    ).

fill(N, Code, Codes0, Codes) :-
    length(Fill, N),
    maplist(=(Code), Fill),
    append(Fill, Codes, Codes0).

ruler_code(Ends, Col, Code) :-
    (   memberchk(Col, Ends)
    ->  Code = 0'#
    ;   Code = 0'-
    ).

%   A label every 4 columns, right-aligned on its column: 2, 4, ... 34
%   at two columns a unit, 4, 8, ... 68 at one.

book_labels(Unit, Axis) :-
    Step is 4 // Unit,
    Last is Axis // Unit,
    findall(T, ( between(1, Last, T), T mod Step =:= 0 ), Times),
    book_label_codes(Times, Unit, 0, Codes),
    format("~s~n", [Codes]).

book_label_codes([], _, _, []).
book_label_codes([T|Times], Unit, Column, Codes) :-
    format(codes(Label), "~d", [T]),
    length(Label, L),
    Column1 is Unit * T + 1,
    Pad is Column1 - Column - L,
    fill(Pad, 0' , Codes, Codes1),
    append(Label, Codes2, Codes1),
    book_label_codes(Times, Unit, Column1, Codes2).


                 /*******************************
                 *              SVG             *
                 *******************************/

%!  gantt_svg(+Schedule, +File) is det.
%!  gantt_svg(+Schedule, +File, +Options) is det.
%
%   Writes Schedule as an SVG Gantt chart to File, creating its
%   directory when needed: one row per processor, a box per task with its
%   name, hatched idle time, a time axis with round ticks, and a title
%   with length, lower bound and status.  Options processors(N) and
%   row_names(Names) as for gantt/2.

gantt_svg(Schedule, File) :-
    gantt_svg(Schedule, File, []).

gantt_svg(Schedule, File, Options) :-
    must_be(list, Options),
    schedule_parts(Schedule, Length, Lower, Status, Slots, Processors, Options),
    must_be(atomic, File),
    chart_geometry(Top, RowH, ChartW),
    (   Slots == []
    ->  Left = 60, Height = 70, Labels = []
    ;   row_labels(Options, Processors, Labels, LabelWidth),
        Left is max(60, 20 + 7 * LabelWidth),
        Height is Top + Processors * RowH + 50
    ),
    Width is Left + ChartW + 20,
    svg_file(File, [width=Width, height=Height, 'font-family'='sans-serif', 'font-size'=12],
             write_svg(Left, Labels, Length, Lower, Status, Slots, Processors)).

%   chart_geometry(-Top, -RowHeight, -Width): where the rows of an SVG
%   chart start, how high each is and how wide the time axis is, in
%   pixels.

chart_geometry(40, 36, 900).

write_svg(Left, _, Length, Lower, Status, [], Processors, Out) :-
    !,
    svg_title(Out, Left, Length, Lower, Status, Processors),
    svg_element(Out, text, [x=Left, y=50], ['No tasks: the schedule is empty.']).
write_svg(Left, Labels, Length, Lower, Status, Slots, Processors, Out) :-
    chart_geometry(Top, RowH, ChartW),
    Scale = scale(ChartW, max(1, Length)),
    svg_title(Out, Left, Length, Lower, Status, Processors),
    forall(nth1(P, Labels, Label),
           svg_row(Out, P, Label, Slots, Left, Top, RowH, Scale, Length)),
    AxisY is Top + Processors * RowH + 5,
    svg_axis(Out, Length, Left, AxisY, Scale, ChartW).

%   svg_title(+Out, +Left, +Length, +Lower, +Status, +Processors): the
%   hatching of idle time, and the title line.
svg_title(Out, Left, Length, Lower, Status, Processors) :-
    svg_element(Out, defs, [],
                [ element(pattern, [ id=idle, width=6, height=6,
                                     patternUnits=userSpaceOnUse,
                                     patternTransform='rotate(45)' ],
                          [ element(line, [ x1=0, y1=0, x2=0, y2=6, stroke='#ccc',
                                            'stroke-width'=2 ], []) ])
                ]),
    format(atom(Title), 'Length ~w (~w, lower bound ~w) on ~w processors',
           [Length, Status, Lower, Processors]),
    svg_element(Out, text, [x=Left, y=20, 'font-size'=14], [Title]).

%   svg_x(+Scale, +Time, -X): the distance of Time from the left of the
%   chart, a rational number, exact for lengths beyond the range of
%   floats.

svg_x(scale(ChartW, Length), Time, X) :-
    X is Time * ChartW rdiv Length.

svg_row(Out, P, Label, Slots, Left, Top, RowH, Scale, Length) :-
    Y is Top + (P - 1) * RowH,
    BoxH is RowH - 6,
    TextY is Y + RowH / 2 + 4,
    svg_x(Scale, Length, RowW),
    svg_element(Out, text, [x=10, y=TextY], [Label]),
    svg_element(Out, rect, [ x=Left, y=Y, width=RowW, height=BoxH, fill='url(#idle)',
                             stroke='#999' ]),
    forall(member(slot(Name, P, Start, End), Slots),
           svg_slot(Out, Name, Start, End, Left, Y, BoxH, Scale)).

svg_slot(Out, Name, Start, End, Left, Y, BoxH, Scale) :-
    svg_x(Scale, Start, X0),
    X is Left + X0,
    Time is End - Start,
    svg_x(Scale, Time, W),
    term_hash(Name, Hash),
    Hue is Hash mod 360,
    format(atom(Label), '~w', [Name]),
    format(atom(Fill), 'hsl(~w,60%,75%)', [Hue]),
    format(atom(Tip), '~w: ~w-~w', [Label, Start, End]),
    svg_element(Out, rect, [x=X, y=Y, width=W, height=BoxH, fill=Fill, stroke='#333'],
                [element(title, [], [Tip])]),
    atom_length(Label, L),
    (   W >= L * 7 + 2
    ->  TX is X + W rdiv 2,
        TY is Y + BoxH / 2 + 4,
        svg_element(Out, text, [x=TX, y=TY, 'text-anchor'=middle], [Label])
    ;   true
    ).

svg_axis(Out, Length, Left, Y, Scale, ChartW) :-
    X1 is Left + ChartW,
    svg_element(Out, line, [x1=Left, y1=Y, x2=X1, y2=Y, stroke='#000']),
    tick_step(Length, 100, Step),
    ticks(Length, Step, Ticks),
    forall(member(T, Ticks),
           ( svg_x(Scale, T, X0),
             X is Left + X0,
             Y2 is Y + 5, TY is Y + 18,
             svg_element(Out, line, [x1=X, y1=Y, x2=X, y2=Y2, stroke='#000']),
             svg_element(Out, text, [x=X, y=TY, 'text-anchor'=middle], [T]) )).


                 /*******************************
                 *          ALLOCATIONS         *
                 *******************************/

%!  write_allocation(+Schedule, +File) is det.
%
%   Writes the allocation of Schedule to File as at(Task, Processor)
%   facts, processor by processor and on each processor in start order
%   (the order check_allocation/3 runs them in), each with its time slot
%   as a comment.  Creates the directory of File when needed.

write_allocation(Schedule, File) :-
    schedule_parts(Schedule, Length, _, Status, Slots, Processors, []),
    must_be(atomic, File),
    file_directory_name(File, Dir),
    make_directory_path(Dir),
    setup_call_cleanup(
        open(File, write, Out, [encoding(utf8)]),
        ( length(Slots, Count),
          format(Out, "% Allocation of ~d tasks to ~d processors, length ~w (~w).~n",
                 [Count, Processors, Length, Status]),
          forall(member(slot(Name, P, Start, End), Slots),
                 format(Out, "at(~q, ~d).~t~30|% ~w-~w~n", [Name, P, Start, End]))
        ),
        close(Out)).

%!  read_allocation(+File, -Allocation) is det.
%
%   Reads the at(Task, Processor) facts of File into the list
%   Allocation, in file order.  The file is read as UTF-8, the encoding
%   write_allocation/2 writes.  A term that is not at/2 with a ground
%   task and an integer processor from 1 to max_processors/1 raises a
%   syntax error naming the file and line.

read_allocation(File, Allocation) :-
    must_be(atomic, File),
    absolute_file_name(File, Path, [access(read)]),
    setup_call_cleanup(
        open(Path, read, In, [encoding(utf8)]),
        read_at_facts(In, Path, Allocation),
        close(In)).

read_at_facts(In, Path, Facts) :-
    read_term(In, Term, [term_position(Pos)]),
    (   Term == end_of_file
    ->  Facts = []
    ;   stream_position_data(line_count, Pos, Line),
        (   Term = at(Task, P), ground(Task), processor(P)
        ->  Facts = [at(Task, P)|Rest],
            read_at_facts(In, Path, Rest)
        ;   throw(error(syntax_error(allocation(Term)),
                        file(Path, Line, -1, 0)))
        )
    ).

%!  check_allocation(+Problem, +Allocation, -Schedule) is det.
%
%   Validates Allocation, a list of at(Task, Processor) terms as
%   read_allocation/2 returns, against Problem and computes the Schedule
%   it gives: each processor runs its tasks in the order of Allocation,
%   each task as soon as its processor is free and its predecessors have
%   finished.  The processors are those numbered in Allocation, and
%   Schedule's lower bound and status are for that many processors.
%
%   An empty Allocation of an empty Problem gives the empty schedule.
%
%   Errors: instantiation_error for an unbound term, task or processor,
%   existence_error(task, Task) for a task not in Problem,
%   permission_error(allocate, task, Task) for a task allocated twice,
%   existence_error(allocation, Task) for a task not allocated,
%   type_error(allocation, Term) for a term that is not at(Task,
%   Processor) with an integer processor from 1 to max_processors/1,
%   and domain_error(executable_allocation, Waits) when the processor
%   orders contradict the precedences; Waits lists waits(Task,
%   Processor, Predecessor) for every processor stuck at that point.

check_allocation(Problem, Allocation, Schedule) :-
    must_be(list, Allocation),
    problem_graph(Problem, Graph),
    maplist(allocation_entry(Graph), Allocation, Entries),
    pairs_keys(Entries, Tasks0),
    msort(Tasks0, Tasks),
    (   append(_, [I, I|_], Tasks)
    ->  graph_task(Graph, I, Name, _),
        permission_error(allocate, task, Name)
    ;   true
    ),
    (   graph_task(Graph, I, Name, _), \+ memberchk(I-_, Entries)
    ->  existence_error(allocation, Name)
    ;   true
    ),
    foldl(max_entry_processor, Entries, 0, Processors),
    findall(Queue,
            ( between(1, Processors, P), processor_queue(Entries, P, Queue) ),
            Queues),
    Graph = graph(N, _, _, _, _, _, _, _),
    functor(Finish, finish, N),
    run_queues(Queues, Graph, Finish, Starts),
    findall(slot(Name, P, S, E),
            ( member(s(P, S, E, I), Starts), graph_task(Graph, I, Name, _) ),
            Slots0),
    sort_slots(Slots0, Slots),
    foldl(slot_end, Slots, 0, Length),
    BoundProcessors is max(1, Processors),
    schedule_lower_bound(Problem, BoundProcessors, Bound),
    (   Length =< Bound
    ->  Status = optimal, Lower = Length
    ;   Status = feasible, Lower = Bound
    ),
    Schedule = schedule(Length, Lower, Status, Slots).

allocation_entry(Graph, Term, I-P) :-
    must_be(nonvar, Term),
    (   Term = at(Name, P)
    ->  true
    ;   type_error(allocation, Term)
    ),
    must_be(ground, Name),
    must_be(nonvar, P),
    (   processor(P)
    ->  true
    ;   type_error(allocation, Term)
    ),
    (   graph_task(Graph, I, Name, _)
    ->  true
    ;   existence_error(task, Name)
    ).

processor(P) :-
    integer(P),
    max_processors(Max),
    between(1, Max, P).

max_entry_processor(_-P, M0, M) :-
    M is max(M0, P).

processor_queue(Entries, P, q(P, 0, Tasks)) :-
    findall(I, member(I-P, Entries), Tasks).

%   Start the first waiting task of any processor whose predecessors
%   have all finished; when no processor can go on, the allocation
%   deadlocks.

run_queues(Queues, Graph, Finish, Starts) :-
    (   maplist(empty_queue, Queues)
    ->  Starts = []
    ;   select(q(P, Free, [I|Rest]), Queues, Others),
        Graph = graph(_, _, Times, Preds, _, _, _, _),
        arg(I, Preds, Ps),
        maplist(finished(Finish), Ps, Ends),
        !,
        max_list([Free|Ends], Start),
        arg(I, Times, D),
        End is Start + D,
        nb_setarg(I, Finish, End),
        Starts = [s(P, Start, End, I)|More],
        run_queues([q(P, End, Rest)|Others], Graph, Finish, More)
    ;   findall(waits(Name, P, PredName),
                ( member(q(P, _, [I|_]), Queues),
                  arg(4, Graph, Preds), arg(I, Preds, Ps),
                  once(( member(Pr, Ps), arg(Pr, Finish, E), var(E) )),
                  graph_task(Graph, I, Name, _),
                  graph_task(Graph, Pr, PredName, _) ),
                Waits),
        domain_error(executable_allocation, Waits)
    ).

empty_queue(q(_, _, [])).

finished(Finish, I, End) :-
    arg(I, Finish, End),
    nonvar(End).

%   sort_slots(+Slots0, -Slots): by processor and start, and a stable
%   sort, so that the tasks of no time that start together stay in the
%   order their processor runs them.

sort_slots(Slots0, Slots) :-
    map_list_to_pairs(slot_key, Slots0, Keyed),
    keysort(Keyed, Sorted),
    pairs_values(Sorted, Slots).

slot_key(slot(_, P, S, _), P-S).

slot_end(slot(_, _, _, E), M0, M) :-
    M is max(M0, E).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

:- multifile prolog:message//1.

prolog:message(proloop_gantt(book_chart(processors(P)))) -->
    { book_max_processors(Max) },
    [ 'The book\'s Gantt chart has room for ~d processors, not ~d: \c
       the schedule follows as text only'-[Max, P] ].
prolog:message(proloop_gantt(book_chart(length(Length)))) -->
    { book_axis(Axis) },
    [ 'The book\'s Gantt chart has room for schedules shorter than ~d time \c
       units, not ~w: the schedule follows as text only'-[Axis, Length] ].

:- multifile prolog:error_message//1.

prolog:error_message(syntax_error(allocation(Term))) -->
    { max_processors(Max) },
    [ 'expected at(Task, Processor) with a processor from 1 to ~d, found ~q'-
      [Max, Term] ].
prolog:error_message(domain_error(slot, Slot)) -->
    { max_processors(Max) },
    [ 'a slot is slot(Task, Processor, Start, End) with a processor from 1 to ~d \c
       and 0 =< Start =< End =< the length of the schedule, found ~q'-[Max, Slot] ].
prolog:error_message(domain_error(disjoint_slots, [Slot1, Slot2])) -->
    [ 'two slots of one processor overlap: ~q and ~q'-[Slot1, Slot2] ].
prolog:error_message(domain_error(executable_allocation, Waits)) -->
    [ 'The allocation deadlocks: the processor orders contradict the precedences:' ],
    waits(Waits).

waits([]) --> [].
waits([waits(Task, P, Pred)|Waits]) -->
    [ nl, '    task ~q on processor ~w waits for ~q'-[Task, P, Pred] ],
    waits(Waits).
