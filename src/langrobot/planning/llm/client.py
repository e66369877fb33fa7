"""One chat-completions request, done carefully: through the official ``openai`` SDK.

:class:`ChatClient` sends the messages with the strongest output constraint the
server accepts (:data:`~langrobot.planning.llm.config.OUTPUT_LADDER`), learns from a
400/422 what the server does not support (``response_format``, ``max_tokens``,
``temperature``, ``seed``) and remembers it for its lifetime (the session). An error
that names ``response_format``, or a 5xx on the first request in an output mode, steps
the output mode down one rung before it counts as an outage (llama-cpp-python answers
``json_schema`` with HTTP 500). It streams the answer (server-sent events) and reports
progress, times out on silence rather than on the whole request, retries rate limits
(honouring ``Retry-After``) and server errors with exponential backoff and time-outs
only against a remote server, keeps to one overall deadline, reads at most
``max_response_bytes`` of a response, and answers from the response cache when it has one. Every error message is passed through :meth:`ChatClient.redact`:
the API key never appears in one.
"""

from __future__ import annotations

import email.utils
import json
import logging
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from langrobot.errors import LLMError
from langrobot.planning.llm.cache import ResponseCache
from langrobot.planning.llm.config import OUTPUT_LADDER, LLMConfig, OutputMode
from langrobot.planning.llm.stream import AnswerTooLargeError, StreamReader
from langrobot.runtime import JSON

__all__ = [
    "AnswerTooLargeError",
    "ChatClient",
    "Completion",
    "LLMDeadlineError",
    "LLMRequestError",
    "LLMUnavailableError",
    "Progress",
]

if TYPE_CHECKING:
    import openai

log = logging.getLogger(__name__)


_CONTEXT_WORDS = ("context length", "context window", "maximum context", "context_length_exceeded")
"""Words of a 400 that says the prompt plus ``max_tokens`` is more than the model takes."""

DEFAULT_MAX_TOKENS = 4096
"""``max_tokens`` when neither the caller nor the config sizes it."""

_KEYLIKE = re.compile(r"\b(sk-[A-Za-z0-9_\-*]{3,}|Bearer\s+\S+)")


class LLMUnavailableError(LLMError):
    """The server could not be used after all retries (time-out, 429, 5xx, unreachable)."""


class LLMRequestError(LLMError):
    """The server rejected the request itself (bad key, unknown model, bad parameter)."""


class LLMDeadlineError(LLMUnavailableError):
    """The planning deadline (``deadline_s``) passed before the model answered."""


Progress = Callable[[int, float], None]
"""Called at every event of a streamed answer (keep-alive comments too): (tokens so far,
seconds since the request); 0 tokens while the model reads the prompt."""


class _BrokenOff(Exception):
    """The connection failed while the answer was being read."""


class _Silence(Exception):
    """The server sent nothing for ``timeout_s`` (before or within a streamed answer)."""

    def __init__(self, tokens: int) -> None:
        super().__init__(tokens)
        self.tokens = tokens


@dataclass(frozen=True)
class Completion:
    """One answer of the model."""

    content: str
    finish_reason: str | None
    prompt_tokens: int
    completion_tokens: int
    output: OutputMode
    """The output mode the answer was asked for in."""
    cached: bool
    seconds: float
    tries: int
    """HTTP requests made for this answer (0 when it came from the cache)."""
    refusal: str | None = None
    """The message's ``refusal`` field (OpenAI structured outputs), if the model refused."""
    usage_reported: bool = True


@dataclass
class _Rejected(Exception):
    """A 400/422 answer: the request was not accepted as sent."""

    status: int
    message: str
    output_only: bool = False
    """A 5xx taken as a rejection of the output mode: only that is stepped down."""


