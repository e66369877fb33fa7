"""Parsing untrusted text under limits: plans, messages and instructions.

Everything that reaches langrobot from outside (a plan file, a message on the
``json_commands`` channel, an entry in a Redis stream, an instruction typed on the
command line) is checked here before anything else looks at it, so that no input
can exhaust the stack (``RecursionError`` on deep nesting), the CPU (a number of
thousands of digits) or the memory (a message of gigabytes). Every refusal is a
:class:`InputLimitError` whose message says what was wrong and what is allowed.

The limits (docs/redis.md "Limits on messages"):

============================  =========  ==========================================
limit                         default    applies to
============================  =========  ==========================================
``max_bytes``                 1 MiB      a plan's JSON text (UTF-8 bytes)
``max_depth``                 32         nesting of arrays and objects in a plan
``max_number_chars``          32         digits (and sign, point, exponent) of a number
``MAX_INSTRUCTION_CHARS``     2,000      characters of one instruction
============================  =========  ==========================================

A string (or key) that escapes half a character, a lone surrogate such as
``"\\ud800"``, is refused as well: it is valid ASCII JSON, but no UTF-8 text can
hold it, so it would fail later wherever the value is written out.

A thesis plan nests four levels deep (``{"children": [{"colors": [...]}]}``) and
its longest instruction has a few hundred characters, so the limits leave a wide
margin for real input.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from typing import Any

from langrobot.errors import LangrobotError


class InputLimitError(LangrobotError, ValueError):
    """Input that cannot be accepted: not UTF-8, too large, too deep, a number too long,
    or not JSON. The message names the limit."""


@dataclass(frozen=True)
class JsonLimits:
    """Bounds on a JSON document from outside."""

    max_bytes: int = 1 << 20
    """UTF-8 bytes of the whole text."""
    max_depth: int = 32
    """Nesting of arrays and objects (``{"a": [1]}`` has depth 2)."""
    max_number_chars: int = 32
    """Characters of one number literal (``-1.5e3`` has 6)."""


DEFAULT_LIMITS = JsonLimits()

MAX_INSTRUCTION_CHARS = 2000
"""Characters of one instruction; checked before a planner sees it."""

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)
_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")
_SURROGATE = re.compile("[\ud800-\udfff]")
_BRACKET = re.compile(r"[\[\]{}]")


def decode_utf8(data: bytes | str, what: str = "the text") -> str:
    """``data`` as text; bytes must be UTF-8 (a ``str`` with lone surrogates, as Python
    makes of undecodable command-line bytes, is refused too)."""
    if isinstance(data, str):
        try:
            data.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise InputLimitError(
                f"{what} is not valid UTF-8 (undecodable byte at character {exc.start}); "
                "give UTF-8 text"
            ) from None
        return data
    try:
        return bytes(data).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputLimitError(
            f"{what} is not valid UTF-8 (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
            "give UTF-8 text"
        ) from None


def displayable(text: str) -> str:
    """``text`` as it can be stored and shown: an undecodable byte (a lone surrogate, as
    ``surrogateescape`` makes of one) becomes U+FFFD. For echoing refused input in a
    record; never for accepting it."""
    try:
        text.encode("utf-8")
        return text
    except UnicodeEncodeError:
        pass
    try:
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    except UnicodeEncodeError:  # surrogates that are no escaped bytes
        return text.encode("utf-8", "replace").decode("utf-8")


def _depth(text: str) -> int:
    """Maximum nesting of ``[`` / ``{`` outside strings (a linear scan, no recursion)."""
    depth = deepest = 0
    for bracket in _BRACKET.findall(_STRING.sub('""', text)):
        if bracket in "[{":
            depth += 1
            deepest = max(deepest, depth)
        else:
            depth -= 1
    return deepest


def _lone_surrogate(value: Any) -> str | None:
    """Where a parsed JSON value holds a lone surrogate (``"\\ud800"`` escapes to half
    a character, which no UTF-8 text can hold), as ``children[0].behaviour``; else None.
    An explicit stack: the depth limit is checked before, but no recursion is needed."""
    stack: list[tuple[str, Any]] = [("", value)]
    while stack:
        where, item = stack.pop()
        if isinstance(item, str):
            if _SURROGATE.search(item):
                return where or "the top level"
        elif isinstance(item, dict):
            for key, child in item.items():
                if _SURROGATE.search(key):
                    return f"{where}.{key!a}".lstrip(".") + " (a key)"
                stack.append((f"{where}.{key}".lstrip("."), child))
        elif isinstance(item, list):
            stack.extend((f"{where}[{i}]", child) for i, child in enumerate(item))
    return None


def loads_json(
    data: bytes | str, limits: JsonLimits = DEFAULT_LIMITS, *, what: str = "the plan"
) -> Any:
    """Parse JSON from outside under ``limits``; raises :class:`InputLimitError`."""
    size = (
        len(data) if isinstance(data, bytes | bytearray) else len(data.encode("utf-8", "replace"))
    )
    if size > limits.max_bytes:
        raise InputLimitError(
            f"{what} is {size:,} bytes; at most {limits.max_bytes:,} bytes are allowed"
        )
    text = decode_utf8(data, what)
    depth = _depth(text)
    if depth > limits.max_depth:
        raise InputLimitError(
            f"{what} nests {depth:,} levels deep; at most {limits.max_depth} levels are allowed"
        )

    def number(kind: type) -> Any:
        def parse(literal: str) -> Any:
            if len(literal) > limits.max_number_chars:
                raise InputLimitError(
                    f"{what} holds a number of {len(literal):,} characters; at most "
                    f"{limits.max_number_chars} are allowed"
                )
            return kind(literal)

        return parse

    def constant(name: str) -> Any:
        raise InputLimitError(f"{what} holds {name}, which is not JSON; use a finite number")

    try:
        value = json.loads(
            text,
            parse_int=number(int),
            parse_float=number(float),
            parse_constant=constant,
        )
    except json.JSONDecodeError as exc:
        raise InputLimitError(
            f"{what} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise InputLimitError(f"{what} nests too deeply") from None
    if _SURROGATE_ESCAPE.search(text):  # only then can a parsed string hold half a character
        where = _lone_surrogate(value)
        if where is not None:
            raise InputLimitError(
                f"{what} holds a lone surrogate escape (such as \\ud800) at {where}: half of "
                "a character, which UTF-8 text cannot hold; escape whole characters only"
            )
    return value


def check_instruction(text: Any, *, max_chars: int = MAX_INSTRUCTION_CHARS) -> str:
    """An instruction from outside, checked before any planner sees it: a string of at
    most ``max_chars`` characters (checked first), valid UTF-8, not blank.

    Returns the instruction; raises :class:`InputLimitError`."""
    if isinstance(text, bytes):
        if len(text) > 4 * max_chars:
            raise InputLimitError(
                f"the instruction is {len(text):,} bytes; at most {max_chars:,} characters "
                "are allowed"
            )
        text = decode_utf8(text, "the instruction")
    if not isinstance(text, str):
        raise InputLimitError(f"an instruction is text, not {type(text).__name__}")
    if len(text) > max_chars:
        raise InputLimitError(
            f"the instruction has {len(text):,} characters; at most {max_chars:,} are allowed "
            "(give one task at a time)"
        )
    decode_utf8(text, "the instruction")
    if not text.strip():
        raise InputLimitError("the instruction is empty; say what the robot should do")
    return text
