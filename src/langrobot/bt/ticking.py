"""Ticking a tree: one tick that asks for a stop between the steps it runs, and the
snapshots the hooks get after each tick (see :class:`langrobot.bt.executor.SimExecutor`,
docs/execution.md)."""

from __future__ import annotations

import logging

import py_trees
from py_trees.common import Status

from langrobot.bt.blackboard import RunBlackboard
from langrobot.bt.record import node_statuses
from langrobot.runtime import ExecutionHooks

log = logging.getLogger(__name__)


class TickSnapshots:
    """Calls ``hooks.on_tick`` after each tick, with the nodes' statuses and the blackboard
    only when the hooks want them (``hooks.wants_snapshot``; they cost more than a tick's
    logic) or the tick must not be missed: it changed a node's status, ended the run, or
    is the last before a stop."""

    def __init__(
        self, root: py_trees.behaviour.Behaviour, bb: RunBlackboard, hooks: ExecutionHooks
    ) -> None:
        self.root = root
        self.bb = bb
        self.hooks = hooks
        self.statuses: tuple[Status, ...] = ()
        self.stale = False
        """Whether the last ``on_tick`` went without a snapshot."""

    def after_tick(self, tick: int, *, forced: bool) -> None:
        statuses = tuple(n.status for n in self.root.iterate())
        changed = statuses != self.statuses
        self.statuses = statuses
        try:
            if forced or changed or self.hooks.wants_snapshot():
                self._send(tick)
            else:
                self.stale = True
                self.hooks.on_tick({"tick": tick})
        except Exception:
            log.exception("on_tick hook failed")

    def before_stop(self, tick: int) -> None:
        if self.stale and self.hooks.watches_ticks:
            try:
                self._send(tick)
            except Exception:
                log.exception("on_tick hook failed")

    def _send(self, tick: int) -> None:
        self.stale = False
        info = {"tick": tick, "nodes": node_statuses(self.root)}
        self.hooks.on_tick({**info, "blackboard": self.bb.snapshot()})


def tick_until_stop(root: py_trees.behaviour.Behaviour, hooks: ExecutionHooks) -> int | None:
    """One tick of ``root``, polling ``hooks.should_stop()`` after every step that ends in
    SUCCESS within the tick (a Sequence runs on to the next step in the same tick, so a
    plan of steps that take no time would otherwise finish within one tick, never asking).

    Returns the 1-based index of the step that was not started because a stop was
    asked, or None when the tick ran to its end."""
    # the steps are the children of the root Sequence; a tree of one node has none
    children = list(root.children) if isinstance(root, py_trees.composites.Composite) else []
    ticking = root.tick()
    for node in ticking:
        if node in children and node.status == Status.SUCCESS:
            index = children.index(node)
            if index + 1 < len(children) and hooks.should_stop():
                ticking.close()  # the remaining steps are not started
                return index + 2
    return None