class ChatClient:
    """Chat completions against one server for one session (it remembers what the server
    supports). ``sleep`` waits between retries; tests keep the default real clock with
    tiny backoffs."""

    def __init__(
        self,
        config: LLMConfig,
        *,
        cache: ResponseCache | None = None,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.config = config
        self.model = config.require_model()
        self.cache = cache
        self.sleep = sleep
        self.output: OutputMode = config.output
        """The strongest output mode this server has not rejected yet."""
        self.token_param: str | None = "max_tokens"
        self.send_temperature = True
        self.send_seed = config.seed is not None
        self.answered: set[OutputMode] = set()
        """Output modes a request has succeeded in (a 5xx in one of them is an outage)."""
        self._sdk: openai.OpenAI | None = None
        """Made at the first request: importing the SDK costs most of a second, which a
        session that never sends (the ``auto`` planner's rules answered) does not pay."""

    # --- public ------------------------------------------------------------------

    def complete(
        self,
        messages: list[JSON],
        schema: JSON | None,
        *,
        max_tokens: int | None = None,
        deadline: float | None = None,
        progress: Progress | None = None,
    ) -> Completion:
        """The model's answer to ``messages``; ``schema`` is the strict answer schema
        (used while the server accepts ``json_schema``), ``max_tokens`` the completion
        budget (default: the config's, else 4096), ``deadline`` a ``time.monotonic()``
        by which it must be done. Raises :class:`LLMError`s."""
        started = time.perf_counter()
        tries = 0
        while True:
            body = self.request_body(messages, schema, max_tokens)
            cached = self.cache.get(body) if self.cache is not None else None
            if cached is not None:
                if cached.get("status", 200) == 200:
                    return self._completion(cached, started, tries, cached=True)
                rejected = _Rejected(int(cached["status"]), str(cached.get("error", "")))
            else:
                try:
                    response, n = self._send(body, deadline, progress)
                    tries += n
                except _Rejected as exc:
                    tries += 1
                    rejected = exc
                    transient = exc.status >= 500 and "response_format" not in exc.message
                    if self.cache is not None and not transient:
                        self.cache.put(
                            body,
                            {"status": exc.status, "error": exc.message},
                            self.config.host,
                        )
                else:
                    self.answered.add(self.output)
                    if self.cache is not None:
                        self.cache.put(body, response, self.config.host)
                    return self._completion(response, started, tries, cached=False)
            self._step_down(rejected)

    def request_body(
        self, messages: list[JSON], schema: JSON | None, max_tokens: int | None = None
    ) -> JSON:
        """The request body as sent now (the cache key is derived from it; streaming is
        how it is sent, not part of it)."""
        body: JSON = {"model": self.model, "messages": messages}
        if self.send_temperature:
            body["temperature"] = self.config.temperature
        if self.send_seed:
            body["seed"] = self.config.seed
        if self.token_param:
            body[self.token_param] = max_tokens or self.config.max_tokens or DEFAULT_MAX_TOKENS
        output = self.output
        if output is OutputMode.JSON_SCHEMA and schema is None:
            output = OutputMode.JSON_OBJECT
        if output is OutputMode.JSON_SCHEMA:
            body["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": "langrobot_answer", "strict": True, "schema": schema},
            }
        elif output is OutputMode.JSON_OBJECT:
            body["response_format"] = {"type": "json_object"}
        return body

    def redact(self, text: str) -> str:
        """``text`` without the API key (nor anything that looks like one)."""
        key = self.config.api_key
        if key:
            text = text.replace(key, "***")
        return _KEYLIKE.sub("***", text)

    def close(self) -> None:
        if self._sdk is not None:
            self._sdk.close()

    # --- internals -----------------------------------------------------------------

    def _step_down(self, rejected: _Rejected) -> None:
        """Learn from a rejected request what to leave out next time, or give up."""
        msg = rejected.message.lower()
        host = self.config.host
        if rejected.output_only or "response_format" in msg:
            self._weaker_output(rejected)
            return
        if any(words in msg for words in _CONTEXT_WORDS):
            raise LLMRequestError(
                f"the LLM server at {host} says the request does not fit the model's context "
                f"(HTTP {rejected.status}): {self.redact(rejected.message)[:300]}; give the model "
                "a larger context window, or lower max_tokens in the LLM config"
            )
        if self.token_param == "max_tokens" and "max_tokens" in msg:
            self.token_param = "max_completion_tokens"
        elif self.token_param and ("max_completion_tokens" in msg or "max_tokens" in msg):
            self.token_param = None
        elif self.send_temperature and "temperature" in msg:
            self.send_temperature = False
        elif self.send_seed and "seed" in msg:
            self.send_seed = False
        else:
            self._weaker_output(rejected)

    def _weaker_output(self, rejected: _Rejected) -> None:
        """Use the next output mode of the ladder, or give up when there is none."""
        host = self.config.host
        if self.output is OutputMode.TEXT:
            raise LLMRequestError(
                f"the LLM server at {host} rejected the request (HTTP {rejected.status}): "
                f"{self.redact(rejected.message)[:300]}"
            )
        weaker = OUTPUT_LADDER[OUTPUT_LADDER.index(self.output) + 1]
        log.info(
            "LLM server %s rejected %s output (HTTP %d: %s); using %s from now on",
            host,
            self.output.value,
            rejected.status,
            self.redact(rejected.message)[:200],
            weaker.value,
        )
        self.output = weaker

    def _send(
        self, body: JSON, deadline: float | None, progress: Progress | None
    ) -> tuple[JSON, int]:
        """POST one request with retries; returns the response JSON and the tries made."""
        import openai

        cfg, host = self.config, self.config.host
        tries = 0
        while True:
            tries += 1
            wait: float | None = None
            self._check_deadline(deadline)
            try:
                return self._post(body, deadline, progress), tries
            except _Silence as exc:
                problem = self._silence_problem(exc.tokens)
                if cfg.local:
                    raise LLMUnavailableError(
                        f"the LLM server at {host} {problem}; not retried (a local server "
                        "serves one request at a time, and a retry would wait behind this "
                        "one); give it more time (LANGROBOT_LLM_TIMEOUT, timeout_s) or use "
                        "a faster model"
                    ) from None
            except _BrokenOff as exc:
                problem = f"broke off its answer ({self.redact(str(exc))})"
            except openai.APIConnectionError as exc:
                problem = f"could not be reached ({self.redact(str(exc.__cause__ or exc))})"
            except openai.APIStatusError as exc:
                status = exc.status_code
                message = self.redact(_error_message(exc))
                if status in (400, 422):
                    raise _Rejected(status, message) from None
                if (
                    status >= 500
                    and self.output is not OutputMode.TEXT
                    and ("response_format" in message or self.output not in self.answered)
                ):
                    raise _Rejected(status, message, output_only=True) from None
                if status == 401 or status == 403:
                    raise LLMRequestError(
                        f"the LLM server at {host} refused the API key (HTTP {status}): "
                        f"{message[:300]}; set LANGROBOT_LLM_API_KEY (or OPENAI_API_KEY)"
                    ) from None
                if status == 404:
                    raise LLMRequestError(
                        f"the LLM server at {host} answered HTTP 404: {message[:300]}; check the "
                        f"model name ({self.model!r}) and LANGROBOT_LLM_BASE_URL (the API root, "
                        "usually ending in /v1)"
                    ) from None
                if status != 429 and status < 500 and status != 408:
                    raise LLMRequestError(
                        f"the LLM server at {host} answered HTTP {status}: {message[:300]}"
                    ) from None
                problem = f"answered HTTP {status} ({message[:200]})"
                wait = _retry_after(exc.response.headers)
            if tries > cfg.retries:
                raise LLMUnavailableError(
                    f"the LLM server at {host} {problem}; gave up after {tries} tries"
                )
            if wait is not None and wait > cfg.max_retry_after_s:
                raise LLMUnavailableError(
                    f"the LLM server at {host} {problem} and asks to retry after {wait:g} s, "
                    f"longer than max_retry_after_s ({cfg.max_retry_after_s:g} s)"
                )
            delay = (
                wait
                if wait is not None
                else min(cfg.backoff_s * 2 ** (tries - 1), cfg.max_backoff_s)
            )
            if deadline is not None and time.monotonic() + delay > deadline:
                raise LLMDeadlineError(
                    f"the LLM server at {host} {problem}, and a retry in {delay:.2f} s would "
                    f"pass the planning deadline ({self._deadline_text()})"
                )
            log.warning(
                "LLM server %s %s; retry %d of %d in %.2f s",
                host,
                problem,
                tries,
                cfg.retries,
                delay,
            )
            self.sleep(delay)

    def _silence_problem(self, tokens: int) -> str:
        silence = f"{self.config.timeout_s:g} s"
        if tokens:
            return f"stopped writing for {silence} after {tokens} tokens of its answer"
        return f"did not answer within {silence} (no token yet; the model may still be reading the prompt)"

    def _deadline_text(self) -> str:
        return (
            f"{self.config.deadline_s:g} s (LANGROBOT_LLM_DEADLINE, --llm-deadline or deadline_s)"
        )

    def _check_deadline(self, deadline: float | None, tokens: int | None = None) -> None:
        if deadline is None or time.monotonic() < deadline:
            return
        written = f", {tokens} tokens into an answer" if tokens else ""
        raise LLMDeadlineError(
            f"planning with the LLM server at {self.config.host} did not finish within its "
            f"deadline of {self._deadline_text()}{written}; allow more time or use a faster "
            "model"
        )

    def _post(self, body: JSON, deadline: float | None, progress: Progress | None) -> JSON:
        """One HTTP request: streamed when the config says so; a silence is :class:`_Silence`."""
        import openai

        http = _http_library()
        if self._sdk is None:
            self._sdk = openai.OpenAI(
                base_url=self.config.base_url,
                api_key=self.config.api_key or "no-key",
                timeout=self.config.timeout_s,
                max_retries=0,
            )
        silence = self.config.timeout_s
        if deadline is not None:
            silence = max(min(silence, deadline - time.monotonic()), 0.001)
        extra: JSON = {"stream": True} if self.config.stream else {}
        started = time.monotonic()
        tokens = 0
        try:
            with self._sdk.chat.completions.with_streaming_response.create(
                **body, **extra, timeout=silence
            ) as response:
                declared = response.headers.get("content-length")
                limit = self.config.max_response_bytes
                if declared and declared.isdigit() and int(declared) > limit:
                    raise AnswerTooLargeError(
                        f"the LLM server's response is {int(declared):,} bytes, more than the "
                        f"limit of {limit:,} (max_response_bytes); it was not read"
                    )
                if "text/event-stream" in response.headers.get("content-type", ""):
                    reader = StreamReader(limit)
                    last_token = started
                    for line in response.iter_lines():
                        now = time.monotonic()
                        if reader.feed(line):
                            tokens, last_token = reader.tokens, now
                        elif now - last_token > self.config.timeout_s:
                            raise _Silence(tokens)  # keep-alive comments only (sse pings)
                        if progress is not None:
                            progress(tokens, now - started)
                        self._check_deadline(deadline, reader.tokens)
                    if not reader.complete and reader.error is None:
                        hint = (
                            "; if this repeats, the prompt and max_tokens may not fit the "
                            "model's context (llama-cpp-python fails so): give it a larger one"
                            if not reader.tokens
                            else ""
                        )
                        raise _BrokenOff(
                            f"the stream ended after {reader.tokens} tokens without a finish "
                            f"reason or [DONE]{hint}"
                        )
                    if reader.error is not None and not reader.parts:
                        raise LLMRequestError(
                            f"the LLM server at {self.config.host} sent an error in its "
                            f"stream: {self.redact(reader.error)}"
                        )
                    return reader.result()
                raw = self._read_whole(response.iter_bytes(), deadline)
        except (openai.APITimeoutError, http.TimeoutException):
            raise _Silence(tokens) from None
        except (http.TransportError, http.StreamError) as exc:
            raise _BrokenOff(f"{type(exc).__name__}: {exc}") from None
        try:
            data = json.loads(raw)
        except ValueError:
            raise LLMRequestError(
                f"the LLM server at {self.config.host} answered with something that is not "
                "chat-completions JSON"
            ) from None
        return _normalise(data, self.config.host)

    def _read_whole(self, chunks_in: Any, deadline: float | None) -> bytes:
        """A plain (not streamed) response body, bounded in size and by the deadline."""
        limit = self.config.max_response_bytes
        chunks: list[bytes] = []
        size = 0
        for chunk in chunks_in:
            size += len(chunk)
            if size > limit:
                raise AnswerTooLargeError(
                    f"the LLM server's response is more than the limit of {limit:,} bytes "
                    "(max_response_bytes); reading stopped there"
                )
            self._check_deadline(deadline)
            chunks.append(chunk)
        return b"".join(chunks)

    def _completion(self, data: JSON, started: float, tries: int, *, cached: bool) -> Completion:
        usage = data.get("usage") or {}
        return Completion(
            content=data.get("content") or "",
            finish_reason=data.get("finish_reason"),
            prompt_tokens=int(usage.get("prompt_tokens") or 0),
            completion_tokens=int(
                usage.get("completion_tokens") or data.get("streamed_tokens") or 0
            ),
            output=self.output,
            cached=cached,
            seconds=round(time.perf_counter() - started, 6),
            tries=tries,
            refusal=data.get("refusal"),
            usage_reported=bool(usage),
        )


