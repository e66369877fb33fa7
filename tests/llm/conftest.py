"""Fixtures of the LLM planner tests: a loopback chat-completions server."""

from __future__ import annotations

import pytest

from llm_server import ChatServer


@pytest.fixture
def server():
    """A chat server with an empty script; tests fill ``server.script`` (or ``then``)."""
    with ChatServer() as s:
        yield s
