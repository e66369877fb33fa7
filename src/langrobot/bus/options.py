"""The bus's command-line options and environment variables.

Declaring them needs no Redis client, so a command registers its options (and prints
its first line) before :mod:`langrobot.bus.connection` loads one;
``langrobot.bus.connection`` re-exports these names.
"""

from __future__ import annotations

import argparse

__all__ = ["DEFAULT_PREFIX", "ENV_DIR", "ENV_PREFIX", "ENV_URL", "add_arguments"]

ENV_URL = "LANGROBOT_REDIS_URL"
ENV_PREFIX = "LANGROBOT_REDIS_PREFIX"
ENV_DIR = "LANGROBOT_REDIS_DIR"
DEFAULT_PREFIX = "langrobot:"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The bus options every Redis-using subcommand shares."""
    g = parser.add_argument_group("Redis")
    g.add_argument(
        "--redis-url",
        metavar="URL",
        help=f"Redis to use (redis://, rediss://, unix://); default ${ENV_URL}, "
        "else langrobot's embedded server",
    )
    g.add_argument(
        "--prefix",
        metavar="PREFIX",
        help=f"key prefix, one per cell (default ${ENV_PREFIX} or {DEFAULT_PREFIX!r})",
    )
    g.add_argument(
        "--redis-dir",
        metavar="DIR",
        help=f"data directory of the embedded server (default ${ENV_DIR} or "
        "~/.local/share/langrobot/redis)",
    )
