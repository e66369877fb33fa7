"""Reading a file (or standard input) from outside under a size limit.

A file is read in pieces and at most ``limit + 1`` bytes are taken, so that
``/dev/zero``, a named pipe or endless standard input is refused after a
megabyte instead of growing until the process runs out of memory.
"""

from __future__ import annotations

from pathlib import Path
from typing import BinaryIO

from langrobot.errors import LangrobotError

_PIECE = 1 << 16


class FileTooLargeError(LangrobotError, ValueError):
    """A file or stream holds more bytes than allowed (the message says how many are)."""


def read_limited(source: str | Path | BinaryIO, limit: int, what: str) -> bytes:
    """The bytes of ``source`` (a path, or an open binary stream such as
    ``sys.stdin.buffer``), reading at most ``limit + 1`` of them.

    Raises :class:`FileTooLargeError` naming ``what`` when there are more than
    ``limit``; ``OSError`` when a path cannot be opened or read."""
    if isinstance(source, str | Path):
        with open(source, "rb") as stream:
            return read_limited(stream, limit, what)
    pieces: list[bytes] = []
    size = 0
    while size <= limit:
        piece = source.read(min(_PIECE, limit + 1 - size))
        if not piece:
            break
        pieces.append(piece)
        size += len(piece)
    if size > limit:
        raise FileTooLargeError(
            f"{what} is larger than {limit:,} bytes; at most {limit:,} bytes are allowed"
        )
    return b"".join(pieces)
