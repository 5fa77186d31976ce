:- module(proloop_svg,
          [ svg_file/3,                 % +File, +Attributes, :Body
            svg_element/3,              % +Out, +Name, +Attributes
            svg_element/4               % +Out, +Name, +Attributes, +Content
          ]).
:- use_module(library(apply)).
:- use_module(library(error)).
:- use_module(library(filesex)).
:- use_module(library(lists)).

/** <module> Writing SVG pictures

The charts of library(proloop/gantt) and of the benchmarks are SVG
documents written element by element.  This library writes the parts
they share, so that every one of them is well-formed: the document with
its XML declaration and root, and elements whose attribute values and
text are escaped.

Attributes are Name=Value, Value an atom, a string or a number.  Content
is a list of text (an atom, a string or a number) and child elements
element(Name, Attributes, Content), the form library(sgml) reads back.
Integers are written as they are and other numbers with at most three
decimals: a thousandth of a pixel is below what any viewer shows, and
rational coordinates (exact for lengths beyond the range of floats) are
written as decimals.

    svg_file('out/boxes.svg', [width=200, height=60],
             [Out]>>svg_element(Out, rect, [x=10, y=10, width=80, height=40],
                                [element(title, [], ['a & b'])])).
*/

:- meta_predicate svg_file(+, +, 1).

%!  svg_file(+File, +Attributes, :Body) is det.
%
%   Writes an SVG document to File in UTF-8, creating its directory when
%   needed: the XML declaration, an `svg` root in the SVG namespace with
%   Attributes (width, height, default font and the like), what
%   call(Body, Out) writes to the stream Out, and the closing tag.  The
%   file is closed whatever Body does.

svg_file(File, Attributes, Body) :-
    must_be(atomic, File),
    must_be(list, Attributes),
    file_directory_name(File, Dir),
    make_directory_path(Dir),
    setup_call_cleanup(
        open(File, write, Out, [encoding(utf8)]),
        ( format(Out, '<?xml version="1.0" encoding="UTF-8"?>~n', []),
          format(Out, '<svg', []),
          write_attributes(Out, ['xmlns'='http://www.w3.org/2000/svg'|Attributes]),
          format(Out, '>~n', []),
          call(Body, Out),
          format(Out, '</svg>~n', [])
        ),
        close(Out)).

%!  svg_element(+Out, +Name, +Attributes) is det.
%!  svg_element(+Out, +Name, +Attributes, +Content) is det.
%
%   Writes the element Name with Attributes and Content to the stream
%   Out, on a line of its own; svg_element/3 writes an empty one such
%   as a line or a rectangle without a title.  Text in Content and
%   atomic attribute values are escaped, so names of tasks, robots and
%   benchmark cases may hold any character.

svg_element(Out, Name, Attributes) :-
    svg_element(Out, Name, Attributes, []).

svg_element(Out, Name, Attributes, Content) :-
    must_be(atom, Name),
    must_be(list, Attributes),
    must_be(list, Content),
    write_element(Out, element(Name, Attributes, Content)),
    nl(Out).

write_element(Out, element(Name, Attributes, Content)) :-
    !,
    must_be(atom, Name),
    format(Out, '<~w', [Name]),
    write_attributes(Out, Attributes),
    (   Content == []
    ->  format(Out, '/>', [])
    ;   format(Out, '>', []),
        maplist(write_element(Out), Content),
        format(Out, '</~w>', [Name])
    ).
write_element(Out, Text) :-
    value_text(Text, Escaped),
    write(Out, Escaped).

write_attributes(Out, Attributes) :-
    maplist(write_attribute(Out), Attributes).

write_attribute(Out, Attribute) :-
    (   Attribute = (Name = Value),
        atom(Name)
    ->  value_text(Value, Escaped),
        format(Out, ' ~w="~w"', [Name, Escaped])
    ;   type_error(svg_attribute, Attribute)
    ).

value_text(Value, Text) :-
    (   integer(Value)
    ->  Text = Value
    ;   number(Value)
    ->  format(atom(Fixed), '~3f', [Value]),
        trimmed_decimals(Fixed, Text)
    ;   atomic(Value)
    ->  format(atom(Plain), '~w', [Value]),
        xml_escaped(Plain, Text)
    ;   type_error(svg_text, Value)
    ).

%   trimmed_decimals(+Fixed, -Text): Fixed without the trailing zeros of
%   its decimals, and without the point when none are left.
trimmed_decimals(Fixed, Text) :-
    atom_codes(Fixed, Codes),
    reverse(Codes, Reversed),
    drop_zeros(Reversed, Kept),
    reverse(Kept, TextCodes),
    atom_codes(Text, TextCodes).

drop_zeros([0'0|Codes], Kept) :-
    !,
    drop_zeros(Codes, Kept).
drop_zeros([0'.|Codes], Codes) :-
    !.
drop_zeros(Codes, Codes).

xml_escaped(Atom, Escaped) :-
    atom_codes(Atom, Codes),
    foldl(escape_code, Codes, Parts, []),
    atom_codes(Escaped, Parts).

escape_code(0'<, Parts, Rest) :- !, append(`&lt;`, Rest, Parts).
escape_code(0'>, Parts, Rest) :- !, append(`&gt;`, Rest, Parts).
escape_code(0'&, Parts, Rest) :- !, append(`&amp;`, Rest, Parts).
escape_code(0'", Parts, Rest) :- !, append(`&quot;`, Rest, Parts).
escape_code(C, [C|Rest], Rest).
