"""Where the LLM planner's settings come from: a TOML file, then environment variables.

The file is ``$LANGROBOT_LLM_CONFIG`` if set, else ``$XDG_CONFIG_HOME/langrobot/llm.toml``
(``~/.config/langrobot/llm.toml``), else none; ``--llm-config FILE`` names another. It
has one ``[llm]`` table whose keys are the fields of :class:`LLMConfig`, plus
``api_key_env`` (the name of an environment variable that holds the key). Environment
variables override the file (:data:`ENV_VARS`). The key is never shown: not in
``repr``, not in :meth:`LLMConfig.describe`, not in any record or error.
"""

from __future__ import annotations

import dataclasses
import ipaddress
import logging
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from langrobot.errors import LLMError, choices

log = logging.getLogger(__name__)


class LLMMode(StrEnum):
    """What the model is asked to write."""

    PROGRAM = "program"
    """A task program (docs/task-programs.md); langrobot's compiler makes the skill plan."""
    SKILLS = "skills"
    """The skill plan itself, as in the thesis."""


class OutputMode(StrEnum):
    """How the answer's shape is constrained, strongest first (see :data:`OUTPUT_LADDER`)."""

    JSON_SCHEMA = "json_schema"
    """``response_format`` with a strict JSON Schema (OpenAI structured outputs, vLLM,
    llama.cpp, Ollama, LM Studio)."""
    JSON_OBJECT = "json_object"
    """``response_format`` JSON mode: some JSON object, shape from the prompt only."""
    TEXT = "text"
    """No ``response_format``: the JSON is taken from the text (a markdown fence too)."""


OUTPUT_LADDER = (OutputMode.JSON_SCHEMA, OutputMode.JSON_OBJECT, OutputMode.TEXT)
"""The order in which output modes are tried; a server that rejects one gets the next."""

DEFAULT_BASE_URL = "https://api.openai.com/v1"
CONFIG_ENV = "LANGROBOT_LLM_CONFIG"
KEY_FALLBACK_ENV = "OPENAI_API_KEY"


@dataclass(frozen=True)
class LLMConfig:
    """Everything the LLM planner needs to reach a model and to bound what it costs."""

    model: str | None = None
    """Model name as the server knows it (``gpt-4o-mini``, ``qwen2.5:7b-instruct``, ...)."""
    base_url: str = DEFAULT_BASE_URL
    """The server's OpenAI-compatible API root (ends in ``/v1`` for most servers)."""
    api_key: str | None = field(default=None, repr=False)
    """The API key (local servers need none). Never logged, recorded or shown."""
    temperature: float = 0.0
    seed: int | None = None
    """Sent as ``seed`` when set (OpenAI, vLLM, llama.cpp and Ollama take it): the same
    request then gives the same answer where the server can promise that."""
    timeout_s: float = 120.0
    """The longest silence of the server: waiting for the first token (while the model
    reads the prompt) or between two tokens of a streamed answer. A time-out against a
    local server (loopback or private address) is not retried."""
    deadline_s: float = 300.0
    """The whole planning of one instruction (every attempt, retry and wait) ends within
    this; checked at every streamed token."""
    stream: bool = True
    """Ask for the answer as a server-sent event stream (progress, a silence time-out);
    a server that answers with one JSON body instead is read as before."""
    attempts: int = 3
    """Answers asked for per instruction: the first and the repairs after a rejected one."""
    retries: int = 3
    """Retries of one request after a time-out, a rate limit (429) or a server error (5xx)."""
    backoff_s: float = 1.0
    """First wait before a retry (doubles each time, up to ``max_backoff_s``)."""
    max_backoff_s: float = 20.0
    max_retry_after_s: float = 120.0
    """The longest ``Retry-After`` honoured; a server asking for more is reported, not waited for."""
    max_tokens: int | None = None
    """Completion tokens asked for at most (sent as ``max_tokens``). Unset: sized to the
    answer (:func:`langrobot.planning.llm.answer.answer_token_budget`); set: a ceiling
    on that size."""
    max_response_bytes: int = 1_000_000
    """An HTTP response larger than this is cut off and rejected."""
    max_recorded_chars: int = 4000
    """How much of each answer the run record keeps."""
    history_limit: int = 50
    """How many of the latest moves of the cell go into the prompt."""
    mode: LLMMode = LLMMode.PROGRAM
    output: OutputMode = OutputMode.JSON_SCHEMA
    """The strongest output mode tried first (weaker ones follow when the server refuses it)."""
    cache_dir: str | None = None
    """A response cache folder (``--llm-cache DIR``), see :mod:`langrobot.planning.llm.cache`."""

    def __post_init__(self) -> None:
        for name in ("timeout_s", "deadline_s", "backoff_s", "max_backoff_s", "max_retry_after_s"):
            if getattr(self, name) < 0:
                raise LLMError(f"llm {name} must be >= 0, got {getattr(self, name)}")
        for name in ("attempts", "max_tokens", "max_response_bytes", "max_recorded_chars"):
            if getattr(self, name) is not None and getattr(self, name) < 1:
                raise LLMError(f"llm {name} must be >= 1, got {getattr(self, name)}")
        if self.retries < 0 or self.history_limit < 0:
            raise LLMError("llm retries and history_limit must be >= 0")
        parts = urlsplit(self.base_url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise LLMError(
                f"llm base_url must be an http(s) URL such as http://localhost:11434/v1, "
                f"got {redact_url(self.base_url)!r}"
            )

    @property
    def local(self) -> bool:
        """The server runs on this machine or this network (loopback, private address,
        ``localhost``, ``*.local``): one that serves one request at a time is likely."""
        name = urlsplit(self.base_url).hostname or ""
        if name == "localhost" or name.endswith((".localhost", ".local")):
            return True
        try:
            address = ipaddress.ip_address(name)
        except ValueError:
            return False
        return address.is_loopback or address.is_private or address.is_link_local

    @property
    def host(self) -> str:
        """The server's host (and port), for the record: never a key, user or path."""
        parts = urlsplit(self.base_url)
        return f"{parts.hostname}:{parts.port}" if parts.port else str(parts.hostname)

    def require_model(self) -> str:
        if not self.model:
            raise LLMError(
                "no LLM model is configured: set LANGROBOT_LLM_MODEL (and LANGROBOT_LLM_BASE_URL "
                f"for a server other than OpenAI), or 'model' in the [llm] table of {config_path()}"
            )
        return self.model

    def with_(self, **changes: Any) -> LLMConfig:
        return dataclasses.replace(self, **changes)

    def describe(self) -> str:
        """One line for people: model, host, mode; says whether a key is set, never which."""
        key = "key set" if self.api_key else "no key"
        return f"{self.model or '(no model)'} at {self.host} ({self.mode.value} mode, {key})"


ENV_VARS: dict[str, str] = {
    "LANGROBOT_LLM_BASE_URL": "base_url",
    "LANGROBOT_LLM_MODEL": "model",
    "LANGROBOT_LLM_API_KEY": "api_key",
    "LANGROBOT_LLM_TEMPERATURE": "temperature",
    "LANGROBOT_LLM_SEED": "seed",
    "LANGROBOT_LLM_TIMEOUT": "timeout_s",
    "LANGROBOT_LLM_DEADLINE": "deadline_s",
    "LANGROBOT_LLM_STREAM": "stream",
    "LANGROBOT_LLM_MAX_TOKENS": "max_tokens",
    "LANGROBOT_LLM_ATTEMPTS": "attempts",
    "LANGROBOT_LLM_MODE": "mode",
    "LANGROBOT_LLM_OUTPUT": "output",
    "LANGROBOT_LLM_CACHE": "cache_dir",
}
"""Environment variable -> :class:`LLMConfig` field. ``OPENAI_API_KEY`` is the key when
neither ``LANGROBOT_LLM_API_KEY`` nor the file gives one."""

_FIELDS = {f.name: f for f in dataclasses.fields(LLMConfig)}


def config_path(env: Mapping[str, str] | None = None) -> Path:
    """The default config file location (it need not exist)."""
    env = os.environ if env is None else env
    if env.get(CONFIG_ENV):
        return Path(env[CONFIG_ENV]).expanduser()
    base = env.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base).expanduser() / "langrobot" / "llm.toml"


