"""Pacing: the executor's tick loop waits against the simulated clock (a fake wall clock
here: no real sleep), and the run is the same at every speed apart from its timings."""

from __future__ import annotations

import pytest

from langrobot.bt import pacing
from langrobot.bt.pacing import MAX_LAG_S, Pacer
from langrobot.bt.watch import Watch
from langrobot.pipeline import default_executor
from langrobot.runtime import ExecutionHooks, Pace, parse_speed

PLAN = {
    "children": [
        {"behaviour": "TargetedSearch", "target_color": "green", "zone": "any"},
        {"behaviour": "PickUpCube"},
        {"behaviour": "PlaceCube", "target_loc": "red plane"},
    ]
}


class FakeWall:
    """A wall clock that moves only when slept on."""

    def __init__(self) -> None:
        self.now = 100.0
        self.sleeps: list[float] = []
        self.on_sleep = None

    def clock(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        assert seconds > 0
        self.sleeps.append(seconds)
        self.now += seconds
        if self.on_sleep is not None:
            self.on_sleep()


def _never() -> bool:
    return False


def test_real_time_waits_until_the_wall_clock_matches_the_simulated_clock():
    wall = FakeWall()
    pacer = Pacer(lambda: Pace(speed=1.0), clock=wall.clock, sleep=wall.sleep)
    pacer.after_tick(0.1, _never)  # the first tick sets the reckoning: no wait
    assert wall.now == 100.0
    for k in range(2, 12):
        pacer.after_tick(0.1 * k, _never)
        assert wall.now == pytest.approx(100.0 + 0.1 * (k - 1))


@pytest.mark.parametrize(("speed", "expected"), [(2.0, 0.5), (10.0, 0.1), (0.5, 2.0)])
def test_a_speed_divides_the_wait(speed, expected):
    wall = FakeWall()
    pacer = Pacer(lambda: Pace(speed=speed), clock=wall.clock, sleep=wall.sleep)
    pacer.after_tick(0.0, _never)
    pacer.after_tick(1.0, _never)
    assert wall.now - 100.0 == pytest.approx(expected)


def test_as_fast_as_possible_never_waits():
    wall = FakeWall()
    for pace in (None, Pace()):
        pacer = Pacer(lambda p=pace: p, clock=wall.clock, sleep=wall.sleep)
        for k in range(10):
            pacer.after_tick(float(k), _never)
    assert wall.sleeps == []


def test_a_pause_holds_until_resumed_and_the_reckoning_starts_again():
    wall = FakeWall()
    pace = {"now": Pace(speed=1.0, paused=True)}
    pacer = Pacer(lambda: pace["now"], clock=wall.clock, sleep=wall.sleep)

    def resume_after_a_while() -> None:
        if wall.now >= 105.0:
            pace["now"] = Pace(speed=1.0)

    wall.on_sleep = resume_after_a_while
    pacer.after_tick(0.1, _never)
    assert wall.now >= 105.0  # held for the five seconds of the pause
    resumed = wall.now
    pacer.after_tick(0.2, _never)  # the reckoning starts again at the resume
    assert wall.now == pytest.approx(resumed + 0.1)
    pacer.after_tick(0.3, _never)
    assert wall.now == pytest.approx(resumed + 0.2)


def test_a_stop_ends_a_pause_and_a_wait():
    wall = FakeWall()
    stop = {"asked": False}
    pacer = Pacer(lambda: Pace(paused=True), clock=wall.clock, sleep=wall.sleep)

    def ask_after_a_while() -> None:
        stop["asked"] = wall.now >= 101.0

    wall.on_sleep = ask_after_a_while
    pacer.after_tick(0.1, lambda: stop["asked"])
    assert 101.0 <= wall.now < 101.1
    slow = Pacer(lambda: Pace(speed=0.01), clock=wall.clock, sleep=wall.sleep)
    slow.after_tick(0.0, _never)
    stop["asked"] = False
    start = wall.now
    wall.on_sleep = lambda: stop.update(asked=wall.now >= start + 1.0)
    slow.after_tick(1.0, lambda: stop["asked"])  # would wait 100 s
    assert wall.now - start < 1.1


def test_falling_behind_does_not_make_the_run_rush_later():
    wall = FakeWall()
    pacer = Pacer(lambda: Pace(speed=1.0), clock=wall.clock, sleep=wall.sleep)
    pacer.after_tick(0.0, _never)
    wall.now += 2.0  # a tick that took two wall seconds
    pacer.after_tick(0.1, _never)
    assert wall.sleeps == []
    pacer.after_tick(0.2, _never)  # reckoned from the slow tick, not from the start
    assert wall.now == pytest.approx(102.1)
    assert MAX_LAG_S < 2.0


def test_a_new_speed_takes_effect_from_the_next_tick():
    wall = FakeWall()
    pace = {"now": Pace(speed=1.0)}
    pacer = Pacer(lambda: pace["now"], clock=wall.clock, sleep=wall.sleep)
    pacer.after_tick(0.0, _never)
    pacer.after_tick(1.0, _never)
    assert wall.now == pytest.approx(101.0)
    pace["now"] = Pace(speed=10.0)
    pacer.after_tick(2.0, _never)  # a new reckoning
    pacer.after_tick(3.0, _never)
    assert wall.now == pytest.approx(101.1)


@pytest.mark.parametrize(
    ("text", "speed"),
    [("1", 1.0), ("real", 1.0), ("x2", 2.0), ("10", 10.0), ("max", None), ("0", None)],
)
def test_speed_words(text, speed):
    assert parse_speed(text).speed == speed


@pytest.mark.parametrize("text", ["fast-ish", "-1", "0.001", "5000", ""])
def test_bad_speeds_say_what_is_allowed(text):
    with pytest.raises(ValueError, match="real time"):
        parse_speed(text)


def test_a_pace_read_from_anything_is_safe():
    assert Pace.from_dict({"speed": 2, "paused": True}) == Pace(speed=2.0, paused=True)
    assert Pace.from_dict({"speed": "2", "paused": "yes"}) == Pace()
    assert Pace.from_dict(None) == Pace()
    assert Pace(speed=1.0, paused=True).describe() == "real time, paused"


def _comparable(record: dict) -> dict:
    out = {k: v for k, v in record.items() if k not in ("id", "created", "run_id")}
    out["execution"] = {k: v for k, v in record["execution"].items() if k != "wall_seconds"}
    return out


def test_a_paced_run_has_the_same_record_as_an_unpaced_one(monkeypatch):
    wall = FakeWall()
    monkeypatch.setattr(pacing, "wall_clock", wall.clock)
    monkeypatch.setattr(pacing, "wall_sleep", wall.sleep)
    paces = [Pace(speed=1.0), Pace(speed=1.0, paused=True), Pace(speed=10.0), Pace(speed=2.0)]
    ticks = {"n": 0}

    def pace() -> Pace:  # the pace changes as the run goes on: paused for a while, too
        ticks["n"] += 1
        return paces[(ticks["n"] // 15) % len(paces)]

    plain = default_executor(None)
    paced = default_executor(None)
    try:
        a = plain.execute(PLAN, instruction="move green", hooks=Watch().hooks())
        watch = Watch()
        hooks = watch.hooks()
        b = paced.execute(
            PLAN,
            instruction="move green",
            hooks=ExecutionHooks(on_event=hooks.on_event, on_tick=hooks.on_tick, pace=pace),
        )
    finally:
        plain.cell.close()
        paced.cell.close()
    assert a["status"] == b["status"] == "succeeded"
    assert _comparable(a) == _comparable(b)
    assert wall.now - 100.0 > 1.0  # it did wait (the fake wall moves only when slept on)


@pytest.mark.parametrize("command", ["run", "shell", "serve", "executor"])
def test_a_bad_speed_is_a_usage_error(command, capsys):
    from langrobot.cli.main import main

    args = [command, "--speed", "soon"] + (["x"] if command == "run" else [])
    with pytest.raises(SystemExit) as exc:
        main(args)
    assert exc.value.code == 2
    assert "--speed" in capsys.readouterr().err
