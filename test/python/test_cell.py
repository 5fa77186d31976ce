"""The simulated working cell from Python: proloop.Cell."""

import json
import math
import threading
import time

import pytest

import proloop


def test_the_default_cell_opens_with_its_two_arms_at_time_zero():
    with proloop.Cell() as cell:
        assert cell.arms == ["arm1", "arm2"]
        assert cell.time == 0.0
        assert [w["name"] for w in cell.workpieces()] == ["w1", "w2", "w3"]
        assert not cell.closed
    assert cell.closed


def test_commands_take_simulated_time_and_reply_as_the_controller():
    with proloop.Cell("default") as cell:
        assert cell.command("arm1", "MP 300,100,150,-90,0") == ""
        assert cell.command("arm1", "WH") == "300.0,100.0,150.0,-90.0,0.0"
        assert cell.command("arm1", "ER") == "0"
        assert cell.time == 1.53
        state = cell.arm_state("arm1")
        assert state["pose"] == pytest.approx((300, 100, 150, -90, 0))
        assert (state["gripper"], state["error"], state["speed"], state["busy"]) == ("open", 0, 4, False)
        started, finished = cell.events()[:2]
        assert started == {"time": 0.0, "event": "started", "arm": "arm1", "command": "MP 300,100,150,-90,0"}
        assert finished["event"] == "finished" and finished["time"] == 1.53


def test_a_pick_and_place_moves_a_workpiece_from_the_magazine_to_the_table():
    with proloop.Cell() as cell:
        for command in [
            "SP 9",
            "MP -200,250,160,-90,0",
            "GO",
            "PD 1,-200,250,115,-90,0",
            "MS 1",
            "GC",
            "DW 0,0,60",
            "MP 175,275,160,-90,0",
            "PD 2,175,275,117,-90,0",
            "MS 2",
            "GO",
            "DW 0,0,50",
        ]:
            cell.command("arm1", command)
            assert cell.arm_state("arm1")["error"] == 0, command
        cell.wait(1.0)
        w1 = next(w for w in cell.workpieces() if w["name"] == "w1")
        x, y, z = w1["at"]
        assert w1["carried_by"] is None
        assert abs(x - 175) < 2 and abs(y - 275) < 2 and abs(z - 115) < 2, w1
        happened = [(e["event"], e.get("workpiece")) for e in cell.events()]
        assert ("gripped", "w1") in happened and ("released", "w1") in happened


def test_two_threads_drive_two_arms_at_the_same_time():
    with proloop.Cell() as cell:
        ready = threading.Barrier(2)
        failures = []

        def drive(arm):
            try:
                cell.attach()
                ready.wait()
                for _ in range(3):
                    cell.command(arm, "MJ 20,0,0,0,0")
                    cell.command(arm, "MJ -20,0,0,0,0")
                cell.detach()
            except Exception as error:  # reported to the test's thread
                failures.append(error)

        threads = [threading.Thread(target=drive, args=(arm,)) for arm in cell.arms]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        assert failures == []
        starts = {arm: [e["time"] for e in cell.events() if e["event"] == "started" and e["arm"] == arm]
                  for arm in cell.arms}
        assert len(starts["arm1"]) == 6
        assert starts["arm1"] == starts["arm2"], "each turn starts at the same simulated time"
        one_arm_alone = starts["arm1"][-1] - starts["arm1"][-2]
        assert cell.time < 7 * one_arm_alone, "the arms moved together, not one after the other"


def test_a_long_command_releases_the_gil():
    with proloop.Cell(mode="realtime", factor=2) as cell:
        counted = 0
        done = threading.Event()

        def count():
            nonlocal counted
            while not done.is_set():
                counted += 1

        counter = threading.Thread(target=count)
        counter.start()
        try:
            cell.command("arm1", "MJ 30,0,0,0,0")  # about 0.5 simulated s, 0.25 s of wall time
        finally:
            done.set()
            counter.join()
        assert counted > 1000


def test_ctrl_c_stops_the_arm_where_it_is():
    import _thread
    import signal

    # A process that a shell starts in the background ignores SIGINT, and
    # Python then has no handler for interrupt_main() to run.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        ctrl_c_during_a_motion(_thread.interrupt_main)
    finally:
        signal.signal(signal.SIGINT, previous)


