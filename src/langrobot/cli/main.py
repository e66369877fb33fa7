"""The ``langrobot`` command: one subcommand per module in :data:`SUBCOMMANDS`.

Each subcommand module defines ``register(subparsers) -> None`` (adding its parser
through :func:`langrobot.cli.common.add_parser`, with ``set_defaults(handler=...)``)
and a handler ``(args) -> int`` exit code. Exit codes are shared by every
subcommand (:class:`~langrobot.cli.common.ExitCode`).

A module is named after its command (``plan`` -> ``plan_cmd``). When the command line
names a command, only that module is imported: ``langrobot plan`` never loads Redis,
the web stack or the benchmark code that other commands need. Without a command (or
with an unknown one) every module is registered, so the help lists them all.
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
    "langrobot.cli.answer_cmd",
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


class _VersionAction(argparse.Action):
    """``--version``: the version is read only when asked for (see :func:`package_version`)."""

    def __call__(self, parser: argparse.ArgumentParser, *_: object) -> None:
        print(f"langrobot {package_version()}")
        parser.exit()


def chosen_subcommand(argv: list[str]) -> str | None:
    """The module of the command ``argv`` names (its first word that is not an option),
    or None when it names none of :data:`SUBCOMMANDS`. The top-level options take no
    value, so the first plain word is the command."""
    command = next((w for w in argv if not w.startswith("-")), None)
    if command is None:
        return None
    module = f"langrobot.cli.{command}_cmd"
    return module if module in SUBCOMMANDS else None


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every command; with ``argv`` naming one, only that command's."""
    parser = argparse.ArgumentParser(
        prog="langrobot",
        description="Program a simulated robot cell in plain language.",
        epilog=exit_codes_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--version", action=_VersionAction, nargs=0, help="show the version and exit"
    )
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    chosen = chosen_subcommand(argv) if argv is not None else None
    for name in [chosen] if chosen else SUBCOMMANDS:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser(argv if argv is not None else sys.argv[1:])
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
