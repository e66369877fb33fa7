"""langrobot: program a robot cell in plain language.

Layers, bottom to top (see docs/architecture.md): ``cell`` (MuJoCo), ``perception``,
``world`` (pure symbolic model), ``skills``, ``bt``, ``planning``, ``bus`` (Redis),
and ``eval`` / ``web`` / ``cli`` on top.
"""

__version__ = "0.1.0"
