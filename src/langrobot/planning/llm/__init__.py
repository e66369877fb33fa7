"""The LLM planner: any OpenAI-compatible chat-completions server, checked before anything moves.

- :mod:`.config`: :class:`LLMConfig` from a TOML file and environment variables;
- :mod:`.prompt`: the messages, generated from the registry and the program schema, with
  the scene and the move history;
- :mod:`.answer`: the answer schemas (strict form too) and JSON from the model's text;
- :mod:`.client`: one request through the ``openai`` SDK: output-mode detection,
  retries, size limit, cache;
- :mod:`.cache`: the response cache on disk;
- :mod:`.planner`: :class:`LLMPlanner`, the repair loop;
- :mod:`.auto`: :class:`AutoPlanner`, rules first.

The user's guide is docs/llm.md.
"""

from langrobot.planning.llm.auto import AutoPlanner
from langrobot.planning.llm.cache import ResponseCache
from langrobot.planning.llm.client import (
    AnswerTooLargeError,
    ChatClient,
    LLMRequestError,
    LLMUnavailableError,
)
from langrobot.planning.llm.config import LLMConfig, LLMMode, OutputMode, config_path, load_config
from langrobot.planning.llm.planner import LLMPlanner

__all__ = [
    "AnswerTooLargeError",
    "AutoPlanner",
    "ChatClient",
    "LLMConfig",
    "LLMMode",
    "LLMPlanner",
    "LLMRequestError",
    "LLMUnavailableError",
    "OutputMode",
    "ResponseCache",
    "config_path",
    "load_config",
]
