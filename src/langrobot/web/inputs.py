"""What the dashboard's API accepts and how it refuses: request bodies under the plan
limits, instructions, job and preview ids; an error is answered as ``{"error": message}``
with an HTTP status (:class:`ApiError`), always as ASCII JSON."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from typing import Any

from fastapi import Request
from fastapi.responses import JSONResponse

from langrobot.plans.limits import (
    DEFAULT_LIMITS,
    InputLimitError,
    JsonLimits,
    check_instruction,
    loads_json,
)
from langrobot.runtime import JSON

MAX_PLAN_BYTES = DEFAULT_LIMITS.max_bytes
"""Largest hand-written plan (bytes of JSON), as everywhere (``langrobot.plans.limits``)."""
MAX_BODY_BYTES = MAX_PLAN_BYTES + 64 * 1024
"""Largest request body (bytes): one plan and an instruction."""
_ID = re.compile(r"^\d{13}-[0-9a-f]{10}$")


class AsciiJSONResponse(JSONResponse):
    """JSON with every non-ASCII character escaped: text that holds half a character (a
    lone surrogate, as an old record may) still makes a valid answer instead of a 500."""

    def render(self, content: Any) -> bytes:
        return json.dumps(
            content, ensure_ascii=True, allow_nan=False, separators=(",", ":")
        ).encode("ascii")


class ApiError(Exception):
    """An error answered as ``{"error": message}`` with an HTTP status."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status
        self.message = message


BODY_LIMITS = JsonLimits(
    max_bytes=MAX_BODY_BYTES,
    max_depth=DEFAULT_LIMITS.max_depth + 1,
    max_number_chars=DEFAULT_LIMITS.max_number_chars,
)
"""A request body holds one plan one level down (``{"plan": {...}}``)."""


def parse_body(raw: bytes) -> JSON:
    """A request body as a JSON object, under the plan limits (size, depth, numbers, UTF-8)."""
    if len(raw) > MAX_BODY_BYTES:
        raise ApiError(
            413, f"request body of {len(raw)} bytes is over the limit of {MAX_BODY_BYTES}"
        )
    try:
        data = loads_json(raw, BODY_LIMITS, what="the request body")
    except InputLimitError as exc:
        raise ApiError(400, str(exc)) from None
    if not isinstance(data, dict):
        raise ApiError(400, "the request body must be a JSON object")
    return data


async def read_body(request: Request) -> bytes:
    """The request body, read chunk by chunk and refused (413) as soon as it passes
    :data:`MAX_BODY_BYTES`: a chunked body has no Content-Length to check beforehand."""
    chunks: list[bytes] = []
    size = 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY_BYTES:
            raise ApiError(413, f"the request body is over the limit of {MAX_BODY_BYTES:,} bytes")
        chunks.append(chunk)
    return b"".join(chunks)


def checked_instruction(value: Any) -> str:
    """A usable instruction (:func:`langrobot.plans.limits.check_instruction`), else 422."""
    try:
        text = check_instruction(value).strip()
    except InputLimitError as exc:
        raise ApiError(422, str(exc)) from None
    if any(ord(ch) < 32 and ch not in "\t\n\r" for ch in text):
        raise ApiError(422, "the instruction contains control characters")
    return text


def check_id(value: Any, what: str = "job") -> str:
    """``value`` when it is a job (or preview) id, else 422."""
    if not isinstance(value, str) or not _ID.match(value):
        raise ApiError(
            422, f"{what} id {str(value)[:40]!r} is not of the form <13 digits>-<10 hex>"
        )
    return value


async def threaded(fn: Callable[[JSON], JSON], body: JSON) -> JSON:
    """``fn(body)`` in the thread pool: planning and Redis calls never block the event loop."""
    from starlette.concurrency import run_in_threadpool

    return await run_in_threadpool(fn, body)
