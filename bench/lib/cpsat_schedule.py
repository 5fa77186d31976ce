"""CP-SAT model of P|prec|Cmax on a Standard Task Graph Set file.

    python cpsat_schedule.py FILE PROCESSORS SECONDS [WORKERS]

The model is the one the scheduler of library(proloop/schedule) solves:
the tasks of the file on P identical processors, a task starting after
all its predecessors have ended, no communication costs, the schedule
length minimised.  Every task has a start variable; each task with time
gets a fixed-size interval, and a cumulative constraint of capacity P
over the intervals keeps at most P of them running at once, which is
exact for identical processors (the tasks can always be handed to P
processors in start order).  The dummy entry and exit tasks of the file
have no time and are left out, as read_stg/2 leaves them out.

Prints one Prolog term on a line,

    cpsat(Length, Bound, Status, Seconds).

with Length the best schedule length found (-1 when none was), Bound
the lower bound proven, Status `optimal`, `feasible` or `unknown`, and
Seconds the solver's wall time.  The schedule itself is checked before
it is reported: a length whose start times break a precedence or run
more than P tasks at once is an error, not a result.
"""

import sys

from ortools.sat.python import cp_model


def read_stg(path):
    """Return (times, preds) of the real tasks 1..n of an STG file."""
    numbers = []
    with open(path) as stream:
        for line in stream:
            if line.lstrip().startswith("#"):
                break
            numbers.extend(int(field) for field in line.split())
    n = numbers[0]
    times, preds = {}, {}
    at = 1
    for _ in range(n + 2):
        task, time, count = numbers[at:at + 3]
        times[task] = time
        preds[task] = numbers[at + 3:at + 3 + count]
        at += 3 + count
    real = range(1, n + 1)
    return ({t: times[t] for t in real},
            {t: [p for p in preds[t] if 1 <= p <= n] for t in real})


def check(times, preds, processors, starts, length):
    for task, ps in preds.items():
        for p in ps:
            if starts[p] + times[p] > starts[task]:
                raise ValueError(f"task {task} starts before {p} ends")
    events = sorted([(starts[t], 1) for t in times if times[t] > 0]
                    + [(starts[t] + times[t], -1) for t in times if times[t] > 0],
                    key=lambda e: (e[0], e[1]))
    running = 0
    for _, delta in events:
        running += delta
        if running > processors:
            raise ValueError("more tasks running than processors")
    end = max((starts[t] + times[t] for t in times), default=0)
    if end != length:
        raise ValueError(f"schedule ends at {end}, not {length}")


def solve(path, processors, seconds, workers):
    times, preds = read_stg(path)
    horizon = sum(times.values())
    model = cp_model.CpModel()
    starts, ends, intervals = {}, {}, []
    for task, time in times.items():
        starts[task] = model.new_int_var(0, horizon, f"s{task}")
        ends[task] = starts[task] + time
        if time > 0:
            intervals.append(model.new_fixed_size_interval_var(
                starts[task], time, f"i{task}"))
    for task, ps in preds.items():
        for p in ps:
            model.add(ends[p] <= starts[task])
    model.add_cumulative(intervals, [1] * len(intervals), processors)
    length = model.new_int_var(0, horizon, "length")
    for task in times:
        model.add(ends[task] <= length)
    model.minimize(length)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = seconds
    solver.parameters.num_workers = workers
    status = solver.solve(model)
    if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        found = int(solver.objective_value)
        check(times, preds, processors,
              {t: solver.value(s) for t, s in starts.items()}, found)
        bound = int(solver.best_objective_bound)
        outcome = "optimal" if status == cp_model.OPTIMAL else "feasible"
    else:
        found, bound, outcome = -1, 0, "unknown"
    return found, bound, outcome, solver.wall_time


def main(argv):
    if len(argv) not in (4, 5):
        sys.exit(__doc__.split("\n\n")[1])
    path, processors, seconds = argv[1], int(argv[2]), float(argv[3])
    workers = int(argv[4]) if len(argv) == 5 else 2
    found, bound, outcome, wall = solve(path, processors, seconds, workers)
    print(f"cpsat({found}, {bound}, {outcome}, {wall:.3f}).")


if __name__ == "__main__":
    main(sys.argv)
