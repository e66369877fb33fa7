"""Factories for the default planner and executor, used by the CLI and the services.

Imports are lazy so that a planner-only process never loads MuJoCo, and an
executor-only process never loads the parser.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from langrobot.runtime import InstructionPlanner
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, load_scene

if TYPE_CHECKING:
    from langrobot.bt.executor import SimExecutor


def resolve_scene(path: str | None, seed: int | None) -> SceneSpec:
    """The scene a command asked for: a scene file or the default, with an optional seed override."""
    scene = load_scene(path) if path else DEFAULT_SCENE
    return scene.with_seed(seed) if seed is not None else scene


def default_planner(scene: SceneSpec | None = None) -> InstructionPlanner:
    """The offline rule-based planner (no LLM, no network)."""
    from langrobot.planning.rules import RulesPlanner

    return RulesPlanner(scene or DEFAULT_SCENE)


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
    return SimExecutor(
        scene,
        cell=cell,
        noise_mm=noise_mm,
        recovery=recovery,
        scene_map_path=scene_map_path,
        history_path=history_path,
    )


def cell_views(executor: SimExecutor, *, width: int = 320, height: int = 240):
    """Pictures of the executor's MuJoCo cell for people (dashboard frames, recordings):
    a ``langrobot.bus.frames.FrameSource``. Create it in the thread that runs the cell."""
    from langrobot.cell.sim import MujocoCell
    from langrobot.cell.views import CellViews

    if not isinstance(executor.cell, MujocoCell):
        raise TypeError(f"no views of a {type(executor.cell).__name__}: only of the MuJoCo cell")
    return CellViews(executor.cell, width=width, height=height)
