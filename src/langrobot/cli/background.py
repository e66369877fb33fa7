"""A call run in a thread while the command does other work: its result taken later.

``langrobot run`` opens the bus this way: starting the embedded Redis server is mostly
waiting for another process, which the planner's and the cell's construction need not
wait for.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Generic, TypeVar

T = TypeVar("T")


class Background(Generic[T]):
    """Runs ``call`` in a daemon thread from construction on.

    :meth:`result` waits for it and returns its value or raises what it raised;
    :meth:`discard` waits for it and hands a value it made to ``close``.
    """

    def __init__(self, call: Callable[[], T], *, name: str = "background") -> None:
        self._call = call
        self._value: T | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            self._value = self._call()
        except BaseException as exc:  # handed to the caller of result()
            self._error = exc

    def result(self) -> T:
        """The call's value (waits for it); what it raised is raised here."""
        self._thread.join()
        if self._error is not None:
            raise self._error
        return self._value  # type: ignore[return-value]

    def discard(self, close: Callable[[T], object]) -> None:
        """Wait for the call and ``close`` its value, if it made one (its error is dropped)."""
        self._thread.join()
        if self._error is None and self._value is not None:
            close(self._value)
