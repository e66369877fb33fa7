"""Redis as the shared data layer: connection, streams, blackboard mirror, services.

See docs/redis.md for the key layout and how to run the services as processes.
"""

from langrobot.bus.client import (
    BusTimeout,
    get_record,
    request_stop,
    submit,
    submit_plan,
    wait_record,
)
from langrobot.bus.connection import BusConfig, Connection, EmbeddedServer, connect
from langrobot.bus.executor_service import CellBusyError, ExecutorService
from langrobot.bus.inprocess import InProcessBus, run_instruction
from langrobot.bus.json_bridge import JsonCommandsBridge
from langrobot.bus.keys import Keys
from langrobot.bus.planner_service import PlannerService

__all__ = [
    "BusConfig",
    "BusTimeout",
    "CellBusyError",
    "Connection",
    "EmbeddedServer",
    "ExecutorService",
    "InProcessBus",
    "JsonCommandsBridge",
    "Keys",
    "PlannerService",
    "connect",
    "get_record",
    "request_stop",
    "run_instruction",
    "submit",
    "submit_plan",
    "wait_record",
]
