"""A real chat-completions server on loopback that replays scripted answers.

It stands in for the paid LLM service in tests (OpenAI, Ollama, vLLM, ... all speak
this protocol); the client under test is the real ``openai`` SDK over real HTTP.

    with ChatServer([answer('{"steps": [{"op": "sort"}]}'), error(500)]) as server:
        config = LLMConfig(model="test-model", base_url=server.base_url, api_key="sk-test")
        ...
        server.requests  # every request: path, headers, JSON body, arrival time

A script item is a :class:`Reply` or a function ``(request) -> Reply`` (to answer
from what was sent). A request with ``"stream": true`` gets a 200 chat completion as
server-sent events, a few characters per event like a real server's tokens
(``token_delay_s`` between them, ``stall_after`` events and then silence). After the script, ``then`` answers every further request
(default: HTTP 500 "no scripted reply left", so that a test sees an unexpected call).
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

JSON = dict[str, Any]


@dataclass
class Request:
    """One request the server received."""

    method: str
    path: str
    headers: dict[str, str]
    """Header names in lower case."""
    body: JSON | None
    at: float
    """``time.monotonic()`` when it arrived."""

    @property
    def messages(self) -> list[JSON]:
        return (self.body or {}).get("messages", [])

    @property
    def system(self) -> str:
        return "\n".join(m["content"] for m in self.messages if m["role"] == "system")

    @property
    def response_format(self) -> JSON | None:
        return (self.body or {}).get("response_format")


@dataclass
class Reply:
    """What the server answers: a status, a JSON body (or raw bytes), headers, a delay."""

    status: int = 200
    body: JSON | bytes | None = None
    headers: dict[str, str] = field(default_factory=dict)
    delay_s: float = 0.0
    """Wait this long before answering (a server that never answers: a long delay)."""
    chunked: bool = False
    """Send the body with ``Transfer-Encoding: chunked`` (no ``Content-Length``)."""
    token_delay_s: float = 0.0
    """Streamed: the wait before each event (a slow model writing)."""
    stall_after: int | None = None
    """Streamed: send this many events, then nothing more (a server gone silent)."""
    chars_per_token: int = 4
    """Streamed: characters of content per event."""
    end_after: int | None = None
    """Streamed: send this many events, then end the body (no finish reason, no [DONE])."""
    keepalive_s: float | None = None
    """Streamed, after ``stall_after``: a ``: ping`` comment this often (as sse-starlette,
    under llama-cpp-python's server, sends every 15 s) instead of plain silence."""


def answer(
    content: str | None,
    *,
    prompt_tokens: int = 100,
    completion_tokens: int = 20,
    finish_reason: str = "stop",
    model: str = "test-model",
    refusal: str | None = None,
    usage: bool = True,
) -> Reply:
    """A 200 chat completion whose message content is ``content``."""
    body: JSON = {
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "created": int(time.time()),
        "model": model,
        "choices": [
            {
                "index": 0,
                "message": {"role": "assistant", "content": content, "refusal": refusal},
                "finish_reason": finish_reason,
            }
        ],
    }
    if usage:
        body["usage"] = {
            "prompt_tokens": prompt_tokens,
            "completion_tokens": completion_tokens,
            "total_tokens": prompt_tokens + completion_tokens,
        }
    return Reply(200, body)


def answer_json(value: Any, **kw: Any) -> Reply:
    """A 200 chat completion whose content is ``value`` as JSON text."""
    return answer(json.dumps(value), **kw)


def error(
    status: int, message: str = "scripted error", headers: dict[str, str] | None = None
) -> Reply:
    """An error in OpenAI's form: ``{"error": {"message", "type", "code"}}``."""
    return Reply(
        status,
        {"error": {"message": message, "type": "invalid_request_error", "code": None}},
        headers or {},
    )


Script = Reply | Callable[[Request], Reply]


def _is_completion(reply: Reply) -> bool:
    body = reply.body
    return (
        isinstance(body, dict) and isinstance(body.get("choices"), list) and bool(body["choices"])
    )


class _QuietServer(ThreadingHTTPServer):
    daemon_threads = True

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that hangs up (a time-out, an answer cut off) is expected here."""


class ChatServer:
    """``ThreadingHTTPServer`` on 127.0.0.1 (a free port) speaking ``/v1/chat/completions``."""

    def __init__(self, script: Iterable[Script] = (), then: Script | None = None) -> None:
        self.script: list[Script] = list(script)
        self.then: Script = then or error(500, "no scripted reply left")
        self.requests: list[Request] = []
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *_: Any) -> None:  # keep test output clean
                pass

            def do_GET(self) -> None:
                if self.path.rstrip("/").endswith("/models"):
                    self._send(Reply(200, {"object": "list", "data": [{"id": "test-model"}]}))
                else:
                    self._send(error(404, f"no route {self.path}"))

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length") or 0)
                raw = self.rfile.read(length) if length else b""
                try:
                    body = json.loads(raw) if raw else None
                except ValueError:
                    body = None
                headers = {k.lower(): v for k, v in self.headers.items()}
                req = Request("POST", self.path, headers, body, time.monotonic())
                reply = server._next(req)
                if not self.path.rstrip("/").endswith("/chat/completions"):
                    reply = error(404, f"no route {self.path}")
                if reply.delay_s and server._stopping.wait(reply.delay_s):
                    return
                if (body or {}).get("stream") and reply.status == 200 and _is_completion(reply):
                    self._stream(reply)
                else:
                    self._send(reply)

            def _stream(self, reply: Reply) -> None:
                """The completion as server-sent events, chunked, then ``data: [DONE]``."""
                assert isinstance(reply.body, dict)
                choice = reply.body["choices"][0]
                text = choice["message"].get("content") or ""
                step = reply.chars_per_token
                events: list[JSON] = [{"role": "assistant"}]
                events += [{"content": text[i : i + step]} for i in range(0, len(text), step)]
                if choice["message"].get("refusal"):
                    events.append({"refusal": choice["message"]["refusal"]})
                try:
                    self.send_response(200)
                    self.send_header("Content-Type", "text/event-stream")
                    self.send_header("Transfer-Encoding", "chunked")
                    self.end_headers()
                    for n, delta in enumerate(events):
                        if reply.end_after is not None and n >= reply.end_after:
                            self.wfile.write(b"0\r\n\r\n")
                            return
                        if reply.stall_after is not None and n >= reply.stall_after:
                            while reply.keepalive_s and not server._stopping.wait(
                                reply.keepalive_s
                            ):
                                self._write_chunk(b": ping\r\n\r\n")
                            server._stopping.wait(3600)
                            return
                        if reply.token_delay_s and server._stopping.wait(reply.token_delay_s):
                            return
                        last = n == len(events) - 1
                        chunk: JSON = {
                            "id": "chatcmpl-test",
                            "object": "chat.completion.chunk",
                            "model": reply.body.get("model"),
                            "choices": [
                                {
                                    "index": 0,
                                    "delta": delta,
                                    "finish_reason": choice["finish_reason"] if last else None,
                                }
                            ],
                        }
                        if last and reply.body.get("usage"):
                            chunk["usage"] = reply.body["usage"]
                        self._event(json.dumps(chunk))
                    self._event("[DONE]")
                    self.wfile.write(b"0\r\n\r\n")
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client hung up (a deadline, a time-out): expected

            def _event(self, data: str) -> None:
                self._write_chunk(f"data: {data}\n\n".encode())

            def _write_chunk(self, part: bytes) -> None:
                self.wfile.write(f"{len(part):x}\r\n".encode() + part + b"\r\n")
                self.wfile.flush()

            def _send(self, reply: Reply) -> None:
                data = (
                    reply.body
                    if isinstance(reply.body, bytes)
                    else json.dumps(reply.body or {}).encode()
                )
                try:
                    self.send_response(reply.status)
                    self.send_header("Content-Type", "application/json")
                    if reply.chunked:
                        self.send_header("Transfer-Encoding", "chunked")
                    else:
                        self.send_header("Content-Length", str(len(data)))
                    for k, v in reply.headers.items():
                        self.send_header(k, v)
                    self.end_headers()
                    view = memoryview(data)
                    for i in range(0, len(data), 1 << 16):
                        part = view[i : i + (1 << 16)]
                        if reply.chunked:
                            self.wfile.write(f"{len(part):x}\r\n".encode() + part + b"\r\n")
                        else:
                            self.wfile.write(part)
                    if reply.chunked:
                        self.wfile.write(b"0\r\n\r\n")
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client stopped reading (an answer too large): expected

        self._httpd = _QuietServer(("127.0.0.1", 0), Handler)
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(
            target=self._httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    def _next(self, req: Request) -> Reply:
        with self._lock:
            self.requests.append(req)
            item = self.script.pop(0) if self.script else self.then
        return item(req) if callable(item) else item

    @property
    def port(self) -> int:
        return self._httpd.server_address[1]

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}/v1"

    @property
    def chat_requests(self) -> list[Request]:
        return [r for r in self.requests if r.path.rstrip("/").endswith("/chat/completions")]

    def start(self) -> ChatServer:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stopping.set()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def __enter__(self) -> ChatServer:
        return self.start()

    def __exit__(self, *_: Any) -> None:
        self.stop()
