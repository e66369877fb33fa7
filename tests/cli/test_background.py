"""The call a command runs in a thread while it does other work (cli/background.py)."""

from __future__ import annotations

import threading

import pytest

from langrobot.cli.background import Background


def test_the_result_is_the_calls_value_made_in_another_thread() -> None:
    main = threading.get_ident()
    call = Background(lambda: threading.get_ident())
    assert call.result() != main


def test_what_the_call_raised_is_raised_by_result() -> None:
    def fail() -> None:
        raise ValueError("no server")

    call = Background(fail)
    with pytest.raises(ValueError, match="no server"):
        call.result()


def test_discard_closes_a_value_and_drops_an_error() -> None:
    closed: list[str] = []
    Background(lambda: "conn").discard(closed.append)
    assert closed == ["conn"]

    def fail() -> str:
        raise OSError("gone")

    Background(fail).discard(closed.append)  # nothing to close, nothing raised
    assert closed == ["conn"]