def ctrl_c_during_a_motion(interrupt_main):
    with proloop.Cell(mode="realtime", factor=1) as cell:
        # The slowest speed makes the motion last many seconds, so that the
        # interrupt comes while it runs even on a machine that stalls.
        assert cell.command("arm1", "SP 0") == ""
        timer = threading.Timer(0.2, interrupt_main)
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            cell.command("arm1", "MJ 140,0,0,0,0")
        timer.join()
        assert cell.events()[-1]["event"] == "stopped"
        waist = cell.arm_state("arm1")["joints"][0]
        assert 0 < waist < 140
        assert cell.command("arm1", "WH") != ""


def test_a_command_the_controller_cannot_execute_sets_error_state_two():
    with proloop.Cell() as cell:
        assert cell.command("arm1", "MP 2000,0,0") == ""
        assert cell.command("arm1", "ER") == "2"
        assert cell.command("arm1", "MP 100,0,300" + " " * 1000) == ""
        refused = [e for e in cell.events() if e["event"] == "refused"]
        assert refused[0]["code"] == 2 and refused[0]["reason"]
        assert len(refused[1]["command"]) <= 43
        cell.command("arm1", "RS")
        assert cell.command("arm1", "ER") == "0"


def test_the_reader_reads_what_lies_in_its_field_and_faults_as_scripted():
    with proloop.Cell(seed=3) as cell:
        cell.set_conveyor_speed("conveyor", 0)
        assert cell.conveyor_speed("conveyor") == 0
        assert cell.read_barcode("reader") == {"error": "read_error", "code": 1,
                                               "message": "no label in the field of view"}
        cell.add_workpiece("p1", at=(0, -300, 116), barcode="X7")
        cell.wait(0.5)
        assert cell.read_barcode("reader") == {"barcode": "X7"}
        cell.set_reader_faults("reader", [("system_error", 2), "normal"])
        assert cell.read_barcode("reader")["error"] == "system_error"
        assert cell.read_barcode("reader") == {"barcode": "X7"}
        cell.set_reader_faults("reader", {"read_error": 1.0})
        assert cell.read_barcode("reader")["error"] == "read_error"
        cell.set_reader_faults("reader", None)
        reads = [e for e in cell.events() if e["event"] == "read"]
        assert reads[1]["result"] == {"barcode": "X7"}
        assert cell.description()[-1] == {
            "kind": "workpiece", "name": "p1", "at": (0.0, -300.0, 116.0), "size": (30.0, 30.0, 30.0),
            "mass": 0.05, "barcode": "X7"}


def test_frames_convert_between_the_cell_and_an_arm():
    with proloop.Cell() as cell:
        assert cell.to_arm("arm2", (350, 0, 115)) == (350.0, 0.0, 115.0)
        assert cell.to_cell("arm2", (0, 330, 110)) == (700.0, -330.0, 110.0)
        with pytest.raises(KeyError, match="no arm named arm9"):
            cell.to_arm("arm9", (0, 0, 0))


def test_events_count_from_zero_and_say_what_the_log_no_longer_keeps():
    with proloop.Cell(event_log=100) as cell:
        for _ in range(300):
            cell.command("arm1", "WH")
        assert len(cell.events(299)) == 1
        first, second = cell.events()[:2]
        assert first["event"] == "discarded" and first["count"] > 0
        assert first["count"] + len(cell.events()) - 1 == 300
        assert first["time"] == second["time"]


def test_pictures_and_the_trace_are_written(tmp_path):
    trace = tmp_path / "trace.jsonl"
    with proloop.Cell(trace=trace) as cell:
        cell.command("arm1", "MJ 10,0,0,0,0")
        cell.command("arm2", "WH")
        cell.svg(tmp_path / "cell.svg")
        cell.timeline_svg(str(tmp_path / "timeline.svg"))
        assert cell.svg().lstrip().startswith("<")
        count = len(cell.events())
    lines = trace.read_text().splitlines()
    assert len(lines) == count and json.loads(lines[0])["event"] == "started"
    for name in ["cell.svg", "timeline.svg"]:
        assert "</svg>" in (tmp_path / name).read_text()


