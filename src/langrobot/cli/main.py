"""The ``langrobot`` command: one subcommand per module in :data:`SUBCOMMANDS`.

Each subcommand module defines ``register(subparsers) -> None`` (adding its parser
with ``set_defaults(handler=...)``) and a handler ``(args) -> int`` exit code.
Exit codes are shared by every subcommand (:class:`ExitCode`).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
from enum import IntEnum

from langrobot.errors import LangrobotError


class ExitCode(IntEnum):
    """Exit status of every ``langrobot`` subcommand."""

    OK = 0
    """The job succeeded (for a run: the task was executed and the tree ended in SUCCESS)."""
    FAILED = 1
    """Execution ran and failed (FAILURE, timeout, stopped)."""
    USAGE = 2
    """Bad usage or bad input (unknown option, unreadable or invalid file)."""
    REJECTED = 3
    """The planner refused or the validator rejected the plan: nothing moved."""
    UNAVAILABLE = 4
    """A service the command needs (Redis) could not be reached."""


SUBCOMMANDS: list[str] = [
    "langrobot.cli.scene_cmd",
    "langrobot.cli.plan_cmd",
    "langrobot.cli.run_cmd",
    "langrobot.cli.planner_cmd",
    "langrobot.cli.executor_cmd",
    "langrobot.cli.submit_cmd",
    "langrobot.cli.stop_cmd",
    "langrobot.cli.execute_cmd",
]
"""Modules that register subcommands, in help order."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="langrobot",
        description="Program a simulated robot cell in plain language.",
    )
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    parser = build_parser()
    args = parser.parse_args(argv)
    level = [logging.WARNING, logging.INFO, logging.DEBUG][min(args.verbose, 2)]
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return ExitCode.USAGE
    try:
        return int(handler(args))
    except LangrobotError as exc:
        print(f"langrobot {args.command}: error: {exc}", file=sys.stderr)
        return ExitCode.USAGE


if __name__ == "__main__":
    sys.exit(main())
