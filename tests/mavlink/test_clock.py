"""The clocks the MAVLink loops run on and the in-memory link (fuzzysmc.mavlink.clock, .pipe)."""

from __future__ import annotations

from typing import Any

import pytest

from fuzzysmc.mavlink.clock import LockStep, LockStepError, Loop, Wait, WallClock, drive


class _Inbox:
    """A stand-in link: ``pending()`` while it holds items."""

    def __init__(self) -> None:
        self.items: list[Any] = []

    def pending(self) -> bool:
        return bool(self.items)


def test_lockstep_wakes_the_earliest_ties_in_order_and_input_at_once() -> None:
    clock, seen = LockStep(), []
    box = _Inbox()

    def sender() -> Loop[str]:
        yield Wait(None, 1.5)
        box.items.append("x")  # the reader, waiting until 10 s, must wake now
        yield Wait(None, 3.0)
        seen.append(("sender", clock.now()))
        return "sent"

    def reader() -> Loop[float]:
        yield Wait(box, 10.0)
        seen.append(("reader", clock.now(), box.items.pop()))
        yield Wait(None, 3.0)  # a tie with the sender at 3 s: the sender was given first
        seen.append(("reader", clock.now()))
        return clock.now()

    assert clock.run([sender(), reader()]) == ["sent", 3.0]
    assert seen == [("reader", 1.5, "x"), ("sender", 3.0), ("reader", 3.0)]


def test_lockstep_refuses_to_go_on_forever() -> None:
    def forever() -> Loop[None]:
        yield Wait(_Inbox(), float("inf"))

    with pytest.raises(LockStepError, match="waits forever"):
        LockStep().run([forever()])

    box = _Inbox()
    box.items.append(1)

    def spin() -> Loop[None]:
        while True:
            yield Wait(box, 5.0)  # input it never reads: it would wake for ever at the same time

    with pytest.raises(LockStepError, match="without time advancing"):
        LockStep(max_spins=50).run([spin()])

    def long() -> Loop[None]:
        t = 0.0
        while True:
            t += 1.0
            yield Wait(None, t)

    clock = LockStep(limit=10.0)
    with pytest.raises(LockStepError, match="limit"):
        clock.run([long()])
    assert clock.now() == 10.0


def test_lockstep_closes_the_others_when_one_fails() -> None:
    closed = []

    def other() -> Loop[None]:
        try:
            while True:
                yield Wait(None, 100.0)
        finally:
            closed.append(True)  # its cleanup runs (the bridge's sends neutral, writes its log)

    def failing() -> Loop[None]:
        yield Wait(None, 1.0)
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        LockStep().run([other(), failing()])
    assert closed == [True]


def test_drive_waits_on_the_wall_clock() -> None:
    clock = WallClock(speed=100.0)

    def loop() -> Loop[float]:
        yield Wait(None, 2.0)  # 20 ms of wall time
        return clock.now()

    assert drive(loop(), clock) >= 2.0
    with pytest.raises(ValueError, match="speed"):
        WallClock(0.0)


def test_the_memory_link_carries_mavlink_bytes_through_pymavlink_parsing() -> None:
    pytest.importorskip("pymavlink")
    from fuzzysmc.mavlink.pipe import memory_link_pair

    a, b = memory_link_pair((1, 1), (255, 191))
    assert not a.pending() and a.recv_msg() is None
    b.mav.manual_control_send(1, 0, 0, 321, 0, 0)
    b.write(b"\xfd\x09\x00\x00\x00garbage")  # one datagram of garbage
    b.mav.global_position_int_send(0, 0, 0, -1234, -1234, 0, 0, 5, 65535)
    assert a.pending()
    kinds = []
    while a.pending():
        msg = a.recv_msg()
        if msg is not None:
            kinds.append((msg.get_type(), msg.get_srcSystem(), msg.get_srcComponent()))
            if msg.get_type() == "MANUAL_CONTROL":
                assert msg.z == 321
    assert ("MANUAL_CONTROL", 255, 191) in kinds
    b.close()
    b.mav.manual_control_send(1, 0, 0, 500, 0, 0)  # a closed end sends nothing
    assert not a.pending()


class _Msg:
    def __init__(self, boot_ms: int | None) -> None:
        if boot_ms is not None:
            self.time_boot_ms = boot_ms


def test_autopilot_clock_follows_time_boot_ms_and_never_runs_ahead() -> None:
    import time

    from fuzzysmc.mavlink.clock import AutopilotClock

    clock = AutopilotClock(speed=1000.0, hold=0.1)  # the wall clock would run 1000 x faster
    assert clock.now() >= 0.0
    clock.observe(_Msg(30_000))
    t = clock.now()
    assert 30.0 <= t <= 30.1  # the autopilot's time, at most ``hold`` ahead
    time.sleep(0.002)  # 2 s at speed 1000: far more than the hold
    assert clock.now() == pytest.approx(30.1)  # stands still until the next message
    clock.observe(_Msg(29_000))  # an older message (another stream) never moves it back
    clock.observe(_Msg(None))  # a message without a boot time is ignored
    assert clock.now() == pytest.approx(30.1)
    clock.observe(_Msg(31_000))
    assert 31.0 <= clock.now() <= 31.1
    clock.sleep_until(1e9)  # returns: at most ``hold`` of autopilot time is waited
    with pytest.raises(ValueError, match="speed"):
        AutopilotClock(speed=0.0)
