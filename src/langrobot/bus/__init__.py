"""Redis as the shared data layer: connection, streams, blackboard mirror, services.

See docs/redis.md for the key layout and how to run the services as processes.

The names below are loaded from their modules when first used: importing one module
of the package (``langrobot.bus.connection`` for the command-line options) does not
load the services, the run record's definition or the executor they bring along.
"""

from __future__ import annotations

import importlib
from typing import Any

_HOMES = {
    "client": ["BusTimeout", "get_record", "request_stop", "submit", "submit_plan", "wait_record"],
    "connection": ["BusConfig", "Connection", "EmbeddedServer", "connect"],
    "executor_service": ["CellBusyError", "ExecutorService"],
    "inprocess": ["InProcessBus", "run_instruction"],
    "json_bridge": ["JsonCommandsBridge"],
    "keys": ["Keys"],
    "planner_service": ["PlannerService"],
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = sorted(_HOME_OF)


def __getattr__(name: str) -> Any:
    module = _HOME_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'langrobot.bus' has no attribute {name!r}")
    return getattr(importlib.import_module(f"langrobot.bus.{module}"), name)
