"""The scan step of the skills: camera frame -> perception -> memory, and the scene map JSON.

:func:`perceive` takes an overhead image, hands it to :func:`langrobot.perception.scan`
together with the memory, and makes the merged state the new memory, keeping the
executor's bookkeeping (held cube, stacking sequence, moves) that a camera cannot
see. :func:`scene_map_json` renders the memory in perception's scene map form
(the thesis's ``scene_map``, ``plane_pos``, ``color_pos_dict``), the form that is
written to the blackboard and persisted between commands.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

from langrobot.perception import scan, scene_map_dict
from langrobot.perception.observe import SeenPlate
from langrobot.runtime import JSON
from langrobot.skills.context import Memory, SkillContext
from langrobot.world.layout import CellLayout
from langrobot.world.locations import Color, Plate, is_plate
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)


@dataclass
class ScanOutcome:
    """What one scan saw."""

    detected: int
    """Cube tops plus plates the camera saw (0: nothing usable)."""
    discrepancies: list[str] = field(default_factory=list)
    """Where the camera disagreed with the memory (the camera won)."""


def merge_bookkeeping(seen: WorldState, old: WorldState) -> WorldState:
    """The scanned state with what a camera cannot know copied over from memory."""
    cubes = dict(old.cubes)
    cubes.update(seen.cubes)
    held = old.held
    if held is not None and any(held in p.cubes for p in seen.piles):
        held = None  # the camera sees the cube lying somewhere: it is not held any more
    return WorldState(
        cubes=cubes,
        piles=list(seen.piles),
        seed=old.seed,
        layout=old.layout,
        held=held,
        held_from=old.held_from if held is not None else None,
        selected=None,
        color_order=old.color_order,
        stack_index=old.stack_index,
        stack_target_loc=old.stack_target_loc,
        random_placements=old.random_placements,
        moves=list(old.moves),
    )


def perceive(ctx: SkillContext) -> ScanOutcome:
    """Take an image, run perception on it and replace the memory's state by the result.

    The arm must be out of the camera's view (the skills move it home first).
    """
    memory = ctx.memory
    frame = ctx.cell.capture()
    result = scan(frame, memory.state, ctx.cell.layout, noise_mm=ctx.noise_mm, rng=ctx.rng)
    memory.state = merge_bookkeeping(result.state, memory.state)
    memory.perceived = True
    if result.observation is not None and result.observation.plates:
        memory.plates = list(result.observation.plates)
    memory.discrepancies = list(result.discrepancies)
    memory.scans += 1
    if result.discrepancies:
        log.info("scan discrepancies: %s", "; ".join(result.discrepancies))
    return ScanOutcome(detected=int(result.detected), discrepancies=list(result.discrepancies))


def nominal_plates(layout: CellLayout) -> list[SeenPlate]:
    """The plates where the layout puts them (``plane_pos`` before the first scan)."""
    out = []
    for plate in Plate:
        x, y = layout.center_of(plate)
        out.append(SeenPlate(plate, (x, y, layout.support_z(plate)), (0.0, 0.0), 0))
    return out


def cube_xyz(state: WorldState, cube_id: str) -> list[float] | None:
    """World (x, y, z of the centre) of a resting cube as the memory knows it."""
    pile = state.pile_of(cube_id)
    if pile is None:
        return None
    level = pile.cubes.index(cube_id)
    z = state.layout.cube_center_z(pile.location, level)
    return [round(pile.xy[0], 4), round(pile.xy[1], 4), round(z, 4)]


def source_of(state: WorldState, cube_id: str) -> str:
    """The thesis's ``current_color_source``: ``surface``, ``stack`` or ``storage``."""
    pile = state.pile_of(cube_id)
    if pile is None:
        return "held"
    if pile.location == Plate.STORAGE:
        return "storage"
    on_stack = is_plate(pile.location) or pile.cubes.index(cube_id) > 0
    return "stack" if on_stack else "surface"


def scene_map_json(memory: Memory, colors: list[Color] | None = None) -> JSON:
    """The memory in perception's scene map form, plus ``held`` (the id on the suction cup),
    ``held_cube`` (``{"id", "color", "picked_from"}`` or null) and ``perceived``.

    ``colors`` restricts the cube entries and ``color_pos_dict`` to those colours.
    """
    state = memory.state
    plates = memory.plates or nominal_plates(state.layout)
    data = scene_map_dict(state, plates, state.layout)
    if colors is not None:
        keep = {c.value for c in colors}
        data["scene_map"] = [e for e in data["scene_map"] if e["color"] in keep]
        data["color_pos_dict"] = {k: v for k, v in data["color_pos_dict"].items() if k in keep}
    data["held"] = state.held
    data["held_cube"] = (
        {
            "id": state.held,
            "color": state.color_of(state.held).value,
            "picked_from": state.held_from.value if state.held_from else None,
        }
        if state.held is not None
        else None
    )
    data["perceived"] = memory.perceived
    return data
