"""What the bus writes for values JSON has no type for (bus/messages.py ``dumps``)."""

from __future__ import annotations

import json
from dataclasses import dataclass

from langrobot.bus.messages import dumps
from langrobot.world.locations import Color


@dataclass
class _Point:
    x: int

    def to_dict(self) -> dict[str, int]:
        return {"x": self.x}


def test_sets_tuples_enums_and_to_dict_objects_become_json() -> None:
    value = {"s": frozenset({3}), "t": (1, 2), "c": Color.RED, "p": _Point(4)}
    assert json.loads(dumps(value)) == {"s": [3], "t": [1, 2], "c": "red", "p": {"x": 4}}


def test_anything_else_is_written_as_its_text() -> None:
    assert json.loads(dumps({"o": 1.5j})) == {"o": "1.5j"}
