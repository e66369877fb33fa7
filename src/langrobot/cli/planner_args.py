"""``--planner rules|llm|auto`` and the LLM options, shared by plan, run, planner and submit."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, TextIO

from langrobot.pipeline import PLANNER_ENV, PlannerKind, make_planner, planner_kind
from langrobot.runtime import InstructionPlanner
from langrobot.world.scene import SceneSpec

if TYPE_CHECKING:
    from langrobot.planning.llm.config import LLMConfig

log = logging.getLogger(__name__)


def add_planner_arguments(p: argparse.ArgumentParser, *, llm_options: bool = True) -> None:
    """``--planner``; with ``llm_options`` also ``--llm-config``, ``--llm-cache``, ``--llm-mode``."""
    p.add_argument(
        "--planner",
        choices=[k.value for k in PlannerKind],
        default=None,
        help=f"rules (offline, the default), llm (a model, docs/llm.md) or auto (rules first, "
        f"the model for what they do not understand); default ${PLANNER_ENV} or rules",
    )
    if not llm_options:
        return
    p.add_argument(
        "--llm-config",
        metavar="FILE",
        help="LLM config file (TOML); default $LANGROBOT_LLM_CONFIG or "
        "~/.config/langrobot/llm.toml",
    )
    p.add_argument(
        "--llm-cache",
        metavar="DIR",
        help="answer repeated LLM requests from this folder, and store new answers in it",
    )
    p.add_argument(
        "--llm-mode",
        choices=["program", "skills"],
        default=None,
        help="what the model writes: a task program (default) or the skill plan",
    )
    p.add_argument(
        "--llm-deadline",
        metavar="SECONDS",
        type=float,
        default=None,
        help="planning one instruction with the model ends within this many seconds "
        "(every attempt and retry); default $LANGROBOT_LLM_DEADLINE, deadline_s or 300",
    )


class ProgressLine:
    """Prints "model writing: 180 tokens, 9 s" (or "model reading the prompt: 30 s"
    before the first token) to ``stream`` while an answer streams in: when an answer's
    first token comes, then at most every ``every_s`` seconds."""

    def __init__(self, stream: TextIO | None = None, every_s: float = 5.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.every_s = every_s
        self._last = -float("inf")
        self._tokens = 0

    def __call__(self, tokens: int, seconds: float) -> None:
        now = time.monotonic()
        first = tokens > 0 and self._tokens == 0 or tokens < self._tokens
        self._tokens = tokens
        if not first and now - self._last < self.every_s:
            return
        self._last = now
        if tokens:
            text = f"model writing: {tokens} token{'s' if tokens != 1 else ''}, {seconds:.0f} s"
        else:
            text = f"model reading the prompt: {seconds:.0f} s"
        print(text, file=self.stream, flush=True)


RULES_DESCRIPTION = "rules (offline; no LLM configured)"


@dataclass(frozen=True)
class PlannerChoice:
    """The planner the options ask for, before it is built: enough to name it (building
    the offline planner reads its grammar; the LLM planner loads the model's SDK)."""

    kind: PlannerKind
    llm_config: LLMConfig | None = None
    """The model's settings, for ``llm`` and ``auto``."""
    module: ModuleType | None = None
    """A ``--pipeline`` module whose ``default_planner`` stands in for the offline planner."""

    def describe(self) -> str:
        """One line naming the planner, for progress output (never a key)."""
        if self.kind is PlannerKind.RULES or self.llm_config is None:
            return RULES_DESCRIPTION
        if self.kind is PlannerKind.AUTO:
            return f"auto (offline planner first; {self.llm_config.describe()} for the rest)"
        return f"llm {self.llm_config.describe()}"

    def build(self, scene: SceneSpec | None, *, progress: bool = False) -> InstructionPlanner:
        """The planner; with ``progress`` its model's answers print a :class:`ProgressLine`."""
        rules = self.module.default_planner(scene) if self.module is not None else None
        if self.kind is PlannerKind.RULES:
            return rules if rules is not None else make_planner(self.kind, scene)
        planner = make_planner(self.kind, scene, llm_config=self.llm_config, rules=rules)
        from langrobot.planning.llm import AutoPlanner, LLMPlanner

        llm = planner.llm if isinstance(planner, AutoPlanner) else planner
        if progress and isinstance(llm, LLMPlanner):
            llm.progress = ProgressLine()
        return planner


def planner_choice(
    args: argparse.Namespace,
    module: ModuleType | None = None,
    kind: PlannerKind | str | None = None,
) -> PlannerChoice:
    """What ``--planner`` (or ``kind``) and the LLM options ask for. Raises
    ``LangrobotError`` (exit 2) for a bad choice or a bad LLM configuration."""
    kind = PlannerKind(kind) if kind is not None else planner_kind(getattr(args, "planner", None))
    if kind is PlannerKind.RULES:
        return PlannerChoice(kind, module=module)
    from langrobot.planning.llm.config import load_config

    config = load_config(
        getattr(args, "llm_config", None),
        cache_dir=getattr(args, "llm_cache", None),
        mode=getattr(args, "llm_mode", None),
        deadline_s=getattr(args, "llm_deadline", None),
    )
    config.require_model()  # no model: the error comes before anything is printed
    return PlannerChoice(kind, llm_config=config, module=module)


def planner_from_args(
    args: argparse.Namespace,
    scene: SceneSpec | None,
    module: ModuleType | None = None,
    kind: PlannerKind | str | None = None,
) -> InstructionPlanner:
    """The planner the options ask for, built (see :func:`planner_choice`)."""
    return planner_choice(args, module, kind).build(scene)


def describe_planner(planner: InstructionPlanner) -> str:
    """One line naming a built planner, for progress output (never a key)."""
    from langrobot.planning.llm import AutoPlanner, LLMPlanner

    if isinstance(planner, AutoPlanner):
        inner = describe_planner(planner.llm)
        return f"auto (offline planner first; {inner.removeprefix('llm ')} for the rest)"
    if isinstance(planner, LLMPlanner):
        return f"llm {planner.config.describe()}"
    return RULES_DESCRIPTION


def planner_exit_code(record: dict) -> int | None:
    """Exit 4 when nothing ran because the LLM server could not be used (else None)."""
    from langrobot.cli.common import ExitCode

    planning = record.get("planning") or {}
    if record.get("status") == "rejected" and planning.get("error"):
        return int(ExitCode.UNAVAILABLE)
    return None


def llm_planner_factories(scene: SceneSpec | None) -> dict[str, Callable[[], InstructionPlanner]]:
    """``llm`` and ``auto`` planner factories when an LLM model is configured (file or
    environment), else none: for choosers such as the dashboard."""
    from langrobot.errors import LLMError
    from langrobot.planning.llm import load_config

    try:
        config = load_config()
    except LLMError as exc:
        log.warning("LLM planners not offered: %s", exc)
        return {}
    if not config.model:
        return {}
    return {
        "llm": lambda: make_planner(PlannerKind.LLM, scene, llm_config=config),
        "auto": lambda: make_planner(PlannerKind.AUTO, scene, llm_config=config),
    }
