"""One blackboard namespace per execution (thesis section 2.7, "the runtime blackboard").

py_trees keeps every blackboard value in one class-level dictionary
(``py_trees.blackboard.Blackboard.storage``). To keep executions apart, each run
gets its own namespace ``/langrobot/run/<run id>``: the executor seeds the
thesis's keys there from the memory before the first tick, the skills' clients
read and write only inside it, and :meth:`RunBlackboard.close` removes every key
of the namespace when the run ends.
"""

from __future__ import annotations

import json
import uuid
from typing import Any

import py_trees
from py_trees.blackboard import Blackboard
from py_trees.common import Access

from langrobot.plans.registry import Registry

NAMESPACE_ROOT = "/langrobot/run"
"""Parent of every execution's namespace."""


def _jsonable(value: Any) -> Any:
    try:
        json.dumps(value)
        return value
    except (TypeError, ValueError):
        return repr(value)


class RunBlackboard:
    """The namespace of one execution: creation, seeding, snapshots and cleanup."""

    def __init__(self, registry: Registry, run_id: str | None = None) -> None:
        self.run_id = run_id or uuid.uuid4().hex[:12]
        self.namespace = f"{NAMESPACE_ROOT}/{self.run_id}"
        keys: list[str] = []
        for spec in registry.skills.values():
            for key in (*spec.reads, *spec.writes):
                if key not in keys:
                    keys.append(key)
        self.keys = keys
        """Every key a skill of the registry reads or writes."""
        self._client = py_trees.blackboard.Client(name="executor", namespace=self.namespace)
        for key in keys:
            self._client.register_key(key, access=Access.WRITE)

    def seed(self, values: dict[str, Any]) -> None:
        """Write the initial value of every key (missing ones are None)."""
        for key in self.keys:
            self._client.set(key, values.get(key))

    def snapshot(self) -> dict[str, Any]:
        """Every key of this run's namespace with its value, JSON-safe."""
        prefix = self.namespace + "/"
        return {
            k[len(prefix) :]: _jsonable(v)
            for k, v in sorted(Blackboard.storage.items())
            if k.startswith(prefix)
        }

    def close(self) -> None:
        """Unregister the executor's client and delete every key of the namespace."""
        self._client.unregister(clear=True)
        prefix = self.namespace + "/"
        for key in [k for k in Blackboard.storage if k.startswith(prefix)]:
            del Blackboard.storage[key]
        for key in [k for k in Blackboard.metadata if k.startswith(prefix)]:
            del Blackboard.metadata[key]
