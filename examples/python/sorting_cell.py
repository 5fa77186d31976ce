"""The sorting cell from Python: two RV-M1 arms sort workpieces into bins by barcode.

    python examples/python/sorting_cell.py        (with the package proloop installed)

The default simulated cell, as examples/sorting_cell.pl drives it from
Prolog: a conveyor brings the workpieces one at a time to the barcode
reader, which is read until it gives a code (read and system errors are
injected at random, so some reads are retried). arm1, the feeder, picks
each workpiece at the end of the belt and puts it on the buffer table,
where the spaces of the two arms overlap; arm2, the sorter, takes it from
there into the bin for its code. The buffer region is a critical
section, here a lock: an arm holds it from the motion that enters the
region to the motion that leaves it, so the arms are never in it
together. Each arm is driven by a thread of its own, so both move at the
same time; the buffer holds one workpiece at a time.

It prints a line per workpiece and a summary, writes the cell and its
timeline as SVG under out/, and exits 0 when every workpiece lies in the
bin for its code and no collision happened.
"""

import contextlib
import pathlib
import queue
import sys
import threading
import time

import proloop

ARRIVALS = [("p1", "A"), ("p2", "B"), ("p3", "C"), ("p4", "A"), ("p5", "C"), ("p6", "B")]
BINS = {"A": "bin_a", "B": "bin_b", "C": "bin_c", None: "bin_c"}  # bin_c takes the unreadable too
MAX_READS = 6
APPROACH = 60  # mm above a workpiece where the gripper goes first
DOWN = -90  # the tool's pitch pointing down


class Arm:
    """An arm of the cell, commanded in cell coordinates from its own thread.

    The thread is attached to the cell, so that the fast clock waits for it
    while it computes between commands; it steps off the clock while it
    waits for the other arm (a lock, a queue), which would stop the clock
    for everyone otherwise.
    """

    def __init__(self, cell, name):
        self.cell = cell
        self.name = name

    def do(self, *commands):
        for command in commands:
            self.cell.command(self.name, command)
            if self.cell.arm_state(self.name)["error"]:
                raise RuntimeError(f"{self.name}: {command} set error state {self.cell.command(self.name, 'ER')}")

    def pose(self, point, height=0):
        x, y, z = self.cell.to_arm(self.name, point)
        return f"{x:.1f},{y:.1f},{z + height:.1f},{DOWN},0"

    def move_above(self, point):
        self.do(f"MP {self.pose(point, APPROACH)}")

    def pick(self, point):
        self.do("GO")
        self.move_above(point)
        self.do(f"PD 1,{self.pose(point)}", "MS 1", "GC", f"DW 0,0,{APPROACH}")

    def place(self, point):
        self.move_above(point)
        self.do(f"PD 2,{self.pose(point, 2)}", "MS 2", "GO", f"DW 0,0,{APPROACH}")

    @contextlib.contextmanager
    def off_the_clock(self):
        self.cell.detach()
        try:
            yield
        finally:
            self.cell.attach()


def place_of(cell, name):
    return next(item["at"] for item in cell.description() if item["kind"] == "place" and item["name"] == name)


def progress(cell, workpiece, what):
    print(f"  {cell.time:6.1f} s  {workpiece} {what}", flush=True)


def feed(cell, zone, free, filled, reads):
    """arm1: belt, reader, buffer."""
    feeder = Arm(cell, "arm1")
    start, reader, end = (-330, -300, 116), (0, -300, 116), place_of(cell, "pick")
    buffer, away = place_of(cell, "buffer"), (135, -300, 200)
    feeder.do("SP 9")
    for workpiece, barcode in ARRIVALS:
        cell.add_workpiece(workpiece, at=start, barcode=barcode)
        convey(cell, start, reader)
        code, tries = read_code(cell)
        reads.append(tries)
        convey(cell, reader, end)
        feeder.pick(end)
        with feeder.off_the_clock():
            free.get()
            zone.acquire()
        feeder.place(buffer)
        feeder.move_above(away)
        zone.release()
        retried = {1: "", 2: " (1 read retried)"}.get(tries, f" ({tries - 1} reads retried)")
        progress(cell, workpiece, f"read {code or 'nothing'}, on the buffer{retried}")
        filled.put((workpiece, code))
    filled.put(None)