def test_a_description_given_as_data_or_as_a_file_opens_the_same_cell(tmp_path):
    items = [
        {"kind": "arm", "name": "left"},
        {"kind": "arm", "name": "right", "base": (600, 0, 0), "yaw": 180},
        {"kind": "table", "name": "middle", "box": (250, -50, 0, 350, 50, 100)},
        {"kind": "workpiece", "name": "part", "at": (300, 0, 115)},
        {"kind": "place", "name": "middle", "at": (300, 0, 115)},
    ]
    with proloop.Cell(items) as cell:
        described = cell.description()
    assert described[0] == {"kind": "arm", "name": "left", "base": (0.0, 0.0, 0.0), "yaw": 0.0}
    assert described[3]["barcode"] == "part"
    path = tmp_path / "cell.json"
    path.write_text(json.dumps(described))
    with proloop.Cell(path) as cell:
        assert cell.arms == ["left", "right"]
        assert cell.description() == described
    assert items[0] == {"kind": "arm", "name": "left"}, "the caller's data is left alone"


def test_the_shipped_cells_are_those_of_the_prolog_library(prolog):
    """The core ships the descriptions that cell.pl lists: both answer alike."""
    goal = ("forall(member(Name, [default, two_tables]),"
            " (cell_open(Name, C, []), cell_description(C, D), print(D), nl, cell_close(C)))")
    in_prolog = prolog(goal).splitlines()
    for name, line in zip(["default", "two_tables"], in_prolog, strict=True):
        with proloop.Cell(name) as cell:
            assert prolog_terms(cell.description()) == line, name


def prolog_terms(items):
    """A description as cell_description/2 prints it."""
    def number(value):
        return repr(float(value))

    def figures(functor, values):
        return f"{functor}({','.join(number(v) for v in values)})"

    def atom(text):
        return text if text.isidentifier() and text[0].islower() else "'" + text + "'"

    terms = []
    for item in items:
        kind, name = item["kind"], item["name"]
        if kind == "arm":
            body = f"[{figures('base', item['base'])},yaw({number(item['yaw'])})]"
        elif kind == "workpiece":
            body = (f"[{figures('at', item['at'])},{figures('size', item['size'])},"
                    f"mass({number(item['mass'])}),barcode({atom(item['barcode'])})]")
        elif kind == "conveyor":
            body = (f"[{figures('from', item['from'])},{figures('to', item['to'])},"
                    + ",".join(f"{key}({number(item[key])})" for key in ["height", "width", "speed"]) + "]")
        elif kind == "reader":
            body = f"[field({figures('box', item['field'])})]"
        elif kind == "place":
            body = figures("point", item["at"])
        else:
            body = figures("box", item["box"])
        terms.append(f"{kind}({name},{body})")
    return "[" + ",".join(terms) + "]"


def test_a_refused_description_says_what_prolog_says(prolog):
    goal = ("catch(cell_open([arm(a, []), table(t, box(0, 0, 0, 2000000, 1, 1))], _, []),"
            " error(_, context(_, Message)), (write(Message), nl))")
    message = prolog(goal).strip()
    assert message.startswith("cell description item 2 (t)")
    items = [{"kind": "arm", "name": "a"}, {"kind": "table", "name": "t", "box": (0, 0, 0, 2e6, 1, 1)}]
    with pytest.raises(ValueError) as refused:
        proloop.Cell(items)
    assert str(refused.value) == message


