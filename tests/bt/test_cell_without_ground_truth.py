"""A cell without ground truth (as a real robot is): the record never guesses moves or final."""

from __future__ import annotations

import json
from pathlib import Path

from langrobot.bt.executor import SimExecutor
from langrobot.cell.interface import Cell, GroundTruth
from langrobot.world.scene import DEFAULT_SCENE
from record_schema import assert_valid_record

FIG18 = Path(__file__).resolve().parents[2] / "examples" / "plans" / "fig18_green_to_red.json"


class NoGroundTruth(Cell):
    """The real MuJoCo cell seen only through the ``Cell`` contract, like a real robot."""

    def __init__(self, inner: Cell):
        self.inner = inner
        self.layout = inner.layout

    def reset(self, scene=None):
        self.inner.reset(scene)

    def close(self):
        pass

    def time(self):
        return self.inner.time()

    def pick(self, x, y):
        return self.inner.pick(x, y)

    def place(self, x, y, release_z):
        return self.inner.place(x, y, release_z)

    def move_tool(self, x, y, z):
        return self.inner.move_tool(x, y, z)

    def go_home(self):
        return self.inner.go_home()

    def holding(self):
        return self.inner.holding()

    def proximity(self):
        return self.inner.proximity()

    def set_vacuum(self, on):
        self.inner.set_vacuum(on)

    def vacuum(self):
        return self.inner.vacuum()

    def capture(self):
        return self.inner.capture()

    def idle(self, sim_seconds):
        self.inner.idle(sim_seconds)


def test_moves_and_final_are_null_not_the_robots_memory(cell):
    cell.reset(DEFAULT_SCENE)
    blind = NoGroundTruth(cell)
    assert not isinstance(blind, GroundTruth)
    executor = SimExecutor(DEFAULT_SCENE, cell=blind)
    plan = json.loads(FIG18.read_text())
    record = assert_valid_record(executor.execute(plan))
    assert record["status"] == "succeeded"  # the skills' own sensor checks passed
    assert record["moves"] is None and record["final"] is None
    assert record["history"][0]["to"] == "red plane"  # what the robot believes it did
    second = assert_valid_record(executor.execute(plan | {"children": plan["children"][:1]}))
    assert second["scene"] is None  # the cell's state after the first run is not known
    executor.reset(DEFAULT_SCENE)
    assert cell.time() == 0.0
