:- module(proloop_classes, []).
:- use_module(classes/environment_model, []).
:- use_module(classes/sensor, []).
:- use_module(classes/robot, []).
:- use_module(classes/planning, []).

/** <module> The PROLoop class library

Loading library(proloop/classes) declares the classes of the book's
hierarchy (Figure 5.1), written in PROLoop itself:

    object
      environment_model      library(proloop/classes/environment_model)
        workpiece, conveyor, table, bin, magazine
      sensor                 library(proloop/classes/sensor)
        barcode_reader
      robot                  library(proloop/classes/robot)
        rv_m1
      planning               library(proloop/classes/planning)

A program loads it next to library(proloop), creates instances of these
classes or declares subclasses of them:

    :- use_module(library(proloop)).
    :- use_module(library(proloop/classes)).

    class(sorting_arm, rv_m1, []).
    method(sort(Workpiece, Bin)) :-
        self :: [pick(Workpiece), place(Bin)].

Classes are global, as all PROLoop names are: a program that loads the
library cannot declare classes of the same names.
*/
