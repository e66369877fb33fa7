"""A response cache on disk: one JSON file per request, replayable without a server.

The key is the SHA-256 of the request body as sent (model, messages, temperature,
``max_tokens``, ``response_format``), serialised as canonical JSON (sorted keys, no
spaces). The server's address and the API key are not part of it: a cache recorded
against one server replays for the same model name anywhere, offline too.

``DIR/<key>.json`` holds::

    {"format": "langrobot-llm-cache/1",
     "key": "<sha256>",
     "request": {...the request body...},
     "response": {"status": 200, "content": "...", "finish_reason": "stop",
                  "usage": {"prompt_tokens": 812, "completion_tokens": 40}},
     "host": "localhost:11434",
     "saved_at": "2026-01-31T12:00:00Z"}

A ``response`` with a status of 400 or 422 records a request the server rejected
(``"error": "..."``), so that a replay steps down the output modes as the recording
did. Time-outs, rate limits and server errors are never cached. Files are written
atomically (a temporary file, then a rename); an unreadable file counts as a miss.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from langrobot.runtime import JSON

log = logging.getLogger(__name__)

FORMAT = "langrobot-llm-cache/1"


def request_key(body: JSON) -> str:
    """The cache key of a request body."""
    canonical = json.dumps(body, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


@dataclass
class ResponseCache:
    """The folder of cached responses."""

    folder: Path

    def __post_init__(self) -> None:
        self.folder = Path(self.folder).expanduser()
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def get(self, body: JSON) -> JSON | None:
        """The cached response for a request body, or None."""
        p = self.path(request_key(body))
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return None
        except (OSError, ValueError) as exc:
            log.warning("llm cache: ignoring unreadable %s (%s)", p, exc)
            return None
        if data.get("format") != FORMAT or not isinstance(data.get("response"), dict):
            log.warning("llm cache: ignoring %s (not %s)", p, FORMAT)
            return None
        return data["response"]

    def put(self, body: JSON, response: JSON, host: str) -> Path:
        """Store a response for a request body (atomically)."""
        key = request_key(body)
        record = {
            "format": FORMAT,
            "key": key,
            "request": body,
            "response": response,
            "host": host,
            "saved_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        }
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".tmp-", suffix=".json")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(record, f, indent=1, ensure_ascii=False)
            os.replace(tmp, self.path(key))
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return self.path(key)

    def __len__(self) -> int:
        return sum(1 for _ in self.folder.glob("*.json"))
