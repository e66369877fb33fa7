"""ScanSearchArea's perception step: one camera frame plus the memory -> the scene map."""

from __future__ import annotations

import logging
import random
from dataclasses import dataclass, field
from typing import Any

from langrobot.cell.interface import CameraFrame
from langrobot.perception.merge import merge
from langrobot.perception.observe import DEFAULT_PARAMS, Observation, VisionParams, observe
from langrobot.perception.scene_map import scene_map_dict
from langrobot.world.layout import CellLayout
from langrobot.world.state import WorldState

log = logging.getLogger(__name__)


@dataclass
class ScanResult:
    """The outcome of a scan: the merged world state and its JSON scene map."""

    state: WorldState
    """The merged scene map as a world state (perceived x/y, ids kept from memory)."""
    scene_map: dict[str, Any]
    """The thesis's JSON form: ``scene_map``, ``plane_pos``, ``color_pos_dict``."""
    discrepancies: list[str] = field(default_factory=list)
    """Where the camera disagreed with the memory (the camera won), one sentence each."""
    detected: int = 0
    """Cube tops plus plates seen; 0 means the camera saw nothing usable."""
    observation: Observation | None = None
    """What the camera alone saw."""


def scan(
    frame: CameraFrame,
    memory: WorldState | None,
    layout: CellLayout,
    *,
    noise_mm: float = 0.0,
    rng: random.Random | None = None,
    params: VisionParams = DEFAULT_PARAMS,
) -> ScanResult:
    """Observe ``frame`` and merge it into ``memory`` (see :mod:`langrobot.perception.merge`).

    Raises :class:`~langrobot.errors.PerceptionError` when a stack is seen whose
    lower cubes the memory does not know.
    """
    obs = observe(frame, layout, noise_mm=noise_mm, rng=rng, params=params)
    state, notes = merge(obs, memory, layout)
    for note in notes:
        log.info("scene map: %s", note)
    for note in obs.rejected:
        log.debug("perception: %s", note)
    return ScanResult(
        state=state,
        scene_map=scene_map_dict(state, obs.plates, layout),
        discrepancies=notes,
        detected=len(obs.cubes) + len(obs.plates),
        observation=obs,
    )
