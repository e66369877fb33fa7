"""The YAML files shipped inside the package (the lexicon, the wordings, the registry).

They are read with libyaml's safe loader when PyYAML was built with it: the same data
as PyYAML's pure-Python safe loader, about ten times faster, which a short command
notices (the lexicon alone took about 40 ms). Files from outside (scenes, suites, a
registry given by path) keep the pure-Python loader, whose limits the input checks rely
on (a deeply nested document is a ``RecursionError``, not a crash in C).
"""

from __future__ import annotations

from typing import IO, Any

import yaml

_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def shipped_yaml(source: str | IO[str]) -> Any:
    """The data of a YAML document shipped with the package (trusted)."""
    return yaml.load(source, Loader=_LOADER)  # noqa: S506 - a safe loader