def _coerce(name: str, value: Any, where: str) -> Any:
    kind = _FIELDS[name].type
    try:
        if name == "mode":
            return LLMMode(str(value))
        if name == "output":
            return OutputMode(str(value))
        if kind == "bool":
            if isinstance(value, bool):
                return value
            return {"1": True, "true": True, "yes": True, "0": False, "false": False, "no": False}[
                str(value).strip().lower()
            ]
        if "float" in kind:
            return float(value)
        if kind.startswith("int"):
            return None if value in ("", None) else int(value)
        return None if value in ("", None) else str(value)
    except (ValueError, KeyError):
        allowed = {
            "mode": choices(m.value for m in LLMMode),
            "output": choices(m.value for m in OutputMode),
            "stream": "true or false",
        }.get(name, "a number" if ("float" in kind or kind.startswith("int")) else "text")
        shown = "***" if name == "api_key" else repr(value)
        raise LLMError(f"{where}: {name} = {shown} is not allowed; allowed: {allowed}") from None


def load_config(
    path: str | Path | None = None,
    env: Mapping[str, str] | None = None,
    **overrides: Any,
) -> LLMConfig:
    """The configuration from the file (``path`` or :func:`config_path`), then ``env``
    (default ``os.environ``), then ``overrides`` (command-line options; None = not given)."""
    env = os.environ if env is None else env
    values: dict[str, Any] = {}
    file = Path(path).expanduser() if path is not None else config_path(env)
    if path is not None and not file.is_file():
        raise LLMError(f"LLM config file {file} does not exist")
    if file.is_file():
        try:
            data = tomllib.loads(file.read_text())
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise LLMError(f"cannot read LLM config file {file}: {exc}") from None
        table = data.get("llm", data)
        if not isinstance(table, dict):
            raise LLMError(f"{file}: [llm] must be a table")
        if "api_key" in table and os.name == "posix" and file.stat().st_mode & 0o077:
            log.warning(
                "%s holds an API key and other users may read it: chmod 600 it, or use "
                "api_key_env / LANGROBOT_LLM_API_KEY",
                file,
            )
        for key, value in table.items():
            if key == "api_key_env":
                if env.get(str(value)):
                    values["api_key"] = env[str(value)]
                continue
            if key not in _FIELDS:
                raise LLMError(
                    f"{file}: unknown key {key!r} in [llm]; allowed: "
                    f"{choices([*_FIELDS, 'api_key_env'])}"
                )
            values[key] = _coerce(key, value, str(file))
    for var, name in ENV_VARS.items():
        if env.get(var):
            values[name] = _coerce(name, env[var], var)
    if not values.get("api_key") and env.get(KEY_FALLBACK_ENV):
        values["api_key"] = env[KEY_FALLBACK_ENV]
    for name, value in overrides.items():
        if value is not None:
            values[name] = _coerce(name, value, f"--{name.replace('_', '-')}")
    return LLMConfig(**values)


def redact_url(url: str) -> str:
    """A URL without user and password."""
    parts = urlsplit(url)
    if parts.username or parts.password:
        netloc = parts.hostname or ""
        if parts.port:
            netloc += f":{parts.port}"
        return parts._replace(netloc=f"***@{netloc}").geturl()
    return url
