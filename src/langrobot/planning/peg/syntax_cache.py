"""The grammar files' syntax trees, kept between processes in the user's cache folder.

Reading a grammar file means parsing it with the notation's own (lark) grammar, which
takes most of the time a planner needs to get ready. The trees that parse gives depend
only on the files' text and on the code that reads them, so they are stored under a key
made of both: a SHA-256 of every file's name and text, the source of
:mod:`langrobot.planning.peg.engine`, :mod:`~langrobot.planning.peg.nodes`,
:mod:`~langrobot.planning.peg.notation` and :mod:`~langrobot.planning.peg.tree` (the
engine, its nodes, the notation and the tree's classes: what a tree means), this
module's format number and the Python version. A file that changes, or new code, gives
a new key; the folder keeps the newest few entries. Everything that is
checked when a grammar is loaded (rule names, actions, captures) is still checked on
every load: only the parse is skipped.

Where: ``$LANGROBOT_GRAMMAR_CACHE`` if set (``off`` turns the cache off), else
``$XDG_CACHE_HOME/langrobot/grammar``, else ``~/.cache/langrobot/grammar``. An entry
that cannot be read (cut short, written by something else) is ignored and written
again; a folder that cannot be written only costs the parse.
"""

from __future__ import annotations

import hashlib
import logging
import os
import pickle
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)

CACHE_ENV = "LANGROBOT_GRAMMAR_CACHE"
"""The cache folder, or ``off`` for none."""
OFF_VALUES = frozenset({"off", "0", "no", "false"})
"""Values of :data:`CACHE_ENV` that turn the cache off."""
FORMAT = 1
"""Raised when what is stored changes shape."""
SUFFIX = ".grammar-trees"
KEEP = 8
"""Entries kept (older files and code, other checkouts sharing the folder)."""

Trees = list[tuple[str, Any]]
"""Per source file, in order: its name and the parse's result (the file's rules)."""


def default_folder(env: Mapping[str, str] | None = None) -> Path | None:
    """The folder the environment asks for (None: the cache is off)."""
    env = os.environ if env is None else env
    chosen = env.get(CACHE_ENV, "").strip()
    if chosen.lower() in OFF_VALUES:
        return None
    if chosen:
        return Path(chosen).expanduser()
    xdg = env.get("XDG_CACHE_HOME", "").strip()
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "langrobot" / "grammar"


@dataclass
class SyntaxCache:
    """Parsed grammar files in ``folder``; counts its hits and misses."""

    folder: Path
    code: bytes
    """What else the key depends on: the source of the code that parses the files."""
    hits: int = 0
    misses: int = 0

    @classmethod
    def from_env(cls, code: bytes, env: Mapping[str, str] | None = None) -> SyntaxCache | None:
        folder = default_folder(env)
        return cls(folder, code) if folder is not None else None

    def key(self, sources: Sequence[tuple[str, str]]) -> str:
        h = hashlib.sha256()
        h.update(f"{FORMAT}:{sys.version_info[0]}.{sys.version_info[1]}:".encode())
        h.update(hashlib.sha256(self.code).digest())
        for name, text in sources:
            for part in (name, text):
                data = part.encode("utf-8")
                h.update(len(data).to_bytes(8, "big") + data)
        return h.hexdigest()

    def path(self, sources: Sequence[tuple[str, str]]) -> Path:
        return self.folder / f"{self.key(sources)}{SUFFIX}"

    def get(self, sources: Sequence[tuple[str, str]]) -> Trees | None:
        """The stored trees of ``sources``, or None (nothing stored, or unreadable)."""
        path = self.path(sources)
        try:
            data = path.read_bytes()
        except OSError:
            self.misses += 1
            return None
        try:
            trees = pickle.loads(data)
            names = [name for name, _ in sources]
            if not isinstance(trees, list) or [t[0] for t in trees] != names:
                raise ValueError("not the trees of these files")
        except Exception as exc:  # noqa: BLE001 - whatever is wrong, the parse is the remedy
            log.info("grammar cache entry %s ignored (%s); parsing the files", path, exc)
            self.misses += 1
            return None
        self.hits += 1
        return trees

    def put(self, sources: Sequence[tuple[str, str]], trees: Trees) -> None:
        """Store ``trees`` (atomically); only the :data:`KEEP` newest entries stay."""
        path = self.path(sources)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".tmp-", suffix=SUFFIX)
            try:
                with os.fdopen(fd, "wb") as f:
                    pickle.dump(trees, f, protocol=pickle.HIGHEST_PROTOCOL)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
            entries = [p for p in self.folder.glob(f"*{SUFFIX}") if not p.name.startswith(".")]
            entries.sort(key=lambda p: p.stat().st_mtime, reverse=True)
            for old in entries[KEEP:]:
                old.unlink(missing_ok=True)
        except OSError as exc:
            log.info("grammar cache not written to %s: %s", self.folder, exc)
