"""Factories for the default planner and executor, used by the CLI and the services.

Imports are lazy so that a planner-only process never loads MuJoCo, and an
executor-only process never loads the parser.
"""

from __future__ import annotations

from pathlib import Path

from langrobot.runtime import InstructionPlanner, PlanExecutor
from langrobot.world.scene import DEFAULT_SCENE, SceneSpec, load_scene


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
    scene_map_path: str | Path | None = None,
) -> PlanExecutor:
    """One simulated MuJoCo cell with the Behaviour Tree executor."""
    from langrobot.bt.executor import SimExecutor

    kwargs = {"viewer": viewer, "noise_mm": noise_mm}
    if scene_map_path is not None:
        kwargs["scene_map_path"] = scene_map_path
    return SimExecutor(scene or DEFAULT_SCENE, **kwargs)
