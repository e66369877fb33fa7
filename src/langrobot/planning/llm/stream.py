"""An OpenAI-compatible chat-completions stream (server-sent events) read line by line.

Each ``data: {chunk}`` line carries a delta of the answer; ``data: [DONE]`` ends it;
lines starting with ``:`` are keep-alive comments. :class:`StreamReader` puts the
deltas together into the form the response cache stores, and holds the stream to a
size limit as it goes.
"""

from __future__ import annotations

import json

from langrobot.errors import LLMError
from langrobot.runtime import JSON


class AnswerTooLargeError(LLMError):
    """The response was larger than ``max_response_bytes`` and was not read further."""


STREAM_OVERHEAD = 64
"""A stream's events (JSON per token) may be this many times ``max_response_bytes``;
the answer text itself is held to ``max_response_bytes``."""


class StreamReader:
    """An OpenAI-compatible server-sent event stream, line by line, into the form
    :func:`_normalise` gives (``data: {chunk}`` lines, then ``data: [DONE]``)."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.size = 0
        self.parts: list[str] = []
        self.refusal: list[str] = []
        self.finish_reason: str | None = None
        self.usage: JSON | None = None
        self.chars = 0
        self.tokens = 0
        """Chunks that carried text: one token each on llama.cpp, Ollama, vLLM and OpenAI."""
        self.error: str | None = None
        self.done = False
        """``data: [DONE]`` came."""

    @property
    def complete(self) -> bool:
        """The stream ended as a stream does: ``[DONE]``, or a finish reason."""
        return self.done or self.finish_reason is not None

    def feed(self, line: str) -> bool:
        """Read one line; True when it added text to the answer."""
        self.size += len(line) + 1
        if self.size > STREAM_OVERHEAD * self.limit:
            raise AnswerTooLargeError(
                f"the LLM server's stream is more than {STREAM_OVERHEAD} times the limit of "
                f"{self.limit:,} bytes (max_response_bytes); reading stopped there"
            )
        if not line.startswith("data:"):
            return False
        data = line[5:].strip()
        if data == "[DONE]":
            self.done = True
            return False
        if not data:
            return False
        try:
            chunk = json.loads(data)
        except ValueError:
            self.error = f"an event that is not JSON: {data[:100]!r}"
            return False
        if not isinstance(chunk, dict):
            return False
        if chunk.get("error") is not None:
            self.error = str(chunk["error"])[:300]
        if isinstance(chunk.get("usage"), dict):
            self.usage = chunk["usage"]
        choices = chunk.get("choices")
        if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
            return False
        choice = choices[0]
        if choice.get("finish_reason"):
            self.finish_reason = str(choice["finish_reason"])
        delta = choice.get("delta") if isinstance(choice.get("delta"), dict) else {}
        if isinstance(delta.get("refusal"), str):
            self.refusal.append(delta["refusal"])
        text = delta.get("content")
        if isinstance(text, str) and text:
            self.parts.append(text)
            self.chars += len(text)
            self.tokens += 1
            if self.chars > self.limit:
                raise AnswerTooLargeError(
                    f"the LLM server's streamed answer is more than the limit of {self.limit:,} "
                    "characters (max_response_bytes); reading stopped there"
                )
            return True
        return False

    def result(self) -> JSON:
        """The answer read so far (``streamed_tokens``: the events that carried text)."""
        usage = self.usage
        return {
            "status": 200,
            "content": "".join(self.parts),
            "refusal": "".join(self.refusal) or None,
            "finish_reason": self.finish_reason,
            "usage": (
                {
                    "prompt_tokens": int(usage.get("prompt_tokens") or 0),
                    "completion_tokens": int(usage.get("completion_tokens") or 0),
                }
                if usage
                else None
            ),
            "streamed_tokens": self.tokens,
        }