def _http_library() -> Any:
    """The HTTP library under the openai SDK (httpx2 from openai 3 on, httpx before):
    its exceptions are what a stream raises while it is read."""
    try:
        import httpx2

        return httpx2
    except ImportError:  # pragma: no cover - depends on the installed SDK
        import httpx

        return httpx


def _normalise(data: Any, host: str) -> JSON:
    """The parts of a chat completion langrobot uses (the cache stores this form)."""
    if not isinstance(data, dict) or not isinstance(data.get("choices"), list):
        detail = ""
        if isinstance(data, dict) and isinstance(data.get("error"), dict | str):
            detail = f": {str(data['error'])[:300]}"
        raise LLMRequestError(f"the LLM server at {host} sent no choices{detail}")
    if not data["choices"]:
        raise LLMRequestError(f"the LLM server at {host} sent an empty list of choices")
    choice = data["choices"][0] if isinstance(data["choices"][0], dict) else {}
    message = choice.get("message") or {}
    content = message.get("content")
    if isinstance(content, list):  # content parts
        content = "".join(str(p.get("text", "")) for p in content if isinstance(p, dict))
    usage = data.get("usage") if isinstance(data.get("usage"), dict) else None
    return {
        "status": 200,
        "content": content if isinstance(content, str) else "",
        "refusal": message.get("refusal") if isinstance(message.get("refusal"), str) else None,
        "finish_reason": choice.get("finish_reason"),
        "usage": (
            {
                "prompt_tokens": int(usage.get("prompt_tokens") or 0),
                "completion_tokens": int(usage.get("completion_tokens") or 0),
            }
            if usage
            else None
        ),
    }


def _error_message(exc: openai.APIStatusError) -> str:
    body = exc.body
    if isinstance(body, dict):
        err = body.get("error", body)
        if isinstance(err, dict) and err.get("message"):
            return str(err["message"])
        return json.dumps(body)[:500]
    return str(exc.message)


def _retry_after(headers: Any) -> float | None:
    """Seconds the server asks to wait (``retry-after-ms``, ``retry-after``: seconds or a date)."""
    ms = headers.get("retry-after-ms")
    if ms:
        try:
            return max(float(ms) / 1000.0, 0.0)
        except ValueError:
            pass
    value = headers.get("retry-after")
    if not value:
        return None
    try:
        return max(float(value), 0.0)
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError):
        return None
    return max(when.timestamp() - time.time(), 0.0)
