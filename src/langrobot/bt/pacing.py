"""Pacing: the executor's tick loop waits against the simulated clock, so a person can
watch a run at real time, x2 or x10, pause it and resume it (docs/execution.md "Pacing").

After every tick the executor asks :class:`Pacer` to wait until the wall clock has
caught up with the simulated time at the current :class:`~langrobot.runtime.Pace`
(``wall = wall0 + (sim - sim0) / speed``). A change of speed, a resume after a pause,
and a fall behind of more than :data:`MAX_LAG_S` start the reckoning again from the
present tick, so the run never rushes to make up for lost time. Pacing only waits:
the same ticks run in the same order at every speed, so the record is the same apart
from its wall-clock timings. While it waits it keeps asking ``should_stop``, so Stop
works during a pause and during a slow run.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from langrobot.runtime import Pace

MAX_LAG_S = 0.25
"""Behind the wall clock by more than this (a slow tick, a loaded machine): catch up no
further, go on from now."""
POLL_S = 0.02
"""Longest single wait: how often a stop or a new pace is looked at while waiting."""

wall_clock: Callable[[], float] = time.monotonic
"""The wall clock a :class:`Pacer` uses unless given one (tests replace it)."""
wall_sleep: Callable[[float], None] = time.sleep
"""How a :class:`Pacer` waits unless given a way (tests replace it)."""


class Pacer:
    """Waits after each tick so that simulated time runs at the asked pace.

    Args:
        pace: the current pace (asked after every tick and while waiting); None or a
            pace without speed: no wait.
        clock: wall clock (monotonic seconds; default :data:`wall_clock`).
        sleep: how to wait (default :data:`wall_sleep`); tests pass one that advances their
            clock.
    """

    def __init__(
        self,
        pace: Callable[[], Pace | None],
        *,
        clock: Callable[[], float] | None = None,
        sleep: Callable[[float], None] | None = None,
    ) -> None:
        self.pace = pace
        self.clock = clock or wall_clock
        self.sleep = sleep or wall_sleep
        self.waited = 0.0
        """Wall seconds spent waiting (pauses included)."""
        self._anchor: tuple[float, float] | None = None
        """(simulated time, wall time) the reckoning starts from."""
        self._speed: float | None = None

    def after_tick(self, sim: float, should_stop: Callable[[], bool]) -> None:
        """Wait until the wall clock reaches simulated time ``sim`` at the current pace, or
        until a stop is asked; while paused, wait for the resume."""
        pace = self.pace() or Pace()
        if pace.paused:
            pace = self._pause(should_stop)
            if pace is None:
                return
        if pace.speed is None:
            self._anchor = None
            return
        now = self.clock()
        if self._anchor is None or pace.speed != self._speed:
            self._anchor, self._speed = (sim, now), pace.speed
            return
        sim0, wall0 = self._anchor
        target = wall0 + (sim - sim0) / pace.speed
        if now - target > MAX_LAG_S:
            self._anchor = (sim, now)
            return
        while (left := target - self.clock()) > 0:
            if should_stop():
                return
            self._wait(min(left, POLL_S))
            again = self.pace() or Pace()
            if again.speed != pace.speed or again.paused:
                self._anchor = None  # a new pace: reckon again from the next tick
                return

    def _pause(self, should_stop: Callable[[], bool]) -> Pace | None:
        """Wait while paused; the pace it was resumed with, or None when stopped."""
        while True:
            if should_stop():
                return None
            self._wait(POLL_S)
            pace = self.pace() or Pace()
            if not pace.paused:
                self._anchor = None  # resumed: go on from now
                return pace

    def _wait(self, seconds: float) -> None:
        self.waited += seconds
        self.sleep(seconds)
