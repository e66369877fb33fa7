"""Factories for the default planner and executor, used by the CLI and the services.

Imports are lazy so that a planner-only process never loads MuJoCo, and an
executor-only process never loads the parser.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING

from langrobot.errors import LangrobotError, choices
from langrobot.runtime import InstructionPlanner
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, load_scene

if TYPE_CHECKING:
    from langrobot.bt.executor import SimExecutor
    from langrobot.cell.views import CellViews
    from langrobot.planning.llm.config import LLMConfig


class PlannerKind(StrEnum):
    """Which planner turns instructions into plans (``--planner``, ``$LANGROBOT_PLANNER``)."""

    RULES = "rules"
    """The offline planner: no model, no network (the default)."""
    LLM = "llm"
    """A model on an OpenAI-compatible server (docs/llm.md)."""
    AUTO = "auto"
    """The offline planner first; the model only for instructions whose words it did not
    understand."""


PLANNER_ENV = "LANGROBOT_PLANNER"


def planner_kind(value: str | None = None, env: Mapping[str, str] | None = None) -> PlannerKind:
    """``value``, else ``$LANGROBOT_PLANNER``, else ``rules``; a bad name lists the choices."""
    env = os.environ if env is None else env
    name = value or env.get(PLANNER_ENV) or PlannerKind.RULES.value
    try:
        return PlannerKind(name.strip().lower())
    except ValueError:
        source = f"${PLANNER_ENV}" if not value else "--planner"
        raise LangrobotError(
            f"{source}: unknown planner {name!r}; allowed: {choices(k.value for k in PlannerKind)}"
        ) from None


def resolve_scene(path: str | None, seed: int | None) -> SceneSpec:
    """The scene a command asked for: a scene file or the default, with an optional seed override."""
    scene = load_scene(path) if path else DEFAULT_SCENE
    return scene.with_seed(seed) if seed is not None else scene


def default_planner(scene: SceneSpec | None = None) -> InstructionPlanner:
    """The offline rule-based planner (no LLM, no network)."""
    from langrobot.planning.rules import RulesPlanner

    return RulesPlanner(scene or DEFAULT_SCENE)


def make_planner(
    kind: PlannerKind | str,
    scene: SceneSpec | None = None,
    *,
    llm_config: LLMConfig | None = None,
    rules: InstructionPlanner | None = None,
) -> InstructionPlanner:
    """The planner of a kind. ``llm_config`` defaults to :func:`load_config` (file and
    environment); ``rules`` replaces the offline planner (a ``--pipeline`` module's).
    Raises :class:`~langrobot.errors.LLMError` when the LLM is asked for and not configured."""
    kind = PlannerKind(kind)
    rules = rules or default_planner(scene)
    if kind is PlannerKind.RULES:
        return rules
    from langrobot.planning.llm import AutoPlanner, LLMPlanner, load_config

    llm = LLMPlanner(llm_config or load_config(), scene=scene)
    return llm if kind is PlannerKind.LLM else AutoPlanner(rules, llm)


def default_executor(
    scene: SceneSpec | None = None,
    *,
    viewer: bool = False,
    noise_mm: float = 0.0,
    recovery: bool = True,
    scene_map_path: str | Path | None = None,
    history_path: str | Path | None = None,
) -> SimExecutor:
    """One simulated MuJoCo cell with the Behaviour Tree executor.

    This is the one place that builds the concrete cell: the executor (``bt``)
    only knows the ``Cell`` contract.
    """
    from langrobot.bt.executor import SimExecutor
    from langrobot.cell.sim import MujocoCell

    scene = scene or DEFAULT_SCENE
    cell = MujocoCell(scene, viewer=viewer)
    try:
        cell.check_rendering()  # no working OpenGL backend: a CellError naming MUJOCO_GL, now
    except BaseException:
        cell.close()
        raise
    return SimExecutor(
        scene,
        cell=cell,
        noise_mm=noise_mm,
        recovery=recovery,
        scene_map_path=scene_map_path,
        history_path=history_path,
    )


def cell_views(
    executor: SimExecutor, *, width: int = 320, height: int = 240, recording: bool = False
) -> CellViews:
    """Pictures of the executor's MuJoCo cell for people (dashboard frames, recordings):
    a ``langrobot.bus.frames.FrameSource``. Create it in the thread that runs the cell.
    ``recording``: the perspective view from the recordings' camera (the whole arm and
    the table in the picture)."""
    from langrobot.cell.sim import MujocoCell
    from langrobot.cell.views import RECORDING_CAMERA, CellViews, PerspectiveCamera

    if not isinstance(executor.cell, MujocoCell):
        raise TypeError(f"no views of a {type(executor.cell).__name__}: only of the MuJoCo cell")
    camera = RECORDING_CAMERA if recording else PerspectiveCamera()
    return CellViews(executor.cell, width=width, height=height, camera=camera)
