"""The blackboard panel: what a person wants from the running tree's blackboard.

Three lines beside the tree: the cube on the suction cup, where the running step
puts it (or the stack being built), and the last detection (the cube the last
search found, with its position and source). Taken from ``P blackboard`` while a run
goes on (docs/redis.md), and from the run record in a replay
(:mod:`langrobot.web.replay`).
"""

from __future__ import annotations

import re
from typing import Any

from langrobot.runtime import JSON

_TARGET = re.compile(r"\btarget_loc=([^,)]+)")


def _cube(entry: Any) -> str | None:
    if not isinstance(entry, dict) or not entry.get("cube"):
        return None
    text = f"{entry['cube']} ({entry.get('color', '?')})"
    return text + (f" from {entry['from']}" if entry.get("from") else "")


def held_of(bb: JSON) -> str | None:
    """``green-1 (green) from center``: the cube the skills hold, or None."""
    if not bb.get("picked_up"):
        return None
    history = bb.get("pickup_history")
    last = history[-1] if isinstance(history, list) and history else None
    return _cube(last) or "a cube"


def target_of(bb: JSON, running_step: str | None) -> str | None:
    """Where the cube goes: the running step's ``target_loc``, else the stack being built
    (``green plane, next: blue``), else None."""
    if running_step:
        match = _TARGET.search(running_step)
        if match:
            return match[1].strip()
    where = bb.get("stack_target_loc")
    if not where:
        return None
    colour = bb.get("stack_target_color")
    return f"{where}, next: {colour}" if colour else str(where)


def detection_of(bb: JSON) -> str | None:
    """``green at (0.41, -0.11, 0.02) on the surface``: the last search's cube, or None."""
    found = bb.get("current_color_pos")
    if not isinstance(found, list | tuple) or len(found) != 2:
        return None
    colour, xyz = found
    where = ""
    if isinstance(xyz, list | tuple) and all(isinstance(v, int | float) for v in xyz):
        where = " at (" + ", ".join(f"{float(v):.2f}" for v in xyz) + ")"
    source = bb.get("current_color_source")
    return f"{colour}{where}" + (f" on the {source}" if source else "")


def board_summary(bb: JSON, running_step: str | None = None) -> JSON:
    """``{held, target, detection}`` (each a short text or None) from a blackboard."""
    return {
        "held": held_of(bb),
        "target": target_of(bb, running_step),
        "detection": detection_of(bb),
    }


def running_step(tree: JSON | None) -> str | None:
    """The name of the step a live tree (``P tree``) is running, or None."""
    nodes = (tree or {}).get("nodes") or []
    return next(
        (
            str(n.get("name"))
            for n in nodes[1:]
            if isinstance(n, dict) and n.get("status") == "RUNNING"
        ),
        None,
    )
