"""Helpers of the LLM planner tests: the key they use and a config for a loopback server."""

from __future__ import annotations

from langrobot.planning.llm import LLMConfig
from llm_server import ChatServer

KEY = "sk-test-0123456789abcdefSECRET"
"""The API key the tests configure; no output may ever contain it."""


def config_for(server: ChatServer, **kw) -> LLMConfig:
    """Small time limits and backoffs, so that failure cases end in well under a second."""
    base = dict(
        model="test-model",
        base_url=server.base_url,
        api_key=KEY,
        timeout_s=2.0,
        retries=2,
        backoff_s=0.01,
        max_backoff_s=0.05,
    )
    base.update(kw)
    return LLMConfig(**base)
