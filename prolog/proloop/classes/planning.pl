/*  Planning: the book's `planning` branch of the class hierarchy.
*/

:- module(proloop_planning, []).
:- use_module(library(proloop)).
:- use_module(library(error)).

/** <module> The planning base class

`planning` is the base class of task planners: objects that decide which
robot does which task and in what order.  It keeps the planner's
`tasks` (a list of task(Name, Time) terms, as in library(proloop/
schedule)) and its last `plan`, and fixes the messages every planner
understands:

  - add_task(+Task): appends task(Name, Time) to the tasks.
  - tasks(-Tasks): the tasks, in the order they were added.
  - plan(-Plan): the plan for the tasks.  The base class plans nothing:
    its plan is the list of the tasks in the order they were added, each
    as slot(Task, 1, Start, End) one after another on processor 1.
    Subclasses override plan/1 with a real scheduler.

    class(my_planner, planning, []).
    method(plan(Plan)) :- ...
*/

class(planning, object, [tasks = [], plan = none]).

method(add_task(Task)) :-
    (   Task = task(Name, Time)
    ->  must_be(atomic, Name),
        must_be(nonneg, Time)
    ;   must_be(nonvar, Task),
        domain_error(task, Task)
    ),
    exclusive(( get_val(tasks, Tasks0),
                append(Tasks0, [Task], Tasks),
                set_val(tasks, Tasks) )).

method(tasks(Tasks)) :-
    get_val(tasks, Tasks).

method(plan(Plan)) :-
    get_val(tasks, Tasks),
    one_after_another(Tasks, 0, Plan),
    set_val(plan, Plan).

one_after_another([], _, []).
one_after_another([task(Name, Time)|Tasks], Start, [slot(Name, 1, Start, End)|Slots]) :-
    End is Start + Time,
    one_after_another(Tasks, End, Slots).