@pytest.mark.parametrize(
    ("items", "error", "message"),
    [
        ([{"kind": "arm", "name": "Arm"}], ValueError, r"item 1 \(Arm\): \"Arm\" is not a lower-case letter"),
        ([{"kind": "arm", "name": "a"}, {"kind": "arm", "name": "a"}], ValueError, "the name a is used twice"),
        ([{"kind": "arm", "name": "a", "base": (math.nan, 0, 0)}], ValueError, "base x NaN is not a number"),
        ([{"kind": "arm", "name": "a", "colour": "red"}], ValueError, "colour is not an option"),
        ([{"kind": "robot", "name": "a"}], ValueError, "the kind \"robot\" is none of"),
        ([{"kind": "workpiece", "name": "w"}], ValueError, "the option \"at\" is required"),
        ([{"kind": "workpiece", "name": "w", "at": (0, 0)}], ValueError, "at must be a sequence of 3 numbers"),
        ([{"kind": "workpiece", "name": "w", "at": (0, 0, "x")}], TypeError, "at must be a number"),
        ([{"kind": "workpiece", "name": "w", "at": (0, 0, 0), "mass": 0}], ValueError, "mass must be positive"),
        ([{"kind": "arm"}], ValueError, "an item has a kind and a name"),
        ([("arm", "a")], TypeError, "item 1: a dict"),
        ({"kind": "arm", "name": "a"}, TypeError, "a cell description is"),
        (42, TypeError, "a cell description is"),
        ("nowhere", ValueError, "no shipped cell is named \"nowhere\""),
    ],
)
def test_a_bad_description_is_refused_with_a_reason(items, error, message):
    with pytest.raises(error, match=message):
        proloop.Cell(items)


def test_a_description_file_that_is_missing_or_not_json_is_refused(tmp_path):
    with pytest.raises(FileNotFoundError):
        proloop.Cell(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text("[{")
    with pytest.raises(ValueError):
        proloop.Cell(broken)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"mode": "slow"}, "cell_mode"),
        ({"mode": "realtime", "factor": 0}, "realtime factor must lie in"),
        ({"mode": "realtime", "factor": math.nan}, "realtime factor must lie in"),
        ({"event_log": 10}, "the event log keeps 100 to"),
    ],
)
def test_bad_options_are_refused(options, message):
    with pytest.raises(ValueError, match=message):
        proloop.Cell(**options)


def test_bad_calls_raise_and_leave_the_cell_usable():
    with proloop.Cell() as cell:
        with pytest.raises(KeyError, match="no arm named arm3"):
            cell.command("arm3", "WH")
        with pytest.raises(TypeError):
            cell.command("arm1", 42)
        with pytest.raises(KeyError, match="no reader named belt"):
            cell.read_barcode("belt")
        with pytest.raises(KeyError, match="no conveyor named reader"):
            cell.conveyor_speed("reader")
        with pytest.raises(ValueError, match="a belt speed is a finite number"):
            cell.set_conveyor_speed("conveyor", math.inf)
        with pytest.raises(ValueError, match="a wait lasts 0 to"):
            cell.wait(-1)
        with pytest.raises(ValueError, match="a wait lasts 0 to"):
            cell.wait(math.nan)
        with pytest.raises(ValueError, match="the name w1 is used twice"):
            cell.add_workpiece("w1", at=(0, 0, 300))
        with pytest.raises(ValueError, match="add up to more than 1"):
            cell.set_reader_faults("reader", {"read_error": 0.7, "system_error": 0.7})
        with pytest.raises(TypeError):
            cell.set_reader_faults("reader", "never")
        with pytest.raises(ValueError):
            cell.set_reader_faults("reader", [("read_error", 9)])
        with pytest.raises(FileNotFoundError):
            cell.svg("/nonexistent/dir/cell.svg")
        assert cell.command("arm1", "ER") == "0"


def test_a_closed_cell_refuses_every_use_but_close():
    cell = proloop.Cell()
    cell.close()
    cell.close()
    for use in [lambda: cell.command("arm1", "WH"), lambda: cell.time, lambda: cell.events(),
                lambda: cell.wait(1), cell.attach]:
        with pytest.raises(ValueError, match="the cell is closed"):
            use()
    assert repr(cell).endswith("closed>")


def test_closing_ends_the_wait_of_another_thread():
    cell = proloop.Cell(mode="realtime", factor=1)
    outcome = []

    def wait():
        try:
            cell.command("arm1", "MJ 140,0,0,0,0")
        except ValueError as error:
            outcome.append(str(error))

    waiter = threading.Thread(target=wait)
    waiter.start()
    time.sleep(0.2)
    cell.close()
    waiter.join()
    assert outcome == ["the cell is closed"]
