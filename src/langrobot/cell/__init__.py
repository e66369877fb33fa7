"""The simulated robot cell on MuJoCo (the only package that imports mujoco).

Use the :class:`~langrobot.cell.interface.Cell` interface from skills; construct
the concrete :class:`~langrobot.cell.sim.MujocoCell` (imported lazily, so that
``import langrobot.cell`` does not load MuJoCo).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from langrobot.cell.interface import CameraFrame, Cell, Operation, OpResult, OpStatus

if TYPE_CHECKING:
    from langrobot.cell.sim import MujocoCell

__all__ = ["CameraFrame", "Cell", "MujocoCell", "Operation", "OpResult", "OpStatus"]


def __getattr__(name: str) -> Any:
    if name == "MujocoCell":
        from langrobot.cell.sim import MujocoCell

        return MujocoCell
    raise AttributeError(name)
