"""The ``langrobot`` command: one subcommand per module in :data:`SUBCOMMANDS`.

Each subcommand module defines ``register(subparsers) -> None`` (adding its parser
through :func:`langrobot.cli.common.add_parser`, with ``set_defaults(handler=...)``)
and a handler ``(args) -> int`` exit code. Exit codes are shared by every
subcommand (:class:`~langrobot.cli.common.ExitCode`).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

from langrobot.cli.common import ExitCode, exit_codes_help, verbosity
from langrobot.errors import CellError, LangrobotError, PerceptionError

__all__ = ["ExitCode", "SUBCOMMANDS", "build_parser", "main", "package_version"]

SUBCOMMANDS: list[str] = [
    "langrobot.cli.scene_cmd",
    "langrobot.cli.plan_cmd",
    "langrobot.cli.run_cmd",
    "langrobot.cli.planner_cmd",
    "langrobot.cli.executor_cmd",
    "langrobot.cli.submit_cmd",
    "langrobot.cli.stop_cmd",
    "langrobot.cli.execute_cmd",
    "langrobot.cli.serve_cmd",
    "langrobot.cli.shell_cmd",
    "langrobot.cli.bench_cmd",
    "langrobot.cli.worker_cmd",
]
"""Modules that register subcommands, in help order."""


def package_version() -> str:
    """The installed package's version (pyproject.toml is the one place it is written)."""
    import langrobot

    return langrobot.__version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="langrobot",
        description="Program a simulated robot cell in plain language.",
        epilog=exit_codes_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"langrobot {package_version()}")
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    level = [logging.WARNING, logging.INFO, logging.DEBUG][min(verbosity(args), 2)]
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return ExitCode.USAGE
    try:
        return int(handler(args))
    except (CellError, PerceptionError) as exc:
        print(f"langrobot {args.command}: error: {exc}", file=sys.stderr)
        return ExitCode.CELL
    except LangrobotError as exc:
        print(f"langrobot {args.command}: error: {exc}", file=sys.stderr)
        return ExitCode.USAGE


if __name__ == "__main__":
    sys.exit(main())
