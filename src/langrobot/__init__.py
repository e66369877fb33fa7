"""langrobot: program a robot cell in plain language.

Layers, bottom to top (see docs/architecture.md): ``cell`` (MuJoCo), ``perception``,
``world`` (pure symbolic model), ``skills``, ``bt``, ``planning``, ``bus`` (Redis),
and ``eval`` / ``web`` / ``cli`` on top.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("langrobot")
    """The installed version; pyproject.toml is the one place it is written."""
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"
