"""Running a bus service as a process: signal handling and the pluggable pipeline."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import signal
import threading
from types import ModuleType
from typing import Any, Protocol, runtime_checkable

log = logging.getLogger(__name__)

ENV_PIPELINE = "LANGROBOT_PIPELINE"
DEFAULT_PIPELINE = "langrobot.pipeline"


def add_pipeline_arguments(parser: argparse.ArgumentParser) -> None:
    """``--pipeline MODULE`` (the scene arguments are the command line's own)."""
    parser.add_argument(
        "--pipeline",
        metavar="MODULE",
        default=os.environ.get(ENV_PIPELINE, DEFAULT_PIPELINE),
        help="module providing default_planner(scene) and default_executor(scene, viewer=...) "
        f"(default ${ENV_PIPELINE} or {DEFAULT_PIPELINE})",
    )


@runtime_checkable
class ResolvesScene(Protocol):
    """A ``--pipeline`` module's optional hook: the scene the command line's ``--scene`` /
    ``--seed`` name (without it: :func:`langrobot.pipeline.resolve_scene`)."""

    def resolve_scene(self, path: str | None, seed: int | None) -> Any: ...


def pipeline_module(args: argparse.Namespace) -> ModuleType:
    return importlib.import_module(getattr(args, "pipeline", None) or DEFAULT_PIPELINE)


def scene_of(args: argparse.Namespace, module: ModuleType) -> Any:
    if isinstance(module, ResolvesScene):
        return module.resolve_scene(getattr(args, "scene", None), getattr(args, "seed", None))
    from langrobot.pipeline import resolve_scene

    return resolve_scene(getattr(args, "scene", None), getattr(args, "seed", None))


def serve_until_signal(service: Any) -> None:
    """``service.serve(stop)`` in this (main) thread; SIGTERM or SIGINT sets ``stop``.

    The executor halts a running plan at its next tick and stores its record first.
    A second signal exits at once.
    """
    stop = threading.Event()
    previous: dict[int, Any] = {}

    def handler(signum: int, _frame: Any) -> None:
        if stop.is_set():
            raise KeyboardInterrupt
        log.warning("%s: %s received, shutting down", service.name, signal.Signals(signum).name)
        stop.set()

    for sig in (signal.SIGTERM, signal.SIGINT):
        previous[sig] = signal.signal(sig, handler)
    try:
        service.serve(stop)
    except KeyboardInterrupt:
        log.warning("%s: second signal, exiting at once", service.name)
    finally:
        for sig, h in previous.items():
            signal.signal(sig, h)
