"""langrobot: program a robot cell in plain language.

Layers, bottom to top (see docs/architecture.md): ``cell`` (MuJoCo), ``perception``,
``world`` (pure symbolic model), ``skills``, ``bt``, ``planning``, ``bus`` (Redis),
and ``eval`` / ``web`` / ``cli`` on top.
"""

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    """``__version__``: the installed version, read when first asked for (reading the
    package metadata costs tens of milliseconds that most commands never need);
    pyproject.toml is the one place it is written."""
    if name != "__version__":
        raise AttributeError(f"module 'langrobot' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("langrobot")
    except PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"
