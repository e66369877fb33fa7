"""The checks every dashboard request passes before it is handled (docs/dashboard.md
"Security"): on loopback a Host header naming loopback (no DNS rebinding), the token
when one is set, JSON and the same origin for POSTs, and a declared body size; and the
headers every answer carries (no sniffing, no referrer, a strict content policy).
:func:`add_guard` puts both on the application."""

from __future__ import annotations

import hmac
import ipaddress
import re

from fastapi import FastAPI, Request

from langrobot.web.inputs import MAX_BODY_BYTES, AsciiJSONResponse

TOKEN_COOKIE = "langrobot_token"
"""The cookie the page gets from ``/?token=``."""

CONTENT_SECURITY_POLICY = (
    "default-src 'self'; img-src 'self' blob:; media-src 'self'; "
    "script-src 'self'; style-src 'self'; frame-ancestors 'none'"
)
"""The page's scripts, styles and images come from the dashboard alone."""

_HOST_HEADER = re.compile(r"^(?:\[(?P<v6>[0-9A-Fa-f:.]+)\]|(?P<name>[^:\[\]]+))(?::\d{1,5})?$")


def host_header_name(value: str) -> str | None:
    """The host a Host header names (``127.0.0.2:8765`` -> ``127.0.0.2``, ``[::1]:80`` ->
    ``::1``), or None when it is not of the form ``HOST[:PORT]`` (``localhost:evil.example``,
    ``[::1]evil.example``)."""
    match = _HOST_HEADER.match(value)
    if match is None:
        return None
    return match.group("v6") or match.group("name").lower()


def names_loopback(host: str) -> bool:
    """Whether a Host header's host is ``localhost`` or a loopback address (any of
    127.0.0.0/8 and ::1, as ``langrobot serve`` counts them)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def guard_problem(
    request: Request, *, token: str | None, loopback: bool, max_body_bytes: int
) -> tuple[int, str] | None:
    """Why a request is refused (status, message), or None: the Host header on loopback,
    the token, JSON and same origin for POSTs, a declared body over ``max_body_bytes``."""
    header = request.headers.get("host") or ""
    host = host_header_name(header)
    if loopback and (host is None or not names_loopback(host)):
        return 403, f"host {header[:60]!r} is not this dashboard's loopback address"
    if token:
        given = (  # a token in the page's URL wins over an older cookie
            (request.query_params.get("token") if request.url.path == "/" else None)
            or _bearer(request.headers.get("authorization"))
            or request.cookies.get(TOKEN_COOKIE)
        )
        if not given:
            return 401, "this dashboard needs its token: open the URL langrobot serve printed"
        if not hmac.compare_digest(given.encode(), token.encode()):
            return 401, "wrong token: open the URL langrobot serve printed"
    if request.method == "POST":
        ctype = request.headers.get("content-type", "")
        if ctype.split(";")[0].strip().lower() != "application/json":
            return 415, "POST requests must send JSON (Content-Type: application/json)"
        origin = request.headers.get("origin")
        if origin and origin.split("://", 1)[-1] != request.headers.get("host"):
            return 403, "cross-origin requests are not allowed"
    length = request.headers.get("content-length")
    if length and length.isdigit() and int(length) > max_body_bytes:
        return 413, f"request body of {length} bytes is over the limit of {max_body_bytes}"
    return None


def add_guard(app: FastAPI, *, token: str | None, loopback: bool) -> None:
    """Refuse what :func:`guard_problem` refuses (as ``{"error": message}``) and add the
    security headers to every answer; the page at ``/?token=`` gets the token's cookie."""

    @app.middleware("http")
    async def guard(request: Request, call_next):
        problem = guard_problem(
            request, token=token, loopback=loopback, max_body_bytes=MAX_BODY_BYTES
        )
        if problem is not None:
            status, message = problem
            return AsciiJSONResponse({"error": message}, status_code=status)
        response = await call_next(request)
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Referrer-Policy"] = "no-referrer"
        response.headers["Content-Security-Policy"] = CONTENT_SECURITY_POLICY
        given = request.query_params.get("token")
        if token and given and request.url.path == "/":
            response.set_cookie(TOKEN_COOKIE, given, httponly=True, samesite="strict")
        return response


def _bearer(value: str | None) -> str | None:
    if value and value.lower().startswith("bearer "):
        return value[7:].strip()
    return None
