"""The transputer network emulator from Python: proloop.Network."""

import math

import pytest

import proloop

RATE, STARTUP, HOP = 1000.0, 0.5, 0.25


def store_and_forward(n, h):
    return STARTUP + h * (HOP + n / RATE) if h else 0.0


def packets(p):
    return lambda n, h: STARTUP + h * HOP + (n + (h - 1) * min(p, n)) / RATE if h else 0.0


@pytest.mark.parametrize(
    ("transfer", "formula"),
    [(None, store_and_forward), ("store_and_forward", store_and_forward), (("packets", 64), packets(64))],
)
def test_an_idle_network_takes_the_time_of_the_formula(transfer, formula):
    for n in [0, 1, 63, 64, 1000, 100_000]:
        for h in range(6):
            with proloop.Network("pipeline", 6, link_rate=RATE, startup=STARTUP, hop=HOP, transfer=transfer) as net:
                assert net.transfer_time(n, 0, h) == pytest.approx(formula(n, h), rel=1e-12)
                assert net.send(0, h, n, depart=1.0) - 1.0 == pytest.approx(formula(n, h), rel=1e-9)


def test_the_defaults_are_a_t800s():
    assert proloop.Network.defaults() == {
        "link_rate": 1.7e6, "startup": 5e-6, "hop": 1e-6, "transfer": "store_and_forward", "switch": 1e-6,
        "event_log": 50_000}
    with proloop.Network("ring", 4) as net:
        assert net.transfer_time("x" * 1700, 0, 1) == pytest.approx(5e-6 + 1e-6 + 1e-3)
        assert net.transfer_time("é", 0, 1) == net.transfer_time(2, 0, 1) == net.transfer_time(b"ab", 0, 1)


def test_routes_are_shortest_and_the_same_on_every_run():
    with proloop.Network("torus", 4, 4) as net:
        assert net.route(0, 10) == [0, 12, 8, 9, 10]
        assert net.route(5, 5) == [5]
        assert net.nodes == 16 and len(net.links) == 32
    with proloop.Network("hypercube", 3) as cube:
        assert len(cube.route(0, 7)) == 4
    with proloop.Network("wiring", 3, [(0, 1, 1, 3), (1, 1, 2, 3)]) as wired:
        assert wired.links == [(0, 1, 1, 3), (1, 1, 2, 3)]
        assert wired.route(2, 0) == [2, 1, 0]


def test_a_busy_link_makes_the_next_message_wait():
    with proloop.Network("pipeline", 2, link_rate=RATE, startup=STARTUP, hop=HOP) as net:
        first = net.send(0, 1, 1000)
        second = net.send(0, 1, 1000)
        assert second == pytest.approx(first + 1.0)
        back = net.send(1, 0, 1000)
        assert back == pytest.approx(first), "the other direction is free"


def test_activations_and_work_keep_a_node_busy_and_are_counted():
    with proloop.Network("pipeline", 3, switch=0.001) as net:
        arrive = net.send(0, 2, 120, depart=0.0, label="square")
        start = net.activate(2, arrive, "square")
        assert start == pytest.approx(arrive + 0.001)
        end = net.work(2, start, 0.002)
        assert net.work(2, start, 0.001) == pytest.approx(end + 0.001)
        assert net.time == pytest.approx(end + 0.001)
        stats = net.stats()
        assert (stats["messages"], stats["bytes"], stats["local_messages"]) == (1, 120, 0)
        assert stats["nodes"][2] == {"node": 2, "activations": 1, "busy": pytest.approx(0.004)}
        used = [link for link in stats["links"] if link["messages"]]
        assert [(link["source"], link["destination"]) for link in used] == [(0, 1), (1, 2)]
        kinds = [event["event"] for event in net.events()]
        assert kinds == ["transfer", "transfer", "message", "activation", "work", "work"]
        message = net.events()[2]
        assert (message["label"], message["bytes"], message["arrive"]) == ("square", 120, arrive)
        assert len(net.events(4)) == 2


def test_the_event_log_keeps_the_newest_events():
    with proloop.Network("pipeline", 2, event_log=100) as net:
        for _ in range(200):
            net.send(1, 1, 10)
        events = net.events()
        assert events[0]["event"] == "discarded" and events[0]["count"] == 100
        assert len(events) == 101


def test_the_pictures_are_svg(tmp_path):
    with proloop.Network("mesh", 2, 3) as net:
        net.send(0, 5, 1000)
        net.svg(tmp_path / "net.svg")
        assert "</svg>" in (tmp_path / "net.svg").read_text()
        assert "</svg>" in net.timeline_svg()


@pytest.mark.parametrize(
    ("arguments", "options", "error", "message"),
    [
        (("star", 4), {}, ValueError, "not a transputer topology: a topology is"),
        (("mesh", 3), {}, ValueError, "not a transputer topology"),
        (("hypercube", 5), {}, ValueError, "not a transputer topology"),
        (("ring", 5000), {}, ValueError, "the sizes of a topology are 0 to 4096"),
        (("ring", -1), {}, ValueError, "the sizes of a topology are 0 to 4096"),
        (("ring", 2.5), {}, TypeError, "integers"),
        (("wiring", 3, [(0, 1, 1, 3)]), {}, ValueError, "not connected"),
        (("wiring", 2, [(0, 4, 1, 3)]), {}, ValueError, "links 0 to 3"),
        (("wiring", 2, [(0, 1)]), {}, TypeError, r"\(a, la, b, lb\)"),
        (("ring", 4), {"link_rate": 0}, ValueError, "link_rate: a link rate is above 0"),
        (("ring", 4), {"startup": -1e-9}, ValueError, "startup: a delay is 0 to"),
        (("ring", 4), {"hop": math.inf}, ValueError, "hop: a delay is 0 to"),
        (("ring", 4), {"transfer": ("packets", 0)}, ValueError, "transfer: a packet has 1 to"),
        (("ring", 4), {"transfer": "wormhole"}, ValueError, "store_and_forward"),
        (("ring", 4), {"event_log": 5}, ValueError, "event_log: the event log keeps 100 to"),
    ],
)
def test_a_bad_network_is_refused_with_the_reason(arguments, options, error, message):
    with pytest.raises(error, match=message):
        proloop.Network(*arguments, **options)


def test_bad_calls_raise_and_change_nothing():
    with proloop.Network("pipeline", 4) as net:
        with pytest.raises(IndexError, match=r"node 4 is not in the network \(nodes 0 to 3\)"):
            net.route(0, 4)
        with pytest.raises(IndexError, match="node numbers are 0 or more"):
            net.send(-1, 0, 10)
        with pytest.raises(ValueError, match="a virtual time or duration is 0 to"):
            net.send(0, 1, 10, depart=-1)
        with pytest.raises(ValueError, match="a virtual time or duration is 0 to"):
            net.work(0, 0, math.nan)
        with pytest.raises(ValueError, match="network_payload"):
            net.transfer_time(-5, 0, 1)
        with pytest.raises(ValueError, match="network_payload"):
            net.transfer_time(1.5, 0, 1)
        with pytest.raises(ValueError, match="beyond"):
            proloop.Network("pipeline", 2, link_rate=1e-3).send(0, 1, 10**15)
        assert net.stats()["messages"] == 0 and net.events() == []


def test_a_closed_network_refuses_every_use_but_close():
    net = proloop.Network("ring", 3)
    net.close()
    net.close()
    assert net.closed
    for use in [lambda: net.nodes, lambda: net.route(0, 1), net.stats, net.svg]:
        with pytest.raises(ValueError, match="the network is closed"):
            use()
