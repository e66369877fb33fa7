"""Fixtures of the LLM planner tests: a loopback chat-completions server and a config for it."""

from __future__ import annotations

import pytest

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


@pytest.fixture
def server():
    """A chat server with an empty script; tests fill ``server.script``."""
    with ChatServer() as s:
        yield s
