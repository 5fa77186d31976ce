/*  Tests of library(proloop/svg): documents that read back as the
    elements, attributes and text they were written from.
*/
:- module(test_svg, []).
:- use_module(library(plunit)).
:- use_module(library(sgml)).
:- use_module(library(readutil)).
:- use_module(library(proloop/svg)).

%   svg_dom(:Body, -Content, -Text): the elements Body writes in an svg
%   root, read back with blanks between elements removed, and the file.
:- meta_predicate svg_dom(1, -, -).
svg_dom(Body, Content, Text) :-
    setup_call_cleanup(
        ( tmp_file_stream(Path, Out, [extension(svg)]), close(Out) ),
        ( svg_file(Path, [width=10, height=20], Body),
          load_xml(Path, [element(svg, Attributes, Content)], [space(remove), max_errors(0)]),
          assertion(memberchk(xmlns='http://www.w3.org/2000/svg', Attributes)),
          assertion(memberchk(width='10', Attributes)),
          read_file_to_string(Path, Text, []) ),
        delete_file(Path)).

:- begin_tests(svg).

test(text_and_attributes_escaped,
     [Content == [element(text, [x='1', class='a<b&"c"'], ['x < y & z > "w"'])]]) :-
    svg_dom([Out]>>svg_element(Out, text, [x=1, class='a<b&"c"'], ['x < y & z > "w"']),
            Content, _).

test(rect_with_title,
     [Content == [element(rect, [width='5'], [element(title, [], ['t: 0-2'])])]]) :-
    svg_dom([Out]>>svg_element(Out, rect, [width=5], [element(title, [], ['t: 0-2'])]),
            Content, _).

test(numbers, [Content == [element(line, [x1='3', y1='0.333', x2='12', y2='2.5'], [])]]) :-
    Third is 1 rdiv 3,
    svg_dom(line_at(Third), Content, _).

line_at(Y, Out) :-
    svg_element(Out, line, [x1=3, y1=Y, x2=12.0, y2=2.5]).

test(declaration) :-
    svg_dom([_]>>true, [], Text),
    assertion(sub_string(Text, 0, _, _, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>")).

test(bad_attribute, [error(type_error(svg_attribute, x))]) :-
    svg_dom([Out]>>svg_element(Out, line, [x]), _, _).

:- end_tests(svg).