def convey(cell, source, destination, speed=100):
    """Runs the belt until a workpiece at source has come to destination
    (along x), and stops it there; the stopper at its end holds it anyway."""
    cell.set_conveyor_speed("conveyor", speed)
    cell.wait(abs(destination[0] - source[0]) / speed)
    cell.set_conveyor_speed("conveyor", 0)
    cell.wait(0.2)


def read_code(cell):
    """The code the reader gives, read up to MAX_READS times, and the reads it took."""
    for tries in range(1, MAX_READS + 1):
        result = cell.read_barcode("reader")
        if "barcode" in result:
            return result["barcode"], tries
        cell.wait(0.1)
    return None, MAX_READS


def sort(cell, zone, free, filled, sorted_into):
    """arm2: buffer, bins."""
    sorter = Arm(cell, "arm2")
    buffer = place_of(cell, "buffer")
    sorter.do("SP 9")
    while True:
        with sorter.off_the_clock():
            arrived = filled.get()
            if arrived is not None:
                zone.acquire()
        if arrived is None:
            return
        workpiece, code = arrived
        sorter.pick(buffer)
        bin_point = place_of(cell, BINS[code])
        sorter.move_above(bin_point)
        zone.release()
        free.put(True)
        sorter.place(bin_point)
        sorted_into[workpiece] = BINS[code]
        progress(cell, workpiece, f"into {BINS[code]}")


def drive(cell, work, *arguments):
    """Runs one arm's work in a thread attached to the cell; what went wrong."""
    failures = []

    def run():
        cell.attach()
        try:
            work(cell, *arguments)
        except Exception as error:  # reported by main
            failures.append(error)
        finally:
            cell.detach()

    thread = threading.Thread(target=run, name=work.__name__)
    thread.start()
    return thread, failures


def in_its_bin(cell, workpiece, bin_name):
    x1, y1, _, x2, y2, _ = next(item["box"] for item in cell.description() if item["name"] == bin_name
                                and item["kind"] == "bin")
    x, y, _ = workpiece["at"]
    return min(x1, x2) <= x <= max(x1, x2) and min(y1, y2) <= y <= max(y1, y2) and not workpiece["carried_by"]


def main():
    started = time.perf_counter()
    with proloop.Cell("default", seed=3) as cell:
        cell.set_conveyor_speed("conveyor", 0)
        cell.set_reader_faults("reader", {"read_error": 0.3, "system_error": 0.1})
        print(f"Sorting cell from Python: {len(ARRIVALS)} workpieces, "
              "conveyor -> reader -> feeder -> buffer -> sorter -> bins")
        zone = threading.Lock()
        free, filled = queue.Queue(), queue.Queue()
        free.put(True)
        reads, sorted_into = [], {}
        threads = [drive(cell, feed, zone, free, filled, reads), drive(cell, sort, zone, free, filled, sorted_into)]
        for thread, _ in threads:
            thread.join()
        wall = time.perf_counter() - started
        failures = [failure for _, failed in threads for failure in failed]
        collisions = [event for event in cell.events() if event["event"] == "collision"]
        by_name = {workpiece["name"]: workpiece for workpiece in cell.workpieces()}
        misplaced = [name for name, bin_name in sorted_into.items() if not in_its_bin(cell, by_name[name], bin_name)]
        print("\nSummary")
        print(f"  sorted:     {len(sorted_into)} of {len(ARRIVALS)}")
        print(f"  retried:    {sum(reads) - len(reads)} reads ({sum(reads)} reads)")
        print(f"  collisions: {len(collisions)}")
        print(f"  misplaced:  {misplaced}")
        print(f"  simulated time {cell.time:.2f} s, wall time {wall:.3f} s ({cell.time / wall:.0f} x real time)")
        out = pathlib.Path("out")
        out.mkdir(exist_ok=True)
        cell.svg(out / "python_sorting_cell.svg")
        cell.timeline_svg(out / "python_sorting_cell_timeline.svg")
        print("Wrote out/python_sorting_cell.svg and out/python_sorting_cell_timeline.svg")
        right = not failures and not collisions and not misplaced and len(sorted_into) == len(ARRIVALS)
        for failure in failures:
            print(f"  failed: {failure}")
        print("All workpieces sorted, no collision" if right else "The cell did not sort correctly")
        return 0 if right else 1


if __name__ == "__main__":
    sys.exit(main())
